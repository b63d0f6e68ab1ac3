//! The Snake leaderboard as markdown: the tabular Q-learner, trained first on the same map for a
//! stated budget, and every planner, on the same seeds.
//!
//! cargo run --release --example snake_leaderboard [-- --games 1000 --episodes 5000 --endless]
//!
//! Defaults: an 8×8 board (chuyangliu/snake's records: Hamiltonian 63.93, greedy 60.15 mean
//! length over 1000 games), 1000 games, 5000 training episodes with the lab's defaults.
//! `--endless` plays the never-ending map instead (no Hamiltonian entrant: its window has an odd
//! side).

use std::time::Instant;

use snakelab::env::snake_arena::MapConfig;
use snakelab::env::snake_endless::EndlessConfig;
use snakelab::env::snake_game::SnakeConfig;
use snakelab::lab::snake_game::{AgentKind, SnakeLab, SnakeLabConfig};
use snakelab::lab::snake_leaderboard::LeaderboardConfig;

fn arg(args: &[String], name: &str, default: usize) -> Result<usize, String> {
    match args.iter().position(|a| a == name) {
        None => Ok(default),
        Some(i) => args.get(i + 1).and_then(|v| v.parse().ok()).ok_or(format!("{name} needs a number")),
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let games = arg(&args, "--games", 1000)?;
    let episodes = arg(&args, "--episodes", 5000)?;
    let endless = args.iter().any(|a| a == "--endless");
    let map = if endless { MapConfig::Endless(EndlessConfig::default()) } else { MapConfig::Board(SnakeConfig::square(8)) };
    let racers: Vec<AgentKind> = AgentKind::ALL.into_iter().filter(|k| !(endless && k.name() == "hamiltonian")).collect();
    let mut lab = SnakeLab::new(SnakeLabConfig { map: map.clone(), racers, eval_every: 0, ..SnakeLabConfig::default() })?;
    let t0 = Instant::now();
    lab.train_episodes(episodes)?;
    let trained = t0.elapsed();
    lab.leaderboard_start(LeaderboardConfig { map, games, seed: 0 })?;
    let t1 = Instant::now();
    lab.leaderboard_play(games)?;
    let played = t1.elapsed();
    if let Some(board) = lab.leaderboard() {
        println!("{}", board.markdown());
    }
    println!("Training took {:.2} s; the leaderboard {:.2} s (release build, this machine).", trained.as_secs_f64(), played.as_secs_f64());
    Ok(())
}
