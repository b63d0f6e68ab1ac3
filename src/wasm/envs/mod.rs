//! `Env` and `EnvBatch` for JS: every robot's environment on its own, with Gymnasium's contract,
//! so a page can bring its own agent. They convert over [`crate::env::registry`] and nothing more.
//! The TypeScript types are hand-written in `envs.d.ts` (included into the package's `.d.ts`).
//!
//! Spaces are `{type: "Discrete", n, dtype: "int64"}` or `{type: "Box", shape: [d], low, high,
//! dtype: "float32"}` (`low`/`high` Float32Arrays, ±Infinity where unbounded). A Discrete
//! observation is a number, a Box one a Float32Array; actions likewise (a Box action may also be
//! a Float64Array or an array of numbers).

pub mod batch;

use crate::wasm::error::ThrownError;
use js_sys::{Array, Float32Array, Object, Reflect};
use wasm_bindgen::prelude::*;

use crate::env::Step;
use crate::env::registry::{self, AnyEnv, Value};
use crate::space::Space;
use crate::wasm::{
    MAX_NAME_CHARS, MAX_VECTOR_LEN, config_from_js, count, numbers, seed, string, to_js,
};

#[wasm_bindgen(typescript_custom_section)]
const ENV_TYPES: &str = include_str!("envs.d.ts");

/// A plain object with these fields.
pub(crate) fn object(fields: &[(&str, JsValue)]) -> Result<JsValue, ThrownError> {
    let out = Object::new();
    for (key, value) in fields {
        Reflect::set(&out, &JsValue::from_str(key), value)
            .map_err(|_| ThrownError::internal("internal: could not build a result object"))?;
    }
    Ok(out.into())
}

/// A space as JS sees it (see the module doc).
pub(crate) fn space_js(space: &Space) -> Result<JsValue, ThrownError> {
    match space {
        Space::Discrete { n } => object(&[
            ("type", "Discrete".into()),
            ("n", (*n as f64).into()),
            ("dtype", "int64".into()),
        ]),
        Space::Box { low, high } => object(&[
            ("type", "Box".into()),
            ("shape", Array::of1(&(low.len() as f64).into()).into()),
            ("low", Float32Array::from(low.as_slice()).into()),
            ("high", Float32Array::from(high.as_slice()).into()),
            ("dtype", "float32".into()),
        ]),
    }
}

/// An observation as JS sees it: a number or a Float32Array.
fn value_js(value: &Value) -> JsValue {
    match value {
        Value::Index(i) => (*i as f64).into(),
        Value::Vector(v) => Float32Array::from(v.as_slice()).into(),
    }
}

/// Reads `config` as JSON (plain objects, finite numbers), naming `method` in a refusal.
pub(crate) fn env_config(config: &JsValue) -> Result<serde_json::Value, ThrownError> {
    config_from_js::<serde_json::Value>(config)
}

/// The env name argument, checked.
pub(crate) fn env_name(method: &str, name: &JsValue) -> Result<String, ThrownError> {
    string(method, "name", name, MAX_NAME_CHARS)
}

/// `step`'s action for `space`: an integer below `n`, or `dim` finite numbers.
fn action(method: &str, space: &Space, value: &JsValue) -> Result<Value, ThrownError> {
    match space {
        Space::Discrete { n } => {
            let x = value.as_f64().ok_or_else(|| {
                ThrownError::argument(
                    "action",
                    format!("{method}: `action` must be an integer in [0, {}]", n - 1),
                )
            })?;
            Ok(Value::Index(count(method, "action", x, n.saturating_sub(1) as u32)?))
        }
        Space::Box { low, .. } => {
            let x = numbers(method, "action", value, MAX_VECTOR_LEN)?;
            if x.len() != low.len() {
                return Err(ThrownError::argument(
                    "action",
                    format!("{method}: `action` must hold {} numbers, got {}", low.len(), x.len()),
                ));
            }
            if let Some(bad) = x.iter().find(|v| !v.is_finite()) {
                return Err(ThrownError::argument(
                    "action",
                    format!("{method}: `action` must hold finite numbers, got {bad}"),
                ));
            }
            Ok(Value::Vector(x.into_iter().map(|v| v as f32).collect()))
        }
    }
}

/// What `renderLayout()` returns for the env called `name`: its render records' layouts.
pub(crate) fn render_layout(name: &str) -> Result<JsValue, ThrownError> {
    to_js(&registry::render::render_layout_json(name))
}

/// One environment with Gymnasium's contract: `reset({seed})`, `step(action)`, spaces, `render()`.
#[wasm_bindgen(js_name = Env)]
pub struct JsEnv(Box<dyn AnyEnv>);

#[wasm_bindgen(js_class = Env)]
impl JsEnv {
    /// `name` is one of `Env.names()`; `config` a plain object with that env's fields (see
    /// `EnvConfigs` in the types), or nothing for the defaults.
    #[wasm_bindgen(constructor)]
    pub fn new(
        #[wasm_bindgen(unchecked_param_type = "EnvName")] name: JsValue,
        #[wasm_bindgen(unchecked_param_type = "EnvConfig")] config: Option<JsValue>,
    ) -> Result<JsEnv, ThrownError> {
        let name = env_name("new Env", &name)?;
        Ok(JsEnv(registry::make(&name, env_config(&config.unwrap_or(JsValue::UNDEFINED))?, 0)?))
    }

    /// The environment names, in the docs' order.
    #[wasm_bindgen(unchecked_return_type = "EnvName[]")]
    pub fn names() -> Vec<String> {
        registry::ENV_NAMES.iter().map(|s| s.to_string()).collect()
    }

    /// The name it was made with.
    #[wasm_bindgen(getter, unchecked_return_type = "EnvName")]
    pub fn name(&self) -> String {
        self.0.name().into()
    }

    /// The set observations come from.
    #[wasm_bindgen(getter, js_name = observationSpace, unchecked_return_type = "EnvSpace")]
    pub fn observation_space(&self) -> Result<JsValue, ThrownError> {
        space_js(&self.0.observation_space())
    }

    /// The set actions must come from.
    #[wasm_bindgen(getter, js_name = actionSpace, unchecked_return_type = "EnvSpace")]
    pub fn action_space(&self) -> Result<JsValue, ThrownError> {
        space_js(&self.0.action_space())
    }

    /// Steps after which an episode is truncated.
    #[wasm_bindgen(getter, js_name = maxEpisodeSteps)]
    pub fn max_episode_steps(&self) -> f64 {
        self.0.max_steps() as f64
    }

    /// Starts an episode: `{seed}` (an integer in [0, 2^53 - 1]) reseeds the env first; without
    /// one its generator goes on (it is seeded 0 when made). Returns `{obs, info}`.
    #[wasm_bindgen(unchecked_return_type = "EnvResetResult")]
    pub fn reset(
        &mut self,
        #[wasm_bindgen(unchecked_param_type = "EnvResetOptions")] options: Option<JsValue>,
    ) -> Result<JsValue, ThrownError> {
        let options = options.unwrap_or(JsValue::UNDEFINED);
        let seed_value = if options.is_object() {
            Reflect::get(&options, &JsValue::from_str("seed")).unwrap_or(JsValue::UNDEFINED)
        } else if options.is_undefined() || options.is_null() {
            JsValue::UNDEFINED
        } else {
            return Err(ThrownError::argument(
                "options",
                "Env.reset: `options` must be an object like {seed: 1}".into(),
            ));
        };
        let chosen = if seed_value.is_undefined() || seed_value.is_null() {
            None
        } else {
            let x = seed_value.as_f64().ok_or_else(|| {
                ThrownError::argument("seed", "Env.reset: `seed` must be an integer".into())
            })?;
            Some(seed("Env.reset", "seed", x)?)
        };
        let obs = self.0.reset(chosen);
        object(&[("obs", value_js(&obs)), ("info", self.info()?)])
    }

    /// One step: `{obs, reward, terminated, truncated, info}`. `terminated`: the task ended
    /// (goal, death); `truncated`: the time limit or a divergence cut it. Before the first
    /// `reset` and after either, `step` throws until the next `reset`.
    #[wasm_bindgen(unchecked_return_type = "EnvStepResult")]
    pub fn step(
        &mut self,
        #[wasm_bindgen(unchecked_param_type = "EnvAction")] action_value: JsValue,
    ) -> Result<JsValue, ThrownError> {
        let action = action("Env.step", &self.0.action_space(), &action_value)?;
        let Step { obs, reward, terminated, truncated } = self.0.step(&action)?;
        object(&[
            ("obs", value_js(&obs)),
            ("reward", reward.into()),
            ("terminated", terminated.into()),
            ("truncated", truncated.into()),
            ("info", self.info()?),
        ])
    }

    /// What the page's view of this robot draws now, flat, read by `renderLayout()`.
    pub fn render(&self) -> Vec<f32> {
        self.0.render()
    }

    /// The record layouts of `render()`'s array (`{fields: {name: offset}, length}` each).
    #[wasm_bindgen(js_name = renderLayout, unchecked_return_type = "Record<string, EnvRecordLayout>")]
    pub fn render_layout(&self) -> Result<JsValue, ThrownError> {
        render_layout(self.0.name())
    }

    fn info(&self) -> Result<JsValue, ThrownError> {
        object(&[("elapsed", (self.0.elapsed() as f64).into())])
    }
}
