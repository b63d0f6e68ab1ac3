//! The learning task on a [`Maze`]: the robot's moves, its state encodings, the rewards, and
//! [`MazeEnv`] (Gymnasium's contract), which also compiles to lookup tables for fast training.

use serde::{Deserialize, Serialize};

use super::Maze;
use crate::env::tabular::TabularModel;
use crate::env::{Env, Step};
use crate::error::{Error, Result, check_range};
use crate::grid::{Cell, Heading};
use crate::space::Space;

/// Which moves the robot has.
#[cfg_attr(feature = "ts", derive(specta::Type))]
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Moves {
    /// The paper's: 0 turn left, 1 turn right, 2 forward (3 actions).
    #[default]
    Relative,
    /// Grid-world moves 0 up, 1 right, 2 down, 3 left (4 actions); the heading follows the move.
    Absolute,
}

impl Moves {
    /// Number of actions.
    pub fn count(self) -> usize {
        match self {
            Moves::Relative => 3,
            Moves::Absolute => 4,
        }
    }

    /// Names of the actions, by number.
    pub fn labels(self) -> &'static [&'static str] {
        match self {
            Moves::Relative => &["turn left", "turn right", "forward"],
            Moves::Absolute => &["up", "right", "down", "left"],
        }
    }
}

/// How observations are encoded as a discrete state.
#[cfg_attr(feature = "ts", derive(specta::Type))]
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Encoding {
    /// The paper's 8 states: the three sensor bits only. Different places look alike (aliasing).
    #[default]
    Sensors,
    /// Cell and heading: `(row * cols + col) * 4 + heading`, one state per pose, no aliasing.
    Position,
}

impl Encoding {
    /// The name saved tables carry (`maze/<name>`).
    pub fn name(self) -> &'static str {
        match self {
            Encoding::Sensors => "sensors",
            Encoding::Position => "position",
        }
    }
}

/// Rewards (the paper does not give them).
#[cfg_attr(feature = "ts", derive(specta::Type))]
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MazeRewards {
    /// Reward for the step that reaches the goal. Default 100.
    pub goal: f64,
    /// Reward for every other step, turns included. Default -1.
    pub step: f64,
    /// Extra reward added when a forward move hits a wall. Default 0.
    pub bump: f64,
}

impl Default for MazeRewards {
    fn default() -> Self {
        MazeRewards { goal: 100.0, step: -1.0, bump: 0.0 }
    }
}

/// The task on a maze: state encoding, moves and rewards.
#[cfg_attr(feature = "ts", derive(specta::Type))]
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MazeConfig {
    /// State encoding. Default [`Encoding::Sensors`] (the paper's).
    pub encoding: Encoding,
    /// Action set. Default [`Moves::Relative`] (the paper's).
    pub moves: Moves,
    /// Default [`MazeRewards::default`].
    pub rewards: MazeRewards,
}

impl MazeConfig {
    /// Checks that the rewards are finite and within ±10⁶.
    pub fn validate(&self) -> Result<()> {
        for (field, v) in [
            ("rewards.goal", self.rewards.goal),
            ("rewards.step", self.rewards.step),
            ("rewards.bump", self.rewards.bump),
        ] {
            check_range(field, v, -1e6, 1e6)?;
        }
        Ok(())
    }
}

/// The robot's pose.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Pose {
    /// The cell it stands on.
    pub cell: Cell,
    /// The way it faces.
    pub heading: Heading,
}

/// `(row * cols + col) * 4 + heading`: the position encoding's state and the compiled model's
/// hidden state.
pub fn pose_index(maze: &Maze, pose: Pose) -> usize {
    (pose.cell.0 * maze.cols + pose.cell.1) * 4 + pose.heading.index()
}

/// The pose numbered `index` by [`pose_index`].
pub fn pose_at(maze: &Maze, index: usize) -> Pose {
    let cell = index / 4;
    Pose { cell: (cell / maze.cols, cell % maze.cols), heading: Heading::from_index(index % 4) }
}

/// Where one action takes the robot, and whether it bumped into a wall.
pub fn transition(maze: &Maze, moves: Moves, pose: Pose, action: usize) -> (Pose, bool) {
    let forward = |heading: Heading| match maze.open_neighbour(pose.cell, heading) {
        Some(cell) => (Pose { cell, heading }, false),
        None => (Pose { cell: pose.cell, heading }, true),
    };
    match (moves, action) {
        (Moves::Relative, 0) => (Pose { heading: pose.heading.turned_left(), ..pose }, false),
        (Moves::Relative, 1) => (Pose { heading: pose.heading.turned_right(), ..pose }, false),
        (Moves::Relative, _) => forward(pose.heading),
        (Moves::Absolute, a) => forward(Heading::from_index(a)),
    }
}

/// The maze robot behind Gymnasium's contract: discrete states (per [`Encoding`]) and moves.
#[derive(Clone, Debug)]
pub struct MazeEnv {
    maze: Maze,
    config: MazeConfig,
    pose: Pose,
    done: bool,
}

impl MazeEnv {
    /// Refuses a maze whose goal cannot be reached (the error names the regions and the walls
    /// that would join them).
    pub fn new(maze: Maze, config: MazeConfig) -> Result<MazeEnv> {
        config.validate()?;
        maze.check_reachable()?;
        let pose = Pose { cell: maze.start, heading: maze.start_heading };
        Ok(MazeEnv { maze, config, pose, done: true })
    }

    /// The maze.
    pub fn maze(&self) -> &Maze {
        &self.maze
    }

    /// The task settings.
    pub fn config(&self) -> &MazeConfig {
        &self.config
    }

    /// Where the robot is.
    pub fn pose(&self) -> Pose {
        self.pose
    }

    /// Number of states the encoding has (8 for the sensors).
    pub fn state_count(&self) -> usize {
        match self.config.encoding {
            Encoding::Sensors => 8,
            Encoding::Position => self.maze.rows * self.maze.cols * 4,
        }
    }

    /// The task name that saved tables carry, e.g. `maze/sensors`.
    pub fn task_name(&self) -> String {
        format!("maze/{}", self.config.encoding.name())
    }

    /// The observation (state index) the robot gets in `pose`.
    pub fn observation_at(&self, pose: Pose) -> usize {
        match self.config.encoding {
            Encoding::Sensors => self.maze.sensor_state(pose.cell, pose.heading),
            Encoding::Position => pose_index(&self.maze, pose),
        }
    }

    /// Next pose, reward and whether the goal was reached, for `action` (already range-checked).
    fn outcome(&self, pose: Pose, action: usize) -> (Pose, f64, bool) {
        let (next, bumped) = transition(&self.maze, self.config.moves, pose, action);
        let terminated = next.cell == self.maze.goal;
        let rewards = &self.config.rewards;
        let reward = if terminated {
            rewards.goal
        } else {
            rewards.step + if bumped { rewards.bump } else { 0.0 }
        };
        (next, reward, terminated)
    }

    /// The maze as lookup tables over poses (hidden state = [`pose_index`]), for fast tabular
    /// training. Stepping the model gives exactly what [`Env::step`] gives.
    pub fn compile(&self) -> TabularModel {
        let poses = self.maze.rows * self.maze.cols * 4;
        let actions = self.config.moves.count();
        let mut model = TabularModel {
            actions,
            start: pose_index(
                &self.maze,
                Pose { cell: self.maze.start, heading: self.maze.start_heading },
            ) as u32,
            obs: Vec::with_capacity(poses),
            next: Vec::with_capacity(poses * actions),
            reward: Vec::with_capacity(poses * actions),
            terminal: Vec::with_capacity(poses),
        };
        for index in 0..poses {
            let pose = pose_at(&self.maze, index);
            model.obs.push(self.observation_at(pose) as u32);
            model.terminal.push(pose.cell == self.maze.goal);
            for action in 0..actions {
                let (next, reward, _) = self.outcome(pose, action);
                model.next.push(pose_index(&self.maze, next) as u32);
                model.reward.push(reward);
            }
        }
        model
    }

    fn observe(&self) -> usize {
        self.observation_at(self.pose)
    }
}

impl Env for MazeEnv {
    type Obs = usize;
    type Action = usize;

    fn observation_space(&self) -> Space {
        Space::Discrete { n: self.state_count() }
    }

    fn action_space(&self) -> Space {
        Space::Discrete { n: self.config.moves.count() }
    }

    /// The maze is deterministic; the seed is accepted for the common contract.
    fn reset(&mut self, _seed: Option<u64>) -> usize {
        self.pose = Pose { cell: self.maze.start, heading: self.maze.start_heading };
        self.done = false;
        self.observe()
    }

    fn step(&mut self, action: &usize) -> Result<Step<usize>> {
        if self.done {
            return Err(Error::EpisodeOver);
        }
        let n = self.config.moves.count();
        if *action >= n {
            return Err(Error::InvalidAction(format!(
                "{action} is not in 0..{n} ({})",
                self.config.moves.labels().join(", ")
            )));
        }
        let (pose, reward, terminated) = self.outcome(self.pose, *action);
        self.pose = pose;
        self.done = terminated;
        Ok(Step { obs: self.observe(), reward, terminated, truncated: false })
    }
}
