//! One setting of a lab's config swept over a few values: the setting is named by its JSON path
//! (`learning.learning_rate`), checked against the lab's config with every default written out,
//! and set in the caller's config, so everything else stays exactly as the caller wrote it.

use serde::{Deserialize, Serialize};
use serde_json::Value;

use crate::error::{Error, Result};

/// Values a sweep may try, at most.
pub const MAX_SWEEP_VALUES: usize = 8;

/// One setting tried at a few values, every value on every seed.
#[cfg_attr(feature = "ts", derive(specta::Type))]
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Sweep {
    /// The setting, as fields of the lab's config joined by `.` (e.g. `learning.learning_rate`).
    /// Not `seed`: the experiment's `seeds` set it.
    pub path: String,
    /// The values, 2 ..= [`MAX_SWEEP_VALUES`], distinct; each must be one the setting takes.
    pub values: Vec<Value>,
}

impl Sweep {
    /// Refuses an empty or `seed` path and too few, too many or repeated values.
    pub(super) fn validate(&self) -> Result<()> {
        if self.path.is_empty() || self.path.split('.').any(str::is_empty) {
            return Err(Error::config("sweep.path", format!("`{}` names no setting", self.path)));
        }
        if self.path == "seed" {
            return Err(Error::config(
                "sweep.path",
                "the seed is swept by the experiment's `seeds`, not by a sweep",
            ));
        }
        let count = self.values.len();
        if !(2..=MAX_SWEEP_VALUES).contains(&count) {
            return Err(Error::config(
                "sweep.values",
                format!("need 2 to {MAX_SWEEP_VALUES} values, got {count}"),
            ));
        }
        for (i, v) in self.values.iter().enumerate() {
            if self.values[..i].contains(v) {
                return Err(Error::config("sweep.values", format!("{v} is given twice")));
            }
        }
        Ok(())
    }
}

/// `config` (the caller's, possibly partial) with the setting at `path` set to `value`. `full`
/// is the same config with every default written out: the path must name a setting in it, and
/// a level the caller left out is copied from it before the value is set.
pub(super) fn set(config: &Value, full: &Value, path: &str, value: &Value) -> Result<Value> {
    let mut out = config.clone();
    let (mut at, mut defaults) = (&mut out, full);
    let mut walked = Vec::new();
    for key in path.split('.') {
        let unknown = || {
            let parent =
                if walked.is_empty() { "the config".to_string() } else { walked.join(".") };
            let known: Vec<&str> = defaults
                .as_object()
                .map(|o| o.keys().map(String::as_str).collect())
                .unwrap_or_default();
            Error::config(
                "sweep.path",
                format!(
                    "`{path}` is not a setting: {parent} has no `{key}` (it has: {})",
                    if known.is_empty() { "no settings".to_string() } else { known.join(", ") }
                ),
            )
        };
        let default = defaults.as_object().and_then(|o| o.get(key)).ok_or_else(unknown)?;
        let object = at.as_object_mut().ok_or_else(unknown)?;
        at = object.entry(key).or_insert_with(|| default.clone());
        defaults = default;
        walked.push(key);
    }
    *at = value.clone();
    Ok(out)
}
