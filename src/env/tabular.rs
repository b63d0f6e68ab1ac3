//! A deterministic discrete environment unrolled into lookup tables, so a tabular learner can
//! train at memory speed: hidden states (e.g. the maze robot's poses) with the observation each
//! one shows, and for every (state, action) the next state and reward. Stepping it gives exactly
//! what stepping the environment gives (`tests/maze_model.rs` checks this).

#[derive(Clone, Debug, PartialEq)]
pub struct TabularModel {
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
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ModelCursor {
    pub state: u32,
    pub steps: usize,
    pub total_reward: f64,
}

impl TabularModel {
    pub fn states(&self) -> usize {
        self.obs.len()
    }

    pub fn cursor(&self) -> ModelCursor {
        ModelCursor { state: self.start, steps: 0, total_reward: 0.0 }
    }
}
