//! The Snake leaderboard as markdown: the learners, trained first on the same map for a stated
//! budget, and every planner, on the same seeds.
//!
//! cargo run --release --example snake_leaderboard [-- --games 1000 --episodes 5000
//!     --dqn-steps 100000 --grid --features safe-moves --endless]
//!
//! Defaults: an 8×8 board (chuyangliu/snake's records: Hamiltonian 63.93, greedy 60.15 mean
//! length over 1000 games), 1000 games, tabular Q-learning for 5000 episodes and DQN on the 11
//! state features for 100,000 steps, both with the lab's defaults. `--grid` gives DQN the whole
//! board instead, `--features NAME` any of `Features` (`safe-moves`: each move's outlook);
//! `--endless` plays the never-ending map (no Hamiltonian entrant: its window has an odd side).

use std::time::Instant;

use snakelab::env::snake::EndlessConfig;
use snakelab::env::snake::SnakeConfig;
use snakelab::env::snake::{Features, MapConfig};
use snakelab::lab::snake_game::leaderboard::LeaderboardConfig;
use snakelab::lab::snake_game::{AgentKind, LearnerKind, SnakeGameLab, SnakeGameLabConfig};

fn arg(args: &[String], name: &str, default: usize) -> Result<usize, String> {
    match args.iter().position(|a| a == name) {
        None => Ok(default),
        Some(i) => {
            args.get(i + 1).and_then(|v| v.parse().ok()).ok_or(format!("{name} needs a number"))
        }
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let games = arg(&args, "--games", 1000)?;
    let episodes = arg(&args, "--episodes", 5000)?;
    let dqn_steps = arg(&args, "--dqn-steps", 100_000)?;
    let endless = args.iter().any(|a| a == "--endless");
    let dqn_features = match args.iter().position(|a| a == "--features") {
        Some(i) => serde_json::from_value(serde_json::json!(args.get(i + 1)))?,
        None if args.iter().any(|a| a == "--grid") => Features::Grid,
        None => Features::StateFeatures,
    };
    let map = if endless {
        MapConfig::Endless(EndlessConfig::default())
    } else {
        MapConfig::Board(SnakeConfig::square(8))
    };
    let racers: Vec<AgentKind> =
        AgentKind::ALL.into_iter().filter(|k| !(endless && k.name() == "hamiltonian")).collect();
    let config = SnakeGameLabConfig {
        map: map.clone(),
        racers,
        dqn_features,
        eval_every: 0,
        ..SnakeGameLabConfig::default()
    };
    let mut lab = SnakeGameLab::new(config)?;
    let t0 = Instant::now();
    lab.learner_mut(LearnerKind::TabularQ)?.train_episodes(episodes)?;
    let tabular = t0.elapsed();
    let t0 = Instant::now();
    let dqn = lab.learner_mut(LearnerKind::Dqn)?;
    dqn.train(dqn_steps)?;
    // Finish the running episode, so the budget is whole episodes.
    dqn.train_episodes(1)?;
    let deep = t0.elapsed();
    lab.leaderboard_start(LeaderboardConfig { map, games, seed: 0 })?;
    let t1 = Instant::now();
    lab.leaderboard_play(games)?;
    let played = t1.elapsed();
    if let Some(board) = lab.leaderboard() {
        println!("{}", board.markdown());
    }
    println!(
        "Training took {:.2} s (tabular) and {:.2} s (DQN, {}); the leaderboard {:.2} s (release build, this machine).",
        tabular.as_secs_f64(),
        deep.as_secs_f64(),
        dqn_features.name(),
        played.as_secs_f64()
    );
    Ok(())
}
