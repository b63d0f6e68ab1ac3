//! A Snake learner's part of the Snake game lab's snapshot (see [`crate::snapshot`]): the
//! agent's learning state, the training env's generator, the history, the evaluations and the
//! step count. Taken between training episodes, where the map env holds nothing but its generator
//! (a reset draws the next game from it), so the restored learner trains on bit for bit.

use serde::{Deserialize, Serialize};

use super::{EpisodeRecord, Evaluation, Learner, OnMapEnv, SnakeAgent, SnakeDqn};
use crate::agent::dqn::DqnState;
use crate::agent::q_table::{QLearning, QLearningState};
use crate::error::{Error, Result};
use crate::lab::HistoryState;
use crate::rng::Rng;
use crate::snapshot::{check_count, check_finite};

/// An agent whose learning state a snapshot keeps.
pub trait Snapshotted {
    /// What is kept.
    type State: Serialize + serde::de::DeserializeOwned;
    /// The learning state, for a snapshot.
    fn state(&self) -> Self::State;
    /// Puts back a state [`Snapshotted::state`] took from an agent built with this config.
    fn restore(&mut self, state: Self::State) -> Result<()>;
}

impl Snapshotted for QLearning {
    type State = QLearningState;

    fn state(&self) -> QLearningState {
        QLearning::state(self)
    }

    fn restore(&mut self, state: QLearningState) -> Result<()> {
        QLearning::restore(self, state)
    }
}

impl Snapshotted for SnakeDqn {
    type State = DqnState;

    fn state(&self) -> DqnState {
        self.dqn.state()
    }

    fn restore(&mut self, state: DqnState) -> Result<()> {
        self.dqn.restore(state)
    }
}

/// One learner as a snapshot stores it.
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LearnerState<S> {
    agent: S,
    env_rng: Rng,
    history: HistoryState<EpisodeRecord>,
    evaluations: Vec<Evaluation>,
    steps_trained: u64,
}

impl<A: SnakeAgent + Snapshotted, E: OnMapEnv<Obs = A::Obs>> Learner<A, E>
where
    E::Obs: Clone,
{
    /// True between training episodes, where [`Learner::state`] can be taken.
    pub fn at_episode_boundary(&self) -> bool {
        !self.runner.in_episode()
    }

    /// Up to `steps` training steps, stopping right after an episode ends (so a snapshot can be
    /// taken); returns what [`super::LearnerOps::train`] returns.
    pub fn train_to_episode_end(&mut self, steps: usize) -> Result<super::TrainAdvance> {
        self.train_until(steps, 1)
    }

    /// The learner as a snapshot stores it; refused while a training episode runs.
    pub fn state(&self) -> Result<LearnerState<A::State>> {
        if !self.at_episode_boundary() {
            return Err(Error::Snapshot(
                "a Snake learner is saved between training episodes: finish the running \
                 episode first (trainToEpisodeEnd)"
                    .into(),
            ));
        }
        Ok(LearnerState {
            agent: self.agent.state(),
            env_rng: self.env.map_env().rng().clone(),
            history: self.history.state(),
            evaluations: self.evaluations.clone(),
            steps_trained: self.steps_trained,
        })
    }

    /// Puts a snapshot's learner into this freshly built one. Its counts must agree (no more
    /// evaluations than episodes, no more episodes than steps) and its figures be finite.
    pub fn restore(&mut self, state: LearnerState<A::State>) -> Result<()> {
        check_count("steps_trained", state.steps_trained)?;
        let episodes = state.history.dropped.saturating_add(state.history.records.len());
        if episodes as u64 > state.steps_trained || state.evaluations.len() > episodes {
            return Err(Error::Snapshot(format!(
                "{episodes} episodes and {} evaluations do not fit {} training steps",
                state.evaluations.len(),
                state.steps_trained
            )));
        }
        let figures: Vec<f32> = state
            .history
            .records
            .iter()
            .map(|r| r.total_reward as f32)
            .chain(state.history.records.iter().map(|r| r.epsilon as f32))
            .collect();
        check_finite("episode reward or epsilon", &figures)?;
        self.agent.restore(state.agent)?;
        self.env.map_env_mut().set_rng(state.env_rng);
        self.history.restore(state.history)?;
        self.evaluations = state.evaluations;
        self.steps_trained = state.steps_trained;
        Ok(())
    }
}
