//! Gymnasium's `CartPole-v1`: balance a pole on a cart by pushing it left (0) or right (1).
//! Same constants, Euler integration, termination (|x| > 2.4 or |θ| > 12°) and reward (+1 per
//! step, including the one that ends the episode); state f64, observation
//! `[x, ẋ, θ, θ̇]` f32. [`CartPole::v1`] adds the registered 500-step time limit.

use crate::env::{Env, Step, TimeLimit};
use crate::error::{Error, Result};
use crate::rng::Rng;
use crate::space::Space;

/// Gravity, m/s².
pub const GRAVITY: f64 = 9.8;
/// Mass of the cart, kg.
pub const MASS_CART: f64 = 1.0;
/// Mass of the pole, kg.
pub const MASS_POLE: f64 = 0.1;
/// Half the pole's length, as Gymnasium's `length`.
pub const HALF_LENGTH: f64 = 0.5;
/// Magnitude of the push either action applies, N.
pub const FORCE: f64 = 10.0;
/// Seconds per step (Euler integration).
pub const TAU: f64 = 0.02;
/// Pole angle beyond which the episode terminates, rad (12°).
pub const THETA_LIMIT: f64 = 12.0 * 2.0 * std::f64::consts::PI / 360.0;
/// Cart position beyond which the episode terminates, m.
pub const X_LIMIT: f64 = 2.4;
/// Gymnasium's registered `max_episode_steps` for v1.
pub const EPISODE_STEPS: usize = 500;

/// Gymnasium's `CartPole-v1`: push the cart left (0) or right (1) to keep the pole up; +1 per step.
#[derive(Clone, Debug)]
pub struct CartPole {
    state: [f64; 4],
    done: bool,
    rng: Rng,
}

impl CartPole {
    /// A cart-pole whose generator (for the start state) is seeded with `seed`.
    pub fn new(seed: u64) -> CartPole {
        CartPole { state: [0.0; 4], done: true, rng: Rng::seed(seed) }
    }

    /// `CartPole-v1` as registered: with its 500-step time limit.
    pub fn v1(seed: u64) -> TimeLimit<CartPole> {
        TimeLimit::new(CartPole::new(seed), EPISODE_STEPS)
            .unwrap_or_else(|_| unreachable!("EPISODE_STEPS is positive"))
    }

    /// `[x, ẋ, θ, θ̇]`, θ = 0 upright.
    pub fn state(&self) -> [f64; 4] {
        self.state
    }

    /// Puts the cart at `[x, ẋ, θ, θ̇]` and starts an episode from there.
    pub fn set_state(&mut self, state: [f64; 4]) {
        self.state = state;
        self.done = false;
    }

    fn obs(&self) -> Vec<f32> {
        self.state.iter().map(|&v| v as f32).collect()
    }

    /// The generator the next unseeded `reset` draws the start state from (a lab snapshot
    /// stores it, so a resumed run starts the same episodes).
    pub fn rng(&self) -> &Rng {
        &self.rng
    }

    /// Replaces the generator [`CartPole::rng`] returns.
    pub fn set_rng(&mut self, rng: Rng) {
        self.rng = rng;
    }
}

impl Env for CartPole {
    type Obs = Vec<f32>;
    type Action = usize;

    fn observation_space(&self) -> Space {
        let high = [X_LIMIT as f32 * 2.0, f32::MAX, THETA_LIMIT as f32 * 2.0, f32::MAX];
        Space::Box { low: high.iter().map(|h| -h).collect(), high: high.to_vec() }
    }

    fn action_space(&self) -> Space {
        Space::Discrete { n: 2 }
    }

    fn reset(&mut self, seed: Option<u64>) -> Vec<f32> {
        if let Some(seed) = seed {
            self.rng = Rng::seed(seed);
        }
        for s in &mut self.state {
            *s = 0.1 * self.rng.unit_f64() - 0.05;
        }
        self.done = false;
        self.obs()
    }

    fn step(&mut self, &action: &usize) -> Result<Step<Vec<f32>>> {
        if action > 1 {
            return Err(Error::InvalidAction(format!(
                "cart-pole actions are 0 (push left) and 1 (push right), got {action}"
            )));
        }
        if self.done {
            return Err(Error::EpisodeOver);
        }
        let [x, x_dot, theta, theta_dot] = self.state;
        let force = if action == 1 { FORCE } else { -FORCE };
        let (cos, sin) = (libm::cos(theta), libm::sin(theta));
        let total_mass = MASS_CART + MASS_POLE;
        let pole_mass_length = MASS_POLE * HALF_LENGTH;
        let temp = (force + pole_mass_length * theta_dot * theta_dot * sin) / total_mass;
        let theta_acc = (GRAVITY * sin - cos * temp)
            / (HALF_LENGTH * (4.0 / 3.0 - MASS_POLE * cos * cos / total_mass));
        let x_acc = temp - pole_mass_length * theta_acc * cos / total_mass;
        self.state = [
            x + TAU * x_dot,
            x_dot + TAU * x_acc,
            theta + TAU * theta_dot,
            theta_dot + TAU * theta_acc,
        ];
        let [x, _, theta, _] = self.state;
        self.done =
            !(-X_LIMIT..=X_LIMIT).contains(&x) || !(-THETA_LIMIT..=THETA_LIMIT).contains(&theta);
        Ok(Step { obs: self.obs(), reward: 1.0, terminated: self.done, truncated: false })
    }
}
