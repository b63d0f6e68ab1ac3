//! The game itself: the board, the body, the food, and what one relative move does (see the
//! rules in the [module docs](super)).

use std::collections::VecDeque;

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::grid::{Cell, Heading, heading_between, neighbour};
use crate::rng::Rng;

/// Keep the heading.
pub const STRAIGHT: usize = 0;
/// Turn a quarter to the left of the heading, then move.
pub const LEFT: usize = 1;
/// Turn a quarter to the right of the heading, then move.
pub const RIGHT: usize = 2;
/// Names of the actions, by number.
pub const ACTION_LABELS: [&str; 3] = ["straight", "left", "right"];

/// Largest board side: body indices fit a `u16` in the board layout with room to spare.
pub const MAX_SIDE: usize = 64;

/// The heading after `action`, or an error for an action outside `0..3`.
pub fn turned(heading: Heading, action: usize) -> Result<Heading> {
    match action {
        STRAIGHT => Ok(heading),
        LEFT => Ok(heading.turned_left()),
        RIGHT => Ok(heading.turned_right()),
        other => Err(Error::InvalidAction(format!(
            "{other} is not in 0..3 (0 straight, 1 left, 2 right)"
        ))),
    }
}

/// The relative action that makes the head face `to`, if `to` is not behind it.
pub fn action_towards(heading: Heading, to: Heading) -> Option<usize> {
    if to == heading {
        Some(STRAIGHT)
    } else if to == heading.turned_left() {
        Some(LEFT)
    } else if to == heading.turned_right() {
        Some(RIGHT)
    } else {
        None
    }
}

/// What killed the snake.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Death {
    /// Left the board.
    Wall,
    /// Entered an obstacle cell.
    Obstacle,
    /// Entered a cell of its own body.
    Body,
}

/// Where a game stands.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Status {
    /// The snake is alive and the board has room.
    Playing,
    /// The snake died.
    Dead(Death),
    /// The body fills the board.
    Won,
}

/// What one move did.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Outcome {
    /// The head entered the food.
    pub ate: bool,
    /// What killed the snake, if the move was fatal.
    pub death: Option<Death>,
    /// The body now fills the board.
    pub won: bool,
}

/// A position given cell by cell (hand-made boards, tests, the page's editor).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GameSpec {
    /// Board height.
    pub rows: usize,
    /// Board width.
    pub cols: usize,
    /// Head first, tail last; consecutive cells must be adjacent.
    pub body: Vec<Cell>,
    /// The way the head faces.
    pub heading: Heading,
    /// `None` only when the body fills the board.
    pub food: Option<Cell>,
    /// Cells the snake dies in. Default none.
    #[serde(default)]
    pub obstacles: Vec<Cell>,
}

/// The rules and the state of one game. Cloning is cheap (planners simulate on copies).
#[derive(Clone, Debug)]
pub struct Game {
    rows: usize,
    cols: usize,
    initial_length: usize,
    /// Head at the front.
    body: VecDeque<Cell>,
    occupied: Vec<bool>,
    obstacles: Vec<bool>,
    obstacle_count: usize,
    heading: Heading,
    food: Option<Cell>,
    status: Status,
    steps: usize,
    steps_since_food: usize,
    rng: Rng,
}

pub(super) fn check_side(rows: usize, cols: usize) -> Result<()> {
    if !(2..=MAX_SIDE).contains(&rows) || !(2..=MAX_SIDE).contains(&cols) {
        return Err(Error::config(
            "rows/cols",
            format!("each side must be in 2..={MAX_SIDE}, got {rows}x{cols}"),
        ));
    }
    Ok(())
}

impl Game {
    /// A new game on a `rows`×`cols` board, already started (see [`Game::restart`]).
    pub fn new(rows: usize, cols: usize, initial_length: usize, seed: u64) -> Result<Game> {
        check_side(rows, cols)?;
        if initial_length == 0 || initial_length + 1 > rows.min(cols) {
            return Err(Error::config(
                "initial_length",
                format!(
                    "must be in 1..={} on a {rows}x{cols} board (a straight body plus one free cell ahead)",
                    rows.min(cols) - 1
                ),
            ));
        }
        let mut game = Game {
            rows,
            cols,
            initial_length,
            body: VecDeque::new(),
            occupied: vec![false; rows * cols],
            obstacles: vec![false; rows * cols],
            obstacle_count: 0,
            heading: Heading::Right,
            food: None,
            status: Status::Playing,
            steps: 0,
            steps_since_food: 0,
            rng: Rng::seed(seed),
        };
        game.restart();
        Ok(game)
    }

    /// A game from a given position; its generator (for the next foods) is seeded with `seed`.
    pub fn from_spec(spec: &GameSpec, seed: u64) -> Result<Game> {
        let bad = |why: String| Err(Error::config("board", why));
        check_side(spec.rows, spec.cols)?;
        let (rows, cols) = (spec.rows, spec.cols);
        let outside = |(r, c): Cell| r >= rows || c >= cols;
        let mut obstacles = vec![false; rows * cols];
        for &(r, c) in &spec.obstacles {
            if outside((r, c)) {
                return bad(format!("obstacle ({r},{c}) is outside the {rows}x{cols} board"));
            }
            obstacles[r * cols + c] = true;
        }
        if spec.body.is_empty() {
            return bad("the body is empty".into());
        }
        let mut occupied = vec![false; rows * cols];
        for (i, &(r, c)) in spec.body.iter().enumerate() {
            if outside((r, c)) {
                return bad(format!("body cell {i} ({r},{c}) is outside the {rows}x{cols} board"));
            }
            if obstacles[r * cols + c] {
                return bad(format!("body cell {i} ({r},{c}) is on an obstacle"));
            }
            if std::mem::replace(&mut occupied[r * cols + c], true) {
                return bad(format!("body cell {i} ({r},{c}) is occupied twice"));
            }
            if i > 0 && heading_between(spec.body[i - 1], (r, c)).is_none() {
                return bad(format!("body cells {} and {i} are not adjacent", i - 1));
            }
        }
        if spec.body.len() > 1
            && neighbour(rows, cols, spec.body[0], spec.heading) == Some(spec.body[1])
        {
            return bad("the heading points into the neck".into());
        }
        let obstacle_count = obstacles.iter().filter(|&&o| o).count();
        let full = spec.body.len() + obstacle_count == rows * cols;
        match spec.food {
            Some(cell) if outside(cell) => {
                return bad(format!("food ({},{}) is outside the board", cell.0, cell.1));
            }
            Some((r, c)) if occupied[r * cols + c] || obstacles[r * cols + c] => {
                return bad(format!("food ({r},{c}) is on the body or an obstacle"));
            }
            None if !full => return bad("there is no food but the board is not full".into()),
            _ => {}
        }
        Ok(Game {
            rows,
            cols,
            initial_length: spec.body.len().clamp(1, rows.min(cols) - 1),
            body: spec.body.iter().copied().collect(),
            occupied,
            obstacles,
            obstacle_count,
            heading: spec.heading,
            food: spec.food,
            status: if full { Status::Won } else { Status::Playing },
            steps: 0,
            steps_since_food: 0,
            rng: Rng::seed(seed),
        })
    }

    /// The position as plain data.
    pub fn to_spec(&self) -> GameSpec {
        let obstacles = (0..self.cells())
            .filter(|&i| self.obstacles[i])
            .map(|i| (i / self.cols, i % self.cols))
            .collect();
        GameSpec {
            rows: self.rows,
            cols: self.cols,
            body: self.body.iter().copied().collect(),
            heading: self.heading,
            food: self.food,
            obstacles,
        }
    }

    /// Reseeds the generator that places the snake and the food.
    pub fn reseed(&mut self, seed: u64) {
        self.rng = Rng::seed(seed);
    }

    /// The generator that places the snake and the food, for a lab snapshot.
    pub fn rng(&self) -> &Rng {
        &self.rng
    }

    /// Puts back a generator [`Game::rng`] gave, so the next games are the saved stream's.
    pub fn set_rng(&mut self, rng: Rng) {
        self.rng = rng;
    }

    /// A new game from the generator's current stream: a random heading, then a straight body
    /// of the initial length placed uniformly among the places where it, and one cell ahead of
    /// the head, are on the board and clear of obstacles; then the first food. (Should no place
    /// be clear, the obstacles are removed.)
    pub fn restart(&mut self) {
        let first = self.rng.below(4);
        let mut placed = None;
        for turn in 0..4 {
            let heading = Heading::from_index(first + turn);
            let spots = self.placements(heading);
            if !spots.is_empty() {
                placed = Some((heading, spots[self.rng.below(spots.len())]));
                break;
            }
        }
        let (heading, head) = placed.unwrap_or_else(|| {
            self.obstacles.iter_mut().for_each(|o| *o = false);
            self.obstacle_count = 0;
            let heading = Heading::from_index(first);
            let spots = self.placements(heading);
            (heading, spots[self.rng.below(spots.len())])
        });
        self.occupied.iter_mut().for_each(|o| *o = false);
        self.body.clear();
        let (dr, dc) = heading.delta();
        for k in 0..self.initial_length as isize {
            let cell = ((head.0 as isize - dr * k) as usize, (head.1 as isize - dc * k) as usize);
            self.body.push_back(cell);
            self.occupied[cell.0 * self.cols + cell.1] = true;
        }
        self.heading = heading;
        self.status = Status::Playing;
        self.steps = 0;
        self.steps_since_food = 0;
        self.food = None;
        self.place_food();
    }

    /// Head cells, row-major, where a straight body facing `heading` fits with a free cell ahead.
    fn placements(&self, heading: Heading) -> Vec<Cell> {
        let (dr, dc) = heading.delta();
        let clear = |r: isize, c: isize| {
            r >= 0
                && c >= 0
                && (r as usize) < self.rows
                && (c as usize) < self.cols
                && !self.obstacles[r as usize * self.cols + c as usize]
        };
        let mut spots = Vec::new();
        for r in 0..self.rows as isize {
            for c in 0..self.cols as isize {
                let fits =
                    (-1..self.initial_length as isize).all(|k| clear(r - dr * k, c - dc * k));
                if fits {
                    spots.push((r as usize, c as usize));
                }
            }
        }
        spots
    }

    fn place_food(&mut self) {
        let free = self.cells() - self.obstacle_count - self.body.len();
        if free == 0 {
            self.food = None;
            self.status = Status::Won;
            return;
        }
        let mut k = self.rng.below(free);
        for (i, (&body, &obstacle)) in self.occupied.iter().zip(&self.obstacles).enumerate() {
            if !body && !obstacle {
                if k == 0 {
                    self.food = Some((i / self.cols, i % self.cols));
                    return;
                }
                k -= 1;
            }
        }
    }

    /// One move with a relative action.
    pub fn step(&mut self, action: usize) -> Result<Outcome> {
        if self.status != Status::Playing {
            return Err(Error::EpisodeOver);
        }
        let heading = turned(self.heading, action)?;
        self.heading = heading;
        self.steps += 1;
        let next = match neighbour(self.rows, self.cols, self.head(), heading) {
            None => return Ok(self.die(Death::Wall)),
            Some(cell) if self.occupied[cell.0 * self.cols + cell.1] => {
                return Ok(self.die(Death::Body));
            }
            Some(cell) if self.obstacles[cell.0 * self.cols + cell.1] => {
                return Ok(self.die(Death::Obstacle));
            }
            Some(cell) => cell,
        };
        self.body.push_front(next);
        self.occupied[next.0 * self.cols + next.1] = true;
        if self.food == Some(next) {
            self.steps_since_food = 0;
            self.place_food();
            return Ok(Outcome { ate: true, death: None, won: self.status == Status::Won });
        }
        if let Some(tail) = self.body.pop_back() {
            self.occupied[tail.0 * self.cols + tail.1] = false;
        }
        self.steps_since_food += 1;
        Ok(Outcome::default())
    }

    fn die(&mut self, death: Death) -> Outcome {
        self.status = Status::Dead(death);
        Outcome { ate: false, death: Some(death), won: false }
    }

    /// Board height.
    pub fn rows(&self) -> usize {
        self.rows
    }

    /// Board width.
    pub fn cols(&self) -> usize {
        self.cols
    }

    /// Cells on the board.
    pub fn cells(&self) -> usize {
        self.rows * self.cols
    }

    /// Body length every new game starts with.
    pub fn initial_length(&self) -> usize {
        self.initial_length
    }

    /// The head's cell.
    pub fn head(&self) -> Cell {
        self.body[0]
    }

    /// The tail's cell.
    pub fn tail(&self) -> Cell {
        self.body[self.body.len() - 1]
    }

    /// Head first.
    pub fn body(&self) -> &VecDeque<Cell> {
        &self.body
    }

    /// Body length.
    pub fn len(&self) -> usize {
        self.body.len()
    }

    /// Always false: a game has at least its head.
    pub fn is_empty(&self) -> bool {
        self.body.is_empty()
    }

    /// The way the head faces.
    pub fn heading(&self) -> Heading {
        self.heading
    }

    /// The food's cell; `None` once the board is full.
    pub fn food(&self) -> Option<Cell> {
        self.food
    }

    /// Where the game stands.
    pub fn status(&self) -> Status {
        self.status
    }

    /// Whether the snake died or won.
    pub fn is_over(&self) -> bool {
        self.status != Status::Playing
    }

    /// Moves made this game (the fatal one included).
    pub fn steps(&self) -> usize {
        self.steps
    }

    /// Moves since the last food.
    pub fn steps_since_food(&self) -> usize {
        self.steps_since_food
    }

    /// True where the body is, indexed `row * cols + col`.
    pub fn occupied(&self) -> &[bool] {
        &self.occupied
    }

    /// Whether the body occupies `cell`.
    pub fn is_body(&self, (r, c): Cell) -> bool {
        self.occupied[r * self.cols + c]
    }

    /// Whether `cell` is an obstacle.
    pub fn is_obstacle(&self, (r, c): Cell) -> bool {
        self.obstacles[r * self.cols + c]
    }

    /// Body or obstacle: a head entering it dies.
    pub fn is_blocked(&self, (r, c): Cell) -> bool {
        let i = r * self.cols + c;
        self.occupied[i] || self.obstacles[i]
    }

    /// Cells the body can ever occupy (the board minus its obstacles).
    pub fn capacity(&self) -> usize {
        self.cells() - self.obstacle_count
    }

    /// The cell the head would enter with `action`, if it is on the board.
    pub fn cell_after(&self, action: usize) -> Option<Cell> {
        turned(self.heading, action)
            .ok()
            .and_then(|h| neighbour(self.rows, self.cols, self.head(), h))
    }

    /// Whether `action` kills the snake this step (wall or body).
    pub fn is_fatal(&self, action: usize) -> bool {
        self.cell_after(action).is_none_or(|cell| self.is_blocked(cell))
    }
}
