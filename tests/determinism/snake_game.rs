//! Same seed, same Snake games natively and in wasm: a seeded lab's training curve and greedy
//! evaluations, its race (every planner and the learner on one seed), a leaderboard slice, and
//! the same on the endless map, compared with a golden file.

use snakelab::env::snake_arena::MapConfig;
use snakelab::env::snake_endless::EndlessConfig;
use snakelab::env::snake_game::SnakeConfig;
use snakelab::lab::snake_game::{SnakeLab, SnakeLabConfig};
use snakelab::lab::snake_leaderboard::LeaderboardConfig;

/// FNV-1a over the table's bits: a difference anywhere changes it.
fn table_hash(values: &[f64]) -> u64 {
    values.iter().fold(0xcbf2_9ce4_8422_2325, |h, v| {
        v.to_bits().to_le_bytes().iter().fold(h, |h, &b| (h ^ b as u64).wrapping_mul(0x0000_0100_0000_01b3))
    })
}

fn run(map: MapConfig, racers: &str, episodes: usize, ticks: usize, out: &mut String) {
    let racers = serde_json::from_str(racers).expect("racers");
    let config = SnakeLabConfig { map: map.clone(), racers, seed: 5, eval_every: 50, eval_games: 20, ..SnakeLabConfig::default() };
    let mut lab = SnakeLab::new(config).expect("lab");
    lab.train_episodes(episodes).expect("train");
    for r in lab.history().since(0) {
        out.push_str(&format!("ep {} {} {} {:016x} {:?}\n", r.episode, r.length, r.steps, r.total_reward.to_bits(), r.end));
    }
    for e in lab.evaluations() {
        out.push_str(&format!("eval {} {} {:016x} {:016x}\n", e.episode, e.steps_trained, e.length.mean.to_bits(), e.steps.mean.to_bits()));
    }
    out.push_str(&format!("table {:016x}\n", table_hash(&lab.table().values)));
    lab.race_step(ticks).expect("race");
    let layout: Vec<String> = lab.boards_layout().iter().map(|v| v.to_string()).collect();
    out.push_str(&format!("race rounds {} seed {}\nboards {}\n", lab.rounds(), lab.race_seed(), layout.join(",")));
    for s in lab.race_standings() {
        out.push_str(&format!("racer {} {} {:016x} {:016x}\n", s.name, s.games, s.length.mean.to_bits(), s.steps.mean.to_bits()));
    }
    lab.leaderboard_start(LeaderboardConfig { map, games: 8, seed: 100 }).expect("leaderboard");
    lab.leaderboard_play(8).expect("play");
    for s in lab.leaderboard().expect("started").standings() {
        out.push_str(&format!("board {} {:016x} {:016x} {}\n", s.name, s.length.mean.to_bits(), s.steps.mean.to_bits(), s.won));
    }
}

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test::wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn snake_games_match_golden() {
    let mut out = String::new();
    let all = r#"["tabular-q", "hamiltonian", "flood-fill", "bfs", "a-star", "dfs", "wall-follower", "random"]"#;
    run(MapConfig::Board(SnakeConfig::square(8)), all, 150, 400, &mut out);
    let endless = r#"["tabular-q", "flood-fill", "a-star", "wall-follower", "random"]"#;
    run(MapConfig::Endless(EndlessConfig::default()), endless, 100, 200, &mut out);
    super::golden::check("snake_game_seed5.txt", include_str!("../fixtures/snake_game_seed5.txt"), &out);
}
