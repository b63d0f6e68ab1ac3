//! The light-seeking snake's lab: learn trial by trial (or watch) in the empty arena, apply the
//! same table unchanged among pegs, and keep what the page draws: trial history, the 35×3 table,
//! state-visit and transition counts per arena (the paper's Figs. 11–12), and poses.
//!
//! Two ways to advance: by decisions (fast, for learning), or by physics time (for watching).
//! Advancing by time plays back poses recorded while the next decision was simulated, so the
//! simulation runs up to one decision (2.5 s) ahead of what is shown; the table and counts are
//! those of the simulated, not the shown, moment.

use std::collections::VecDeque;

use serde::{Deserialize, Serialize};

use crate::agent::q_table::{EpsilonSchedule, QLearning, QLearningConfig, QTable};
use crate::agent::{Mode, Runner};
use crate::env::TimeLimit;
use crate::env::light_snake::{
    ACTIONS, ArenaKind, LightSnakeConfig, LightSnakeEnv, RewardPreset, STATES, TASK, TRIAL_SECONDS,
    TrialEnd, light_bin, state_index, tail_state,
};
use crate::error::{Result, check_range};
use crate::export::c_table;
use crate::export::policy_file::{self, Expect};

mod evaluate;
mod graph;
mod snapshot;

pub use evaluate::{Evaluation, evaluate};
pub use graph::StateGraph;

/// The paper's learner: α 0.2, γ 0.5, ε-greedy with a constant ε = 0.1.
pub fn paper_learning() -> QLearningConfig {
    QLearningConfig {
        learning_rate: 0.2,
        discount: 0.5,
        epsilon: EpsilonSchedule { start: 0.1, decay: 1.0, min: 0.0 },
        initial_value: 0.0,
    }
}

/// The light snake's environment, learning settings and seed.
#[cfg_attr(feature = "ts", derive(specta::Type))]
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct LightSnakeLabConfig {
    /// Default [`LightSnakeConfig::default`] (circle the light, empty arena).
    pub env: LightSnakeConfig,
    /// Default [`paper_learning`].
    pub learning: QLearningConfig,
    /// Simulated seconds per trial. Default 50 (the paper's: 20 decisions of 2.5 s).
    pub trial_seconds: f64,
    /// Seeds the env (starts, pegs) and the learner. Default 0.
    pub seed: u64,
    /// Physics steps per recorded pose when advancing by time. Default 4 (50 poses per simulated
    /// second at dt = 1/200 s).
    pub frame_every: usize,
}

impl Default for LightSnakeLabConfig {
    fn default() -> Self {
        LightSnakeLabConfig {
            env: LightSnakeConfig::default(),
            learning: paper_learning(),
            trial_seconds: TRIAL_SECONDS,
            seed: 0,
            frame_every: 4,
        }
    }
}

impl LightSnakeLabConfig {
    /// Reads a config from JSON; missing fields take their defaults.
    pub fn from_json(json: &str) -> Result<Self> {
        crate::error::config_from_json(json)
    }

    /// Decisions per trial: `trial_seconds / decision_seconds`, rounded.
    pub fn trial_decisions(&self) -> usize {
        self.env.decisions_in(self.trial_seconds)
    }

    /// Checks the environment and the learning settings.
    pub fn validate(&self) -> Result<()> {
        self.env.validate().map_err(|e| e.within("env"))?;
        self.learning.validate().map_err(|e| e.within("learning"))?;
        check_range("trial_seconds", self.trial_seconds, self.env.decision_seconds, 3600.0)?;
        check_range("frame_every", self.frame_every as f64, 1.0, 1e6)
    }
}

/// One finished trial.
#[cfg_attr(feature = "ts", derive(specta::Type))]
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TrialRecord {
    /// 1-based, over all trials of the lab.
    pub trial: usize,
    /// `train`, `greedy` or `behave`.
    pub mode: String,
    /// The arena it ran in.
    pub arena: ArenaKind,
    /// The reward preset it ran with.
    pub reward_preset: RewardPreset,
    /// Decisions taken.
    pub decisions: usize,
    /// Reward summed.
    pub total_reward: f64,
    /// Simulated seconds.
    pub seconds: f64,
    /// `time-limit`, `penalty`, `out-of-view`, `reached-light` or `diverged: <reason>`.
    pub end: String,
    /// ε the trial was run with (0 when not exploring).
    pub epsilon: f64,
}

/// What one `advance` call did.
#[cfg_attr(feature = "ts", derive(specta::Type))]
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
// Its TypeScript name (the maze lab has an `Advance` too); JSON never shows it.
#[serde(rename = "LightSnakeAdvance")]
pub struct Advance {
    /// Decisions taken in the call.
    pub decisions: usize,
    /// Physics seconds simulated.
    pub simulated_seconds: f64,
    /// Trials finished during the call (their records are in the history).
    pub trials_finished: usize,
}

pub(crate) fn mode_name(mode: Mode) -> &'static str {
    match mode {
        Mode::Train => "train",
        Mode::Greedy => "greedy",
        Mode::Behave => "behave",
    }
}

pub(crate) fn end_name(end: Option<&TrialEnd>) -> String {
    match end {
        None => "time-limit".into(),
        Some(TrialEnd::Penalty) => "penalty".into(),
        Some(TrialEnd::OutOfView) => "out-of-view".into(),
        Some(TrialEnd::ReachedLight) => "reached-light".into(),
        Some(TrialEnd::Diverged(why)) => format!("diverged: {why}"),
    }
}

/// The light snake's session: the environment, the tabular learner, trial history and state graphs.
pub struct LightSnakeLab {
    config: LightSnakeLabConfig,
    env: TimeLimit<LightSnakeEnv>,
    agent: QLearning,
    runner: Runner<usize>,
    mode: Mode,
    history: Vec<TrialRecord>,
    graphs: [StateGraph; 2],
    frames: VecDeque<Vec<f32>>,
    shown: Option<Vec<f32>>,
    /// Display time owed by `advance_time` but smaller than one frame.
    owed_seconds: f64,
}

impl LightSnakeLab {
    /// Builds the environment and the learner, with a first trial set up.
    pub fn new(config: LightSnakeLabConfig) -> Result<LightSnakeLab> {
        config.validate()?;
        let env = TimeLimit::new(
            LightSnakeEnv::new(config.env.clone(), config.seed)?,
            config.trial_decisions(),
        )?;
        let agent = QLearning::new(
            STATES,
            ACTIONS,
            config.learning.clone(),
            config.seed ^ 0x9e37_79b9_7f4a_7c15,
        )?;
        Ok(LightSnakeLab {
            config,
            env,
            agent,
            runner: Runner::default(),
            mode: Mode::Train,
            history: Vec::new(),
            graphs: [StateGraph::default(), StateGraph::default()],
            frames: VecDeque::new(),
            shown: None,
            owed_seconds: 0.0,
        })
    }

    /// The settings it was built with.
    pub fn config(&self) -> &LightSnakeLabConfig {
        &self.config
    }

    /// The environment.
    pub fn env(&self) -> &LightSnakeEnv {
        &self.env.inner
    }

    /// The learner.
    pub fn agent(&self) -> &QLearning {
        &self.agent
    }

    /// The learned table.
    pub fn table(&self) -> &QTable {
        self.agent.table()
    }

    /// Finished trials, oldest first.
    pub fn history(&self) -> &[TrialRecord] {
        &self.history
    }

    /// Where trials run.
    pub fn arena(&self) -> ArenaKind {
        self.env.inner.config().arena
    }

    /// The reward preset in use.
    pub fn reward_preset(&self) -> RewardPreset {
        self.env.inner.config().reward
    }

    /// Counts of the given arena's state graph.
    pub fn graph(&self, arena: ArenaKind) -> &StateGraph {
        &self.graphs[arena.index()]
    }

    /// Forgets the counted state transitions.
    pub fn clear_graphs(&mut self) {
        self.graphs = [StateGraph::default(), StateGraph::default()];
    }

    /// Total variation distance between the empty and the peg arena's visit distributions.
    pub fn graph_distance(&self) -> f64 {
        self.graphs[0].total_variation(&self.graphs[1])
    }

    fn abandon(&mut self) {
        self.runner.abandon();
        self.frames.clear();
        self.shown = None;
        self.owed_seconds = 0.0;
    }

    fn set_mode(&mut self, mode: Mode) {
        if mode != self.mode {
            self.abandon();
            self.mode = mode;
        }
    }

    /// Switches the reward; the running trial is dropped and the table kept (press
    /// [`LightSnakeLab::reset_learning`] to learn the new task from scratch).
    pub fn set_reward(&mut self, preset: RewardPreset) {
        self.env.inner.set_reward(preset);
        self.abandon();
    }

    /// Switches the arena for the next trial; the table is kept.
    pub fn set_arena(&mut self, arena: ArenaKind) {
        self.env.inner.set_arena(arena);
        self.abandon();
    }

    /// The paper's transfer: the next trials run among pegs with the table unchanged. Run them
    /// with `Mode::Greedy` (which learns nothing); the peg arena's graph restarts.
    pub fn apply_in_pegs(&mut self) {
        self.set_arena(ArenaKind::Pegs);
        self.graphs[ArenaKind::Pegs.index()] = StateGraph::default();
    }

    /// A fresh table, history and graphs; the env keeps its reward and arena.
    pub fn reset_learning(&mut self) -> Result<()> {
        self.agent = QLearning::new(
            STATES,
            ACTIONS,
            self.config.learning.clone(),
            self.config.seed ^ 0x9e37_79b9_7f4a_7c15,
        )?;
        self.history.clear();
        self.clear_graphs();
        self.abandon();
        Ok(())
    }

    /// One decision through the shared runner, with its bookkeeping.
    fn decide(&mut self, done: &mut Advance) -> Result<()> {
        let epsilon = if self.mode == Mode::Greedy { 0.0 } else { self.agent.epsilon() };
        let t0 = if self.runner.in_episode() { self.env.inner.trial_time() } else { 0.0 };
        let ended = self.runner.step(&mut self.env, &mut self.agent, self.mode, None)?;
        done.decisions += 1;
        done.simulated_seconds += self.env.inner.trial_time() - t0;
        if let Some((from, to)) = self.env.inner.last_transition() {
            self.graphs[self.arena().index()].record(from, to);
        }
        if let Some(stats) = ended {
            self.history.push(TrialRecord {
                trial: self.history.len() + 1,
                mode: mode_name(self.mode).into(),
                arena: self.arena(),
                reward_preset: self.reward_preset(),
                decisions: stats.steps,
                total_reward: stats.total_reward,
                seconds: self.env.inner.trial_time(),
                end: end_name(self.env.inner.trial_end()),
                epsilon,
            });
            done.trials_finished += 1;
        }
        Ok(())
    }

    /// Runs `decisions` decisions in `mode` (switching mode drops the running trial).
    pub fn advance_decisions(&mut self, decisions: usize, mode: Mode) -> Result<Advance> {
        self.set_mode(mode);
        self.env.inner.set_recording(0);
        self.frames.clear();
        self.shown = None;
        let mut done = Advance::default();
        for _ in 0..decisions {
            self.decide(&mut done)?;
        }
        Ok(done)
    }

    /// Moves the shown moment on by `seconds` of simulated time, simulating decisions as needed.
    pub fn advance_time(&mut self, seconds: f64, mode: Mode) -> Result<Advance> {
        check_range("seconds", seconds, 0.0, 3600.0)?;
        self.set_mode(mode);
        let every = self.config.frame_every;
        let frame_seconds = every as f64 * self.config.env.world.dt;
        self.env.inner.set_recording(every);
        self.owed_seconds += seconds;
        let mut done = Advance::default();
        while self.owed_seconds >= frame_seconds {
            if self.frames.is_empty() {
                self.decide(&mut done)?;
                self.frames.extend(self.env.inner.take_frames());
                if self.frames.is_empty() {
                    break;
                }
            }
            self.shown = self.frames.pop_front();
            self.owed_seconds -= frame_seconds;
        }
        Ok(done)
    }

    /// Trains until `trials` more trials have finished; returns their records.
    pub fn train_trials(&mut self, trials: usize) -> Result<&[TrialRecord]> {
        let first = self.history.len();
        self.set_mode(Mode::Train);
        self.env.inner.set_recording(0);
        let mut done = Advance::default();
        while self.history.len() < first + trials {
            self.decide(&mut done)?;
        }
        Ok(&self.history[first..])
    }

    /// The shown scene in the layout of [`LightSnakeEnv::pose`].
    pub fn pose(&self) -> Vec<f32> {
        self.shown.clone().unwrap_or_else(|| self.env.inner.pose())
    }

    /// Pokes link `link` of the running trial (see [`LightSnakeEnv::kick`]).
    pub fn kick(&mut self, link: usize, dvx: f32, dvy: f32) -> Result<()> {
        self.env.inner.kick(link, dvx, dvy)
    }

    fn shape() -> [usize; 2] {
        [STATES, ACTIONS]
    }

    /// The table as versioned JSON, named for this task and shape.
    pub fn export_json(&self) -> String {
        policy_file::to_json(TASK, "q-table", &Self::shape(), self.agent.table())
    }

    /// A robot's reading as Table I and II's state and the table's greedy action for it (first
    /// best on ties, as the exported `act()`): `x` the CdS direction in [0, 5] (`None` out of
    /// view: no state, the tail held), `tail_deg` the tail angle in degrees. What the page
    /// answers a robot over its serial link.
    pub fn reading_action(&self, x: Option<f32>, tail_deg: f32) -> Option<(usize, usize)> {
        let x = x?;
        let state = state_index(light_bin(x), tail_state(tail_deg));
        Some((state, self.agent.table().argmax(state)))
    }

    /// The table as the robot's Arduino header, with Table I and II's state function from the
    /// CdS reading and the tail angle, and Table III's tail command.
    pub fn export_c(&self) -> String {
        c_table::light_snake_header(self.agent.table())
    }

    /// Loads a table saved by [`LightSnakeLab::export_json`]; a file for another task or shape
    /// is refused and the current table kept.
    pub fn import_json(&mut self, json: &str) -> Result<()> {
        let table: QTable = policy_file::from_json(
            json,
            &Expect { task: TASK, kind: "q-table", shape: &Self::shape() },
        )?;
        self.agent.set_table(table)?;
        self.abandon();
        Ok(())
    }
}
