//! Gymnasium's `Pendulum-v1`: swing a pendulum up and hold it, with a torque in `[-2, 2]`.
//! Same constants, integration and reward; the state is f64 as in Gymnasium's numpy, the
//! observation `[cos θ, sin θ, θ̇]` f32. It never terminates; [`Pendulum::v1`] wraps it in the
//! registered 200-step time limit.

use crate::env::{Env, Step, TimeLimit};
use crate::error::{Error, Result};
use crate::rng::Rng;
use crate::space::Space;

/// Largest angular speed, rad/s (clipped).
pub const MAX_SPEED: f64 = 8.0;
/// Largest torque, N·m (actions are clipped to it).
pub const MAX_TORQUE: f64 = 2.0;
/// Seconds per step.
pub const DT: f64 = 0.05;
/// Gravity, m/s².
pub const G: f64 = 10.0;
/// Mass of the bob, kg.
pub const MASS: f64 = 1.0;
/// Length of the rod, m.
pub const LENGTH: f64 = 1.0;
/// Gymnasium's registered `max_episode_steps`.
pub const EPISODE_STEPS: usize = 200;

/// Gymnasium's `Pendulum-v1`: swing a pendulum up and hold it with a torque in ±[`MAX_TORQUE`].
#[derive(Clone, Debug)]
pub struct Pendulum {
    theta: f64,
    theta_dot: f64,
    last_torque: f64,
    rng: Rng,
}

impl Pendulum {
    /// A pendulum whose generator (for the start state) is seeded with `seed`.
    pub fn new(seed: u64) -> Pendulum {
        Pendulum {
            theta: std::f64::consts::PI,
            theta_dot: 0.0,
            last_torque: 0.0,
            rng: Rng::seed(seed),
        }
    }

    /// `Pendulum-v1` as registered: with its 200-step time limit.
    pub fn v1(seed: u64) -> TimeLimit<Pendulum> {
        TimeLimit::new(Pendulum::new(seed), EPISODE_STEPS)
            .unwrap_or_else(|_| unreachable!("EPISODE_STEPS is positive"))
    }

    /// `(θ, θ̇)`, θ = 0 upright.
    pub fn state(&self) -> (f64, f64) {
        (self.theta, self.theta_dot)
    }

    /// Puts the pendulum at `(θ, θ̇)` (a drag on the page, a test's exact start).
    pub fn set_state(&mut self, theta: f64, theta_dot: f64) {
        self.theta = theta;
        self.theta_dot = theta_dot;
    }

    /// The torque the last step applied (after clipping).
    pub fn last_torque(&self) -> f64 {
        self.last_torque
    }

    fn obs(&self) -> Vec<f32> {
        vec![libm::cos(self.theta) as f32, libm::sin(self.theta) as f32, self.theta_dot as f32]
    }

    /// The generator the next unseeded `reset` draws the start state from (a lab snapshot
    /// stores it, so a resumed run starts the same episodes).
    pub fn rng(&self) -> &Rng {
        &self.rng
    }

    /// Replaces the generator [`Pendulum::rng`] returns.
    pub fn set_rng(&mut self, rng: Rng) {
        self.rng = rng;
    }
}

/// Angle wrapped into `[-π, π)`, as Gymnasium's `angle_normalize` (Python's `%` is Euclidean).
pub fn angle_normalize(x: f64) -> f64 {
    use std::f64::consts::{PI, TAU};
    (x + PI).rem_euclid(TAU) - PI
}

impl Env for Pendulum {
    type Obs = Vec<f32>;
    type Action = Vec<f32>;

    fn observation_space(&self) -> Space {
        Space::Box {
            low: vec![-1.0, -1.0, -MAX_SPEED as f32],
            high: vec![1.0, 1.0, MAX_SPEED as f32],
        }
    }

    fn action_space(&self) -> Space {
        Space::Box { low: vec![-MAX_TORQUE as f32], high: vec![MAX_TORQUE as f32] }
    }

    fn reset(&mut self, seed: Option<u64>) -> Vec<f32> {
        if let Some(seed) = seed {
            self.rng = Rng::seed(seed);
        }
        self.theta = std::f64::consts::PI * (2.0 * self.rng.unit_f64() - 1.0);
        self.theta_dot = 2.0 * self.rng.unit_f64() - 1.0;
        self.last_torque = 0.0;
        self.obs()
    }

    fn step(&mut self, action: &Vec<f32>) -> Result<Step<Vec<f32>>> {
        if action.len() != 1 {
            return Err(Error::ShapeMismatch {
                what: "pendulum action",
                expected: "1 torque".into(),
                got: format!("{} numbers", action.len()),
            });
        }
        if !action[0].is_finite() {
            return Err(Error::InvalidAction(format!(
                "torque must be a finite number, got {}",
                action[0]
            )));
        }
        let u = (action[0] as f64).clamp(-MAX_TORQUE, MAX_TORQUE);
        let (th, thdot) = (self.theta, self.theta_dot);
        let cost = angle_normalize(th).powi(2) + 0.1 * thdot * thdot + 0.001 * u * u;
        let new_thdot = (thdot
            + (3.0 * G / (2.0 * LENGTH) * libm::sin(th) + 3.0 / (MASS * LENGTH * LENGTH) * u) * DT)
            .clamp(-MAX_SPEED, MAX_SPEED);
        self.theta = th + new_thdot * DT;
        self.theta_dot = new_thdot;
        self.last_torque = u;
        Ok(Step { obs: self.obs(), reward: -cost, terminated: false, truncated: false })
    }
}
