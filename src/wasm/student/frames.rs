//! What each task's view gets from a student lab: `info` built with the lab (from the lab's own
//! facade, as its worker shows it), frames in the shapes the lab's own worker sends, and the
//! task's commands that concern the agent.

use js_sys::{Array, Float32Array, Float64Array, Uint16Array};
use wasm_bindgen::{JsCast, JsValue};

use super::JsAgent;
use super::fields;
use crate::env::light_snake::ArenaKind;
use crate::env::registry::board;
use crate::env::snake::{End, STATE_COUNT};
use crate::lab::contract::page::{
    Event, episode_events, maze_history_row, maze_pose_row, snake_evaluation_row,
    snake_game_layout, snake_game_names, snake_history_row, snake_q_view_row, trial_event,
};
use crate::lab::deep::{DeepLab, DeepLabConfig};
use crate::lab::light_snake::{LightSnakeLab, LightSnakeLabConfig};
use crate::lab::maze::{MazeLab, MazeLabConfig};
use crate::lab::snake_game::SnakeGameLabConfig;
use crate::lab::snake_game::leaderboard::Spread;
use crate::lab::student::StudentAgent;
use crate::lab::student::crawler::StudentCrawler;
use crate::lab::student::light_snake::StudentLightSnake;
use crate::lab::student::maze::StudentMaze;
use crate::lab::student::snake_game::StudentSnakeGame;
use crate::wasm::error::ThrownError;
use crate::wasm::{count, maze, to_js};

type Tabular = JsAgent<usize, usize>;

/// Most steps a crawler trace runs.
const MAX_TRACE_STEPS: u32 = 100_000;

/// A training budget: a number of steps ≥ 0 (a fraction is cut off).
pub(super) fn budget(method: &str, value: Option<f64>) -> Result<u64, ThrownError> {
    match value {
        Some(b) if b.is_finite() && b >= 0.0 => Ok(b.min(u64::MAX as f64) as u64),
        _ => Err(ThrownError::argument(
            "budget",
            format!(
                "{method}: `budget` must be a number of steps >= 0, got {}",
                value.map_or_else(|| "no number".to_string(), |b| b.to_string())
            ),
        )),
    }
}

/// The agent's values when they fill a `states × actions` table, else zeros.
fn q_table<A: StudentAgent>(agent: &mut A, cells: usize) -> Result<Float64Array, ThrownError> {
    let values = agent.values()?.filter(|v| v.len() == cells).unwrap_or_else(|| vec![0.0; cells]);
    Ok(Float64Array::from(values.as_slice()))
}

fn array<T: Into<JsValue>>(items: impl IntoIterator<Item = T>) -> JsValue {
    items.into_iter().map(Into::into).collect::<Array>().into()
}

pub(super) fn maze_info(config: &MazeLabConfig) -> Result<JsValue, ThrownError> {
    // Only for what the view shows around the run (maze, shortest route, labels); never stepped.
    let lab = maze::MazeLab(MazeLab::new(config.clone())?);
    Ok(fields(&[
        ("maze", lab.maze()?),
        ("config", lab.config()?),
        ("defaults", maze::MazeLab::default_config()?),
        ("layout", maze::MazeLab::layout()?),
        ("shape", array(lab.table_shape())),
        ("actionLabels", array(lab.action_labels())),
        ("shortest", lab.shortest()?),
    ]))
}

pub(super) fn maze_frame(
    lab: &mut StudentMaze<Tabular>,
    sent: &mut usize,
) -> Result<JsValue, ThrownError> {
    let epsilon = lab.agent_mut().epsilon()?;
    let episodes = lab.history().total();
    let pose = maze_pose_row(lab.pose(), lab.current(), epsilon, lab.watching(), episodes);
    let cells = lab.env().state_count() * lab.config().env.moves.count();
    let q = q_table(lab.agent_mut(), cells)?;
    let history: Vec<f64> = lab.history().since(*sent).flat_map(maze_history_row).collect();
    let events: Vec<Event> =
        lab.history().since(*sent).flat_map(episode_events).map(|(_, e)| e).collect();
    *sent = episodes;
    let trail: Vec<u16> = lab.trail_cells().map(|c| c as u16).collect();
    Ok(fields(&[
        ("pose", Float32Array::from(pose.as_slice()).into()),
        ("trail", Uint16Array::from(trail.as_slice()).into()),
        ("qTable", q.into()),
        ("history", Float64Array::from(history.as_slice()).into()),
        ("lastGreedy", to_js(&lab.last_greedy())?),
        ("events", to_js(&events)?),
    ]))
}

pub(super) fn light_snake_info(config: &LightSnakeLabConfig) -> Result<JsValue, ThrownError> {
    use crate::wasm::light_snake::LightSnakeLab as Facade;
    // Only for the effective config, labels and shapes; never stepped.
    let lab = Facade(LightSnakeLab::new(config.clone())?);
    Ok(fields(&[
        ("defaults", Facade::default_config()?),
        ("shape", array(lab.table_shape())),
        ("actionLabels", array(lab.action_labels())),
        ("graphNodes", lab.graph_nodes().into()),
        ("config", lab.config()?),
        ("layout", Facade::layout()?),
        ("stepsPerDecision", (config.env.steps_per_decision() as f64).into()),
    ]))
}

pub(super) fn light_snake_frame(
    lab: &mut StudentLightSnake<Tabular>,
    sent: &mut usize,
    sent_graphs: &mut Option<u64>,
) -> Result<JsValue, ThrownError> {
    let q = q_table(
        lab.agent_mut(),
        crate::env::light_snake::STATES * crate::env::light_snake::ACTIONS,
    )?;
    let new = &lab.history()[(*sent).min(lab.history().len())..];
    let (history, events) =
        (to_js(&new)?, to_js(&new.iter().map(|t| trial_event(t).1).collect::<Vec<_>>())?);
    *sent = lab.history().len();
    let env = lab.env().config();
    let frame = fields(&[
        ("pose", Float32Array::from(lab.env().pose().as_slice()).into()),
        ("qTable", q.into()),
        ("history", history),
        ("arena", to_js(&env.arena)?),
        ("reward", to_js(&env.reward)?),
        ("frozen", false.into()),
        ("mode", if lab.watching() { "greedy" } else { "train" }.into()),
        ("events", events),
    ]);
    let graphs = [ArenaKind::Empty, ArenaKind::Pegs].map(|a| lab.graph(a).clone());
    let total = graphs.iter().map(|g| g.total()).sum();
    if *sent_graphs != Some(total) {
        *sent_graphs = Some(total);
        // No distance: it needs decisions in both arenas, and the view says so.
        let graphs = fields(&[
            ("nodes", (crate::env::light_snake::GRAPH_NODES as f64).into()),
            ("empty", to_js(&graphs[0])?),
            ("pegs", to_js(&graphs[1])?),
            ("distance", f64::NAN.into()),
        ]);
        let _ = js_sys::Reflect::set(&frame, &"graphs".into(), &graphs);
    }
    Ok(frame)
}

pub(super) fn light_snake_command(
    lab: &mut StudentLightSnake<Tabular>,
    name: &str,
    sent_graphs: &mut Option<u64>,
) -> Option<Result<JsValue, ThrownError>> {
    (name == "clearGraphs").then(|| {
        lab.clear_graphs();
        *sent_graphs = None;
        Ok(JsValue::NULL)
    })
}

pub(super) fn crawler_info(config: &DeepLabConfig, budget: u64) -> Result<JsValue, ThrownError> {
    use crate::wasm::deep::DeepLab as Facade;
    // Only for the effective config, as the lab resolves it; never stepped.
    let lab = Facade(DeepLab::new(config.clone())?);
    let modules = config.crawler.modules;
    Ok(fields(&[
        ("config", lab.config()?),
        ("layout", Facade::layout()?),
        ("budget", (budget as f64).into()),
        ("modules", (modules as f64).into()),
        ("joints", (modules.saturating_sub(1) as f64).into()),
        ("stepSeconds", config.crawler.action_seconds.into()),
        (
            "maxSteps",
            (config.max_steps.unwrap_or(crate::env::crawler::EPISODE_STEPS) as f64).into(),
        ),
    ]))
}

/// The crawler's finished episodes as the lab's worker sends them: `{episode, steps, reward,
/// terminated (0/1), end_step, distance}`.
fn crawler_history(lab: &StudentCrawler<JsAgent<Vec<f32>, Vec<f32>>>, from: usize) -> JsValue {
    let history = lab.history();
    array(history[from.min(history.len())..].iter().map(|e| {
        fields(&[
            ("episode", (e.episode as f64).into()),
            ("steps", (e.steps as f64).into()),
            ("reward", e.total_reward.into()),
            ("terminated", (e.terminated as u8).into()),
            ("end_step", (e.end_step as f64).into()),
            ("distance", e.distance.unwrap_or(0.0).into()),
        ])
    }))
}

pub(super) fn crawler_frame(
    lab: &mut StudentCrawler<JsAgent<Vec<f32>, Vec<f32>>>,
    sent: &mut usize,
) -> Result<JsValue, ThrownError> {
    let history = crawler_history(lab, *sent);
    *sent = lab.history().len();
    let watching = lab.watching() || lab.total_steps() >= lab.budget();
    Ok(fields(&[
        ("pose", Float32Array::from(lab.env().pose().as_slice()).into()),
        ("action", Float32Array::from(lab.env().last_action()).into()),
        ("distance", (lab.env().distance() as f64).into()),
        ("episodeSteps", (lab.current().steps as f64).into()),
        ("episodeReturn", lab.current().total_reward.into()),
        ("watching", watching.into()),
        ("totalSteps", (lab.total_steps() as f64).into()),
        ("budget", (lab.budget() as f64).into()),
        ("mode", if watching { "greedy" } else { "train" }.into()),
        ("history", history),
        // No lab learner: the view names the agent instead.
        ("learner", JsValue::NULL),
    ]))
}

pub(super) fn crawler_command(
    lab: &mut StudentCrawler<JsAgent<Vec<f32>, Vec<f32>>>,
    name: &str,
    args: &JsValue,
) -> Option<Result<JsValue, ThrownError>> {
    let arg = |key: &str| js_sys::Reflect::get(args, &key.into()).ok().and_then(|v| v.as_f64());
    match name {
        "trace" => Some((|| {
            let steps = count("trace", "steps", arg("steps").unwrap_or(100.0), MAX_TRACE_STEPS)?;
            to_js(&lab.trace(steps)?)
        })()),
        "setBudget" => Some(budget("setBudget", arg("budget")).map(|b| {
            lab.set_budget(b);
            (b as f64).into()
        })),
        _ => None,
    }
}

pub(super) fn snake_game_info(
    config: &SnakeGameLabConfig,
    name: &str,
) -> Result<JsValue, ThrownError> {
    let shown = to_js(config)?;
    // The lab's racers never play here (the agent does).
    let _ =
        js_sys::Reflect::delete_property(shown.unchecked_ref::<js_sys::Object>(), &"racers".into());
    let info = fields(&[
        ("config", shown),
        ("defaults", to_js(&SnakeGameLabConfig::default())?),
        ("layout", to_js(&snake_game_layout())?),
        ("racers", array([name])),
        ("learners", array([name])),
    ]);
    // The names the view shows (agents, ends, what DQN observes, actions), as the lab's info.
    let names = to_js(&snake_game_names())?;
    js_sys::Object::assign(info.unchecked_ref::<js_sys::Object>(), names.unchecked_ref());
    Ok(info)
}

pub(super) fn snake_game_frame(
    lab: &mut StudentSnakeGame<Tabular>,
    name: &str,
    sent: &mut usize,
    sent_evaluations: &mut usize,
) -> Result<JsValue, ThrownError> {
    let history: Vec<f64> = lab.history().since(*sent).flat_map(snake_history_row).collect();
    *sent = lab.history().total();
    let evaluations = lab.evaluations();
    let evals: Vec<f64> = evaluations[(*sent_evaluations).min(evaluations.len())..]
        .iter()
        .flat_map(snake_evaluation_row)
        .collect();
    *sent_evaluations = evaluations.len();
    let games = lab.race_games();
    let standings = match games.is_empty() {
        true => Array::new(),
        false => Array::of1(&fields(&[
            ("name", name.into()),
            ("games", (games.len() as f64).into()),
            ("length", to_js(&Spread::of(games.iter().map(|g| g.length as f64)))?),
            ("steps", to_js(&Spread::of(games.iter().map(|g| g.steps as f64)))?),
            ("won", (games.iter().filter(|g| g.end == End::Won).count() as f64).into()),
        ])),
    };
    let learner = fields(&[
        ("history", Float64Array::from(history.as_slice()).into()),
        ("evals", Float64Array::from(evals.as_slice()).into()),
        ("episodes", (lab.history().total() as f64).into()),
        ("epsilon", lab.agent_mut().epsilon()?.into()),
        ("q", Float64Array::from(q_view(lab)?.as_slice()).into()),
    ]);
    Ok(fields(&[
        ("boards", Float32Array::from(board(lab.race_env()).as_slice()).into()),
        ("raceSeed", (lab.race_seed() as f64).into()),
        ("standings", standings.into()),
        ("learners", fields(&[(name, learner)])),
    ]))
}

/// The agent's values (a `values()` export of 2048 × 3) in the race board's state, as the lab's
/// `qValues()`; empty when it has none.
fn q_view(lab: &mut StudentSnakeGame<Tabular>) -> Result<Vec<f64>, ThrownError> {
    let Some(state) = lab.race_state() else { return Ok(Vec::new()) };
    let values = lab.agent_mut().values()?.filter(|v| v.len() == STATE_COUNT * 3);
    Ok(values.map_or_else(Vec::new, |v| {
        let q = [v[state * 3], v[state * 3 + 1], v[state * 3 + 2]];
        let greedy = (0..3).fold(0, |best, a| if q[a] > q[best] { a } else { best });
        snake_q_view_row(state, q, greedy)
    }))
}

pub(super) fn snake_game_command(
    lab: &mut StudentSnakeGame<Tabular>,
    name: &str,
    args: &JsValue,
) -> Option<Result<JsValue, ThrownError>> {
    let arg = |key: &str| js_sys::Reflect::get(args, &key.into()).ok().and_then(|v| v.as_f64());
    match name {
        "raceStep" => Some((|| {
            let ticks = count(
                "raceStep",
                "ticks",
                arg("ticks").unwrap_or(1.0),
                crate::wasm::MAX_STEPS_PER_CALL,
            )?;
            lab.race_step(ticks)?;
            Ok(JsValue::NULL)
        })()),
        "raceReset" => Some((|| {
            let seed =
                arg("seed").map(|s| crate::wasm::seed("raceReset", "seed", s)).transpose()?;
            lab.race_reset(seed);
            Ok(JsValue::NULL)
        })()),
        _ => None,
    }
}
