//! `MazeLab` for JS: the maze robot's lab behind an opaque handle.
//!
//! `pose()` layout (Float32Array, 8 numbers, named by `MAZE_POSE_FIELDS` and `MazeLab.layout()`):
//! `[row, col, heading (0 up, 1 right, 2 down, 3 left), steps in the running episode, its reward
//! so far, ε, watching (1 = greedy episode), training episodes done]`.

use crate::wasm::error::ThrownError;
use wasm_bindgen::prelude::*;

use crate::agent::Mode;
use crate::lab::maze::{self as lab, MazeChoice, MazeLabConfig};
use crate::lab::page::{MAX_DEPLOY_ACTIONS, maze_history, maze_layout, maze_pose};
use crate::wasm::{
    MAX_INDEX, MAX_JSON_CHARS, MAX_STEPS_PER_CALL, config_from_js, count, string, to_js,
};

#[wasm_bindgen(typescript_custom_section)]
const LAYOUT_TS: &str = r#"
/** `MazeLab.layout()`: one record of `pose()` and one episode of `historySince()`. */
export interface MazeLabLayout {
  pose: RecordLayout<MazePoseField>;
  history: RecordLayout<MazeHistoryField>;
}
"#;

/// The maze robot's lab: a grid maze, the sensor robot, its Q-table and episode history.
#[wasm_bindgen]
pub struct MazeLab(pub(crate) lab::MazeLab);

#[wasm_bindgen]
impl MazeLab {
    /// `config` is a plain object with any of `maze`, `env`, `learning`, `max_steps`, `seed`
    /// (see the Rust `MazeLabConfig`); omitted fields take the paper's defaults.
    #[wasm_bindgen(constructor)]
    pub fn new(
        #[wasm_bindgen(unchecked_param_type = "MazeLabConfig")] config: JsValue,
    ) -> Result<MazeLab, ThrownError> {
        let config: MazeLabConfig = config_from_js(&config)?;
        Ok(MazeLab(lab::MazeLab::new(config)?))
    }

    /// Runs up to `steps` steps (an integer in [0, 1000000]), learning, or with `greedy`
    /// watching the greedy policy. Returns `{steps, episodes_finished, greedy_episode}`.
    #[wasm_bindgen(unchecked_return_type = "MazeAdvance")]
    pub fn advance(&mut self, steps: f64, greedy: bool) -> Result<JsValue, ThrownError> {
        let steps = count("MazeLab.advance", "steps", steps, MAX_STEPS_PER_CALL)?;
        let mode = if greedy { Mode::Greedy } else { Mode::Train };
        to_js(&self.0.advance(steps, mode)?)
    }

    /// `{pose, history}`: each `{fields: {name: offset}, length}` for `pose()` and one episode
    /// of `historySince()`.
    #[wasm_bindgen(unchecked_return_type = "MazeLabLayout")]
    pub fn layout() -> Result<JsValue, ThrownError> {
        to_js(&maze_layout())
    }

    /// The robot and its running episode (layout in the module doc).
    pub fn pose(&self) -> Vec<f32> {
        maze_pose(&self.0)
    }

    /// Cells of the running episode, as `row * cols + col`, start first.
    pub fn trail(&self) -> Vec<u16> {
        self.0.trail_cells().map(|cell| cell as u16).collect()
    }

    /// The Q-table, row-major: `values[state * actions + action]`.
    #[wasm_bindgen(js_name = qTable)]
    pub fn q_table(&self) -> Vec<f64> {
        self.0.table().values.clone()
    }

    /// `[states, actions]`.
    #[wasm_bindgen(js_name = tableShape)]
    pub fn table_shape(&self) -> Vec<u32> {
        vec![self.0.table().states as u32, self.0.table().actions as u32]
    }

    /// Training episodes numbered `from` (0-based) and later, flat: `[episode, steps,
    /// total_reward, reached_goal (0/1), epsilon]` per episode. Only the newest 100,000 are kept.
    /// `from` is an integer in [0, 2^32 - 1].
    #[wasm_bindgen(js_name = historySince)]
    pub fn history_since(&self, from: f64) -> Result<Vec<f64>, ThrownError> {
        let from = count("MazeLab.historySince", "from", from, MAX_INDEX)?;
        Ok(maze_history(&self.0, from))
    }

    /// `{grid, start, heading, goal}` with `grid[row][col]` 0 = open, 1 = wall.
    #[wasm_bindgen(unchecked_return_type = "MazeSpec")]
    pub fn maze(&self) -> Result<JsValue, ThrownError> {
        to_js(&self.0.env().maze().to_spec())
    }

    /// The config a lab gets when given none: the page fills its form from it.
    #[wasm_bindgen(js_name = defaultConfig, unchecked_return_type = "MazeLabConfig")]
    pub fn default_config() -> Result<JsValue, ThrownError> {
        to_js(&MazeLabConfig::default())
    }

    /// The current config (with the maze as edited).
    #[wasm_bindgen(unchecked_return_type = "MazeLabConfig")]
    pub fn config(&self) -> Result<JsValue, ThrownError> {
        to_js(self.0.config())
    }

    /// Toggles a wall (`row`, `col` integers inside the grid); throws (and changes nothing) if
    /// that would cut off the goal.
    #[wasm_bindgen(js_name = toggleWall)]
    pub fn toggle_wall(&mut self, row: f64, col: f64) -> Result<(), ThrownError> {
        let row = count("MazeLab.toggleWall", "row", row, MAX_INDEX)?;
        let col = count("MazeLab.toggleWall", "col", col, MAX_INDEX)?;
        Ok(self.0.toggle_wall((row, col))?)
    }

    /// `choice` is `"paper-repaired"`, `"paper-printed"`, `{generated: {rows, cols, loops, seed}}`
    /// or `{custom: {grid, start, heading, goal}}`.
    #[wasm_bindgen(js_name = setMaze)]
    pub fn set_maze(
        &mut self,
        #[wasm_bindgen(unchecked_param_type = "MazeChoice")] choice: JsValue,
    ) -> Result<(), ThrownError> {
        let json = js_sys::JSON::stringify(&choice).map_err(|_| {
            ThrownError::argument("choice", "maze choice must be a string or an object".into())
        })?;
        let choice: MazeChoice = crate::error::json_from_str(&json.as_string().unwrap_or_default())
            .map_err(|e| ThrownError::argument("choice", format!("invalid maze choice: {e}")))?;
        Ok(self.0.set_maze(choice)?)
    }

    /// `{cell_moves, actions}` of the shortest route.
    #[wasm_bindgen(unchecked_return_type = "Shortest")]
    pub fn shortest(&self) -> Result<JsValue, ThrownError> {
        to_js(&self.0.shortest()?)
    }

    /// Steps the greedy policy needs from the start, or `undefined` if it never arrives.
    #[wasm_bindgen(js_name = greedyStepsToGoal)]
    pub fn greedy_steps_to_goal(&self) -> Result<Option<u32>, ThrownError> {
        Ok(self.0.greedy_steps_to_goal()?.map(|s| s as u32))
    }

    /// The Q-table as a versioned JSON policy file, for `importJson`.
    #[wasm_bindgen(js_name = exportJson)]
    pub fn export_json(&self) -> String {
        self.0.export_json()
    }

    /// The 8-state table as a C header with `act(state)`, for an Arduino sketch.
    #[wasm_bindgen(js_name = exportC)]
    pub fn export_c(&self) -> String {
        self.0.export_c()
    }

    /// Loads a table saved by `exportJson` (a string of at most 64 Mi characters); throws on
    /// another task or shape, keeping the table.
    #[wasm_bindgen(js_name = importJson)]
    pub fn import_json(
        &mut self,
        #[wasm_bindgen(unchecked_param_type = "string")] json: JsValue,
    ) -> Result<(), ThrownError> {
        let json = string("MazeLab.importJson", "json", &json, MAX_JSON_CHARS)?;
        Ok(self.0.import_json(&json)?)
    }

    /// Drives the rapier2d robot (wall colliders, ray-cast sensors at 30 cm) through the maze with
    /// the greedy table, at most `max_actions` actions (an integer in [0, 100000]). Returns `{cells, states, actions,
    /// reached_goal, simulated_seconds, trajectory}`, the trajectory as `[x, y, angle]` every 5
    /// physics steps (20 per simulated second; metres, y up, cell size 0.5 m).
    #[wasm_bindgen(js_name = deployPhysics, unchecked_return_type = "Deployment")]
    pub fn deploy_physics(&self, max_actions: f64) -> Result<JsValue, ThrownError> {
        let max_actions =
            count("MazeLab.deployPhysics", "max_actions", max_actions, MAX_DEPLOY_ACTIONS)?;
        to_js(&self.0.deploy_physics(max_actions)?)
    }

    /// Action names, in action order.
    #[wasm_bindgen(js_name = actionLabels)]
    pub fn action_labels(&self) -> Vec<String> {
        self.0.moves().labels().iter().map(|s| s.to_string()).collect()
    }
}
