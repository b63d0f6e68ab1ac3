//! Trains a lab and writes its policy for the robot: C headers (float with `<math.h>`, float
//! with our own tanh, int8) and ONNX for the networks, the Arduino header for the tables.
//!
//! `cargo run --release --example export -- TASK [STEPS] [OUT_DIR] [--config FILE] [--policy FILE]`
//! - TASK: `pendulum`, `crawler`, `cartpole` (DeepLab), `light-snake` or `snake` (tables);
//! - STEPS: training steps (decisions for the light snake; default 2,000);
//! - OUT_DIR: where the files go (default `export/`);
//! - `--config FILE`: the DeepLab config as JSON (default: the task's defaults);
//! - `--policy FILE`: a policy saved by the page's "Export JSON", loaded after training (the
//!   training only fills the replay buffer an int8 export is measured on).

use std::path::{Path, PathBuf};

use snakelab::agent::Mode;
use snakelab::error::{Error, Result};
use snakelab::export::c_mlp::CChoice;
use snakelab::lab::deep::{DeepLab, DeepLabConfig};
use snakelab::lab::light_snake::{LightSnakeLab, LightSnakeLabConfig};
use snakelab::lab::snake_game::learners::{LearnerOps, TabularLearner, snake_learning};

fn write(dir: &Path, name: &str, bytes: &[u8]) -> Result<()> {
    let path = dir.join(name);
    std::fs::write(&path, bytes)
        .map_err(|e| Error::PolicyFile(format!("cannot write {}: {e}", path.display())))?;
    println!("wrote {} ({} bytes)", path.display(), bytes.len());
    Ok(())
}

fn read(path: &str) -> Result<String> {
    std::fs::read_to_string(path).map_err(|e| Error::PolicyFile(format!("cannot read {path}: {e}")))
}

fn deep(
    task: &str,
    steps: usize,
    dir: &Path,
    config: Option<&str>,
    policy: Option<&str>,
) -> Result<()> {
    let config = match config {
        Some(path) => DeepLabConfig::from_json(&read(path)?)?,
        None => DeepLabConfig::from_json(&format!("{{\"task\": \"{task}\"}}"))?,
    };
    let mut lab = DeepLab::new(config)?;
    lab.advance(steps, Mode::Train)?;
    if let Some(path) = policy {
        lab.import_json(&read(path)?)?;
    }
    let name = lab.task().name();
    let variants = [
        ("", CChoice::default()),
        ("_own_tanh", CChoice { own_tanh: true, int8: false }),
        ("_int8", CChoice { own_tanh: false, int8: true }),
    ];
    for (suffix, choice) in variants {
        write(dir, &format!("{name}{suffix}.h"), lab.export_c(choice)?.as_bytes())?;
    }
    write(dir, &format!("{name}.onnx"), &lab.export_onnx()?)
}

fn main() -> Result<()> {
    let mut args: Vec<String> = std::env::args().skip(1).collect();
    let mut flag = |name: &str| {
        let i = args.iter().position(|a| a == name)?;
        let value = args.get(i + 1).cloned();
        args.drain(i..(i + 2).min(args.len()));
        value
    };
    let (config, policy) = (flag("--config"), flag("--policy"));
    let task = args.first().cloned().unwrap_or_else(|| "pendulum".into());
    let steps: usize = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(2_000);
    let dir = PathBuf::from(args.get(2).cloned().unwrap_or_else(|| "export".into()));
    std::fs::create_dir_all(&dir)
        .map_err(|e| Error::PolicyFile(format!("cannot create {}: {e}", dir.display())))?;
    match task.as_str() {
        "light-snake" => {
            let mut lab = LightSnakeLab::new(LightSnakeLabConfig::default())?;
            lab.advance_decisions(steps, Mode::Train)?;
            write(&dir, "light_snake.h", lab.export_c().as_bytes())
        }
        "snake" => {
            let map = Default::default();
            let mut learner = TabularLearner::tabular(&map, snake_learning(), 0, 0, 1)?;
            learner.train(steps)?;
            write(&dir, "snake_game.h", learner.export_c(CChoice::default())?.as_bytes())
        }
        _ => deep(&task, steps, &dir, config.as_deref(), policy.as_deref()),
    }
}
