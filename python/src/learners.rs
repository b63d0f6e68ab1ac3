//! The learners from Python, through the same labs the page drives: tabular Q on the maze and
//! the light snake, SAC on Pendulum and the crawler, DQN on CartPole, each with its presets
//! (the labs' configs), training loops in Rust with the GIL released, and the page's versioned
//! policy files.

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use snakelab::agent::Mode;
use snakelab::lab::deep::DeepLabConfig;
use snakelab::lab::light_snake::LightSnakeLabConfig;
use snakelab::lab::maze::MazeLabConfig;
use snakelab::{DeepLab, LightSnakeLab, MazeLab};

use crate::py_err;

enum Lab {
    Maze(Box<MazeLab>),
    LightSnake(Box<LightSnakeLab>),
    Deep(Box<DeepLab>),
}

/// A lab's learner: `Learner("maze" | "light_snake" | "deep", config_json)`. The config is the
/// lab's (the page's form), e.g. `{"task": "crawler", "preset": "crawler", "seed": 3}` for
/// `deep`.
#[pyclass(module = "snakelab._core")]
pub struct Learner {
    lab: Lab,
}

#[pymethods]
impl Learner {
    #[new]
    #[pyo3(signature = (lab, config = "{}"))]
    fn new(lab: &str, config: &str) -> PyResult<Self> {
        let lab = match lab {
            "maze" => Lab::Maze(Box::new(
                MazeLab::new(MazeLabConfig::from_json(config).map_err(py_err)?).map_err(py_err)?,
            )),
            "light_snake" => Lab::LightSnake(Box::new(
                LightSnakeLab::new(LightSnakeLabConfig::from_json(config).map_err(py_err)?)
                    .map_err(py_err)?,
            )),
            "deep" => Lab::Deep(Box::new(
                DeepLab::new(DeepLabConfig::from_json(config).map_err(py_err)?).map_err(py_err)?,
            )),
            other => {
                return Err(PyValueError::new_err(format!(
                    "lab: unknown lab '{other}' (known: maze, light_snake, deep)"
                )));
            }
        };
        Ok(Learner { lab })
    }

    /// Trains for `steps` environment steps (decisions for the light snake) with the GIL
    /// released; returns how many episodes finished.
    fn train(&mut self, py: Python<'_>, steps: usize) -> PyResult<usize> {
        let lab = &mut self.lab;
        py.detach(|| match lab {
            Lab::Maze(lab) => lab.advance(steps, Mode::Train).map(|a| a.episodes_finished),
            Lab::LightSnake(lab) => {
                let before = lab.history().len();
                lab.advance_decisions(steps, Mode::Train).map(|_| lab.history().len() - before)
            }
            Lab::Deep(lab) => lab.advance(steps, Mode::Train).map(|a| a.episodes_finished),
        })
        .map_err(py_err)
    }

    /// Every recorded training episode's return (the maze keeps the newest 100,000).
    fn episode_returns(&self) -> Vec<f64> {
        match &self.lab {
            Lab::Maze(lab) => lab.history().since(0).map(|r| r.total_reward).collect(),
            Lab::LightSnake(lab) => lab.history().iter().map(|r| r.total_reward).collect(),
            Lab::Deep(lab) => lab.history().iter().map(|r| r.total_reward).collect(),
        }
    }

    /// Mean return of `episodes` greedy episodes seeded from `seed` (SAC and DQN only).
    fn evaluate(&mut self, py: Python<'_>, episodes: usize, seed: u64) -> PyResult<f64> {
        let Lab::Deep(lab) = &mut self.lab else {
            return Err(PyValueError::new_err("evaluate: only the deep lab (SAC, DQN) evaluates"));
        };
        if episodes == 0 {
            return Err(PyValueError::new_err("episodes: must be at least 1"));
        }
        let returns = py.detach(|| lab.evaluate(episodes, seed)).map_err(py_err)?;
        Ok(returns.iter().sum::<f64>() / returns.len() as f64)
    }

    /// The learned policy as the page's versioned policy file (JSON).
    fn export_policy(&self) -> String {
        match &self.lab {
            Lab::Maze(lab) => lab.export_json(),
            Lab::LightSnake(lab) => lab.export_json(),
            Lab::Deep(lab) => lab.export_json(),
        }
    }

    /// Loads a policy file; refuses one for another task, kind or shape.
    fn import_policy(&mut self, json: &str) -> PyResult<()> {
        match &mut self.lab {
            Lab::Maze(lab) => lab.import_json(json),
            Lab::LightSnake(lab) => lab.import_json(json),
            Lab::Deep(lab) => lab.import_json(json),
        }
        .map_err(py_err)
    }
}
