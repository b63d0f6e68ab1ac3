//! The crawler (the deep lab's `crawler` task, after Szklarski, Zawidzka and Zawidzki) as the
//! page runs it: one page step is one action, `CrawlerConfig::action_seconds` of simulated time.
//! Training stops at the budget (in steps): past it the lab only watches the greedy policy, so a
//! page left alone ends up showing the gait it learned. Frames carry the pose, the joint rates,
//! the distance travelled, the episodes since the last frame and the learner's figures; they
//! announce each finished episode (`episode`) and, once per budget, `budgetdone`.

use serde::Serialize;
use serde_json::Value;

use super::{
    ArgKind, ArgSpec, Args, CommandSpec, Event, Frame, FrameValue, HistoryFile, MAX_TEXT_CHARS,
    Pace, PageClock, PageLab, bytes_command, fresh, json, to_value, unknown_command,
};
use crate::agent::Mode;
use crate::agent::crossq::CrossQConfig;
use crate::agent::sac::SacConfig;
use crate::agent::sac_explain::SacExplain;
use crate::env::registry::render::{BODY_POSE_FIELDS, record_json};
use crate::error::{Error, Result, config_from_value};
use crate::export::c_mlp::CChoice;
use crate::lab::deep::{Algo, DeepEpisode, DeepLab, DeepLabConfig, DeepTask};
use crate::lab::layouts::{DEEP_EPISODE_FIELDS, DEEP_HISTORY_FIELDS};

/// The training budget, in steps, when the config names none.
pub const DEFAULT_BUDGET: u64 = 20_000;

/// Most steps one trace (the paper's Fig. 4) records: its poses take `modules × 3` numbers a
/// step.
pub const MAX_TRACE_STEPS: u32 = 10_000;

/// Steps a trace records when the command names none: Fig. 4 shows the first 100.
const TRACE_STEPS: u32 = 100;

/// Actions the page's worker runs between its looks at the time slice: one is 50 physics steps
/// plus a gradient step (~3 ms).
const CHUNK: usize = 4;

/// The page's learner menu: each entry's value (what the `preset` attribute and the page
/// config's `learner` name), its label, and the learner and preset it runs.
const LEARNERS: [(&str, &str, Algo, &str); 3] = [
    ("browser", "SAC, browser default", Algo::Sac, "crawler"),
    ("crossq", "CrossQ", Algo::CrossQ, "crawler"),
    ("paper", "SAC, paper", Algo::Sac, "paper"),
];

/// One entry of the learner menu, labelled by what it runs.
#[derive(Serialize)]
struct LearnerChoice {
    value: &'static str,
    label: String,
}

/// The menu's entries, each label naming what differs between them, from the presets
/// themselves: "SAC, browser default (lr 1e-3, (64, 64), 4-step returns, 1 update every step)".
fn learner_choices() -> Result<Vec<LearnerChoice>> {
    let plural = |n: usize, one: &str| format!("{n} {one}{}", if n == 1 { "" } else { "s" });
    let sizes = |hidden: &[usize]| {
        let sizes: Vec<String> = hidden.iter().map(usize::to_string).collect();
        format!("({})", sizes.join(", "))
    };
    let mut choices = Vec::with_capacity(LEARNERS.len());
    for (value, name, algo, preset) in LEARNERS {
        let mut parts = Vec::new();
        let (rate, n_step, every, updates) = if algo == Algo::CrossQ {
            let c = CrossQConfig::preset(preset)?;
            let (actor, critics) = (sizes(&c.actor_hidden), sizes(&c.critic_hidden));
            parts.push(format!("actor {actor}, critics {critics}"));
            (c.learning_rate, c.n_step, c.train_freq, c.gradient_steps)
        } else {
            let c = SacConfig::preset(preset)?;
            parts.push(sizes(&c.hidden));
            if c.use_sde {
                parts.push("gSDE".into());
            }
            (c.learning_rate, c.n_step, c.train_freq, c.gradient_steps)
        };
        parts.insert(0, format!("lr {rate:e}"));
        if n_step > 1 {
            parts.push(format!("{n_step}-step returns"));
        }
        let every = if every == 1 { "step".into() } else { plural(every, "step") };
        parts.push(format!("{} every {every}", plural(updates, "update")));
        let label = format!("{name} ({})", parts.join(", "));
        choices.push(LearnerChoice { value, label });
    }
    Ok(choices)
}

/// The menu entry a config runs: its learner at a menu preset, with no settings of its own.
fn learner_choice(config: &DeepLabConfig) -> Option<&'static str> {
    if config.sac.is_some() || config.crossq.is_some() {
        return None;
    }
    let preset = config.preset_or_default();
    LEARNERS.iter().find(|(_, _, algo, p)| *algo == config.learner() && *p == preset).map(|l| l.0)
}

/// `{history, episode, crawler_module}`: the record layouts of one episode of [`deep_history`],
/// of [`deep_episode`] and of one module of the crawler's pose.
pub fn deep_layout() -> Value {
    serde_json::json!({
        "history": record_json(&DEEP_HISTORY_FIELDS),
        "episode": record_json(&DEEP_EPISODE_FIELDS),
        "crawler_module": record_json(&BODY_POSE_FIELDS),
    })
}

/// One episode's numbers, in [`DEEP_HISTORY_FIELDS`] order.
fn history_row(e: &DeepEpisode) -> [f64; DEEP_HISTORY_FIELDS.len()] {
    [e.episode as f64, e.steps as f64, e.total_reward, e.terminated as u8 as f64, e.end_step as f64]
}

/// Training episodes from index `from` on, flat, by [`DEEP_HISTORY_FIELDS`].
pub fn deep_history(lab: &DeepLab, from: usize) -> Vec<f64> {
    let history = lab.history();
    history[from.min(history.len())..].iter().flat_map(history_row).collect()
}

/// The running episode: `[steps, return, watching (1 = greedy episode)]`.
pub fn deep_episode(lab: &DeepLab) -> [f64; DEEP_EPISODE_FIELDS.len()] {
    let e = lab.current_episode();
    [e.steps as f64, e.total_reward, lab.watching() as u8 as f64]
}

/// A finished episode as the page reads it: the history's fields by name, and the distance.
#[derive(Serialize)]
struct Episode {
    episode: usize,
    steps: usize,
    reward: f64,
    terminated: u8,
    end_step: u64,
    /// Forward travel over the episode, m.
    distance: f64,
}

impl Episode {
    fn of(e: &DeepEpisode) -> Episode {
        Episode {
            episode: e.episode,
            steps: e.steps,
            reward: e.total_reward,
            terminated: e.terminated as u8,
            end_step: e.end_step,
            distance: e.distance.unwrap_or(f64::NAN),
        }
    }

    fn event(&self) -> (usize, Event) {
        let detail = serde_json::json!({
            "episode": self.episode, "steps": self.steps, "reward": self.reward,
            "distance": self.distance,
        });
        (self.episode, Event { kind: "episode", detail })
    }
}

/// A budget read from a config, a saved lab or the `setBudget` command.
fn read_budget(value: &Value) -> Result<u64> {
    value.as_u64().ok_or_else(|| {
        Error::config("budget", format!("budget must be a number of steps >= 0, got '{value}'"))
    })
}

const COMMANDS: &[CommandSpec] = &[
    CommandSpec::new(
        "trace",
        &[ArgSpec {
            name: "steps",
            kind: ArgKind::Count { max: MAX_TRACE_STEPS, default: Some(TRACE_STEPS) },
        }],
    ),
    // The budget, the policy and the lab are saved with the next snapshot, taken between
    // episodes only: a save soon after a command could land inside one.
    CommandSpec::new(
        "setBudget",
        &[ArgSpec { name: "budget", kind: ArgKind::Count { max: u32::MAX, default: None } }],
    ),
    CommandSpec::new("exportJson", &[]),
    CommandSpec::new("exportC", &[ArgSpec { name: "choice", kind: ArgKind::Object }]),
    CommandSpec::new("exportOnnx", &[]),
    CommandSpec::new(
        "importJson",
        &[ArgSpec { name: "json", kind: ArgKind::Text { max_chars: MAX_TEXT_CHARS } }],
    ),
];

/// What the crawler's `info` holds.
#[derive(Serialize)]
#[serde(rename_all = "camelCase")]
struct Info<'a> {
    config: &'a DeepLabConfig,
    defaults: Value,
    layout: Value,
    budget: u64,
    modules: usize,
    joints: usize,
    /// Simulated seconds of one action (one page step).
    step_seconds: f64,
    /// Steps of an episode, at most.
    max_steps: usize,
    /// The learner menu as Rust defines it, so its labels describe what runs.
    learners: Vec<LearnerChoice>,
    /// The menu entry the lab runs, if it runs one.
    learner: Option<&'static str>,
    /// The learner's name ("SAC", "CrossQ"), for the page's figures.
    learner_name: &'static str,
}

/// What the page saves beside the snapshot.
#[derive(Serialize)]
#[serde(rename_all = "camelCase")]
struct Saved {
    budget: u64,
    /// For the saved run's status ("saved at step N").
    total_steps: u64,
}

/// The crawler's deep lab with its budget and what the page has been sent.
pub struct CrawlerPage {
    lab: DeepLab,
    /// Training steps the lab takes at most; past them it watches the greedy policy.
    budget: u64,
    /// Training episodes sent in frames.
    sent: usize,
    /// Whether the last advance watched the greedy policy.
    greedy: bool,
    /// Whether `budgetdone` was sent for the current budget (raising it arms it again).
    budget_reported: bool,
    /// The newest episode a restored lab had saved: not announced again.
    restored_through: Option<usize>,
}

impl CrawlerPage {
    /// The config a new page lab gets when given none: the deep lab's on the crawler task, and
    /// the default budget.
    pub fn default_config() -> Value {
        let mut config =
            to_value(&DeepLabConfig { task: DeepTask::Crawler, ..DeepLabConfig::default() });
        if let Value::Object(fields) = &mut config {
            fields.insert("budget".into(), DEFAULT_BUDGET.into());
        }
        config
    }

    /// A new crawler lab from `config` (see [`read_page_config`]).
    pub fn new(config: Value) -> Result<CrawlerPage> {
        let (config, budget) = read_page_config(config)?;
        Ok(CrawlerPage::wrap(DeepLab::new(config)?, budget, None))
    }

    /// The crawler lab a snapshot was taken of, with the budget saved beside it (`state`; the
    /// default budget where it has none).
    pub fn restore(bytes: &[u8], state: &Value) -> Result<CrawlerPage> {
        let lab = DeepLab::restore(bytes)?;
        if lab.task() != DeepTask::Crawler {
            return Err(Error::Snapshot(format!("a {} lab, not the crawler's", lab.task().name())));
        }
        let budget = match state.get("budget") {
            None | Some(Value::Null) => DEFAULT_BUDGET,
            Some(value) => read_budget(value)?,
        };
        let through = lab.history().last().map(|e| e.episode);
        let mut page = CrawlerPage::wrap(lab, budget, through);
        // A restored lab's spent budget is not news either.
        page.budget_reported = page.spent();
        Ok(page)
    }

    fn wrap(lab: DeepLab, budget: u64, restored_through: Option<usize>) -> CrawlerPage {
        CrawlerPage {
            lab,
            budget,
            sent: 0,
            greedy: false,
            budget_reported: false,
            restored_through,
        }
    }

    /// The lab itself.
    pub fn lab(&self) -> &DeepLab {
        &self.lab
    }

    /// Whether training has used its budget.
    fn spent(&self) -> bool {
        self.lab.total_steps() >= self.budget
    }

    /// The steps of a request of `steps` that this advance runs, and in which mode: never
    /// training past the budget.
    fn room(&mut self, steps: usize, pace: Pace) -> (usize, Mode) {
        self.greedy = pace.greedy() || self.spent();
        if self.greedy {
            return (steps, Mode::Greedy);
        }
        let left = self.budget.saturating_sub(self.lab.total_steps());
        (steps.min(usize::try_from(left).unwrap_or(usize::MAX)), Mode::Train)
    }

    /// The last step's decision explained ([`DeepLab::crawler_explain`]) as JSON, `null`
    /// before the first step; an observation the learner refuses (never one the crawler
    /// returned) explains nothing rather than failing the frame.
    fn explain_json(&self) -> String {
        let explain = self.lab.crawler_explain().ok().flatten();
        SacExplain::json(explain.as_ref())
    }

    fn episodes_since(&self, from: usize) -> Vec<Episode> {
        let history = self.lab.history();
        history[from.min(history.len())..].iter().map(Episode::of).collect()
    }
}

/// Reads the crawler page's config: a [`DeepLabConfig`] (its `task` is the crawler whatever it
/// says) with the training `budget` in steps beside it (default [`DEFAULT_BUDGET`]), and
/// optionally the learner menu's `learner` (`browser`, `crossq` or `paper`) in place of `algo`
/// and `preset`. A student's agent on the page's crawler reads its config here too.
pub fn read_page_config(config: Value) -> Result<(DeepLabConfig, u64)> {
    let mut fields = match config {
        Value::Object(fields) => fields,
        Value::Null => serde_json::Map::new(),
        _ => return Err(Error::config("config", "must be an object")),
    };
    let budget = match fields.remove("budget") {
        None | Some(Value::Null) => DEFAULT_BUDGET,
        Some(value) => read_budget(&value)?,
    };
    if let Some(value) = fields.remove("learner") {
        let (algo, preset) = menu_entry(&value)?;
        let given = |name: &str| fields.get(name).is_some_and(|v| !v.is_null());
        if given("algo") || given("preset") {
            return Err(Error::config(
                "learner",
                "give `learner` or `algo` and `preset`, not both",
            ));
        }
        fields.insert("algo".into(), algo.name().into());
        fields.insert("preset".into(), preset.into());
    }
    fields.insert("task".into(), DeepTask::Crawler.name().into());
    Ok((config_from_value(&Value::Object(fields))?, budget))
}

/// The learner and preset of the learner menu's entry `value`.
fn menu_entry(value: &Value) -> Result<(Algo, &'static str)> {
    let found = value.as_str().and_then(|v| LEARNERS.iter().find(|l| l.0 == v));
    found.map(|l| (l.2, l.3)).ok_or_else(|| {
        let known: Vec<&str> = LEARNERS.iter().map(|l| l.0).collect();
        Error::config("learner", format!("must be one of {}, got {value}", known.join(", ")))
    })
}

impl PageLab for CrawlerPage {
    fn task(&self) -> &'static str {
        crate::env::crawler::TASK
    }

    fn clock(&self) -> PageClock {
        PageClock {
            step_seconds: Some(self.lab.config().crawler.action_seconds),
            learner_steps: 1.0,
            chunk: CHUNK,
        }
    }

    fn info(&self) -> Result<String> {
        let config = self.lab.config();
        let modules = config.crawler.modules;
        Ok(json(&Info {
            config,
            defaults: CrawlerPage::default_config(),
            layout: deep_layout(),
            budget: self.budget,
            modules,
            joints: modules.saturating_sub(1),
            step_seconds: config.crawler.action_seconds,
            max_steps: config.max_steps.unwrap_or(crate::env::crawler::EPISODE_STEPS),
            learners: learner_choices()?,
            learner: learner_choice(config),
            learner_name: config.learner().label(),
        }))
    }

    fn advance(&mut self, steps: usize, pace: Pace) -> Result<usize> {
        let (room, mode) = self.room(steps, pace);
        if room == 0 {
            return Ok(0);
        }
        Ok(self.lab.advance(room, mode)?.steps)
    }

    fn advance_to_save(&mut self, steps: usize, pace: Pace) -> Result<usize> {
        let (room, mode) = self.room(steps, pace);
        if room == 0 || mode != Mode::Train {
            return self.advance(steps, pace);
        }
        // Trains the same steps, but stops after an episode that ends among them.
        Ok(self.lab.advance_to_episode_end(room)?.steps)
    }

    fn frame(&mut self) -> Frame {
        let history = self.episodes_since(self.sent);
        self.sent += history.len();
        let mut events = fresh(history.iter().map(Episode::event).collect(), self.restored_through);
        let total_steps = self.lab.total_steps();
        if !self.budget_reported && self.spent() {
            self.budget_reported = true;
            let detail = serde_json::json!({"steps": total_steps});
            events.push(Event { kind: "budgetdone", detail });
        }
        let [episode_steps, episode_return, watching] = deep_episode(&self.lab);
        // The lab runs the crawler task, whose pose, action and distance always exist.
        Frame::default()
            .with("pose", FrameValue::F32(self.lab.crawler_pose().unwrap_or_default()))
            .with("action", FrameValue::F32(self.lab.crawler_action().unwrap_or_default()))
            .with_json("distance", &self.lab.crawler_distance().unwrap_or(0.0))
            .with_json("episodeSteps", &episode_steps)
            .with_json("episodeReturn", &episode_return)
            .with_json("watching", &(watching == 1.0))
            .with_json("totalSteps", &total_steps)
            .with_json("budget", &self.budget)
            .with_json("mode", &if self.greedy { "greedy" } else { "train" })
            .with_json("history", &history)
            .with_json("learner", &self.lab.learner_stats())
            // Every frame: three one-row forward passes, a few µs beside the 50 physics steps
            // and the gradient step of each action the frame follows.
            .with("explain", FrameValue::Json(self.explain_json()))
            .with_json("events", &events)
    }

    fn commands(&self) -> &'static [CommandSpec] {
        COMMANDS
    }

    fn command(&mut self, name: &str, args: &Args) -> Result<String> {
        Ok(match name {
            "trace" => json(&self.lab.crawler_trace(args.count("steps")?)?),
            "setBudget" => {
                self.budget = args.count("budget")? as u64;
                self.budget_reported &= self.spent();
                json(&self.budget)
            }
            "exportJson" => json(&self.lab.export_json()),
            "exportC" => {
                let choice = match args.object("choice")? {
                    Value::Null => CChoice::default(),
                    given => config_from_value(given).map_err(|e| e.within("choice"))?,
                };
                json(&self.lab.export_c(choice)?)
            }
            "importJson" => {
                self.lab.import_json(args.text("json")?)?;
                json(&())
            }
            "exportOnnx" => return Err(bytes_command(name)),
            _ => return Err(unknown_command("crawler", name, COMMANDS)),
        })
    }

    fn command_value(&mut self, name: &str, args: &Args) -> Result<FrameValue> {
        match name {
            // An ONNX model is bytes, not JSON.
            "exportOnnx" => Ok(FrameValue::U8(self.lab.export_onnx()?)),
            _ => Ok(FrameValue::Json(self.command(name, args)?)),
        }
    }

    fn can_snapshot(&self) -> bool {
        // Between training episodes, where a snapshot is exact.
        !self.greedy && self.lab.at_episode_boundary()
    }

    fn snapshot(&self) -> Result<Vec<u8>> {
        self.lab.snapshot()
    }

    fn saved_state(&self) -> String {
        json(&Saved { budget: self.budget, total_steps: self.lab.total_steps() })
    }

    fn history_files(&self) -> Vec<HistoryFile> {
        vec![HistoryFile {
            file: "crawler-episodes.csv".into(),
            records: json(&self.episodes_since(0)),
        }]
    }
}
