//! CrossQ's learning state for a lab snapshot: the actor and both critics with their
//! optimisers, the critics' batch-renormalisation running statistics, the temperature, the
//! replay buffer, both generators and the counters (the settings come from the lab's config,
//! so a restore starts from an agent built from it). There are no target networks to save.

use serde::{Deserialize, Serialize};

use super::CrossQ;
use super::nets::RenormCriticData;
use crate::agent::nstep::NStepState;
use crate::agent::replay::ReplayState;
use crate::agent::sac::SacStats;
use crate::error::{Error, Result};
use crate::nn::AdamState;
use crate::rng::Rng;
use crate::snapshot::{self, check_finite, copy_into};

/// What [`CrossQ::state`] takes and [`CrossQ::restore`] puts back.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CrossQState {
    /// The actor's parameters.
    #[serde(with = "snapshot::floats")]
    actor: Vec<f32>,
    /// Each critic's parameters and running statistics.
    critics: [RenormCriticData; 2],
    log_alpha: f32,
    opt_actor: AdamState,
    opt_critics: [AdamState; 2],
    opt_alpha: AdamState,
    buffer: ReplayState,
    /// Transitions waiting for their n-step return (left out when none wait).
    #[serde(default, skip_serializing_if = "NStepState::is_empty")]
    nstep: NStepState,
    rng_replay: Rng,
    rng_noise: Rng,
    steps: u64,
    updates: u64,
    since_train: usize,
    stats: SacStats,
}

impl CrossQ {
    /// The learning state, for a snapshot.
    pub fn state(&self) -> CrossQState {
        CrossQState {
            actor: self.actor.net().params().to_vec(),
            critics: [
                RenormCriticData::of(&self.critics[0]),
                RenormCriticData::of(&self.critics[1]),
            ],
            log_alpha: self.log_alpha,
            opt_actor: self.opt_actor.state(),
            opt_critics: [self.opt_critics[0].state(), self.opt_critics[1].state()],
            opt_alpha: self.opt_alpha.state(),
            buffer: self.buffer.state(),
            nstep: self.nstep.state(),
            rng_replay: self.rng_replay.clone(),
            rng_noise: self.rng_noise.clone(),
            steps: self.steps,
            updates: self.updates,
            since_train: self.since_train,
            stats: self.stats.clone(),
        }
    }

    /// Puts back a state [`CrossQ::state`] took from an agent built with this one's config and
    /// spaces: every vector must have this agent's lengths and be finite. On an error the agent
    /// may hold part of the state: restore into a fresh agent and drop it on failure.
    pub fn restore(&mut self, state: CrossQState) -> Result<()> {
        let CrossQState { actor, critics, log_alpha, buffer, nstep, .. } = state;
        check_finite("actor", &actor)?;
        check_finite("log alpha", &[log_alpha])?;
        snapshot::check_count("CrossQ steps", state.steps)?;
        snapshot::check_count("CrossQ updates", state.updates)?;
        if state.since_train >= self.config.train_freq {
            return Err(Error::Snapshot(format!(
                "{} steps since training, but CrossQ trains every {}",
                state.since_train, self.config.train_freq
            )));
        }
        copy_into("actor", self.actor.net_mut().params_mut(), &actor)?;
        for (own, saved) in self.critics.iter_mut().zip(&critics) {
            saved.load_into(own)?;
        }
        self.opt_actor.restore(&state.opt_actor)?;
        for (opt, saved) in self.opt_critics.iter_mut().zip(&state.opt_critics) {
            opt.restore(saved)?;
        }
        self.opt_alpha.restore(&state.opt_alpha)?;
        self.buffer.restore(buffer)?;
        self.nstep.restore(nstep)?;
        self.log_alpha = log_alpha;
        self.rng_replay = state.rng_replay;
        self.rng_noise = state.rng_noise;
        (self.steps, self.updates, self.since_train) =
            (state.steps, state.updates, state.since_train);
        self.stats = state.stats;
        Ok(())
    }
}
