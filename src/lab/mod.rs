//! Interactive sessions: an environment, a learner and their history behind one object, so the
//! page's worker, the CLI and the tests drive exactly the same code.

#[cfg(feature = "bench")]
pub mod bench;
pub mod contract;
pub mod deep;
pub mod experiment;
pub mod light_snake;
pub mod maze;
pub mod policy;
pub mod snake_game;
pub mod student;

// The Snake lab's parts were `lab::snake_*` before they moved under `snake_game/`; the old paths
// stay for the crates and scripts that name them.
pub use snake_game::{
    leaderboard as snake_leaderboard, learners as snake_learner, rollout as snake_rollout,
};

use std::collections::VecDeque;

use serde::{Deserialize, Serialize};

/// The env registry was `lab::envs` before it moved down to the env layer; the old path stays.
pub use crate::env::registry as envs;
pub use contract::{Clock, Lab, LabInfo, LabKind, Records, page};

use crate::error::{Error, Result};

/// A history as a lab snapshot stores it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HistoryState<T> {
    /// The records kept, oldest first.
    pub records: Vec<T>,
    /// Records dropped before them.
    pub dropped: usize,
}

/// Episode records, numbered from 0, keeping only the newest `capacity`: a page training at
/// full speed finishes tens of thousands of episodes a second, and the plots have long since
/// fetched (and merged) the old ones.
#[derive(Clone, Debug)]
pub struct History<T> {
    records: VecDeque<T>,
    dropped: usize,
    capacity: usize,
}

impl<T> History<T> {
    /// Records kept by default.
    pub const DEFAULT_CAPACITY: usize = 100_000;

    /// An empty history keeping at most `capacity` records (at least 1).
    pub fn new(capacity: usize) -> Self {
        History { records: VecDeque::new(), dropped: 0, capacity: capacity.max(1) }
    }

    /// Episodes recorded since the start, dropped ones included.
    pub fn total(&self) -> usize {
        self.dropped + self.records.len()
    }

    /// Records dropped so far (the oldest kept is numbered `dropped() + 1`).
    pub fn dropped(&self) -> usize {
        self.dropped
    }

    /// Adds a record, dropping the oldest when full.
    pub fn push(&mut self, record: T) {
        if self.records.len() == self.capacity {
            self.records.pop_front();
            self.dropped += 1;
        }
        self.records.push_back(record);
    }

    /// Records numbered `from` and later that are still kept.
    pub fn since(&self, from: usize) -> impl Iterator<Item = &T> {
        self.records.iter().skip(from.saturating_sub(self.dropped))
    }

    /// The records kept and the count dropped, for a snapshot.
    pub fn state(&self) -> HistoryState<T>
    where
        T: Clone,
    {
        HistoryState { records: self.records.iter().cloned().collect(), dropped: self.dropped }
    }

    /// Puts back what [`History::state`] took; refuses more records than this history keeps.
    pub fn restore(&mut self, state: HistoryState<T>) -> Result<()> {
        crate::snapshot::check_count("dropped history records", state.dropped as u64)?;
        if state.records.len() > self.capacity {
            return Err(Error::Snapshot(format!(
                "a history of {} records (after {} dropped) does not fit one that keeps {}",
                state.records.len(),
                state.dropped,
                self.capacity
            )));
        }
        self.records = state.records.into();
        self.dropped = state.dropped;
        Ok(())
    }

    /// Forgets every record and restarts the numbering.
    pub fn clear(&mut self) {
        self.records.clear();
        self.dropped = 0;
    }
}

impl<T> Default for History<T> {
    fn default() -> Self {
        History::new(Self::DEFAULT_CAPACITY)
    }
}
