//! The saved-run format: the configuration and every job result received, with the transitions
//! as base64 (standard alphabet, padded) of their little-endian f32 bytes, since a saved run
//! holds hundreds of thousands of them. [`crate::codesign::run::CodesignRun::save_state`] writes
//! it and `resume` replays it.

use serde::{Deserialize, Serialize};

use crate::codesign::CodesignConfig;
use crate::error::{Error, Result};

/// The `task` a saved run (and an export) names.
pub(crate) const SAVE_TASK: &str = "serpent-codesign";
/// The format's version; a saved run of another version is refused.
const SAVE_VERSION: u32 = 1;

/// A result as a saved run stores it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct SavedResult {
    /// The job's id, which is its design's index.
    pub(crate) id: usize,
    /// The design the job trained, m.
    pub(crate) design: Vec<f64>,
    /// The job's episode returns.
    pub(crate) returns: Vec<f64>,
    /// The job's transitions, encoded (see the module docs).
    transitions: String,
}

impl SavedResult {
    /// Job `id`'s result on `design`, encoded.
    pub(crate) fn new(id: usize, design: &[f64], returns: &[f64], transitions: &[f32]) -> Self {
        SavedResult {
            id,
            design: design.to_vec(),
            returns: returns.to_vec(),
            transitions: crate::snapshot::encode_floats(transitions),
        }
    }

    /// How many floats the transitions hold, from the text's length alone (exact for text
    /// [`SavedResult::new`] wrote).
    pub(crate) fn transition_floats(&self) -> usize {
        self.transitions.len() * 3 / 4 / 4
    }

    /// The transitions, decoded.
    pub(crate) fn decode_transitions(&self) -> Result<Vec<f32>> {
        crate::snapshot::decode_floats(&self.transitions).ok_or_else(|| {
            Error::Codesign("saved transitions are not valid base64 of f32 values".into())
        })
    }
}

/// A whole saved run.
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct SavedRun {
    task: String,
    version: u32,
    /// The run's configuration.
    pub(crate) config: CodesignConfig,
    /// Every result received, applied ones in the order applied, then the current round's.
    pub(crate) results: Vec<SavedResult>,
}

impl SavedRun {
    /// A run of this format's task and version.
    pub(crate) fn new(config: CodesignConfig, results: Vec<SavedResult>) -> Self {
        SavedRun { task: SAVE_TASK.into(), version: SAVE_VERSION, config, results }
    }

    /// The run as JSON.
    pub(crate) fn to_json(&self) -> String {
        serde_json::to_string(self).unwrap_or_default()
    }

    /// Reads a saved run, refusing another task or version.
    pub(crate) fn parse(json: &str) -> Result<SavedRun> {
        let saved: SavedRun = crate::error::json_from_str(json)
            .map_err(|e| Error::Codesign(format!("unreadable saved run: {e}")))?;
        if saved.task != SAVE_TASK || saved.version != SAVE_VERSION {
            return Err(Error::Codesign(format!(
                "this is a saved '{}' v{}, not a '{SAVE_TASK}' v{SAVE_VERSION}",
                saved.task, saved.version
            )));
        }
        Ok(saved)
    }
}
