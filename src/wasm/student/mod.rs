//! `StudentLab` for JS: a student's own agent (a JS module, loaded by `www/tasks/student.js`)
//! in a task's lab, run by [`crate::lab::student`]: Rust's runner, the lab's records,
//! evaluation seeds and spread. It hands the task's view the same `info` and frames the lab's
//! own learner's worker does, so the view draws either.

mod agent;
mod frames;

use js_sys::Reflect;
use wasm_bindgen::prelude::*;

use crate::env::Env;
use crate::lab::deep::DeepLabConfig;
use crate::lab::light_snake::LightSnakeLabConfig;
use crate::lab::maze::MazeLabConfig;
use crate::lab::page::read_page_config;
use crate::lab::snake_game::SnakeGameLabConfig;
use crate::lab::student::crawler::StudentCrawler;
use crate::lab::student::light_snake::StudentLightSnake;
use crate::lab::student::maze::StudentMaze;
use crate::lab::student::snake_game::StudentSnakeGame;
use crate::space::Space;
use crate::wasm::error::ThrownError;
use crate::wasm::{
    MAX_NAME_CHARS, MAX_STEPS_PER_CALL, config_from_js, config_json, count, string, to_js,
};
use agent::JsAgent;
pub(crate) use agent::fields;

#[wasm_bindgen(typescript_custom_section)]
const TS: &str = r#"
/** The tasks a student's agent runs in (`new StudentLab(task, …)`). */
export type StudentTask = "maze" | "light-snake" | "crawler" | "snake-game";

/** A student's observation or action: an index (maze, light snake, Snake) or joint rates. */
export type StudentValue = number | Float32Array;

/** What `learn` is handed after each training step. */
export interface StudentTransition {
  obs: StudentValue;
  action: StudentValue;
  reward: number;
  nextObs: StudentValue;
  terminated: boolean;
  truncated: boolean;
  info: { elapsed: number };
}

/**
 * The agent a `StudentLab` calls (what `loadAgent` in `www/tasks/student.js` makes of a
 * student's module): `act` returns an action of the task's action space; a throw from any of
 * them is an Error of kind `"agent"` with its message.
 */
export interface StudentAgentObject {
  /** The agent's file name, as messages and the Snake race name it. */
  name?: string;
  act(obs: StudentValue, info: { step: number; greedy: boolean }): number | ArrayLike<number>;
  learn?(transition: StudentTransition): unknown;
  /** Called as each episode starts; `greedy` for a watched or an evaluation episode. */
  reset?(options: { greedy: boolean }): unknown;
  /** The agent's values, row-major `[state * actions + action]`, for the Q-table views. */
  values?(): ArrayLike<number> | undefined;
  epsilon?(): number | undefined;
}

/** The config of a student lab's task: the task's lab config (the crawler's with `budget`). */
export type StudentLabConfig =
  | Partial<MazeLabConfig>
  | Partial<LightSnakeLabConfig>
  | (Partial<DeepLabConfig> & { budget?: number })
  | Partial<SnakeGameLabConfig>;

/** `StudentLab.info()` for the maze. */
export interface MazeStudentInfo {
  maze: MazeSpec; config: MazeLabConfig; defaults: MazeLabConfig; layout: MazeLabLayout;
  shape: number[]; actionLabels: string[]; shortest: Shortest;
}
/** `StudentLab.info()` for the light snake. */
export interface LightSnakeStudentInfo {
  defaults: LightSnakeLabConfig; shape: number[]; actionLabels: string[]; graphNodes: number;
  config: LightSnakeLabConfig; layout: LightSnakeLabLayout; stepsPerDecision: number;
}
/** `StudentLab.info()` for the crawler. */
export interface CrawlerStudentInfo {
  config: DeepLabConfig; layout: DeepLabLayout; budget: number; modules: number; joints: number;
  stepSeconds: number;
}
/** `StudentLab.info()` for the Snake game. */
export interface SnakeGameStudentInfo {
  config: Omit<SnakeGameLabConfig, "racers">; layout: SnakeGameLabLayout; racers: string[];
  learners: string[]; actionLabels: string[]; dqnFeatures: string[];
}
export type StudentLabInfo = MazeStudentInfo | LightSnakeStudentInfo | CrawlerStudentInfo | SnakeGameStudentInfo;

/** One state graph's counts (`visits[node]`, `transitions[from * nodes + to]`). */
export interface StudentStateGraph { visits: number[]; transitions: number[] }

/** An event of a frame's new records (the page's `events.js`): `episode`, `goal`, `trial`. */
export interface StudentEvent { type: string; detail: Record<string, unknown> }

/** `StudentLab.frame()` for the maze (records in `MazeLab.layout()`'s layouts). */
export interface MazeStudentFrame {
  pose: Float32Array; trail: Uint16Array; qTable: Float64Array; history: Float64Array;
  lastGreedy: EpisodeStats | null; events: StudentEvent[];
}
/** `StudentLab.frame()` for the light snake; `graphs` when the counts changed. */
export interface LightSnakeStudentFrame {
  pose: Float32Array; qTable: Float64Array; history: TrialRecord[]; arena: ArenaKind;
  reward: RewardPreset; frozen: boolean; mode: "train" | "greedy"; events: StudentEvent[];
  graphs?: { nodes: number; empty: StudentStateGraph; pegs: StudentStateGraph; distance: number };
}
/** `StudentLab.frame()` for the crawler. */
export interface CrawlerStudentFrame {
  pose: Float32Array; action: Float32Array; distance: number; episodeSteps: number;
  episodeReturn: number; watching: boolean; totalSteps: number; budget: number;
  mode: "train" | "greedy"; learner: null;
  history: { episode: number; steps: number; reward: number; terminated: number; end_step: number; distance: number }[];
}
/** `StudentLab.frame()` for the Snake game: the race board and the agent as its one learner. */
export interface SnakeGameStudentFrame {
  boards: Float32Array; raceSeed: number;
  standings: { name: string; games: number; length: Spread; steps: Spread; won: number }[];
  learners: Record<string, { history: Float64Array; evals: Float64Array; episodes: number; epsilon: number; q: Float64Array }>;
}
export type StudentLabFrame = MazeStudentFrame | LightSnakeStudentFrame | CrawlerStudentFrame | SnakeGameStudentFrame;
"#;

/// The tasks a student's agent can run in.
const TASKS: [&str; 4] = ["maze", "light-snake", "crawler", "snake-game"];

type Tabular = JsAgent<usize, usize>;

/// The task's student lab.
enum Run {
    Maze(Box<StudentMaze<Tabular>>),
    LightSnake(Box<StudentLightSnake<Tabular>>),
    Crawler(Box<StudentCrawler<JsAgent<Vec<f32>, Vec<f32>>>>),
    SnakeGame(Box<StudentSnakeGame<Tabular>>),
}

/// A student's agent in a task's lab.
#[wasm_bindgen]
pub struct StudentLab {
    run: Run,
    /// The agent's file name, as the views and messages name it.
    name: String,
    /// What `info()` returns, built with the lab.
    info: JsValue,
    /// Records (and Snake evaluations) already handed out in frames.
    sent: usize,
    sent_evaluations: usize,
    /// The light snake's state-graph counts at the last frame that carried them.
    sent_graph_total: Option<u64>,
}

/// The `task` argument, checked.
fn task_name(method: &str, task: &JsValue) -> Result<String, ThrownError> {
    let task = string(method, "task", task, MAX_NAME_CHARS)?;
    match TASKS.contains(&task.as_str()) {
        true => Ok(task),
        false => Err(ThrownError::argument(
            "task",
            format!(
                "{method}: no student agent runs in task '{task}' (tasks: {})",
                TASKS.join(", ")
            ),
        )),
    }
}

#[wasm_bindgen]
impl StudentLab {
    /// The lab of `task` (`"maze"`, `"light-snake"`, `"crawler"`, `"snake-game"`) built from
    /// `config` (that lab's config; the crawler's also `budget`, its training steps, default
    /// 20,000), run by `agent`: the object `loadAgent` makes of the student's module (`name`,
    /// `act`, optional `learn`, `reset`, `values`, `epsilon`).
    #[wasm_bindgen(constructor)]
    pub fn new(
        #[wasm_bindgen(unchecked_param_type = "StudentTask")] task: JsValue,
        #[wasm_bindgen(unchecked_param_type = "StudentLabConfig | undefined")] config: JsValue,
        #[wasm_bindgen(unchecked_param_type = "StudentAgentObject")] agent: JsValue,
    ) -> Result<StudentLab, ThrownError> {
        let method = "new StudentLab";
        let task = task_name(method, &task)?;
        if !agent.is_object() {
            return Err(ThrownError::argument(
                "agent",
                format!("{method}: `agent` must be an object"),
            ));
        }
        let name = Reflect::get(&agent, &"name".into()).ok().and_then(|n| n.as_string());
        let name = name.unwrap_or_else(|| "your agent".into());
        let (run, info) = match task.as_str() {
            "maze" => {
                let config: MazeLabConfig = config_from_js(&config)?;
                let info = frames::maze_info(&config)?;
                let probe =
                    crate::env::maze::MazeEnv::new(config.maze.build()?, config.env.clone())?;
                let agent = JsAgent::new(agent, probe.action_space())?;
                (Run::Maze(Box::new(StudentMaze::new(config, agent)?)), info)
            }
            "light-snake" => {
                let config: LightSnakeLabConfig = config_from_js(&config)?;
                let info = frames::light_snake_info(&config)?;
                let space = Space::Discrete { n: crate::env::light_snake::ACTIONS };
                let agent = JsAgent::new(agent, space)?;
                (Run::LightSnake(Box::new(StudentLightSnake::new(config, agent)?)), info)
            }
            "crawler" => {
                let (config, budget) = crawler_config(&config)?;
                let info = frames::crawler_info(&config, budget)?;
                let space = crate::env::crawler::Crawler::new(config.crawler.clone())
                    .map_err(|e| e.within("crawler"))?
                    .action_space();
                let agent = JsAgent::new(agent, space)?;
                (Run::Crawler(Box::new(StudentCrawler::new(config, budget, agent)?)), info)
            }
            _ => {
                let config: SnakeGameLabConfig = config_from_js(&config)?;
                let info = frames::snake_game_info(&config, &name)?;
                let space = Space::Discrete { n: crate::env::snake::ACTION_LABELS.len() };
                let agent = JsAgent::new(agent, space)?;
                (Run::SnakeGame(Box::new(StudentSnakeGame::new(config, agent)?)), info)
            }
        };
        Ok(StudentLab { run, name, info, sent: 0, sent_evaluations: 0, sent_graph_total: None })
    }

    /// The default config of `task`'s lab, which the page's config is laid over (`null` for the
    /// crawler, whose deep lab fills its own).
    #[wasm_bindgen(
        js_name = defaultConfig,
        unchecked_return_type = "MazeLabConfig | LightSnakeLabConfig | SnakeGameLabConfig | null"
    )]
    pub fn default_config(
        #[wasm_bindgen(unchecked_param_type = "StudentTask")] task: JsValue,
    ) -> Result<JsValue, ThrownError> {
        match task_name("StudentLab.defaultConfig", &task)?.as_str() {
            "maze" => to_js(&MazeLabConfig::default()),
            "light-snake" => to_js(&LightSnakeLabConfig::default()),
            "snake-game" => to_js(&SnakeGameLabConfig::default()),
            _ => Ok(JsValue::NULL),
        }
    }

    /// What the task's view needs that does not change: the lab's effective config, layouts,
    /// labels and shapes, as the lab's own learner's `info` has them.
    #[wasm_bindgen(unchecked_return_type = "StudentLabInfo")]
    pub fn info(&self) -> JsValue {
        self.info.clone()
    }

    /// Page-clock steps one advance chunk should hold (a light-snake decision, a few crawler
    /// actions, one Snake training step), so a time slice is checked between chunks.
    #[wasm_bindgen(getter)]
    pub fn chunk(&self) -> u32 {
        match &self.run {
            Run::Maze(_) => 64,
            Run::LightSnake(lab) => lab.steps_per_decision() as u32,
            Run::Crawler(_) => 4,
            Run::SnakeGame(_) => 1,
        }
    }

    /// Runs up to `steps` steps of the page's clock (an integer in [0, 1000000]), training, or
    /// with `greedy` watching the agent act greedily (the Snake game always trains; its race
    /// is greedy). Returns the steps done (a Snake evaluation's steps count none).
    pub fn advance(&mut self, steps: f64, greedy: bool) -> Result<u32, ThrownError> {
        let steps = count("StudentLab.advance", "steps", steps, MAX_STEPS_PER_CALL)?;
        let done = match &mut self.run {
            Run::Maze(lab) => lab.advance(steps, greedy)?,
            Run::LightSnake(lab) => lab.advance(steps, greedy)?,
            Run::Crawler(lab) => lab.advance(steps, greedy)?,
            Run::SnakeGame(lab) => lab.advance(steps)?,
        };
        Ok(done as u32)
    }

    /// What the task's view draws now, as the lab's own worker frames it; records finished
    /// since the last frame are in it once.
    #[wasm_bindgen(unchecked_return_type = "StudentLabFrame")]
    pub fn frame(&mut self) -> Result<JsValue, ThrownError> {
        Ok(match &mut self.run {
            Run::Maze(lab) => frames::maze_frame(lab, &mut self.sent)?,
            Run::LightSnake(lab) => {
                frames::light_snake_frame(lab, &mut self.sent, &mut self.sent_graph_total)?
            }
            Run::Crawler(lab) => frames::crawler_frame(lab, &mut self.sent)?,
            Run::SnakeGame(lab) => frames::snake_game_frame(
                lab,
                &self.name,
                &mut self.sent,
                &mut self.sent_evaluations,
            )?,
        })
    }

    /// A task's command: `clearGraphs` (light snake), `trace {steps}` and `setBudget {budget}`
    /// (crawler), `raceStep {ticks}` and `raceReset {seed}` (Snake game). The lab's other
    /// commands work on its own learner only, and are refused naming the agent.
    #[wasm_bindgen(unchecked_return_type = "CrawlerTrace | number | null")]
    pub fn command(
        &mut self,
        #[wasm_bindgen(unchecked_param_type = "string")] name: JsValue,
        #[wasm_bindgen(
            unchecked_param_type = "{ steps?: number; budget?: number; ticks?: number; seed?: number }"
        )]
        args: JsValue,
    ) -> Result<JsValue, ThrownError> {
        let name = string("StudentLab.command", "name", &name, MAX_NAME_CHARS)?;
        let done = match &mut self.run {
            Run::LightSnake(lab) => {
                frames::light_snake_command(lab, &name, &mut self.sent_graph_total)
            }
            Run::Crawler(lab) => frames::crawler_command(lab, &name, &args),
            Run::SnakeGame(lab) => frames::snake_game_command(lab, &name, &args),
            Run::Maze(_) => None,
        };
        done.unwrap_or_else(|| {
            Err(ThrownError::argument(
                "name",
                format!(
                    "'{name}' works on the lab's own learner, not on your agent ({})",
                    self.name
                ),
            ))
        })
    }
}

/// The crawler's deep-lab config and training budget from the page's config, read as the
/// page's own crawler lab reads it.
fn crawler_config(config: &JsValue) -> Result<(DeepLabConfig, u64), ThrownError> {
    Ok(read_page_config(config_json(config)?)?)
}
