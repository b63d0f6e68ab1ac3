//! Snapshots of the labs for JS (see `crate::snapshot`): `snapshot()` hands the lab over as a
//! `Uint8Array` a page keeps in IndexedDB, and the class's static `restore(bytes)` builds the lab
//! again, refusing a foreign or corrupt snapshot with the reason.

use crate::wasm::error::ThrownError;
use wasm_bindgen::prelude::*;

use crate::lab::{deep, light_snake, maze, snake_game};
use crate::wasm::deep::DeepLab;
use crate::wasm::light_snake::LightSnakeLab;
use crate::wasm::maze::MazeLab;
use crate::wasm::snake_game::{SnakeGameLab, kind};
use crate::wasm::{
    MAX_DEEP_STEPS_PER_CALL, MAX_SNAPSHOT_BYTES, MAX_STEPS_PER_CALL, bytes, count, to_js,
};

#[wasm_bindgen]
impl DeepLab {
    /// Trains up to `steps` steps (an integer in [0, 10000]) like `advance(steps, false)`, but
    /// stops right after a training episode ends, so `snapshot()` can be taken. Returns what
    /// `advance` returns.
    #[wasm_bindgen(js_name = advanceToEpisodeEnd, unchecked_return_type = "DeepAdvance")]
    pub fn advance_to_episode_end(&mut self, steps: f64) -> Result<JsValue, ThrownError> {
        let steps = count("DeepLab.advanceToEpisodeEnd", "steps", steps, MAX_DEEP_STEPS_PER_CALL)?;
        to_js(&self.0.advance_to_episode_end(steps)?)
    }

    /// True between training episodes, where `snapshot()` can be taken.
    #[wasm_bindgen(js_name = atEpisodeBoundary)]
    pub fn at_episode_boundary(&self) -> bool {
        self.0.at_episode_boundary()
    }

    /// The lab (config, networks with their optimiser state, replay, generators, history) as
    /// bytes `DeepLab.restore` reads; throws while a training or watch episode runs.
    pub fn snapshot(&self) -> Result<Vec<u8>, ThrownError> {
        Ok(self.0.snapshot()?)
    }

    /// The lab a `snapshot()` was taken of (`bytes` a Uint8Array of at most 512 MiB); it trains
    /// on exactly as the saved one would have. Throws, saying why, on a foreign or corrupt
    /// snapshot.
    pub fn restore(
        #[wasm_bindgen(unchecked_param_type = "Uint8Array")] bytes: JsValue,
    ) -> Result<DeepLab, ThrownError> {
        let bytes = self::bytes("DeepLab.restore", "bytes", &bytes, MAX_SNAPSHOT_BYTES)?;
        Ok(DeepLab(deep::DeepLab::restore(&bytes)?))
    }
}

#[wasm_bindgen]
impl MazeLab {
    /// The lab (config with the maze as edited, table, generator, history, running episode) as
    /// bytes `MazeLab.restore` reads; at any step.
    pub fn snapshot(&self) -> Vec<u8> {
        self.0.snapshot()
    }

    /// The lab a `snapshot()` was taken of (`bytes` a Uint8Array of at most 512 MiB); it runs on
    /// exactly as the saved one would have. Throws, saying why, on a foreign or corrupt snapshot.
    pub fn restore(
        #[wasm_bindgen(unchecked_param_type = "Uint8Array")] bytes: JsValue,
    ) -> Result<MazeLab, ThrownError> {
        let bytes = self::bytes("MazeLab.restore", "bytes", &bytes, MAX_SNAPSHOT_BYTES)?;
        Ok(MazeLab(maze::MazeLab::restore(&bytes)?))
    }
}

#[wasm_bindgen]
impl LightSnakeLab {
    /// True between trials, where `snapshot()` can be taken.
    #[wasm_bindgen(js_name = atTrialBoundary)]
    pub fn at_trial_boundary(&self) -> bool {
        self.0.at_trial_boundary()
    }

    /// The lab (config with the reward and arena in use, table, trial generator, history, state
    /// graphs) as bytes `LightSnakeLab.restore` reads; throws while a trial runs.
    pub fn snapshot(&self) -> Result<Vec<u8>, ThrownError> {
        Ok(self.0.snapshot()?)
    }

    /// The lab a `snapshot()` was taken of (`bytes` a Uint8Array of at most 512 MiB); it runs on
    /// exactly as the saved one would have. Throws, saying why, on a foreign or corrupt snapshot.
    pub fn restore(
        #[wasm_bindgen(unchecked_param_type = "Uint8Array")] bytes: JsValue,
    ) -> Result<LightSnakeLab, ThrownError> {
        let bytes = self::bytes("LightSnakeLab.restore", "bytes", &bytes, MAX_SNAPSHOT_BYTES)?;
        Ok(LightSnakeLab(light_snake::LightSnakeLab::restore(&bytes)?))
    }
}

#[wasm_bindgen]
impl SnakeGameLab {
    /// Trains a learner (`"tabular-q"`, the default, or `"dqn"`) up to `steps` steps (an integer
    /// in [0, 1000000]) like `train`, but stops right after one of its training episodes ends, so
    /// `snapshot()` can be taken. Returns what `train` returns.
    #[wasm_bindgen(js_name = trainToEpisodeEnd, unchecked_return_type = "TrainAdvance")]
    pub fn train_to_episode_end(
        &mut self,
        steps: f64,
        #[wasm_bindgen(unchecked_optional_param_type = "string")] learner: Option<JsValue>,
    ) -> Result<JsValue, ThrownError> {
        let method = "SnakeGameLab.trainToEpisodeEnd";
        let steps = count(method, "steps", steps, MAX_STEPS_PER_CALL)?;
        to_js(&self.0.train_to_episode_end(kind(method, learner)?, steps)?)
    }

    /// True when every learner is between training episodes, where `snapshot()` can be taken.
    #[wasm_bindgen(js_name = atEpisodeBoundary)]
    pub fn at_episode_boundary(&self) -> bool {
        self.0.at_episode_boundary()
    }

    /// The lab (config, each learner's table or networks with optimiser and replay, training
    /// generators, histories, evaluations; the race's seed and results) as bytes
    /// `SnakeGameLab.restore` reads; throws while a learner's training episode runs.
    pub fn snapshot(&self) -> Result<Vec<u8>, ThrownError> {
        Ok(self.0.snapshot()?)
    }

    /// The lab a `snapshot()` was taken of (`bytes` a Uint8Array of at most 512 MiB): its
    /// learners train on exactly as the saved ones would have; the race starts its running round
    /// over and a started leaderboard is not kept. Throws, saying why, on a foreign or corrupt
    /// snapshot.
    pub fn restore(
        #[wasm_bindgen(unchecked_param_type = "Uint8Array")] bytes: JsValue,
    ) -> Result<SnakeGameLab, ThrownError> {
        let bytes = self::bytes("SnakeGameLab.restore", "bytes", &bytes, MAX_SNAPSHOT_BYTES)?;
        Ok(SnakeGameLab(snake_game::SnakeGameLab::restore(&bytes)?))
    }
}
