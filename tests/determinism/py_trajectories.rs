//! Each environment of the Python package's registry (`snakelab::env::registry` by Gymnasium id), seeded and driven
//! by seeded random actions, gives the same trajectory natively and in wasm; the Python tests
//! (`python/tests/test_envs.py`) replay the same actions through Gymnasium and compare every
//! observation and reward bit for bit with these files.

use snakelab::Space;
use snakelab::env::registry::{Value, make, name_of_id};
use snakelab::rng::Rng;

/// Steps recorded per environment (episodes restart with `reset(None)` when one ends).
const STEPS: usize = 60;
/// Seeds the environment at construction and at the first `reset`.
const SEED: u64 = 11;

fn value_json(value: &Value) -> String {
    match value {
        Value::Index(i) => i.to_string(),
        Value::Vector(v) => {
            let bits: Vec<String> = v.iter().map(|x| x.to_bits().to_string()).collect();
            format!("[{}]", bits.join(","))
        }
    }
}

fn random_action(space: &Space, rng: &mut Rng) -> Value {
    match space {
        Space::Discrete { n } => Value::Index(rng.below(*n)),
        Space::Box { low, high } => {
            Value::Vector(low.iter().zip(high).map(|(lo, hi)| rng.uniform_f32(*lo, *hi)).collect())
        }
    }
}

/// The trajectory as JSON: observations and actions as f32 bit patterns, rewards as f64 bit
/// patterns (decimal integers), one step a line.
fn trajectory(id: &str) -> String {
    let options_json = format!("{{\"seed\": {SEED}}}");
    let name = name_of_id(id).expect("a registered id");
    let mut env = make(name, serde_json::Value::Null, SEED).expect("make");
    let space = env.action_space();
    let mut rng = Rng::seed(SEED);
    let mut lines = Vec::new();
    let mut obs = env.reset(Some(SEED));
    for _ in 0..STEPS {
        let action = random_action(&space, &mut rng);
        let step = env.step(&action).expect("step");
        lines.push(format!(
            "{{\"obs\": {}, \"action\": {}, \"reward\": {}, \"terminated\": {}, \"truncated\": {}}}",
            value_json(&obs),
            value_json(&action),
            step.reward.to_bits(),
            step.terminated,
            step.truncated
        ));
        obs = if step.terminated || step.truncated { env.reset(None) } else { step.obs };
    }
    format!(
        "{{\"id\": \"{id}\", \"options\": {options_json}, \"reset_seed\": {SEED}, \"steps\": [\n{}\n]}}\n",
        lines.join(",\n")
    )
}

macro_rules! golden_trajectory {
    ($test:ident, $id:literal, $file:literal) => {
        #[cfg_attr(target_arch = "wasm32", wasm_bindgen_test::wasm_bindgen_test)]
        #[cfg_attr(not(target_arch = "wasm32"), test)]
        fn $test() {
            super::golden::check(
                concat!("py_trajectories/", $file),
                include_str!(concat!("../fixtures/py_trajectories/", $file)),
                &trajectory($id),
            );
        }
    };
}

golden_trajectory!(maze_trajectory_matches_golden, "snakelab/Maze-v0", "maze.json");
golden_trajectory!(
    light_snake_trajectory_matches_golden,
    "snakelab/LightSnake-v0",
    "light_snake.json"
);
golden_trajectory!(
    snake_game_trajectory_matches_golden,
    "snakelab/SnakeGame-v0",
    "snake_game.json"
);
golden_trajectory!(crawler_trajectory_matches_golden, "snakelab/Crawler-v0", "crawler.json");
golden_trajectory!(serpent_trajectory_matches_golden, "snakelab/Serpent-v0", "serpent.json");
golden_trajectory!(cartpole_trajectory_matches_golden, "snakelab/CartPole-v0", "cartpole.json");
golden_trajectory!(pendulum_trajectory_matches_golden, "snakelab/Pendulum-v0", "pendulum.json");
