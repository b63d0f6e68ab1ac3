//! What a facade call throws: a JS `Error` carrying, besides its message, the `kind` of the
//! refusal and the `field` it is about, so a caller tells a bad config field from a bad argument
//! or a corrupt snapshot without parsing messages.

use js_sys::Reflect;
use wasm_bindgen::prelude::*;

#[wasm_bindgen(typescript_custom_section)]
const ERROR_KIND: &str = r#"
/**
 * What went wrong, as every `Error` the package throws names it in `kind` (the crate's
 * `ERROR_KINDS`): `"argument"` (an argument of a call that is not what it must be),
 * `"config"` (a config value out of its range), `"config-format"` (a config that does not
 * read: wrong type, unknown field, NaN), `"too-large"` (a config needing more memory than a lab
 * may have), `"maze"`, `"action"`, `"not-finite"`, `"shape"`, `"episode-over"`,
 * `"policy-file"`, `"design"`, `"codesign"`, `"snapshot"`, `"agent"` (a student's agent threw
 * or returned what the task cannot use), or `"internal"` (a bug).
 */
export type SnakelabErrorKind = "config" | "config-format" | "too-large" | "maze" | "action" | "not-finite" | "shape" | "episode-over" | "policy-file" | "design" | "codesign" | "snapshot" | "agent" | "argument" | "internal";

/**
 * The `Error` every call of the package throws for bad input: `message` says what is wrong,
 * `kind` what family of refusal it is, `field` the config field's path (`"sac.batch_size"`) or
 * the argument's name (`"steps"`), or `null` when it is about no one field.
 */
export interface SnakelabError extends Error {
  kind: SnakelabErrorKind;
  field: string | null;
}
"#;

/// A refusal on its way to JS, thrown as an `Error` with `message`, `kind` (one of
/// [`crate::error::ERROR_KINDS`]) and `field` (`null` when the refusal is about no one field).
pub struct ThrownError {
    message: String,
    kind: &'static str,
    field: Option<String>,
}

impl ThrownError {
    /// The argument `name` of a call is not what it must be (`message` says how).
    pub(crate) fn argument(name: &str, message: String) -> Self {
        ThrownError { message, kind: "argument", field: Some(name.to_string()) }
    }

    /// A config that does not read at `path` (empty for the whole config), found before serde
    /// sees it (a `Map`, a NaN, nesting too deep).
    pub(crate) fn config_format(path: &str, message: String) -> Self {
        let field = (!path.is_empty()).then(|| path.to_string());
        ThrownError { message, kind: "config-format", field }
    }

    /// A bug: a result the facade could not hand over, or a benchmark handle used before its
    /// setup call.
    pub(crate) fn internal(message: &str) -> Self {
        ThrownError { message: message.to_string(), kind: "internal", field: None }
    }
}

impl From<crate::Error> for ThrownError {
    fn from(error: crate::Error) -> Self {
        ThrownError {
            message: error.to_string(),
            kind: error.kind(),
            field: error.field().map(str::to_string),
        }
    }
}

impl From<ThrownError> for JsValue {
    fn from(thrown: ThrownError) -> JsValue {
        let error = js_sys::Error::new(&thrown.message);
        let field = thrown.field.map_or(JsValue::NULL, |f| JsValue::from_str(&f));
        // Setting a plain property on a fresh `Error` cannot fail; were it to, the message
        // would still be thrown.
        let _ = Reflect::set(&error, &JsValue::from_str("kind"), &JsValue::from_str(thrown.kind));
        let _ = Reflect::set(&error, &JsValue::from_str("field"), &field);
        error.into()
    }
}
