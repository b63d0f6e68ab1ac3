//! Lab snapshots: a lab's whole learning state (networks with their optimiser state, tables,
//! replay, generators, history, counters) as bytes a page can keep in IndexedDB and a later
//! page can resume from, bit for bit.
//!
//! A snapshot is UTF-8 JSON: an envelope naming the format, the lab and the version, the lab's
//! config and its state. Float vectors (weights, moments, replay rows) are stored as base64 of
//! their little-endian bytes ([`floats`]), a third the size of decimal text and exact. Loading
//! is checked at every step: a foreign or corrupt snapshot is an [`Error::Snapshot`] naming
//! what is wrong, and each restored vector must have the length the freshly built lab has
//! ([`copy_into`]), so a snapshot never builds a lab its config would not.

use base64::Engine;
use base64::engine::general_purpose::STANDARD;
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};

/// The envelope's `format` field: tells a snapshot from any other JSON.
pub const FORMAT: &str = "snakelab-snapshot";

/// The snapshot layout's version; a snapshot of another version is refused.
pub const VERSION: u32 = 1;

/// What identifies a snapshot, read before the rest so a foreign file gets a clear message.
#[derive(Deserialize)]
struct Header {
    format: Option<String>,
    lab: Option<String>,
    version: Option<u32>,
}

#[derive(Serialize)]
struct Envelope<'a, C, S> {
    format: &'static str,
    lab: &'a str,
    version: u32,
    config: &'a C,
    state: &'a S,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Loaded<C, S> {
    #[allow(dead_code)] // checked through `Header` first
    format: String,
    #[allow(dead_code)]
    lab: String,
    #[allow(dead_code)]
    version: u32,
    config: C,
    state: S,
}

/// The snapshot of lab `lab` (its name, e.g. `deep`) with this config and state.
pub fn encode<C: Serialize, S: Serialize>(lab: &str, config: &C, state: &S) -> Vec<u8> {
    let envelope = Envelope { format: FORMAT, lab, version: VERSION, config, state };
    // Serializing plain data to a Vec cannot fail; keep an empty snapshot (which `decode`
    // refuses) rather than panic if it somehow does.
    serde_json::to_vec(&envelope).unwrap_or_default()
}

/// The config and state of a snapshot of lab `lab`; refuses bytes that are not a snapshot, a
/// snapshot of another lab or version, and any field that does not read as its type (naming
/// its path).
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
    if header.version != Some(VERSION) {
        return Err(Error::Snapshot(format!(
            "snapshot version {:?}, this build reads version {VERSION}",
            header.version
        )));
    }
    let mut deserializer = serde_json::Deserializer::from_slice(bytes);
    let loaded: Loaded<C, S> =
        serde_path_to_error::deserialize(&mut deserializer).map_err(|e| {
            let path = e.path().to_string();
            Error::Snapshot(format!("at `{path}`: {}", e.into_inner()))
        })?;
    Ok((loaded.config, loaded.state))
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
            decode::<u32, u32>("deep", bytes.replace("\"version\":1", "\"version\":9").as_bytes())
                .unwrap_err()
                .to_string();
        assert!(err.contains("version Some(9)"), "{err}");
        assert_eq!(decode::<u32, u32>("deep", encode("deep", &1u32, &2u32).as_slice()), Ok((1, 2)));
    }
}
