//! Environments with Gymnasium's contract: `reset(seed)`, `step(action)` returning
//! obs/reward/terminated/truncated, and spaces. Time limits are the [`TimeLimit`] wrapper.

pub mod cartpole;
pub mod crawler;
pub mod light_snake;
pub mod maze;
pub mod pendulum;
pub mod registry;
pub mod serpent;
pub mod snake;
pub mod tabular;

use crate::error::{Error, Result};
use crate::space::Space;

/// What one `step` returns.
///
/// ```
/// use snakelab::{CartPole, Env, Step};
///
/// let mut env = CartPole::new(0);
/// env.reset(Some(1));
/// let Step { obs, reward, terminated, truncated } = env.step(&1)?;
/// assert_eq!((obs.len(), reward), (4, 1.0));
/// assert!(!terminated && !truncated);
/// # Ok::<(), snakelab::Error>(())
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Step<O> {
    /// The observation after the step.
    pub obs: O,
    /// The reward for the step.
    pub reward: f64,
    /// The task ended inside the MDP (goal reached, robot died): do not bootstrap.
    pub terminated: bool,
    /// The episode was cut from outside (time limit, divergence): bootstrap from `obs`.
    pub truncated: bool,
}

/// An environment with Gymnasium's contract. Learners ([`crate::agent::Runner`]) and labs drive
/// every robot through it.
///
/// ```
/// use snakelab::{Env, Space, SnakeConfig, SnakeEnv};
///
/// let mut env: SnakeEnv = SnakeEnv::new(SnakeConfig::square(8), 7)?;
/// assert_eq!(env.action_space(), Space::Discrete { n: 3 });
/// let mut state = env.reset(None);
/// for _ in 0..1000 {
///     let step = env.step(&0)?; // straight on until the wall
///     state = step.obs;
///     if step.terminated || step.truncated {
///         break;
///     }
/// }
/// assert!(env.game().is_over());
/// # let _ = state;
/// # Ok::<(), snakelab::Error>(())
/// ```
pub trait Env {
    /// What the agent observes.
    type Obs: Clone;
    /// What the agent does.
    type Action: Clone;

    /// The set observations come from.
    fn observation_space(&self) -> Space;
    /// The set actions must come from.
    fn action_space(&self) -> Space;
    /// Starts an episode. `Some(seed)` reseeds the environment's own generator first.
    fn reset(&mut self, seed: Option<u64>) -> Self::Obs;
    /// Advances one step. Errors on an action outside the action space, or after the episode
    /// ended ([`Error::EpisodeOver`]) until the next `reset`.
    fn step(&mut self, action: &Self::Action) -> Result<Step<Self::Obs>>;
}

/// The longest episode any lab runs, in steps: long enough for every task's paper settings
/// (at most thousands), short enough that an episode's trail or a greedy rollout stays a few
/// megabytes.
pub const MAX_EPISODE_STEPS: usize = 1_000_000;

/// Refuses an episode length of 0 or above [`MAX_EPISODE_STEPS`] as `max_steps`.
pub fn check_max_steps(max_steps: usize) -> Result<()> {
    if max_steps == 0 {
        return Err(Error::config("max_steps", "must be at least 1"));
    }
    if max_steps > MAX_EPISODE_STEPS {
        return Err(Error::config(
            "max_steps",
            format!("must be at most {MAX_EPISODE_STEPS}, got {max_steps}"),
        ));
    }
    Ok(())
}

/// Truncates episodes after `max_steps` steps, as Gymnasium's `TimeLimit` wrapper does.
///
/// ```
/// use snakelab::{Env, Pendulum, TimeLimit};
///
/// let mut env = TimeLimit::new(Pendulum::new(0), 3)?;
/// env.reset(Some(0));
/// let last = (0..3).map(|_| env.step(&vec![0.0])).last().unwrap()?;
/// assert!(last.truncated && !last.terminated);
/// assert!(env.step(&vec![0.0]).is_err()); // ended: reset first
/// # Ok::<(), snakelab::Error>(())
/// ```
#[derive(Clone, Debug)]
pub struct TimeLimit<E> {
    /// The wrapped environment.
    pub inner: E,
    max_steps: usize,
    elapsed: usize,
    ended: bool,
}

impl<E: Env> TimeLimit<E> {
    /// Refuses `max_steps` of 0 or above [`MAX_EPISODE_STEPS`].
    pub fn new(inner: E, max_steps: usize) -> Result<Self> {
        check_max_steps(max_steps)?;
        Ok(TimeLimit { inner, max_steps, elapsed: 0, ended: true })
    }

    /// Steps after which an episode is truncated.
    pub fn max_steps(&self) -> usize {
        self.max_steps
    }

    /// Steps taken in the current episode.
    pub fn elapsed(&self) -> usize {
        self.elapsed
    }
}

impl<E: Env> Env for TimeLimit<E> {
    type Obs = E::Obs;
    type Action = E::Action;

    fn observation_space(&self) -> Space {
        self.inner.observation_space()
    }

    fn action_space(&self) -> Space {
        self.inner.action_space()
    }

    fn reset(&mut self, seed: Option<u64>) -> Self::Obs {
        self.elapsed = 0;
        self.ended = false;
        self.inner.reset(seed)
    }

    fn step(&mut self, action: &Self::Action) -> Result<Step<Self::Obs>> {
        if self.ended {
            return Err(Error::EpisodeOver);
        }
        let mut step = self.inner.step(action)?;
        self.elapsed += 1;
        if self.elapsed >= self.max_steps && !step.terminated {
            step.truncated = true;
        }
        self.ended = step.terminated || step.truncated;
        Ok(step)
    }
}
