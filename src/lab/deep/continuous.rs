//! The continuous-action tasks' environments (Pendulum, the crawler) behind one type, so each
//! continuous learner's trainer is compiled once for both tasks rather than once per task and
//! learner: every `DeepLab` method is instantiated per session variant, and with SAC and CrossQ
//! on two tasks that doubling cost the wasm package about 40 KB gzipped. The environment's own
//! step stays out of line (`#[inline(never)]`), so it too exists once, whichever learner calls it.

use super::trainer::Measured;
use crate::env::crawler::Crawler;
use crate::env::pendulum::{self, Pendulum};
use crate::env::{Env, Step, TimeLimit};
use crate::error::Result;
use crate::rng::Rng;
use crate::space::Space;

/// Pendulum or the crawler, each under its episode limit.
#[derive(Debug)]
pub(super) enum ContinuousEnv {
    /// Gymnasium's `Pendulum-v1`.
    Pendulum(TimeLimit<Pendulum>),
    /// The six-module crawler of \[2\] (boxed: its world is far larger than the pendulum).
    Crawler(Box<TimeLimit<Crawler>>),
}

impl ContinuousEnv {
    /// The crawler underneath, if this is the crawler task.
    pub(super) fn crawler(&self) -> Option<&Crawler> {
        match self {
            ContinuousEnv::Crawler(e) => Some(&e.inner),
            ContinuousEnv::Pendulum(_) => None,
        }
    }

    /// The crawler underneath, mutably, if this is the crawler task.
    pub(super) fn crawler_mut(&mut self) -> Option<&mut TimeLimit<Crawler>> {
        match self {
            ContinuousEnv::Crawler(e) => Some(e),
            ContinuousEnv::Pendulum(_) => None,
        }
    }

    /// The physical state, for drawing: Pendulum's `[θ, θ̇, torque]` (θ in `[-π, π)`, 0
    /// upright), the crawler's joint angles.
    pub(super) fn state(&self) -> Vec<f64> {
        match self {
            ContinuousEnv::Pendulum(e) => {
                let (th, thdot) = e.inner.state();
                vec![pendulum::angle_normalize(th), thdot, e.inner.last_torque()]
            }
            ContinuousEnv::Crawler(e) => e.inner.joint_angles().iter().map(|&a| a as f64).collect(),
        }
    }
}

impl Env for ContinuousEnv {
    type Obs = Vec<f32>;
    type Action = Vec<f32>;

    fn observation_space(&self) -> Space {
        match self {
            ContinuousEnv::Pendulum(e) => e.observation_space(),
            ContinuousEnv::Crawler(e) => e.observation_space(),
        }
    }

    fn action_space(&self) -> Space {
        match self {
            ContinuousEnv::Pendulum(e) => e.action_space(),
            ContinuousEnv::Crawler(e) => e.action_space(),
        }
    }

    #[inline(never)]
    fn reset(&mut self, seed: Option<u64>) -> Vec<f32> {
        match self {
            ContinuousEnv::Pendulum(e) => e.reset(seed),
            ContinuousEnv::Crawler(e) => e.reset(seed),
        }
    }

    #[inline(never)]
    fn step(&mut self, action: &Vec<f32>) -> Result<Step<Vec<f32>>> {
        match self {
            ContinuousEnv::Pendulum(e) => e.step(action),
            ContinuousEnv::Crawler(e) => e.step(action),
        }
    }
}

impl Measured for ContinuousEnv {
    fn episode_distance(&self) -> Option<f64> {
        match self {
            ContinuousEnv::Pendulum(e) => e.episode_distance(),
            ContinuousEnv::Crawler(e) => e.episode_distance(),
        }
    }

    fn start_rng(&self) -> Option<Rng> {
        match self {
            ContinuousEnv::Pendulum(e) => e.start_rng(),
            ContinuousEnv::Crawler(e) => e.start_rng(),
        }
    }

    fn set_start_rng(&mut self, rng: Rng) {
        match self {
            ContinuousEnv::Pendulum(e) => e.set_start_rng(rng),
            ContinuousEnv::Crawler(e) => e.set_start_rng(rng),
        }
    }
}
