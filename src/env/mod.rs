//! Environments with Gymnasium's contract: `reset(seed)`, `step(action)` returning
//! obs/reward/terminated/truncated, and spaces. Time limits are the [`TimeLimit`] wrapper.

pub mod cartpole;
pub mod crawler;
pub mod light_snake;
pub mod maze;
pub mod maze_robot;
pub mod pendulum;
pub mod serpent;
pub mod snake_arena;
pub mod snake_endless;
pub mod snake_game;
pub mod tabular;

use crate::error::{Error, Result};
use crate::space::Space;

/// What one `step` returns.
#[derive(Clone, Debug, PartialEq)]
pub struct Step<O> {
    pub obs: O,
    pub reward: f64,
    /// The task ended inside the MDP (goal reached, robot died): do not bootstrap.
    pub terminated: bool,
    /// The episode was cut from outside (time limit, divergence): bootstrap from `obs`.
    pub truncated: bool,
}

pub trait Env {
    type Obs: Clone;
    type Action: Clone;

    fn observation_space(&self) -> Space;
    fn action_space(&self) -> Space;
    /// Starts an episode. `Some(seed)` reseeds the environment's own generator first.
    fn reset(&mut self, seed: Option<u64>) -> Self::Obs;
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
#[derive(Clone, Debug)]
pub struct TimeLimit<E> {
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

    pub fn max_steps(&self) -> usize {
        self.max_steps
    }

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
