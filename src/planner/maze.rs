//! Breadth-first search over maze cells and over robot poses.

use std::collections::VecDeque;

use crate::env::maze::{Heading, Maze, Moves, Pose, pose_index, transition};
use crate::error::{Cell, Error, Result};

/// Steps from `from` to every cell over 4-connected open cells; `None` where unreachable.
/// Indexed `row * cols + col`.
pub fn cell_distances(maze: &Maze, from: Cell) -> Vec<Option<usize>> {
    let cols = maze.cols();
    let mut dist = vec![None; maze.rows() * cols];
    dist[from.0 * cols + from.1] = Some(0);
    let mut queue = VecDeque::from([from]);
    while let Some(cell) = queue.pop_front() {
        let d = dist[cell.0 * cols + cell.1].unwrap_or(0);
        for h in Heading::ALL {
            if let Some(next) = maze.open_neighbour(cell, h) {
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

/// A shortest cell path from start to goal, both ends included.
pub fn shortest_cell_path(maze: &Maze) -> Option<Vec<Cell>> {
    let cols = maze.cols();
    let from_goal = cell_distances(maze, maze.goal());
    let mut cell = maze.start();
    let mut d = from_goal[cell.0 * cols + cell.1]?;
    let mut path = vec![cell];
    while d > 0 {
        cell = Heading::ALL
            .iter()
            .filter_map(|&h| maze.open_neighbour(cell, h))
            .find(|n| from_goal[n.0 * cols + n.1] == Some(d - 1))?;
        d -= 1;
        path.push(cell);
    }
    Some(path)
}

/// The fewest actions (turns count) that take the robot from its start pose to the goal.
pub fn shortest_action_count(maze: &Maze, moves: Moves) -> Option<usize> {
    let index = |p: Pose| pose_index(maze, p);
    let mut dist = vec![usize::MAX; maze.rows() * maze.cols() * 4];
    let start = Pose { cell: maze.start(), heading: maze.start_heading() };
    dist[index(start)] = 0;
    let mut queue = VecDeque::from([start]);
    while let Some(pose) = queue.pop_front() {
        let d = dist[index(pose)];
        if pose.cell == maze.goal() {
            return Some(d);
        }
        for action in 0..moves.count() {
            let (next, _) = transition(maze, moves, pose, action);
            if dist[index(next)] == usize::MAX {
                dist[index(next)] = d + 1;
                queue.push_back(next);
            }
        }
    }
    None
}

pub fn check_reachable(maze: &Maze) -> Result<()> {
    let cols = maze.cols();
    let from_start = cell_distances(maze, maze.start());
    if from_start[maze.goal().0 * cols + maze.goal().1].is_some() {
        return Ok(());
    }
    let from_goal = cell_distances(maze, maze.goal());
    let cells_of = |dist: &[Option<usize>]| -> Vec<Cell> {
        (0..dist.len()).filter(|&i| dist[i].is_some()).map(|i| (i / cols, i % cols)).collect()
    };
    let goal_region = cells_of(&from_goal);
    let touches = |cell: Cell, dist: &[Option<usize>]| {
        Heading::ALL.iter().any(|&h| {
            let (dr, dc) = h.delta();
            let (r, c) = (cell.0 as isize + dr, cell.1 as isize + dc);
            r >= 0
                && c >= 0
                && (r as usize) < maze.rows()
                && (c as usize) < cols
                && dist[r as usize * cols + c as usize].is_some()
        })
    };
    let bridges = (0..maze.rows() * cols)
        .map(|i| (i / cols, i % cols))
        .filter(|&cell| {
            maze.is_wall(cell) && touches(cell, &from_start) && touches(cell, &from_goal)
        })
        .collect();
    Err(Error::UnreachableGoal {
        start: maze.start(),
        goal: maze.goal(),
        start_region_cells: cells_of(&from_start).len(),
        goal_region,
        bridges,
    })
}
