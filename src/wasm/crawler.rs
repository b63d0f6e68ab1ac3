//! The crawler's extras on the wasm `DeepLab` (built with `task: "crawler"`): its pose, distance,
//! Fig. 4 trace and reward switch.

use crate::wasm::error::ThrownError;
use wasm_bindgen::prelude::*;

use crate::env::crawler::CrawlerReward;
use crate::lab::page::MAX_TRACE_STEPS;
use crate::wasm::deep::DeepLab;
use crate::wasm::{MAX_INDEX, MAX_NAME_CHARS, count, string, to_js};

#[wasm_bindgen]
impl DeepLab {
    /// The crawler's pose, flat: `[x, y, angle]` per module (m, m, rad; x along the floor, y up),
    /// front module first. Throws on another task.
    #[wasm_bindgen(js_name = crawlerPose)]
    pub fn crawler_pose(&self) -> Result<Vec<f32>, ThrownError> {
        Ok(self.0.crawler_pose()?)
    }

    /// Forward travel of the centre of mass in the running episode, m.
    #[wasm_bindgen(js_name = crawlerDistance)]
    pub fn crawler_distance(&self) -> Result<f64, ThrownError> {
        Ok(self.0.crawler_distance()?)
    }

    /// The joint rates (rad/s) being executed.
    #[wasm_bindgen(js_name = crawlerAction)]
    pub fn crawler_action(&self) -> Result<Vec<f32>, ThrownError> {
        Ok(self.0.crawler_action()?)
    }

    /// `"paper"` or `"forward"`, from the next step on.
    #[wasm_bindgen(js_name = setCrawlerReward)]
    pub fn set_crawler_reward(
        &mut self,
        #[wasm_bindgen(unchecked_param_type = "CrawlerReward")] name: JsValue,
    ) -> Result<(), ThrownError> {
        let name = string("DeepLab.setCrawlerReward", "name", &name, MAX_NAME_CHARS)?;
        Ok(self.0.set_crawler_reward(CrawlerReward::from_name(&name)?)?)
    }

    /// The greedy policy's first `steps` steps (an integer in [0, 10000]) from the start pose
    /// (the paper's Fig. 4):
    /// `{steps, rewards, actions (steps × joints), angles (steps × joints), path ((steps + 1) ×
    /// [x, y] of the last module), poses ((steps + 1) × modules × 3), distance, total_reward}`.
    #[wasm_bindgen(js_name = crawlerTrace, unchecked_return_type = "CrawlerTrace")]
    pub fn crawler_trace(&mut self, steps: f64) -> Result<JsValue, ThrownError> {
        let steps = count("DeepLab.crawlerTrace", "steps", steps, MAX_TRACE_STEPS)?;
        to_js(&self.0.crawler_trace(steps)?)
    }

    /// Each training episode's forward travel from index `from` (an integer in [0, 2^32 - 1])
    /// on (NaN for other tasks).
    #[wasm_bindgen(js_name = distancesSince)]
    pub fn distances_since(&self, from: f64) -> Result<Vec<f64>, ThrownError> {
        let from = count("DeepLab.distancesSince", "from", from, MAX_INDEX)?;
        let history = self.0.history();
        Ok(history[from.min(history.len())..]
            .iter()
            .map(|e| e.distance.unwrap_or(f64::NAN))
            .collect())
    }
}
