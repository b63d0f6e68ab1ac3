//! N copies of one environment stepped together, as Gymnasium's vector environments: the JS
//! `EnvBatch` (one call per step of all N, observations in one flat buffer) and the Python
//! package's `SnakelabVecEnv` (stepped with the GIL released).

use super::{AnyEnv, Value, make};
use crate::env::Step;
use crate::error::{Error, Result};
use crate::memory;
use crate::space::Space;

/// Most environments one batch holds.
pub const MAX_BATCH: usize = 4096;

/// When a copy whose episode ended starts its next one (Gymnasium's `AutoresetMode`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Autoreset {
    /// In the step that ended it: that step's observation is the new episode's first (the JS
    /// `EnvBatch`).
    SameStep,
    /// On its next step, which ignores the action, returns the new episode's first observation
    /// with reward 0 and neither flag (the Python `SnakelabVecEnv`).
    NextStep,
}

/// What one batched step returns, flat, environment `i` at `i * obs_len ..`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct BatchStep {
    /// The observations after the step (an index observation as one float).
    pub obs: Vec<f32>,
    /// One reward per environment.
    pub rewards: Vec<f64>,
    /// 1 where the episode ended inside the MDP.
    pub terminated: Vec<u8>,
    /// 1 where the time limit (or a divergence) cut the episode.
    pub truncated: Vec<u8>,
}

impl BatchStep {
    /// The steps laid out flat.
    pub fn flatten(steps: &[Step<Value>]) -> BatchStep {
        let mut out = BatchStep::default();
        for step in steps {
            step.obs.write(&mut out.obs);
            out.rewards.push(step.reward);
            out.terminated.push(step.terminated as u8);
            out.truncated.push(step.truncated as u8);
        }
        out
    }
}

/// `n` environments made from one name and config; environment `i` is made and reset with
/// `seed + i`.
///
/// ```
/// use snakelab::env::registry::{Autoreset, EnvBatch};
///
/// let mut batch = EnvBatch::new("pendulum", serde_json::Value::Null, 4, 0, Autoreset::SameStep)?;
/// assert_eq!(batch.reset_flat(9).len(), 4 * 3);
/// let step = batch.step_flat(&[0.5; 4])?;
/// assert_eq!((step.obs.len(), step.rewards.len()), (12, 4));
/// # Ok::<(), snakelab::Error>(())
/// ```
pub struct EnvBatch {
    envs: Vec<Box<dyn AnyEnv>>,
    /// Which copies ended in their last step and wait for their reset (`NextStep` only).
    ended: Vec<bool>,
    autoreset: Autoreset,
    obs_len: usize,
    action_len: usize,
    discrete_actions: bool,
}

impl EnvBatch {
    /// Refuses `n` of 0 or above [`MAX_BATCH`], and what [`make`] refuses.
    pub fn new(
        name: &str,
        config: serde_json::Value,
        n: usize,
        seed: u64,
        autoreset: Autoreset,
    ) -> Result<EnvBatch> {
        if n == 0 || n > MAX_BATCH {
            return Err(Error::config("n", format!("must be in [1, {MAX_BATCH}], got {n}")));
        }
        let first = make(name, config.clone(), seed)?;
        let (obs_len, action_len, discrete_actions) = match first.action_space() {
            Space::Discrete { .. } => (value_len(&first.observation_space()), 1, true),
            space => (value_len(&first.observation_space()), space.size(), false),
        };
        let bytes = memory::product("n", &[n as u64, obs_len as u64, memory::FLOAT_BYTES])?;
        memory::check(|| format!("{n} environments' observations"), bytes)?;
        let mut envs = vec![first];
        for i in 1..n {
            envs.push(make(name, config.clone(), seed.wrapping_add(i as u64))?);
        }
        Ok(EnvBatch {
            ended: vec![false; n],
            envs,
            autoreset,
            obs_len,
            action_len,
            discrete_actions,
        })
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

    /// Resets every environment, `i` with `seed + i` when a seed is given (otherwise each goes
    /// on from its generator); the first observations.
    pub fn reset(&mut self, seed: Option<u64>) -> Vec<Value> {
        self.ended.iter_mut().for_each(|e| *e = false);
        let seeds = (0..).map(|i: u64| seed.map(|s| s.wrapping_add(i)));
        self.envs.iter_mut().zip(seeds).map(|(env, seed)| env.reset(seed)).collect()
    }

    /// [`EnvBatch::reset`] with a seed, the observations flat.
    pub fn reset_flat(&mut self, seed: u64) -> Vec<f32> {
        let mut obs = Vec::with_capacity(self.envs.len() * self.obs_len);
        self.reset(Some(seed)).iter().for_each(|v| v.write(&mut obs));
        obs
    }

    /// Steps every environment with its action, one per environment, resetting ended ones as
    /// the batch's [`Autoreset`] says. Every action is checked against the action space before
    /// any environment moves, so a bad one leaves the whole batch as it was (an environment's
    /// own refusal, such as the serpent's for a torque beyond ±1, still comes from its step).
    pub fn step(&mut self, actions: &[Value]) -> Result<Vec<Step<Value>>> {
        if actions.len() != self.envs.len() {
            return Err(Error::ShapeMismatch {
                what: "batch actions",
                expected: format!("{} actions", self.envs.len()),
                got: format!("{} actions", actions.len()),
            });
        }
        let space = self.envs[0].action_space();
        for (i, action) in actions.iter().enumerate() {
            check_action(&space, i, action)?;
        }
        self.step_checked(actions)
    }

    /// [`EnvBatch::step`] with actions already checked against the action space, one per
    /// environment.
    fn step_checked(&mut self, actions: &[Value]) -> Result<Vec<Step<Value>>> {
        let mut out = Vec::with_capacity(self.envs.len());
        for ((env, action), ended) in self.envs.iter_mut().zip(actions).zip(&mut self.ended) {
            if *ended {
                *ended = false;
                let obs = env.reset(None);
                out.push(Step { obs, reward: 0.0, terminated: false, truncated: false });
                continue;
            }
            let mut step = env.step(action)?;
            if step.terminated || step.truncated {
                match self.autoreset {
                    Autoreset::SameStep => step.obs = env.reset(None),
                    Autoreset::NextStep => *ended = true,
                }
            }
            out.push(step);
        }
        Ok(out)
    }

    /// [`EnvBatch::step`] with the actions flat (`len() * action_len()` numbers; an index
    /// action as an integral number) and the result flat.
    pub fn step_flat(&mut self, actions: &[f64]) -> Result<BatchStep> {
        let want = self.envs.len() * self.action_len;
        if actions.len() != want {
            return Err(Error::ShapeMismatch {
                what: "batch actions",
                expected: format!("{want} numbers ({} per environment)", self.action_len),
                got: format!("{} numbers", actions.len()),
            });
        }
        let space = self.envs[0].action_space();
        let actions = actions
            .chunks(self.action_len)
            .enumerate()
            .map(|(i, action)| self.action_value(&space, i, action))
            .collect::<Result<Vec<_>>>()?;
        // `action_value` checked each one as it read it.
        Ok(BatchStep::flatten(&self.step_checked(&actions)?))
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

/// Refuses environment `i`'s action when it is not of `space`'s kind and size: an index below
/// `n`, or as many finite floats as the box has dimensions.
fn check_action(space: &Space, i: usize, action: &Value) -> Result<()> {
    let why = match (space, action) {
        (Space::Discrete { n }, Value::Index(a)) if a >= n => {
            format!("{a} is not an integer in 0..{n}")
        }
        (Space::Box { low, .. }, Value::Vector(v)) if v.len() != low.len() => {
            format!("holds {} numbers, not {}", v.len(), low.len())
        }
        (Space::Box { .. }, Value::Vector(v)) if v.iter().any(|x| !x.is_finite()) => {
            "holds a number that is not finite".to_string()
        }
        (Space::Discrete { .. }, Value::Index(_)) | (Space::Box { .. }, Value::Vector(_)) => {
            return Ok(());
        }
        (Space::Discrete { .. }, Value::Vector(_)) => "must be an integer index".to_string(),
        (Space::Box { .. }, Value::Index(_)) => "must be an array of floats".to_string(),
    };
    Err(Error::InvalidAction(format!("`actions[{i}]`: {why}")))
}

/// Floats one value of `space` takes in a flat buffer.
fn value_len(space: &Space) -> usize {
    match space {
        Space::Discrete { .. } => 1,
        Space::Box { low, .. } => low.len(),
    }
}
