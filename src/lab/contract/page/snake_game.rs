//! The Snake game as the page runs it: one page step is one training step of every learner (the
//! tabular learner always, DQN when it races). Frames carry the race boards and standings and,
//! per learner, the episodes and evaluations since the last frame, its ε, its Q-values on its
//! race board and its budget note; they announce each finished training episode (`episode`,
//! with the learner). The race and the leaderboard run by commands, on the view's own clock.
//!
//! A person races too, on a board of their own (`you`, first; [`crate::lab::snake_game::player`]):
//! `raceJoin`, `raceLeave`, and their moves `raceMove {action}` (the env's action) and
//! `raceMoveTo {heading}` (an arrow key's direction), each one tick of the race, which waits for
//! them meanwhile (the frame's `raceWaits`). The frame's `lastRound` is the newest finished
//! round: `{seed, results: [{name, length, steps, end}]}`, best first, `end` a board end code
//! (`info.ends`); `null` before the first.
//!
//! What the page explains: each learner's `explain` (`learners.tabular-q.explain`, a
//! [`crate::agent::q_update::QUpdate`]; `learners.dqn.explain`, a
//! [`crate::agent::dqn_update::DqnUpdate`]; `null` before the first update) and `searches`,
//! one entry per race board in racer order: `null` for a learner's board, a planner that does
//! not search, or before the round's first move; else what the planner's newest decision
//! searched ([`SearchTrace::json`]): `{search, goal, expanded, frontier, path, cycle, check:
//! {survived, reached, free, safe} | null, rule, action}`, every cell as `row * cols + col`.

use serde::Serialize;
use serde_json::Value;

use super::snake_game_shared::{
    SnakeGameNames, episode_event, snake_evaluation_row, snake_game_layout, snake_game_names,
    snake_history_row, snake_q_view_row,
};
use super::{
    ArgKind, ArgSpec, Args, CommandSpec, Event, Frame, FrameValue, HistoryFile, MAX_NAME_CHARS,
    MAX_TEXT_CHARS, Pace, PageClock, PageLab, bytes_command, fresh, json, records_json,
    unknown_command,
};
use crate::agent::dqn_update::DqnUpdate;
use crate::agent::q_update::QUpdate;
use crate::env::snake::End;
use crate::error::{Error, Result, config_from_value};
use crate::export::c_mlp::CChoice;
use crate::lab::layouts::{
    SNAKE_GAME_EVALUATION_FIELDS as EVALUATION_FIELDS, SNAKE_GAME_HISTORY_FIELDS as HISTORY_FIELDS,
};
use crate::lab::snake_game::leaderboard::{LeaderboardConfig, Standing};
use crate::lab::snake_game::player::PLAYER;
use crate::lab::snake_game::{AgentKind, LearnerKind, SnakeGameLab, SnakeGameLabConfig};
use crate::planner::snake::trace::SearchTrace;

/// Most race ticks or leaderboard games one command runs.
pub const MAX_TICKS: u32 = 1_000_000;

/// The learner argument of the commands that take one: `tabular-q` when absent.
const LEARNER: ArgSpec =
    ArgSpec { name: "learner", kind: ArgKind::OptionalText { max_chars: MAX_NAME_CHARS } };

const COMMANDS: &[CommandSpec] = &[
    CommandSpec::new(
        "raceStep",
        &[ArgSpec { name: "ticks", kind: ArgKind::Count { max: MAX_TICKS, default: Some(1) } }],
    ),
    CommandSpec::new("raceReset", &[]),
    CommandSpec::new("raceJoin", &[]),
    CommandSpec::new("raceLeave", &[]),
    CommandSpec::new(
        "raceMove",
        &[ArgSpec { name: "action", kind: ArgKind::Count { max: 2, default: None } }],
    ),
    CommandSpec::new(
        "raceMoveTo",
        &[ArgSpec { name: "heading", kind: ArgKind::Count { max: 3, default: None } }],
    ),
    CommandSpec::new("leaderboardStart", &[ArgSpec { name: "config", kind: ArgKind::Object }]),
    CommandSpec::new(
        "leaderboardPlay",
        &[ArgSpec { name: "games", kind: ArgKind::Count { max: MAX_TICKS, default: Some(1) } }],
    )
    .in_slices(),
    // A game played by hand, its moves as digits (0 straight, 1 left, 2 right).
    CommandSpec::new(
        "leaderboardPlayer",
        &[ArgSpec { name: "moves", kind: ArgKind::Text { max_chars: MAX_TICKS } }],
    ),
    CommandSpec::new("exportJson", &[LEARNER]),
    CommandSpec::new("exportC", &[LEARNER, ArgSpec { name: "choice", kind: ArgKind::Object }]),
    CommandSpec::new("exportOnnx", &[LEARNER]),
    CommandSpec::new(
        "importJson",
        &[LEARNER, ArgSpec { name: "json", kind: ArgKind::Text { max_chars: MAX_TEXT_CHARS } }],
    )
    .that_saves(),
];

/// Training steps the page's worker runs between its looks at the time slice: DQN takes a
/// gradient step per environment step, so smaller chunks keep it within the budget.
fn chunk(learners: &[LearnerKind]) -> usize {
    if learners.contains(&LearnerKind::Dqn) { 16 } else { 512 }
}

/// What the Snake game's `info` holds.
#[derive(Serialize)]
#[serde(rename_all = "camelCase")]
struct Info<'a> {
    config: &'a SnakeGameLabConfig,
    defaults: SnakeGameLabConfig,
    layout: Value,
    racers: Vec<&'static str>,
    /// The name of a person's race board among `racers` (`you`).
    player: &'static str,
    learners: Vec<&'static str>,
    #[serde(flatten)]
    names: SnakeGameNames,
}

/// What the page has been sent of one learner.
#[derive(Clone, Copy, Default)]
struct Sent {
    /// Training episodes sent in frames.
    episodes: usize,
    /// Evaluations sent in frames.
    evaluations: usize,
    /// The newest episode a restored lab had saved: not announced again.
    restored_through: Option<usize>,
}

/// The Snake game's lab with what the page has been sent of each learner.
pub struct SnakeGamePage {
    lab: SnakeGameLab,
    /// The tabular learner always (it owns the exported table); DQN only when it races.
    learners: Vec<LearnerKind>,
    sent: Vec<Sent>,
}

impl SnakeGamePage {
    /// A new Snake game lab.
    pub fn new(config: SnakeGameLabConfig) -> Result<SnakeGamePage> {
        Ok(SnakeGamePage::wrap(SnakeGameLab::new(config)?, false))
    }

    /// The Snake game lab a snapshot was taken of (its race round starts over).
    pub fn restore(bytes: &[u8]) -> Result<SnakeGamePage> {
        Ok(SnakeGamePage::wrap(SnakeGameLab::restore(bytes)?, true))
    }

    fn wrap(lab: SnakeGameLab, restored: bool) -> SnakeGamePage {
        let racers = &lab.config().racers;
        let learners: Vec<LearnerKind> = [LearnerKind::TabularQ, LearnerKind::Dqn]
            .into_iter()
            .filter(|&l| l == LearnerKind::TabularQ || racers.contains(&AgentKind::Learner(l)))
            .collect();
        let sent = learners
            .iter()
            .map(|&l| Sent {
                restored_through: restored.then(|| total_episodes(&lab, l)),
                ..Sent::default()
            })
            .collect();
        SnakeGamePage { lab, learners, sent }
    }

    /// The lab itself.
    pub fn lab(&self) -> &SnakeGameLab {
        &self.lab
    }

    /// The learner the command's `learner` argument names (`tabular-q` when absent).
    fn learner(&self, args: &Args) -> Result<LearnerKind> {
        match args.optional_text("learner")? {
            None => Ok(LearnerKind::TabularQ),
            Some(name) => LearnerKind::parse(name),
        }
    }

    /// The leaderboard's games and standings, its markdown table once `done`.
    fn leaderboard_view(&self, done: bool) -> String {
        #[derive(Serialize)]
        struct View {
            done: bool,
            games_played: usize,
            standings: Vec<Standing>,
            markdown: String,
        }
        let board = self.lab.leaderboard();
        json(&View {
            done,
            games_played: board.map_or(0, |b| b.games_played()),
            standings: board.map(|b| b.standings()).unwrap_or_default(),
            markdown: if done {
                board.map(|b| b.markdown()).unwrap_or_default()
            } else {
                String::new()
            },
        })
    }

    /// `searches`: per race board, what its planner searched for its newest move
    /// ([`SearchTrace::json`], cells as `row * cols + col`), or `null`.
    fn searches_json(&self) -> String {
        let cols = self.lab.config().map.view_config().cols;
        let traces: Vec<String> =
            self.lab.race_traces().into_iter().map(|t| SearchTrace::json(t, cols)).collect();
        format!("[{}]", traces.join(","))
    }

    /// `lastRound`: the newest finished round, each racer's end as its board end code.
    fn last_round_json(&self) -> String {
        let Some(round) = self.lab.last_round() else { return "null".into() };
        let results: Vec<Value> = round
            .results
            .iter()
            .map(|r| {
                serde_json::json!({
                    "name": r.name, "length": r.length, "steps": r.steps,
                    "end": End::code(Some(r.end)),
                })
            })
            .collect();
        json(&serde_json::json!({ "seed": round.seed, "results": results }))
    }

    /// One learner's part of the frame, and its episode events.
    fn learner_frame(&mut self, i: usize) -> Result<(Frame, Vec<Event>)> {
        let (kind, sent) = (self.learners[i], self.sent[i]);
        let q = self.lab.q_view(kind)?;
        let explain = match kind {
            LearnerKind::TabularQ => QUpdate::json(self.lab.tabular_last_update().as_ref()),
            // DQN's newest gradient step, on its minibatch's first transition.
            LearnerKind::Dqn => DqnUpdate::json(self.lab.dqn_last_update().as_ref()),
        };
        let learner = self.lab.learner(kind)?;
        let (history, evaluations) = (learner.history(), learner.evaluations());
        let rows: Vec<f64> = history.since(sent.episodes).flat_map(snake_history_row).collect();
        let events: Vec<(usize, Event)> =
            history.since(sent.episodes).map(|r| (r.episode, episode_event(kind, r))).collect();
        let evals: Vec<f64> = evaluations[sent.evaluations.min(evaluations.len())..]
            .iter()
            .flat_map(snake_evaluation_row)
            .collect();
        let frame = Frame::default()
            .with("history", FrameValue::F64(rows))
            .with("evals", FrameValue::F64(evals))
            .with_json("episodes", &history.total())
            .with_json("epsilon", &learner.epsilon())
            .with(
                "q",
                FrameValue::F64(
                    q.map_or_else(Vec::new, |q| snake_q_view_row(q.state, q.values, q.greedy)),
                ),
            )
            // How long it has trained and on what, as the leaderboard's note says it.
            .with_json("note", &learner.training_note())
            // The learner's newest update with its numbers, for the page's explanation.
            .with("explain", FrameValue::Json(explain));
        self.sent[i] = Sent {
            episodes: history.total(),
            evaluations: evaluations.len(),
            restored_through: sent.restored_through,
        };
        Ok((frame, fresh(events, sent.restored_through)))
    }
}

/// A learner's training episodes so far.
fn total_episodes(lab: &SnakeGameLab, kind: LearnerKind) -> usize {
    lab.learner(kind).map_or(0, |l| l.history().total())
}

impl PageLab for SnakeGamePage {
    fn task(&self) -> &'static str {
        "snake-game"
    }

    fn clock(&self) -> PageClock {
        PageClock { step_seconds: None, learner_steps: 1.0, chunk: chunk(&self.learners) }
    }

    fn info(&self) -> Result<String> {
        Ok(json(&Info {
            config: self.lab.config(),
            defaults: SnakeGameLabConfig::default(),
            layout: snake_game_layout(),
            racers: self.lab.racer_names(),
            player: PLAYER,
            learners: self.learners.iter().map(|l| l.name()).collect(),
            names: snake_game_names(),
        }))
    }

    fn advance(&mut self, steps: usize, _pace: Pace) -> Result<usize> {
        // The Snake game has no greedy watch: its learners race greedily on the race boards.
        for &learner in &self.learners {
            self.lab.learner_mut(learner)?.train(steps)?;
        }
        Ok(steps)
    }

    fn advance_to_save(&mut self, steps: usize, _pace: Pace) -> Result<usize> {
        // Each learner trains on to the end of its running episode (at most the same steps); its
        // run depends only on its own steps, so this changes no result.
        let mut done = 0;
        for &learner in &self.learners {
            done = done.max(self.lab.train_to_episode_end(learner, steps)?.steps);
        }
        Ok(done)
    }

    fn frame(&mut self) -> Frame {
        let mut learners = Frame::default();
        let mut events = Vec::new();
        for i in 0..self.learners.len() {
            // A learner the lab was built with always exists: its frame cannot fail.
            if let Ok((frame, news)) = self.learner_frame(i) {
                learners = learners.with(self.learners[i].name(), FrameValue::Record(frame));
                events.extend(news);
            }
        }
        Frame::default()
            .with("boards", FrameValue::U16(self.lab.boards_layout()))
            .with_json("raceSeed", &self.lab.race_seed())
            .with_json("standings", &self.lab.race_standings())
            .with_json("raceWaits", &self.lab.race_waits())
            .with("lastRound", FrameValue::Json(self.last_round_json()))
            .with("searches", FrameValue::Json(self.searches_json()))
            .with("learners", FrameValue::Record(learners))
            .with_json("events", &events)
    }

    fn commands(&self) -> &'static [CommandSpec] {
        COMMANDS
    }

    fn command(&mut self, name: &str, args: &Args) -> Result<String> {
        Ok(match name {
            "raceStep" => json(&self.lab.race_step(args.count("ticks")?)?),
            "raceReset" => {
                self.lab.race_reset(None);
                json(&())
            }
            "raceJoin" => {
                self.lab.race_join()?;
                json(&())
            }
            "raceLeave" => json(&self.lab.race_leave()),
            "raceMove" => json(&self.lab.race_move(args.count("action")?)?),
            "raceMoveTo" => json(&self.lab.race_move_to(args.count("heading")?)?),
            "leaderboardStart" => {
                let config: LeaderboardConfig = match args.object("config")? {
                    Value::Null => LeaderboardConfig::default(),
                    given => config_from_value(given).map_err(|e| e.within("config"))?,
                };
                self.lab.leaderboard_start(config)?;
                self.leaderboard_view(false)
            }
            "leaderboardPlay" => {
                let done = self.lab.leaderboard_play(args.count("games")?)?;
                self.leaderboard_view(done)
            }
            "leaderboardPlayer" => {
                let digit = |c: char| c.to_digit(3).map(|d| d as usize);
                let moves: Option<Vec<usize>> = args.text("moves")?.chars().map(digit).collect();
                let moves = moves.ok_or_else(|| Error::config("moves", "must be digits 0-2"))?;
                self.lab.leaderboard_add_played("you", &moves)?;
                let done = self.lab.leaderboard().is_some_and(|b| b.done());
                self.leaderboard_view(done)
            }
            "exportJson" => json(&self.lab.learner(self.learner(args)?)?.export_json()),
            "exportC" => {
                let choice = match args.object("choice")? {
                    Value::Null => CChoice::default(),
                    given => config_from_value(given).map_err(|e| e.within("choice"))?,
                };
                json(&self.lab.learner(self.learner(args)?)?.export_c(choice)?)
            }
            "importJson" => {
                let learner = self.learner(args)?;
                self.lab.learner_mut(learner)?.import_json(args.text("json")?)?;
                json(&())
            }
            "exportOnnx" => return Err(bytes_command(name)),
            _ => return Err(unknown_command("snake-game", name, COMMANDS)),
        })
    }

    fn command_value(&mut self, name: &str, args: &Args) -> Result<FrameValue> {
        match name {
            // An ONNX model is bytes, not JSON.
            "exportOnnx" => {
                Ok(FrameValue::U8(self.lab.learner(self.learner(args)?)?.export_onnx()?))
            }
            _ => Ok(FrameValue::Json(self.command(name, args)?)),
        }
    }

    fn can_snapshot(&self) -> bool {
        self.lab.at_episode_boundary()
    }

    fn snapshot(&self) -> Result<Vec<u8>> {
        self.lab.snapshot()
    }

    fn saved_state(&self) -> String {
        "{}".into()
    }

    fn history_files(&self) -> Vec<HistoryFile> {
        // Each learner's kept episodes (the newest 100,000) and its greedy evaluations.
        let mut files = Vec::new();
        for &kind in &self.learners {
            let Ok(learner) = self.lab.learner(kind) else { continue };
            let name = kind.name();
            let episodes: Vec<f64> =
                learner.history().since(0).flat_map(snake_history_row).collect();
            let evaluations: Vec<f64> =
                learner.evaluations().iter().flat_map(snake_evaluation_row).collect();
            files.push(HistoryFile {
                file: format!("snake-{name}-episodes.csv"),
                records: records_json(&HISTORY_FIELDS, &episodes),
            });
            files.push(HistoryFile {
                file: format!("snake-{name}-evaluations.csv"),
                records: records_json(&EVALUATION_FIELDS, &evaluations),
            });
        }
        files
    }
}
