//! The maze lab as the page runs it: one page step is one move; frames carry the robot's pose,
//! the running episode's trail, the Q-table and the episodes since the last frame, and announce
//! each finished episode (`episode`, and `goal` when it reached the exit).

use serde::Serialize;
use serde_json::Value;

use super::{
    ArgKind, ArgSpec, Args, CommandSpec, Event, Frame, FrameValue, HistoryFile, MAX_INDEX,
    MAX_TEXT_CHARS, Pace, PageClock, PageLab, decision_json, fresh, json, reading_fields,
    records_json, unknown_command,
};
use crate::agent::{EpisodeStats, Mode};
use crate::env::maze::Pose;
use crate::env::registry::render::record_json;
use crate::error::{Error, Result};
use crate::lab::maze::{EpisodeRecord, MazeLab, MazeLabConfig};

/// Most actions `deployPhysics` drives: each simulates about a second of rapier2d physics.
pub const MAX_DEPLOY_ACTIONS: u32 = 100_000;

/// Names of [`maze_pose`]'s numbers, in order.
pub const MAZE_POSE_FIELDS: [&str; 8] =
    ["row", "col", "heading", "steps", "reward", "epsilon", "watching", "episodes"];

/// Names of one episode's numbers in [`maze_history`], in order.
pub const MAZE_HISTORY_FIELDS: [&str; 5] =
    ["episode", "steps", "reward", "reached_goal", "epsilon"];

/// Moves the page's worker runs between its looks at the time slice.
const CHUNK: usize = 256;

/// `{pose, history}`: the record layouts of [`maze_pose`] and one episode of [`maze_history`].
pub fn maze_layout() -> Value {
    serde_json::json!({
        "pose": record_json(&MAZE_POSE_FIELDS),
        "history": record_json(&MAZE_HISTORY_FIELDS),
    })
}

/// The robot and its running episode: `[row, col, heading (0 up, 1 right, 2 down, 3 left),
/// steps in the running episode, its reward so far, ε, watching (1 = greedy episode), training
/// episodes done]`.
pub fn maze_pose(lab: &MazeLab) -> Vec<f32> {
    let (episodes, watching) = (lab.history().total(), lab.watching());
    maze_pose_row(lab.pose(), &lab.current_episode(), lab.agent().epsilon(), watching, episodes)
}

/// [`maze_pose`]'s numbers for a robot at `pose` in the running episode `current`, from any
/// learner (the student lab's too).
pub fn maze_pose_row(
    pose: Pose,
    current: &EpisodeStats,
    epsilon: f64,
    watching: bool,
    episodes: usize,
) -> Vec<f32> {
    let values: [f32; MAZE_POSE_FIELDS.len()] = [
        pose.cell.0 as f32,
        pose.cell.1 as f32,
        pose.heading.index() as f32,
        current.steps as f32,
        current.total_reward as f32,
        epsilon as f32,
        watching as u8 as f32,
        episodes as f32,
    ];
    values.to_vec()
}

/// One episode's numbers, in [`MAZE_HISTORY_FIELDS`] order (the student lab's history too).
pub fn maze_history_row(r: &EpisodeRecord) -> [f64; MAZE_HISTORY_FIELDS.len()] {
    [r.episode as f64, r.steps as f64, r.total_reward, r.reached_goal as u8 as f64, r.epsilon]
}

/// Training episodes numbered `from` (0-based) and later that are kept, flat, by
/// [`MAZE_HISTORY_FIELDS`].
pub fn maze_history(lab: &MazeLab, from: usize) -> Vec<f64> {
    lab.history().since(from).flat_map(maze_history_row).collect()
}

/// A finished training episode's events, with the episode's number: `episode`, and `goal` if it
/// reached the exit (a student's run announces the same).
pub fn episode_events(r: &EpisodeRecord) -> Vec<(usize, Event)> {
    let finished = Event {
        kind: "episode",
        detail: serde_json::json!({
            "episode": r.episode, "steps": r.steps, "reward": r.total_reward,
            "reachedGoal": r.reached_goal, "epsilon": r.epsilon,
        }),
    };
    let mut events = vec![(r.episode, finished)];
    if r.reached_goal {
        let goal = serde_json::json!({"episode": r.episode, "steps": r.steps});
        events.push((r.episode, Event { kind: "goal", detail: goal }));
    }
    events
}

const COMMANDS: &[CommandSpec] = &[
    CommandSpec::new(
        "toggleWall",
        &[
            ArgSpec { name: "row", kind: ArgKind::Count { max: MAX_INDEX, default: None } },
            ArgSpec { name: "col", kind: ArgKind::Count { max: MAX_INDEX, default: None } },
        ],
    )
    .that_saves(),
    CommandSpec::new(
        "importJson",
        &[ArgSpec { name: "json", kind: ArgKind::Text { max_chars: MAX_TEXT_CHARS } }],
    )
    .that_saves(),
    CommandSpec::new("exportJson", &[]),
    CommandSpec::new("exportC", &[]),
    CommandSpec::new(
        "deployPhysics",
        &[ArgSpec {
            name: "maxActions",
            kind: ArgKind::Count { max: MAX_DEPLOY_ACTIONS, default: Some(300) },
        }],
    ),
    CommandSpec::new("greedyStepsToGoal", &[]),
    CommandSpec::new("robotDecide", &[ArgSpec { name: "reading", kind: ArgKind::Object }]),
];

/// The greedy decision for a robot's reading; a sensor that is not 0 or 1 is a typed error
/// naming it.
fn robot_decide(lab: &MazeLab, reading: &Value) -> Result<String> {
    // A maze robot's reading over the serial link (examples/arduino/link/README.md): each of
    // its three sensors 1 when an obstacle is nearer than its threshold, else 0.
    let [left, right, ahead] = reading_fields(reading, &["left", "right", "ahead"])?[..] else {
        return Err(Error::config("reading", "one value per field"));
    };
    let bit = |field: &str, v: i64| match v {
        0 | 1 => Ok(v == 1),
        _ => Err(Error::config(&format!("reading.{field}"), format!("must be 0 or 1, got {v}"))),
    };
    let (state, action) =
        lab.sensor_action(bit("left", left)?, bit("right", right)?, bit("ahead", ahead)?)?;
    Ok(decision_json(state as i64, action as i64))
}

/// What the maze's `info` holds beside the layout.
#[derive(Serialize)]
#[serde(rename_all = "camelCase")]
struct Info<'a> {
    maze: crate::env::maze::MazeSpec,
    config: &'a MazeLabConfig,
    defaults: MazeLabConfig,
    layout: Value,
    shape: [usize; 2],
    action_labels: &'static [&'static str],
    shortest: crate::lab::maze::Shortest,
}

/// The maze lab with what the page has been sent.
pub struct MazePage {
    lab: MazeLab,
    /// Training episodes sent in frames.
    sent: usize,
    /// The newest greedy (watch) episode that ended.
    last_greedy: Option<EpisodeStats>,
    /// Whether the last advance watched the greedy policy (no save then).
    greedy: bool,
    /// The newest episode a restored lab had saved: not announced again.
    restored_through: Option<usize>,
}

impl MazePage {
    /// A new maze lab.
    pub fn new(config: MazeLabConfig) -> Result<MazePage> {
        Ok(MazePage::wrap(MazeLab::new(config)?, None))
    }

    /// The maze lab a snapshot was taken of.
    pub fn restore(bytes: &[u8]) -> Result<MazePage> {
        let lab = MazeLab::restore(bytes)?;
        let through = lab.history().since(0).last().map(|r| r.episode);
        Ok(MazePage::wrap(lab, through))
    }

    fn wrap(lab: MazeLab, restored_through: Option<usize>) -> MazePage {
        MazePage { lab, sent: 0, last_greedy: None, greedy: false, restored_through }
    }

    /// The lab itself.
    pub fn lab(&self) -> &MazeLab {
        &self.lab
    }
}

impl PageLab for MazePage {
    fn task(&self) -> &'static str {
        "maze"
    }

    fn clock(&self) -> PageClock {
        PageClock { step_seconds: None, learner_steps: 1.0, chunk: CHUNK }
    }

    fn info(&self) -> Result<String> {
        let table = self.lab.table();
        Ok(json(&Info {
            maze: self.lab.env().maze().to_spec(),
            config: self.lab.config(),
            defaults: MazeLabConfig::default(),
            layout: maze_layout(),
            shape: [table.states, table.actions],
            action_labels: self.lab.moves().labels(),
            shortest: self.lab.shortest()?,
        }))
    }

    fn advance(&mut self, steps: usize, pace: Pace) -> Result<usize> {
        self.greedy = pace.greedy();
        let mode = if self.greedy { Mode::Greedy } else { Mode::Train };
        let done = self.lab.advance(steps, mode)?;
        if done.greedy_episode.is_some() {
            self.last_greedy = done.greedy_episode;
        }
        Ok(done.steps)
    }

    fn frame(&mut self) -> Frame {
        let history = maze_history(&self.lab, self.sent);
        let events: Vec<_> = self.lab.history().since(self.sent).flat_map(episode_events).collect();
        self.sent = self.lab.history().total();
        Frame::default()
            .with("pose", FrameValue::F32(maze_pose(&self.lab)))
            .with("trail", FrameValue::U16(self.lab.trail_cells().map(|c| c as u16).collect()))
            .with("qTable", FrameValue::F64(self.lab.table().values.clone()))
            .with("history", FrameValue::F64(history))
            .with_json("lastGreedy", &self.last_greedy)
            // The newest update with its numbers, for the page's explanation of a step.
            .with("explain", FrameValue::Json(self.lab.agent().last_update_json()))
            .with_json("events", &fresh(events, self.restored_through))
    }

    fn commands(&self) -> &'static [CommandSpec] {
        COMMANDS
    }

    fn command(&mut self, name: &str, args: &Args) -> Result<String> {
        let lab = &mut self.lab;
        Ok(match name {
            "toggleWall" => {
                lab.toggle_wall((args.count("row")?, args.count("col")?))?;
                json(&())
            }
            "importJson" => {
                lab.import_json(args.text("json")?)?;
                json(&())
            }
            "exportJson" => json(&lab.export_json()),
            "exportC" => json(&lab.export_c()),
            "deployPhysics" => json(&lab.deploy_physics(args.count("maxActions")?)?),
            "greedyStepsToGoal" => json(&lab.greedy_steps_to_goal()?),
            "robotDecide" => robot_decide(lab, args.object("reading")?)?,
            _ => return Err(unknown_command("maze", name, COMMANDS)),
        })
    }

    fn can_snapshot(&self) -> bool {
        // A tabular episode is a cursor: any training step will do.
        !self.greedy
    }

    fn snapshot(&self) -> Result<Vec<u8>> {
        Ok(self.lab.snapshot())
    }

    fn saved_state(&self) -> String {
        "{}".into()
    }

    fn history_files(&self) -> Vec<HistoryFile> {
        let values: Vec<f64> = self.lab.history().since(0).flat_map(maze_history_row).collect();
        vec![HistoryFile {
            file: "maze-episodes.csv".into(),
            records: records_json(&MAZE_HISTORY_FIELDS, &values),
        }]
    }
}
