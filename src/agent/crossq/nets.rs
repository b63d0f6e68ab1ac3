//! CrossQ's networks handed from one agent to another, as co-design's population hands its
//! networks to each design's individual learner (FEAR), and what the population is asked of
//! designs: the critics' value of the greedy policy.

use serde::{Deserialize, Serialize};

use super::CrossQ;
use crate::agent::checks::check_obs_rows;
use crate::error::{Error, Result};
use crate::nn::RenormCritic;
use crate::nn::Tape;
use crate::nn::batch_renorm::RenormState;
use crate::nn::nets::ActorData;
use crate::nn::renorm_critic::RenormCriticTape;
use crate::snapshot::{self, check_finite, copy_into};

/// One critic: its parameters, and each normalisation's running statistics (the input's first).
/// The statistics belong to the critic like its weights: the targets of the next step and the
/// actor's step read them.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RenormCriticData {
    /// Every parameter, in [`RenormCritic`]'s order.
    #[serde(with = "snapshot::floats")]
    pub params: Vec<f32>,
    /// Each normalisation's running statistics.
    pub norms: Vec<RenormState>,
}

impl RenormCriticData {
    /// A copy of `critic`.
    pub fn of(critic: &RenormCritic) -> RenormCriticData {
        RenormCriticData { params: critic.params().to_vec(), norms: critic.norm_states() }
    }

    /// Writes this into `critic` (same shapes, finite parameters), or changes nothing.
    pub(super) fn load_into(&self, critic: &mut RenormCritic) -> Result<()> {
        check_finite("critic", &self.params)?;
        let mut loaded = critic.clone();
        copy_into("critic", loaded.params_mut(), &self.params)?;
        loaded.restore_norms(&self.norms)?;
        *critic = loaded;
        Ok(())
    }
}

/// A CrossQ agent's networks and temperature, to start another agent from them. There are no
/// target networks.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CrossQNets {
    /// The policy.
    pub actor: ActorData,
    /// The twin critics with their running statistics.
    pub critics: [RenormCriticData; 2],
    /// `log α`, the temperature's logarithm.
    pub log_alpha: f32,
}

impl CrossQ {
    /// Numbers per observation.
    pub fn obs_dim(&self) -> usize {
        self.obs_dim
    }

    /// Numbers per action.
    pub fn act_dim(&self) -> usize {
        self.act_dim
    }

    /// A copy of the networks and temperature, for [`CrossQ::load_nets`] on another agent.
    pub fn nets(&self) -> CrossQNets {
        CrossQNets {
            actor: self.actor.to_data(),
            critics: [
                RenormCriticData::of(&self.critics[0]),
                RenormCriticData::of(&self.critics[1]),
            ],
            log_alpha: self.log_alpha,
        }
    }

    /// Takes over another agent's networks and temperature (same shapes); the optimisers
    /// restart, the replay buffer and counters are kept. On an error nothing changes.
    pub fn load_nets(&mut self, nets: &CrossQNets) -> Result<()> {
        if !nets.log_alpha.is_finite() {
            return Err(Error::PolicyFile(format!(
                "log_alpha is {}, not a finite number",
                nets.log_alpha
            )));
        }
        let mut critics = self.critics.clone();
        for (critic, data) in critics.iter_mut().zip(&nets.critics) {
            data.load_into(critic)?;
        }
        self.set_actor(&nets.actor)?;
        self.critics = critics;
        self.opt_critics =
            [self.adam(self.critics[0].params().len()), self.adam(self.critics[1].params().len())];
        self.opt_alpha = crate::nn::Adam::new(1, self.config.learning_rate as f32);
        self.log_alpha = nets.log_alpha;
        Ok(())
    }

    /// Stores transitions (in [`crate::agent::replay::ReplayBuffer::to_flat`]'s layout, actions
    /// in `[-1, 1]`) without learning from them.
    pub fn store_flat(&mut self, rows: &[f32]) -> Result<()> {
        self.buffer.extend_flat(rows)
    }

    /// `min(Q₁, Q₂)(s, tanh(mean(s)))` for each of the rows of `obs`, the critics in evaluation
    /// mode (their running statistics, which this leaves as they are): what the critics expect
    /// of the deterministic policy from those states.
    pub fn greedy_values(&self, obs: &[f32]) -> Result<Vec<f32>> {
        let b = check_obs_rows(obs, self.obs_dim)?;
        let mut actions = vec![0.0; b * self.act_dim];
        self.actor.deterministic(obs, b, &mut Tape::default(), &mut actions);
        let (mut t0, mut t1) = (RenormCriticTape::default(), RenormCriticTape::default());
        let q0 = self.critics[0].forward_eval(obs, &actions, b, &mut t0);
        let q1 = self.critics[1].forward_eval(obs, &actions, b, &mut t1);
        Ok(q0.iter().zip(q1).map(|(&a, &b)| if a <= b { a } else { b }).collect())
    }
}
