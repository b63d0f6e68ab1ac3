//! N copies of one environment stepped together, as Gymnasium's vector environments: actions in,
//! one flat buffer of observations out, so a caller across the wasm boundary pays one call per
//! step of all N instead of N.

use super::{AnyEnv, Value, make};
use crate::budget;
use crate::error::{Error, Result};
use crate::space::Space;

/// Most environments one batch holds.
pub const MAX_BATCH: usize = 4096;

/// What one batched step returns, flat, environment `i` at `i * obs_len ..`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct BatchStep {
    /// The observations after the step (an index observation as one float). An environment
    /// whose episode ended was reset in the same step: its slot holds the new episode's first
    /// observation (Gymnasium's same-step autoreset).
    pub obs: Vec<f32>,
    /// One reward per environment.
    pub rewards: Vec<f64>,
    /// 1 where the episode ended inside the MDP.
    pub terminated: Vec<u8>,
    /// 1 where the time limit (or a divergence) cut the episode.
    pub truncated: Vec<u8>,
}

/// `n` environments made from one name and config; environment `i` is reset with `seed + i`.
///
/// ```
/// use snakelab::lab::envs::EnvBatch;
///
/// let mut batch = EnvBatch::new("pendulum", serde_json::Value::Null, 4)?;
/// assert_eq!(batch.reset(9).len(), 4 * 3);
/// let step = batch.step(&[0.5; 4])?;
/// assert_eq!((step.obs.len(), step.rewards.len()), (12, 4));
/// # Ok::<(), snakelab::Error>(())
/// ```
pub struct EnvBatch {
    envs: Vec<Box<dyn AnyEnv>>,
    obs_len: usize,
    action_len: usize,
    discrete_actions: bool,
}

impl EnvBatch {
    /// Refuses `n` of 0 or above [`MAX_BATCH`], and what [`make`] refuses.
    pub fn new(name: &str, config: serde_json::Value, n: usize) -> Result<EnvBatch> {
        if n == 0 || n > MAX_BATCH {
            return Err(Error::config("n", format!("must be in [1, {MAX_BATCH}], got {n}")));
        }
        let first = make(name, config.clone())?;
        let (obs_len, action_len, discrete_actions) = match first.action_space() {
            Space::Discrete { .. } => (value_len(&first.observation_space()), 1, true),
            space => (value_len(&first.observation_space()), space.size(), false),
        };
        let bytes = budget::product("n", &[n as u64, obs_len as u64, budget::FLOAT_BYTES])?;
        budget::check(|| format!("{n} environments' observations"), bytes)?;
        let mut envs = vec![first];
        for _ in 1..n {
            envs.push(make(name, config.clone())?);
        }
        Ok(EnvBatch { envs, obs_len, action_len, discrete_actions })
    }

    /// Number of environments.
    pub fn len(&self) -> usize {
        self.envs.len()
    }

    /// Never: a batch holds at least one environment.
    pub fn is_empty(&self) -> bool {
        self.envs.is_empty()
    }

    /// Floats per environment in the observation buffer.
    pub fn obs_len(&self) -> usize {
        self.obs_len
    }

    /// Numbers per environment in the action buffer (1 for a discrete action).
    pub fn action_len(&self) -> usize {
        self.action_len
    }

    /// The first environment, whose spaces all share.
    pub fn first(&self) -> &dyn AnyEnv {
        self.envs[0].as_ref()
    }

    /// Environment `index`'s [`AnyEnv::render`]; the first one's when `index` is out of range.
    pub fn render(&self, index: usize) -> Vec<f32> {
        self.envs.get(index).unwrap_or(&self.envs[0]).render()
    }

    /// Resets every environment, `i` with `seed + i`; the first observations, flat.
    pub fn reset(&mut self, seed: u64) -> Vec<f32> {
        let mut obs = Vec::with_capacity(self.envs.len() * self.obs_len);
        for (i, env) in self.envs.iter_mut().enumerate() {
            env.reset(Some(seed.wrapping_add(i as u64))).write(&mut obs);
        }
        obs
    }

    /// Steps every environment with its slice of `actions` (`len() * action_len()` numbers; an
    /// index action as an integral number).
    pub fn step(&mut self, actions: &[f64]) -> Result<BatchStep> {
        let want = self.envs.len() * self.action_len;
        if actions.len() != want {
            return Err(Error::ShapeMismatch {
                what: "batch actions",
                expected: format!("{want} numbers ({} per environment)", self.action_len),
                got: format!("{} numbers", actions.len()),
            });
        }
        // Every action is read and checked before any environment moves, so a bad one leaves
        // the whole batch as it was (an environment's own refusal, such as the serpent's for a
        // torque beyond ±1, still comes from its step).
        let space = self.envs[0].action_space();
        let actions = actions
            .chunks(self.action_len)
            .enumerate()
            .map(|(i, action)| self.action_value(&space, i, action))
            .collect::<Result<Vec<_>>>()?;
        let n = self.envs.len();
        let mut out = BatchStep {
            obs: Vec::with_capacity(n * self.obs_len),
            rewards: Vec::with_capacity(n),
            terminated: Vec::with_capacity(n),
            truncated: Vec::with_capacity(n),
        };
        for (env, action) in self.envs.iter_mut().zip(&actions) {
            let step = env.step(action)?;
            let obs = if step.terminated || step.truncated { env.reset(None) } else { step.obs };
            obs.write(&mut out.obs);
            out.rewards.push(step.reward);
            out.terminated.push(step.terminated as u8);
            out.truncated.push(step.truncated as u8);
        }
        Ok(out)
    }

    /// Environment `i`'s action from its numbers: an index inside the discrete space, or
    /// finite floats. A refusal names the first offending number as `actions[k]`.
    fn action_value(&self, space: &Space, i: usize, action: &[f64]) -> Result<Value> {
        let at = |k: usize, why: String| {
            Error::InvalidAction(format!("`actions[{}]`: {why}", i * self.action_len + k))
        };
        if self.discrete_actions {
            let a = action[0];
            if !(a.is_finite() && a >= 0.0 && a.fract() == 0.0 && a < space.size() as f64) {
                return Err(at(0, format!("{a} is not an integer in 0..{}", space.size())));
            }
            Ok(Value::Index(a as usize))
        } else if let Some(k) = action.iter().position(|x| !x.is_finite()) {
            Err(at(k, format!("{} is not a finite number", action[k])))
        } else {
            Ok(Value::Vector(action.iter().map(|&x| x as f32).collect()))
        }
    }
}

/// Floats one value of `space` takes in a flat buffer.
fn value_len(space: &Space) -> usize {
    match space {
        Space::Discrete { .. } => 1,
        Space::Box { low, .. } => low.len(),
    }
}
