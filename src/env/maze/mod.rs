//! The maze robot of \[4\]: a grid maze, a heading, three binary distance sensors
//! (obstacle left / right / ahead) and the actions turn-left, turn-right, forward.
//!
//! The paper leaves rewards unstated; ours are a step cost and a goal bonus (see
//! [`MazeRewards`]). The goal is reaching the goal cell. Bumping into a wall leaves the robot where
//! it is. Cells outside the grid count as walls for the sensors.

mod choice;
mod reach;
mod robot;
mod task;

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result, check_range};
use crate::grid::{Cell, Heading, neighbour};
use crate::rng::Rng;

pub use choice::MazeChoice;
pub use robot::{Deployment, MazeRobot, MazeRobotConfig};
pub use task::{
    Encoding, MazeConfig, MazeEnv, MazeRewards, Moves, Pose, pose_at, pose_index, transition,
};

/// Steps before a maze episode is truncated, unless a config says otherwise.
pub const EPISODE_STEPS: usize = 1000;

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
#[cfg_attr(feature = "ts", derive(specta::Type))]
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MazeSpec {
    /// `grid[row][col]`: 0 open, 1 wall; every row the same length.
    pub grid: Vec<Vec<u8>>,
    /// Where the robot starts.
    pub start: Cell,
    /// The way it faces at the start. Default right.
    #[serde(default = "default_heading")]
    pub heading: Heading,
    /// The cell to reach.
    pub goal: Cell,
}

fn default_heading() -> Heading {
    Heading::Right
}

impl Maze {
    /// Validates the grid (non-empty, rectangular, at most [`MAX_SIDE`], only 0/1) and that start
    /// and goal are distinct open cells. Reachability is not checked here.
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
                if let Some(between) = neighbour(rows, cols, (r, c), h)
                    && let Some(next) = neighbour(rows, cols, between, h)
                    && walls[next.0 * cols + next.1]
                {
                    options.push((next, between));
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
        let distances = maze.cell_distances(maze.start);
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

    /// Rows of the grid.
    pub fn rows(&self) -> usize {
        self.rows
    }

    /// Columns of the grid.
    pub fn cols(&self) -> usize {
        self.cols
    }

    /// The start cell.
    pub fn start(&self) -> Cell {
        self.start
    }

    /// The way the robot faces at the start.
    pub fn start_heading(&self) -> Heading {
        self.start_heading
    }

    /// The goal cell.
    pub fn goal(&self) -> Cell {
        self.goal
    }

    /// Whether `cell` (inside the grid) is a wall.
    pub fn is_wall(&self, (r, c): Cell) -> bool {
        self.walls[r * self.cols + c]
    }

    /// Makes `cell` (inside the grid) a wall or open.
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
    pub fn open_neighbour(&self, cell: Cell, heading: Heading) -> Option<Cell> {
        neighbour(self.rows, self.cols, cell, heading).filter(|&next| !self.is_wall(next))
    }

    /// The paper's 3-bit sensor state: bit 2 = obstacle left, bit 1 = right, bit 0 = ahead,
    /// so state 0b101 is "obstacle left, path right, obstacle ahead".
    pub fn sensor_state(&self, cell: Cell, heading: Heading) -> usize {
        let blocked = |h: Heading| self.open_neighbour(cell, h).is_none();
        sensor_bits(
            blocked(heading.turned_left()),
            blocked(heading.turned_right()),
            blocked(heading),
        )
    }

    /// The maze as plain data.
    pub fn to_spec(&self) -> MazeSpec {
        let grid = (0..self.rows)
            .map(|r| (0..self.cols).map(|c| self.is_wall((r, c)) as u8).collect())
            .collect();
        MazeSpec { grid, start: self.start, heading: self.start_heading, goal: self.goal }
    }
}

/// The paper's 3-bit sensor state of three obstacle readings: bit 2 = left, bit 1 = right,
/// bit 0 = ahead (the grid's, the physics robot's and a real robot's readings alike).
pub fn sensor_bits(left: bool, right: bool, ahead: bool) -> usize {
    ((left as usize) << 2) | ((right as usize) << 1) | ahead as usize
}
