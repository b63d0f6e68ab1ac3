//! `DeepLab` for JS: SAC on Pendulum or the crawler (its extras in `wasm::crawler`), or DQN on
//! CartPole, trained step by step in a worker.

use wasm_bindgen::prelude::*;

use crate::agent::Mode;
use crate::lab::deep::{self as lab, Algo, DeepLabConfig};
use crate::wasm::{config_from_js, to_js};

#[wasm_bindgen]
pub struct DeepLab(pub(crate) lab::DeepLab);

#[wasm_bindgen]
impl DeepLab {
    /// `config` is a plain object with any of `task` (`"pendulum"` | `"cartpole"` |
    /// `"crawler"`), `algo` (`"sac"` | `"dqn"`), `preset`, `sac`, `dqn`, `crawler`, `max_steps`,
    /// `seed` (see the Rust
    /// `DeepLabConfig`); omitted fields take their defaults. Throws on a bad config.
    #[wasm_bindgen(constructor)]
    pub fn new(config: JsValue) -> Result<DeepLab, JsError> {
        let config: DeepLabConfig = config_from_js(&config)?;
        Ok(DeepLab(lab::DeepLab::new(config)?))
    }

    /// Runs up to `steps` environment steps, training, or with `greedy` watching the
    /// deterministic policy (stops at the end of its episode). Returns `{steps,
    /// episodes_finished, total_steps, episode_steps, episode_return, last_return, recent_mean,
    /// greedy_episode, learner: {updates, loss, actor_loss, alpha, entropy, epsilon, mean_q}}`.
    pub fn advance(&mut self, steps: u32, greedy: bool) -> Result<JsValue, JsError> {
        let mode = if greedy { Mode::Greedy } else { Mode::Train };
        to_js(&self.0.advance(steps as usize, mode)?)
    }

    /// `n` gradient steps on the replay buffer without stepping the environment.
    #[wasm_bindgen(js_name = trainUpdates)]
    pub fn train_updates(&mut self, n: u32) -> Result<(), JsError> {
        Ok(self.0.train_updates(n as usize)?)
    }

    /// Returns of `episodes` greedy episodes on a separate environment seeded `seed, seed + 1,
    /// …` (training is not disturbed).
    pub fn evaluate(&mut self, episodes: u32, seed: u32) -> Result<Vec<f64>, JsError> {
        Ok(self.0.evaluate(episodes as usize, seed as u64)?)
    }

    /// Training episodes from index `from` on, flat: `[episode, steps, total_reward,
    /// terminated (0/1), end_step]` per episode.
    #[wasm_bindgen(js_name = historySince)]
    pub fn history_since(&self, from: u32) -> Vec<f64> {
        let history = self.0.history();
        let from = (from as usize).min(history.len());
        history[from..]
            .iter()
            .flat_map(|e| {
                [
                    e.episode as f64,
                    e.steps as f64,
                    e.total_reward,
                    e.terminated as u8 as f64,
                    e.end_step as f64,
                ]
            })
            .collect()
    }

    /// For drawing: Pendulum `[θ, θ̇, torque]` (θ in `[-π, π)` radians, 0 upright),
    /// CartPole `[x, ẋ, θ, θ̇]` (metres, radians).
    pub fn state(&self) -> Vec<f64> {
        self.0.state()
    }

    /// `[steps, return]` of the running episode and 1 if it is a greedy (watch) one.
    pub fn episode(&self) -> Vec<f64> {
        let e = self.0.current_episode();
        vec![e.steps as f64, e.total_reward, self.0.watching() as u8 as f64]
    }

    /// The greedy action for one observation (Pendulum `[torque]`, CartPole `[action]`).
    #[wasm_bindgen(js_name = policyAction)]
    pub fn policy_action(&mut self, obs: &[f32]) -> Result<Vec<f32>, JsError> {
        Ok(self.0.policy_action(obs)?)
    }

    /// The learner's latest figures: `{updates, loss, actor_loss, alpha, entropy, epsilon,
    /// mean_q}` (fields that do not apply are `null`).
    pub fn stats(&self) -> Result<JsValue, JsError> {
        to_js(&self.0.learner_stats())
    }

    #[wasm_bindgen(js_name = totalSteps)]
    pub fn total_steps(&self) -> f64 {
        self.0.total_steps() as f64
    }

    pub fn task(&self) -> String {
        self.0.task().name().to_string()
    }

    pub fn algo(&self) -> String {
        match self.0.algo() {
            Algo::Sac => "sac".into(),
            Algo::Dqn => "dqn".into(),
        }
    }

    pub fn config(&self) -> Result<JsValue, JsError> {
        to_js(self.0.config())
    }

    /// The policy (SAC's actor or DQN's Q-network) as versioned JSON.
    #[wasm_bindgen(js_name = exportJson)]
    pub fn export_json(&self) -> String {
        self.0.export_json()
    }

    /// Loads a policy saved by `exportJson`; throws on another task, learner or shape, keeping
    /// the current policy.
    #[wasm_bindgen(js_name = importJson)]
    pub fn import_json(&mut self, json: &str) -> Result<(), JsError> {
        Ok(self.0.import_json(json)?)
    }
}
