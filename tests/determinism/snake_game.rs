//! Same seed, same Snake games natively and in wasm: a seeded lab's training curves and greedy
//! evaluations (tabular Q and DQN), its race (every planner and the learners on one seed), a
//! leaderboard slice, and the same on the endless map, compared with a golden file; and DQN on
//! the `safe-moves` features.

use snakelab::env::snake::EndlessConfig;
use snakelab::env::snake::Features;
use snakelab::env::snake::MapConfig;
use snakelab::env::snake::SnakeConfig;
use snakelab::lab::snake_game::leaderboard::LeaderboardConfig;
use snakelab::lab::snake_game::{LearnerKind, SnakeGameLab, SnakeGameLabConfig};

/// FNV-1a: a difference anywhere changes it.
fn fnv(bytes: &[u8]) -> u64 {
    bytes
        .iter()
        .fold(0xcbf2_9ce4_8422_2325, |h, &b| (h ^ b as u64).wrapping_mul(0x0000_0100_0000_01b3))
}

fn table_hash(values: &[f64]) -> u64 {
    fnv(&values.iter().flat_map(|v| v.to_bits().to_le_bytes()).collect::<Vec<u8>>())
}

fn learner_lines(lab: &SnakeGameLab, kind: LearnerKind, out: &mut String) {
    let learner = lab.learner(kind).expect("learner");
    for r in learner.history().since(0) {
        out.push_str(&format!(
            "{} ep {} {} {} {:016x} {:016x} {:?}\n",
            kind.name(),
            r.episode,
            r.length,
            r.steps,
            r.total_reward.to_bits(),
            r.epsilon.to_bits(),
            r.end
        ));
    }
    for e in learner.evaluations() {
        out.push_str(&format!(
            "{} eval {} {} {:016x} {:016x}\n",
            kind.name(),
            e.episode,
            e.steps_trained,
            e.length.mean.to_bits(),
            e.steps.mean.to_bits()
        ));
    }
}

/// The golden runs' lab on `map` with `racers` (a JSON list of names).
fn golden_config(map: &MapConfig, racers: &str) -> SnakeGameLabConfig {
    SnakeGameLabConfig {
        map: map.clone(),
        racers: serde_json::from_str(racers).expect("racers"),
        seed: 5,
        eval_every: 50,
        eval_games: 20,
        ..SnakeGameLabConfig::default()
    }
}

fn run(
    map: MapConfig,
    racers: &str,
    episodes: usize,
    dqn_steps: usize,
    ticks: usize,
    out: &mut String,
) {
    let mut lab = SnakeGameLab::new(golden_config(&map, racers)).expect("lab");
    lab.learner_mut(LearnerKind::TabularQ)
        .expect("tabular")
        .train_episodes(episodes)
        .expect("train");
    learner_lines(&lab, LearnerKind::TabularQ, out);
    out.push_str(&format!("table {:016x}\n", table_hash(&lab.table().values)));
    lab.learner_mut(LearnerKind::Dqn).expect("dqn").train(dqn_steps).expect("train dqn");
    learner_lines(&lab, LearnerKind::Dqn, out);
    // The exported network, shortest round-trip decimals of every f32: equal text, equal bits.
    let net = lab.learner(LearnerKind::Dqn).expect("dqn").export_json();
    out.push_str(&format!("net {} {:016x}\n", net.len(), fnv(net.as_bytes())));
    lab.race_step(ticks).expect("race");
    for kind in [LearnerKind::TabularQ, LearnerKind::Dqn] {
        let q = lab.q_view(kind).expect("q view").expect("races");
        out.push_str(&format!(
            "{} q {} {:016x} {:016x} {:016x}\n",
            kind.name(),
            q.state,
            q.values[0].to_bits(),
            q.values[1].to_bits(),
            q.values[2].to_bits()
        ));
    }
    let layout: Vec<String> = lab.boards_layout().iter().map(|v| v.to_string()).collect();
    out.push_str(&format!(
        "race rounds {} seed {}\nboards {}\n",
        lab.rounds(),
        lab.race_seed(),
        layout.join(",")
    ));
    for s in lab.race_standings() {
        out.push_str(&format!(
            "racer {} {} {:016x} {:016x}\n",
            s.name,
            s.games,
            s.length.mean.to_bits(),
            s.steps.mean.to_bits()
        ));
    }
    lab.leaderboard_start(LeaderboardConfig { map, games: 8, seed: 100 }).expect("leaderboard");
    lab.leaderboard_play(8).expect("play");
    for s in lab.leaderboard().expect("started").standings() {
        out.push_str(&format!(
            "board {} {:016x} {:016x} {}\n",
            s.name,
            s.length.mean.to_bits(),
            s.steps.mean.to_bits(),
            s.won
        ));
    }
}

const ALL: &str = r#"["tabular-q", "dqn", "hamiltonian", "flood-fill", "bfs", "a-star", "dfs", "wall-follower", "random"]"#;

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test::wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn snake_games_match_golden() {
    let mut out = String::new();
    run(MapConfig::Board(SnakeConfig::square(8)), ALL, 150, 2000, 400, &mut out);
    let endless = r#"["tabular-q", "dqn", "flood-fill", "a-star", "wall-follower", "random"]"#;
    run(MapConfig::Endless(EndlessConfig::default()), endless, 100, 1500, 200, &mut out);
    super::golden::check(
        "snake_game_seed5.txt",
        include_str!("../fixtures/snake_game_seed5.txt"),
        &out,
    );
}

/// DQN on each move's outlook (`safe-moves`): its training curve, greedy evaluations, network
/// and Q-values in the race, compared with a golden file.
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test::wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn dqn_on_safe_moves_matches_golden() {
    let config = SnakeGameLabConfig {
        dqn_features: Features::SafeMoves,
        ..golden_config(&MapConfig::Board(SnakeConfig::square(8)), r#"["dqn"]"#)
    };
    let mut lab = SnakeGameLab::new(config).expect("lab");
    lab.learner_mut(LearnerKind::Dqn).expect("dqn").train(2500).expect("train dqn");
    let mut out = String::new();
    learner_lines(&lab, LearnerKind::Dqn, &mut out);
    let net = lab.learner(LearnerKind::Dqn).expect("dqn").export_json();
    out.push_str(&format!("net {} {:016x}\n", net.len(), fnv(net.as_bytes())));
    lab.race_step(300).expect("race");
    let q = lab.q_view(LearnerKind::Dqn).expect("q view").expect("races");
    let bits: Vec<String> = q.values.iter().map(|v| format!("{:016x}", v.to_bits())).collect();
    out.push_str(&format!("q {} {}\n", q.state, bits.join(" ")));
    for s in lab.race_standings() {
        out.push_str(&format!("racer {} {} {:016x}\n", s.name, s.games, s.length.mean.to_bits()));
    }
    super::golden::check(
        "snake_dqn_safe_moves_seed5.txt",
        include_str!("../fixtures/snake_dqn_safe_moves_seed5.txt"),
        &out,
    );
}

/// A lab snapshotted twice on the way (after 70 tabular episodes, and in DQN's training between
/// two of its episodes) and restored each time trains the golden board run's curves, table and
/// network (the golden file's first lines).
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test::wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn a_restored_snake_game_trains_the_golden_curves() {
    let resume = |lab: SnakeGameLab| {
        SnakeGameLab::restore(&lab.snapshot().expect("snapshot")).expect("restore")
    };
    let mut lab = SnakeGameLab::new(golden_config(&MapConfig::Board(SnakeConfig::square(8)), ALL))
        .expect("lab");
    let tabular = |lab: &mut SnakeGameLab, n| {
        lab.learner_mut(LearnerKind::TabularQ).expect("tabular").train_episodes(n).expect("train")
    };
    tabular(&mut lab, 70);
    lab = resume(lab);
    tabular(&mut lab, 80);
    let mut out = String::new();
    learner_lines(&lab, LearnerKind::TabularQ, &mut out);
    out.push_str(&format!("table {:016x}\n", table_hash(&lab.table().values)));
    lab.learner_mut(LearnerKind::Dqn).expect("dqn").train(1200).expect("train dqn");
    let finished = lab.train_to_episode_end(LearnerKind::Dqn, 2000 - 1200).expect("train dqn");
    lab = resume(lab);
    lab.learner_mut(LearnerKind::Dqn).expect("dqn").train(800 - finished.steps).expect("train dqn");
    learner_lines(&lab, LearnerKind::Dqn, &mut out);
    let net = lab.learner(LearnerKind::Dqn).expect("dqn").export_json();
    out.push_str(&format!("net {} {:016x}\n", net.len(), fnv(net.as_bytes())));
    let golden = include_str!("../fixtures/snake_game_seed5.txt");
    let end = golden
        .find("\nnet ")
        .and_then(|at| golden[at + 1..].find('\n').map(|n| at + 2 + n))
        .expect("a net line");
    assert_eq!(out, &golden[..end], "the restored lab left the golden run");
}
