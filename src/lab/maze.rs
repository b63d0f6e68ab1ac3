//! The maze robot's lab: train step by step, watch the greedy policy, edit the maze, export and
//! import the table.

use serde::{Deserialize, Serialize};

use crate::agent::q_table::{QLearning, QLearningConfig, QTable};
use crate::agent::{EpisodeStats, Mode, Runner};
use crate::env::TimeLimit;
use crate::env::maze::{Encoding, Maze, MazeConfig, MazeEnv, MazeSpec, Moves};
use crate::error::{Cell, Error, Result};
use crate::planner::maze as search;
use crate::policy::{self, Expect};

/// Which maze to load.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum MazeChoice {
    /// The paper's maze with (13,11) opened. The default.
    #[default]
    PaperRepaired,
    /// The paper's maze as printed; refused, since its goal is unreachable.
    PaperPrinted,
    /// A seeded random maze (see [`Maze::generate`]).
    Generated { rows: usize, cols: usize, loops: f64, seed: u64 },
    /// A maze given cell by cell.
    Custom(MazeSpec),
}

impl MazeChoice {
    pub fn build(&self) -> Result<Maze> {
        match self {
            MazeChoice::PaperRepaired => Ok(Maze::paper_repaired()),
            MazeChoice::PaperPrinted => Ok(Maze::paper_printed()),
            MazeChoice::Generated { rows, cols, loops, seed } => Maze::generate(*rows, *cols, *loops, *seed),
            MazeChoice::Custom(spec) => Maze::new(spec),
        }
    }
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MazeLabConfig {
    /// Default [`MazeChoice::PaperRepaired`].
    pub maze: MazeChoice,
    /// Encoding, moves and rewards. Default: the paper's sensors and moves.
    pub env: MazeConfig,
    /// Default: the paper's α 0.05, γ 0.9, ε 0.1 decaying by 0.9 per episode.
    pub learning: QLearningConfig,
    /// Steps before an episode is truncated. Default 1000.
    pub max_steps: usize,
    /// Seeds the learner's generator (exploration and tie-breaking). Default 0.
    pub seed: u64,
}

impl Default for MazeLabConfig {
    fn default() -> Self {
        MazeLabConfig { maze: MazeChoice::default(), env: MazeConfig::default(), learning: QLearningConfig::default(), max_steps: 1000, seed: 0 }
    }
}

impl MazeLabConfig {
    pub fn from_json(json: &str) -> Result<Self> {
        serde_json::from_str(json).map_err(|e| Error::config("config", e.to_string()))
    }
}

/// One finished training episode, as the plots show it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct EpisodeRecord {
    /// 1-based.
    pub episode: usize,
    /// Path length: steps taken.
    pub steps: usize,
    /// Cumulative reward.
    pub total_reward: f64,
    pub reached_goal: bool,
    /// ε the episode was run with.
    pub epsilon: f64,
}

/// What one `advance` call did.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Advance {
    pub steps: usize,
    /// Training episodes finished during the call (their records are in the history).
    pub episodes_finished: usize,
    /// Set when a greedy (watch) episode ended during the call.
    pub greedy_episode: Option<EpisodeStats>,
}

/// The shortest routes search finds, to compare learned paths with.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Shortest {
    /// Cells moved through, start excluded (4-connected moves).
    pub cell_moves: usize,
    /// Fewest actions with this lab's moves (turns count).
    pub actions: usize,
}

#[derive(Clone, Debug)]
pub struct MazeLab {
    config: MazeLabConfig,
    env: TimeLimit<MazeEnv>,
    agent: QLearning,
    runner: Runner<usize>,
    runner_mode: Mode,
    trail: Vec<Cell>,
    history: Vec<EpisodeRecord>,
}

impl MazeLab {
    pub fn new(config: MazeLabConfig) -> Result<MazeLab> {
        let maze = config.maze.build()?;
        let env = TimeLimit::new(MazeEnv::new(maze, config.env.clone())?, config.max_steps)?;
        let agent = QLearning::new(env.inner.state_count(), config.env.moves.count(), config.learning.clone(), config.seed)?;
        Ok(MazeLab { config, env, agent, runner: Runner::default(), runner_mode: Mode::Train, trail: Vec::new(), history: Vec::new() })
    }

    pub fn config(&self) -> &MazeLabConfig {
        &self.config
    }

    pub fn env(&self) -> &MazeEnv {
        &self.env.inner
    }

    pub fn agent(&self) -> &QLearning {
        &self.agent
    }

    pub fn table(&self) -> &QTable {
        self.agent.table()
    }

    pub fn history(&self) -> &[EpisodeRecord] {
        &self.history
    }

    /// Cells visited so far in the running episode, start first.
    pub fn trail(&self) -> &[Cell] {
        &self.trail
    }

    pub fn current_episode(&self) -> &EpisodeStats {
        self.runner.current()
    }

    /// True while the running episode is a greedy (watch) one.
    pub fn watching(&self) -> bool {
        self.runner_mode == Mode::Greedy
    }

    /// Runs up to `steps` steps, training (`Mode::Train`) or watching the greedy policy
    /// (`Mode::Greedy`, which learns nothing). Switching mode abandons the running episode.
    pub fn advance(&mut self, steps: usize, mode: Mode) -> Result<Advance> {
        if mode != self.runner_mode {
            self.runner.abandon();
            self.runner_mode = mode;
        }
        let mut done = Advance::default();
        for _ in 0..steps {
            if !self.runner.in_episode() {
                self.trail.clear();
                self.trail.push(self.env.inner.maze().start());
            }
            let epsilon = self.agent.epsilon();
            let ended = self.runner.step(&mut self.env, &mut self.agent, mode, None)?;
            self.trail.push(self.env.inner.pose().cell);
            done.steps += 1;
            if let Some(stats) = ended {
                if mode == Mode::Train {
                    self.history.push(EpisodeRecord {
                        episode: self.history.len() + 1,
                        steps: stats.steps,
                        total_reward: stats.total_reward,
                        reached_goal: stats.terminated,
                        epsilon,
                    });
                    done.episodes_finished += 1;
                } else {
                    done.greedy_episode = Some(stats);
                    break;
                }
            }
        }
        Ok(done)
    }

    /// Trains until `episodes` more episodes have finished; returns their records.
    pub fn train_episodes(&mut self, episodes: usize) -> Result<&[EpisodeRecord]> {
        let first = self.history.len();
        while self.history.len() < first + episodes {
            self.advance(self.config.max_steps, Mode::Train)?;
        }
        Ok(&self.history[first..first + episodes])
    }

    /// Runs the greedy policy on a copy of the env from the start; `Some(steps)` if it reaches
    /// the goal before the time limit.
    pub fn greedy_steps_to_goal(&self) -> Result<Option<usize>> {
        let mut env = self.env.clone();
        let mut agent = self.agent.clone();
        let stats = crate::agent::run_episode(&mut env, &mut agent, Mode::Greedy, None)?;
        Ok(stats.terminated.then_some(stats.steps))
    }

    pub fn shortest(&self) -> Result<Shortest> {
        let maze = self.env.inner.maze();
        let unreachable = || maze.check_reachable().err().unwrap_or(Error::InvalidMaze("goal unreachable".into()));
        let cell_moves = search::shortest_cell_path(maze).ok_or_else(unreachable)?.len() - 1;
        let actions = search::shortest_action_count(maze, self.config.env.moves).ok_or_else(unreachable)?;
        Ok(Shortest { cell_moves, actions })
    }

    /// Toggles a wall and rebuilds the maze. An edit that would cut the goal off is undone and
    /// reported; nothing learned is lost. With the sensor encoding the table is kept (it does
    /// not depend on the layout); with the position encoding it is kept unless the shape changes.
    pub fn toggle_wall(&mut self, cell: Cell) -> Result<()> {
        let mut maze = self.env.inner.maze().clone();
        maze.toggle(cell)?;
        self.replace_maze(maze)
    }

    /// Swaps in another maze (same rules as [`MazeLab::toggle_wall`]); the history restarts only
    /// when the table had to be rebuilt.
    pub fn set_maze(&mut self, choice: MazeChoice) -> Result<()> {
        let maze = choice.build()?;
        self.replace_maze(maze)?;
        self.config.maze = choice;
        Ok(())
    }

    fn replace_maze(&mut self, maze: Maze) -> Result<()> {
        let env = TimeLimit::new(MazeEnv::new(maze.clone(), self.config.env.clone())?, self.config.max_steps)?;
        if env.inner.state_count() != self.agent.table().states {
            self.agent = QLearning::new(env.inner.state_count(), self.config.env.moves.count(), self.config.learning.clone(), self.config.seed)?;
            self.history.clear();
        }
        self.config.maze = MazeChoice::Custom(maze.to_spec());
        self.env = env;
        self.runner.abandon();
        self.trail.clear();
        Ok(())
    }

    fn shape(&self) -> [usize; 2] {
        [self.agent.table().states, self.agent.table().actions]
    }

    /// The table as versioned JSON, named for this task and shape.
    pub fn export_json(&self) -> String {
        policy::to_json(&self.env.inner.task_name(), "q-table", &self.shape(), self.agent.table())
    }

    /// Loads a table saved by [`MazeLab::export_json`]. A file for another task or shape is
    /// refused and the current table is kept.
    pub fn import_json(&mut self, json: &str) -> Result<()> {
        let task = self.env.inner.task_name();
        let shape = self.shape();
        let table: QTable = policy::from_json(json, &Expect { task: &task, kind: "q-table", shape: &shape })?;
        self.agent.set_table(table)?;
        self.runner.abandon();
        Ok(())
    }

    /// The table as an Arduino-ready C header (the paper's deployment).
    pub fn export_c(&self) -> String {
        let doc = match self.config.env.encoding {
            Encoding::Sensors => "state = (left << 2) | (right << 1) | ahead; a bit is 1 when an obstacle is within 30 cm",
            Encoding::Position => "state = (row * cols + col) * 4 + heading (0 up, 1 right, 2 down, 3 left)",
        };
        crate::export::arduino_header(self.agent.table(), &self.env.inner.task_name(), doc, self.config.env.moves.labels())
    }

    pub fn moves(&self) -> Moves {
        self.config.env.moves
    }
}
