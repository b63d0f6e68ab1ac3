//! The page's side of a lab, beside the training contract ([`super::Lab`]): what the page's
//! worker needs to run a lab in its own time and draw it, owned by Rust so the worker stays one
//! generic adapter (`www/tasks/lab-task.js`) and the per-lab code is here.
//!
//! A [`PageLab`] says what does not change between frames ([`PageLab::info`]: static task data,
//! the config, defaults and layouts) and its clock in page units ([`PageClock`]: what one step of
//! the page's clock is in simulated seconds and learner steps, and the chunk the worker advances
//! by); it advances for the page ([`PageLab::advance`], training or greedy, at a finite speed or
//! as fast as it goes), hands out frames ([`Frame`]: typed arrays stay typed, with the history
//! since the last frame and the events the page announces, [`Event`]), runs named commands
//! ([`CommandSpec`] says whether a command changes saved state, so autosave saves soon), and says
//! when a snapshot can be taken. Plain data crosses: numbers, typed vectors and JSON text.
//!
//! ```
//! use snakelab::lab::page::{Args, FrameValue, Pace, PageTask};
//!
//! let mut lab = PageTask::Maze.build(serde_json::json!({"seed": 3}))?;
//! assert_eq!(lab.clock().chunk, 256);
//! let steps = lab.advance(300, Pace::Train)?;
//! assert_eq!(steps, 300);
//! let frame = lab.frame();
//! assert!(matches!(frame.get("pose"), Some(FrameValue::F32(pose)) if pose.len() == 8));
//! let exported = lab.command("exportJson", &Args::default())?;
//! assert!(exported.starts_with('"'));
//! # Ok::<(), snakelab::Error>(())
//! ```

mod crawler;
mod light_snake;
mod maze;
mod snake_game;
mod snake_game_shared;

pub use crawler::{
    CrawlerPage, DEFAULT_BUDGET, MAX_TRACE_STEPS, deep_episode, deep_history, deep_layout,
    read_page_config,
};
pub use light_snake::{LightSnakeLayout, LightSnakePage, STEP_SECONDS, arena_name, trial_event};
pub use maze::{
    MAX_DEPLOY_ACTIONS, MAZE_HISTORY_FIELDS, MAZE_POSE_FIELDS, MazePage, episode_events,
    maze_history, maze_history_row, maze_layout, maze_pose, maze_pose_row,
};
pub use snake_game::{MAX_TICKS, SnakeGamePage};
pub use snake_game_shared::{
    SnakeGameNames, episode_event, snake_evaluation_row, snake_game_layout, snake_game_names,
    snake_history_row, snake_q_view_row,
};

use serde::Serialize;
use serde_json::Value;

use crate::error::{Error, Result};

/// Longest text argument (an imported policy file) a command reads: 64 Mi characters, well
/// above the largest saved policy.
pub const MAX_TEXT_CHARS: u32 = 64 << 20;
/// Largest index argument (a cell's row or column) a command reads.
pub const MAX_INDEX: u32 = u32::MAX;
/// Longest name argument (a reward preset) a command reads.
pub const MAX_NAME_CHARS: u32 = 64;

/// What one step of the page's clock is, and how the worker slices a request.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(rename_all = "camelCase")]
pub struct PageClock {
    /// Simulated seconds one page step stands for; `None` where the task has no simulated time
    /// (the maze: one page step is one move).
    pub step_seconds: Option<f64>,
    /// Learner steps one page step stands for (the light snake: 1 / page steps per decision).
    pub learner_steps: f64,
    /// Page steps the worker advances by at most between its looks at the time slice.
    pub chunk: usize,
}

/// How the page advances a lab.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Pace {
    /// Learning, at a finite speed.
    Train,
    /// Watching the greedy policy, at a finite speed.
    Greedy,
    /// Learning "as fast as it goes": a lab with a playback (the light snake) runs whole
    /// decisions without recording poses.
    TrainFast,
    /// Watching the greedy policy as fast as it goes.
    GreedyFast,
}

impl Pace {
    /// The pace for the page's request: `greedy` (the "watch greedy" box) and `fast` (as fast as
    /// it goes).
    pub fn of(greedy: bool, fast: bool) -> Pace {
        match (greedy, fast) {
            (false, false) => Pace::Train,
            (true, false) => Pace::Greedy,
            (false, true) => Pace::TrainFast,
            (true, true) => Pace::GreedyFast,
        }
    }

    /// Whether it watches the greedy policy.
    pub fn greedy(self) -> bool {
        matches!(self, Pace::Greedy | Pace::GreedyFast)
    }

    /// Whether it runs as fast as it goes.
    pub fn fast(self) -> bool {
        matches!(self, Pace::TrainFast | Pace::GreedyFast)
    }
}

/// One value of a frame: typed vectors cross as typed arrays, the rest as JSON text.
#[derive(Clone, Debug, PartialEq)]
pub enum FrameValue {
    /// A `Float32Array`.
    F32(Vec<f32>),
    /// A `Float64Array`.
    F64(Vec<f64>),
    /// A `Uint16Array`.
    U16(Vec<u16>),
    /// A `Uint8Array` (a command's file, e.g. an ONNX model).
    U8(Vec<u8>),
    /// Any other value, as JSON text.
    Json(String),
    /// A nested object of named values.
    Record(Frame),
}

/// What the page draws now: named values, in order.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Frame {
    /// The values by name, in the order they were added.
    pub fields: Vec<(&'static str, FrameValue)>,
}

impl Frame {
    /// The frame with `value` added under `name`.
    pub fn with(mut self, name: &'static str, value: FrameValue) -> Frame {
        self.fields.push((name, value));
        self
    }

    /// The frame with `value` added under `name` as JSON text.
    pub fn with_json(self, name: &'static str, value: &impl Serialize) -> Frame {
        self.with(name, FrameValue::Json(json(value)))
    }

    /// The value named `name`.
    pub fn get(&self, name: &str) -> Option<&FrameValue> {
        self.fields.iter().find(|(n, _)| *n == name).map(|(_, v)| v)
    }
}

/// An event the page announces after drawing a frame (`www/events.js`: its names and details).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Event {
    /// The event's name: `episode`, `goal`, `trial`.
    #[serde(rename = "type")]
    pub kind: &'static str,
    /// Its detail, as JSON.
    pub detail: Value,
}

/// The events of the records numbered above `through` (a restored lab's saved records are not
/// news: `www/events.js`, "After a restore"); `None` keeps them all.
pub(crate) fn fresh(events: Vec<(usize, Event)>, through: Option<usize>) -> Vec<Event> {
    events.into_iter().filter(|(n, _)| through.is_none_or(|t| *n > t)).map(|(_, e)| e).collect()
}

/// The integer fields of a robot's reading (an [`ArgKind::Object`] of `robotDecide`), in the
/// order `fields` names them; a missing, unknown or non-integer field is an error naming it
/// (`reading.<field>`). Read from the JSON value by hand, not by a serde derive, and for any
/// number of fields by one function: the package would otherwise carry a reader per robot
/// (BENCHMARKS.md "Package size").
pub(crate) fn reading_fields(reading: &Value, fields: &[&'static str]) -> Result<Vec<i64>> {
    let named = || fields.join(", ");
    let object = reading.as_object().ok_or_else(|| {
        Error::config("reading", format!("must be an object of the fields {}", named()))
    })?;
    if let Some(other) = object.keys().find(|k| !fields.contains(&k.as_str())) {
        let why = format!("is not a field of this robot's reading ({})", named());
        return Err(Error::config(&format!("reading.{other}"), why));
    }
    fields
        .iter()
        .map(|field| match object.get(*field) {
            Some(v) => v.as_i64().ok_or_else(|| {
                Error::config(&format!("reading.{field}"), format!("must be an integer, got {v}"))
            }),
            None => Err(Error::config(&format!("reading.{field}"), "is missing")),
        })
        .collect()
}

/// A robot's decision as the page answers it: `{"state": …, "action": …}` (-1 for none).
pub(crate) fn decision_json(state: i64, action: i64) -> String {
    format!("{{\"state\":{state},\"action\":{action}}}")
}

/// What a command's argument must be.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "camelCase")]
pub enum ArgKind {
    /// An integer in `[0, max]`; `default` when absent (`None`: required).
    Count {
        /// The largest value.
        max: u32,
        /// The value when the argument is absent.
        default: Option<u32>,
    },
    /// A string of at most `max_chars` characters.
    Text {
        /// The longest string.
        max_chars: u32,
    },
    /// A string of at most `max_chars` characters, or absent (the command's default).
    OptionalText {
        /// The longest string.
        max_chars: u32,
    },
    /// A plain object of settings (read as JSON), or absent (`null`).
    Object,
}

/// One named argument of a command.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct ArgSpec {
    /// The argument's name in the command's `args` object.
    pub name: &'static str,
    /// What it must be.
    pub kind: ArgKind,
}

/// A command a lab runs by name, and what it takes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct CommandSpec {
    /// The command's name, as the view sends it.
    pub name: &'static str,
    /// Whether it changes what a snapshot saves, so the worker saves soon after it.
    pub saves: bool,
    /// Whether the worker runs it again and again within the request's `sliceMs` until its
    /// result's `done` (the leaderboard: a game per entrant at a time), so a long command keeps
    /// the page's replies coming.
    pub sliced: bool,
    /// Its arguments.
    pub args: &'static [ArgSpec],
}

impl CommandSpec {
    /// A command named `name` taking `args`, that saves nothing and runs in one call.
    pub const fn new(name: &'static str, args: &'static [ArgSpec]) -> CommandSpec {
        CommandSpec { name, saves: false, sliced: false, args }
    }

    /// This command, marked as changing what a snapshot saves.
    pub const fn that_saves(self) -> CommandSpec {
        CommandSpec { saves: true, ..self }
    }

    /// This command, marked as run in time slices until its result's `done`.
    pub const fn in_slices(self) -> CommandSpec {
        CommandSpec { sliced: true, ..self }
    }
}

/// A command's argument, checked against its [`ArgSpec`].
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Arg {
    /// An [`ArgKind::Count`].
    Count(usize),
    /// An [`ArgKind::Text`].
    Text(String),
    /// An [`ArgKind::OptionalText`].
    OptionalText(Option<String>),
    /// An [`ArgKind::Object`]: the object as JSON, `null` when absent.
    Object(Value),
}

/// A command's arguments by name.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Args(pub Vec<(&'static str, Arg)>);

impl Args {
    fn get(&self, name: &str) -> Result<&Arg> {
        self.0
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(_, a)| a)
            .ok_or_else(|| Error::config(name, "missing command argument"))
    }

    /// The count argument `name`.
    pub fn count(&self, name: &str) -> Result<usize> {
        match self.get(name)? {
            Arg::Count(n) => Ok(*n),
            _ => Err(Error::config(name, "must be an integer")),
        }
    }

    /// The text argument `name`.
    pub fn text(&self, name: &str) -> Result<&str> {
        match self.get(name)? {
            Arg::Text(s) => Ok(s),
            _ => Err(Error::config(name, "must be a string")),
        }
    }

    /// The optional text argument `name` (`None` when absent).
    pub fn optional_text(&self, name: &str) -> Result<Option<&str>> {
        match self.get(name)? {
            Arg::OptionalText(s) => Ok(s.as_deref()),
            _ => Err(Error::config(name, "must be a string or absent")),
        }
    }

    /// The object argument `name` (`null` when absent).
    pub fn object(&self, name: &str) -> Result<&Value> {
        match self.get(name)? {
            Arg::Object(value) => Ok(value),
            _ => Err(Error::config(name, "must be an object")),
        }
    }
}

/// The error of a command a lab does not know.
pub(crate) fn unknown_command(task: &str, name: &str, commands: &[CommandSpec]) -> Error {
    let known: Vec<&str> = commands.iter().map(|c| c.name).collect();
    Error::config(
        "command",
        format!("unknown {task} command '{name}' (known: {})", known.join(", ")),
    )
}

/// The error of a command that answers bytes (an ONNX model) when it is run for JSON: such a
/// command runs through [`PageLab::command_value`].
pub(crate) fn bytes_command(name: &str) -> Error {
    Error::config("command", format!("'{name}' answers bytes: run it through `command_value`"))
}

/// A lab as the page runs it. Its frames, events and cursors (what was sent) are per page
/// session; [`PageLab::saved_state`] is what the page saves beside the snapshot.
pub trait PageLab: Send {
    /// The task's name, as the page's registry spells it.
    fn task(&self) -> &'static str;

    /// What one step of the page's clock is.
    fn clock(&self) -> PageClock;

    /// What does not change between frames, as a JSON object's text: the effective `config`,
    /// the `defaults`, the `layout` and the task's own static data (the maze and its shortest
    /// route, action labels, the table's shape, …).
    fn info(&self) -> Result<String>;

    /// Runs up to `steps` page steps at `pace`; returns the page steps done.
    fn advance(&mut self, steps: usize, pace: Pace) -> Result<usize>;

    /// Runs like [`PageLab::advance`] (the same steps) when a save is due, but stops early where
    /// [`PageLab::can_snapshot`] becomes true, so the worker can save there (the crawler: at the
    /// end of a training episode). By default, [`PageLab::advance`].
    fn advance_to_save(&mut self, steps: usize, pace: Pace) -> Result<usize> {
        self.advance(steps, pace)
    }

    /// What to draw now; the history and events since the last frame.
    fn frame(&mut self) -> Frame;

    /// The commands it runs.
    fn commands(&self) -> &'static [CommandSpec];

    /// Runs command `name`; its result as JSON text (`null` for none).
    fn command(&mut self, name: &str, args: &Args) -> Result<String>;

    /// Runs command `name` as the page calls it: its result as a value, so a command whose
    /// result is a file of bytes (the crawler's `exportOnnx`) can answer a `Uint8Array`. By
    /// default, [`PageLab::command`]'s JSON.
    fn command_value(&mut self, name: &str, args: &Args) -> Result<FrameValue> {
        Ok(FrameValue::Json(self.command(name, args)?))
    }

    /// Whether a snapshot can be taken now (the light snake: between trials; the maze: not
    /// while it watches the greedy policy).
    fn can_snapshot(&self) -> bool;

    /// The lab's snapshot (see [`super::Lab::snapshot`]).
    fn snapshot(&self) -> Result<Vec<u8>>;

    /// Page state saved beside the snapshot, as a JSON object's text (the light snake's frozen
    /// table); [`PageTask::restore`] gets it back.
    fn saved_state(&self) -> String;

    /// Every kept record of each history (the learning curve; the Snake game: each learner's
    /// episodes and evaluations), one CSV file each.
    fn history_files(&self) -> Vec<HistoryFile>;
}

/// One history's records for a CSV file.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct HistoryFile {
    /// The file's name.
    pub file: String,
    /// Its records as a JSON array of objects, fields in column order.
    pub records: String,
}

/// Flat records (`values`, `names.len()` to a record) as a JSON array of objects, their fields
/// in `names` order: written out here because a `serde_json` map would sort the fields, and the
/// CSV's columns follow them. Not generic, so one copy serves every lab's history files.
pub(crate) fn records_json(names: &[&str], values: &[f64]) -> String {
    let mut out = String::from("[");
    for (i, record) in values.chunks(names.len().max(1)).enumerate() {
        out.push_str(if i == 0 { "{" } else { ",{" });
        for (j, (name, value)) in names.iter().zip(record).enumerate() {
            if j > 0 {
                out.push(',');
            }
            out.push_str(&json(name));
            out.push(':');
            out.push_str(&json(value));
        }
        out.push('}');
    }
    out.push(']');
    out
}

/// Every lab the page runs through [`PageLab`], by the page's task name.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PageTask {
    /// `maze`: [`MazePage`].
    Maze,
    /// `light-snake`: [`LightSnakePage`].
    LightSnake,
    /// `crawler`: [`CrawlerPage`].
    Crawler,
    /// `snake-game`: [`SnakeGamePage`].
    SnakeGame,
}

impl PageTask {
    /// Every task, in this order.
    pub const ALL: [PageTask; 4] =
        [PageTask::Maze, PageTask::LightSnake, PageTask::Crawler, PageTask::SnakeGame];

    /// Its name on the page.
    pub fn name(self) -> &'static str {
        match self {
            PageTask::Maze => "maze",
            PageTask::LightSnake => "light-snake",
            PageTask::Crawler => "crawler",
            PageTask::SnakeGame => "snake-game",
        }
    }

    /// The task called `name`, if there is one.
    pub fn from_name(name: &str) -> Option<PageTask> {
        PageTask::ALL.into_iter().find(|t| t.name() == name)
    }

    /// The task called `name`; the error lists the known names.
    pub fn parse(name: &str) -> Result<PageTask> {
        PageTask::from_name(name).ok_or_else(|| Error::config("task", PageTask::unknown(name)))
    }

    /// What an unknown task name is told.
    pub fn unknown(name: &str) -> String {
        let known: Vec<&str> = PageTask::ALL.iter().map(|t| t.name()).collect();
        format!("unknown task '{name}' (known: {})", known.join(", "))
    }

    /// The config a lab gets when given none, as JSON.
    pub fn default_config(self) -> Value {
        match self {
            PageTask::Maze => to_value(&crate::lab::maze::MazeLabConfig::default()),
            PageTask::LightSnake => {
                to_value(&crate::lab::light_snake::LightSnakeLabConfig::default())
            }
            PageTask::Crawler => CrawlerPage::default_config(),
            PageTask::SnakeGame => to_value(&crate::lab::snake_game::SnakeGameLabConfig::default()),
        }
    }

    /// The lab built from `config` laid over the defaults ([`over_defaults`]; `null`: the
    /// defaults).
    pub fn build(self, config: Value) -> Result<Box<dyn PageLab>> {
        let config = match config {
            Value::Null => self.default_config(),
            given => over_defaults(self.default_config(), given),
        };
        Ok(match self {
            PageTask::Maze => Box::new(MazePage::new(crate::error::config_from_value(&config)?)?),
            PageTask::LightSnake => {
                Box::new(LightSnakePage::new(crate::error::config_from_value(&config)?)?)
            }
            PageTask::Crawler => Box::new(CrawlerPage::new(config)?),
            PageTask::SnakeGame => {
                Box::new(SnakeGamePage::new(crate::error::config_from_value(&config)?)?)
            }
        })
    }

    /// The lab a snapshot was taken of, with the page state saved beside it (`state`: a JSON
    /// object; fields it lacks take their new-lab values).
    pub fn restore(self, bytes: &[u8], state: &Value) -> Result<Box<dyn PageLab>> {
        Ok(match self {
            PageTask::Maze => Box::new(MazePage::restore(bytes)?),
            PageTask::LightSnake => Box::new(LightSnakePage::restore(bytes, state)?),
            PageTask::Crawler => Box::new(CrawlerPage::restore(bytes, state)?),
            PageTask::SnakeGame => Box::new(SnakeGamePage::restore(bytes)?),
        })
    }
}

/// `given` with its missing fields, at any depth, taken from `defaults` (as the page's
/// `www/tasks/config.js` `withDefaults` lays a form over a lab's defaults): a value that is not
/// an object on either side replaces the default whole, and so does an object that shares no
/// field with the default (another variant of a Rust enum, which must not get both keys).
pub fn over_defaults(defaults: Value, given: Value) -> Value {
    match (defaults, given) {
        (Value::Object(mut defaults), Value::Object(given)) => {
            if !given.is_empty() && !given.keys().any(|k| defaults.contains_key(k)) {
                return Value::Object(given);
            }
            for (key, value) in given {
                let merged = match defaults.remove(&key) {
                    Some(default) => over_defaults(default, value),
                    None => value,
                };
                defaults.insert(key, merged);
            }
            Value::Object(defaults)
        }
        (_, given) => given,
    }
}

/// A value as JSON text; the page's values are plain data, so this cannot fail.
pub(crate) fn json(value: &impl Serialize) -> String {
    serde_json::to_string(value).unwrap_or_else(|_| "null".into())
}

/// A value as a JSON value (plain data: cannot fail).
fn to_value(value: &impl Serialize) -> Value {
    serde_json::to_value(value).unwrap_or(Value::Null)
}
