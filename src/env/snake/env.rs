//! [`SnakeEnv`]: a [`Game`] behind Gymnasium's contract, with its board size, hunger limit and
//! rewards ([`SnakeConfig`]).

use std::marker::PhantomData;

use serde::{Deserialize, Serialize};

use super::observe::{Observe, StateBits};
use super::rules::{Game, GameSpec, check_side};
use crate::env::{Env, Step};
use crate::error::{Error, Result, check_range};
use crate::rng::Rng;
use crate::space::Space;

/// Rewards (the usual ones of the Pygame versions).
#[cfg_attr(feature = "ts", derive(specta::Type))]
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

impl SnakeRewards {
    /// Every reward finite and within ±10⁶.
    pub fn validate(&self) -> Result<()> {
        for (field, v) in [
            ("rewards.food", self.food),
            ("rewards.death", self.death),
            ("rewards.step", self.step),
        ] {
            check_range(field, v, -1e6, 1e6)?;
        }
        Ok(())
    }
}

/// The board and the rules of one Snake environment.
#[cfg_attr(feature = "ts", derive(specta::Type))]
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

    /// Steps without food after which an episode is truncated.
    pub fn hunger_limit(&self) -> usize {
        self.max_steps_per_food.unwrap_or(4 * self.rows * self.cols)
    }

    /// Checks the board size, the initial length, the hunger limit and the rewards.
    pub fn validate(&self) -> Result<()> {
        check_side(self.rows, self.cols)?;
        if self.initial_length == 0 || self.initial_length >= self.rows.min(self.cols) {
            return Err(Error::config(
                "initial_length",
                format!("must be in 1..={}", self.rows.min(self.cols) - 1),
            ));
        }
        if self.max_steps_per_food == Some(0) {
            return Err(Error::config("max_steps_per_food", "must be at least 1"));
        }
        self.rewards.validate()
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

    /// The settings it was built with.
    pub fn config(&self) -> &SnakeConfig {
        &self.config
    }

    /// The running game.
    pub fn game(&self) -> &Game {
        &self.game
    }

    /// The game's generator (see [`Game::rng`]), for a lab snapshot between episodes.
    pub fn rng(&self) -> &Rng {
        self.game.rng()
    }

    /// Puts back a generator [`SnakeEnv::rng`] gave.
    pub fn set_rng(&mut self, rng: Rng) {
        self.game.set_rng(rng);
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
