//! Every robot by a Gymnasium id (`snakelab/Maze-v0`, ...), behind one type-erased
//! [`AnyEnv`]: what the Python package registers with Gymnasium and what its golden
//! trajectories (`tests/py_trajectories.rs`) are recorded from, so both build each environment
//! the one way the labs do (same defaults, same time limits).

use serde::Deserialize;

use crate::env::crawler::{self, Crawler, CrawlerConfig};
use crate::env::light_snake::{LightSnakeConfig, LightSnakeEnv};
use crate::env::maze::{Maze, MazeConfig, MazeEnv};
use crate::env::serpent::{MAX_VARIABLE_LENGTH, SEGMENTS, SerpentConfig, SerpentEnv};
use crate::env::snake::{SnakeConfig, SnakeEnv, StateBits};
use crate::env::{Env, Step, TimeLimit, cartpole, pendulum};
use crate::env::{cartpole::CartPole, pendulum::Pendulum};
use crate::error::{Error, Result, config_from_json};
use crate::lab::light_snake::LightSnakeLabConfig;
use crate::lab::maze::MazeLabConfig;
use crate::space::Space;

/// The registered ids, in the order the Python package registers them.
pub const IDS: [&str; 7] = [
    "snakelab/Maze-v0",
    "snakelab/LightSnake-v0",
    "snakelab/SnakeGame-v0",
    "snakelab/Crawler-v0",
    "snakelab/Serpent-v0",
    "snakelab/CartPole-v0",
    "snakelab/Pendulum-v0",
];

/// The serpent's design when none is given: every variable length at half its maximum.
pub const DEFAULT_DESIGN: [f64; SEGMENTS] = [MAX_VARIABLE_LENGTH / 2.0; SEGMENTS];

/// An observation: a discrete space's index, or a box's floats.
#[derive(Clone, Debug, PartialEq)]
pub enum Obs {
    /// One of `0..n`.
    Index(usize),
    /// A point of the box.
    Vector(Vec<f32>),
}

/// An action, in the same two shapes as [`Obs`].
#[derive(Clone, Debug, PartialEq)]
pub enum Action {
    /// One of `0..n`.
    Index(usize),
    /// A point of the box.
    Vector(Vec<f32>),
}

/// What [`make`] reads besides the id; every field is optional.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MakeOptions {
    /// Seeds the environment's generator at construction (`reset(seed)` reseeds it). Default 0.
    #[serde(default)]
    pub seed: u64,
    /// The episode's time limit; default the lab's.
    pub max_steps: Option<usize>,
    /// The environment's own config as JSON (its Rust config's fields; missing ones default).
    pub config: Option<serde_json::Value>,
    /// The serpent's variable lengths, m (default [`DEFAULT_DESIGN`]); refused for other ids.
    pub design: Option<Vec<f64>>,
}

impl MakeOptions {
    /// The options a JSON object describes (`{}` or an empty string for all defaults).
    pub fn from_json(json: &str) -> Result<MakeOptions> {
        if json.trim().is_empty() {
            return Ok(MakeOptions::default());
        }
        config_from_json(json)
    }

    fn env_config<T: serde::de::DeserializeOwned + Default>(&self) -> Result<T> {
        match &self.config {
            None => Ok(T::default()),
            Some(value) => config_from_json(&value.to_string()),
        }
    }
}

/// One environment with its observations and actions erased to [`Obs`] and [`Action`].
pub trait AnyEnv: Send + Sync {
    /// The set observations come from.
    fn observation_space(&self) -> Space;
    /// The set actions must come from.
    fn action_space(&self) -> Space;
    /// Starts an episode; `Some(seed)` reseeds first.
    fn reset(&mut self, seed: Option<u64>) -> Obs;
    /// Advances one step; refuses an action of the wrong shape.
    fn step(&mut self, action: &Action) -> Result<Step<Obs>>;
}

/// Converts between an environment's own observation/action types and the erased ones.
trait Erase: Sized {
    fn erase(self) -> Obs;
    fn unerase(action: &Action) -> Result<Self>;
}

impl Erase for usize {
    fn erase(self) -> Obs {
        Obs::Index(self)
    }
    fn unerase(action: &Action) -> Result<usize> {
        match action {
            Action::Index(i) => Ok(*i),
            Action::Vector(_) => Err(Error::config("action", "must be an integer index")),
        }
    }
}

impl Erase for Vec<f32> {
    fn erase(self) -> Obs {
        Obs::Vector(self)
    }
    fn unerase(action: &Action) -> Result<Vec<f32>> {
        match action {
            Action::Vector(v) => Ok(v.clone()),
            Action::Index(_) => Err(Error::config("action", "must be an array of floats")),
        }
    }
}

struct Erased<E>(E);

impl<E> AnyEnv for Erased<E>
where
    E: Env + Send + Sync,
    E::Obs: Erase,
    E::Action: Erase,
{
    fn observation_space(&self) -> Space {
        self.0.observation_space()
    }
    fn action_space(&self) -> Space {
        self.0.action_space()
    }
    fn reset(&mut self, seed: Option<u64>) -> Obs {
        self.0.reset(seed).erase()
    }
    fn step(&mut self, action: &Action) -> Result<Step<Obs>> {
        let step = self.0.step(&E::Action::unerase(action)?)?;
        Ok(Step {
            obs: step.obs.erase(),
            reward: step.reward,
            terminated: step.terminated,
            truncated: step.truncated,
        })
    }
}

fn limited<E>(env: E, max_steps: Option<usize>, default: usize) -> Result<Box<dyn AnyEnv>>
where
    E: Env + Send + Sync + 'static,
    E::Obs: Erase,
    E::Action: Erase,
{
    Ok(Box::new(Erased(TimeLimit::new(env, max_steps.unwrap_or(default))?)))
}

/// The environment `id` names, built with `options`; an unknown id, or a design given for
/// another robot than the serpent, is refused.
pub fn make(id: &str, options: &MakeOptions) -> Result<Box<dyn AnyEnv>> {
    if options.design.is_some() && id != "snakelab/Serpent-v0" {
        return Err(Error::config("design", format!("only snakelab/Serpent-v0 has one, not {id}")));
    }
    let (seed, max_steps) = (options.seed, options.max_steps);
    match id {
        "snakelab/Maze-v0" => {
            let config: MazeConfig = options.env_config()?;
            let env = MazeEnv::new(Maze::paper_repaired(), config)?;
            limited(env, max_steps, MazeLabConfig::default().max_steps)
        }
        "snakelab/LightSnake-v0" => {
            let config: LightSnakeConfig = options.env_config()?;
            let env = LightSnakeEnv::new(config, seed)?;
            limited(env, max_steps, LightSnakeLabConfig::default().trial_decisions())
        }
        "snakelab/SnakeGame-v0" => {
            let config: SnakeConfig = options.env_config()?;
            let env: SnakeEnv<StateBits> = SnakeEnv::new(config, seed)?;
            // The game truncates itself on hunger; the limit only bounds an endless loop.
            limited(env, max_steps, crate::env::MAX_EPISODE_STEPS)
        }
        "snakelab/Crawler-v0" => {
            let config: CrawlerConfig = options.env_config()?;
            limited(Crawler::new(config)?, max_steps, crawler::EPISODE_STEPS)
        }
        "snakelab/Serpent-v0" => {
            let config: SerpentConfig = options.env_config()?;
            let steps = config.episode_steps;
            let design = options.design.as_deref().unwrap_or(&DEFAULT_DESIGN);
            limited(SerpentEnv::new(config, design)?, max_steps, steps)
        }
        "snakelab/CartPole-v0" => limited(CartPole::new(seed), max_steps, cartpole::EPISODE_STEPS),
        "snakelab/Pendulum-v0" => limited(Pendulum::new(seed), max_steps, pendulum::EPISODE_STEPS),
        other => {
            Err(Error::config("id", format!("unknown environment '{other}' (known: {IDS:?})")))
        }
    }
}
