//! The learners learn Snake: after a small budget the greedy policy of tabular Q-learning on the
//! 11-bit state grows longer than an untrained agent on the same seeds, on the board and on the
//! endless map, and so does DQN on the 11 state features and (longer still) on each move's
//! outlook; the lab's learning curves record it.

use snakelab::env::snake::EndlessConfig;
use snakelab::env::snake::SnakeConfig;
use snakelab::env::snake::{Features, MapConfig, MapEnv};
use snakelab::lab::snake_game::leaderboard::Spread;
use snakelab::lab::snake_game::rollout::play_games;
use snakelab::lab::snake_game::{
    AgentKind, EVAL_SEED, LearnerKind, SnakeGameLab, SnakeGameLabConfig,
};
use snakelab::planner::snake::PlannerKind;

/// Mean final length of the random (untrained) policy on the lab's evaluation seeds.
fn untrained_mean_length(map: &MapConfig, games: usize) -> f64 {
    let mut map_env = MapEnv::new(map, EVAL_SEED).unwrap();
    let mut random = PlannerKind::Random.build(&map.view_config(), 9).unwrap();
    // Untrained: uniformly random actions, which is what a fresh table does with random ties.
    let results = play_games(&mut map_env, random.as_mut(), games, EVAL_SEED).unwrap();
    Spread::of(results.iter().map(|r| r.length as f64)).mean
}

fn lab(map: MapConfig, seed: u64) -> SnakeGameLab {
    let racers = vec![AgentKind::Learner(LearnerKind::TabularQ)];
    SnakeGameLab::new(SnakeGameLabConfig {
        map,
        seed,
        racers,
        eval_every: 100,
        eval_games: 50,
        ..SnakeGameLabConfig::default()
    })
    .unwrap()
}

#[test]
fn tabular_q_beats_an_untrained_agent_on_the_board() {
    let map = MapConfig::Board(SnakeConfig::square(8));
    let baseline = untrained_mean_length(&map, 50);
    for seed in 0..2 {
        let mut lab = lab(map.clone(), seed);
        let before =
            lab.learner_mut(LearnerKind::TabularQ).unwrap().evaluate().unwrap().length.mean;
        lab.learner_mut(LearnerKind::TabularQ).unwrap().train_episodes(400).unwrap();
        let curve: Vec<f64> = lab
            .learner(LearnerKind::TabularQ)
            .unwrap()
            .evaluations()
            .iter()
            .map(|e| e.length.mean)
            .collect();
        let after = *curve.last().unwrap();
        assert_eq!(
            lab.learner(LearnerKind::TabularQ).unwrap().evaluations().len(),
            5,
            "one before training, then every 100 episodes"
        );
        assert!(after > baseline + 6.0, "seed {seed}: learned {after} vs random {baseline}");
        assert!(
            after > before + 6.0,
            "seed {seed}: learned {after} vs its own untrained table {before}"
        );
        let history: Vec<_> =
            lab.learner(LearnerKind::TabularQ).unwrap().history().since(0).collect();
        assert_eq!(history.len(), 400);
        let early: f64 = history[..50].iter().map(|r| r.length as f64).sum::<f64>() / 50.0;
        let late: f64 = history[350..].iter().map(|r| r.length as f64).sum::<f64>() / 50.0;
        assert!(late > early, "seed {seed}: training lengths {early} -> {late}");
    }
}

#[test]
fn tabular_q_beats_an_untrained_agent_on_the_endless_map() {
    let map = MapConfig::Endless(EndlessConfig::default());
    let baseline = untrained_mean_length(&map, 50);
    let mut lab = lab(map, 1);
    let before = lab.learner_mut(LearnerKind::TabularQ).unwrap().evaluate().unwrap().length.mean;
    lab.learner_mut(LearnerKind::TabularQ).unwrap().train_episodes(600).unwrap();
    let after =
        lab.learner(LearnerKind::TabularQ).unwrap().evaluations().last().unwrap().length.mean;
    println!("endless: learned {after}, its own untrained table {before}, random {baseline}");
    assert!(after > baseline + 1.5, "endless: learned {after} vs random {baseline}");
    assert!(after > before + 1.5, "endless: learned {after} vs its own untrained table {before}");
}

/// DQN on `features` on 8×8 (seed 2): the greedy mean length over 50 games of the untrained net,
/// then after `steps` training steps.
fn dqn_before_after(features: Features, steps: usize) -> (f64, f64) {
    let config = SnakeGameLabConfig {
        map: MapConfig::Board(SnakeConfig::square(8)),
        seed: 2,
        racers: vec![AgentKind::Learner(LearnerKind::Dqn)],
        dqn_features: features,
        eval_every: 0,
        eval_games: 50,
        ..SnakeGameLabConfig::default()
    };
    let mut lab = SnakeGameLab::new(config).unwrap();
    let dqn = lab.learner_mut(LearnerKind::Dqn).unwrap();
    let before = dqn.evaluate().unwrap().length.mean;
    dqn.train(steps).unwrap();
    (before, dqn.evaluate().unwrap().length.mean)
}

#[test]
fn dqn_on_the_state_features_beats_an_untrained_agent_on_the_board() {
    let baseline = untrained_mean_length(&MapConfig::Board(SnakeConfig::square(8)), 50);
    let (before, after) = dqn_before_after(Features::StateFeatures, 6000);
    assert!(
        after > baseline + 6.0 && after > before + 6.0,
        "dqn: learned {after} vs random {baseline}, untrained net {before}"
    );
}

/// Each move's outlook (`safe-moves`) tells a learner which moves keep its tail in reach: with the
/// same seed and budget it plays longer games than an untrained net, random play, and DQN on the
/// 11 state features.
#[test]
fn dqn_on_safe_moves_beats_an_untrained_agent_and_the_state_features() {
    let baseline = untrained_mean_length(&MapConfig::Board(SnakeConfig::square(8)), 50);
    let (before, after) = dqn_before_after(Features::SafeMoves, 8000);
    let (_, state_features) = dqn_before_after(Features::StateFeatures, 8000);
    println!(
        "safe-moves: {after} (untrained {before}), state features {state_features}, random {baseline}"
    );
    assert!(after > before + 15.0, "learned {after} vs its untrained net {before}");
    assert!(after > baseline + 15.0, "learned {after} vs random {baseline}");
    assert!(after > state_features + 5.0, "safe-moves {after} vs state features {state_features}");
}
