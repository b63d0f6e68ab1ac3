//! The Hamiltonian-cycle planner: a fixed cycle through every cell, followed forever, so the
//! snake can never trap itself; shortcuts toward the food while the snake is short.
//!
//! Why the shortcuts keep it alive: number the cycle positions from the tail (`rel`). Following
//! the cycle, the body lies at strictly increasing `rel` from tail to head and every cell past
//! the head is free. A shortcut jumps the head ahead along the cycle, never past the food, and
//! keeps that order; the cells it skips are free and the tail reaches them in order. The one
//! way left to die is to eat the last free cell ahead of the head while skipped cells remain
//! (under this game's rules the next move then enters the tail). Shortcuts are therefore never
//! taken toward a food that would leave fewer than [`SHORTCUT_ROOM`] free cells ahead once
//! eaten, and only while the snake fills less than half the board (chuyangliu/snake's limit).
//! That is not a proof, it is measured: all of 29,000 games on 8×8 filled the board.

use crate::env::snake::Game;
use crate::error::{Error, Result};
use crate::grid::Cell;
use crate::planner::snake::search::{self, Obstacles};
use crate::planner::snake::trace::{SearchTrace, Tracer};
use crate::planner::snake::{SnakePolicy, action_to, flood_fill_action};

/// Free cycle cells that must stay ahead of the head once the food a shortcut heads for is
/// eaten. Measured on 8×8 (xoshiro seeds): 1 lost 10 of 9000 games, 3 lost 1 of 19000, 4 none
/// of 29000, at 1% more steps than 1.
const SHORTCUT_ROOM: usize = 4;

/// Follows a Hamiltonian cycle of the board (every cell once), taking shortcuts to the food while
/// the snake is short enough for them to be safe.
#[derive(Clone, Debug)]
pub struct Hamiltonian {
    rows: usize,
    cols: usize,
    /// `order[k]` is the k-th cell of the cycle (as `row * cols + col`).
    order: Vec<usize>,
    /// `position[cell]` is its place in `order`.
    position: Vec<usize>,
    /// Runs the cycle backwards (chosen per game, so that the starting body lies along it).
    reversed: bool,
    shortcut_below: f64,
    /// The newest decision's trace, when tracing.
    tracer: Tracer,
}

impl Hamiltonian {
    /// A boustrophedon cycle: along row 0, back and forth over columns 1.. of the other rows, home
    /// up column 0 (transposed when only the number of columns is even). Shortcuts are taken
    /// while the snake fills less than half the board, as chuyangliu/snake does.
    pub fn new(rows: usize, cols: usize) -> Result<Hamiltonian> {
        if rows % 2 == 1 && cols % 2 == 1 {
            return Err(Error::config(
                "planner",
                format!("a Hamiltonian cycle needs an even side; {rows}x{cols} has none"),
            ));
        }
        let transpose = rows % 2 == 1;
        let (lanes, width) = if transpose { (cols, rows) } else { (rows, cols) };
        let mut cells: Vec<Cell> = (0..width).map(|c| (0, c)).collect();
        for lane in 1..lanes {
            if lane % 2 == 1 {
                cells.extend((1..width).rev().map(|c| (lane, c)));
            } else {
                cells.extend((1..width).map(|c| (lane, c)));
            }
        }
        cells.extend((1..lanes).rev().map(|lane| (lane, 0)));
        let order: Vec<usize> = cells
            .iter()
            .map(|&(a, b)| if transpose { b * cols + a } else { a * cols + b })
            .collect();
        let mut position = vec![0; rows * cols];
        for (k, &cell) in order.iter().enumerate() {
            position[cell] = k;
        }
        Ok(Hamiltonian {
            rows,
            cols,
            order,
            position,
            reversed: false,
            shortcut_below: 0.5,
            tracer: Tracer::default(),
        })
    }

    /// Takes shortcuts only while `length < fraction × cells`; 0 turns them off.
    pub fn with_shortcuts_below(mut self, fraction: f64) -> Self {
        self.shortcut_below = fraction;
        self
    }

    /// The cycle's cells in the order this game runs them.
    pub fn cycle(&self) -> Vec<Cell> {
        let mut cells: Vec<Cell> =
            self.order.iter().map(|&i| (i / self.cols, i % self.cols)).collect();
        if self.reversed {
            cells.reverse();
        }
        cells
    }

    fn place(&self, (r, c): Cell) -> usize {
        let k = self.position[r * self.cols + c];
        if self.reversed { self.order.len() - 1 - k } else { k }
    }

    fn successor(&self, cell: Cell) -> Cell {
        let n = self.order.len();
        let k = self.position[cell.0 * self.cols + cell.1];
        let next = if self.reversed { (k + n - 1) % n } else { (k + 1) % n };
        (self.order[next] / self.cols, self.order[next] % self.cols)
    }

    /// Cycle distance from the tail.
    fn rel(&self, tail: Cell, cell: Cell) -> usize {
        let n = self.order.len();
        (self.place(cell) + n - self.place(tail)) % n
    }

    /// Whether the body lies at strictly increasing cycle distance from the tail, tail to head.
    fn aligned(&self, game: &Game) -> bool {
        let tail = game.tail();
        let rels: Vec<usize> = game.body().iter().rev().map(|&c| self.rel(tail, c)).collect();
        rels.windows(2).all(|w| w[0] < w[1])
    }

    fn fits(&self, game: &Game) -> bool {
        (game.rows(), game.cols()) == (self.rows, self.cols) && game.capacity() == game.cells()
    }
}

impl SnakePolicy for Hamiltonian {
    /// Picks the direction along which the starting body lies, with the head nearest the tail.
    fn reset(&mut self, game: &Game) {
        self.tracer.clear();
        if !self.fits(game) {
            return;
        }
        let mut best: Option<(usize, bool)> = None;
        for reversed in [false, true] {
            self.reversed = reversed;
            if self.aligned(game) {
                let head = self.rel(game.tail(), game.head());
                if best.is_none_or(|(h, _)| head < h) {
                    best = Some((head, reversed));
                }
            }
        }
        self.reversed = best.is_some_and(|(_, r)| r);
    }

    fn act(&mut self, game: &Game) -> Result<usize> {
        let mut trace = self.tracer.start();
        if let Some(t) = trace.as_mut() {
            t.cycle = self.cycle();
        }
        let action = self.decide(game, trace.as_mut());
        self.tracer.finish(trace);
        Ok(action)
    }

    fn set_tracing(&mut self, on: bool) {
        self.tracer.set(on);
    }

    fn trace(&self) -> Option<&SearchTrace> {
        self.tracer.get()
    }
}

impl Hamiltonian {
    /// One decision, noting its search and rule in `trace` when one is given.
    fn decide(&self, game: &Game, mut trace: Option<&mut SearchTrace>) -> usize {
        // Off the cycle (another board, obstacles, a start that does not lie along it, or a
        // full cycle ahead): the flood-fill planner keeps it alive.
        if !self.fits(game) || !self.aligned(game) {
            return flood_fill_action(game, trace);
        }
        let (head, tail) = (game.head(), game.tail());
        let next = self.successor(head);
        if game.is_blocked(next) {
            return flood_fill_action(game, trace);
        }
        if let Some(food) =
            game.food().filter(|_| (game.len() as f64) < self.shortcut_below * game.cells() as f64)
        {
            if let Some(t) = trace.as_deref_mut() {
                (t.search, t.fresh, t.goal) = ("bfs", true, Some(food));
            }
            let expansion = trace.as_deref_mut().map(|t| &mut t.expansion);
            let start = (head, game.heading());
            if let Some(path) = search::bfs_traced(&Obstacles::timed(game), start, food, expansion)
            {
                let jump = path[0];
                let (h, j, f) = (self.rel(tail, head), self.rel(tail, jump), self.rel(tail, food));
                // A food close behind the tail would leave too few free cells ahead once eaten,
                // with skipped cells still behind: new food there and the next cycle move
                // enters the tail.
                if j > h && j <= f && f + SHORTCUT_ROOM < self.order.len() {
                    let action = action_to(game, jump);
                    if let Some(t) = trace {
                        (t.path, t.rule, t.action) = (path, "shortcut", action);
                    }
                    return action;
                }
            }
        }
        let action = action_to(game, next);
        if let Some(t) = trace {
            (t.path, t.rule, t.action) = (vec![next], "cycle", action);
        }
        action
    }
}
