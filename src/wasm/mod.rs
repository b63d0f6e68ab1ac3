//! Thin `#[wasm_bindgen]` facades over the core. They convert types and errors and hold large
//! state behind opaque handles; no logic lives here. Every fallible call returns `ThrownError` (wasm-bindgen converts
//! our `Error` through its `std::error::Error` impl with `?`), so a bad input throws a readable JS `Error` and never panics the instance.
//!
//! Every argument is checked here before it is used, with the helpers below: numbers cross as
//! `f64` (a `u32` parameter would wrap -1 to 4,294,967,295, and NaN or `'abc'` to 0), strings and
//! arrays as `JsValue` (the generated glue would otherwise copy, or trap on, a number or object
//! before Rust sees it). Each refusal names the method, the argument and its bound:
//! "MazeLab.advance: `steps` must be an integer in [0, 1000000], got -1".

#[cfg(feature = "bench")]
pub mod bench;
pub mod codesign;
pub mod crawler;
pub mod deep;
pub mod envs;
pub mod error;
pub mod experiment;
pub mod export;
pub mod light_snake;
pub mod maze;
pub mod snake_game;
pub mod snapshot;
pub mod student;
pub mod task;
pub mod types;

use js_sys::{Array, Float32Array, Float64Array, JsString, Object, Reflect, Uint8Array};

use crate::wasm::error::ThrownError;
use wasm_bindgen::JsCast;
use wasm_bindgen::prelude::*;

/// Most steps (or ticks, updates, games) one call may run: calls come in slices from the page,
/// so a bound only stops a stray huge count from hanging the worker.
pub(crate) const MAX_STEPS_PER_CALL: u32 = 1_000_000;
/// Most steps per call for the learners whose step costs milliseconds (SAC, DQN, the co-design
/// job): 10,000 steps is seconds to minutes of work.
pub(crate) const MAX_DEEP_STEPS_PER_CALL: u32 = 10_000;
/// Largest index (history offsets, cells, links) a call accepts; larger ones are out of range
/// of anything the labs hold.
pub(crate) const MAX_INDEX: u32 = crate::lab::page::MAX_INDEX;
/// Seeds are integers JS numbers represent exactly: 0 ..= 2^53 - 1 (`Number.MAX_SAFE_INTEGER`).
pub(crate) const MAX_SEED: f64 = 9_007_199_254_740_991.0;
/// Longest JSON text (UTF-16 code units, as `String.length` counts) an import or resume reads:
/// 64 Mi, well above the largest saved policy or co-design state.
pub(crate) const MAX_JSON_CHARS: u32 = crate::lab::page::MAX_TEXT_CHARS;
/// Largest lab snapshot a restore reads: half the wasm memory limit, far above the largest
/// lab (the crawler's full 100,000-transition replay is about 30 MB).
pub(crate) const MAX_SNAPSHOT_BYTES: u32 = 512 << 20;
/// Longest name (mode, arena, reward, learner) a call reads.
pub(crate) const MAX_NAME_CHARS: u32 = crate::lab::page::MAX_NAME_CHARS;
/// Longest observation or design array a call reads.
pub(crate) const MAX_VECTOR_LEN: u32 = 4096;

/// `value` as JS would print it (`Infinity`, not Rust's `inf`), for messages.
fn shown(value: f64) -> String {
    if value.is_infinite() {
        if value > 0.0 { "Infinity".into() } else { "-Infinity".into() }
    } else {
        value.to_string()
    }
}

/// An integer in `[0, max]` (`bound` is `max` as the message shows it), refused (NaN,
/// fractions, negatives, above `max`) with a message that names `method`, `name` and the bound.
fn integer(
    method: &str,
    name: &str,
    value: f64,
    max: f64,
    bound: &str,
) -> Result<f64, ThrownError> {
    if value.is_finite() && value >= 0.0 && value.fract() == 0.0 && value <= max {
        Ok(value)
    } else {
        Err(ThrownError::argument(
            name,
            format!("{method}: `{name}` must be an integer in [0, {bound}], got {}", shown(value)),
        ))
    }
}

/// A count or index: an integer in `[0, max]`.
pub(crate) fn count(method: &str, name: &str, value: f64, max: u32) -> Result<usize, ThrownError> {
    integer(method, name, value, max as f64, &max.to_string()).map(|v| v as usize)
}

/// A seed: an integer in `[0, 2^53 - 1]`.
pub(crate) fn seed(method: &str, name: &str, value: f64) -> Result<u64, ThrownError> {
    integer(method, name, value, MAX_SEED, "2^53 - 1").map(|v| v as u64)
}

/// A finite number in `[lo, hi]`.
pub(crate) fn number(
    method: &str,
    name: &str,
    value: f64,
    lo: f64,
    hi: f64,
) -> Result<f64, ThrownError> {
    if value.is_finite() && value >= lo && value <= hi {
        Ok(value)
    } else {
        Err(ThrownError::argument(
            name,
            format!("{method}: `{name}` must be a number in [{lo}, {hi}], got {}", shown(value)),
        ))
    }
}

/// What `value` is, for messages: `typeof`, with `null` and arrays told apart.
pub(crate) fn type_name(value: &JsValue) -> String {
    if value.is_null() {
        "null".into()
    } else if Array::is_array(value) {
        "array".into()
    } else {
        value.js_typeof().as_string().unwrap_or_default()
    }
}

/// A string of at most `max_chars` UTF-16 units, its length checked before it is copied.
pub(crate) fn string(
    method: &str,
    name: &str,
    value: &JsValue,
    max_chars: u32,
) -> Result<String, ThrownError> {
    let text = value.dyn_ref::<JsString>().ok_or_else(|| {
        ThrownError::argument(
            name,
            format!("{method}: `{name}` must be a string, got {}", type_name(value)),
        )
    })?;
    if text.length() > max_chars {
        return Err(ThrownError::argument(
            name,
            format!(
                "{method}: `{name}` must be at most {max_chars} characters long, got {}",
                text.length()
            ),
        ));
    }
    Ok(String::from(text))
}

/// An optional string: `undefined` or `null` is `None`.
pub(crate) fn optional_string(
    method: &str,
    name: &str,
    value: &JsValue,
    max_chars: u32,
) -> Result<Option<String>, ThrownError> {
    if value.is_undefined() || value.is_null() {
        return Ok(None);
    }
    string(method, name, value, max_chars).map(Some)
}

/// Numbers from a `Float32Array`, a `Float64Array` or an array of numbers, at most `max_len`.
pub(crate) fn numbers(
    method: &str,
    name: &str,
    value: &JsValue,
    max_len: u32,
) -> Result<Vec<f64>, ThrownError> {
    let wrong = || {
        ThrownError::argument(
            name,
            format!(
                "{method}: `{name}` must be a Float32Array, a Float64Array or an array of numbers, \
             got {}",
                type_name(value)
            ),
        )
    };
    let too_long = |len: u32| {
        ThrownError::argument(
            name,
            format!("{method}: `{name}` must hold at most {max_len} numbers, got {len}"),
        )
    };
    if let Some(array) = value.dyn_ref::<Float32Array>() {
        if array.length() > max_len {
            return Err(too_long(array.length()));
        }
        return Ok(array.to_vec().into_iter().map(f64::from).collect());
    }
    if let Some(array) = value.dyn_ref::<Float64Array>() {
        if array.length() > max_len {
            return Err(too_long(array.length()));
        }
        return Ok(array.to_vec());
    }
    if !Array::is_array(value) {
        return Err(wrong());
    }
    let array = Array::from(value);
    if array.length() > max_len {
        return Err(too_long(array.length()));
    }
    array
        .iter()
        .map(|x| {
            x.as_f64().ok_or_else(|| {
                ThrownError::argument(
                    name,
                    format!("{method}: `{name}` must hold numbers only, got {}", type_name(&x)),
                )
            })
        })
        .collect()
}

/// Bytes from a `Uint8Array` of at most `max_len`, its length checked before it is copied.
pub(crate) fn bytes(
    method: &str,
    name: &str,
    value: &JsValue,
    max_len: u32,
) -> Result<Vec<u8>, ThrownError> {
    let array = value.dyn_ref::<Uint8Array>().ok_or_else(|| {
        ThrownError::argument(
            name,
            format!("{method}: `{name}` must be a Uint8Array, got {}", kind_name(value)),
        )
    })?;
    if array.length() > max_len {
        return Err(ThrownError::argument(
            name,
            format!("{method}: `{name}` must hold at most {max_len} bytes, got {}", array.length()),
        ));
    }
    Ok(array.to_vec())
}

/// Deepest nesting a config is read to (the deepest real one is 4 levels); it also stops a
/// cyclic object before it overflows the stack.
const MAX_CONFIG_DEPTH: usize = 16;

/// What a non-plain value is, for messages: `array`, the class name (`Map`, `Date`) or `typeof`.
pub(crate) fn kind_name(value: &JsValue) -> String {
    if Array::is_array(value) || !value.is_object() {
        return type_name(value);
    }
    let constructor = Reflect::get(value, &JsValue::from_str("constructor")).ok();
    let name = constructor.and_then(|c| Reflect::get(&c, &JsValue::from_str("name")).ok());
    name.and_then(|n| n.as_string()).filter(|n| !n.is_empty()).unwrap_or_else(|| "object".into())
}

/// Whether `value` is an object literal (its prototype `Object.prototype` or null).
pub(crate) fn is_plain_object(value: &JsValue) -> bool {
    if !value.is_object() || Array::is_array(value) {
        return false;
    }
    let proto = Object::get_prototype_of(value);
    proto.is_null()
        || JsValue::from(proto) == JsValue::from(Object::get_prototype_of(&Object::new()))
}

/// A config value as serde reads it, taken from the JS value itself (not JSON text): every object
/// in it must be plain (a `Map`, a class instance or a typed array would read as `{}` or by
/// position), every number finite (NaN and Infinity are never a setting; JSON text turned them
/// into `null`, which meant "the default"), and `undefined` fields are absent. `path` is where
/// `value` sits (empty for the whole config), for the message.
fn config_value(
    value: &JsValue,
    path: &str,
    depth: usize,
) -> Result<serde_json::Value, ThrownError> {
    use serde_json::Value;
    let at = |what: String| {
        ThrownError::config_format(path, format!("invalid config at `{path}`: {what}"))
    };
    if depth > MAX_CONFIG_DEPTH {
        return Err(at(format!("nested deeper than {MAX_CONFIG_DEPTH} levels")));
    }
    if value.is_null() || value.is_undefined() {
        return Ok(Value::Null);
    }
    if let Some(b) = value.as_bool() {
        return Ok(Value::Bool(b));
    }
    if let Some(text) = value.as_string() {
        return Ok(Value::String(text));
    }
    if let Some(x) = value.as_f64() {
        if !x.is_finite() {
            return Err(at(format!("must be a finite number, got {}", shown(x))));
        }
        // Integral numbers past 2^53 - 1 stay floats: an integer field refuses them instead of
        // reading a rounded value.
        return Ok(if x.fract() == 0.0 && x.abs() <= MAX_SEED {
            if x >= 0.0 { Value::from(x as u64) } else { Value::from(x as i64) }
        } else {
            Value::from(x)
        });
    }
    if Array::is_array(value) {
        return Array::from(value)
            .iter()
            .enumerate()
            .map(|(i, item)| config_value(&item, &format!("{path}[{i}]"), depth + 1))
            .collect::<Result<Vec<_>, _>>()
            .map(Value::Array);
    }
    if !is_plain_object(value) {
        let kind = if value.is_object() { "a plain object" } else { "a number, string or object" };
        return Err(at(format!("must be {kind}, got {}", kind_name(value))));
    }
    let mut fields = serde_json::Map::new();
    for entry in Object::entries(value.unchecked_ref()).iter() {
        let entry = Array::from(&entry);
        let (key, inner) = (entry.get(0).as_string().unwrap_or_default(), entry.get(1));
        if inner.is_undefined() {
            continue;
        }
        let inner_path = if path.is_empty() { key.clone() } else { format!("{path}.{key}") };
        fields.insert(key, config_value(&inner, &inner_path, depth + 1)?);
    }
    Ok(Value::Object(fields))
}

/// Reads a config from the JS value itself: a plain object (or `undefined`/`null` for all
/// defaults), converted by [`config_value`] and then read field by field (as its JSON text:
/// [`crate::error::config_from_value`]), so an error names the field path ("invalid config at
/// `learning.epsilon`: invalid type: integer `1`, expected struct EpsilonSchedule"). `undefined` and `null` optional fields are absent.
///
/// Not `serde-wasm-bindgen`: its 0.6 struct reader looks up only the struct's own field names,
/// so `deny_unknown_fields` never fires and a `Map` or an array reads as all defaults.
pub(crate) fn config_from_js<T: serde::de::DeserializeOwned + Default>(
    value: &JsValue,
) -> Result<T, ThrownError> {
    if value.is_undefined() || value.is_null() {
        return Ok(T::default());
    }
    Ok(crate::error::config_from_value(&config_json(value)?)?)
}

/// A config (or any plain data a facade reads the same way: a command's state) as a JSON value,
/// checked as [`config_from_js`] checks it; `undefined` and `null` are `null`.
pub(crate) fn config_json(value: &JsValue) -> Result<serde_json::Value, ThrownError> {
    if value.is_undefined() || value.is_null() {
        return Ok(serde_json::Value::Null);
    }
    if !is_plain_object(value) {
        return Err(ThrownError::config_format(
            "",
            format!("invalid config: config must be a plain object, got {}", kind_name(value)),
        ));
    }
    config_value(value, "", 0)
}

/// Hands a serde value to JS as a plain object.
pub(crate) fn to_js<T: serde::Serialize>(value: &T) -> Result<JsValue, ThrownError> {
    let json = serde_json::to_string(value).map_err(|e| ThrownError::internal(&e.to_string()))?;
    js_sys::JSON::parse(&json).map_err(|_| ThrownError::internal("internal: produced invalid JSON"))
}

/// A flat record's layout for JS: `{fields: {name: offset, ...}, length}`, so the page reads
/// named fields instead of magic indices and never keeps its own copy of a field count.
pub(crate) fn record_layout(names: &[&str]) -> serde_json::Value {
    crate::env::registry::render::record_json(names)
}

/// The crate version, for the page's footer and for bug reports.
#[wasm_bindgen]
pub fn version() -> String {
    env!("CARGO_PKG_VERSION").to_string()
}
