//! Checkpoints: a run's learned policy evaluated now and then as it trains (a greedy policy's
//! return, its steps to the goal, whether it circles the light), so a figure about what was
//! learned, rather than about the training episodes, goes through the same statistics. A run's
//! evaluations become records of their own, one per checkpoint and numbered from 1, which
//! [`summarise`](super::summarise) reads as it reads a lab's records (with
//! [`checkpoint_info`] for the layout): the curve over checkpoints, each run's first and last
//! evaluation, and the first checkpoint whose value reaches a threshold with the learner steps
//! (and simulated seconds) trained by then.

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::lab::{LabInfo, Records};

/// The fields of a checkpoint record: the learner steps since the checkpoint before (so their
/// sum up to a checkpoint is the steps trained by it), the records (episodes, trials) finished
/// by it, and the evaluation's value.
pub const CHECKPOINT_FIELDS: &[&str] = &["steps", "records", "value"];

/// One evaluation of a run's learned policy.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Checkpoint {
    /// Learner steps the run had trained when it was evaluated.
    pub steps: u64,
    /// Records (episodes, trials) it had finished by then.
    pub records: usize,
    /// What the evaluation gave; finite.
    pub value: f64,
}

/// The layout [`summarise`](super::summarise) reads checkpoint records with: the lab's name,
/// task, clock and config, records called `checkpoint` with [`CHECKPOINT_FIELDS`], and their
/// `steps` as the steps field. Summarise metric `value` to aggregate the evaluations.
pub fn checkpoint_info(lab: &LabInfo) -> LabInfo {
    LabInfo { record: "checkpoint", fields: CHECKPOINT_FIELDS, steps_field: "steps", ..lab.clone() }
}

/// A run's checkpoints, oldest first, as records numbered from 1 (see [`CHECKPOINT_FIELDS`]).
/// Refuses steps or records that go back and a value that is not finite, naming the checkpoint.
pub fn checkpoint_records(checkpoints: &[Checkpoint]) -> Result<Records> {
    let mut values = Vec::with_capacity(checkpoints.len().saturating_mul(CHECKPOINT_FIELDS.len()));
    let (mut steps, mut records) = (0u64, 0usize);
    for (i, c) in checkpoints.iter().enumerate() {
        let field = || format!("checkpoints[{i}]");
        if c.steps < steps || c.records < records {
            return Err(Error::config(
                &field(),
                format!(
                    "steps {} and records {} go back from the checkpoint before ({steps}, \
                     {records}): checkpoints come oldest first",
                    c.steps, c.records
                ),
            ));
        }
        if !c.value.is_finite() {
            return Err(Error::config(&field(), format!("value {} is not finite", c.value)));
        }
        values.extend([(c.steps - steps) as f64, c.records as f64, c.value]);
        (steps, records) = (c.steps, c.records);
    }
    Ok(Records { fields: CHECKPOINT_FIELDS, first: 1, values })
}
