//! The maze robot of seed 003: a grid maze, a heading, three binary distance sensors
//! (obstacle left / right / ahead) and the actions turn-left, turn-right, forward.
//!
//! The paper leaves rewards unstated; ours are a step cost and a goal bonus (see
//! [`MazeRewards`]). The goal is reaching the goal cell. Bumping into a wall leaves the robot where
//! it is. Cells outside the grid count as walls for the sensors.

use serde::{Deserialize, Serialize};

use crate::env::tabular::TabularModel;
use crate::env::{Env, Step};
use crate::error::{Cell, Error, Result, check_range};
use crate::planner::maze as search;
use crate::rng::Rng;
use crate::space::Space;

/// The maze as printed in the paper (Figure 4.8): 0 = path, 1 = wall. Its goal (14,11) is walled
/// off from the start: see [`Maze::paper_printed`].
pub const PAPER_MAZE: [[u8; 12]; 15] = [
    [0, 0, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1],
    [1, 0, 1, 1, 1, 0, 0, 0, 1, 1, 1, 1],
    [1, 0, 1, 1, 1, 1, 1, 0, 1, 1, 1, 1],
    [1, 0, 1, 1, 1, 1, 1, 0, 1, 1, 1, 1],
    [1, 0, 0, 0, 0, 0, 1, 0, 0, 1, 0, 1],
    [1, 0, 1, 1, 0, 1, 1, 1, 0, 1, 0, 1],
    [1, 1, 1, 1, 0, 1, 1, 0, 0, 0, 0, 1],
    [1, 1, 1, 1, 0, 1, 0, 0, 1, 1, 1, 1],
    [1, 1, 1, 1, 0, 1, 1, 0, 0, 0, 0, 0],
    [1, 0, 0, 1, 0, 1, 1, 1, 1, 1, 1, 0],
    [1, 0, 1, 1, 0, 0, 0, 0, 0, 0, 0, 0],
    [1, 0, 1, 1, 0, 1, 1, 1, 1, 1, 1, 0],
    [1, 0, 0, 1, 0, 1, 1, 1, 1, 0, 1, 0],
    [1, 0, 1, 1, 0, 1, 1, 1, 1, 0, 1, 1],
    [1, 0, 0, 0, 0, 1, 1, 1, 1, 0, 0, 0],
];

/// The wall cell the repaired variant opens: it joins column 11's corridor to the goal.
/// (Opening (11,9) would also work; (13,11) is the one the Python peers use too.)
pub const PAPER_REPAIR: Cell = (13, 11);

/// Largest side a maze may have: keeps the position-encoded table small enough to draw.
pub const MAX_SIDE: usize = 64;

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Heading {
    Up,
    Right,
    Down,
    Left,
}

impl Heading {
    pub const ALL: [Heading; 4] = [Heading::Up, Heading::Right, Heading::Down, Heading::Left];

    pub fn index(self) -> usize {
        self as usize
    }

    pub fn from_index(i: usize) -> Heading {
        Heading::ALL[i % 4]
    }

    pub fn turned_left(self) -> Heading {
        Heading::from_index(self.index() + 3)
    }

    pub fn turned_right(self) -> Heading {
        Heading::from_index(self.index() + 1)
    }

    /// `(d_row, d_col)` of one step this way.
    pub fn delta(self) -> (isize, isize) {
        match self {
            Heading::Up => (-1, 0),
            Heading::Right => (0, 1),
            Heading::Down => (1, 0),
            Heading::Left => (0, -1),
        }
    }
}

/// A validated grid maze with a start pose and a goal cell. Reachability is checked separately
/// ([`Maze::check_reachable`]) so that the printed maze can still be loaded and shown.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Maze {
    rows: usize,
    cols: usize,
    walls: Vec<bool>,
    start: Cell,
    start_heading: Heading,
    goal: Cell,
}

/// A maze as plain data, the way JSON and JS hand it over: `grid[row][col]`, 0 = open, 1 = wall.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MazeSpec {
    pub grid: Vec<Vec<u8>>,
    pub start: Cell,
    #[serde(default = "default_heading")]
    pub heading: Heading,
    pub goal: Cell,
}

fn default_heading() -> Heading {
    Heading::Right
}

impl Maze {
    pub fn new(spec: &MazeSpec) -> Result<Maze> {
        let rows = spec.grid.len();
        if rows == 0 {
            return Err(Error::InvalidMaze("the grid has no rows".into()));
        }
        let cols = spec.grid[0].len();
        if cols == 0 {
            return Err(Error::InvalidMaze("the grid's first row is empty".into()));
        }
        if let Some((r, row)) = spec.grid.iter().enumerate().find(|(_, row)| row.len() != cols) {
            return Err(Error::InvalidMaze(format!(
                "ragged rows: row 0 has {cols} cells but row {r} has {}",
                row.len()
            )));
        }
        if rows > MAX_SIDE || cols > MAX_SIDE {
            return Err(Error::InvalidMaze(format!(
                "{rows}x{cols} is larger than {MAX_SIDE}x{MAX_SIDE}"
            )));
        }
        let mut walls = Vec::with_capacity(rows * cols);
        for (r, row) in spec.grid.iter().enumerate() {
            for (c, &v) in row.iter().enumerate() {
                match v {
                    0 => walls.push(false),
                    1 => walls.push(true),
                    other => {
                        return Err(Error::InvalidMaze(format!(
                            "cell ({r},{c}) is {other}; use 0 for path, 1 for wall"
                        )));
                    }
                }
            }
        }
        let maze = Maze {
            rows,
            cols,
            walls,
            start: spec.start,
            start_heading: spec.heading,
            goal: spec.goal,
        };
        for (name, cell) in [("start", spec.start), ("goal", spec.goal)] {
            if cell.0 >= rows || cell.1 >= cols {
                return Err(Error::InvalidMaze(format!(
                    "{name} ({},{}) is outside the {rows}x{cols} grid",
                    cell.0, cell.1
                )));
            }
            if maze.is_wall(cell) {
                return Err(Error::InvalidMaze(format!(
                    "{name} ({},{}) is on a wall",
                    cell.0, cell.1
                )));
            }
        }
        if spec.start == spec.goal {
            return Err(Error::InvalidMaze("start and goal are the same cell".into()));
        }
        Ok(maze)
    }

    /// The paper's maze exactly as printed: start (0,0) facing right, goal (14,11). Unreachable.
    pub fn paper_printed() -> Maze {
        Maze::from_rows(&PAPER_MAZE.map(|r| r.to_vec()), (0, 0), (14, 11))
    }

    /// The printed maze with [`PAPER_REPAIR`] opened, the smallest change that joins the goal.
    pub fn paper_repaired() -> Maze {
        let mut maze = Maze::paper_printed();
        maze.set_wall(PAPER_REPAIR, false);
        maze
    }

    fn from_rows(grid: &[Vec<u8>], start: Cell, goal: Cell) -> Maze {
        let spec = MazeSpec { grid: grid.to_vec(), start, heading: Heading::Right, goal };
        // Only called on the shipped constants, which are valid by construction.
        Maze::new(&spec).unwrap_or_else(|e| unreachable!("built-in maze is invalid: {e}"))
    }

    /// A seeded random maze: a depth-first "recursive backtracker" carves a perfect maze over
    /// the even cells, then `loops` (0..=1) of the remaining inner walls between corridors are
    /// knocked out so that there is more than one way round. Start (0,0) facing right; the goal is
    /// the open cell farthest from it.
    pub fn generate(rows: usize, cols: usize, loops: f64, seed: u64) -> Result<Maze> {
        if !(3..=MAX_SIDE).contains(&rows) || !(3..=MAX_SIDE).contains(&cols) {
            return Err(Error::config(
                "rows/cols",
                format!("each side must be in 3..={MAX_SIDE}, got {rows}x{cols}"),
            ));
        }
        check_range("loops", loops, 0.0, 1.0)?;
        let mut rng = Rng::seed(seed);
        let mut walls = vec![true; rows * cols];
        let room = |r: usize, c: usize| r.is_multiple_of(2) && c.is_multiple_of(2);
        let mut stack = vec![(0usize, 0usize)];
        walls[0] = false;
        while let Some(&(r, c)) = stack.last() {
            let mut options = Vec::with_capacity(4);
            for h in Heading::ALL {
                let (dr, dc) = h.delta();
                let (nr, nc) = (r as isize + 2 * dr, c as isize + 2 * dc);
                if nr >= 0
                    && nc >= 0
                    && (nr as usize) < rows
                    && (nc as usize) < cols
                    && walls[nr as usize * cols + nc as usize]
                {
                    options.push((
                        (nr as usize, nc as usize),
                        ((r as isize + dr) as usize, (c as isize + dc) as usize),
                    ));
                }
            }
            if options.is_empty() {
                stack.pop();
                continue;
            }
            let (next, between) = options[rng.below(options.len())];
            walls[between.0 * cols + between.1] = false;
            walls[next.0 * cols + next.1] = false;
            stack.push(next);
        }
        let mut candidates: Vec<Cell> = (0..rows)
            .flat_map(|r| (0..cols).map(move |c| (r, c)))
            .filter(|&(r, c)| !room(r, c) && walls[r * cols + c] && (r % 2 == 0 || c % 2 == 0))
            .filter(|&(r, c)| {
                let open = |r: isize, c: isize| {
                    r >= 0
                        && c >= 0
                        && (r as usize) < rows
                        && (c as usize) < cols
                        && !walls[r as usize * cols + c as usize]
                };
                let (r, c) = (r as isize, c as isize);
                (open(r - 1, c) && open(r + 1, c)) || (open(r, c - 1) && open(r, c + 1))
            })
            .collect();
        rng.shuffle(&mut candidates);
        let knock = (candidates.len() as f64 * loops).round() as usize;
        for &(r, c) in &candidates[..knock] {
            walls[r * cols + c] = false;
        }
        let mut maze =
            Maze { rows, cols, walls, start: (0, 0), start_heading: Heading::Right, goal: (0, 0) };
        let distances = search::cell_distances(&maze, maze.start);
        maze.goal = (0..rows * cols)
            .filter_map(|i| distances[i].map(|d| (d, i)))
            .max()
            .map(|(_, i)| (i / cols, i % cols))
            .unwrap_or((0, 0));
        if maze.goal == maze.start {
            return Err(Error::InvalidMaze("the generated maze has a single open cell".into()));
        }
        Ok(maze)
    }

    pub fn rows(&self) -> usize {
        self.rows
    }

    pub fn cols(&self) -> usize {
        self.cols
    }

    pub fn start(&self) -> Cell {
        self.start
    }

    pub fn start_heading(&self) -> Heading {
        self.start_heading
    }

    pub fn goal(&self) -> Cell {
        self.goal
    }

    pub fn is_wall(&self, (r, c): Cell) -> bool {
        self.walls[r * self.cols + c]
    }

    pub fn set_wall(&mut self, cell: Cell, wall: bool) {
        self.walls[cell.0 * self.cols + cell.1] = wall;
    }

    /// Toggles a wall from the editor. Start and goal cannot become walls.
    pub fn toggle(&mut self, cell: Cell) -> Result<()> {
        if cell.0 >= self.rows || cell.1 >= self.cols {
            return Err(Error::InvalidMaze(format!(
                "cell ({},{}) is outside the {}x{} grid",
                cell.0, cell.1, self.rows, self.cols
            )));
        }
        if cell == self.start || cell == self.goal {
            return Err(Error::InvalidMaze("start and goal cells cannot be walls".into()));
        }
        let wall = self.is_wall(cell);
        self.set_wall(cell, !wall);
        Ok(())
    }

    /// The neighbour of `cell` towards `heading`, if it is inside the grid and open.
    pub fn open_neighbour(&self, (r, c): Cell, heading: Heading) -> Option<Cell> {
        let (dr, dc) = heading.delta();
        let (nr, nc) = (r as isize + dr, c as isize + dc);
        if nr < 0 || nc < 0 || nr as usize >= self.rows || nc as usize >= self.cols {
            return None;
        }
        let next = (nr as usize, nc as usize);
        (!self.is_wall(next)).then_some(next)
    }

    /// The paper's 3-bit sensor state: bit 2 = obstacle left, bit 1 = right, bit 0 = ahead,
    /// so state 0b101 is "obstacle left, path right, obstacle ahead".
    pub fn sensor_state(&self, cell: Cell, heading: Heading) -> usize {
        let blocked = |h: Heading| self.open_neighbour(cell, h).is_none() as usize;
        (blocked(heading.turned_left()) << 2)
            | (blocked(heading.turned_right()) << 1)
            | blocked(heading)
    }

    /// Errors with the regions and the bridging walls when the goal cannot be reached.
    pub fn check_reachable(&self) -> Result<()> {
        search::check_reachable(self)
    }

    pub fn to_spec(&self) -> MazeSpec {
        let grid = (0..self.rows)
            .map(|r| (0..self.cols).map(|c| self.is_wall((r, c)) as u8).collect())
            .collect();
        MazeSpec { grid, start: self.start, heading: self.start_heading, goal: self.goal }
    }
}

/// Which moves the robot has.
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
    pub fn count(self) -> usize {
        match self {
            Moves::Relative => 3,
            Moves::Absolute => 4,
        }
    }

    pub fn labels(self) -> &'static [&'static str] {
        match self {
            Moves::Relative => &["turn left", "turn right", "forward"],
            Moves::Absolute => &["up", "right", "down", "left"],
        }
    }
}

/// How observations are encoded as a discrete state.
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
    pub fn name(self) -> &'static str {
        match self {
            Encoding::Sensors => "sensors",
            Encoding::Position => "position",
        }
    }
}

/// Rewards (the paper does not give them).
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
    pub cell: Cell,
    pub heading: Heading,
}

/// `(row * cols + col) * 4 + heading`: the position encoding's state and the compiled model's
/// hidden state.
pub fn pose_index(maze: &Maze, pose: Pose) -> usize {
    (pose.cell.0 * maze.cols + pose.cell.1) * 4 + pose.heading.index()
}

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

    pub fn maze(&self) -> &Maze {
        &self.maze
    }

    pub fn config(&self) -> &MazeConfig {
        &self.config
    }

    pub fn pose(&self) -> Pose {
        self.pose
    }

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
