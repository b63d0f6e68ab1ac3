//! The Snake lab the page's worker drives: a tabular Q-learner training on its own arena, with
//! its learning curves; a race of several boards playing the same seed at once, one per agent;
//! the leaderboard, played in slices; the tabular agent's Q-values for the state on its race
//! board; export and import of its table.
//!
//! The race: every board is reset with the same seed and steps once per tick; a board whose
//! game has ended waits, and when all have ended the round is scored and the next round starts
//! on the next seed. Learners race with their current greedy policy (first best action on
//! ties, as a deployed table acts); they keep training meanwhile if the page asks.

use serde::{Deserialize, Serialize};

use crate::agent::q_table::{EpsilonSchedule, QLearning, QLearningConfig, QTable};
use crate::agent::{Mode, Runner};
use crate::env::Env;
use crate::env::snake_arena::{Arena, End, GameResult, MapConfig};
use crate::env::snake_game::{Game, STATE_COUNT, state_bits};
use crate::error::{Error, Result};
use crate::lab::History;
use crate::lab::snake_leaderboard::{Leaderboard, LeaderboardConfig, Spread, Standing};
use crate::planner::snake::{PlannerKind, SnakePolicy};
use crate::policy::{self, Expect};

/// Learning agents.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum LearnerKind {
    /// Q-learning on the 11-bit state, 2048 × 3 table.
    TabularQ,
}

/// Any agent: a learner or a planner, named as in the configs (`"tabular-q"`, `"hamiltonian"`,
/// `"flood-fill"`, `"bfs"`, `"a-star"`, `"dfs"`, `"wall-follower"`, `"random"`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum AgentKind {
    Learner(LearnerKind),
    Planner(PlannerKind),
}

impl AgentKind {
    pub const ALL: [AgentKind; 8] = [
        AgentKind::Learner(LearnerKind::TabularQ),
        AgentKind::Planner(PlannerKind::Hamiltonian),
        AgentKind::Planner(PlannerKind::FloodFill),
        AgentKind::Planner(PlannerKind::Bfs),
        AgentKind::Planner(PlannerKind::AStar),
        AgentKind::Planner(PlannerKind::Dfs),
        AgentKind::Planner(PlannerKind::WallFollower),
        AgentKind::Planner(PlannerKind::Random),
    ];

    /// The agent called `name`; the error lists the known names.
    pub fn parse(name: &str) -> Result<AgentKind> {
        AgentKind::ALL.into_iter().find(|k| k.name() == name).ok_or_else(|| {
            let known: Vec<&str> = AgentKind::ALL.iter().map(|k| k.name()).collect();
            Error::config("racers", format!("unknown agent '{name}' (known: {})", known.join(", ")))
        })
    }

    pub fn name(self) -> &'static str {
        match self {
            AgentKind::Learner(LearnerKind::TabularQ) => "tabular-q",
            AgentKind::Planner(p) => p.name(),
        }
    }
}

/// A Q-table acting greedily (first best action on ties) on the 11-bit state.
#[derive(Clone, Debug)]
pub struct GreedyTable(pub QTable);

impl SnakePolicy for GreedyTable {
    fn act(&mut self, game: &Game) -> Result<usize> {
        Ok(self.0.argmax(state_bits(game)))
    }
}

/// The lab's learning defaults, tuned on 10×10 (see BENCHMARKS.md): α 0.3, γ 0.9, ε from 1
/// decaying by 0.995 per episode.
pub fn snake_learning() -> QLearningConfig {
    QLearningConfig { learning_rate: 0.3, discount: 0.9, epsilon: EpsilonSchedule { start: 1.0, decay: 0.995, min: 0.0 }, initial_value: 0.0 }
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SnakeLabConfig {
    /// The map everyone plays. Default: a 10×10 board (see [`crate::env::snake_game::SnakeConfig`]).
    pub map: MapConfig,
    /// The tabular learner. Default [`snake_learning`].
    pub learning: QLearningConfig,
    /// One race board per entry, in this order. Default tabular-q, hamiltonian, flood-fill,
    /// a-star. The Hamiltonian planner needs an even side.
    pub racers: Vec<AgentKind>,
    /// Seeds the learner and its training games; the race starts on this seed too. Default 0.
    pub seed: u64,
    /// A greedy evaluation every this many training episodes (0: none). Default 100.
    pub eval_every: usize,
    /// Games per evaluation, seeded 1_000_000.. (apart from training seeds). Default 100.
    pub eval_games: usize,
}

impl Default for SnakeLabConfig {
    fn default() -> Self {
        SnakeLabConfig {
            map: MapConfig::default(),
            learning: snake_learning(),
            racers: vec![
                AgentKind::Learner(LearnerKind::TabularQ),
                AgentKind::Planner(PlannerKind::Hamiltonian),
                AgentKind::Planner(PlannerKind::FloodFill),
                AgentKind::Planner(PlannerKind::AStar),
            ],
            seed: 0,
            eval_every: 100,
            eval_games: 100,
        }
    }
}

/// Seeds of the evaluation games: apart from training and race seeds.
pub const EVAL_SEED: u64 = 1_000_000;

impl SnakeLabConfig {
    pub fn validate(&self) -> Result<()> {
        self.map.validate()?;
        self.learning.validate()?;
        if self.racers.is_empty() || self.racers.len() > 16 {
            return Err(Error::config("racers", format!("need 1 to 16 racers, got {}", self.racers.len())));
        }
        if self.eval_every > 0 && self.eval_games == 0 {
            return Err(Error::config("eval_games", "must be at least 1 when eval_every is set"));
        }
        Ok(())
    }
}

/// One finished training episode.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct EpisodeRecord {
    /// 1-based.
    pub episode: usize,
    /// Final body length.
    pub length: usize,
    pub steps: usize,
    pub total_reward: f64,
    /// ε the episode was run with.
    pub epsilon: f64,
    pub end: End,
}

/// A greedy evaluation of the learner (the learning curve without exploration).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Evaluation {
    /// Training episodes done when it ran.
    pub episode: usize,
    /// Training steps done when it ran.
    pub steps_trained: u64,
    pub length: Spread,
    pub steps: Spread,
}

/// What one [`SnakeLab::train`] call did.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct TrainAdvance {
    pub steps: usize,
    pub episodes_finished: usize,
    pub evaluations: usize,
}

/// What one [`SnakeLab::race_step`] call did.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct RaceAdvance {
    pub ticks: usize,
    pub rounds_finished: usize,
}

/// The tabular agent's view of its race board's current state.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct QView {
    /// The 11-bit state (see [`state_bits`]).
    pub state: usize,
    /// Q(state, straight / left / right).
    pub values: [f64; 3],
    /// The action the greedy policy takes.
    pub greedy: usize,
}

enum Racer {
    Planner(Box<dyn SnakePolicy>),
    Learner(LearnerKind),
}

struct Board {
    kind: AgentKind,
    racer: Racer,
    arena: Arena,
    end: Option<End>,
    results: Vec<GameResult>,
}

pub struct SnakeLab {
    config: SnakeLabConfig,
    agent: QLearning,
    train_arena: Arena,
    runner: Runner<usize>,
    steps_trained: u64,
    history: History<EpisodeRecord>,
    evaluations: Vec<Evaluation>,
    boards: Vec<Board>,
    race_seed: u64,
    rounds: usize,
    leaderboard: Option<Leaderboard>,
}

impl SnakeLab {
    pub fn new(config: SnakeLabConfig) -> Result<SnakeLab> {
        config.validate()?;
        let agent = QLearning::new(STATE_COUNT, 3, config.learning.clone(), config.seed)?;
        let train_arena = Arena::new(&config.map, config.seed)?;
        let view = config.map.view_config();
        let mut boards = Vec::with_capacity(config.racers.len());
        for (i, &kind) in config.racers.iter().enumerate() {
            let racer = match kind {
                AgentKind::Planner(p) => Racer::Planner(p.build(&view, config.seed.wrapping_add(i as u64))?),
                AgentKind::Learner(l) => Racer::Learner(l),
            };
            boards.push(Board { kind, racer, arena: Arena::new(&config.map, config.seed)?, end: None, results: Vec::new() });
        }
        let mut lab = SnakeLab {
            race_seed: config.seed,
            config,
            agent,
            train_arena,
            runner: Runner::default(),
            steps_trained: 0,
            history: History::default(),
            evaluations: Vec::new(),
            boards,
            rounds: 0,
            leaderboard: None,
        };
        lab.race_reset(None);
        Ok(lab)
    }

    pub fn config(&self) -> &SnakeLabConfig {
        &self.config
    }

    pub fn agent(&self) -> &QLearning {
        &self.agent
    }

    pub fn table(&self) -> &QTable {
        self.agent.table()
    }

    pub fn history(&self) -> &History<EpisodeRecord> {
        &self.history
    }

    pub fn evaluations(&self) -> &[Evaluation] {
        &self.evaluations
    }

    pub fn steps_trained(&self) -> u64 {
        self.steps_trained
    }

    /// Trains the learner for up to `steps` steps (episodes run on across calls), running a
    /// greedy evaluation every `eval_every` finished episodes.
    pub fn train(&mut self, steps: usize) -> Result<TrainAdvance> {
        let mut done = TrainAdvance::default();
        for _ in 0..steps {
            let epsilon = self.agent.epsilon();
            let ended = self.runner.step(&mut self.train_arena, &mut self.agent, Mode::Train, None)?;
            self.steps_trained += 1;
            done.steps += 1;
            if let Some(stats) = ended {
                let end = self.train_arena.end(stats.truncated).unwrap_or(End::Starved);
                self.history.push(EpisodeRecord {
                    episode: self.history.total() + 1,
                    length: self.train_arena.length(),
                    steps: stats.steps,
                    total_reward: stats.total_reward,
                    epsilon,
                    end,
                });
                done.episodes_finished += 1;
                let every = self.config.eval_every;
                if every > 0 && self.history.total() % every == 0 {
                    self.evaluate()?;
                    done.evaluations += 1;
                }
            }
        }
        Ok(done)
    }

    /// Trains until `episodes` more episodes have finished.
    pub fn train_episodes(&mut self, episodes: usize) -> Result<TrainAdvance> {
        let target = self.history.total() + episodes;
        let mut done = TrainAdvance::default();
        while self.history.total() < target {
            let step = self.train(1)?;
            done.steps += step.steps;
            done.episodes_finished += step.episodes_finished;
            done.evaluations += step.evaluations;
        }
        Ok(done)
    }

    /// Plays `eval_games` greedy games of the current table on the evaluation seeds and records
    /// their spread.
    pub fn evaluate(&mut self) -> Result<&Evaluation> {
        let games = self.config.eval_games.max(1);
        let mut arena = Arena::new(&self.config.map, EVAL_SEED)?;
        let mut policy = GreedyTable(self.agent.table().clone());
        let mut results = Vec::with_capacity(games);
        for g in 0..games {
            results.push(arena.play(&mut policy, EVAL_SEED + g as u64)?);
        }
        self.evaluations.push(Evaluation {
            episode: self.history.total(),
            steps_trained: self.steps_trained,
            length: Spread::of(results.iter().map(|r| r.length as f64)),
            steps: Spread::of(results.iter().map(|r| r.steps as f64)),
        });
        Ok(&self.evaluations[self.evaluations.len() - 1])
    }

    /// Restarts the race: every board on `seed` (default: the current round's seed).
    pub fn race_reset(&mut self, seed: Option<u64>) {
        if let Some(seed) = seed {
            self.race_seed = seed;
        }
        for board in &mut self.boards {
            board.arena.reset(Some(self.race_seed));
            board.end = None;
            if let Racer::Planner(p) = &mut board.racer {
                p.reset(&board.arena.view());
            }
        }
    }

    /// Advances the race by up to `ticks` ticks (one step of every live board each).
    pub fn race_step(&mut self, ticks: usize) -> Result<RaceAdvance> {
        let mut done = RaceAdvance::default();
        for _ in 0..ticks {
            for board in &mut self.boards {
                if board.end.is_some() {
                    continue;
                }
                let action = match &mut board.racer {
                    Racer::Planner(p) => p.act(&board.arena.view())?,
                    Racer::Learner(LearnerKind::TabularQ) => self.agent.table().argmax(state_bits(&board.arena.view())),
                };
                let step = board.arena.step(&action)?;
                if step.terminated || step.truncated {
                    let end = board.arena.end(step.truncated).unwrap_or(End::Starved);
                    board.end = Some(end);
                    board.results.push(GameResult { length: board.arena.length(), steps: board.arena.steps(), end });
                }
            }
            done.ticks += 1;
            if self.boards.iter().all(|b| b.end.is_some()) {
                self.rounds += 1;
                done.rounds_finished += 1;
                self.race_reset(Some(self.race_seed.wrapping_add(1)));
            }
        }
        Ok(done)
    }

    /// The seed the running round plays.
    pub fn race_seed(&self) -> u64 {
        self.race_seed
    }

    pub fn rounds(&self) -> usize {
        self.rounds
    }

    pub fn racer_names(&self) -> Vec<&'static str> {
        self.boards.iter().map(|b| b.kind.name()).collect()
    }

    /// Every board's layout, back to back in racer order (see [`crate::env::snake_arena`]; all
    /// boards have the same size).
    pub fn boards_layout(&self) -> Vec<u16> {
        let mut out = Vec::with_capacity(self.boards.iter().map(|b| b.arena.layout_len()).sum());
        for board in &self.boards {
            board.arena.write_layout(board.end, &mut out);
        }
        out
    }

    /// The race so far, one row per racer (over finished rounds), best first.
    pub fn race_standings(&self) -> Vec<Standing> {
        let mut rows: Vec<Standing> = self.boards.iter().map(|b| Standing::of(b.kind.name(), "", &b.results)).collect();
        Standing::sort(&mut rows);
        rows
    }

    /// The tabular agent's Q-values for the state on its (first) race board.
    pub fn q_view(&self) -> Option<QView> {
        let board = self.boards.iter().find(|b| matches!(b.racer, Racer::Learner(LearnerKind::TabularQ)))?;
        let state = state_bits(&board.arena.view());
        let row = self.agent.table().row(state);
        Some(QView { state, values: [row[0], row[1], row[2]], greedy: self.agent.table().argmax(state) })
    }

    /// Starts a leaderboard of every racer kind on `config` (learners enter with a copy of their
    /// current table; the note says how long they trained).
    pub fn leaderboard_start(&mut self, config: LeaderboardConfig) -> Result<()> {
        let mut board = Leaderboard::new(config)?;
        let view = board.config().map.view_config();
        for (i, &kind) in self.config.racers.iter().enumerate() {
            let (policy, note): (Box<dyn SnakePolicy>, String) = match kind {
                AgentKind::Planner(p) => (p.build(&view, self.config.seed.wrapping_add(i as u64))?, String::new()),
                AgentKind::Learner(LearnerKind::TabularQ) => (
                    Box::new(GreedyTable(self.agent.table().clone())),
                    format!("{} training episodes, {} steps", self.history.total(), self.steps_trained),
                ),
            };
            board.add(kind.name(), note, policy);
        }
        self.leaderboard = Some(board);
        Ok(())
    }

    /// Plays up to `games` more leaderboard games per entrant; returns whether it is complete.
    pub fn leaderboard_play(&mut self, games: usize) -> Result<bool> {
        let board = self.leaderboard.as_mut().ok_or_else(|| Error::config("leaderboard", "call leaderboard_start first"))?;
        board.play(games)?;
        Ok(board.done())
    }

    pub fn leaderboard(&self) -> Option<&Leaderboard> {
        self.leaderboard.as_ref()
    }

    fn shape(&self) -> [usize; 2] {
        [STATE_COUNT, 3]
    }

    /// The table as versioned JSON (task `snake/state-bits`: the same table drives both maps).
    pub fn export_json(&self) -> String {
        policy::to_json(TASK, "q-table", &self.shape(), self.agent.table())
    }

    /// Loads a table saved by [`SnakeLab::export_json`]; another task or shape is refused and the
    /// current table kept.
    pub fn import_json(&mut self, json: &str) -> Result<()> {
        let shape = self.shape();
        let table: QTable = policy::from_json(json, &Expect { task: TASK, kind: "q-table", shape: &shape })?;
        self.agent.set_table(table)
    }
}

/// The task name saved tables carry.
pub const TASK: &str = "snake/state-bits";
