//! Where the robot can get to: breadth-first distances over open cells, and the check that the
//! goal is reachable, which names the two regions and the walls that would join them when not.

use std::collections::VecDeque;

use super::Maze;
use crate::error::{Error, Result};
use crate::grid::{Cell, Heading, neighbour};

impl Maze {
    /// Steps from `from` to every cell over 4-connected open cells; `None` where unreachable.
    /// Indexed `row * cols + col`.
    pub fn cell_distances(&self, from: Cell) -> Vec<Option<usize>> {
        let cols = self.cols();
        let mut dist = vec![None; self.rows() * cols];
        dist[from.0 * cols + from.1] = Some(0);
        let mut queue = VecDeque::from([from]);
        while let Some(cell) = queue.pop_front() {
            let d = dist[cell.0 * cols + cell.1].unwrap_or(0);
            for h in Heading::ALL {
                if let Some(next) = self.open_neighbour(cell, h) {
                    let slot = &mut dist[next.0 * cols + next.1];
                    if slot.is_none() {
                        *slot = Some(d + 1);
                        queue.push_back(next);
                    }
                }
            }
        }
        dist
    }

    /// Errors with the regions and the bridging walls when the goal cannot be reached.
    pub fn check_reachable(&self) -> Result<()> {
        let cols = self.cols;
        let from_start = self.cell_distances(self.start);
        if from_start[self.goal.0 * cols + self.goal.1].is_some() {
            return Ok(());
        }
        let from_goal = self.cell_distances(self.goal);
        let cells_of = |dist: &[Option<usize>]| -> Vec<Cell> {
            (0..dist.len()).filter(|&i| dist[i].is_some()).map(|i| (i / cols, i % cols)).collect()
        };
        let goal_region = cells_of(&from_goal);
        let touches = |cell: Cell, dist: &[Option<usize>]| {
            Heading::ALL.iter().any(|&h| {
                neighbour(self.rows, cols, cell, h)
                    .is_some_and(|(r, c)| dist[r * cols + c].is_some())
            })
        };
        let bridges = (0..self.rows * cols)
            .map(|i| (i / cols, i % cols))
            .filter(|&cell| {
                self.is_wall(cell) && touches(cell, &from_start) && touches(cell, &from_goal)
            })
            .collect();
        Err(Error::UnreachableGoal {
            start: self.start,
            goal: self.goal,
            start_region_cells: cells_of(&from_start).len(),
            goal_region,
            bridges,
        })
    }
}
