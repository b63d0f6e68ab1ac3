//! What the Snake game's page lab and a student's run of it (`src/wasm/student`) both send:
//! the record layouts and rows of the boards, histories, evaluations and Q-values, the names
//! the page shows, and the episode event.

use serde::Serialize;
use serde_json::Value;

use super::Event;
use crate::env::registry::render::{SNAKE_GAME_BOARD_HEADER_FIELDS, record_json};
use crate::env::snake::{ACTION_LABELS, End, Features};
use crate::lab::layouts::{
    SNAKE_GAME_EVALUATION_FIELDS as EVALUATION_FIELDS, SNAKE_GAME_HISTORY_FIELDS as HISTORY_FIELDS,
    SNAKE_GAME_Q_VIEW_FIELDS as Q_VIEW_FIELDS,
};
use crate::lab::snake_game::{AgentKind, EpisodeRecord, Evaluation, LearnerKind};

/// `{board, history, evaluation, q_view}`: the record layouts of a board's header in the boards
/// (its cells follow), one episode of the history, one evaluation and the Q-values.
pub fn snake_game_layout() -> Value {
    serde_json::json!({
        "board": record_json(&SNAKE_GAME_BOARD_HEADER_FIELDS),
        "history": record_json(&HISTORY_FIELDS),
        "evaluation": record_json(&EVALUATION_FIELDS),
        "q_view": record_json(&Q_VIEW_FIELDS),
    })
}

/// One training episode's numbers, in [`HISTORY_FIELDS`] order (the student lab's too).
pub fn snake_history_row(r: &EpisodeRecord) -> [f64; HISTORY_FIELDS.len()] {
    let end = End::code(Some(r.end)) as f64;
    [r.episode as f64, r.length as f64, r.steps as f64, r.total_reward, r.epsilon, end]
}

/// One evaluation's numbers, in [`EVALUATION_FIELDS`] order (the student lab's too).
pub fn snake_evaluation_row(e: &Evaluation) -> [f64; EVALUATION_FIELDS.len()] {
    [
        e.episode as f64,
        e.steps_trained as f64,
        e.length.mean,
        e.length.std,
        e.length.min,
        e.length.max,
        e.steps.mean,
    ]
}

/// The Q-values' numbers: the 11-bit `state`, its three values and the greedy action.
pub fn snake_q_view_row(state: usize, q: [f64; 3], greedy: usize) -> Vec<f64> {
    let values: [f64; Q_VIEW_FIELDS.len()] = [state as f64, q[0], q[1], q[2], greedy as f64];
    values.to_vec()
}

/// One agent in the page's list: its config name, what the page calls it, whether it learns.
#[derive(Serialize)]
struct AgentEntry {
    name: &'static str,
    label: &'static str,
    learns: bool,
}

/// One choice of what DQN observes: the `dqn_features` name and the menu's label.
#[derive(Serialize)]
pub struct FeatureEntry {
    name: &'static str,
    label: &'static str,
}

/// What the Snake game's page names, from the types that own the names: every agent, the
/// learners' chart titles, what DQN may observe, the end codes of the boards, the actions.
#[derive(Serialize)]
#[serde(rename_all = "camelCase")]
pub struct SnakeGameNames {
    agents: Vec<AgentEntry>,
    learner_titles: serde_json::Map<String, Value>,
    dqn_features: Vec<FeatureEntry>,
    ends: [&'static str; 7],
    action_labels: [&'static str; 3],
}

/// The names the Snake game's page shows (the student lab's info carries them too).
pub fn snake_game_names() -> SnakeGameNames {
    let agents = AgentKind::ALL.iter().map(|&kind| match kind {
        AgentKind::Learner(l) => AgentEntry { name: l.name(), label: l.label().0, learns: true },
        AgentKind::Planner(p) => AgentEntry { name: p.name(), label: p.label(), learns: false },
    });
    let learners = [LearnerKind::TabularQ, LearnerKind::Dqn];
    SnakeGameNames {
        agents: agents.collect(),
        learner_titles: learners.iter().map(|l| (l.name().into(), l.label().1.into())).collect(),
        dqn_features: Features::ALL
            .iter()
            .map(|f| FeatureEntry { name: f.name(), label: f.label() })
            .collect(),
        ends: End::LABELS,
        action_labels: ACTION_LABELS,
    }
}

/// A finished training episode's event (a student's run announces the same).
pub fn episode_event(learner: LearnerKind, r: &EpisodeRecord) -> Event {
    Event {
        kind: "episode",
        detail: serde_json::json!({
            "learner": learner.name(), "episode": r.episode, "length": r.length,
            "steps": r.steps, "reward": r.total_reward, "epsilon": r.epsilon,
        }),
    }
}
