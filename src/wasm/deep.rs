//! `DeepLab` for JS: SAC on Pendulum or the crawler (its extras in `wasm::crawler`), or DQN on
//! CartPole, trained step by step in a worker.

use crate::wasm::error::ThrownError;
use wasm_bindgen::prelude::*;

use crate::agent::Mode;
use crate::lab::deep::{self as lab, DeepLabConfig};
use crate::lab::page::{deep_episode, deep_history, deep_layout};
use crate::wasm::{
    MAX_DEEP_STEPS_PER_CALL, MAX_INDEX, MAX_JSON_CHARS, MAX_VECTOR_LEN, config_from_js, count,
    numbers, seed, string, to_js,
};

/// Most greedy episodes one `evaluate` call runs.
const MAX_EVALUATE_EPISODES: u32 = 1_000;

#[wasm_bindgen(typescript_custom_section)]
const LAYOUT_TS: &str = r#"
/**
 * `DeepLab.layout()`: one episode of `historySince()`, `episode()`, and one module of
 * `crawlerPose()`.
 */
export interface DeepLabLayout {
  history: RecordLayout<DeepHistoryField>;
  episode: RecordLayout<DeepEpisodeField>;
  crawler_module: RecordLayout<"x" | "y" | "angle">;
}
"#;

/// A deep learner's lab: SAC on Pendulum or the crawler, or DQN on CartPole, trained step by step.
#[wasm_bindgen]
pub struct DeepLab(pub(crate) lab::DeepLab);

#[wasm_bindgen]
impl DeepLab {
    /// `config` is a plain object with any of `task` (`"pendulum"` | `"cartpole"` |
    /// `"crawler"`), `algo` (`"sac"` | `"dqn"`), `preset`, `sac`, `dqn`, `crawler`, `max_steps`,
    /// `seed` (see the Rust
    /// `DeepLabConfig`); omitted fields take their defaults. Throws on a bad config, naming the
    /// field's path, and on settings the run would not use (`dqn` with SAC, `sac` with DQN,
    /// `crawler` on another task, `preset` beside `sac`/`dqn`).
    #[wasm_bindgen(constructor)]
    pub fn new(
        #[wasm_bindgen(unchecked_param_type = "DeepLabConfig")] config: JsValue,
    ) -> Result<DeepLab, ThrownError> {
        let config: DeepLabConfig = config_from_js(&config)?;
        Ok(DeepLab(lab::DeepLab::new(config)?))
    }

    /// Runs up to `steps` environment steps (an integer in [0, 10000]), training, or with `greedy` watching the
    /// deterministic policy (stops at the end of its episode). Returns `{steps,
    /// episodes_finished, total_steps, episode_steps, episode_return, last_return, recent_mean,
    /// greedy_episode, learner: {updates, loss, actor_loss, alpha, entropy, epsilon, mean_q}}`.
    #[wasm_bindgen(unchecked_return_type = "DeepAdvance")]
    pub fn advance(&mut self, steps: f64, greedy: bool) -> Result<JsValue, ThrownError> {
        let steps = count("DeepLab.advance", "steps", steps, MAX_DEEP_STEPS_PER_CALL)?;
        let mode = if greedy { Mode::Greedy } else { Mode::Train };
        to_js(&self.0.advance(steps, mode)?)
    }

    /// `n` gradient steps (an integer in [0, 10000]) on the replay buffer without stepping the
    /// environment.
    #[wasm_bindgen(js_name = trainUpdates)]
    pub fn train_updates(&mut self, n: f64) -> Result<(), ThrownError> {
        let n = count("DeepLab.trainUpdates", "n", n, MAX_DEEP_STEPS_PER_CALL)?;
        Ok(self.0.train_updates(n)?)
    }

    /// Returns of `episodes` (an integer in [0, 1000]) greedy episodes on a separate environment
    /// seeded `seed, seed + 1, …` (`seed` an integer in [0, 2^53 - 1]; training is not
    /// disturbed).
    pub fn evaluate(&mut self, episodes: f64, seed: f64) -> Result<Vec<f64>, ThrownError> {
        let episodes = count("DeepLab.evaluate", "episodes", episodes, MAX_EVALUATE_EPISODES)?;
        let seed = self::seed("DeepLab.evaluate", "seed", seed)?;
        Ok(self.0.evaluate(episodes, seed)?)
    }

    /// Training episodes from index `from` (an integer in [0, 2^32 - 1]) on, flat: `[episode,
    /// steps, total_reward, terminated (0/1), end_step]` per episode.
    #[wasm_bindgen(js_name = historySince)]
    pub fn history_since(&self, from: f64) -> Result<Vec<f64>, ThrownError> {
        let from = count("DeepLab.historySince", "from", from, MAX_INDEX)?;
        Ok(deep_history(&self.0, from))
    }

    /// For drawing: Pendulum `[θ, θ̇, torque]` (θ in `[-π, π)` radians, 0 upright),
    /// CartPole `[x, ẋ, θ, θ̇]` (metres, radians).
    pub fn state(&self) -> Vec<f64> {
        self.0.state()
    }

    /// `[steps, return]` of the running episode and 1 if it is a greedy (watch) one.
    pub fn episode(&self) -> Vec<f64> {
        deep_episode(&self.0).to_vec()
    }

    /// `{history, episode, crawler_module}`, each `{fields: {name: offset}, length}`: one episode
    /// of `historySince()`, `episode()`, and one module of `crawlerPose()`.
    #[wasm_bindgen(unchecked_return_type = "DeepLabLayout")]
    pub fn layout() -> Result<JsValue, ThrownError> {
        to_js(&deep_layout())
    }

    /// The greedy action for one observation (a Float32Array, Float64Array or array of at most
    /// 4096 numbers; Pendulum `[torque]`, CartPole `[action]`).
    #[wasm_bindgen(js_name = policyAction)]
    pub fn policy_action(
        &mut self,
        #[wasm_bindgen(unchecked_param_type = "Float32Array | number[]")] obs: JsValue,
    ) -> Result<Vec<f32>, ThrownError> {
        let obs = numbers("DeepLab.policyAction", "obs", &obs, MAX_VECTOR_LEN)?;
        let obs: Vec<f32> = obs.into_iter().map(|x| x as f32).collect();
        Ok(self.0.policy_action(&obs)?)
    }

    /// The learner's latest figures: `{updates, loss, actor_loss, alpha, entropy, epsilon,
    /// mean_q}` (fields that do not apply are `null`).
    #[wasm_bindgen(unchecked_return_type = "LearnerStats")]
    pub fn stats(&self) -> Result<JsValue, ThrownError> {
        to_js(&self.0.learner_stats())
    }

    /// Environment steps taken in training so far.
    #[wasm_bindgen(js_name = totalSteps)]
    pub fn total_steps(&self) -> f64 {
        self.0.total_steps() as f64
    }

    /// The task's name: `pendulum`, `cartpole` or `crawler`.
    #[wasm_bindgen(unchecked_return_type = "DeepTask")]
    pub fn task(&self) -> String {
        self.0.task().name().to_string()
    }

    /// The learner's name: `sac` or `dqn`.
    #[wasm_bindgen(unchecked_return_type = "Algo")]
    pub fn algo(&self) -> String {
        self.0.algo().name().into()
    }

    /// A SAC preset's settings (`"sb3"`, `"paper"`, `"pendulum"`, `"browser"` or
    /// `"crawler"`, the crawler's default; `n_step` is left out at 1), to read or to patch into a
    /// `sac` config: `{...DeepLab.sacPreset("crawler"), hidden: [32, 32]}`. Throws on an
    /// unknown name.
    #[wasm_bindgen(js_name = sacPreset, unchecked_return_type = "SacConfig")]
    pub fn sac_preset(name: &str) -> Result<JsValue, ThrownError> {
        to_js(&crate::agent::sac::SacConfig::preset(name)?)
    }

    /// The lab's effective config (every field, defaults filled in).
    #[wasm_bindgen(unchecked_return_type = "DeepLabConfig")]
    pub fn config(&self) -> Result<JsValue, ThrownError> {
        to_js(self.0.config())
    }

    /// The policy (SAC's actor or DQN's Q-network) as versioned JSON.
    #[wasm_bindgen(js_name = exportJson)]
    pub fn export_json(&self) -> String {
        self.0.export_json()
    }

    /// Loads a policy saved by `exportJson` (a string of at most 64 Mi characters); throws on
    /// another task, learner or shape, keeping the current policy.
    #[wasm_bindgen(js_name = importJson)]
    pub fn import_json(
        &mut self,
        #[wasm_bindgen(unchecked_param_type = "string")] json: JsValue,
    ) -> Result<(), ThrownError> {
        let json = string("DeepLab.importJson", "json", &json, MAX_JSON_CHARS)?;
        Ok(self.0.import_json(&json)?)
    }
}
