//! `LightSnakeLab` for JS: the light-seeking snake's lab behind an opaque handle.
//!
//! `pose()` returns one Float32Array (see the Rust `LightSnakeEnv::pose`):
//! - header, 15 numbers: `[links N, pegs P, trial time s, light x, light y, sensor x (NaN when
//!   out of view), state (−1 out of view), tail angle rad, tail target rad, left wire tension N,
//!   right wire tension N, wire setting r·ψ/b rad, joint-angle sum rad, light bin (−1), tail bin]`;
//! - then N links front to back, 6 numbers each: `[x, y, angle, length, width, shape (0 box,
//!   1 wedge pointing along +x)]`;
//! - then P pegs, 4 numbers each: `[x, y, radius, movable (0/1)]`.
//!
//! Units are metres and radians; y points up (flip it when drawing on a canvas).

use crate::wasm::error::ThrownError;
use wasm_bindgen::prelude::*;

use crate::agent::Mode;
use crate::env::light_snake::{ACTION_LABELS, ArenaKind, GRAPH_NODES, RewardPreset};
use crate::lab::light_snake::{self as lab, LightSnakeLabConfig};
use crate::lab::page::{LightSnakeLayout, arena_name};
use crate::wasm::{
    MAX_INDEX, MAX_JSON_CHARS, MAX_NAME_CHARS, config_from_js, count, number, string, to_js,
};

/// Most decisions (2.5 simulated seconds of rapier2d physics each) one call runs.
const MAX_DECISIONS_PER_CALL: u32 = 10_000;
/// Most trials one `trainTrials` call runs.
const MAX_TRIALS_PER_CALL: u32 = 1_000;
/// Largest velocity change a `kick` applies, m/s: a hard poke, far below what breaks the solver.
const MAX_KICK_SPEED: f64 = 10.0;

/// `name` (a string argument of `method`) as a mode.
fn mode(method: &str, name: &JsValue) -> Result<Mode, ThrownError> {
    match string(method, "mode", name, MAX_NAME_CHARS)?.as_str() {
        "train" => Ok(Mode::Train),
        "greedy" => Ok(Mode::Greedy),
        "behave" => Ok(Mode::Behave),
        other => Err(ThrownError::argument(
            "mode",
            format!("unknown mode '{other}' (known: train, greedy, behave)"),
        )),
    }
}

/// `name` (a string argument of `method`) as an arena.
fn arena(method: &str, name: &JsValue) -> Result<ArenaKind, ThrownError> {
    match string(method, "arena", name, MAX_NAME_CHARS)?.as_str() {
        "empty" => Ok(ArenaKind::Empty),
        "pegs" => Ok(ArenaKind::Pegs),
        other => Err(ThrownError::argument(
            "arena",
            format!("unknown arena '{other}' (known: empty, pegs)"),
        )),
    }
}

#[wasm_bindgen(typescript_custom_section)]
const LAYOUT_TS: &str = r#"
/**
 * `LightSnakeLab.layout()`: the `pose()` header, one link and one peg after it, and the state
 * binning the page labels.
 */
export interface LightSnakeLabLayout {
  header: RecordLayout<LightSnakeHeaderField>;
  link: RecordLayout<LightSnakeLinkField>;
  peg: RecordLayout<LightSnakePegField>;
  /** The sensor thresholds between the light bins. */
  light_bins: number[];
  /** One per tail bin; state = light bin × tail bins + tail bin. */
  tail_angles_deg: number[];
  /** The graph node of "light out of view". */
  out_of_view: number;
  /** Per reward preset, what ending a decision in each graph node pays. */
  state_payoffs: Record<string, Payoff[]>;
}
"#;

/// The light-seeking passive snake's lab: the rapier2d robot, its Q-table and trial history.
#[wasm_bindgen]
pub struct LightSnakeLab(pub(crate) lab::LightSnakeLab);

#[wasm_bindgen]
impl LightSnakeLab {
    /// `config` is a plain object with any of `env`, `learning`, `trial_seconds`, `seed`,
    /// `frame_every` (see the Rust `LightSnakeLabConfig`); omitted fields take the paper's values.
    #[wasm_bindgen(constructor)]
    pub fn new(
        #[wasm_bindgen(unchecked_param_type = "LightSnakeLabConfig")] config: JsValue,
    ) -> Result<LightSnakeLab, ThrownError> {
        let config: LightSnakeLabConfig = config_from_js(&config)?;
        Ok(LightSnakeLab(lab::LightSnakeLab::new(config)?))
    }

    /// Runs `decisions` decisions (2.5 s each; an integer in [0, 10000]) in `mode` (`"train"`,
    /// `"greedy"`, `"behave"`). Returns `{decisions, simulated_seconds, trials_finished}`.
    #[wasm_bindgen(js_name = advanceDecisions, unchecked_return_type = "LightSnakeAdvance")]
    pub fn advance_decisions(
        &mut self,
        decisions: f64,
        #[wasm_bindgen(unchecked_param_type = "Mode")] mode: JsValue,
    ) -> Result<JsValue, ThrownError> {
        let method = "LightSnakeLab.advanceDecisions";
        let decisions = count(method, "decisions", decisions, MAX_DECISIONS_PER_CALL)?;
        to_js(&self.0.advance_decisions(decisions, self::mode(method, &mode)?)?)
    }

    /// Moves the shown moment on by `seconds` of simulated time (a number in [0, 3600]; poses are
    /// played back from the decision simulated ahead). Returns the same object as
    /// `advanceDecisions`.
    #[wasm_bindgen(js_name = advanceTime, unchecked_return_type = "LightSnakeAdvance")]
    pub fn advance_time(
        &mut self,
        seconds: f64,
        #[wasm_bindgen(unchecked_param_type = "Mode")] mode: JsValue,
    ) -> Result<JsValue, ThrownError> {
        // The lab checks `seconds` itself (native callers need the bound too).
        to_js(&self.0.advance_time(seconds, self::mode("LightSnakeLab.advanceTime", &mode)?)?)
    }

    /// Trains until `trials` (an integer in [0, 1000]) more trials have finished. Returns their
    /// records.
    #[wasm_bindgen(js_name = trainTrials, unchecked_return_type = "TrialRecord[]")]
    pub fn train_trials(&mut self, trials: f64) -> Result<JsValue, ThrownError> {
        let trials = count("LightSnakeLab.trainTrials", "trials", trials, MAX_TRIALS_PER_CALL)?;
        let records = self.0.train_trials(trials)?.to_vec();
        to_js(&records)
    }

    /// `{header, link, peg}` (each `{fields: {name: offset}, length}`) for `pose()`, plus the
    /// state binning the page labels: `light_bins` (the sensor thresholds between the light
    /// bins), `tail_angles_deg` (one per tail bin; state = light bin × tail bins + tail bin) and
    /// `out_of_view` (the graph node of "light out of view").
    #[wasm_bindgen(unchecked_return_type = "LightSnakeLabLayout")]
    pub fn layout() -> Result<JsValue, ThrownError> {
        to_js(&LightSnakeLayout::new())
    }

    /// The shown scene (layout in the module doc).
    pub fn pose(&self) -> Vec<f32> {
        self.0.pose()
    }

    /// Trial records from index `from` (an integer in [0, 2^32 - 1]) on: `[{trial, mode, arena,
    /// reward_preset, decisions, total_reward, seconds, end, epsilon}]`.
    #[wasm_bindgen(js_name = historySince, unchecked_return_type = "TrialRecord[]")]
    pub fn history_since(&self, from: f64) -> Result<JsValue, ThrownError> {
        let from = count("LightSnakeLab.historySince", "from", from, MAX_INDEX)?;
        let history = self.0.history();
        let from = from.min(history.len());
        to_js(&&history[from..])
    }

    /// The Q-table, row-major `values[state * 3 + action]`, `state = light_bin * 5 + tail_bin`.
    #[wasm_bindgen(js_name = qTable)]
    pub fn q_table(&self) -> Vec<f64> {
        self.0.table().values.clone()
    }

    /// `[states, actions]` = `[35, 3]`.
    #[wasm_bindgen(js_name = tableShape)]
    pub fn table_shape(&self) -> Vec<u32> {
        vec![self.0.table().states as u32, self.0.table().actions as u32]
    }

    /// Visit counts of `arena` (`"empty"` or `"pegs"`) over 36 nodes: the 35 states, then
    /// out-of-view.
    pub fn visits(
        &self,
        #[wasm_bindgen(unchecked_param_type = "ArenaKind")] arena: JsValue,
    ) -> Result<Vec<f64>, ThrownError> {
        Ok(self
            .0
            .graph(self::arena("LightSnakeLab.visits", &arena)?)
            .visits
            .iter()
            .map(|&v| v as f64)
            .collect())
    }

    /// Transition counts of `arena`, row-major `counts[from * 36 + to]`.
    pub fn transitions(
        &self,
        #[wasm_bindgen(unchecked_param_type = "ArenaKind")] arena: JsValue,
    ) -> Result<Vec<f64>, ThrownError> {
        Ok(self
            .0
            .graph(self::arena("LightSnakeLab.transitions", &arena)?)
            .transitions
            .iter()
            .map(|&v| v as f64)
            .collect())
    }

    /// Nodes of the state graphs (36).
    #[wasm_bindgen(js_name = graphNodes)]
    pub fn graph_nodes(&self) -> u32 {
        GRAPH_NODES as u32
    }

    /// Total variation distance between the two arenas' visit distributions.
    #[wasm_bindgen(js_name = graphDistance)]
    pub fn graph_distance(&self) -> f64 {
        self.0.graph_distance()
    }

    /// Forgets the visit and transition counts behind the state graphs (the table is kept).
    #[wasm_bindgen(js_name = clearGraphs)]
    pub fn clear_graphs(&mut self) {
        self.0.clear_graphs();
    }

    /// `"circle-the-light"` or `"approach-the-light"`; the table is kept.
    #[wasm_bindgen(js_name = setReward)]
    pub fn set_reward(
        &mut self,
        #[wasm_bindgen(unchecked_param_type = "RewardPreset")] preset: JsValue,
    ) -> Result<(), ThrownError> {
        let preset = string("LightSnakeLab.setReward", "preset", &preset, MAX_NAME_CHARS)?;
        self.0.set_reward(RewardPreset::from_name(&preset)?);
        Ok(())
    }

    /// The reward being learned: `circle` or `approach`.
    #[wasm_bindgen(js_name = rewardPreset)]
    pub fn reward_preset(&self) -> String {
        self.0.reward_preset().name().to_string()
    }

    /// `"empty"` or `"pegs"`, from the next trial on; the table is kept.
    #[wasm_bindgen(js_name = setArena)]
    pub fn set_arena(
        &mut self,
        #[wasm_bindgen(unchecked_param_type = "ArenaKind")] arena: JsValue,
    ) -> Result<(), ThrownError> {
        self.0.set_arena(self::arena("LightSnakeLab.setArena", &arena)?);
        Ok(())
    }

    /// Where trials run: `empty` or `pegs`.
    #[wasm_bindgen(unchecked_return_type = "ArenaKind")]
    pub fn arena(&self) -> String {
        arena_name(self.0.arena()).into()
    }

    /// The paper's transfer: next trials among pegs, table unchanged (advance with `"greedy"`).
    #[wasm_bindgen(js_name = applyInPegs)]
    pub fn apply_in_pegs(&mut self) {
        self.0.apply_in_pegs();
    }

    /// A fresh table, history and graphs.
    #[wasm_bindgen(js_name = resetLearning)]
    pub fn reset_learning(&mut self) -> Result<(), ThrownError> {
        Ok(self.0.reset_learning()?)
    }

    /// Changes link `link`'s velocity by `(dvx, dvy)` m/s (each a number in [-10, 10]): a poke.
    pub fn kick(&mut self, link: f64, dvx: f64, dvy: f64) -> Result<(), ThrownError> {
        let method = "LightSnakeLab.kick";
        let link = count(method, "link", link, MAX_INDEX)?;
        let dvx = number(method, "dvx", dvx, -MAX_KICK_SPEED, MAX_KICK_SPEED)?;
        let dvy = number(method, "dvy", dvy, -MAX_KICK_SPEED, MAX_KICK_SPEED)?;
        Ok(self.0.kick(link, dvx as f32, dvy as f32)?)
    }

    /// The Q-table as a versioned JSON policy file, for `importJson`.
    #[wasm_bindgen(js_name = exportJson)]
    pub fn export_json(&self) -> String {
        self.0.export_json()
    }

    /// Loads a table saved by `exportJson` (a string of at most 64 Mi characters); throws on
    /// another task or shape, keeping the table.
    #[wasm_bindgen(js_name = importJson)]
    pub fn import_json(
        &mut self,
        #[wasm_bindgen(unchecked_param_type = "string")] json: JsValue,
    ) -> Result<(), ThrownError> {
        let json = string("LightSnakeLab.importJson", "json", &json, MAX_JSON_CHARS)?;
        Ok(self.0.import_json(&json)?)
    }

    /// The config a lab gets when given none: the page fills its form from it.
    #[wasm_bindgen(js_name = defaultConfig, unchecked_return_type = "LightSnakeLabConfig")]
    pub fn default_config() -> Result<JsValue, ThrownError> {
        to_js(&LightSnakeLabConfig::default())
    }

    /// The current config.
    #[wasm_bindgen(unchecked_return_type = "LightSnakeLabConfig")]
    pub fn config(&self) -> Result<JsValue, ThrownError> {
        to_js(self.0.config())
    }

    /// Action names, in action order.
    #[wasm_bindgen(js_name = actionLabels)]
    pub fn action_labels(&self) -> Vec<String> {
        ACTION_LABELS.iter().map(|s| s.to_string()).collect()
    }
}
