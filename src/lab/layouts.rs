//! The names of the numbers in each flat record the lab facades hand out (`pose()`,
//! `historySince()`, `qValues()`, ...), in their order: the facades' `layout()` says where
//! each sits, and the package's TypeScript names them as string unions (`DeepHistoryField`, ...).
//! The records the env scenes share are in [`crate::env::registry::render`], the maze's in
//! [`super::page`].

/// One episode of `DeepLab.historySince()`.
pub const DEEP_HISTORY_FIELDS: [&str; 5] = ["episode", "steps", "reward", "terminated", "end_step"];

/// `DeepLab.episode()`.
pub const DEEP_EPISODE_FIELDS: [&str; 3] = ["steps", "reward", "watching"];

/// One episode of `SnakeGameLab.historySince()`.
pub const SNAKE_GAME_HISTORY_FIELDS: [&str; 6] =
    ["episode", "length", "steps", "reward", "epsilon", "end"];

/// One state of `SnakeGameLab.qValues()`.
pub const SNAKE_GAME_Q_VIEW_FIELDS: [&str; 5] =
    ["state", "q_straight", "q_left", "q_right", "greedy"];

/// One evaluation of `SnakeGameLab.evaluationsSince()`.
pub const SNAKE_GAME_EVALUATION_FIELDS: [&str; 7] = [
    "episode",
    "steps_trained",
    "length_mean",
    "length_std",
    "length_min",
    "length_max",
    "steps_mean",
];
