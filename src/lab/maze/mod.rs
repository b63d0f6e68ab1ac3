//! The maze robot's lab: train step by step, watch the greedy policy, edit the maze, export and
//! import the table.

use serde::{Deserialize, Serialize};

use crate::agent::q_table::{ModelRun, QLearning, QLearningConfig, QLearningState, QTable};
use crate::agent::{EpisodeStats, Mode};
use crate::env::maze::{
    Deployment, EPISODE_STEPS, Encoding, Maze, MazeConfig, MazeEnv, MazeRobot, MazeRobotConfig,
    Moves, Pose, pose_at,
};
use crate::env::tabular::{ModelCursor, TabularModel};
use crate::error::{Error, Result};
use crate::export::c_header;
use crate::export::policy_file::{self, Expect};
use crate::grid::Cell;
use crate::lab::{History, HistoryState};
use crate::planner::maze as search;
use crate::snapshot;

pub use crate::env::maze::MazeChoice;

/// The maze, the task, the learning settings and the seed.
#[cfg_attr(feature = "ts", derive(specta::Type))]
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MazeLabConfig {
    /// Default [`MazeChoice::PaperRepaired`].
    pub maze: MazeChoice,
    /// Encoding, moves and rewards. Default: the paper's sensors and moves.
    pub env: MazeConfig,
    /// Default: the paper's α 0.05, γ 0.9, ε 0.1 decaying by 0.9 per episode.
    pub learning: QLearningConfig,
    /// Steps before an episode is truncated, 1 ..= [`crate::env::MAX_EPISODE_STEPS`]. Default
    /// 1000.
    pub max_steps: usize,
    /// Seeds the learner's generator (exploration and tie-breaking). Default 0.
    pub seed: u64,
}

impl Default for MazeLabConfig {
    fn default() -> Self {
        MazeLabConfig {
            maze: MazeChoice::default(),
            env: MazeConfig::default(),
            learning: QLearningConfig::default(),
            max_steps: EPISODE_STEPS,
            seed: 0,
        }
    }
}

impl MazeLabConfig {
    /// Reads a config from JSON; missing fields take their defaults.
    pub fn from_json(json: &str) -> Result<Self> {
        crate::error::config_from_json(json)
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
    /// Whether it ended at the goal.
    pub reached_goal: bool,
    /// ε the episode was run with.
    pub epsilon: f64,
}

/// What one `advance` call did.
#[cfg_attr(feature = "ts", derive(specta::Type))]
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
// Its TypeScript name (the light-snake lab has an `Advance` too); JSON never shows it.
#[serde(rename = "MazeAdvance")]
pub struct Advance {
    /// Steps taken in the call.
    pub steps: usize,
    /// Training episodes finished during the call (their records are in the history).
    pub episodes_finished: usize,
    /// Set when a greedy (watch) episode ended during the call.
    pub greedy_episode: Option<EpisodeStats>,
}

/// The `lab` a maze lab's snapshot names.
const SNAPSHOT_LAB: &str = "maze";

/// A maze lab's state at any step (the maze and its compiled model follow from the config).
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct MazeState {
    agent: QLearningState,
    history: HistoryState<EpisodeRecord>,
    mode: Mode,
    cursor: ModelCursor,
    trail: Vec<u32>,
}

/// The shortest routes search finds, to compare learned paths with.
#[cfg_attr(feature = "ts", derive(specta::Type))]
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Shortest {
    /// Cells moved through, start excluded (4-connected moves).
    pub cell_moves: usize,
    /// Fewest actions with this lab's moves (turns count).
    pub actions: usize,
}

/// The maze robot's session: a maze, the tabular Q-learner and its episode history. The lab
/// trains on the maze compiled into lookup tables ([`MazeEnv::compile`]), which gives the same
/// episodes as stepping the environment at a fraction of the cost.
///
/// ```
/// use snakelab::{MazeLab, MazeLabConfig};
///
/// let mut lab = MazeLab::new(MazeLabConfig { seed: 3, ..MazeLabConfig::default() })?;
/// let episodes = lab.train_episodes(20)?;
/// assert_eq!((episodes.len(), lab.history().total()), (20, 20));
/// assert_eq!(lab.table().states, 8); // the paper's three sensor bits
/// let saved = lab.export_json();
/// let mut copy = MazeLab::new(MazeLabConfig::default())?;
/// copy.import_json(&saved)?;
/// assert_eq!(copy.table(), lab.table());
/// # Ok::<(), snakelab::Error>(())
/// ```
#[derive(Clone, Debug)]
pub struct MazeLab {
    config: MazeLabConfig,
    env: MazeEnv,
    model: TabularModel,
    agent: QLearning,
    cursor: ModelCursor,
    mode: Mode,
    /// Hidden states (poses) of the running (or just finished) episode, start first.
    trail: Vec<u32>,
    history: History<EpisodeRecord>,
}

impl MazeLab {
    /// Builds the maze, its compiled model and the learner; refuses an unreachable goal.
    pub fn new(config: MazeLabConfig) -> Result<MazeLab> {
        crate::env::check_max_steps(config.max_steps)?;
        config.env.validate().map_err(|e| e.within("env"))?;
        config.learning.validate().map_err(|e| e.within("learning"))?;
        let env = MazeEnv::new(config.maze.build()?, config.env.clone())?;
        let agent = QLearning::new(
            env.state_count(),
            config.env.moves.count(),
            config.learning.clone(),
            config.seed,
        )?;
        let model = env.compile();
        let cursor = model.cursor();
        Ok(MazeLab {
            config,
            env,
            trail: vec![model.start],
            model,
            agent,
            cursor,
            mode: Mode::Train,
            history: History::default(),
        })
    }

    /// The settings it was built with.
    pub fn config(&self) -> &MazeLabConfig {
        &self.config
    }

    /// The environment (maze and task).
    pub fn env(&self) -> &MazeEnv {
        &self.env
    }

    /// The learner.
    pub fn agent(&self) -> &QLearning {
        &self.agent
    }

    /// The learned table.
    pub fn table(&self) -> &QTable {
        self.agent.table()
    }

    /// Training episodes so far (the newest [`History::DEFAULT_CAPACITY`] are kept).
    pub fn history(&self) -> &History<EpisodeRecord> {
        &self.history
    }

    /// The robot's pose in the running episode.
    pub fn pose(&self) -> Pose {
        pose_at(self.env.maze(), self.cursor.state as usize)
    }

    /// Cells visited so far in the running episode (`row * cols + col`), start first.
    pub fn trail_cells(&self) -> impl Iterator<Item = usize> + '_ {
        self.trail.iter().map(|&pose| pose as usize / 4)
    }

    /// The running episode so far.
    pub fn current_episode(&self) -> EpisodeStats {
        EpisodeStats {
            steps: self.cursor.steps,
            total_reward: self.cursor.total_reward,
            terminated: false,
            truncated: false,
        }
    }

    /// True while the running episode is a greedy (watch) one.
    pub fn watching(&self) -> bool {
        self.mode == Mode::Greedy
    }

    /// Runs up to `steps` steps: training (`Mode::Train`), watching the greedy policy
    /// (`Mode::Greedy`, stops after a greedy episode ends) or running the ε-greedy behaviour
    /// without learning (`Mode::Behave`). Switching mode abandons the running episode.
    pub fn advance(&mut self, steps: usize, mode: Mode) -> Result<Advance> {
        self.run(steps, mode, mode == Mode::Greedy)
    }

    fn run(&mut self, steps: usize, mode: Mode, stop_after_episode: bool) -> Result<Advance> {
        if mode != self.mode {
            self.cursor = self.model.cursor();
            self.restart_trail();
            self.mode = mode;
        }
        let learn = mode == Mode::Train;
        let mut done = Advance::default();
        let history = &mut self.history;
        let run = ModelRun {
            steps,
            max_steps: self.config.max_steps,
            learn,
            explore: mode != Mode::Greedy,
            stop_after_episode,
        };
        done.steps = self.agent.run_model(
            &self.model,
            &mut self.cursor,
            run,
            &mut self.trail,
            |stats, epsilon| {
                if learn {
                    history.push(EpisodeRecord {
                        episode: history.total() + 1,
                        steps: stats.steps,
                        total_reward: stats.total_reward,
                        reached_goal: stats.terminated,
                        epsilon,
                    });
                    done.episodes_finished += 1;
                } else {
                    done.greedy_episode = Some(stats);
                }
            },
        )?;
        Ok(done)
    }

    fn restart_trail(&mut self) {
        self.trail.clear();
        self.trail.push(self.model.start);
    }

    /// Trains exactly `episodes` more episodes (stopping at the last one's end); returns their
    /// records.
    pub fn train_episodes(&mut self, episodes: usize) -> Result<Vec<EpisodeRecord>> {
        let first = self.history.total();
        while self.history.total() < first + episodes {
            self.run(self.config.max_steps, Mode::Train, true)?;
        }
        Ok(self.history.since(first).cloned().collect())
    }

    /// Runs the greedy policy from the start on a copy of the learner; `Some(steps)` if it
    /// reaches the goal before the time limit.
    pub fn greedy_steps_to_goal(&self) -> Result<Option<usize>> {
        let mut agent = self.agent.clone();
        let mut cursor = self.model.cursor();
        let mut result = None;
        let mut trail = Vec::new();
        let run = ModelRun {
            steps: self.config.max_steps,
            max_steps: self.config.max_steps,
            learn: false,
            explore: false,
            stop_after_episode: true,
        };
        agent.run_model(&self.model, &mut cursor, run, &mut trail, |stats, _| {
            result = stats.terminated.then_some(stats.steps);
        })?;
        Ok(result)
    }

    /// Shortest routes on this maze, for comparison with the learned one.
    pub fn shortest(&self) -> Result<Shortest> {
        let maze = self.env.maze();
        let unreachable = || {
            maze.check_reachable().err().unwrap_or(Error::InvalidMaze("goal unreachable".into()))
        };
        let cell_moves = search::shortest_cell_path(maze).ok_or_else(unreachable)?.len() - 1;
        let actions =
            search::shortest_action_count(maze, self.config.env.moves).ok_or_else(unreachable)?;
        Ok(Shortest { cell_moves, actions })
    }

    /// Toggles a wall and rebuilds the maze. An edit that would cut the goal off is undone and
    /// reported; nothing learned is lost. With the sensor encoding the table is kept (it does
    /// not depend on the layout); with the position encoding it is kept unless the shape changes.
    pub fn toggle_wall(&mut self, cell: Cell) -> Result<()> {
        let mut maze = self.env.maze().clone();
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
        let env = MazeEnv::new(maze.clone(), self.config.env.clone())?;
        if env.state_count() != self.agent.table().states {
            self.agent = QLearning::new(
                env.state_count(),
                self.config.env.moves.count(),
                self.config.learning.clone(),
                self.config.seed,
            )?;
            self.history.clear();
        }
        self.config.maze = MazeChoice::Custom(maze.to_spec());
        self.model = env.compile();
        self.env = env;
        self.cursor = self.model.cursor();
        self.restart_trail();
        Ok(())
    }

    /// The lab as bytes [`MazeLab::restore`] reads (see [`crate::snapshot`]): the config (the
    /// maze as edited), the table, the generator, the history and the running episode. A tabular
    /// episode is a cursor, so any step will do.
    pub fn snapshot(&self) -> Vec<u8> {
        let state = MazeState {
            agent: self.agent.state(),
            history: self.history.state(),
            mode: self.mode,
            cursor: self.cursor,
            trail: self.trail.clone(),
        };
        snapshot::encode(SNAPSHOT_LAB, &self.config, &state)
    }

    /// The lab a [`MazeLab::snapshot`] was taken of; it runs on exactly as the saved one would
    /// have. A foreign or corrupt snapshot is refused, saying why.
    pub fn restore(bytes: &[u8]) -> Result<MazeLab> {
        let (config, state): (MazeLabConfig, MazeState) = snapshot::decode(SNAPSHOT_LAB, bytes)?;
        let mut lab = MazeLab::new(config)?;
        let states = lab.model.states();
        let fits = (state.cursor.state as usize) < states
            && state.cursor.total_reward.is_finite()
            && state.cursor.steps <= lab.config.max_steps
            && state.trail.len() <= lab.config.max_steps + 1
            && state.trail.iter().all(|&s| (s as usize) < states);
        if !fits {
            return Err(Error::Snapshot(format!(
                "the running episode (at state {}, a trail of {} states) does not fit this maze's \
                 {states} states and {}-step episodes",
                state.cursor.state,
                state.trail.len(),
                lab.config.max_steps
            )));
        }
        lab.agent.restore(state.agent)?;
        lab.history.restore(state.history)?;
        (lab.mode, lab.cursor, lab.trail) = (state.mode, state.cursor, state.trail);
        Ok(lab)
    }

    fn shape(&self) -> [usize; 2] {
        [self.agent.table().states, self.agent.table().actions]
    }

    /// The table as versioned JSON, named for this task and shape.
    pub fn export_json(&self) -> String {
        policy_file::to_json(&self.env.task_name(), "q-table", &self.shape(), self.agent.table())
    }

    /// Loads a table saved by [`MazeLab::export_json`]. A file for another task or shape is
    /// refused and the current table is kept.
    pub fn import_json(&mut self, json: &str) -> Result<()> {
        let task = self.env.task_name();
        let shape = self.shape();
        let table: QTable =
            policy_file::from_json(json, &Expect { task: &task, kind: "q-table", shape: &shape })?;
        self.agent.set_table(table)?;
        self.cursor = self.model.cursor();
        self.restart_trail();
        Ok(())
    }

    /// The table as an Arduino-ready C header (the paper's deployment).
    pub fn export_c(&self) -> String {
        let doc = match self.config.env.encoding {
            Encoding::Sensors => {
                "state = (left << 2) | (right << 1) | ahead; a bit is 1 when an obstacle is within 30 cm"
            }
            Encoding::Position => {
                "state = (row * cols + col) * 4 + heading (0 up, 1 right, 2 down, 3 left)"
            }
        };
        c_header::arduino_header(
            self.agent.table(),
            &self.env.task_name(),
            doc,
            self.config.env.moves.labels(),
            "",
            0,
        )
    }

    /// Drives the physics robot (rapier2d walls, ray-cast sensors; see
    /// [`MazeRobot`]) through this maze with the table's greedy actions. Needs the
    /// paper's sensor states and turn/forward moves, as the real robot has.
    pub fn deploy_physics(&self, max_actions: usize) -> Result<Deployment> {
        self.check_robot_task("deploying on the physics robot")?;
        let mut robot = MazeRobot::new(self.env.maze(), MazeRobotConfig::default())?;
        deploy_table(&mut robot, self.agent.table(), max_actions)
    }

    /// A robot's three obstacle readings (left, right, ahead) as the paper's sensor state, and
    /// the table's greedy action for it (first best on ties, as the exported `act()`): what
    /// the page answers a robot over its serial link. Needs the paper's sensor states and
    /// turn/forward moves, as the real robot has.
    pub fn sensor_action(&self, left: bool, right: bool, ahead: bool) -> Result<(usize, usize)> {
        self.check_robot_task("a robot's reading")?;
        let state = crate::env::maze::sensor_bits(left, right, ahead);
        Ok((state, self.agent.table().argmax(state)))
    }

    /// An error unless the lab has a real robot's states and moves: the sensors and turns.
    fn check_robot_task(&self, what: &str) -> Result<()> {
        if self.config.env.encoding != Encoding::Sensors || self.config.env.moves != Moves::Relative
        {
            return Err(Error::config(
                "env",
                format!("{what} needs the paper's sensor states and turn/forward moves"),
            ));
        }
        Ok(())
    }

    /// The action set in use.
    pub fn moves(&self) -> Moves {
        self.config.env.moves
    }
}

/// Drives `robot` from its maze's start with `table`'s greedy actions (first best on ties, as
/// the exported C `act()` does). The table must be the paper's: 8 sensor states × 3 moves.
pub fn deploy_table(
    robot: &mut MazeRobot,
    table: &QTable,
    max_actions: usize,
) -> Result<Deployment> {
    if (table.states, table.actions) != (8, 3) {
        return Err(Error::ShapeMismatch {
            what: "deployed table",
            expected: "8x3 (sensor states)".into(),
            got: format!("{}x{}", table.states, table.actions),
        });
    }
    robot.deploy(|state| table.argmax(state), max_actions)
}
