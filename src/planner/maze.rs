//! Breadth-first search over maze cells and over robot poses.

use std::collections::VecDeque;

use crate::env::maze::{Maze, Moves, Pose, pose_index, transition};
use crate::grid::{Cell, Heading};

/// A shortest cell path from start to goal, both ends included.
pub fn shortest_cell_path(maze: &Maze) -> Option<Vec<Cell>> {
    let cols = maze.cols();
    let from_goal = maze.cell_distances(maze.goal());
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
