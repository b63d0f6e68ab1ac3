//! The light-seeking snake as the page runs it. One page step is [`STEP_SECONDS`] of simulated
//! time, so 200 steps/s is real time whatever the physics `dt`. Finite speeds play the
//! simulation back pose by pose; "as fast as it goes" runs whole decisions without recording
//! poses, so the canvas then shows the robot at decision instants. After "apply in the peg
//! arena" the table is frozen: every trial runs greedy and learns nothing, as in the paper's
//! transfer; that is page state, saved beside the snapshot.

use serde::{Deserialize, Serialize};
use serde_json::Value;

use super::{
    ArgKind, ArgSpec, Args, CommandSpec, Event, Frame, FrameValue, HistoryFile, MAX_NAME_CHARS,
    MAX_TEXT_CHARS, Pace, PageClock, PageLab, decision_json, fresh, json, reading_fields,
    unknown_command,
};
use crate::agent::Mode;
use crate::env::light_snake::{
    ACTION_LABELS, ArenaKind, BODY_STATES, GRAPH_NODES, LIGHT_BINS, OUT_OF_VIEW_NODE, Payoff,
    RewardPreset, TAIL_ANGLES_DEG,
};
use crate::env::registry::render::{
    LIGHT_SNAKE_HEADER_FIELDS, LIGHT_SNAKE_LINK_FIELDS, LIGHT_SNAKE_PEG_FIELDS, record_json,
};
use crate::error::{Error, Result};
use crate::lab::light_snake::{LightSnakeLab, LightSnakeLabConfig, TrialRecord};

/// Simulated seconds one step of the page's clock stands for.
pub const STEP_SECONDS: f64 = 1.0 / 200.0;

/// `{header, link, peg}` for the pose, and the state binning the page labels. A struct, not
/// `json!`: serialized directly, the f32 thresholds keep their shortest decimals (1.19, not
/// 1.190000057220459), which the page prints as labels.
#[derive(Serialize)]
pub struct LightSnakeLayout {
    header: Value,
    link: Value,
    peg: Value,
    light_bins: [f32; LIGHT_BINS.len()],
    tail_angles_deg: [f32; TAIL_ANGLES_DEG.len()],
    out_of_view: usize,
    /// Per reward preset, what ending a decision in each graph node pays.
    state_payoffs: std::collections::BTreeMap<&'static str, Vec<Payoff>>,
}

impl LightSnakeLayout {
    /// The layout (the same for every light snake).
    pub fn new() -> LightSnakeLayout {
        let payoffs = |preset: RewardPreset| -> Vec<Payoff> {
            (0..GRAPH_NODES)
                .map(|node| {
                    let light = (node != OUT_OF_VIEW_NODE).then_some(node / BODY_STATES);
                    preset.payoff(light, node % BODY_STATES)
                })
                .collect()
        };
        let state_payoffs = [RewardPreset::CircleTheLight, RewardPreset::ApproachTheLight]
            .into_iter()
            .map(|preset| (preset.name(), payoffs(preset)))
            .collect();
        LightSnakeLayout {
            header: record_json(&LIGHT_SNAKE_HEADER_FIELDS),
            link: record_json(&LIGHT_SNAKE_LINK_FIELDS),
            peg: record_json(&LIGHT_SNAKE_PEG_FIELDS),
            light_bins: LIGHT_BINS,
            tail_angles_deg: TAIL_ANGLES_DEG,
            out_of_view: OUT_OF_VIEW_NODE,
            state_payoffs,
        }
    }
}

impl Default for LightSnakeLayout {
    fn default() -> Self {
        LightSnakeLayout::new()
    }
}

/// The name the page uses for `arena`.
pub fn arena_name(arena: ArenaKind) -> &'static str {
    match arena {
        ArenaKind::Empty => "empty",
        ArenaKind::Pegs => "pegs",
    }
}

/// A finished trial's `trial` event, with the trial's number (a student's run announces the
/// same).
pub fn trial_event(t: &TrialRecord) -> (usize, Event) {
    let detail = serde_json::json!({
        "trial": t.trial, "mode": t.mode, "arena": t.arena, "decisions": t.decisions,
        "reward": t.total_reward, "seconds": t.seconds, "end": t.end,
    });
    (t.trial, Event { kind: "trial", detail })
}

const COMMANDS: &[CommandSpec] = &[
    CommandSpec::new(
        "setReward",
        &[ArgSpec { name: "preset", kind: ArgKind::Text { max_chars: MAX_NAME_CHARS } }],
    ),
    CommandSpec::new("applyInPegs", &[]),
    CommandSpec::new("learnHere", &[]),
    CommandSpec::new("clearGraphs", &[]),
    CommandSpec::new("exportJson", &[]),
    CommandSpec::new("exportC", &[]),
    CommandSpec::new(
        "importJson",
        &[ArgSpec { name: "json", kind: ArgKind::Text { max_chars: MAX_TEXT_CHARS } }],
    ),
    CommandSpec::new("robotDecide", &[ArgSpec { name: "reading", kind: ArgKind::Object }]),
];

/// The greedy decision for a robot's reading; a reading out of its ranges is a typed error
/// naming the field. x is the robot's own single-precision `x_milli / 1000`, so both sides bin
/// the same number.
fn robot_decide(lab: &LightSnakeLab, reading: &Value) -> Result<String> {
    // A light-snake robot's reading over the serial link (examples/arduino/link/README.md):
    // the CdS direction x in thousandths (-1: the light out of view), the tail angle in degrees.
    let [x_milli, tail_deg] = reading_fields(reading, &["xMilli", "tailDeg"])?[..] else {
        return Err(Error::config("reading", "one value per field"));
    };
    if !(-1..=5000).contains(&x_milli) {
        let why = format!("must be -1 (light out of view) or in [0, 5000], got {x_milli}");
        return Err(Error::config("reading.xMilli", why));
    }
    if !(-90..=90).contains(&tail_deg) {
        let why = format!("must be in [-90, 90] degrees, got {tail_deg}");
        return Err(Error::config("reading.tailDeg", why));
    }
    let x = (x_milli >= 0).then(|| x_milli as f32 / 1000.0);
    // `{state, action}` as the exported header's `light_snake_state` and `act` number them
    // (-1, -1 out of view: the tail held).
    Ok(match lab.reading_action(x, tail_deg as f32) {
        Some((state, action)) => decision_json(state as i64, action as i64),
        None => decision_json(-1, -1),
    })
}

/// What the light snake's `info` holds.
#[derive(Serialize)]
#[serde(rename_all = "camelCase")]
struct Info<'a> {
    config: &'a LightSnakeLabConfig,
    defaults: LightSnakeLabConfig,
    layout: LightSnakeLayout,
    shape: [usize; 2],
    action_labels: &'static [&'static str],
    graph_nodes: usize,
    steps_per_decision: usize,
}

/// The page state saved beside a light snake's snapshot.
#[derive(Default, Deserialize, Serialize)]
struct Saved {
    #[serde(default)]
    frozen: bool,
}

/// The light snake with what the page has been sent.
pub struct LightSnakePage {
    lab: LightSnakeLab,
    /// After "apply in the peg arena": every trial greedy, whatever the page asks.
    frozen: bool,
    /// The last advance's mode, `train` or `greedy`.
    mode: Mode,
    /// Trials sent in frames.
    sent: usize,
    /// The graphs' visit totals last sent: they are sent again only when a count changed.
    sent_graphs: Option<(u64, u64)>,
    /// The newest trial a restored lab had saved: not announced again.
    restored_through: Option<usize>,
}

impl LightSnakePage {
    /// A new light snake.
    pub fn new(config: LightSnakeLabConfig) -> Result<LightSnakePage> {
        Ok(LightSnakePage::wrap(LightSnakeLab::new(config)?, false, None))
    }

    /// The light snake a snapshot was taken of, `state` the page state saved beside it.
    pub fn restore(bytes: &[u8], state: &Value) -> Result<LightSnakePage> {
        let lab = LightSnakeLab::restore(bytes)?;
        // Page state that does not read is the new lab's (not frozen), as the page did.
        let saved: Saved = serde_json::from_value(state.clone()).unwrap_or_default();
        let through = lab.history().last().map(|t| t.trial);
        Ok(LightSnakePage::wrap(lab, saved.frozen, through))
    }

    fn wrap(lab: LightSnakeLab, frozen: bool, restored_through: Option<usize>) -> LightSnakePage {
        LightSnakePage {
            lab,
            frozen,
            mode: Mode::Train,
            sent: 0,
            sent_graphs: None,
            restored_through,
        }
    }

    /// The lab itself.
    pub fn lab(&self) -> &LightSnakeLab {
        &self.lab
    }

    /// Page steps one decision takes.
    pub fn steps_per_decision(&self) -> usize {
        (self.lab.config().env.decision_seconds / STEP_SECONDS).round() as usize
    }

    fn graphs(&self) -> Frame {
        let counts = |values: &[u64]| values.iter().map(|&v| v as f64).collect::<Vec<_>>();
        let arena = |kind: ArenaKind| {
            let graph = self.lab.graph(kind);
            Frame::default()
                .with("visits", FrameValue::F64(counts(&graph.visits)))
                .with("transitions", FrameValue::F64(counts(&graph.transitions)))
        };
        Frame::default()
            .with_json("nodes", &GRAPH_NODES)
            .with("empty", FrameValue::Record(arena(ArenaKind::Empty)))
            .with("pegs", FrameValue::Record(arena(ArenaKind::Pegs)))
            .with_json("distance", &self.lab.graph_distance())
    }
}

impl PageLab for LightSnakePage {
    fn task(&self) -> &'static str {
        "light-snake"
    }

    fn clock(&self) -> PageClock {
        let per_decision = self.steps_per_decision();
        PageClock {
            step_seconds: Some(STEP_SECONDS),
            learner_steps: 1.0 / per_decision.max(1) as f64,
            chunk: per_decision,
        }
    }

    fn info(&self) -> Result<String> {
        let table = self.lab.table();
        Ok(json(&Info {
            config: self.lab.config(),
            defaults: LightSnakeLabConfig::default(),
            layout: LightSnakeLayout::new(),
            shape: [table.states, table.actions],
            action_labels: &ACTION_LABELS,
            graph_nodes: GRAPH_NODES,
            steps_per_decision: self.steps_per_decision(),
        }))
    }

    fn advance(&mut self, steps: usize, pace: Pace) -> Result<usize> {
        self.mode = if self.frozen || pace.greedy() { Mode::Greedy } else { Mode::Train };
        if pace.fast() {
            // A whole decision per call, counted in page steps.
            let done = self.lab.advance_decisions(1, self.mode)?;
            return Ok((done.simulated_seconds / STEP_SECONDS).round() as usize);
        }
        self.lab.advance_time(steps as f64 * STEP_SECONDS, self.mode)?;
        Ok(steps)
    }

    fn frame(&mut self) -> Frame {
        let history = &self.lab.history()[self.sent.min(self.lab.history().len())..];
        let events = fresh(history.iter().map(trial_event).collect(), self.restored_through);
        let mode = if self.mode == Mode::Greedy { "greedy" } else { "train" };
        let mut frame = Frame::default()
            .with("pose", FrameValue::F32(self.lab.pose()))
            .with("qTable", FrameValue::F64(self.lab.table().values.clone()))
            .with_json("history", &history)
            .with_json("arena", &arena_name(self.lab.arena()))
            .with_json("reward", &self.lab.reward_preset().name())
            .with_json("frozen", &self.frozen)
            .with_json("mode", &mode)
            // The newest update with its numbers, for the page's explanation of a decision.
            .with("explain", FrameValue::Json(self.lab.agent().last_update_json()))
            .with_json("events", &events);
        self.sent = self.lab.history().len();
        // The graphs (two 36×36 count matrices) only when a count changed.
        let total = |kind| self.lab.graph(kind).visits.iter().sum::<u64>();
        let key = (total(ArenaKind::Empty), total(ArenaKind::Pegs));
        if self.sent_graphs != Some(key) {
            self.sent_graphs = Some(key);
            frame = frame.with("graphs", FrameValue::Record(self.graphs()));
        }
        frame
    }

    fn commands(&self) -> &'static [CommandSpec] {
        COMMANDS
    }

    fn command(&mut self, name: &str, args: &Args) -> Result<String> {
        let lab = &mut self.lab;
        Ok(match name {
            "setReward" => {
                lab.set_reward(RewardPreset::from_name(args.text("preset")?)?);
                json(&lab.reward_preset().name())
            }
            "applyInPegs" => {
                lab.apply_in_pegs();
                self.frozen = true;
                json(&())
            }
            "learnHere" => {
                lab.set_arena(ArenaKind::Empty);
                self.frozen = false;
                json(&())
            }
            "clearGraphs" => {
                lab.clear_graphs();
                json(&())
            }
            "exportJson" => json(&lab.export_json()),
            "exportC" => json(&lab.export_c()),
            "importJson" => {
                lab.import_json(args.text("json")?)?;
                json(&())
            }
            "robotDecide" => robot_decide(lab, args.object("reading")?)?,
            _ => return Err(unknown_command("light-snake", name, COMMANDS)),
        })
    }

    fn can_snapshot(&self) -> bool {
        // Between trials, where a snapshot is exact.
        self.lab.at_trial_boundary()
    }

    fn snapshot(&self) -> Result<Vec<u8>> {
        self.lab.snapshot()
    }

    fn saved_state(&self) -> String {
        json(&Saved { frozen: self.frozen })
    }

    fn history_files(&self) -> Vec<HistoryFile> {
        vec![HistoryFile {
            file: "light-snake-trials.csv".into(),
            records: json(&self.lab.history()),
        }]
    }
}
