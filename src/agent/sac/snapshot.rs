//! SAC's learning state for a lab snapshot: every network with its optimiser, the temperature,
//! the replay buffer, both generators, gSDE's current noise and the counters (the settings come
//! from the lab's config, so a restore starts from an agent built from it).

use serde::{Deserialize, Serialize};

use super::{Sac, SacStats};
use crate::agent::nstep::NStepState;
use crate::agent::replay::ReplayState;
use crate::error::{Error, Result};
use crate::nn::AdamState;
use crate::rng::Rng;
use crate::snapshot::{self, check_finite, copy_into};

/// What [`Sac::state`] takes and [`Sac::restore`] puts back.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SacState {
    /// The actor's parameters.
    #[serde(with = "snapshot::floats")]
    actor: Vec<f32>,
    /// gSDE's log σ (empty without gSDE).
    #[serde(with = "snapshot::floats")]
    log_std: Vec<f32>,
    /// The critics' parameters, then the targets'.
    critics: [Net; 4],
    log_alpha: f32,
    opt_actor: AdamState,
    opt_log_std: AdamState,
    opt_critics: [AdamState; 2],
    opt_alpha: AdamState,
    buffer: ReplayState,
    /// Transitions waiting for their n-step return (left out when none wait, so a one-step
    /// learner's snapshot is as before).
    #[serde(default, skip_serializing_if = "NStepState::is_empty")]
    nstep: NStepState,
    rng_replay: Rng,
    rng_noise: Rng,
    #[serde(with = "snapshot::floats")]
    explore_noise: Vec<f32>,
    steps: u64,
    updates: u64,
    since_train: usize,
    stats: SacStats,
}

/// One network's parameters.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(transparent)]
struct Net(#[serde(with = "snapshot::floats")] Vec<f32>);

impl Sac {
    /// The learning state, for a snapshot.
    pub fn state(&self) -> SacState {
        let net = |c: &crate::nn::Critic| Net(c.net().params().to_vec());
        SacState {
            actor: self.actor.net().params().to_vec(),
            log_std: self.actor.log_std().map(<[f32]>::to_vec).unwrap_or_default(),
            critics: [
                net(&self.critics[0]),
                net(&self.critics[1]),
                net(&self.targets[0]),
                net(&self.targets[1]),
            ],
            log_alpha: self.log_alpha,
            opt_actor: self.opt_actor.state(),
            opt_log_std: self.opt_log_std.state(),
            opt_critics: [self.opt_critics[0].state(), self.opt_critics[1].state()],
            opt_alpha: self.opt_alpha.state(),
            buffer: self.buffer.state(),
            nstep: self.nstep.state(),
            rng_replay: self.rng_replay.clone(),
            rng_noise: self.rng_noise.clone(),
            explore_noise: self.explore_noise.clone(),
            steps: self.steps,
            updates: self.updates,
            since_train: self.since_train,
            stats: self.stats.clone(),
        }
    }

    /// Puts back a state [`Sac::state`] took from an agent built with this one's config and
    /// spaces: every vector must have this agent's lengths and be finite. On an error the agent
    /// may hold part of the state: restore into a fresh agent and drop it on failure.
    pub fn restore(&mut self, state: SacState) -> Result<()> {
        let SacState { actor, log_std, critics, log_alpha, buffer, nstep, explore_noise, .. } =
            state;
        check_finite("actor", &actor)?;
        check_finite("gSDE log std", &log_std)?;
        check_finite("gSDE noise", &explore_noise)?;
        check_finite("log alpha", &[log_alpha])?;
        snapshot::check_count("SAC steps", state.steps)?;
        snapshot::check_count("SAC updates", state.updates)?;
        if state.since_train >= self.config.train_freq {
            return Err(Error::Snapshot(format!(
                "{} steps since training, but SAC trains every {}",
                state.since_train, self.config.train_freq
            )));
        }
        copy_into("actor", self.actor.net_mut().params_mut(), &actor)?;
        match self.actor.log_std_mut() {
            Some(own) => copy_into("gSDE log std", own, &log_std)?,
            None => copy_into("gSDE log std", &mut [], &log_std)?,
        }
        if !(explore_noise.is_empty() || explore_noise.len() == log_std.len()) {
            return Err(Error::ShapeMismatch {
                what: "gSDE noise",
                expected: format!("0 or {} numbers", log_std.len()),
                got: format!("{} numbers", explore_noise.len()),
            });
        }
        let own = self.critics.iter_mut().chain(self.targets.iter_mut());
        for (c, Net(params)) in own.zip(&critics) {
            check_finite("critic", params)?;
            copy_into("critic", c.net_mut().params_mut(), params)?;
        }
        self.opt_actor.restore(&state.opt_actor)?;
        self.opt_log_std.restore(&state.opt_log_std)?;
        for (opt, saved) in self.opt_critics.iter_mut().zip(&state.opt_critics) {
            opt.restore(saved)?;
        }
        self.opt_alpha.restore(&state.opt_alpha)?;
        self.buffer.restore(buffer)?;
        self.nstep.restore(nstep)?;
        self.log_alpha = log_alpha;
        self.explore_noise = explore_noise;
        self.rng_replay = state.rng_replay;
        self.rng_noise = state.rng_noise;
        (self.steps, self.updates, self.since_train) =
            (state.steps, state.updates, state.since_train);
        self.stats = state.stats;
        Ok(())
    }
}
