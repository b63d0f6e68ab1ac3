//! One golden trajectory per environment of `env::registry`: seeded random actions, every reset and
//! step written to `tests/fixtures/env_trajectories/<case>.json`. The JS package test
//! (`tests/node/env_trajectories.test.mjs`) replays the same files through the wasm `Env` and
//! must give the same numbers bit for bit. `SNAKELAB_BLESS=1` (exactly `1`) rewrites the files
//! and fails, naming them (`tests/bless`); any other run compares with them.

#[path = "bless/mod.rs"]
mod bless;

use serde_json::{Value as Json, json};
use snakelab::Space;
use snakelab::env::registry::{self as envs, Value};
use snakelab::rng::Rng;

/// Each case: file name, env name, config, reset seed, steps to take.
fn cases() -> Vec<(&'static str, &'static str, Json, u64, usize)> {
    vec![
        ("maze", "maze", json!({ "max_steps": 40 }), 1, 100),
        (
            "maze-generated",
            "maze",
            json!({ "maze": { "generated": { "rows": 7, "cols": 9, "loops": 0.2, "seed": 3 } },
                    "env": { "encoding": "position", "moves": "absolute" }, "max_steps": 60 }),
            2,
            150,
        ),
        ("light-snake-empty", "light-snake", json!({ "max_steps": 5 }), 3, 12),
        (
            "light-snake-pegs",
            "light-snake",
            json!({ "env": { "arena": "pegs", "reward": "approach-the-light" }, "max_steps": 5 }),
            4,
            12,
        ),
        ("snake-board", "snake", json!({}), 5, 300),
        ("snake-endless", "snake", json!({ "map": { "endless": {} } }), 6, 300),
        ("snake-features", "snake", json!({ "features": "state-features" }), 7, 100),
        ("snake-safe-moves", "snake", json!({ "features": "safe-moves" }), 12, 200),
        ("crawler", "crawler", json!({ "max_steps": 8 }), 8, 20),
        (
            "serpent",
            "serpent",
            json!({ "design": [0.1, 0.0, 0.149, 0.05, 0.07, 0.12, 0.02, 0.09], "max_steps": 8 }),
            9,
            20,
        ),
        ("cartpole", "cartpole", json!({}), 10, 300),
        ("pendulum", "pendulum", json!({ "max_steps": 50 }), 11, 120),
    ]
}

fn to_json(value: &Value) -> Json {
    match value {
        Value::Index(i) => json!(i),
        Value::Vector(v) => json!(v),
    }
}

/// A seeded random action from `space`: an index below `n`, or a point of the box.
fn sample(space: &Space, rng: &mut Rng) -> Value {
    match space {
        Space::Discrete { n } => Value::Index(rng.below(*n)),
        Space::Box { low, high } => {
            Value::Vector(low.iter().zip(high).map(|(&lo, &hi)| rng.uniform_f32(lo, hi)).collect())
        }
    }
}

/// The case's trajectory: the seeded reset, then `steps` steps; after an episode ends, a reset
/// without a seed (the generator goes on).
fn trajectory(name: &str, config: &Json, seed: u64, steps: usize) -> Json {
    let mut env = envs::make(name, config.clone(), 0).expect("make");
    let mut rng = Rng::seed(seed ^ 0xac71);
    let mut records = vec![json!({ "reset": seed, "obs": to_json(&env.reset(Some(seed))) })];
    let space = env.action_space();
    for _ in 0..steps {
        let action = sample(&space, &mut rng);
        let step = env.step(&action).expect("step");
        assert!(
            env.observation_space().contains_index_or_vec(&step.obs),
            "{name}: obs {:?} outside",
            step.obs
        );
        records.push(json!({
            "action": to_json(&action),
            "obs": to_json(&step.obs),
            "reward": step.reward,
            "terminated": step.terminated,
            "truncated": step.truncated,
        }));
        if step.terminated || step.truncated {
            records.push(json!({ "reset": null, "obs": to_json(&env.reset(None)) }));
        }
    }
    json!({ "name": name, "config": config, "records": records })
}

trait ContainsValue {
    fn contains_index_or_vec(&self, value: &Value) -> bool;
}

impl ContainsValue for Space {
    fn contains_index_or_vec(&self, value: &Value) -> bool {
        match value {
            Value::Index(i) => self.contains_index(*i),
            Value::Vector(v) => self.contains_vec(v),
        }
    }
}

#[test]
fn every_env_replays_its_golden_trajectory() {
    let dir =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/env_trajectories");
    let mut names = Vec::new();
    let mut blessed = Vec::new();
    for (file, name, config, seed, steps) in cases() {
        let actual = trajectory(name, &config, seed, steps);
        let path = dir.join(format!("{file}.json"));
        if bless::blessing() {
            blessed.push((path, serde_json::to_string(&actual).unwrap() + "\n"));
        } else {
            let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{file}: {e}"));
            let golden: Json = serde_json::from_str(&text).unwrap();
            assert!(
                golden == actual,
                "{file}: this build's trajectory differs from the golden one"
            );
        }
        names.push(name);
    }
    if !blessed.is_empty() {
        bless::write_and_fail(&blessed);
    }
    // Every environment has at least one golden.
    for name in envs::ENV_NAMES {
        assert!(names.contains(&name), "no golden trajectory for {name}");
    }
}

#[test]
fn each_trajectory_ends_episodes_and_changes_with_the_seed() {
    for (file, name, config, seed, steps) in cases() {
        let records = trajectory(name, &config, seed, steps)["records"].as_array().unwrap().clone();
        let other =
            trajectory(name, &config, seed + 100, steps)["records"].as_array().unwrap().clone();
        assert!(
            records.iter().skip(1).any(|r| r["reset"].is_null() && r.get("reset").is_some()),
            "{file}: no episode ended within {steps} steps"
        );
        assert_ne!(records, other, "{file}: another seed gave the same trajectory");
    }
}
