//! Thin `#[wasm_bindgen]` facades over the core. They convert types and errors and hold large
//! state behind opaque handles; no logic lives here. Every fallible call returns `JsError` (wasm-bindgen converts
//! our `Error` through its `std::error::Error` impl with `?`), so a bad input throws a readable JS `Error` and never panics the instance.

#[cfg(feature = "bench")]
pub mod bench;
pub mod codesign;
pub mod crawler;
pub mod deep;
pub mod light_snake;
pub mod maze;
pub mod snake_game;

use wasm_bindgen::prelude::*;

/// Reads a plain JS object (or `undefined` for all defaults) as a serde config.
pub(crate) fn config_from_js<T: serde::de::DeserializeOwned + Default>(
    value: &JsValue,
) -> Result<T, JsError> {
    if value.is_undefined() || value.is_null() {
        return Ok(T::default());
    }
    let json = js_sys::JSON::stringify(value)
        .map_err(|_| JsError::new("config must be a plain object"))?;
    let text = json.as_string().unwrap_or_default();
    serde_json::from_str(&text).map_err(|e| JsError::new(&format!("invalid config: {e}")))
}

/// Hands a serde value to JS as a plain object.
pub(crate) fn to_js<T: serde::Serialize>(value: &T) -> Result<JsValue, JsError> {
    let json = serde_json::to_string(value).map_err(|e| JsError::new(&e.to_string()))?;
    js_sys::JSON::parse(&json).map_err(|_| JsError::new("internal: produced invalid JSON"))
}

/// The crate version, for the page's footer and for bug reports.
#[wasm_bindgen]
pub fn version() -> String {
    env!("CARGO_PKG_VERSION").to_string()
}
