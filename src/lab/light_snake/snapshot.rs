//! Snapshots of a [`LightSnakeLab`] between trials: the config (with the reward and arena in
//! use), the table, the trial generator, the history and the state graphs. Mid-trial the rapier
//! world would have to be carried bit for bit; between trials the next one is built from the
//! config and the generator, so the restored lab runs on as the saved one would have.

use serde::{Deserialize, Serialize};

use super::{LightSnakeLab, LightSnakeLabConfig, StateGraph, TrialRecord};
use crate::agent::Mode;
use crate::agent::q_table::QLearningState;
use crate::env::light_snake::GRAPH_NODES;
use crate::error::{Error, Result};
use crate::rng::Rng;
use crate::snapshot;

/// The `lab` a light snake lab's snapshot names.
const LAB: &str = "light-snake";

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct LightSnakeState {
    agent: QLearningState,
    mode: Mode,
    env_rng: Rng,
    history: Vec<TrialRecord>,
    graphs: [StateGraph; 2],
}

impl LightSnakeLab {
    /// True between trials, where [`LightSnakeLab::snapshot`] can be taken.
    pub fn at_trial_boundary(&self) -> bool {
        !self.runner.in_episode()
    }

    /// The lab as bytes [`LightSnakeLab::restore`] reads (see [`crate::snapshot`]); refused
    /// while a trial runs.
    pub fn snapshot(&self) -> Result<Vec<u8>> {
        if !self.at_trial_boundary() {
            return Err(Error::Snapshot(
                "a light snake lab is saved between trials: finish the running trial first".into(),
            ));
        }
        let config =
            LightSnakeLabConfig { env: self.env.inner.config().clone(), ..self.config.clone() };
        let state = LightSnakeState {
            agent: self.agent.state(),
            mode: self.mode,
            env_rng: self.env.inner.rng().clone(),
            history: self.history.clone(),
            graphs: self.graphs.clone(),
        };
        Ok(snapshot::encode(LAB, &config, &state))
    }

    /// The lab a [`LightSnakeLab::snapshot`] was taken of; it runs on exactly as the saved one
    /// would have. A foreign or corrupt snapshot is refused, saying why.
    pub fn restore(bytes: &[u8]) -> Result<LightSnakeLab> {
        let (config, state): (LightSnakeLabConfig, LightSnakeState) = snapshot::decode(LAB, bytes)?;
        let mut lab = LightSnakeLab::new(config)?;
        for graph in &state.graphs {
            if graph.visits.len() != GRAPH_NODES
                || graph.transitions.len() != GRAPH_NODES * GRAPH_NODES
            {
                return Err(Error::ShapeMismatch {
                    what: "state graph",
                    expected: format!(
                        "{GRAPH_NODES} visits and {} transitions",
                        GRAPH_NODES * GRAPH_NODES
                    ),
                    got: format!("{} and {}", graph.visits.len(), graph.transitions.len()),
                });
            }
        }
        let counts = state.graphs.iter().flat_map(|g| g.visits.iter().chain(&g.transitions));
        for &count in counts {
            snapshot::check_count("a state graph count", count)?;
        }
        let numbered = state.history.iter().enumerate().all(|(i, t)| t.trial == i + 1);
        if !numbered {
            return Err(Error::Snapshot("the history's trials are not numbered 1, 2, …".into()));
        }
        lab.agent.restore(state.agent)?;
        lab.env.inner.set_rng(state.env_rng);
        (lab.mode, lab.history, lab.graphs) = (state.mode, state.history, state.graphs);
        Ok(lab)
    }
}
