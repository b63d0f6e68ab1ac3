//! `exportC` / `exportOnnx` on every lab that has a policy: the C header as a string, the ONNX
//! model as bytes (a `Uint8Array`). `exportC`'s optional choice is `{own_tanh, int8}` (booleans,
//! both false by default), read with `config_from_js` like every config.

use crate::wasm::error::ThrownError;
use wasm_bindgen::prelude::*;

use crate::export::c_mlp::{self, CChoice};
use crate::export::onnx;
use crate::wasm::codesign::DesignJob;
use crate::wasm::config_from_js;
use crate::wasm::deep::DeepLab;
use crate::wasm::light_snake::LightSnakeLab;
use crate::wasm::snake_game::{SnakeGameLab, kind};

fn read_choice(value: Option<JsValue>) -> Result<CChoice, ThrownError> {
    config_from_js(&value.unwrap_or(JsValue::UNDEFINED))
}

#[wasm_bindgen]
impl DeepLab {
    /// The policy (SAC's deterministic actor scaled to the action bounds, or DQN's greedy
    /// Q-network) as a dependency-free C99 header; `choice` `{own_tanh, int8}`. An int8 export
    /// throws before training has recorded any observation to measure its error on.
    #[wasm_bindgen(js_name = exportC)]
    pub fn export_c(
        &self,
        #[wasm_bindgen(unchecked_optional_param_type = "CChoice")] choice: Option<JsValue>,
    ) -> Result<String, ThrownError> {
        Ok(self.0.export_c(read_choice(choice)?)?)
    }

    /// The policy as an ONNX model (opset 17): input `observation`, output `action` (and DQN's
    /// `q_values`).
    #[wasm_bindgen(js_name = exportOnnx)]
    pub fn export_onnx(&self) -> Result<Vec<u8>, ThrownError> {
        Ok(self.0.export_onnx()?)
    }
}

#[wasm_bindgen]
impl LightSnakeLab {
    /// The 35×3 table as an Arduino header with the paper's state function (Tables I and II:
    /// the CdS direction reading and the tail angle) and tail command (Table III, degrees).
    #[wasm_bindgen(js_name = exportC)]
    pub fn export_c(&self) -> String {
        self.0.export_c()
    }
}

#[wasm_bindgen]
impl SnakeGameLab {
    /// A learner's policy as a C header: the tabular learner's 2048×3 table with the 11-bit
    /// state computed from the board, or DQN's Q-network; `choice` as `DeepLab.exportC`'s.
    #[wasm_bindgen(js_name = exportC)]
    pub fn export_c(
        &self,
        #[wasm_bindgen(unchecked_optional_param_type = "LearnerKind")] learner: Option<JsValue>,
        #[wasm_bindgen(unchecked_optional_param_type = "CChoice")] choice: Option<JsValue>,
    ) -> Result<String, ThrownError> {
        let kind = kind("SnakeGameLab.exportC", learner)?;
        Ok(self.0.learner(kind)?.export_c(read_choice(choice)?)?)
    }

    /// DQN's Q-network as an ONNX model; throws for the tabular learner (a table: use `exportC`).
    #[wasm_bindgen(js_name = exportOnnx)]
    pub fn export_onnx(
        &self,
        #[wasm_bindgen(unchecked_optional_param_type = "LearnerKind")] learner: Option<JsValue>,
    ) -> Result<Vec<u8>, ThrownError> {
        Ok(self.0.learner(kind("SnakeGameLab.exportOnnx", learner)?)?.export_onnx()?)
    }
}

#[wasm_bindgen]
impl DesignJob {
    /// This design's individual actor (the serpent's SAC, scaled to its action bounds) as a C99
    /// header; `choice` as `DeepLab.exportC`'s.
    #[wasm_bindgen(js_name = exportC)]
    pub fn export_c(
        &self,
        #[wasm_bindgen(unchecked_optional_param_type = "CChoice")] choice: Option<JsValue>,
    ) -> Result<String, ThrownError> {
        let observations = self.0.recorded_observations();
        Ok(c_mlp::export(&self.0.neural_policy()?, read_choice(choice)?, &observations)?)
    }

    /// This design's individual actor as an ONNX model.
    #[wasm_bindgen(js_name = exportOnnx)]
    pub fn export_onnx(&self) -> Result<Vec<u8>, ThrownError> {
        Ok(onnx::model(&self.0.neural_policy()?))
    }
}
