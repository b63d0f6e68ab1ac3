//! `SnakeGameLab` for JS: the Snake game's lab (training, race, leaderboard) behind an opaque handle.
//!
//! `boards()` (Uint16Array): every race board back to back, in racer order, each
//! `8 + rows·cols` values: `rows, cols, length, heading (0 up, 1 right, 2 down, 3 left), end (0
//! playing, 1 full board, 2 wall, 3 obstacle, 4 body, 5 starved, 6 out of time), steps % 65536, steps / 65536,
//! steps since food`, then the cells row-major: 0 empty, 1 food (the charger, in the endless
//! map's window), 2 obstacle, `3 + i` the i-th body cell from the head.

use crate::wasm::error::ThrownError;
use wasm_bindgen::prelude::*;

use crate::lab::page::{
    snake_evaluation_row, snake_game_layout, snake_history_row, snake_q_view_row,
};
use crate::lab::snake_game::leaderboard::LeaderboardConfig;
use crate::lab::snake_game::{self as lab, LearnerKind, SnakeGameLabConfig};
use crate::wasm::{
    MAX_INDEX, MAX_JSON_CHARS, MAX_NAME_CHARS, MAX_STEPS_PER_CALL, config_from_js, count,
    optional_string, seed, string, to_js,
};

#[wasm_bindgen(typescript_custom_section)]
const TS: &str = r#"
/**
 * `SnakeGameLab.layout()`: a board's header in `boards()` (its cells follow), one episode of
 * `historySince()`, one evaluation of `evaluationsSince()` and `qValues()`.
 */
export interface SnakeGameLabLayout {
  board: RecordLayout<SnakeGameBoardHeaderField>;
  history: RecordLayout<SnakeGameHistoryField>;
  evaluation: RecordLayout<SnakeGameEvaluationField>;
  q_view: RecordLayout<SnakeGameQViewField>;
}

/** `SnakeGameLab.leaderboard()`: games played so far and the standings. */
export interface LeaderboardView {
  games_played: number;
  standings: Standing[];
}
"#;

/// The Snake game's lab: its learners (tabular Q, DQN), the planners' race and the leaderboard.
#[wasm_bindgen]
pub struct SnakeGameLab(pub(crate) lab::SnakeGameLab);

/// `learner` (an argument of `method`) is `"tabular-q"` (the default when absent) or `"dqn"`.
pub(crate) fn kind(method: &str, learner: Option<JsValue>) -> Result<LearnerKind, ThrownError> {
    let learner = learner.unwrap_or(JsValue::UNDEFINED);
    let name = optional_string(method, "learner", &learner, MAX_NAME_CHARS)?;
    Ok(name.as_deref().map(LearnerKind::parse).transpose()?.unwrap_or(LearnerKind::TabularQ))
}

#[wasm_bindgen]
impl SnakeGameLab {
    /// The config a lab gets when given none: the page fills its form from it and lays what the
    /// user changed over it.
    #[wasm_bindgen(js_name = defaultConfig, unchecked_return_type = "SnakeGameLabConfig")]
    pub fn default_config() -> Result<JsValue, ThrownError> {
        to_js(&SnakeGameLabConfig::default())
    }

    /// `config` is a plain object with any of `map` (`{board: {rows, cols, initial_length,
    /// max_steps_per_food, rewards}}` or `{endless: {view_radius, obstacle_density, ...}}`),
    /// `learning` (tabular), `dqn`, `dqn_features` (one of `dqnFeatures()`), `racers`
    /// (names: `"tabular-q"`, `"dqn"`, `"hamiltonian"`, `"flood-fill"`, `"bfs"`, `"a-star"`,
    /// `"dfs"`, `"wall-follower"`, `"random"`), `seed`, `eval_every`, `eval_games` (see the Rust
    /// `SnakeGameLabConfig`). The DQN learner exists only when `"dqn"` races, and `dqn` or
    /// `dqn_features` without it throws.
    #[wasm_bindgen(constructor)]
    pub fn new(
        #[wasm_bindgen(unchecked_param_type = "SnakeGameLabConfig")] config: JsValue,
    ) -> Result<SnakeGameLab, ThrownError> {
        let config: SnakeGameLabConfig = config_from_js(&config)?;
        Ok(SnakeGameLab(lab::SnakeGameLab::new(config)?))
    }

    /// The config in effect, defaults filled in.
    #[wasm_bindgen(unchecked_return_type = "SnakeGameLabConfig")]
    pub fn config(&self) -> Result<JsValue, ThrownError> {
        to_js(self.0.config())
    }

    /// Trains a learner for up to `steps` steps (an integer in [0, 1000000]): `{steps,
    /// episodes_finished, evaluations}`.
    #[wasm_bindgen(unchecked_return_type = "TrainAdvance")]
    pub fn train(
        &mut self,
        steps: f64,
        #[wasm_bindgen(unchecked_optional_param_type = "LearnerKind")] learner: Option<JsValue>,
    ) -> Result<JsValue, ThrownError> {
        let steps = count("SnakeGameLab.train", "steps", steps, MAX_STEPS_PER_CALL)?;
        to_js(&self.0.learner_mut(kind("SnakeGameLab.train", learner)?)?.train(steps)?)
    }

    /// A learner's training episodes numbered `from` (0-based, an integer in [0, 2^32 - 1]) and
    /// later, flat: `[episode,
    /// length, steps, total_reward, epsilon, end code]` per episode (end codes as in
    /// `boards()`). Only the newest 100,000 are kept.
    #[wasm_bindgen(js_name = historySince)]
    pub fn history_since(
        &self,
        from: f64,
        #[wasm_bindgen(unchecked_optional_param_type = "LearnerKind")] learner: Option<JsValue>,
    ) -> Result<Vec<f64>, ThrownError> {
        let method = "SnakeGameLab.historySince";
        let from = count(method, "from", from, MAX_INDEX)?;
        let history = self.0.learner(kind(method, learner)?)?.history();
        Ok(history.since(from).flat_map(snake_history_row).collect())
    }

    /// A learner's training episodes so far.
    pub fn episodes(
        &self,
        #[wasm_bindgen(unchecked_optional_param_type = "LearnerKind")] learner: Option<JsValue>,
    ) -> Result<u32, ThrownError> {
        Ok(self.0.learner(kind("SnakeGameLab.episodes", learner)?)?.history().total() as u32)
    }

    /// A learner's current exploration rate.
    pub fn epsilon(
        &self,
        #[wasm_bindgen(unchecked_optional_param_type = "LearnerKind")] learner: Option<JsValue>,
    ) -> Result<f64, ThrownError> {
        Ok(self.0.learner(kind("SnakeGameLab.epsilon", learner)?)?.epsilon())
    }

    /// A learner's greedy evaluations numbered `from` (an integer in [0, 2^32 - 1]) and later,
    /// flat: `[episode,
    /// steps_trained, mean length, std, min, max, mean steps]` per evaluation.
    #[wasm_bindgen(js_name = evaluationsSince)]
    pub fn evaluations_since(
        &self,
        from: f64,
        #[wasm_bindgen(unchecked_optional_param_type = "LearnerKind")] learner: Option<JsValue>,
    ) -> Result<Vec<f64>, ThrownError> {
        let method = "SnakeGameLab.evaluationsSince";
        let from = count(method, "from", from, MAX_INDEX)?;
        Ok(self
            .0
            .learner(kind(method, learner)?)?
            .evaluations()
            .iter()
            .skip(from)
            .flat_map(snake_evaluation_row)
            .collect())
    }

    /// Runs one greedy evaluation now; returns `{episode, steps_trained, length, steps}`.
    #[wasm_bindgen(unchecked_return_type = "SnakeLearnerEvaluation")]
    pub fn evaluate(
        &mut self,
        #[wasm_bindgen(unchecked_optional_param_type = "LearnerKind")] learner: Option<JsValue>,
    ) -> Result<JsValue, ThrownError> {
        to_js(self.0.learner_mut(kind("SnakeGameLab.evaluate", learner)?)?.evaluate()?)
    }

    /// Restarts the race on `seed` (an integer in [0, 2^53 - 1]; absent: the running round's
    /// seed).
    #[wasm_bindgen(js_name = raceReset)]
    pub fn race_reset(&mut self, seed: Option<f64>) -> Result<(), ThrownError> {
        let seed = seed.map(|s| self::seed("SnakeGameLab.raceReset", "seed", s)).transpose()?;
        self.0.race_reset(seed);
        Ok(())
    }

    /// Advances every live race board by up to `ticks` steps (an integer in [0, 1000000]):
    /// `{ticks, rounds_finished}`.
    #[wasm_bindgen(js_name = raceStep, unchecked_return_type = "RaceAdvance")]
    pub fn race_step(&mut self, ticks: f64) -> Result<JsValue, ThrownError> {
        let ticks = count("SnakeGameLab.raceStep", "ticks", ticks, MAX_STEPS_PER_CALL)?;
        to_js(&self.0.race_step(ticks)?)
    }

    /// Seed of the running round.
    #[wasm_bindgen(js_name = raceSeed)]
    pub fn race_seed(&self) -> f64 {
        self.0.race_seed() as f64
    }

    /// The boards' layout (see the module docs).
    pub fn boards(&self) -> Vec<u16> {
        self.0.boards_layout()
    }

    /// Racer names, in board order.
    #[wasm_bindgen(js_name = racerNames)]
    pub fn racer_names(&self) -> Vec<String> {
        self.0.racer_names().into_iter().map(String::from).collect()
    }

    /// The race over finished rounds: `[{name, games, length: {mean, std, min, max}, steps,
    /// won, died_wall, died_obstacle, died_body, starved}]`, best first.
    #[wasm_bindgen(js_name = raceStandings, unchecked_return_type = "Standing[]")]
    pub fn race_standings(&self) -> Result<JsValue, ThrownError> {
        to_js(&self.0.race_standings())
    }

    /// `[state (the 11 bits), q_straight, q_left, q_right, greedy action]` for the learner's
    /// race board, or empty when it does not race.
    #[wasm_bindgen(js_name = qValues)]
    pub fn q_values(
        &mut self,
        #[wasm_bindgen(unchecked_optional_param_type = "LearnerKind")] learner: Option<JsValue>,
    ) -> Result<Vec<f64>, ThrownError> {
        let view = self.0.q_view(kind("SnakeGameLab.qValues", learner)?)?;
        Ok(view.map_or_else(Vec::new, |q| snake_q_view_row(q.state, q.values, q.greedy)))
    }

    /// Starts a leaderboard: `config` has any of `map` (default an 8×8 board), `games` (1000),
    /// `seed` (0).
    #[wasm_bindgen(js_name = leaderboardStart)]
    pub fn leaderboard_start(
        &mut self,
        #[wasm_bindgen(unchecked_param_type = "LeaderboardConfig")] config: JsValue,
    ) -> Result<(), ThrownError> {
        let config: LeaderboardConfig = config_from_js(&config)?;
        Ok(self.0.leaderboard_start(config)?)
    }

    /// Plays up to `games` more games per entrant (an integer in [0, 1000000]); true once
    /// complete.
    #[wasm_bindgen(js_name = leaderboardPlay)]
    pub fn leaderboard_play(&mut self, games: f64) -> Result<bool, ThrownError> {
        let games = count("SnakeGameLab.leaderboardPlay", "games", games, MAX_STEPS_PER_CALL)?;
        Ok(self.0.leaderboard_play(games)?)
    }

    /// `{games_played, standings: [...]}` (rows as in `raceStandings`, plus `note`), or null.
    #[wasm_bindgen(unchecked_return_type = "LeaderboardView | null")]
    pub fn leaderboard(&self) -> Result<JsValue, ThrownError> {
        match self.0.leaderboard() {
            None => Ok(JsValue::NULL),
            Some(board) => {
                #[derive(serde::Serialize)]
                struct View {
                    games_played: usize,
                    standings: Vec<crate::lab::snake_game::leaderboard::Standing>,
                }
                to_js(&View { games_played: board.games_played(), standings: board.standings() })
            }
        }
    }

    /// The leaderboard as a markdown table (empty before `leaderboardStart`).
    #[wasm_bindgen(js_name = leaderboardMarkdown)]
    pub fn leaderboard_markdown(&self) -> String {
        self.0.leaderboard().map(|b| b.markdown()).unwrap_or_default()
    }

    /// The tabular learner's Q-table, row-major `values[state * 3 + action]`.
    #[wasm_bindgen(js_name = qTable)]
    pub fn q_table(&self) -> Vec<f64> {
        self.0.table().values.clone()
    }

    /// The learner's table (tabular-q) or Q-network (dqn) as versioned JSON.
    #[wasm_bindgen(js_name = exportJson)]
    pub fn export_json(
        &self,
        #[wasm_bindgen(unchecked_optional_param_type = "LearnerKind")] learner: Option<JsValue>,
    ) -> Result<String, ThrownError> {
        Ok(self.0.learner(kind("SnakeGameLab.exportJson", learner)?)?.export_json())
    }

    /// Loads a file saved by `exportJson` (a string of at most 64 Mi characters) into that
    /// learner; throws on another task, kind or shape, keeping what it had.
    #[wasm_bindgen(js_name = importJson)]
    pub fn import_json(
        &mut self,
        #[wasm_bindgen(unchecked_param_type = "string")] json: JsValue,
        #[wasm_bindgen(unchecked_optional_param_type = "LearnerKind")] learner: Option<JsValue>,
    ) -> Result<(), ThrownError> {
        let method = "SnakeGameLab.importJson";
        let json = string(method, "json", &json, MAX_JSON_CHARS)?;
        Ok(self.0.learner_mut(kind(method, learner)?)?.import_json(&json)?)
    }

    /// How long a learner has trained and on what, as the leaderboard's note gives it
    /// (`"2295 training episodes, 100030 steps, observes safe-moves"`): the page shows it under
    /// the learner's race board.
    #[wasm_bindgen(js_name = trainingNote)]
    pub fn training_note(
        &self,
        #[wasm_bindgen(unchecked_optional_param_type = "LearnerKind")] learner: Option<JsValue>,
    ) -> Result<String, ThrownError> {
        Ok(self.0.learner(kind("SnakeGameLab.trainingNote", learner)?)?.training_note())
    }

    /// The names `dqn_features` accepts, the default first (`"state-features"`, `"grid"`,
    /// `"safe-moves"`): the page's choice of what DQN observes.
    #[wasm_bindgen(js_name = dqnFeatures)]
    pub fn dqn_features() -> Vec<String> {
        crate::env::snake::Features::ALL.iter().map(|f| f.name().to_string()).collect()
    }

    /// `["straight", "left", "right"]`.
    #[wasm_bindgen(js_name = actionLabels)]
    pub fn action_labels(&self) -> Vec<String> {
        crate::env::snake::ACTION_LABELS.iter().map(|s| s.to_string()).collect()
    }

    /// `{board, history, evaluation, q_view}`, each `{fields: {name: offset}, length}`: a
    /// board's header in `boards()` (its cells follow), one episode of `historySince()`, one
    /// evaluation of `evaluationsSince()` and `qValues()`.
    #[wasm_bindgen(unchecked_return_type = "SnakeGameLabLayout")]
    pub fn layout() -> Result<JsValue, ThrownError> {
        to_js(&snake_game_layout())
    }
}
