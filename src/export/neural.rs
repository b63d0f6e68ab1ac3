//! A learned network reduced to what a robot runs: the dense layers that the greedy action needs
//! and the head that turns their output into that action. The C ([`super::c_mlp`]) and ONNX
//! ([`super::onnx`]) writers both read this one description, and [`NeuralPolicy::act`] is the
//! reference they are tested against.

use crate::agent::crossq::CrossQ;
use crate::agent::sac::Sac;
use crate::error::{Error, Result};
use crate::nn::activation::Activation;
use crate::nn::dist::Gsde;
use crate::nn::mlp::Mlp;
use crate::nn::nets::{Actor, QNet, argmax};

/// How the last layer's outputs become the action.
#[derive(Clone, Debug, PartialEq)]
pub enum Head {
    /// SAC's deterministic action: `low + (tanh(clip(mean)) + 1) / 2 · (high − low)`, with the
    /// mean clipped to `±clip_mean` when `clip_mean > 0` (gSDE's hard tanh).
    Squashed {
        /// gSDE's bound on the mean (0 = none).
        clip_mean: f32,
        /// The action space's lower bounds, one per output.
        low: Vec<f32>,
        /// The action space's upper bounds, one per output.
        high: Vec<f32>,
    },
    /// DQN's greedy action: the first output with the highest Q-value.
    Argmax,
}

/// A network and its head, ready to be written out.
#[derive(Clone, Debug, PartialEq)]
pub struct NeuralPolicy {
    /// The task it was learned on (`pendulum`, `crawler`, `snake/grid`…), for the reader.
    pub task: String,
    /// The layers the action needs (for SAC only the mean half of the actor's last layer).
    pub net: Mlp,
    /// What the outputs mean.
    pub head: Head,
}

impl NeuralPolicy {
    /// SAC's actor with the action bounds of the agent's action space.
    pub fn from_sac(task: &str, sac: &Sac) -> Result<NeuralPolicy> {
        let (low, high) = sac.action_bounds();
        Self::from_actor(task, sac.actor(), low, high)
    }

    /// CrossQ's actor (SAC's Gaussian MLP) with the action bounds of the agent's action space.
    pub fn from_crossq(task: &str, crossq: &CrossQ) -> Result<NeuralPolicy> {
        let (low, high) = crossq.action_bounds();
        Self::from_actor(task, crossq.actor(), low, high)
    }

    /// An actor acting in the box `low..high`. The log σ half of a Gaussian head is dropped: the
    /// deterministic action never reads it.
    pub fn from_actor(
        task: &str,
        actor: &Actor,
        low: &[f32],
        high: &[f32],
    ) -> Result<NeuralPolicy> {
        let actions = actor.act_dim();
        if low.len() != actions || high.len() != actions {
            return Err(Error::ShapeMismatch {
                what: "action bounds",
                expected: actions.to_string(),
                got: format!("{} low, {} high", low.len(), high.len()),
            });
        }
        let mut data = actor.net().to_data();
        if let Some(last) = data.layers.last_mut()
            && last.outputs > actions
        {
            let keep: Vec<f32> = last
                .weight
                .chunks_exact(last.outputs)
                .flat_map(|row| row[..actions].iter().copied())
                .collect();
            last.weight = keep;
            last.bias.truncate(actions);
            last.outputs = actions;
        }
        Ok(NeuralPolicy {
            task: task.into(),
            net: Mlp::from_data(&data)?,
            head: Head::Squashed {
                clip_mean: actor.clip_mean(),
                low: low.to_vec(),
                high: high.to_vec(),
            },
        })
    }

    /// DQN's Q-network.
    pub fn from_q_net(task: &str, q: &QNet) -> NeuralPolicy {
        NeuralPolicy { task: task.into(), net: q.net().clone(), head: Head::Argmax }
    }

    /// The task as a C identifier (`snake/state-features` → `snake_state_features`): the prefix
    /// of everything a C header defines, and the ONNX graph's name.
    pub fn identifier(&self) -> String {
        self.task.chars().map(|c| if c.is_ascii_alphanumeric() { c } else { '_' }).collect()
    }

    /// Numbers per observation.
    pub fn inputs(&self) -> usize {
        self.net.inputs()
    }

    /// Numbers the action has: the action dimension, or 1 (the index) for [`Head::Argmax`].
    pub fn action_len(&self) -> usize {
        match self.head {
            Head::Squashed { .. } => self.net.outputs(),
            Head::Argmax => 1,
        }
    }

    /// The hidden layers' nonlinearity.
    pub fn activation(&self) -> Activation {
        self.net.activation()
    }

    /// Weights and biases in all.
    pub fn parameters(&self) -> usize {
        self.net.params().len()
    }

    /// The network's outputs for one observation (the means, or the Q-values).
    pub fn outputs(&self, obs: &[f32]) -> Result<Vec<f32>> {
        if obs.len() != self.inputs() {
            return Err(Error::ShapeMismatch {
                what: "observation",
                expected: self.inputs().to_string(),
                got: obs.len().to_string(),
            });
        }
        let mut tape = Default::default();
        Ok(self.net.forward(obs, 1, &mut tape).to_vec())
    }

    /// The action for one observation, computed as the learner computes its greedy action (the
    /// index as a float for [`Head::Argmax`]).
    pub fn act(&self, obs: &[f32]) -> Result<Vec<f32>> {
        let out = self.outputs(obs)?;
        Ok(self.head.apply(&out))
    }
}

impl Head {
    /// Turns the network's outputs into the action.
    pub fn apply(&self, out: &[f32]) -> Vec<f32> {
        match self {
            Head::Squashed { clip_mean, low, high } => out
                .iter()
                .zip(low.iter().zip(high))
                .map(|(&m, (&lo, &hi))| {
                    lo + 0.5 * (libm::tanhf(Gsde::clip(m, *clip_mean)) + 1.0) * (hi - lo)
                })
                .collect(),
            Head::Argmax => vec![argmax(out) as f32],
        }
    }
}
