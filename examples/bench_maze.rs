//! Q-learning updates per second on the repaired paper maze, natively. The workload mirrors the
//! CPython peer (`shared/peers/qlearn.py 13,11`): position state, four grid moves, α 0.1,
//! γ 0.9, constant ε 0.1, 1000 episodes per seed, seeds 0-2. `bench/maze.mjs` runs the same
//! workload in wasm. Prints one JSON line per figure.
//!
//! cargo run --release --example bench_maze

use std::time::Instant;

use snakelab::agent::q_table::{EpsilonSchedule, QLearningConfig};
use snakelab::env::maze::{Encoding, MazeConfig, Moves};
use snakelab::lab::maze::{MazeLab, MazeLabConfig};

fn main() -> Result<(), snakelab::Error> {
    let mut rates = Vec::new();
    for round in 0..11 {
        for seed in 0..3 {
            let config = MazeLabConfig {
                env: MazeConfig {
                    encoding: Encoding::Position,
                    moves: Moves::Absolute,
                    ..MazeConfig::default()
                },
                learning: QLearningConfig {
                    learning_rate: 0.1,
                    discount: 0.9,
                    epsilon: EpsilonSchedule { start: 0.1, decay: 1.0, min: 0.0 },
                    initial_value: 0.0,
                },
                max_steps: 10_000,
                seed,
                ..MazeLabConfig::default()
            };
            let mut lab = MazeLab::new(config)?;
            let t0 = Instant::now();
            lab.train_episodes(1000)?;
            let secs = t0.elapsed().as_secs_f64();
            if round > 0 {
                rates.push(lab.agent().updates() as f64 / secs);
            }
        }
    }
    rates.sort_by(f64::total_cmp);
    let median = rates[rates.len() / 2];
    println!(
        "{{\"bench\":\"maze q-learning updates/s\",\"target\":\"native\",\"value\":{median:.0}}}"
    );
    Ok(())
}
