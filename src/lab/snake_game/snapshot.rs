//! The Snake game lab's snapshot (see [`crate::snapshot`]): the config, each learner (its
//! agent, training generator, history, evaluations) and the race's seed, round count and
//! results. Taken when every learner is between training episodes, so the restored lab trains
//! on bit for bit. The race is a demonstration, not learning: its running round starts over on
//! its seed, a person's board (`you`) is not kept, and a started leaderboard is not kept (start
//! it again).

use serde::{Deserialize, Serialize};

use super::{SnakeGameLab, SnakeGameLabConfig};
use crate::agent::dqn::DqnState;
use crate::agent::q_table::QLearningState;
use crate::env::snake::GameResult;
use crate::error::{Error, Result};
use crate::lab::snake_game::learners::{LearnerState, TrainAdvance};
use crate::snapshot::{self, check_count};

use super::LearnerKind;

/// The `lab` a Snake game lab's snapshot names.
const LAB: &str = "snake-game";

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct SnakeGameState {
    tabular: LearnerState<QLearningState>,
    dqn: Option<LearnerState<DqnState>>,
    race_seed: u64,
    rounds: u64,
    /// Each race board's finished games, in racer order.
    results: Vec<Vec<GameResult>>,
}

impl SnakeGameLab {
    /// True when every learner is between training episodes, where [`SnakeGameLab::snapshot`]
    /// can be taken.
    pub fn at_episode_boundary(&self) -> bool {
        self.tabular.at_episode_boundary()
            && self.dqn.as_ref().is_none_or(|d| d.at_episode_boundary())
    }

    /// Trains learner `kind` up to `steps` steps like [`crate::lab::snake_game::learners::LearnerOps::train`],
    /// but stops right after one of its training episodes ends.
    pub fn train_to_episode_end(
        &mut self,
        kind: LearnerKind,
        steps: usize,
    ) -> Result<TrainAdvance> {
        match kind {
            LearnerKind::TabularQ => self.tabular.train_to_episode_end(steps),
            LearnerKind::Dqn => {
                self.dqn.as_mut().ok_or_else(super::no_dqn)?.train_to_episode_end(steps)
            }
        }
    }

    /// The lab as bytes [`SnakeGameLab::restore`] reads; refused while a learner's training
    /// episode runs (see [`SnakeGameLab::train_to_episode_end`]).
    pub fn snapshot(&self) -> Result<Vec<u8>> {
        let state = SnakeGameState {
            tabular: self.tabular.state()?,
            dqn: self.dqn.as_ref().map(|d| d.state()).transpose()?,
            race_seed: self.race_seed,
            rounds: self.rounds as u64,
            // The agents' boards: a person's board is not kept (the restored lab races without
            // them, as the page that saved it is gone).
            results: self
                .boards
                .iter()
                .filter(|b| !matches!(b.racer, super::Racer::Person(_)))
                .map(|b| b.results.clone())
                .collect(),
        };
        Ok(snapshot::encode(LAB, &self.config, &state))
    }

    /// The lab a [`SnakeGameLab::snapshot`] was taken of: its learners train on exactly as the
    /// saved ones would have; the race starts its running round over. A foreign or corrupt
    /// snapshot, or one whose parts do not fit its config, is refused, saying why.
    pub fn restore(bytes: &[u8]) -> Result<SnakeGameLab> {
        let (config, state): (SnakeGameLabConfig, SnakeGameState) = snapshot::decode(LAB, bytes)?;
        let mut lab = SnakeGameLab::new(config)?;
        check_count("rounds", state.rounds)?;
        if state.results.len() != lab.boards.len() {
            return Err(Error::Snapshot(format!(
                "race results for {} boards, but the lab races {}",
                state.results.len(),
                lab.boards.len()
            )));
        }
        lab.tabular.restore(state.tabular)?;
        match (lab.dqn.as_mut(), state.dqn) {
            (Some(dqn), Some(saved)) => dqn.restore(saved)?,
            (None, None) => {}
            (wanted, _) => {
                return Err(Error::Snapshot(format!(
                    "`state.dqn` must be {} for these racers",
                    if wanted.is_some() { "given" } else { "null" }
                )));
            }
        }
        for (board, results) in lab.boards.iter_mut().zip(state.results) {
            check_count("race results", results.len() as u64)?;
            board.results = results;
        }
        lab.rounds = usize::try_from(state.rounds)
            .map_err(|_| Error::Snapshot(format!("{} rounds do not fit", state.rounds)))?;
        lab.race_reset(Some(state.race_seed));
        Ok(lab)
    }
}
