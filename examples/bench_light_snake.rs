//! The light-seeking snake, natively: physics steps per second of the 6-link top-view body
//! (ground friction, wires, rapier; random tail actions; empty and peg arena) and the paper's
//! full learning run (50 trials of "circle the light", seeds 1-3). `bench/light_snake.mjs` runs
//! the same workloads through the wasm package. Prints one JSON line per figure.
//!
//! cargo run --release --example bench_light_snake

use std::time::Instant;

use snakelab::agent::Mode;
use snakelab::env::light_snake::{ArenaKind, LightSnakeConfig, RewardPreset};
use snakelab::lab::light_snake::{LightSnakeLab, LightSnakeLabConfig};

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// Physics steps per second over 200 decisions (100,000 steps) of an untrained table acting
/// greedily (random ties: random actions) in the approach preset, whose trials end only out of
/// view, so resets are rare.
fn physics_rate(arena: ArenaKind, seed: u64) -> Result<f64, snakelab::Error> {
    let env = LightSnakeConfig {
        reward: RewardPreset::ApproachTheLight,
        arena,
        ..LightSnakeConfig::default()
    };
    let dt = env.world.dt;
    let mut lab =
        LightSnakeLab::new(LightSnakeLabConfig { env, seed, ..LightSnakeLabConfig::default() })?;
    let t0 = Instant::now();
    let done = lab.advance_decisions(200, Mode::Greedy)?;
    Ok(done.simulated_seconds / dt / t0.elapsed().as_secs_f64())
}

/// Seconds for the paper's 50-trial learning run, and trials per second.
fn learning_run(seed: u64) -> Result<(f64, f64), snakelab::Error> {
    let mut lab =
        LightSnakeLab::new(LightSnakeLabConfig { seed, ..LightSnakeLabConfig::default() })?;
    let t0 = Instant::now();
    lab.train_trials(50)?;
    let secs = t0.elapsed().as_secs_f64();
    Ok((secs, 50.0 / secs))
}

fn main() -> Result<(), snakelab::Error> {
    for (arena, name) in [(ArenaKind::Empty, "empty"), (ArenaKind::Pegs, "pegs")] {
        let rates: Vec<f64> = (0..5).map(|s| physics_rate(arena, s)).collect::<Result<_, _>>()?;
        println!(
            "{{\"bench\":\"light-snake physics steps/s ({name})\",\"target\":\"native\",\"value\":{:.0}}}",
            median(rates)
        );
    }
    let runs: Vec<(f64, f64)> = (1..=3).map(learning_run).collect::<Result<_, _>>()?;
    println!(
        "{{\"bench\":\"light-snake 50-trial learning run, s\",\"target\":\"native\",\"value\":{:.3}}}",
        median(runs.iter().map(|r| r.0).collect())
    );
    println!(
        "{{\"bench\":\"light-snake learning trials/s\",\"target\":\"native\",\"value\":{:.2}}}",
        median(runs.iter().map(|r| r.1).collect())
    );
    Ok(())
}
