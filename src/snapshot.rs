//! Lab snapshots: a lab's whole learning state (networks with their optimiser state, tables,
//! replay, generators, history, counters) as bytes a page can keep in IndexedDB and a later
//! page can resume from, bit for bit.
//!
//! A snapshot is UTF-8 JSON: an envelope naming the format, the lab and the version, a checksum,
//! the lab's config and its state. Float vectors (weights, moments, replay rows) are stored as
//! base64 of their little-endian bytes ([`floats`]), a third the size of decimal text and exact.
//! Loading is checked at every step: a foreign or corrupt snapshot is an [`Error::Snapshot`]
//! naming what is wrong, and each restored vector must have the length the freshly built lab has
//! ([`copy_into`]), so a snapshot never builds a lab its config would not.
//!
//! The checksum is CRC-32 of the config's and the state's exact text, checked before either is
//! read: a snapshot changed or damaged after it was taken (one digit of a weight) is refused,
//! where it would otherwise load and train on as if nothing happened. It guards against
//! corruption, not forgery (anyone can recompute it). The envelope's own fields need no
//! checksum: each is compared with what this build expects. Every lab's snapshot, and the
//! co-design saved run, goes through [`encode`] and [`decode`], so this is the one place the
//! check is made.
//!
//! Version 1 (before the checksum) is refused, naming its version: a page's autosave then falls
//! back to its previous save or starts afresh, saying why.

use base64::Engine;
use base64::engine::general_purpose::STANDARD;
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};
use serde_json::value::RawValue;

use crate::error::{Error, Result};

/// The envelope's `format` field: tells a snapshot from any other JSON.
pub const FORMAT: &str = "snakelab-snapshot";

/// The snapshot layout's version; a snapshot of another version is refused. Version 2 added the
/// checksum (otherwise its text is version 1's).
pub const VERSION: u32 = 2;

/// What identifies a snapshot, read before the rest so a foreign file gets a clear message.
#[derive(Deserialize)]
struct Header {
    format: Option<String>,
    lab: Option<String>,
    version: Option<u32>,
}

#[derive(Serialize)]
struct Envelope<'a> {
    format: &'a str,
    lab: &'a str,
    version: u32,
    checksum: String,
    config: &'a RawValue,
    state: &'a RawValue,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Sealed<'a> {
    format: String,
    lab: String,
    version: u32,
    checksum: String,
    #[serde(borrow)]
    config: &'a RawValue,
    #[serde(borrow)]
    state: &'a RawValue,
}

/// The envelope's `checksum` of a config's and a state's text: `crc32:` and 8 hex digits.
fn checksum(config: &RawValue, state: &RawValue) -> String {
    let mut hasher = crc32fast::Hasher::new();
    hasher.update(config.get().as_bytes());
    hasher.update(state.get().as_bytes());
    format!("crc32:{:08x}", hasher.finalize())
}

/// The snapshot of lab `lab` (its name, e.g. `deep`) with this config and state.
pub fn encode<C: Serialize, S: Serialize>(lab: &str, config: &C, state: &S) -> Vec<u8> {
    // Serializing plain data cannot fail; keep an empty snapshot (which `decode` refuses)
    // rather than panic if it somehow does.
    let (Ok(config), Ok(state)) =
        (serde_json::value::to_raw_value(config), serde_json::value::to_raw_value(state))
    else {
        return Vec::new();
    };
    let checksum = checksum(&config, &state);
    let envelope = Envelope {
        format: FORMAT,
        lab,
        version: VERSION,
        checksum,
        config: &config,
        state: &state,
    };
    serde_json::to_vec(&envelope).unwrap_or_default()
}

/// The config and state of a snapshot of lab `lab`; refuses bytes that are not a snapshot, a
/// snapshot of another lab or version, one whose checksum does not match its content, and any
/// field that does not read as its type (naming its path).
pub fn decode<C: DeserializeOwned, S: DeserializeOwned>(lab: &str, bytes: &[u8]) -> Result<(C, S)> {
    let header: Header = serde_json::from_slice(bytes)
        .map_err(|e| Error::Snapshot(format!("not a snapshot (not JSON with its fields: {e})")))?;
    if header.format.as_deref() != Some(FORMAT) {
        return Err(Error::Snapshot(format!("not a snapshot (its `format` is not `{FORMAT}`)")));
    }
    if header.lab.as_deref() != Some(lab) {
        return Err(Error::Snapshot(format!(
            "a snapshot of the {} lab, not of the {lab} lab",
            header.lab.as_deref().unwrap_or("(unnamed)")
        )));
    }
    match header.version {
        Some(VERSION) => {}
        Some(1) => {
            return Err(Error::Snapshot(format!(
                "snapshot version 1, from before snapshots carried a checksum; this build reads \
                 only version {VERSION}"
            )));
        }
        Some(v) => {
            return Err(Error::Snapshot(format!(
                "snapshot version {v}, this build reads version {VERSION}"
            )));
        }
        None => {
            return Err(Error::Snapshot(format!(
                "a snapshot without a `version`, this build reads version {VERSION}"
            )));
        }
    }
    let sealed: Sealed = read("", bytes)?;
    let expected = checksum(sealed.config, sealed.state);
    if sealed.checksum != expected {
        return Err(Error::Snapshot(format!(
            "its content does not match its checksum (it holds `{}`, its content gives `{expected}`): \
             the snapshot was changed or damaged after it was taken",
            sealed.checksum
        )));
    }
    Ok((
        read("config", sealed.config.get().as_bytes())?,
        read_state(sealed.state.get().as_bytes())?,
    ))
}

/// Reads a snapshot's `state` as an `S`, naming the position in it (not the field path) of a
/// value that does not read. The state passed its checksum, so a bad value means another
/// build's layout, not a damaged file; the path `read` names would cost the package a second,
/// path-tracking reader of every state type (about 25 KB gzipped, BENCHMARKS.md "Package
/// size"), and the config, which a person may have written, keeps its path.
fn read_state<S: DeserializeOwned>(bytes: &[u8]) -> Result<S> {
    serde_json::from_slice(bytes).map_err(|e| Error::Snapshot(format!("in `state`: {e}")))
}

/// The snapshot `bytes` with its checksum recomputed from its content, for a snapshot edited on
/// purpose: the tests that probe the checks behind the checksum (a wrong length, a missing
/// generator), or a tool that migrates saved labs. A damaged snapshot resealed loads whatever
/// the damage left, so nothing that restores a lab calls it. Refuses bytes that are not a
/// snapshot's envelope.
pub fn reseal(bytes: &[u8]) -> Result<Vec<u8>> {
    let sealed: Sealed = read("", bytes)?;
    let envelope = Envelope {
        format: &sealed.format,
        lab: &sealed.lab,
        version: sealed.version,
        checksum: checksum(sealed.config, sealed.state),
        config: sealed.config,
        state: sealed.state,
    };
    serde_json::to_vec(&envelope).map_err(|e| Error::Snapshot(format!("cannot reseal: {e}")))
}

/// Reads `bytes` as a `T`, naming the path (under `within`, a top-level field) of a field that
/// does not read as its type.
fn read<'de, T: Deserialize<'de>>(within: &str, bytes: &'de [u8]) -> Result<T> {
    let mut deserializer = serde_json::Deserializer::from_slice(bytes);
    serde_path_to_error::deserialize(&mut deserializer).map_err(|e| {
        let path = match (within, e.path().to_string()) {
            ("", path) => path,
            (within, path) if path == "." => within.to_string(),
            // An index joins without a dot, as within one path (`state[3].design`).
            (within, path) if path.starts_with('[') => format!("{within}{path}"),
            (within, path) => format!("{within}.{path}"),
        };
        Error::Snapshot(format!("at `{path}`: {}", e.into_inner()))
    })
}

/// Copies a restored vector into the lab's own, which must have its length.
pub fn copy_into(what: &'static str, dst: &mut [f32], src: &[f32]) -> Result<()> {
    if dst.len() != src.len() {
        return Err(Error::ShapeMismatch {
            what,
            expected: format!("{} numbers", dst.len()),
            got: format!("{} numbers", src.len()),
        });
    }
    dst.copy_from_slice(src);
    Ok(())
}

/// Largest count (steps, updates, episodes) a snapshot may hold: 2^53, past any real run and
/// far from overflowing when the lab counts on.
pub const MAX_COUNT: u64 = 1 << 53;

/// Refuses a restored count above [`MAX_COUNT`].
pub fn check_count(what: &str, value: u64) -> Result<()> {
    if value > MAX_COUNT {
        return Err(Error::Snapshot(format!("{what} is {value}, more than a run counts (2^53)")));
    }
    Ok(())
}

/// Refuses the first of `(what, numbers held, numbers expected)` whose counts differ.
pub fn check_lengths(lengths: &[(&'static str, usize, usize)]) -> Result<()> {
    match lengths.iter().find(|(_, got, want)| got != want) {
        Some(&(what, got, want)) => Err(Error::ShapeMismatch {
            what,
            expected: format!("{want} numbers"),
            got: format!("{got} numbers"),
        }),
        None => Ok(()),
    }
}

/// Refuses a restored value that is NaN or infinite.
pub fn check_finite(what: &'static str, values: &[f32]) -> Result<()> {
    match values.iter().position(|v| !v.is_finite()) {
        Some(i) => Err(Error::NotFinite { what, index: Some(i), value: values[i] as f64 }),
        None => Ok(()),
    }
}

/// `values` as base64 (standard alphabet, padded) of their little-endian bytes.
pub fn encode_floats(values: &[f32]) -> String {
    let bytes: Vec<u8> = values.iter().flat_map(|v| v.to_le_bytes()).collect();
    STANDARD.encode(bytes)
}

/// The floats [`encode_floats`] wrote; `None` for text that is not base64 of whole floats.
pub fn decode_floats(text: &str) -> Option<Vec<f32>> {
    let bytes = STANDARD.decode(text).ok()?;
    if !bytes.len().is_multiple_of(4) {
        return None;
    }
    Some(bytes.chunks_exact(4).map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]])).collect())
}

/// `#[serde(with = "crate::snapshot::floats")]` for a `Vec<f32>`: stored by [`encode_floats`].
pub mod floats {
    use serde::{Deserialize, Deserializer, Serializer, de};

    /// Writes the vector as base64 of its little-endian bytes.
    pub fn serialize<S: Serializer>(values: &[f32], serializer: S) -> Result<S::Ok, S::Error> {
        serializer.serialize_str(&crate::snapshot::encode_floats(values))
    }

    /// Reads what [`serialize`] wrote.
    pub fn deserialize<'de, D: Deserializer<'de>>(deserializer: D) -> Result<Vec<f32>, D::Error> {
        let text = String::deserialize(deserializer)?;
        crate::snapshot::decode_floats(&text)
            .ok_or_else(|| de::Error::custom("not base64 of little-endian f32 values"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn floats_round_trip_bit_for_bit() {
        let values = [0.0, -0.0, 1.5, f32::MIN_POSITIVE, f32::MAX, 1e-40];
        let back = decode_floats(&encode_floats(&values)).unwrap();
        assert_eq!(
            values.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
            back.iter().map(|v| v.to_bits()).collect::<Vec<_>>()
        );
        assert_eq!(decode_floats("AAA="), None, "two bytes are not a float");
    }

    #[test]
    fn foreign_snapshots_are_refused_by_name() {
        let bytes = encode("maze", &1u32, &2u32);
        let err = decode::<u32, u32>("deep", &bytes).unwrap_err().to_string();
        assert!(err.contains("of the maze lab, not of the deep lab"), "{err}");
        let err = decode::<u32, u32>("deep", b"{\"a\":1}").unwrap_err().to_string();
        assert!(err.contains("not a snapshot"), "{err}");
        let bytes = String::from_utf8(encode("deep", &1u32, &2u32)).unwrap();
        let err =
            decode::<u32, u32>("deep", bytes.replace("\"version\":2", "\"version\":9").as_bytes())
                .unwrap_err()
                .to_string();
        assert!(err.contains("snapshot version 9, this build reads version 2"), "{err}");
        assert_eq!(decode::<u32, u32>("deep", encode("deep", &1u32, &2u32).as_slice()), Ok((1, 2)));
    }

    /// A config and a state with text enough to corrupt: numbers, strings and base64 floats.
    #[derive(Debug, PartialEq, Serialize, Deserialize)]
    struct Weights {
        name: String,
        steps: u64,
        #[serde(with = "floats")]
        values: Vec<f32>,
        scale: f64,
    }

    fn weights() -> Weights {
        Weights { name: "net".into(), steps: 1234, values: vec![0.5, -1.25, 3.0], scale: 0.0625 }
    }

    #[test]
    fn a_snapshot_with_any_one_byte_changed_in_its_content_is_refused() {
        let bytes = encode("deep", &weights(), &weights());
        assert_eq!(decode("deep", &bytes), Ok((weights(), weights())));
        let text = String::from_utf8(bytes.clone()).unwrap();
        let content = text.find("\"config\":").unwrap() + "\"config\":".len();
        let mut refused = 0;
        for i in content..bytes.len() - 1 {
            // A digit becomes another digit, anything else a digit: text that still parses
            // where it can, as a stray digit would.
            let mut changed = bytes.clone();
            changed[i] = if changed[i] == b'7' {
                b'3'
            } else if changed[i].is_ascii_digit() {
                b'7'
            } else {
                b'1'
            };
            if let Err(Error::Snapshot(why)) = decode::<Weights, Weights>("deep", &changed) {
                refused += 1;
                if bytes[i].is_ascii_digit() {
                    assert!(why.contains("does not match its checksum"), "byte {i}: {why}");
                }
            } else {
                panic!("byte {i} changed ({:?}) and the snapshot still loads", bytes[i] as char);
            }
        }
        assert_eq!(refused, bytes.len() - 1 - content);
        // The checksum's own digits are checked too.
        let at = text.find("crc32:").unwrap() + "crc32:".len();
        let mut changed = bytes.clone();
        changed[at] = if changed[at] == b'0' { b'1' } else { b'0' };
        let err = decode::<Weights, Weights>("deep", &changed).unwrap_err().to_string();
        assert!(err.contains("does not match its checksum"), "{err}");
        // Resealed on purpose, an edit loads (and the intact snapshot reseals to itself).
        assert_eq!(reseal(&bytes).unwrap(), bytes);
        let edited = text.replacen("1234", "1235", 1);
        assert!(decode::<Weights, Weights>("deep", edited.as_bytes()).is_err());
        let (config, _) =
            decode::<Weights, Weights>("deep", &reseal(edited.as_bytes()).unwrap()).unwrap();
        assert_eq!(config.steps, 1235);
    }

    #[test]
    fn version_two_is_version_one_with_a_checksum() {
        #[derive(Serialize)]
        struct VersionOne<'a> {
            format: &'a str,
            lab: &'a str,
            version: u32,
            config: &'a Weights,
            state: &'a Weights,
        }
        let v1 = VersionOne {
            format: FORMAT,
            lab: "deep",
            version: 1,
            config: &weights(),
            state: &weights(),
        };
        let v1 = serde_json::to_string(&v1).unwrap();
        let v2 = String::from_utf8(encode("deep", &weights(), &weights())).unwrap();
        let checksum = &v2[v2.find(",\"checksum\"").unwrap()..v2.find(",\"config\"").unwrap()];
        assert_eq!(checksum.len(), ",\"checksum\":\"crc32:12345678\"".len(), "{checksum}");
        assert_eq!(v2.replacen(checksum, "", 1).replacen("\"version\":2", "\"version\":1", 1), v1);
        let err = decode::<Weights, Weights>("deep", v1.as_bytes()).unwrap_err().to_string();
        assert!(
            err.contains("snapshot version 1, from before snapshots carried a checksum"),
            "{err}"
        );
    }

    #[test]
    fn a_field_of_the_wrong_type_is_named_by_its_path() {
        let wrong = br#"{"name":"n","steps":"x","values":"","scale":1}"#;
        let err = read::<Weights>("config", wrong).unwrap_err().to_string();
        assert!(err.contains("at `config.steps`"), "{err}");
        let err = read::<Weights>("", b"7").unwrap_err().to_string();
        assert!(err.contains("at `.`"), "{err}");
    }

    #[test]
    fn a_state_value_of_the_wrong_type_is_named_by_its_position() {
        let wrong = br#"[{"name":"n","steps":"x","values":"","scale":1}]"#;
        let err = read_state::<Vec<Weights>>(wrong).unwrap_err().to_string();
        assert!(
            err.contains("in `state`: invalid type: string \"x\"") && err.contains("column 24"),
            "{err}"
        );
    }
}
