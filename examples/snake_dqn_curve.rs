//! A DQN Snake player's learning curve on the leaderboard's games: after every chunk of training
//! steps, the greedy mean length over the leaderboard's games (8×8, seeds 0..games) and the wall
//! time so far.
//!
//! cargo run --release --example snake_dqn_curve [-- --features safe-moves --steps 60000
//!     --every 10000 --games 1000 --seed 0]
//!
//! `SNAKE_DQN_CONFIG` (JSON, a whole `DqnConfig`, unknown keys refused) replaces the lab's DQN
//! settings ([`snake_dqn`]); fields it leaves out take `DqnConfig::default()`'s (CleanRL's), not
//! the lab's, so give every field that should stay the lab's, e.g. the lab's settings with
//! `"gamma": 0.9`.

use std::time::Instant;

use snakelab::agent::dqn::DqnConfig;
use snakelab::env::snake::MapEnv;
use snakelab::env::snake::{Features, MapConfig, SnakeConfig};
use snakelab::lab::snake_game::leaderboard::Spread;
use snakelab::lab::snake_game::learners::snake_dqn;
use snakelab::lab::snake_game::rollout::play_games;
use snakelab::lab::snake_game::{AgentKind, LearnerKind, SnakeGameLab, SnakeGameLabConfig};

fn value<'a>(args: &'a [String], name: &str) -> Option<&'a str> {
    let i = args.iter().position(|a| a == name)?;
    args.get(i + 1).map(String::as_str)
}

fn number(args: &[String], name: &str, default: usize) -> Result<usize, String> {
    value(args, name)
        .map_or(Ok(default), |v| v.parse().map_err(|_| format!("{name} needs a number")))
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let steps = number(&args, "--steps", 60_000)?;
    let every = number(&args, "--every", 10_000)?.max(1);
    let games = number(&args, "--games", 1000)?;
    let seed = number(&args, "--seed", 0)? as u64;
    let features: Features = serde_json::from_value(serde_json::json!(
        value(&args, "--features").unwrap_or("safe-moves")
    ))?;
    let dqn: DqnConfig = match std::env::var("SNAKE_DQN_CONFIG") {
        Ok(json) => serde_json::from_str(&json)?,
        Err(_) => snake_dqn(),
    };
    let map = MapConfig::Board(SnakeConfig::square(8));
    let mut lab = SnakeGameLab::new(SnakeGameLabConfig {
        map: map.clone(),
        racers: vec![AgentKind::Learner(LearnerKind::Dqn)],
        dqn,
        dqn_features: features,
        seed,
        eval_every: 0,
        ..SnakeGameLabConfig::default()
    })?;
    let mut map_env = MapEnv::new(&map, 0)?;
    let mut train_s = 0.0;
    let mut trained = 0;
    println!("features {}, seed {seed}, {games} games per evaluation", features.name());
    println!("| steps | mean length | min | max | training s |");
    println!("|---:|---:|---:|---:|---:|");
    while trained < steps {
        let chunk = every.min(steps - trained);
        let learner = lab.learner_mut(LearnerKind::Dqn)?;
        let t = Instant::now();
        learner.train(chunk)?;
        train_s += t.elapsed().as_secs_f64();
        trained += chunk;
        let mut policy = learner.greedy_policy();
        let results = play_games(&mut map_env, policy.as_mut(), games, 0)?;
        let spread = Spread::of(results.iter().map(|r| r.length as f64));
        println!(
            "| {trained} | {:.2} | {} | {} | {:.1} |",
            spread.mean, spread.min, spread.max, train_s
        );
    }
    Ok(())
}
