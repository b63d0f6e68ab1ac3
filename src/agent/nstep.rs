//! n-step returns for a replay learner: the last `n` transitions of an episode wait here, and
//! each leaves for the replay buffer as one transition from its first state to the state up to
//! `n` steps on, with the discounted sum of the rewards in between (`r₀ + γ·r₁ + … + γᵏ⁻¹·rₖ₋₁`)
//! and its horizon `k`, so the learner bootstraps with `γᵏ` (Sutton & Barto §7.1; Rainbow's and
//! SB3-contrib's n-step replay). At an episode's end every waiting transition leaves with the
//! steps that are left: after a termination none bootstraps, after a time limit each bootstraps
//! from the last state with its own shorter horizon. With `n = 1` a transition passes straight
//! through, as a one-step learner stores it.

use serde::{Deserialize, Serialize};

use crate::agent::replay::{ReplayBuffer, check_horizon};
use crate::error::{Error, Result};
use crate::snapshot;

/// The transitions waiting for their return, oldest first (see the module docs).
#[derive(Clone, Debug)]
pub struct NStep {
    n: usize,
    obs_dim: usize,
    act_dim: usize,
    /// `γ⁰, γ¹, …, γⁿ`, each the previous times γ in f32, so a one-step target's factor is γ.
    powers: Vec<f32>,
    /// Waiting rows' observations, `len × obs_dim`.
    obs: Vec<f32>,
    /// Waiting rows' actions, `len × act_dim`.
    actions: Vec<f32>,
    /// Waiting rows' rewards.
    rewards: Vec<f32>,
}

/// The waiting transitions as a lab snapshot stores them (empty with `n = 1` and at an
/// episode's boundary).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NStepState {
    /// `len × obs_dim` observations, oldest first.
    #[serde(with = "snapshot::floats")]
    pub obs: Vec<f32>,
    /// `len × act_dim` actions.
    #[serde(with = "snapshot::floats")]
    pub actions: Vec<f32>,
    /// `len` rewards.
    #[serde(with = "snapshot::floats")]
    pub rewards: Vec<f32>,
}

/// Refuses an `n_step` outside 1 to [`MAX_HORIZON`](crate::agent::replay::MAX_HORIZON), naming the field.
pub fn check_n_step(n: usize) -> Result<()> {
    check_horizon("n_step", n)
}

impl NStepState {
    /// True when no transition waits.
    pub fn is_empty(&self) -> bool {
        self.rewards.is_empty()
    }
}

impl NStep {
    /// Returns over `n` steps (1 to [`MAX_HORIZON`](crate::agent::replay::MAX_HORIZON)) with discount `gamma`.
    pub fn new(n: usize, gamma: f32, obs_dim: usize, act_dim: usize) -> Result<NStep> {
        check_n_step(n)?;
        let mut powers = vec![1.0f32; n + 1];
        for k in 1..=n {
            powers[k] = powers[k - 1] * gamma;
        }
        Ok(NStep {
            n,
            obs_dim,
            act_dim,
            powers,
            obs: Vec::new(),
            actions: Vec::new(),
            rewards: Vec::new(),
        })
    }

    /// `γᵏ` for a row of horizon `k` (1 to n): the factor on its bootstrapped value.
    pub fn discount(&self, horizon: usize) -> f32 {
        self.powers[horizon.min(self.n)]
    }

    /// Transitions waiting for their return.
    pub fn waiting(&self) -> usize {
        self.rewards.len()
    }

    /// Takes one transition (sizes already checked by the learner) and stores in `buffer` every
    /// transition whose return is now complete.
    #[allow(clippy::too_many_arguments)]
    pub fn push(
        &mut self,
        buffer: &mut ReplayBuffer,
        obs: &[f32],
        action: &[f32],
        reward: f32,
        next_obs: &[f32],
        terminated: bool,
        truncated: bool,
    ) -> Result<()> {
        if self.n == 1 {
            return buffer.push(obs, action, reward, next_obs, terminated);
        }
        self.obs.extend_from_slice(obs);
        self.actions.extend_from_slice(action);
        self.rewards.push(reward);
        if terminated || truncated {
            while self.waiting() > 0 {
                self.emit(buffer, next_obs, terminated)?;
            }
        } else if self.waiting() == self.n {
            self.emit(buffer, next_obs, false)?;
        }
        Ok(())
    }

    /// Stores the oldest waiting transition with the return of every waiting reward, ending at
    /// `next_obs`, and drops it.
    fn emit(
        &mut self,
        buffer: &mut ReplayBuffer,
        next_obs: &[f32],
        terminated: bool,
    ) -> Result<()> {
        let horizon = self.waiting();
        let mut ret = 0.0f32;
        for (r, g) in self.rewards.iter().zip(&self.powers) {
            ret += g * r;
        }
        let (o, a) = (self.obs_dim, self.act_dim);
        buffer.push_n(&self.obs[..o], &self.actions[..a], ret, next_obs, terminated, horizon)?;
        self.obs.drain(..o);
        self.actions.drain(..a);
        self.rewards.remove(0);
        Ok(())
    }

    /// The waiting transitions, for a snapshot.
    pub fn state(&self) -> NStepState {
        NStepState {
            obs: self.obs.clone(),
            actions: self.actions.clone(),
            rewards: self.rewards.clone(),
        }
    }

    /// Puts back what [`NStep::state`] took from a learner of these sizes and this `n`; refuses
    /// more than `n − 1` waiting rows (a full window has left), ragged rows or non-finite ones.
    pub fn restore(&mut self, state: NStepState) -> Result<()> {
        let NStepState { obs, actions, rewards } = state;
        let len = rewards.len();
        if len >= self.n {
            return Err(Error::Snapshot(format!(
                "{len} transitions wait for an n-step return, but at most {} can with n = {}",
                self.n - 1,
                self.n
            )));
        }
        snapshot::check_lengths(&[
            ("n-step observations", obs.len(), len * self.obs_dim),
            ("n-step actions", actions.len(), len * self.act_dim),
        ])?;
        for (what, values) in [
            ("n-step observations", &obs),
            ("n-step actions", &actions),
            ("n-step rewards", &rewards),
        ] {
            snapshot::check_finite(what, values)?;
        }
        (self.obs, self.actions, self.rewards) = (obs, actions, rewards);
        Ok(())
    }
}
