//! The never-ending Snake map of \[4\] (section 4.4.1): an unbounded world whose cells
//! are generated only when they first come into the observation window around the head, so new
//! obstacles appear at the window's edges as the snake travels. The target is a charging point
//! placed some distance away (often beyond the window, where GPS would say where it is); reaching
//! it scores, grows the body by one and places the next one.
//!
//! Generation is seeded and order-fixed: the first window row by row, then after each move the
//! new edge cells in row-major order. A cell, once generated, keeps its state, so coming back
//! shows the same map. Death on an obstacle or on the body (same rule as [`super`]:
//! the tail does not move out of the way first); going `max_steps_per_charge` steps without
//! charging, or `max_steps` steps in all, truncates.
//!
//! Agents see the world through [`EndlessEnv::view`], the window as an ordinary [`Game`] with
//! the head in the middle, so the planners and the 11-bit state work unchanged: obstacles and
//! body cells outside the head's unbroken run of body are obstacles of the view, and the charger
//! is the view's food — where it is, if inside the window, else at the window's free cell
//! nearest to it.

use std::collections::{BTreeMap, BTreeSet, VecDeque};

use serde::{Deserialize, Serialize};

use super::{Death, Game, GameSpec, STATE_COUNT, SnakeRewards, state_bits, turned};
use crate::env::{Env, Step};
use crate::error::{Error, Result, check_range};
use crate::grid::Heading;
use crate::rng::Rng;
use crate::space::Space;

/// A world cell `(row, col)`; rows grow downwards.
pub type WorldCell = (i64, i64);

/// The endless map: window, obstacles, chargers, limits and rewards.
#[cfg_attr(feature = "ts", derive(specta::Type))]
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct EndlessConfig {
    /// The window is `2·radius + 1` cells square, centred on the head. Default 5 (11×11).
    pub view_radius: usize,
    /// Chance that a newly generated cell is an obstacle. Default 0.12.
    pub obstacle_density: f64,
    /// Manhattan distance from the head to a new charging point, at least. Default 6.
    pub charger_min_distance: usize,
    /// And at most. Default 14 (beyond the default window's corner distance of 10).
    pub charger_max_distance: usize,
    /// Body length at the start. Default 2.
    pub initial_length: usize,
    /// Steps without charging before the episode is truncated. Default 200.
    pub max_steps_per_charge: usize,
    /// Steps in all before the episode is truncated, so that a snake that never fails still
    /// finishes its game. Default 5000 (chuyangliu/snake's benchmark limit).
    pub max_steps: usize,
    /// `food` is paid for reaching a charger. Default [`SnakeRewards::default`].
    pub rewards: SnakeRewards,
}

impl Default for EndlessConfig {
    fn default() -> Self {
        EndlessConfig {
            view_radius: 5,
            obstacle_density: 0.12,
            charger_min_distance: 6,
            charger_max_distance: 14,
            initial_length: 2,
            max_steps_per_charge: 200,
            max_steps: 5000,
            rewards: SnakeRewards::default(),
        }
    }
}

impl EndlessConfig {
    /// Checks every field (radius 1..=31, density ≤ 0.5, charger distances ordered, limits ≥ 1,
    /// finite rewards).
    pub fn validate(&self) -> Result<()> {
        if !(1..=31).contains(&self.view_radius) {
            return Err(Error::config(
                "view_radius",
                format!("must be in 1..=31, got {}", self.view_radius),
            ));
        }
        check_range("obstacle_density", self.obstacle_density, 0.0, 0.5)?;
        if self.charger_min_distance == 0
            || self.charger_min_distance > self.charger_max_distance
            || self.charger_max_distance > 1000
        {
            return Err(Error::config(
                "charger_min_distance/charger_max_distance",
                format!(
                    "need 1 <= min <= max <= 1000, got {}..={}",
                    self.charger_min_distance, self.charger_max_distance
                ),
            ));
        }
        if self.initial_length == 0 || self.initial_length > self.view_radius + 1 {
            return Err(Error::config(
                "initial_length",
                format!("must be in 1..={} (inside the window)", self.view_radius + 1),
            ));
        }
        if self.max_steps_per_charge == 0 {
            return Err(Error::config("max_steps_per_charge", "must be at least 1"));
        }
        if self.max_steps == 0 {
            return Err(Error::config("max_steps", "must be at least 1"));
        }
        self.rewards.validate()
    }

    /// Side of the square window, cells.
    pub fn side(&self) -> usize {
        2 * self.view_radius + 1
    }
}

/// The never-ending map, observed as the 11-bit state of its window.
#[derive(Clone, Debug)]
pub struct EndlessEnv {
    config: EndlessConfig,
    rng: Rng,
    /// Generated cells: true for an obstacle.
    world: BTreeMap<WorldCell, bool>,
    body: VecDeque<WorldCell>,
    occupied: BTreeSet<WorldCell>,
    heading: Heading,
    charger: WorldCell,
    death: Option<Death>,
    steps: usize,
    steps_since_charge: usize,
    charges: usize,
    done: bool,
}

fn offset(cell: WorldCell, heading: Heading, k: i64) -> WorldCell {
    let (dr, dc) = heading.delta();
    (cell.0 + dr as i64 * k, cell.1 + dc as i64 * k)
}

impl EndlessEnv {
    /// A new world, its generator seeded with `seed`; `reset` starts the first game.
    pub fn new(config: EndlessConfig, seed: u64) -> Result<EndlessEnv> {
        config.validate()?;
        let mut env = EndlessEnv {
            config,
            rng: Rng::seed(seed),
            world: BTreeMap::new(),
            body: VecDeque::new(),
            occupied: BTreeSet::new(),
            heading: Heading::Right,
            charger: (0, 0),
            death: None,
            steps: 0,
            steps_since_charge: 0,
            charges: 0,
            done: true,
        };
        env.restart();
        Ok(env)
    }

    /// The settings it was built with.
    pub fn config(&self) -> &EndlessConfig {
        &self.config
    }

    /// The head's world cell.
    pub fn head(&self) -> WorldCell {
        self.body[0]
    }

    /// Head first.
    pub fn body(&self) -> &VecDeque<WorldCell> {
        &self.body
    }

    /// The way the head faces.
    pub fn heading(&self) -> Heading {
        self.heading
    }

    /// The current charging point's world cell.
    pub fn charger(&self) -> WorldCell {
        self.charger
    }

    /// Chargers reached this episode.
    pub fn charges(&self) -> usize {
        self.charges
    }

    /// Moves made in the running game.
    pub fn steps(&self) -> usize {
        self.steps
    }

    /// Moves since the last charge.
    pub fn steps_since_charge(&self) -> usize {
        self.steps_since_charge
    }

    /// What killed the snake, if it died.
    pub fn death(&self) -> Option<Death> {
        self.death
    }

    /// The generator the next game's world is drawn from, for a lab snapshot between episodes
    /// (a reset clears the world and draws it anew).
    pub fn rng(&self) -> &Rng {
        &self.rng
    }

    /// Puts back a generator [`EndlessEnv::rng`] gave.
    pub fn set_rng(&mut self, rng: Rng) {
        self.rng = rng;
    }

    /// Cells generated so far (the map grows as the snake explores).
    pub fn generated(&self) -> usize {
        self.world.len()
    }

    /// `Some(true)` for an obstacle, `None` where nothing has been generated yet.
    pub fn cell(&self, cell: WorldCell) -> Option<bool> {
        self.world.get(&cell).copied()
    }

    fn restart(&mut self) {
        self.world.clear();
        self.body.clear();
        self.occupied.clear();
        self.heading = Heading::from_index(self.rng.below(4));
        for k in 0..self.config.initial_length as i64 {
            let cell = offset((0, 0), self.heading, -k);
            self.body.push_back(cell);
            self.occupied.insert(cell);
        }
        // The start's surroundings stay clear, so the first move is never forced into a wall.
        for dr in -1..=1 {
            for dc in -1..=1 {
                self.world.insert((dr, dc), false);
            }
        }
        for &cell in &self.body {
            self.world.insert(cell, false);
        }
        self.charger = self.draw_charger();
        let r = self.config.view_radius as i64;
        for row in -r..=r {
            for col in -r..=r {
                self.generate((row, col));
            }
        }
        self.death = None;
        self.steps = 0;
        self.steps_since_charge = 0;
        self.charges = 0;
        self.done = false;
    }

    fn generate(&mut self, cell: WorldCell) {
        if self.world.contains_key(&cell) {
            return;
        }
        let obstacle = self.rng.chance(self.config.obstacle_density) && cell != self.charger;
        self.world.insert(cell, obstacle);
    }

    /// A point at a random Manhattan distance in the configured range, off the body; an obstacle
    /// already generated there is removed.
    fn draw_charger(&mut self) -> WorldCell {
        let (lo, hi) = (self.config.charger_min_distance, self.config.charger_max_distance);
        let head = self.head();
        let mut cell = head;
        for _ in 0..64 {
            let d = (lo + self.rng.below(hi - lo + 1)) as i64;
            let dc = self.rng.below(2 * d as usize + 1) as i64 - d;
            let dr = if self.rng.chance(0.5) { d - dc.abs() } else { dc.abs() - d };
            cell = (head.0 + dr, head.1 + dc);
            if !self.occupied.contains(&cell) {
                break;
            }
        }
        if let Some(obstacle) = self.world.get_mut(&cell) {
            *obstacle = false;
        }
        cell
    }

    /// Generates the window's edge that a move towards `heading` brought into view.
    fn reveal_edge(&mut self, heading: Heading) {
        let (head, r) = (self.head(), self.config.view_radius as i64);
        let (dr, dc) = heading.delta();
        let mut edge: Vec<WorldCell> = if dr != 0 {
            let row = head.0 + dr as i64 * r;
            (-r..=r).map(|k| (row, head.1 + k)).collect()
        } else {
            let col = head.1 + dc as i64 * r;
            (-r..=r).map(|k| (head.0 + k, col)).collect()
        };
        edge.sort();
        for cell in edge {
            self.generate(cell);
        }
    }

    fn blocked(&self, cell: WorldCell) -> Option<Death> {
        if self.occupied.contains(&cell) {
            Some(Death::Body)
        } else if self.world.get(&cell).copied().unwrap_or(false) {
            Some(Death::Obstacle)
        } else {
            None
        }
    }

    /// The window as a board, head in the middle (see the module docs).
    pub fn view(&self) -> Game {
        let r = self.config.view_radius as i64;
        let side = self.config.side();
        let head = self.head();
        let to_view = |(wr, wc): WorldCell| -> Option<(usize, usize)> {
            let (vr, vc) = (wr - head.0 + r, wc - head.1 + r);
            (vr >= 0 && vc >= 0 && vr < side as i64 && vc < side as i64)
                .then_some((vr as usize, vc as usize))
        };
        let mut body = Vec::new();
        for &cell in &self.body {
            match to_view(cell) {
                Some(v) => body.push(v),
                None => break,
            }
        }
        let mut blocked = vec![false; side * side];
        let mut obstacles = Vec::new();
        for vr in 0..side {
            for vc in 0..side {
                let world = (head.0 + vr as i64 - r, head.1 + vc as i64 - r);
                let wall = self.world.get(&world).copied().unwrap_or(false);
                let stray_body = self.occupied.contains(&world) && !body.contains(&(vr, vc));
                if wall || stray_body {
                    obstacles.push((vr, vc));
                    blocked[vr * side + vc] = true;
                }
            }
        }
        for &(br, bc) in &body {
            blocked[br * side + bc] = true;
        }
        let clamp = |v: i64| v.clamp(0, side as i64 - 1) as usize;
        let aim = (clamp(self.charger.0 - head.0 + r), clamp(self.charger.1 - head.1 + r));
        let target = (self.charger.0 - head.0 + r, self.charger.1 - head.1 + r);
        let food = if !blocked[aim.0 * side + aim.1] {
            Some(aim)
        } else {
            (0..side * side)
                .filter(|&i| !blocked[i])
                .min_by_key(|&i| {
                    ((i / side) as i64 - target.0).abs() + ((i % side) as i64 - target.1).abs()
                })
                .map(|i| (i / side, i % side))
        };
        let spec =
            GameSpec { rows: side, cols: side, body, heading: self.heading, food, obstacles };
        // Valid by construction: the body run is contiguous and starts at the centre, obstacles
        // and stray body cells are off it, and the food is a free cell, or absent only when no
        // cell is free (a full board).
        Game::from_spec(&spec, 0)
            .unwrap_or_else(|e| unreachable!("endless view is inconsistent: {e}"))
    }
}

impl Env for EndlessEnv {
    type Obs = usize;
    type Action = usize;

    fn observation_space(&self) -> Space {
        Space::Discrete { n: STATE_COUNT }
    }

    fn action_space(&self) -> Space {
        Space::Discrete { n: 3 }
    }

    fn reset(&mut self, seed: Option<u64>) -> usize {
        if let Some(seed) = seed {
            self.rng = Rng::seed(seed);
        }
        self.restart();
        state_bits(&self.view())
    }

    fn step(&mut self, action: &usize) -> Result<Step<usize>> {
        if self.done {
            return Err(Error::EpisodeOver);
        }
        self.heading = turned(self.heading, *action)?;
        self.steps += 1;
        let next = offset(self.head(), self.heading, 1);
        let rewards = self.config.rewards.clone();
        if let Some(death) = self.blocked(next) {
            self.death = Some(death);
            self.done = true;
            return Ok(Step {
                obs: state_bits(&self.view()),
                reward: rewards.death,
                terminated: true,
                truncated: false,
            });
        }
        self.body.push_front(next);
        self.occupied.insert(next);
        let reward = if next == self.charger {
            self.charges += 1;
            self.steps_since_charge = 0;
            self.charger = self.draw_charger();
            rewards.food
        } else {
            if let Some(tail) = self.body.pop_back() {
                self.occupied.remove(&tail);
            }
            self.steps_since_charge += 1;
            rewards.step
        };
        self.reveal_edge(self.heading);
        let truncated = self.steps_since_charge >= self.config.max_steps_per_charge
            || self.steps >= self.config.max_steps;
        self.done = truncated;
        Ok(Step { obs: state_bits(&self.view()), reward, terminated: false, truncated })
    }
}
