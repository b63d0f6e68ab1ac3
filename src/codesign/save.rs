//! The saved-run format: a snapshot ([`crate::snapshot`], so checksummed like every lab's) of the
//! configuration and every job result received, with the transitions as base64 (standard
//! alphabet, padded) of their little-endian f32 bytes, since a saved run holds hundreds of
//! thousands of them. [`crate::codesign::run::CodesignRun::save_state`] writes it and `resume`
//! replays it.

use serde::{Deserialize, Serialize};

use crate::codesign::CodesignConfig;
use crate::error::{Error, Result};

/// The `task` an export names, and the lab a saved run's snapshot names.
pub(crate) const SAVE_TASK: &str = "serpent-codesign";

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
pub(crate) struct SavedRun {
    /// The run's configuration.
    pub(crate) config: CodesignConfig,
    /// Every result received, applied ones in the order applied, then the current round's.
    pub(crate) results: Vec<SavedResult>,
}

impl SavedRun {
    /// A run of this configuration with these results.
    pub(crate) fn new(config: CodesignConfig, results: Vec<SavedResult>) -> Self {
        SavedRun { config, results }
    }

    /// The run as JSON: the snapshot of lab [`SAVE_TASK`], the results as its state.
    pub(crate) fn to_json(&self) -> String {
        // A snapshot is JSON, so UTF-8.
        String::from_utf8(crate::snapshot::encode(SAVE_TASK, &self.config, &self.results))
            .unwrap_or_default()
    }

    /// Reads a saved run, refusing anything but an intact one of this format's version.
    pub(crate) fn parse(json: &str) -> Result<SavedRun> {
        let (config, results) = crate::snapshot::decode(SAVE_TASK, json.as_bytes())
            .map_err(|e| Error::Codesign(format!("unreadable saved run: {e}")))?;
        Ok(SavedRun { config, results })
    }
}
