//! Every robot's environment behind one object chosen by name (or by its Gymnasium id, see
//! [`GYM_IDS`]), for callers that pick the robot at run time: the JS `Env` and `EnvBatch`
//! classes, the Python package's Gymnasium environments, the env goldens and the benchmarks. It
//! converts
//! and wraps, never changes what an environment does: observations and actions become
//! [`Value`]s, episodes are cut by the [`TimeLimit`](crate::env::TimeLimit) wrapper (`truncated`, never `terminated`),
//! and [`AnyEnv::render`] hands out the flat pose the page's views already draw, laid out as
//! [`render::render_records`] says.
//!
//! ```
//! use snakelab::env::registry::{self, Value};
//!
//! let mut env = registry::make("cartpole", serde_json::json!({ "max_steps": 3 }), 0)?;
//! let first = env.reset(Some(7));
//! assert!(env.observation_space().contains_vec(first.as_vector().unwrap()));
//! let last = (0..3).map(|_| env.step(&Value::Index(1))).last().unwrap()?;
//! assert!(last.truncated || last.terminated);
//! assert!(env.step(&Value::Index(1)).is_err()); // ended: reset first
//! # Ok::<(), snakelab::Error>(())
//! ```

pub mod batch;
mod named;
pub mod render;

pub use batch::{Autoreset, EnvBatch};
pub use named::{
    ClassicEnvConfig, CrawlerEnvConfig, DEFAULT_DESIGN, ENV_NAMES, GYM_IDS, LightSnakeEnvConfig,
    MazeEnvConfig, SerpentEnvConfig, SnakeEnvConfig, board, make, name_of_id,
};

use crate::env::Step;
use crate::error::{Error, Result};
use crate::space::Space;

/// An observation or an action: an index for a `Discrete` space, floats for a `Box`.
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    /// One of `0..n`.
    Index(usize),
    /// A point of a box.
    Vector(Vec<f32>),
}

impl Value {
    /// The floats of a box value; `None` for an index.
    pub fn as_vector(&self) -> Option<&[f32]> {
        match self {
            Value::Vector(v) => Some(v),
            Value::Index(_) => None,
        }
    }

    /// Appends the value to `out` as floats (an index as one float), as a batch lays them out.
    pub fn write(&self, out: &mut Vec<f32>) {
        match self {
            Value::Index(i) => out.push(*i as f32),
            Value::Vector(v) => out.extend_from_slice(v),
        }
    }
}

/// How an environment's own observation or action type becomes a [`Value`] and back.
pub trait Convert: Sized {
    /// Wraps the value.
    fn into_value(self) -> Value;
    /// Unwraps a value of the right kind; an error names the kind expected.
    fn from_value(value: &Value) -> Result<Self>;
}

impl Convert for usize {
    fn into_value(self) -> Value {
        Value::Index(self)
    }

    fn from_value(value: &Value) -> Result<Self> {
        match value {
            Value::Index(i) => Ok(*i),
            Value::Vector(_) => Err(Error::InvalidAction(
                "this environment's actions are integers (a Discrete space), got numbers".into(),
            )),
        }
    }
}

impl Convert for Vec<f32> {
    fn into_value(self) -> Value {
        Value::Vector(self)
    }

    fn from_value(value: &Value) -> Result<Self> {
        match value {
            Value::Vector(v) => Ok(v.clone()),
            Value::Index(_) => Err(Error::InvalidAction(
                "this environment's actions are arrays of numbers (a Box space), got an integer"
                    .into(),
            )),
        }
    }
}

/// One environment with Gymnasium's contract, whatever robot it drives. `step` before the first
/// `reset`, or after an episode ended, is [`Error::EpisodeOver`] until the next `reset`. `Send`
/// and `Sync`, so the Python package can step it with the GIL released.
pub trait AnyEnv: Send + Sync {
    /// The name it was made with (one of [`ENV_NAMES`]).
    fn name(&self) -> &'static str;
    /// The set observations come from.
    fn observation_space(&self) -> Space;
    /// The set actions must come from.
    fn action_space(&self) -> Space;
    /// Starts an episode; `Some(seed)` reseeds the environment first, `None` goes on from its
    /// generator (seeded 0 when the environment was made).
    fn reset(&mut self, seed: Option<u64>) -> Value;
    /// Advances one step.
    fn step(&mut self, action: &Value) -> Result<Step<Value>>;
    /// What the page's view of this robot draws now, flat, laid out as
    /// [`render::render_records`] says for [`AnyEnv::name`].
    fn render(&self) -> Vec<f32>;
    /// What the view draws behind the robot and never changes between steps, flat: for the
    /// maze `rows, cols`, then `rows × cols` cells row-major (0 open, 1 wall, 2 goal); empty for
    /// the others, whose render array holds all they draw.
    fn scene(&self) -> Vec<f32>;
    /// Steps taken in the running episode.
    fn elapsed(&self) -> usize;
    /// Steps after which the time limit truncates an episode.
    fn max_steps(&self) -> usize;
}
