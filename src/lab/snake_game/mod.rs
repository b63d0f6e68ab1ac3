//! The Snake lab the page's worker drives: the learners (tabular Q-learning always, DQN when it
//! races) training on their own maps, with their learning curves; a race of several boards
//! playing the same seed at once, one per agent; the leaderboard, played in slices; a learner's
//! Q-values for the state on its race board; export and import of its table or network.
//!
//! The race: every board is reset with the same seed and steps once per tick; a board whose
//! game has ended waits, and when all have ended the round is scored and the next round starts
//! on the next seed. Learners race with their current greedy policy (first best action on
//! ties, as a deployed table acts); they keep training meanwhile if the page asks. A person may
//! join the race on a board of their own (`you`, [`player`]); the race then waits for their
//! moves.

use serde::{Deserialize, Serialize};

use crate::agent::dqn::DqnConfig;
use crate::agent::q_table::{QLearningConfig, QTable};
use crate::env::snake::state_bits;
use crate::env::snake::{End, Features, GameResult, MapConfig, MapEnv};
use crate::error::{Error, Result};
use crate::lab::snake_game::leaderboard::{Leaderboard, LeaderboardConfig};
use crate::lab::snake_game::learners::{
    DqnLearner, LearnerOps, TabularLearner, snake_dqn, snake_learning,
};
use crate::planner::snake::{PlannerKind, SnakePolicy};

pub mod leaderboard;
pub mod learners;
pub mod player;
mod race;
pub mod rollout;
mod snapshot;

pub use crate::lab::snake_game::learners::{
    EVAL_SEED, EpisodeRecord, Evaluation, TABLE_TASK, TrainAdvance,
};
pub use race::{RaceAdvance, RacerResult, RoundResults};

/// Learning agents.
#[cfg_attr(feature = "ts", derive(specta::Type))]
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum LearnerKind {
    /// Q-learning on the 11-bit state, 2048 × 3 table.
    TabularQ,
    /// DQN on float features of the view (see `dqn_features`).
    Dqn,
}

impl LearnerKind {
    /// `"tabular-q"` or `"dqn"`.
    pub fn parse(name: &str) -> Result<LearnerKind> {
        match AgentKind::parse(name) {
            Ok(AgentKind::Learner(l)) => Ok(l),
            _ => Err(Error::config(
                "learner",
                format!("unknown learner '{name}' (known: tabular-q, dqn)"),
            )),
        }
    }

    /// What the page calls it: in its list of agents (`label`) and over its charts (`title`).
    pub fn label(self) -> (&'static str, &'static str) {
        match self {
            LearnerKind::TabularQ => ("tabular Q-learning", "Tabular Q (11-bit state)"),
            LearnerKind::Dqn => ("DQN", "DQN"),
        }
    }

    /// The name configs and the page use.
    pub fn name(self) -> &'static str {
        match self {
            LearnerKind::TabularQ => "tabular-q",
            LearnerKind::Dqn => "dqn",
        }
    }
}

/// Any agent: a learner or a planner, named as in the configs (`"tabular-q"`, `"dqn"`,
/// `"hamiltonian"`, `"flood-fill"`, `"bfs"`, `"a-star"`, `"dfs"`, `"wall-follower"`,
/// `"random"`).
#[cfg_attr(feature = "ts", derive(specta::Type))]
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(try_from = "String", into = "String")]
pub enum AgentKind {
    /// A learner the lab trains.
    Learner(LearnerKind),
    /// A planner.
    Planner(PlannerKind),
}

impl AgentKind {
    /// Every agent, in the order the page lists them.
    pub const ALL: [AgentKind; 9] = [
        AgentKind::Learner(LearnerKind::TabularQ),
        AgentKind::Learner(LearnerKind::Dqn),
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

    /// The name configs and the page use.
    pub fn name(self) -> &'static str {
        match self {
            AgentKind::Learner(l) => l.name(),
            AgentKind::Planner(p) => p.name(),
        }
    }
}

/// The map, the racers, the learners' settings, evaluation and the seed.
///
/// Only the settings the run uses may be given: `dqn` and `dqn_features` are refused (unless
/// they are the defaults) when `"dqn"` does not race. The tabular learner always exists (it
/// trains whether or not it races), so `learning` is always used.
#[cfg_attr(feature = "ts", derive(specta::Type))]
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SnakeGameLabConfig {
    /// The map everyone plays. Default: a 10×10 board (see [`crate::env::snake::SnakeConfig`]).
    pub map: MapConfig,
    /// The tabular learner. Default [`snake_learning`].
    pub learning: QLearningConfig,
    /// The DQN learner (built only when `"dqn"` races; refused otherwise unless default).
    /// Default [`snake_dqn`].
    pub dqn: DqnConfig,
    /// What DQN observes. Default the 11 state features.
    pub dqn_features: Features,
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

impl Default for SnakeGameLabConfig {
    fn default() -> Self {
        SnakeGameLabConfig {
            map: MapConfig::default(),
            learning: snake_learning(),
            dqn: snake_dqn(),
            dqn_features: Features::default(),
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

impl SnakeGameLabConfig {
    /// Checks the map, the racers (known, distinct, and fit for the map) and the learners'
    /// settings.
    pub fn validate(&self) -> Result<()> {
        self.map.validate().map_err(|e| e.within("map"))?;
        self.learning.validate().map_err(|e| e.within("learning"))?;
        if !self.racers.contains(&AgentKind::Learner(LearnerKind::Dqn)) {
            if self.dqn != snake_dqn() {
                return Err(Error::config("dqn", "`dqn` is given but \"dqn\" does not race"));
            }
            if self.dqn_features != Features::default() {
                return Err(Error::config(
                    "dqn_features",
                    "`dqn_features` is given but \"dqn\" does not race",
                ));
            }
        }
        self.dqn.validate().map_err(|e| e.within("dqn"))?;
        if self.racers.is_empty() || self.racers.len() > 16 {
            return Err(Error::config(
                "racers",
                format!("need 1 to 16 racers, got {}", self.racers.len()),
            ));
        }
        if self.eval_every > 0 && !(1..=10_000).contains(&self.eval_games) {
            return Err(Error::config(
                "eval_games",
                format!("must be in 1..=10000 when eval_every is set, got {}", self.eval_games),
            ));
        }
        Ok(())
    }
}

impl TryFrom<String> for AgentKind {
    type Error = Error;
    fn try_from(name: String) -> Result<AgentKind> {
        AgentKind::parse(&name)
    }
}

impl From<AgentKind> for String {
    fn from(kind: AgentKind) -> String {
        kind.name().to_string()
    }
}

/// A learner's view of its race board's current state.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct QView {
    /// The 11-bit state (see [`state_bits`]), whatever the learner observes.
    pub state: usize,
    /// Q(state, straight / left / right).
    pub values: [f64; 3],
    /// The action the greedy policy takes.
    pub greedy: usize,
}

enum Racer {
    Planner(Box<dyn SnakePolicy>),
    Learner(LearnerKind),
    /// A person ([`player`]): their next move, once given; the race waits for it.
    Person(Option<usize>),
}

struct Board {
    /// The racer's name: the agent's, or [`player::PLAYER`].
    name: &'static str,
    racer: Racer,
    map_env: MapEnv,
    end: Option<End>,
    results: Vec<GameResult>,
}

/// The Snake game's session: its learners, the race of every agent on the same seed, and the
/// leaderboard.
pub struct SnakeGameLab {
    config: SnakeGameLabConfig,
    tabular: TabularLearner,
    dqn: Option<DqnLearner>,
    boards: Vec<Board>,
    race_seed: u64,
    rounds: usize,
    /// The newest finished round's results, best first.
    last_round: Option<RoundResults>,
    leaderboard: Option<Leaderboard>,
}

impl SnakeGameLab {
    /// Builds the learners and the race boards; errors on a config that does not fit.
    pub fn new(config: SnakeGameLabConfig) -> Result<SnakeGameLab> {
        config.validate()?;
        let (map, seed) = (&config.map, config.seed);
        let tabular = TabularLearner::tabular(
            map,
            config.learning.clone(),
            seed,
            config.eval_every,
            config.eval_games,
        )?;
        let dqn = match config.racers.contains(&AgentKind::Learner(LearnerKind::Dqn)) {
            true => Some(DqnLearner::dqn(
                map,
                config.dqn.clone(),
                config.dqn_features,
                seed,
                config.eval_every,
                config.eval_games,
            )?),
            false => None,
        };
        let view = map.view_config();
        let mut boards = Vec::with_capacity(config.racers.len());
        for (i, &kind) in config.racers.iter().enumerate() {
            let racer = match kind {
                // A planner this map cannot have (the Hamiltonian one on an odd board) is
                // refused as the racer entry that asked for it.
                AgentKind::Planner(p) => {
                    let mut planner =
                        p.build(&view, seed.wrapping_add(i as u64)).map_err(|e| match e {
                            Error::InvalidConfig { reason, .. } => {
                                Error::InvalidConfig { field: format!("racers[{i}]"), reason }
                            }
                            other => other,
                        })?;
                    // A race board's planner notes what each decision searched, for the page to
                    // draw (the leaderboard's and evaluations' planners do not).
                    planner.set_tracing(true);
                    Racer::Planner(planner)
                }
                AgentKind::Learner(l) => Racer::Learner(l),
            };
            boards.push(Board {
                name: kind.name(),
                racer,
                map_env: MapEnv::new(map, seed)?,
                end: None,
                results: Vec::new(),
            });
        }
        let mut lab = SnakeGameLab {
            race_seed: seed,
            tabular,
            dqn,
            boards,
            rounds: 0,
            last_round: None,
            leaderboard: None,
            config,
        };
        lab.race_reset(None);
        Ok(lab)
    }

    /// The settings it was built with.
    pub fn config(&self) -> &SnakeGameLabConfig {
        &self.config
    }

    /// The tabular learner's table.
    pub fn table(&self) -> &QTable {
        self.tabular.agent.table()
    }

    /// The learner of that kind; DQN exists only when it races.
    pub fn learner(&self, kind: LearnerKind) -> Result<&dyn LearnerOps> {
        match kind {
            LearnerKind::TabularQ => Ok(&self.tabular),
            LearnerKind::Dqn => self.dqn.as_ref().map(|d| d as &dyn LearnerOps).ok_or_else(no_dqn),
        }
    }

    /// The learner `kind`, if it races; an error otherwise.
    pub fn learner_mut(&mut self, kind: LearnerKind) -> Result<&mut dyn LearnerOps> {
        match kind {
            LearnerKind::TabularQ => Ok(&mut self.tabular),
            LearnerKind::Dqn => {
                self.dqn.as_mut().map(|d| d as &mut dyn LearnerOps).ok_or_else(no_dqn)
            }
        }
    }

    /// What the tabular learner's newest update did, with its numbers (`None` before its first).
    pub fn tabular_last_update(&self) -> Option<crate::agent::q_update::QUpdate> {
        self.tabular.agent.last_update()
    }

    /// What DQN's newest gradient step did, with its numbers (`None` before its first, or when
    /// DQN does not race).
    pub fn dqn_last_update(&mut self) -> Option<crate::agent::dqn_update::DqnUpdate> {
        self.dqn.as_mut().and_then(|d| d.last_update())
    }

    /// The learner's Q-values for the state on its (first) race board; `None` when it does not
    /// race.
    pub fn q_view(&mut self, kind: LearnerKind) -> Result<Option<QView>> {
        let races = |b: &&Board| matches!(b.racer, Racer::Learner(l) if l == kind);
        let Some(board) = self.boards.iter().find(races) else {
            return Ok(None);
        };
        let view = board.map_env.view().into_owned();
        let values = self.learner_mut(kind)?.q_values(&view)?;
        Ok(Some(QView { state: state_bits(&view), values, greedy: argmax3(values) }))
    }

    /// Starts a leaderboard of every racer kind on `config` (learners enter with a frozen copy
    /// of their current policy; the note says how long they trained).
    pub fn leaderboard_start(&mut self, config: LeaderboardConfig) -> Result<()> {
        let mut board = Leaderboard::new(config)?;
        let view = board.config().map.view_config();
        for (i, &kind) in self.config.racers.iter().enumerate() {
            let (policy, note): (Box<dyn SnakePolicy>, String) = match kind {
                AgentKind::Planner(p) => {
                    (p.build(&view, self.config.seed.wrapping_add(i as u64))?, String::new())
                }
                AgentKind::Learner(l) => {
                    let learner = self.learner(l)?;
                    (learner.greedy_policy(), learner.training_note())
                }
            };
            board.add(kind.name(), note, policy);
        }
        self.leaderboard = Some(board);
        Ok(())
    }

    /// Plays up to `games` more leaderboard games per entrant; returns whether it is complete.
    pub fn leaderboard_play(&mut self, games: usize) -> Result<bool> {
        let board = self
            .leaderboard
            .as_mut()
            .ok_or_else(|| Error::config("leaderboard", "call leaderboard_start first"))?;
        board.play(games)?;
        Ok(board.done())
    }

    /// Enters a game played by hand on the running leaderboard (see [`Leaderboard::add_played`]).
    pub fn leaderboard_add_played(&mut self, name: &str, moves: &[usize]) -> Result<GameResult> {
        let board = self
            .leaderboard
            .as_mut()
            .ok_or_else(|| Error::config("leaderboard", "call leaderboard_start first"))?;
        board.add_played(name, moves)
    }

    /// The leaderboard, once one has been started.
    pub fn leaderboard(&self) -> Option<&Leaderboard> {
        self.leaderboard.as_ref()
    }
}

fn no_dqn() -> Error {
    Error::config("racers", "this lab has no DQN learner: add \"dqn\" to racers")
}

/// The first best of three values (as a deployed table or `torch.argmax` picks).
fn argmax3(v: [f64; 3]) -> usize {
    (1..3).fold(0, |best, a| if v[a] > v[best] { a } else { best })
}
