//! A person in the Snake game's race: a board of their own, [`PLAYER`] (`you`), first in the
//! race, on the round's seed beside the agents' boards and in the same [`MapEnv`], so every
//! rule, piece of food and end is the env's. Their finished rounds enter the race's standings
//! and the round's results ([`SnakeGameLab::last_round`], race.rs) like an agent's.
//!
//! How a person fits the race's clock: **the race waits for their move**. While their game in
//! the round runs, the race ticks only when they move ([`SnakeGameLab::race_move`]: their move
//! and one move of every other live board), and [`SnakeGameLab::race_step`] makes no tick.
//! Once their game has ended the race runs on at its own clock until the round is over. Why
//! not "you move at the race's tick with the heading you pressed last": the race's speeds go to
//! 1,000 ticks per second, where a person's result would measure their reaction time, not their
//! play; a tick per move is the hand game's rule too (`www/tasks/play.js`), it plays as well by
//! taps on a phone as by keys, or with a screen reader, and the same keys give the same game.

use super::{Board, RaceAdvance, Racer, SnakeGameLab};
use crate::env::snake::{MapEnv, action_towards};
use crate::error::{Error, Result};
use crate::grid::Heading;

/// The name of a person's race board, in the racers, standings and results.
pub const PLAYER: &str = "you";

fn is_person(board: &Board) -> bool {
    matches!(board.racer, Racer::Person(_))
}

impl SnakeGameLab {
    /// Whether a person races ([`SnakeGameLab::race_join`]).
    pub fn has_player(&self) -> bool {
        self.boards.iter().any(is_person)
    }

    /// Puts a person's board ([`PLAYER`]) first in the race and starts the running round over
    /// on its seed, so that everyone starts together. Already in: nothing changes.
    pub fn race_join(&mut self) -> Result<()> {
        if self.has_player() {
            return Ok(());
        }
        let board = Board {
            name: PLAYER,
            racer: Racer::Person(None),
            map_env: MapEnv::new(&self.config.map, self.race_seed)?,
            end: None,
            results: Vec::new(),
        };
        self.boards.insert(0, board);
        self.race_reset(None);
        Ok(())
    }

    /// Takes the person's board out of the race, with its finished rounds; when every other
    /// board's game has ended, the round is scored now. Returns whether they were in.
    pub fn race_leave(&mut self) -> bool {
        let before = self.boards.len();
        self.boards.retain(|b| !is_person(b));
        let left = self.boards.len() < before;
        if left {
            self.finish_round_if_over();
        }
        left
    }

    /// Whether the race waits for the person's move: their game in the round runs.
    pub fn race_waits(&self) -> bool {
        self.boards.iter().any(|b| b.end.is_none() && matches!(b.racer, Racer::Person(None)))
    }

    /// The person's board while their game in the round runs.
    fn live_player(&mut self) -> Result<&mut Board> {
        let board = self
            .boards
            .iter_mut()
            .find(|b| is_person(b))
            .ok_or_else(|| Error::config("race", "no one plays: join the race first"))?;
        match board.end {
            Some(_) => Err(Error::EpisodeOver),
            None => Ok(board),
        }
    }

    /// The person's move `action` (0 straight, 1 left, 2 right, the env's actions) and with it
    /// one tick of the race. Refused when no one plays or their game in the round has ended.
    pub fn race_move(&mut self, action: usize) -> Result<RaceAdvance> {
        if action >= 3 {
            return Err(Error::InvalidAction(format!(
                "{action} is not in 0..3 (0 straight, 1 left, 2 right)"
            )));
        }
        self.live_player()?.racer = Racer::Person(Some(action));
        self.race_step(1)
    }

    /// The person's move towards `heading` (0 up, 1 right, 2 down, 3 left: an arrow key's
    /// direction), turned into the action by their snake's heading as it is then; the way back
    /// is no move (no tick, as in the hand game).
    pub fn race_move_to(&mut self, heading: usize) -> Result<RaceAdvance> {
        if heading >= 4 {
            return Err(Error::config(
                "heading",
                format!("must be 0 (up), 1 (right), 2 (down) or 3 (left), got {heading}"),
            ));
        }
        let facing = self.live_player()?.map_env.view().heading();
        match action_towards(facing, Heading::from_index(heading)) {
            Some(action) => self.race_move(action),
            None => Ok(RaceAdvance::default()),
        }
    }
}
