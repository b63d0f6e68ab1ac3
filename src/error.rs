//! The crate's one error type. Every fallible call a user can reach returns it, so the wasm
//! facades turn it into a thrown JS `Error` with the same message and nothing panics.

use std::fmt;

use crate::grid::Cell;

/// What went wrong, with enough detail to fix the input.
#[derive(Clone, Debug, PartialEq)]
pub enum Error {
    /// A configuration value is out of its range (or NaN).
    InvalidConfig {
        /// The field, as configs spell it, with the path of the configs that hold it (e.g.
        /// `rewards.goal`, or `sac.batch_size` for the `batch_size` of a lab's `sac` settings).
        field: String,
        /// What is wrong with its value.
        reason: String,
    },
    /// A config that does not read as its type (wrong type, unknown field, missing variant),
    /// at the field `path` (e.g. `learning.epsilon`; empty for the whole config).
    ConfigFormat {
        /// Where in the config: fields joined by `.`, array entries as `[i]`.
        path: String,
        /// What serde expected and got.
        reason: String,
    },
    /// A maze description that cannot be used (empty, ragged, start on a wall, ...).
    InvalidMaze(String),
    /// The goal cannot be reached from the start. `bridges` are wall cells whose opening alone
    /// would connect the two regions.
    UnreachableGoal {
        /// The start cell.
        start: Cell,
        /// The goal cell.
        goal: Cell,
        /// Open cells reachable from the start.
        start_region_cells: usize,
        /// Open cells reachable from the goal.
        goal_region: Vec<Cell>,
        /// Wall cells that touch both regions.
        bridges: Vec<Cell>,
    },
    /// An action outside the action space.
    InvalidAction(String),
    /// An observation (entry `index`) or reward handed to a learner that is NaN or infinite.
    NotFinite {
        /// What the value is (e.g. `observation`).
        what: &'static str,
        /// Its entry, for a vector.
        index: Option<usize>,
        /// The value itself.
        value: f64,
    },
    /// A vector, table or network of the wrong size.
    ShapeMismatch {
        /// What has the wrong shape.
        what: &'static str,
        /// The shape it should have.
        expected: String,
        /// The shape it has.
        got: String,
    },
    /// A saved policy or table that cannot be loaded here (other task, other shape, corrupt).
    PolicyFile(String),
    /// `step` called on an episode that already ended, before `reset`.
    EpisodeOver,
    /// A robot design that cannot be built (wrong number of lengths, NaN, outside its box).
    InvalidDesign(String),
    /// A co-design call out of turn or with a result that does not fit (unknown job, wrong size).
    Codesign(String),
    /// A config whose buffers, networks or batches need more memory than one lab may have
    /// (see [`crate::memory::MEMORY_LIMIT`]); refused before anything is allocated.
    TooLarge {
        /// What needs the memory, with the sizes that make it up.
        what: String,
        /// Bytes it needs.
        bytes: u64,
        /// Bytes a lab may have on this target.
        limit: u64,
    },
    /// A lab snapshot that cannot be restored (not a snapshot, another lab or version, corrupt,
    /// or taken where a snapshot cannot be: see [`crate::snapshot`]).
    Snapshot(String),
    /// A student's own agent failed: one of its functions threw, or returned what the task
    /// cannot use (the message names the function, and where the page can, the file's line).
    Agent(String),
}

/// The crate's result type.
pub type Result<T> = std::result::Result<T, Error>;

impl Error {
    pub(crate) fn config(field: &str, reason: impl Into<String>) -> Self {
        Error::InvalidConfig { field: field.to_string(), reason: reason.into() }
    }

    /// The same error seen from the config that holds the checked one under `parent`: a bad
    /// `batch_size` of the `sac` settings is reported as `sac.batch_size`, still an
    /// [`Error::InvalidConfig`] (a range error stays one however deep it sits). Errors that are
    /// not about a config field pass unchanged.
    pub(crate) fn within(self, parent: &str) -> Self {
        match self {
            Error::InvalidConfig { field, reason } => {
                Error::InvalidConfig { field: format!("{parent}.{field}"), reason }
            }
            Error::ConfigFormat { path, reason } if path.is_empty() || path == "." => {
                Error::ConfigFormat { path: parent.to_string(), reason }
            }
            Error::ConfigFormat { path, reason } => {
                Error::ConfigFormat { path: format!("{parent}.{path}"), reason }
            }
            other => other,
        }
    }

    /// The error's family, as the JS errors' and the Python exceptions' `kind` name it: one of
    /// [`ERROR_KINDS`].
    pub fn kind(&self) -> &'static str {
        match self {
            Error::InvalidConfig { .. } => "config",
            Error::ConfigFormat { .. } => "config-format",
            Error::TooLarge { .. } => "too-large",
            Error::InvalidMaze(_) | Error::UnreachableGoal { .. } => "maze",
            Error::InvalidAction(_) => "action",
            Error::NotFinite { .. } => "not-finite",
            Error::ShapeMismatch { .. } => "shape",
            Error::EpisodeOver => "episode-over",
            Error::PolicyFile(_) => "policy-file",
            Error::InvalidDesign(_) => "design",
            Error::Codesign(_) => "codesign",
            Error::Snapshot(_) => "snapshot",
            Error::Agent(_) => "agent",
        }
    }

    /// The config field the error is about, as its path (`sac.batch_size`, `racers[1]`): the
    /// JS errors' and the Python exceptions' `field`. `None` for an error about no one field
    /// (a whole config that does not read, a maze, a snapshot, ...).
    pub fn field(&self) -> Option<&str> {
        match self {
            Error::InvalidConfig { field, .. } => Some(field),
            Error::ConfigFormat { path, .. } if !path.is_empty() && path != "." => Some(path),
            _ => None,
        }
    }
}

/// Every `kind` an error of the package carries: those of [`Error::kind`], then the facades'
/// own, `argument` (an argument of a JS or Python call that is not what it must be; its `field`
/// is the argument's name) and `internal` (a bug: a result the facade could not hand over).
pub const ERROR_KINDS: [&str; 15] = [
    "config",
    "config-format",
    "too-large",
    "maze",
    "action",
    "not-finite",
    "shape",
    "episode-over",
    "policy-file",
    "design",
    "codesign",
    "snapshot",
    "agent",
    "argument",
    "internal",
];

fn cells(list: &[Cell]) -> String {
    list.iter().map(|(r, c)| format!("({r},{c})")).collect::<Vec<_>>().join(", ")
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::InvalidConfig { field, reason } => {
                write!(f, "invalid config `{field}`: {reason}")
            }
            Error::ConfigFormat { path, reason } if path.is_empty() || path == "." => {
                write!(f, "invalid config: {reason}")
            }
            Error::ConfigFormat { path, reason } => {
                write!(f, "invalid config at `{path}`: {reason}")
            }
            Error::InvalidMaze(why) => write!(f, "invalid maze: {why}"),
            Error::UnreachableGoal { start, goal, start_region_cells, goal_region, bridges } => {
                write!(
                    f,
                    "goal ({},{}) is not reachable from start ({},{}): the start's region has {} open cells, \
                     the goal's region is {{{}}}",
                    goal.0,
                    goal.1,
                    start.0,
                    start.1,
                    start_region_cells,
                    cells(goal_region)
                )?;
                if bridges.is_empty() {
                    write!(f, "; no single wall cell joins them")
                } else {
                    write!(
                        f,
                        "; opening any one of the wall cells {} would join them",
                        cells(bridges)
                    )
                }
            }
            Error::InvalidAction(why) => write!(f, "invalid action: {why}"),
            Error::NotFinite { what, index: Some(i), value } => {
                write!(f, "{what} entry {i} is {value}, not a finite number")
            }
            Error::NotFinite { what, index: None, value } => {
                write!(f, "{what} is {value}, not a finite number")
            }
            Error::ShapeMismatch { what, expected, got } => {
                write!(f, "wrong shape for {what}: expected {expected}, got {got}")
            }
            Error::PolicyFile(why) => write!(f, "cannot load policy file: {why}"),
            Error::EpisodeOver => write!(f, "the episode has ended: call reset() before step()"),
            Error::InvalidDesign(why) => write!(f, "invalid design: {why}"),
            Error::Codesign(why) => write!(f, "co-design: {why}"),
            Error::Snapshot(why) => write!(f, "snapshot: {why}"),
            Error::Agent(why) => write!(f, "{why}"),
            Error::TooLarge { what, bytes, limit } => write!(
                f,
                "{what} needs {}, over the {} limit",
                crate::size::human(*bytes),
                crate::size::human(*limit)
            ),
        }
    }
}

impl std::error::Error for Error {}

/// Reads a config from any serde deserializer (JSON text natively, the JS value itself in
/// wasm), naming the field path of the first bad value: "invalid config at `learning.epsilon`:
/// invalid type: integer `1`, expected struct EpsilonSchedule".
pub fn read_config<'de, T: serde::Deserialize<'de>, D: serde::Deserializer<'de>>(
    deserializer: D,
) -> Result<T> {
    serde_path_to_error::deserialize(deserializer).map_err(|e| Error::ConfigFormat {
        path: e.path().to_string(),
        reason: e.into_inner().to_string(),
    })
}

/// Reads a config from JSON text, naming the field path of the first bad value (see
/// [`read_config`]); text after the object is refused.
pub fn config_from_json<T: serde::de::DeserializeOwned>(json: &str) -> Result<T> {
    let mut deserializer = serde_json::Deserializer::from_slice(json.as_bytes());
    let config = read_config(&mut deserializer)?;
    deserializer
        .end()
        .map_err(|e| Error::ConfigFormat { path: String::new(), reason: e.to_string() })?;
    Ok(config)
}

/// Reads a config given as a JSON value (a JS config, a page's config laid over its defaults),
/// naming the field path as [`read_config`] does. It is read as its JSON text, through the one
/// reader config files and snapshots use, so the wasm holds one reader per config type instead
/// of a second one for `serde_json::Value` (BENCHMARKS.md "Package size"); numbers read as they
/// would from that text in a file. The text is ours, not the caller's, so its errors carry no
/// line and column.
pub fn config_from_value<T: serde::de::DeserializeOwned>(value: &serde_json::Value) -> Result<T> {
    let text = value.to_string();
    let mut deserializer = serde_json::Deserializer::from_slice(text.as_bytes());
    serde_path_to_error::deserialize(&mut deserializer).map_err(|e| Error::ConfigFormat {
        path: e.path().to_string(),
        reason: without_position(e.inner()),
    })
}

/// A JSON error's message without the " at line L column C" serde_json appends.
fn without_position(error: &serde_json::Error) -> String {
    let message = error.to_string();
    let position = format!(" at line {} column {}", error.line(), error.column());
    match message.strip_suffix(&position) {
        Some(bare) if error.line() != 0 => bare.to_string(),
        _ => message,
    }
}

/// `serde_json::from_str`, read as bytes: the same values and errors, but through the one reader
/// type (`SliceRead`) that snapshots use too, so the wasm holds one copy of serde_json's parser
/// and of each type's reader instead of one per reader type (BENCHMARKS.md "Package size").
pub(crate) fn json_from_str<T: serde::de::DeserializeOwned>(json: &str) -> serde_json::Result<T> {
    serde_json::from_slice(json.as_bytes())
}

/// Checks a rate-like value: finite and inside `[lo, hi]`.
pub(crate) fn check_range(field: &str, value: f64, lo: f64, hi: f64) -> Result<()> {
    if !value.is_finite() {
        return Err(Error::config(field, format!("must be a finite number, got {value}")));
    }
    if value < lo || value > hi {
        return Err(Error::config(field, format!("must be in [{lo}, {hi}], got {value}")));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_nested_range_error_keeps_its_kind_with_the_full_path() {
        let err = Error::config("batch_size", "must be at least 1, got 0").within("sac");
        assert_eq!(
            err,
            Error::InvalidConfig {
                field: "sac.batch_size".into(),
                reason: "must be at least 1, got 0".into()
            }
        );
        assert_eq!((err.kind(), err.field()), ("config", Some("sac.batch_size")));
        assert_eq!(err.to_string(), "invalid config `sac.batch_size`: must be at least 1, got 0");
        let deeper = Error::config("decay", "x").within("epsilon").within("learning");
        assert_eq!(deeper.field(), Some("learning.epsilon.decay"));
        let format = Error::ConfigFormat { path: String::new(), reason: "x".into() }.within("sac");
        assert_eq!((format.kind(), format.field()), ("config-format", Some("sac")));
    }

    #[test]
    fn every_kind_is_listed_and_only_config_errors_name_a_field() {
        let errors = [
            Error::config("a", "x"),
            Error::ConfigFormat { path: ".".into(), reason: "x".into() },
            Error::TooLarge { what: "x".into(), bytes: 2, limit: 1 },
            Error::InvalidMaze("x".into()),
            Error::InvalidAction("x".into()),
            Error::NotFinite { what: "reward", index: None, value: f64::NAN },
            Error::ShapeMismatch { what: "x", expected: "1".into(), got: "2".into() },
            Error::EpisodeOver,
            Error::PolicyFile("x".into()),
            Error::InvalidDesign("x".into()),
            Error::Codesign("x".into()),
            Error::Snapshot("x".into()),
            Error::Agent("x".into()),
        ];
        let kinds: Vec<&str> = errors.iter().map(Error::kind).collect();
        assert_eq!(kinds, ERROR_KINDS[..ERROR_KINDS.len() - 2]);
        let fields: Vec<Option<&str>> = errors.iter().map(Error::field).collect();
        assert_eq!(fields[0], Some("a"));
        assert!(fields[1..].iter().all(Option::is_none), "{fields:?}");
    }
}
