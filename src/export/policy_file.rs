//! Versioned policy files: JSON that names its format version, task, kind and shape, so that a
//! file for another task or shape is refused with a message instead of being misread.

use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};

/// The `format` every policy file names.
pub const FORMAT: &str = "snakelab-policy";
/// The format version this build writes and reads.
pub const VERSION: u32 = 1;

/// A policy file: the header that identifies the policy, then its `data`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PolicyFile<T> {
    /// Always [`FORMAT`].
    pub format: String,
    /// [`VERSION`] when written by this build.
    pub version: u32,
    /// e.g. `maze/sensors`.
    pub task: String,
    /// e.g. `q-table`, `mlp`.
    pub kind: String,
    /// The policy's dimensions (`[states, actions]`, layer sizes).
    pub shape: Vec<usize>,
    /// The table or the network.
    pub data: T,
}

/// What a loader expects to find.
pub struct Expect<'a> {
    /// The task the file must be for.
    pub task: &'a str,
    /// The kind of policy it must hold.
    pub kind: &'a str,
    /// The shape it must have.
    pub shape: &'a [usize],
}

/// The policy file for `data` as pretty JSON.
pub fn to_json<T: Serialize>(task: &str, kind: &str, shape: &[usize], data: &T) -> String {
    let file = PolicyFile {
        format: FORMAT.into(),
        version: VERSION,
        task: task.into(),
        kind: kind.into(),
        shape: shape.to_vec(),
        data,
    };
    // Serialising plain numbers and strings cannot fail.
    serde_json::to_string_pretty(&file).unwrap_or_default()
}

/// Parses and checks the header before the payload, so the message names the real mismatch.
pub fn from_json<T: DeserializeOwned>(json: &str, expect: &Expect<'_>) -> Result<T> {
    #[derive(Deserialize)]
    struct Header {
        format: Option<String>,
        version: Option<u32>,
        task: Option<String>,
        kind: Option<String>,
        shape: Option<Vec<usize>>,
    }
    let header: Header = crate::error::json_from_str(json)
        .map_err(|e| Error::PolicyFile(format!("not a JSON policy object ({e})")))?;
    if header.format.as_deref() != Some(FORMAT) {
        return Err(Error::PolicyFile(format!("\"format\" must be \"{FORMAT}\"")));
    }
    match header.version {
        Some(VERSION) => {}
        Some(v) => {
            return Err(Error::PolicyFile(format!(
                "version {v} is not supported (this build reads version {VERSION})"
            )));
        }
        None => return Err(Error::PolicyFile("\"version\" is missing".into())),
    }
    let task = header.task.unwrap_or_default();
    if task != expect.task {
        return Err(Error::PolicyFile(format!(
            "this file is for task '{task}', not '{}'",
            expect.task
        )));
    }
    let kind = header.kind.unwrap_or_default();
    if kind != expect.kind {
        return Err(Error::PolicyFile(format!(
            "this file holds a '{kind}', not a '{}'",
            expect.kind
        )));
    }
    let shape = header.shape.unwrap_or_default();
    if shape != expect.shape {
        return Err(Error::PolicyFile(format!(
            "this file has shape {shape:?}, expected {:?}",
            expect.shape
        )));
    }
    let file: serde_json::Value = crate::error::json_from_str(json)
        .map_err(|e| Error::PolicyFile(format!("bad \"data\": {e}")))?;
    let data = file.get("data").cloned().unwrap_or_default();
    T::deserialize(&data).map_err(|e| match null_entry(&data, "data") {
        Some(entry) => Error::PolicyFile(format!("{entry} is null, not a number")),
        None => Error::PolicyFile(format!("bad \"data\": {e}")),
    })
}

/// The path (`data.net.layers[0].weight[3]`) of the first `null` in an array under `value`:
/// what a NaN or infinity becomes when JavaScript or `serde_json` writes it, so the message can
/// name the entry instead of a column of a line. Nulls outside arrays (an absent option) are
/// left to the payload's own type.
fn null_entry(value: &serde_json::Value, path: &str) -> Option<String> {
    use serde_json::Value;
    match value {
        Value::Array(items) => items.iter().enumerate().find_map(|(i, item)| match item {
            Value::Null => Some(format!("{path}[{i}]")),
            other => null_entry(other, &format!("{path}[{i}]")),
        }),
        Value::Object(fields) => {
            fields.iter().find_map(|(key, field)| null_entry(field, &format!("{path}.{key}")))
        }
        _ => None,
    }
}
