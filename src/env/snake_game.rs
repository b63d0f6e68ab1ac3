//! Classic Snake (seed 003, section 4.3): a grid board, one food at a time placed by the game's
//! seeded generator on a free cell, a body that grows by one per food, death on the walls and on
//! the body.
//!
//! Rules, exactly:
//! - The head moves one cell per step in its heading, after the action has turned it.
//! - A head that would leave the board dies ([`Death::Wall`]), one that would enter an obstacle
//!   cell dies ([`Death::Obstacle`]; boards have none unless given, the endless mode has many);
//!   a head that would enter a cell the body occupies *before* the move, the tail included, dies
//!   ([`Death::Body`]). The tail does not
//!   get out of the way first: this is the rule of chuyangliu/snake, whose 8×8 records the
//!   leaderboard is compared with, and of the common Pygame versions.
//! - On food the body grows (the tail stays); a new food is drawn uniformly over the free cells.
//!   When no free cell is left the board is full: the game is won.
//! - A dead snake is left where it was before the fatal move.
//!
//! Actions are relative to the heading: [`STRAIGHT`] = 0, [`LEFT`] = 1, [`RIGHT`] = 2. There is no
//! reverse (it would always run into the neck).
//!
//! [`SnakeEnv`] wraps a [`Game`] in the Gymnasium contract. Dying terminates; going
//! `max_steps_per_food` steps without eating truncates (the snake is not dead, it only wasted its
//! budget, so learners bootstrap from there).

use std::collections::VecDeque;
use std::marker::PhantomData;

use serde::{Deserialize, Serialize};

use crate::env::{Env, Step};
use crate::error::{Cell, Error, Result, check_range};
use crate::rng::Rng;
use crate::space::Space;

pub use crate::env::maze::Heading;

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

/// The cell one step from `cell` towards `heading`, if it is on a `rows`×`cols` board.
pub fn neighbour(rows: usize, cols: usize, (r, c): Cell, heading: Heading) -> Option<Cell> {
    let (dr, dc) = heading.delta();
    let (nr, nc) = (r as isize + dr, c as isize + dc);
    (nr >= 0 && nc >= 0 && (nr as usize) < rows && (nc as usize) < cols)
        .then_some((nr as usize, nc as usize))
}

/// The heading of the step from `from` to the adjacent cell `to`.
pub fn heading_between(from: Cell, to: Cell) -> Option<Heading> {
    Heading::ALL.into_iter().find(|h| {
        let (dr, dc) = h.delta();
        from.0 as isize + dr == to.0 as isize && from.1 as isize + dc == to.1 as isize
    })
}

/// What killed the snake.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Death {
    Wall,
    Obstacle,
    Body,
}

/// Where a game stands.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Status {
    Playing,
    Dead(Death),
    /// The body fills the board.
    Won,
}

/// What one move did.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Outcome {
    pub ate: bool,
    pub death: Option<Death>,
    pub won: bool,
}

/// A position given cell by cell (hand-made boards, tests, the page's editor).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GameSpec {
    pub rows: usize,
    pub cols: usize,
    /// Head first, tail last; consecutive cells must be adjacent.
    pub body: Vec<Cell>,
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

fn check_side(rows: usize, cols: usize) -> Result<()> {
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

    pub fn rows(&self) -> usize {
        self.rows
    }

    pub fn cols(&self) -> usize {
        self.cols
    }

    pub fn cells(&self) -> usize {
        self.rows * self.cols
    }

    pub fn initial_length(&self) -> usize {
        self.initial_length
    }

    pub fn head(&self) -> Cell {
        self.body[0]
    }

    pub fn tail(&self) -> Cell {
        self.body[self.body.len() - 1]
    }

    /// Head first.
    pub fn body(&self) -> &VecDeque<Cell> {
        &self.body
    }

    pub fn len(&self) -> usize {
        self.body.len()
    }

    pub fn is_empty(&self) -> bool {
        self.body.is_empty()
    }

    pub fn heading(&self) -> Heading {
        self.heading
    }

    pub fn food(&self) -> Option<Cell> {
        self.food
    }

    pub fn status(&self) -> Status {
        self.status
    }

    pub fn is_over(&self) -> bool {
        self.status != Status::Playing
    }

    /// Moves made this game (the fatal one included).
    pub fn steps(&self) -> usize {
        self.steps
    }

    pub fn steps_since_food(&self) -> usize {
        self.steps_since_food
    }

    /// True where the body is, indexed `row * cols + col`.
    pub fn occupied(&self) -> &[bool] {
        &self.occupied
    }

    pub fn is_body(&self, (r, c): Cell) -> bool {
        self.occupied[r * self.cols + c]
    }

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

/// How observations are encoded.
pub trait Observe {
    type Obs: Clone;
    /// Names the encoding in saved policies: `snake/<name>`.
    const NAME: &'static str;
    fn space(rows: usize, cols: usize) -> Space;
    fn observe(game: &Game) -> Self::Obs;
}

/// Number of distinct 11-bit states.
pub const STATE_COUNT: usize = 1 << 11;

/// The usual 11-bit state, as one integer `Σ bit_i << i`:
/// - bit 0, 1, 2: danger straight, left, right (that action kills the snake this step: wall,
///   obstacle or body);
/// - bits 3–6: heading up, right, down, left (one-hot);
/// - bits 7–10: food left (smaller column), right, up (smaller row), down of the head.
///
/// The food bits are all 0 once the board is full.
pub fn state_bits(game: &Game) -> usize {
    let mut s = 0;
    for (bit, action) in [STRAIGHT, LEFT, RIGHT].into_iter().enumerate() {
        s |= (game.is_fatal(action) as usize) << bit;
    }
    s |= 1 << (3 + game.heading().index());
    if let Some((fr, fc)) = game.food() {
        let (hr, hc) = game.head();
        s |= ((fc < hc) as usize) << 7
            | ((fc > hc) as usize) << 8
            | ((fr < hr) as usize) << 9
            | ((fr > hr) as usize) << 10;
    }
    s
}

/// The 11-bit state as a discrete observation (tabular learners).
#[derive(Clone, Copy, Debug, Default)]
pub struct StateBits;

impl Observe for StateBits {
    type Obs = usize;
    const NAME: &'static str = "state-bits";
    fn space(_: usize, _: usize) -> Space {
        Space::Discrete { n: STATE_COUNT }
    }
    fn observe(game: &Game) -> usize {
        state_bits(game)
    }
}

fn unit_box(n: usize) -> Space {
    Space::Box { low: vec![0.0; n], high: vec![1.0; n] }
}

/// The 11 bits of [`state_bits`] as floats, bit 0 first (networks).
#[derive(Clone, Copy, Debug, Default)]
pub struct StateFeatures;

impl Observe for StateFeatures {
    type Obs = Vec<f32>;
    const NAME: &'static str = "state-features";
    fn space(_: usize, _: usize) -> Space {
        unit_box(11)
    }
    fn observe(game: &Game) -> Vec<f32> {
        let s = state_bits(game);
        (0..11).map(|i| ((s >> i) & 1) as f32).collect()
    }
}

/// The whole board for a network: three `rows × cols` planes, row-major, one after the other,
/// then the heading one-hot (up, right, down, left): length `3·rows·cols + 4`.
/// - plane 0: 1 at the head;
/// - plane 1: the body without the head, `1 − i / len` for the i-th cell from the head, so the
///   neck is brightest and the order of the body can be read;
/// - plane 2: 1 at the food.
#[derive(Clone, Copy, Debug, Default)]
pub struct GridPlanes;

impl Observe for GridPlanes {
    type Obs = Vec<f32>;
    const NAME: &'static str = "grid";
    fn space(rows: usize, cols: usize) -> Space {
        unit_box(3 * rows * cols + 4)
    }
    fn observe(game: &Game) -> Vec<f32> {
        let (cols, plane) = (game.cols(), game.cells());
        let mut obs = vec![0.0; 3 * plane + 4];
        let len = game.len() as f32;
        for (i, &(r, c)) in game.body().iter().enumerate() {
            if i == 0 {
                obs[r * cols + c] = 1.0;
            } else {
                obs[plane + r * cols + c] = 1.0 - i as f32 / len;
            }
        }
        if let Some((r, c)) = game.food() {
            obs[2 * plane + r * cols + c] = 1.0;
        }
        obs[3 * plane + game.heading().index()] = 1.0;
        obs
    }
}

/// Rewards (the usual ones of the Pygame versions).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SnakeRewards {
    /// For the step that eats. Default 10.
    pub food: f64,
    /// For the fatal step. Default −10.
    pub death: f64,
    /// For every other step. Default 0.
    pub step: f64,
}

impl Default for SnakeRewards {
    fn default() -> Self {
        SnakeRewards { food: 10.0, death: -10.0, step: 0.0 }
    }
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SnakeConfig {
    /// Board height. Default 10.
    pub rows: usize,
    /// Board width. Default 10.
    pub cols: usize,
    /// Body length at the start. Default 2 (as chuyangliu/snake).
    pub initial_length: usize,
    /// Steps without food before the episode is truncated. Default `None`: 4 × rows × cols.
    pub max_steps_per_food: Option<usize>,
    /// Default [`SnakeRewards::default`].
    pub rewards: SnakeRewards,
}

impl Default for SnakeConfig {
    fn default() -> Self {
        SnakeConfig {
            rows: 10,
            cols: 10,
            initial_length: 2,
            max_steps_per_food: None,
            rewards: SnakeRewards::default(),
        }
    }
}

impl SnakeConfig {
    /// A square board of side `n`, other fields default.
    pub fn square(n: usize) -> Self {
        SnakeConfig { rows: n, cols: n, ..Self::default() }
    }

    pub fn hunger_limit(&self) -> usize {
        self.max_steps_per_food.unwrap_or(4 * self.rows * self.cols)
    }

    pub fn validate(&self) -> Result<()> {
        check_side(self.rows, self.cols)?;
        if self.initial_length == 0 || self.initial_length + 1 > self.rows.min(self.cols) {
            return Err(Error::config(
                "initial_length",
                format!("must be in 1..={}", self.rows.min(self.cols) - 1),
            ));
        }
        if self.max_steps_per_food == Some(0) {
            return Err(Error::config("max_steps_per_food", "must be at least 1"));
        }
        for (field, v) in [
            ("rewards.food", self.rewards.food),
            ("rewards.death", self.rewards.death),
            ("rewards.step", self.rewards.step),
        ] {
            check_range(field, v, -1e6, 1e6)?;
        }
        Ok(())
    }

    /// A fresh game with these rules.
    pub fn game(&self, seed: u64) -> Result<Game> {
        self.validate()?;
        Game::new(self.rows, self.cols, self.initial_length, seed)
    }
}

/// Snake with Gymnasium's contract, observed through `O`.
#[derive(Clone, Debug)]
pub struct SnakeEnv<O: Observe = StateBits> {
    config: SnakeConfig,
    game: Game,
    done: bool,
    observe: PhantomData<O>,
}

impl<O: Observe> SnakeEnv<O> {
    /// `seed` seeds the game's generator; `reset(None)` continues its stream.
    pub fn new(config: SnakeConfig, seed: u64) -> Result<Self> {
        let game = config.game(seed)?;
        Ok(SnakeEnv { config, game, done: true, observe: PhantomData })
    }

    pub fn config(&self) -> &SnakeConfig {
        &self.config
    }

    pub fn game(&self) -> &Game {
        &self.game
    }

    /// The task name saved policies carry, e.g. `snake/state-bits`.
    pub fn task_name(&self) -> String {
        format!("snake/{}", O::NAME)
    }

    /// Starts from a given position (tests, the editor); the next foods come from `seed`.
    pub fn reset_to(&mut self, spec: &GameSpec, seed: u64) -> Result<O::Obs> {
        self.game = Game::from_spec(spec, seed)?;
        self.done = self.game.is_over();
        Ok(O::observe(&self.game))
    }
}

impl<O: Observe> Env for SnakeEnv<O> {
    type Obs = O::Obs;
    type Action = usize;

    fn observation_space(&self) -> Space {
        O::space(self.config.rows, self.config.cols)
    }

    fn action_space(&self) -> Space {
        Space::Discrete { n: 3 }
    }

    fn reset(&mut self, seed: Option<u64>) -> O::Obs {
        if let Some(seed) = seed {
            self.game.reseed(seed);
        }
        self.game.restart();
        self.done = false;
        O::observe(&self.game)
    }

    fn step(&mut self, action: &usize) -> Result<Step<O::Obs>> {
        if self.done {
            return Err(Error::EpisodeOver);
        }
        let outcome = self.game.step(*action)?;
        let rewards = &self.config.rewards;
        let reward = if outcome.death.is_some() {
            rewards.death
        } else if outcome.ate {
            rewards.food
        } else {
            rewards.step
        };
        let terminated = self.game.is_over();
        let truncated = !terminated && self.game.steps_since_food() >= self.config.hunger_limit();
        self.done = terminated || truncated;
        Ok(Step { obs: O::observe(&self.game), reward, terminated, truncated })
    }
}
