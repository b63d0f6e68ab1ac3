//! Versioned policy files: JSON that names its format version, task, kind and shape, so that a
//! file for another task or shape is refused with a message instead of being misread.
//!
//! A file's `data` is counted before it is read: a file whose layers hold more numbers than its
//! shape allows is refused naming the shape, without materialising them (a 40 MB file of `0,`
//! is 20 million numbers, over a gigabyte as parsed JSON values).

use std::cell::{Cell, RefCell};
use std::fmt;

use serde::de::{
    self, DeserializeOwned, DeserializeSeed, IgnoredAny, MapAccess, SeqAccess, Visitor,
};
use serde::{Deserialize, Deserializer, Serialize};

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
    count_data(json, expect.shape)?;
    let file: serde_json::Value = crate::error::json_from_str(json)
        .map_err(|e| Error::PolicyFile(format!("bad \"data\": {e}")))?;
    let data = file.get("data").cloned().unwrap_or_default();
    T::deserialize(&data).map_err(|e| match null_entry(&data, "data") {
        Some(entry) => Error::PolicyFile(format!("{entry} is null, not a number")),
        None => Error::PolicyFile(format!("bad \"data\": {e}")),
    })
}

/// The most numbers the `data` of a policy of `shape` can hold, of every kind: the weights and
/// biases between adjacent sizes, twice over (a SAC actor's head has two outputs per action, and
/// gSDE's σ is as large as the last layer), each layer's two sizes, a few scalars. A file with
/// more holds layers of another shape than the one it names.
fn most_numbers(shape: &[usize]) -> u64 {
    let sizes: Vec<u64> = shape.iter().map(|&s| s as u64).collect();
    let pairs = sizes.windows(2).fold(0u64, |acc, w| acc.saturating_add(w[0].saturating_mul(w[1])));
    let sum = sizes.iter().fold(0u64, |acc, &s| acc.saturating_add(s));
    pairs
        .saturating_mul(2)
        .saturating_add(sum.saturating_mul(2))
        .saturating_add(2 * sizes.len() as u64 + 8)
}

/// Counts the numbers under the file's `data` without keeping any, refusing the file at the
/// first number past [`most_numbers`] of its shape, naming where it is.
fn count_data(json: &str, shape: &[usize]) -> Result<()> {
    let counter = Counter { left: Cell::new(most_numbers(shape)), over: RefCell::new(None) };
    let mut deserializer = serde_json::Deserializer::from_str(json);
    let counted = FileSeed(&counter).deserialize(&mut deserializer);
    match (counter.over.into_inner(), counted) {
        (Some(path), _) => Err(Error::PolicyFile(format!(
            "{path} is past the {} numbers a policy of shape {shape:?} holds at most: its layers \
             do not have the shape the file names",
            most_numbers(shape)
        ))),
        (None, Err(e)) => Err(Error::PolicyFile(format!("not a JSON policy object ({e})"))),
        (None, Ok(())) => Ok(()),
    }
}

/// The numbers still allowed, and the path of the first one past them.
struct Counter {
    left: Cell<u64>,
    over: RefCell<Option<String>>,
}

/// Where a value is in the file, built into text only for the message.
enum Place<'a> {
    Data,
    Field(&'a str, &'a Place<'a>),
    Item(usize, &'a Place<'a>),
}

impl fmt::Display for Place<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Place::Data => f.write_str("data"),
            Place::Field(key, parent) => write!(f, "{parent}.{key}"),
            Place::Item(i, parent) => write!(f, "{parent}[{i}]"),
        }
    }
}

/// The file's top level: counts `data`, skips the rest.
struct FileSeed<'c>(&'c Counter);

impl<'de> DeserializeSeed<'de> for FileSeed<'_> {
    type Value = ();
    fn deserialize<D: Deserializer<'de>>(
        self,
        deserializer: D,
    ) -> std::result::Result<(), D::Error> {
        deserializer.deserialize_map(self)
    }
}

impl<'de> Visitor<'de> for FileSeed<'_> {
    type Value = ();
    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("a policy file object")
    }
    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> std::result::Result<(), A::Error> {
        while let Some(key) = map.next_key::<std::borrow::Cow<'de, str>>()? {
            if key == "data" {
                map.next_value_seed(Count { counter: self.0, place: &Place::Data })?;
            } else {
                map.next_value::<IgnoredAny>()?;
            }
        }
        Ok(())
    }
}

/// Any value under `data`, at `place`.
struct Count<'c, 'p> {
    counter: &'c Counter,
    place: &'p Place<'p>,
}

impl Count<'_, '_> {
    fn number<E: de::Error>(self) -> std::result::Result<(), E> {
        let left = self.counter.left.get();
        if left == 0 {
            *self.counter.over.borrow_mut() = Some(self.place.to_string());
            return Err(E::custom("too many numbers"));
        }
        self.counter.left.set(left - 1);
        Ok(())
    }
}

impl<'de> DeserializeSeed<'de> for Count<'_, '_> {
    type Value = ();
    fn deserialize<D: Deserializer<'de>>(
        self,
        deserializer: D,
    ) -> std::result::Result<(), D::Error> {
        deserializer.deserialize_any(self)
    }
}

impl<'de> Visitor<'de> for Count<'_, '_> {
    type Value = ();
    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("any JSON value")
    }
    fn visit_u64<E: de::Error>(self, _: u64) -> std::result::Result<(), E> {
        self.number()
    }
    fn visit_i64<E: de::Error>(self, _: i64) -> std::result::Result<(), E> {
        self.number()
    }
    fn visit_f64<E: de::Error>(self, _: f64) -> std::result::Result<(), E> {
        self.number()
    }
    fn visit_str<E: de::Error>(self, _: &str) -> std::result::Result<(), E> {
        Ok(())
    }
    fn visit_bool<E: de::Error>(self, _: bool) -> std::result::Result<(), E> {
        Ok(())
    }
    fn visit_unit<E: de::Error>(self) -> std::result::Result<(), E> {
        Ok(())
    }
    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> std::result::Result<(), A::Error> {
        let mut i = 0;
        while seq
            .next_element_seed(Count { counter: self.counter, place: &Place::Item(i, self.place) })?
            .is_some()
        {
            i += 1;
        }
        Ok(())
    }
    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> std::result::Result<(), A::Error> {
        while let Some(key) = map.next_key::<std::borrow::Cow<'de, str>>()? {
            map.next_value_seed(Count {
                counter: self.counter,
                place: &Place::Field(&key, self.place),
            })?;
        }
        Ok(())
    }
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
