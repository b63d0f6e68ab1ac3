//! A deterministic discrete environment unrolled into lookup tables, so a tabular learner can
//! train at memory speed: hidden states (e.g. the maze robot's poses) with the observation each
//! one shows, and for every (state, action) the next state and reward. Stepping it gives exactly
//! what stepping the environment gives (`tests/maze_model.rs` checks this).

/// An environment compiled into lookup tables over hidden states (e.g. maze poses): stepping it
/// gives exactly what the environment's `step` gives.
#[derive(Clone, Debug, PartialEq)]
pub struct TabularModel {
    /// Actions per state.
    pub actions: usize,
    /// Hidden state every episode starts in.
    pub start: u32,
    /// Observation shown in each hidden state.
    pub obs: Vec<u32>,
    /// `next[state * actions + action]`.
    pub next: Vec<u32>,
    /// `reward[state * actions + action]`.
    pub reward: Vec<f64>,
    /// Entering this hidden state ends the episode (terminated, not truncated).
    pub terminal: Vec<bool>,
}

/// Where a model episode stands.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelCursor {
    /// The hidden state.
    pub state: u32,
    /// Steps taken this episode.
    pub steps: usize,
    /// Reward summed this episode.
    pub total_reward: f64,
}

impl TabularModel {
    /// Number of hidden states.
    pub fn states(&self) -> usize {
        self.obs.len()
    }

    /// A cursor at the start of an episode.
    pub fn cursor(&self) -> ModelCursor {
        ModelCursor { state: self.start, steps: 0, total_reward: 0.0 }
    }
}
