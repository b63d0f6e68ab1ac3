//! The learners from Python, through the same labs the page drives: tabular Q on the maze, the
//! light snake and the Snake game, SAC on Pendulum and the crawler, DQN on CartPole and the Snake
//! game, each with its presets
//! (the labs' configs), training loops in Rust with the GIL released, and the page's versioned
//! policy files.

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use snakelab::agent::Mode;
use snakelab::env::snake::MapEnv;
use snakelab::error::config_from_json;
use snakelab::lab::deep::DeepLabConfig;
use snakelab::lab::light_snake::LightSnakeLabConfig;
use snakelab::lab::maze::MazeLabConfig;
use snakelab::lab::snake_game::learners::LearnerOps;
use snakelab::lab::snake_game::rollout::play_games;
use snakelab::lab::snake_game::{LearnerKind, SnakeGameLabConfig};
use snakelab::{DeepLab, LightSnakeLab, MazeLab, SnakeGameLab};

use crate::{arg_err, py_err};

enum Lab {
    Maze(Box<MazeLab>),
    LightSnake(Box<LightSnakeLab>),
    Deep(Box<DeepLab>),
    /// The Snake lab and which of its learners this `Learner` trains.
    SnakeGame(Box<SnakeGameLab>, LearnerKind),
}

/// A lab's learner: `Learner("maze" | "light_snake" | "deep" | "snake_game", config_json)`. The
/// config is the lab's (the page's form), e.g. `{"task": "crawler", "preset": "crawler", "seed":
/// 3}` for `deep`. For `snake_game`, `learner` picks `"tabular-q"` (the default) or `"dqn"`
/// (which must then race: `{"racers": ["dqn"]}`); other labs take no `learner`.
#[pyclass(module = "snakelab._core")]
pub struct Learner {
    lab: Lab,
}

#[pymethods]
impl Learner {
    #[new]
    #[pyo3(signature = (lab, config = "{}", learner = None))]
    fn new(lab: &str, config: &str, learner: Option<&str>) -> PyResult<Self> {
        if learner.is_some() && lab != "snake_game" {
            return Err(arg_err(
                "learner",
                format!("learner: only the snake_game lab has several learners, not '{lab}'"),
            ));
        }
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
            "snake_game" => {
                let kind = LearnerKind::parse(learner.unwrap_or("tabular-q")).map_err(py_err)?;
                let mut lab = SnakeGameLab::new(
                    config_from_json::<SnakeGameLabConfig>(config).map_err(py_err)?,
                )
                .map_err(py_err)?;
                lab.learner_mut(kind).map_err(py_err)?;
                Lab::SnakeGame(Box::new(lab), kind)
            }
            other => {
                return Err(arg_err(
                    "lab",
                    format!(
                        "lab: unknown lab '{other}' (known: maze, light_snake, deep, snake_game)"
                    ),
                ));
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
            Lab::SnakeGame(lab, kind) => {
                lab.learner_mut(*kind).and_then(|l| l.train(steps)).map(|a| a.episodes_finished)
            }
        })
        .map_err(py_err)
    }

    /// Every recorded training episode's return (the maze keeps the newest 100,000).
    fn episode_returns(&self) -> Vec<f64> {
        match &self.lab {
            Lab::Maze(lab) => lab.history().since(0).map(|r| r.total_reward).collect(),
            Lab::LightSnake(lab) => lab.history().iter().map(|r| r.total_reward).collect(),
            Lab::Deep(lab) => lab.history().iter().map(|r| r.total_reward).collect(),
            Lab::SnakeGame(lab, kind) => snake_learner(lab, *kind)
                .map(|l| l.history().since(0).map(|r| r.total_reward).collect())
                .unwrap_or_default(),
        }
    }

    /// Greedy play of `episodes` episodes seeded `seed`, `seed + 1`, …: the mean return for the
    /// deep lab (SAC, DQN), the mean final length for the Snake game (the leaderboard's figure).
    fn evaluate(&mut self, py: Python<'_>, episodes: usize, seed: u64) -> PyResult<f64> {
        if episodes == 0 {
            return Err(arg_err("episodes", "episodes: must be at least 1".into()));
        }
        let scores = match &mut self.lab {
            Lab::Deep(lab) => py.detach(|| lab.evaluate(episodes, seed)),
            Lab::SnakeGame(lab, kind) => {
                let kind = *kind;
                py.detach(|| snake_lengths(lab, kind, episodes, seed))
            }
            _ => {
                return Err(PyValueError::new_err(
                    "evaluate: only the deep lab (SAC, DQN) and the snake_game lab evaluate",
                ));
            }
        }
        .map_err(py_err)?;
        Ok(scores.iter().sum::<f64>() / scores.len() as f64)
    }

    /// The learned policy as the page's versioned policy file (JSON).
    fn export_policy(&self) -> String {
        match &self.lab {
            Lab::Maze(lab) => lab.export_json(),
            Lab::LightSnake(lab) => lab.export_json(),
            Lab::Deep(lab) => lab.export_json(),
            Lab::SnakeGame(lab, kind) => {
                snake_learner(lab, *kind).map(|l| l.export_json()).unwrap_or_default()
            }
        }
    }

    /// Loads a policy file; refuses one for another task, kind or shape.
    fn import_policy(&mut self, json: &str) -> PyResult<()> {
        match &mut self.lab {
            Lab::Maze(lab) => lab.import_json(json),
            Lab::LightSnake(lab) => lab.import_json(json),
            Lab::Deep(lab) => lab.import_json(json),
            Lab::SnakeGame(lab, kind) => lab.learner_mut(*kind).and_then(|l| l.import_json(json)),
        }
        .map_err(py_err)
    }
}

/// The Snake lab's learner `kind` (it exists: `Learner::new` checked it).
fn snake_learner(lab: &SnakeGameLab, kind: LearnerKind) -> Option<&dyn LearnerOps> {
    lab.learner(kind).ok()
}

/// Final lengths of `games` greedy games of the learner `kind` on the lab's map, seeded `seed`..
fn snake_lengths(
    lab: &mut SnakeGameLab,
    kind: LearnerKind,
    games: usize,
    seed: u64,
) -> snakelab::error::Result<Vec<f64>> {
    let mut policy = lab.learner(kind)?.greedy_policy();
    let mut map_env = MapEnv::new(&lab.config().map, seed)?;
    let results = play_games(&mut map_env, policy.as_mut(), games, seed)?;
    Ok(results.iter().map(|r| r.length as f64).collect())
}
