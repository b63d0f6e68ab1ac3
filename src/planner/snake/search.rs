//! Grid searches over a Snake board: breadth-first, A*, depth-first, the longest-path
//! stretch, flood fill.
//!
//! Searches toward food run on [`Obstacles::timed`]: a body cell counts as free from the move at
//! which it has been vacated, so a path may run through where the tail is now. That holds as long
//! as nothing is eaten on the way, which is true of a path whose only food is its end.

use std::cmp::Reverse;
use std::collections::{BinaryHeap, VecDeque};

use crate::env::snake::Game;
use crate::grid::{Cell, Heading, heading_between, neighbour};
use crate::planner::snake::trace::Expansion;

/// For every cell, the first move (1-based, counted from now) at which the head may enter it.
#[derive(Clone, Debug)]
pub struct Obstacles {
    rows: usize,
    cols: usize,
    free_at: Vec<u32>,
}

const NEVER: u32 = u32::MAX;

impl Obstacles {
    /// Body cells free up as the tail moves away: the i-th cell from the tail may be entered from
    /// move i + 2 on (the head cannot enter a cell the tail leaves in the same move).
    pub fn timed(game: &Game) -> Obstacles {
        Obstacles::delayed(game, 0)
    }

    /// As [`Obstacles::timed`], as if the tail were held back `delay` more moves (by food eaten
    /// on the way).
    pub fn delayed(game: &Game, delay: u32) -> Obstacles {
        let mut obs = Obstacles::walls_only(game);
        let len = game.len();
        for (i, &(r, c)) in game.body().iter().enumerate() {
            let from_tail = (len - 1 - i) as u32;
            obs.free_at[r * obs.cols + c] = from_tail + 2 + delay;
        }
        obs
    }

    /// Body cells stay blocked.
    pub fn fixed(game: &Game) -> Obstacles {
        let mut obs = Obstacles::walls_only(game);
        for &(r, c) in game.body() {
            obs.free_at[r * obs.cols + c] = NEVER;
        }
        obs
    }

    fn walls_only(game: &Game) -> Obstacles {
        let (rows, cols) = (game.rows(), game.cols());
        let free_at = (0..rows * cols)
            .map(|i| if game.is_obstacle((i / cols, i % cols)) { NEVER } else { 0 })
            .collect();
        Obstacles { rows, cols, free_at }
    }

    /// Makes `cell` enterable at any time (a search's own goal, e.g. the tail).
    pub fn clear(&mut self, (r, c): Cell) {
        self.free_at[r * self.cols + c] = 0;
    }

    /// Whether the head may enter `cell` on move `t`.
    pub fn free(&self, (r, c): Cell, t: usize) -> bool {
        self.free_at[r * self.cols + c] as usize <= t
    }

    fn index(&self, (r, c): Cell) -> usize {
        r * self.cols + c
    }

    fn cell(&self, i: usize) -> Cell {
        (i / self.cols, i % self.cols)
    }

    /// Neighbours of `cell` when arriving with `heading`, straight first, then left, right:
    /// straight-first keeps paths straight, and the order makes every search deterministic.
    fn forward(&self, cell: Cell, heading: Heading) -> impl Iterator<Item = (Cell, Heading)> + '_ {
        [heading, heading.turned_left(), heading.turned_right()]
            .into_iter()
            .filter_map(move |h| neighbour(self.rows, self.cols, cell, h).map(|n| (n, h)))
    }

    fn walk_back(&self, parent: &[usize], start: Cell, goal: Cell) -> Vec<Cell> {
        let mut path = vec![goal];
        let mut i = self.index(goal);
        while parent[i] != self.index(start) {
            i = parent[i];
            path.push(self.cell(i));
        }
        path.reverse();
        path
    }
}

/// The heading a search starts with: the snake's. Reversal is not a move.
type Start = (Cell, Heading);

/// A shortest path (cells after `start`, `goal` last) by breadth-first search.
pub fn bfs(obs: &Obstacles, start: Start, goal: Cell) -> Option<Vec<Cell>> {
    bfs_traced(obs, start, goal, None)
}

/// [`bfs`], noting what it expanded in `trace` when one is given.
pub fn bfs_traced(
    obs: &Obstacles,
    (start, heading): Start,
    goal: Cell,
    mut trace: Option<&mut Expansion>,
) -> Option<Vec<Cell>> {
    let n = obs.rows * obs.cols;
    let mut parent = vec![usize::MAX; n];
    let mut depth = vec![0usize; n];
    parent[obs.index(start)] = obs.index(start);
    let mut queue = VecDeque::from([(start, heading)]);
    while let Some((cell, h)) = queue.pop_front() {
        Expansion::expand(&mut trace, cell);
        let d = depth[obs.index(cell)];
        for (next, nh) in obs.forward(cell, h) {
            let i = obs.index(next);
            if parent[i] != usize::MAX || !obs.free(next, d + 1) {
                continue;
            }
            parent[i] = obs.index(cell);
            depth[i] = d + 1;
            if next == goal {
                Expansion::stop(&mut trace, queue.iter().map(|&(c, _)| c));
                return Some(obs.walk_back(&parent, start, goal));
            }
            queue.push_back((next, nh));
        }
    }
    None
}

fn manhattan(a: Cell, b: Cell) -> usize {
    a.0.abs_diff(b.0) + a.1.abs_diff(b.1)
}

/// A shortest path by A* with the Manhattan heuristic (consistent, so the first time a cell is
/// expanded it is at its earliest arrival, which the timed obstacles need). Ties go to the
/// deeper node, then to the earlier push.
/// It notes what it expanded in `trace` when one is given.
pub fn astar_traced(
    obs: &Obstacles,
    (start, heading): Start,
    goal: Cell,
    mut trace: Option<&mut Expansion>,
) -> Option<Vec<Cell>> {
    let n = obs.rows * obs.cols;
    let mut parent = vec![usize::MAX; n];
    let mut best = vec![usize::MAX; n];
    let mut heap = BinaryHeap::new();
    let mut pushed = 0usize;
    best[obs.index(start)] = 0;
    heap.push(Reverse((manhattan(start, goal), Reverse(0usize), pushed, start, heading.index())));
    while let Some(Reverse((_, Reverse(g), _, cell, h))) = heap.pop() {
        if cell == goal {
            Expansion::stop(&mut trace, heap.iter().map(|Reverse(e)| e.3));
            return Some(obs.walk_back(&parent, start, goal));
        }
        if g > best[obs.index(cell)] {
            continue;
        }
        Expansion::expand(&mut trace, cell);
        for (next, nh) in obs.forward(cell, Heading::from_index(h)) {
            let i = obs.index(next);
            if g + 1 >= best[i] || !obs.free(next, g + 1) {
                continue;
            }
            best[i] = g + 1;
            parent[i] = obs.index(cell);
            pushed += 1;
            heap.push(Reverse((
                g + 1 + manhattan(next, goal),
                Reverse(g + 1),
                pushed,
                next,
                nh.index(),
            )));
        }
    }
    None
}

/// Some path by depth-first search: it runs as far as it can, straight first, before it backs
/// up, so its paths wind (the seed lists it; it shows why breadth matters).
/// It notes what it expanded in `trace` when one is given.
pub fn dfs_traced(
    obs: &Obstacles,
    (start, heading): Start,
    goal: Cell,
    mut trace: Option<&mut Expansion>,
) -> Option<Vec<Cell>> {
    let n = obs.rows * obs.cols;
    let mut parent = vec![usize::MAX; n];
    let mut depth = vec![0usize; n];
    parent[obs.index(start)] = obs.index(start);
    let mut stack = vec![(start, heading)];
    while let Some((cell, h)) = stack.pop() {
        if cell == goal {
            Expansion::stop(&mut trace, stack.iter().map(|&(c, _)| c));
            return Some(obs.walk_back(&parent, start, goal));
        }
        Expansion::expand(&mut trace, cell);
        let d = depth[obs.index(cell)];
        let next: Vec<(Cell, Heading)> = obs.forward(cell, h).collect();
        // Pushed in reverse so that straight is popped first.
        for &(nc, nh) in next.iter().rev() {
            let i = obs.index(nc);
            if parent[i] == usize::MAX && obs.free(nc, d + 1) {
                parent[i] = obs.index(cell);
                depth[i] = d + 1;
                stack.push((nc, nh));
            }
        }
    }
    None
}

/// A long path: the shortest one, stretched wherever a step can be replaced by a three-step
/// detour through two free, unused cells beside it. Obstacles are taken as fixed.
pub fn longest(obs: &Obstacles, start: Start, goal: Cell) -> Option<Vec<Cell>> {
    let mut path = bfs(obs, start, goal)?;
    path.insert(0, start.0);
    let mut used = vec![false; obs.rows * obs.cols];
    for &cell in &path {
        used[obs.index(cell)] = true;
    }
    let usable =
        |cell: Cell, used: &[bool]| !used[obs.index(cell)] && obs.free_at[obs.index(cell)] == 0;
    let mut i = 0;
    while i + 1 < path.len() {
        let (a, b) = (path[i], path[i + 1]);
        let step = heading_between(a, b);
        let detour = step.and_then(|h| {
            [h.turned_left(), h.turned_right()].into_iter().find_map(|side| {
                let a2 = neighbour(obs.rows, obs.cols, a, side)?;
                let b2 = neighbour(obs.rows, obs.cols, b, side)?;
                (usable(a2, &used) && usable(b2, &used)).then_some((a2, b2))
            })
        });
        match detour {
            Some((a2, b2)) => {
                used[obs.index(a2)] = true;
                used[obs.index(b2)] = true;
                path.splice(i + 1..i + 1, [a2, b2]);
            }
            None => i += 1,
        }
    }
    path.remove(0);
    Some(path)
}

/// Number of cells reachable from `from` (itself included) through cells free at any time.
pub fn flood_area(obs: &Obstacles, from: Cell) -> usize {
    let mut seen = vec![false; obs.rows * obs.cols];
    seen[obs.index(from)] = true;
    let mut queue = VecDeque::from([from]);
    let mut count = 0;
    while let Some(cell) = queue.pop_front() {
        count += 1;
        for h in Heading::ALL {
            if let Some(next) = neighbour(obs.rows, obs.cols, cell, h) {
                let i = obs.index(next);
                if !seen[i] && obs.free_at[i] == 0 {
                    seen[i] = true;
                    queue.push_back(next);
                }
            }
        }
    }
    count
}
