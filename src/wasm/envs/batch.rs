//! `EnvBatch` for JS: N copies of one environment stepped in one call, observations in one
//! Float32Array (Gymnasium's vector environments, same-step autoreset).

use crate::wasm::error::ThrownError;
use js_sys::{Float32Array, Float64Array, Uint8Array};
use wasm_bindgen::prelude::*;

use super::{env_config, env_name, object, render_layout, space_js};
use crate::env::registry::{self, Autoreset, EnvBatch};
use crate::wasm::{count, numbers, seed};

/// Most numbers one `step` reads: every environment's action at the largest batch and action.
const MAX_BATCH_ACTIONS: u32 = 1 << 20;

/// `n` environments made from one name and config, stepped together.
#[wasm_bindgen(js_name = EnvBatch)]
pub struct JsEnvBatch(EnvBatch);

#[wasm_bindgen(js_class = EnvBatch)]
impl JsEnvBatch {
    /// `n` (an integer in [1, 4096]) copies of `new Env(name, config)`.
    #[wasm_bindgen(constructor)]
    pub fn new(
        #[wasm_bindgen(unchecked_param_type = "EnvName")] name: JsValue,
        #[wasm_bindgen(unchecked_param_type = "EnvConfig")] config: Option<JsValue>,
        n: f64,
    ) -> Result<JsEnvBatch, ThrownError> {
        let name = env_name("new EnvBatch", &name)?;
        let n = count("new EnvBatch", "n", n, registry::batch::MAX_BATCH as u32)?;
        let config = env_config(&config.unwrap_or(JsValue::UNDEFINED))?;
        Ok(JsEnvBatch(EnvBatch::new(&name, config, n, 0, Autoreset::SameStep)?))
    }

    /// Number of environments.
    #[wasm_bindgen(getter, js_name = numEnvs)]
    pub fn num_envs(&self) -> f64 {
        self.0.len() as f64
    }

    /// Floats per environment in `obs` (1 for a Discrete observation).
    #[wasm_bindgen(getter, js_name = obsLength)]
    pub fn obs_length(&self) -> f64 {
        self.0.obs_len() as f64
    }

    /// Numbers per environment in `step`'s actions (1 for a Discrete action).
    #[wasm_bindgen(getter, js_name = actionLength)]
    pub fn action_length(&self) -> f64 {
        self.0.action_len() as f64
    }

    /// One environment's observation space.
    #[wasm_bindgen(getter, js_name = observationSpace, unchecked_return_type = "EnvSpace")]
    pub fn observation_space(&self) -> Result<JsValue, ThrownError> {
        space_js(&self.0.first().observation_space())
    }

    /// One environment's action space.
    #[wasm_bindgen(getter, js_name = actionSpace, unchecked_return_type = "EnvSpace")]
    pub fn action_space(&self) -> Result<JsValue, ThrownError> {
        space_js(&self.0.first().action_space())
    }

    /// Resets environment `i` with `seed + i` (`seed` an integer in [0, 2^53 - 1]); the first
    /// observations, `numEnvs × obsLength` floats.
    pub fn reset(&mut self, seed_value: f64) -> Result<Vec<f32>, ThrownError> {
        Ok(self.0.reset_flat(seed("EnvBatch.reset", "seed", seed_value)?))
    }

    /// Steps every environment: `actions` holds `numEnvs × actionLength` numbers (a
    /// Float32Array, Float64Array or array). Returns `{obs, rewards, terminated, truncated}`; an
    /// environment whose episode ended is reset at once and `obs` holds its new first observation.
    #[wasm_bindgen(unchecked_return_type = "EnvBatchStepResult")]
    pub fn step(
        &mut self,
        #[wasm_bindgen(unchecked_param_type = "Float32Array | Float64Array | number[]")]
        actions: JsValue,
    ) -> Result<JsValue, ThrownError> {
        let actions = numbers("EnvBatch.step", "actions", &actions, MAX_BATCH_ACTIONS)?;
        let step = self.0.step_flat(&actions)?;
        object(&[
            ("obs", Float32Array::from(step.obs.as_slice()).into()),
            ("rewards", Float64Array::from(step.rewards.as_slice()).into()),
            ("terminated", Uint8Array::from(step.terminated.as_slice()).into()),
            ("truncated", Uint8Array::from(step.truncated.as_slice()).into()),
        ])
    }

    /// Environment `index`'s `render()` (an integer below `numEnvs`).
    pub fn render(&self, index: f64) -> Result<Vec<f32>, ThrownError> {
        let last = self.0.len().saturating_sub(1) as u32;
        Ok(self.0.render(count("EnvBatch.render", "index", index, last)?))
    }

    /// As `Env.renderLayout()`.
    #[wasm_bindgen(js_name = renderLayout, unchecked_return_type = "Record<string, EnvRecordLayout>")]
    pub fn render_layout(&self) -> Result<JsValue, ThrownError> {
        render_layout(self.0.first().name())
    }
}
