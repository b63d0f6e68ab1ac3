//! Every robot's environment through `env::registry`, natively: env steps per second with seeded
//! random actions (resetting when an episode ends), the same workloads `bench/envs.mjs` runs
//! through the wasm `Env` (one step per call) and `EnvBatch` (16 environments per call). Prints
//! one JSON line per figure.
//!
//! cargo run --release --example bench_envs

use std::time::Instant;

use serde_json::json;
use snakelab::Space;
use snakelab::env::registry::{self, Value};
use snakelab::rng::Rng;

/// The benchmark's cases: label, env name, config; the same list as `bench/envs.mjs`.
fn cases() -> Vec<(&'static str, &'static str, serde_json::Value)> {
    vec![
        ("maze", "maze", json!({})),
        ("light-snake (empty)", "light-snake", json!({})),
        ("light-snake (pegs)", "light-snake", json!({ "env": { "arena": "pegs" } })),
        ("snake (10x10 board)", "snake", json!({})),
        ("snake (endless)", "snake", json!({ "map": { "endless": {} } })),
        ("crawler", "crawler", json!({})),
        ("serpent", "serpent", json!({ "design": vec![0.07; 8] })),
        ("cartpole", "cartpole", json!({})),
        ("pendulum", "pendulum", json!({})),
    ]
}

fn sample(space: &Space, rng: &mut Rng) -> Value {
    match space {
        Space::Discrete { n } => Value::Index(rng.below(*n)),
        Space::Box { low, high } => {
            Value::Vector(low.iter().zip(high).map(|(&lo, &hi)| rng.uniform_f32(lo, hi)).collect())
        }
    }
}

fn main() -> snakelab::Result<()> {
    for (label, name, config) in cases() {
        let mut env = registry::make(name, config, 0)?;
        let space = env.action_space();
        let mut rng = Rng::seed(1);
        env.reset(Some(1));
        let mut step = |env: &mut Box<dyn registry::AnyEnv>| -> snakelab::Result<()> {
            let s = env.step(&sample(&space, &mut rng))?;
            if s.terminated || s.truncated {
                env.reset(None);
            }
            Ok(())
        };
        // Steps for about a second, after a short warm-up.
        let warm = Instant::now();
        while warm.elapsed().as_secs_f64() < 0.2 {
            step(&mut env)?;
        }
        let (t0, mut n) = (Instant::now(), 0u64);
        while t0.elapsed().as_secs_f64() < 1.0 {
            step(&mut env)?;
            n += 1;
        }
        println!(
            "{{\"bench\":\"env steps/s: {label}\",\"target\":\"native\",\"value\":{:.0}}}",
            n as f64 / t0.elapsed().as_secs_f64()
        );
    }
    Ok(())
}
