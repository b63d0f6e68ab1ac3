//! Either Snake map behind one environment: the bounded board ([`SnakeEnv`]) or the
//! never-ending map ([`EndlessEnv`]). Both are observed as the 11-bit state and both show agents a
//! [`Game`], so learners, planners, the leaderboard and the race run the same code on either.
//!
//! Board layout ([`MapEnv::write_layout`]), `u16`s, for renderers:
//! - header, [`LAYOUT_HEADER`] = 8 values: `rows, cols, length, heading (0 up, 1 right, 2 down,
//!   3 left), end (0 playing, 1 full board, 2 wall, 3 obstacle, 4 body, 5 starved, 6 out of time;
//!   see [`End::code`]), steps % 65536, steps / 65536, steps since food (capped at 65535)`;
//! - then `rows × cols` cells, row-major: 0 empty, 1 food (the charger in the endless map,
//!   projected onto the window's edge when it is beyond), 2 obstacle, `3 + i` the i-th body cell
//!   from the head (3 is the head, `3 + length − 1` the tail).
//!
//! For the endless map the board is the window around the head.

use std::borrow::Cow;

use serde::{Deserialize, Serialize};

use super::{
    Death, Game, GridPlanes, Observe, SafeMoves, SnakeConfig, SnakeEnv, StateBits, StateFeatures,
    Status,
};
use super::{EndlessConfig, EndlessEnv};
use crate::env::{Env, Step};
use crate::error::Result;
use crate::rng::Rng;
use crate::space::Space;

/// `u16`s before the cells in a board layout.
pub const LAYOUT_HEADER: usize = 8;

/// Which map, with its settings.
#[cfg_attr(feature = "ts", derive(specta::Type))]
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase", deny_unknown_fields)]
pub enum MapConfig {
    /// A bounded board.
    Board(SnakeConfig),
    /// The never-ending map.
    Endless(EndlessConfig),
}

impl Default for MapConfig {
    fn default() -> Self {
        MapConfig::Board(SnakeConfig::default())
    }
}

impl MapConfig {
    /// Checks the chosen map's settings.
    pub fn validate(&self) -> Result<()> {
        match self {
            MapConfig::Board(c) => c.validate(),
            MapConfig::Endless(c) => c.validate(),
        }
    }

    /// The size of the board agents see: the board, or the endless map's window. Planners are
    /// built for it.
    pub fn view_config(&self) -> SnakeConfig {
        match self {
            MapConfig::Board(c) => c.clone(),
            MapConfig::Endless(c) => SnakeConfig::square(c.side()),
        }
    }

    /// A short human name, e.g. `10x10 board`.
    pub fn name(&self) -> String {
        match self {
            MapConfig::Board(c) => format!("{}x{} board", c.rows, c.cols),
            MapConfig::Endless(c) => format!("endless map, {0}x{0} window", c.side()),
        }
    }
}

/// How a game ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum End {
    /// The body filled the board.
    Won,
    /// Hit a wall, an obstacle or the body.
    Died(Death),
    /// Went too long without food (truncated).
    Starved,
    /// Reached the endless map's total step limit (truncated).
    TimeUp,
}

impl End {
    /// What each [`End::code`] means, by code, as the page says it.
    pub const LABELS: [&'static str; 7] = [
        "alive",
        "won — board full",
        "dead: wall",
        "dead: obstacle",
        "dead: own body",
        "starved",
        "out of time",
    ];

    /// In the board layout: 0 still playing, 1 won, 2 hit a wall, 3 hit an obstacle, 4 hit the
    /// body, 5 starved, 6 out of time.
    pub fn code(end: Option<End>) -> u16 {
        match end {
            None => 0,
            Some(End::Won) => 1,
            Some(End::Died(Death::Wall)) => 2,
            Some(End::Died(Death::Obstacle)) => 3,
            Some(End::Died(Death::Body)) => 4,
            Some(End::Starved) => 5,
            Some(End::TimeUp) => 6,
        }
    }
}

/// One finished game.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct GameResult {
    /// Final body length.
    pub length: usize,
    /// Moves made.
    pub steps: usize,
    /// How it ended.
    pub end: End,
}

/// A Snake map observed as the 11-bit state: the board or the endless map.
#[derive(Clone, Debug)]
pub enum MapEnv {
    /// A bounded board.
    Board(SnakeEnv<StateBits>),
    /// The never-ending map.
    Endless(EndlessEnv),
}

impl MapEnv {
    /// The map env for `map`, its generator seeded with `seed`.
    pub fn new(map: &MapConfig, seed: u64) -> Result<MapEnv> {
        Ok(match map {
            MapConfig::Board(c) => MapEnv::Board(SnakeEnv::new(c.clone(), seed)?),
            MapConfig::Endless(c) => MapEnv::Endless(EndlessEnv::new(c.clone(), seed)?),
        })
    }

    /// The generator the next game starts from, for a lab snapshot between episodes.
    pub fn rng(&self) -> &Rng {
        match self {
            MapEnv::Board(env) => env.rng(),
            MapEnv::Endless(env) => env.rng(),
        }
    }

    /// Puts back a generator [`MapEnv::rng`] gave.
    pub fn set_rng(&mut self, rng: Rng) {
        match self {
            MapEnv::Board(env) => env.set_rng(rng),
            MapEnv::Endless(env) => env.set_rng(rng),
        }
    }

    /// What agents see.
    pub fn view(&self) -> Cow<'_, Game> {
        match self {
            MapEnv::Board(env) => Cow::Borrowed(env.game()),
            MapEnv::Endless(env) => Cow::Owned(env.view()),
        }
    }

    /// Body length.
    pub fn length(&self) -> usize {
        match self {
            MapEnv::Board(env) => env.game().len(),
            MapEnv::Endless(env) => env.body().len(),
        }
    }

    /// Moves made in the running game.
    pub fn steps(&self) -> usize {
        match self {
            MapEnv::Board(env) => env.game().steps(),
            MapEnv::Endless(env) => env.steps(),
        }
    }

    fn steps_since_food(&self) -> usize {
        match self {
            MapEnv::Board(env) => env.game().steps_since_food(),
            MapEnv::Endless(env) => env.steps_since_charge(),
        }
    }

    /// How the running game ended, if it has; `truncated` is what its last step said.
    pub fn end(&self, truncated: bool) -> Option<End> {
        let death = match self {
            MapEnv::Board(env) => match env.game().status() {
                Status::Won => return Some(End::Won),
                Status::Dead(death) => Some(death),
                Status::Playing => None,
            },
            MapEnv::Endless(env) => env.death(),
        };
        let cut = match self {
            MapEnv::Endless(env)
                if env.steps_since_charge() < env.config().max_steps_per_charge =>
            {
                End::TimeUp
            }
            _ => End::Starved,
        };
        death.map(End::Died).or(truncated.then_some(cut))
    }

    /// `u16`s one board takes in the layout.
    pub fn layout_len(&self) -> usize {
        let view = self.view();
        LAYOUT_HEADER + view.cells()
    }

    /// Appends this board's layout (see the module docs); `end` as from [`MapEnv::end`].
    pub fn write_layout(&self, end: Option<End>, out: &mut Vec<u16>) {
        let view = self.view();
        let steps = self.steps();
        out.extend_from_slice(&[
            view.rows() as u16,
            view.cols() as u16,
            self.length().min(u16::MAX as usize) as u16,
            view.heading().index() as u16,
            End::code(end),
            (steps % 65536) as u16,
            (steps / 65536).min(u16::MAX as usize) as u16,
            self.steps_since_food().min(u16::MAX as usize) as u16,
        ]);
        let start = out.len();
        out.resize(start + view.cells(), 0);
        let cols = view.cols();
        for i in 0..view.cells() {
            if view.is_obstacle((i / cols, i % cols)) {
                out[start + i] = 2;
            }
        }
        if let Some((r, c)) = view.food() {
            out[start + r * cols + c] = 1;
        }
        for (k, &(r, c)) in view.body().iter().enumerate() {
            out[start + r * cols + c] = (3 + k).min(u16::MAX as usize) as u16;
        }
    }
}

impl Env for MapEnv {
    type Obs = usize;
    type Action = usize;

    fn observation_space(&self) -> Space {
        match self {
            MapEnv::Board(env) => env.observation_space(),
            MapEnv::Endless(env) => env.observation_space(),
        }
    }

    fn action_space(&self) -> Space {
        Space::Discrete { n: 3 }
    }

    fn reset(&mut self, seed: Option<u64>) -> usize {
        match self {
            MapEnv::Board(env) => env.reset(seed),
            MapEnv::Endless(env) => env.reset(seed),
        }
    }

    fn step(&mut self, action: &usize) -> Result<Step<usize>> {
        match self {
            MapEnv::Board(env) => env.step(action),
            MapEnv::Endless(env) => env.step(action),
        }
    }
}

/// Float observations for networks, from the view agents see.
#[cfg_attr(feature = "ts", derive(specta::Type))]
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Features {
    /// The 11-bit state as 11 floats ([`StateFeatures`]). The default.
    #[default]
    StateFeatures,
    /// The whole board (or window) as planes ([`GridPlanes`]).
    Grid,
    /// Each move's outlook one move ahead, the heading and the food's direction ([`SafeMoves`]).
    SafeMoves,
}

impl Features {
    /// Every feature set, the default first: what a page offers.
    pub const ALL: [Features; 3] = [Features::StateFeatures, Features::Grid, Features::SafeMoves];

    /// What the page calls it, in its menu of what DQN observes.
    pub fn label(self) -> &'static str {
        match self {
            Features::StateFeatures => "11 state features",
            Features::Grid => "the full grid",
            Features::SafeMoves => "each move’s outlook (safe moves)",
        }
    }

    /// The name saved policies carry.
    pub fn name(self) -> &'static str {
        match self {
            Features::StateFeatures => StateFeatures::NAME,
            Features::Grid => GridPlanes::NAME,
            Features::SafeMoves => SafeMoves::NAME,
        }
    }

    /// The features of `game`.
    pub fn encode(self, game: &Game) -> Vec<f32> {
        match self {
            Features::StateFeatures => StateFeatures::observe(game),
            Features::Grid => GridPlanes::observe(game),
            Features::SafeMoves => SafeMoves::observe(game),
        }
    }

    /// The observation space on a `rows`×`cols` view.
    pub fn space(self, rows: usize, cols: usize) -> Space {
        match self {
            Features::StateFeatures => StateFeatures::space(rows, cols),
            Features::Grid => GridPlanes::space(rows, cols),
            Features::SafeMoves => SafeMoves::space(rows, cols),
        }
    }
}

/// A map env observed as [`Features`].
#[derive(Clone, Debug)]
pub struct Featured {
    /// The map underneath.
    pub map_env: MapEnv,
    /// How its view is encoded.
    pub features: Features,
}

impl Env for Featured {
    type Obs = Vec<f32>;
    type Action = usize;

    fn observation_space(&self) -> Space {
        let view = self.map_env.view();
        self.features.space(view.rows(), view.cols())
    }

    fn action_space(&self) -> Space {
        Space::Discrete { n: 3 }
    }

    fn reset(&mut self, seed: Option<u64>) -> Vec<f32> {
        self.map_env.reset(seed);
        self.features.encode(&self.map_env.view())
    }

    fn step(&mut self, action: &usize) -> Result<Step<Vec<f32>>> {
        let step = self.map_env.step(action)?;
        Ok(Step {
            obs: self.features.encode(&self.map_env.view()),
            reward: step.reward,
            terminated: step.terminated,
            truncated: step.truncated,
        })
    }
}
