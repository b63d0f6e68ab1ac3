//! The Snake game's race (see the [module docs](super)): every board on the round's seed, one
//! move of every live board per tick, the round scored when all have ended and the next
//! started on the next seed; what the page draws of it (boards, searches, standings).

use serde::{Deserialize, Serialize};

use super::learners::LearnerOps;
use super::{Board, LearnerKind, Racer, SnakeGameLab, argmax3, no_dqn};
use crate::env::Env;
use crate::env::snake::{End, GameResult, state_bits};
use crate::error::{Error, Result};
use crate::lab::snake_game::leaderboard::Standing;
use crate::planner::snake::trace::SearchTrace;

/// What one [`SnakeGameLab::race_step`] call did.
#[cfg_attr(feature = "ts", derive(specta::Type))]
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct RaceAdvance {
    /// Moves made on every board in the call.
    pub ticks: usize,
    /// Rounds (every board's game over) finished in the call.
    pub rounds_finished: usize,
}

/// One racer's game in a finished round.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct RacerResult {
    /// The racer: an agent's name or `you` (player.rs).
    pub name: &'static str,
    /// Final body length.
    pub length: usize,
    /// Moves made.
    pub steps: usize,
    /// How it ended.
    pub end: End,
}

/// A finished round: its seed and every racer's game, best first (longest, then fewest steps;
/// ties in board order).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RoundResults {
    /// The seed the round played.
    pub seed: u64,
    /// Every racer's game, best first.
    pub results: Vec<RacerResult>,
}

impl RoundResults {
    /// The round every board of `boards` has just finished on `seed` (each board's newest game).
    pub(super) fn of(seed: u64, boards: &[Board]) -> RoundResults {
        let mut results: Vec<RacerResult> = boards
            .iter()
            .filter_map(|b| {
                let r = b.results.last()?;
                Some(RacerResult { name: b.name, length: r.length, steps: r.steps, end: r.end })
            })
            .collect();
        results.sort_by(|a, b| b.length.cmp(&a.length).then(a.steps.cmp(&b.steps)));
        RoundResults { seed, results }
    }
}

/// The error of a person's board asked for a move it was not given (the race never does).
fn no_move() -> Error {
    Error::config("race", "the race ticked without the person's move")
}

impl SnakeGameLab {
    /// Restarts the race: every board on `seed` (default: the current round's seed).
    pub fn race_reset(&mut self, seed: Option<u64>) {
        if let Some(seed) = seed {
            self.race_seed = seed;
        }
        for board in &mut self.boards {
            board.map_env.reset(Some(self.race_seed));
            board.end = None;
            match &mut board.racer {
                Racer::Planner(p) => p.reset(&board.map_env.view()),
                // A move given in the round that ended is not carried into the next.
                Racer::Person(next) => *next = None,
                Racer::Learner(_) => {}
            }
        }
    }

    /// Advances the race by up to `ticks` ticks (one step of every live board each); it stops
    /// early while it waits for the person's move ([`SnakeGameLab::race_waits`]).
    pub fn race_step(&mut self, ticks: usize) -> Result<RaceAdvance> {
        let mut done = RaceAdvance::default();
        for _ in 0..ticks {
            if self.race_waits() {
                break;
            }
            for board in &mut self.boards {
                if board.end.is_some() {
                    continue;
                }
                let action = match &mut board.racer {
                    Racer::Planner(p) => p.act(&board.map_env.view())?,
                    Racer::Learner(LearnerKind::TabularQ) => {
                        self.tabular.agent.table().argmax(state_bits(&board.map_env.view()))
                    }
                    Racer::Learner(LearnerKind::Dqn) => {
                        let dqn = self.dqn.as_mut().ok_or_else(no_dqn)?;
                        argmax3(dqn.q_values(&board.map_env.view())?)
                    }
                    // Given: the race does not tick while it waits for it.
                    Racer::Person(next) => next.take().ok_or_else(no_move)?,
                };
                let step = board.map_env.step(&action)?;
                if step.terminated || step.truncated {
                    let end = board.map_env.end(step.truncated).unwrap_or(End::Starved);
                    board.end = Some(end);
                    board.results.push(GameResult {
                        length: board.map_env.length(),
                        steps: board.map_env.steps(),
                        end,
                    });
                }
            }
            done.ticks += 1;
            done.rounds_finished += usize::from(self.finish_round_if_over());
        }
        Ok(done)
    }

    /// When every board's game has ended: scores the round and starts the next on the next seed.
    pub(super) fn finish_round_if_over(&mut self) -> bool {
        if !self.boards.iter().all(|b| b.end.is_some()) {
            return false;
        }
        self.rounds += 1;
        self.last_round = Some(RoundResults::of(self.race_seed, &self.boards));
        self.race_reset(Some(self.race_seed.wrapping_add(1)));
        true
    }

    /// The seed the running round plays.
    pub fn race_seed(&self) -> u64 {
        self.race_seed
    }

    /// The newest finished round's results (`None` before the first).
    pub fn last_round(&self) -> Option<&RoundResults> {
        self.last_round.as_ref()
    }

    /// Race rounds finished.
    pub fn rounds(&self) -> usize {
        self.rounds
    }

    /// The racers' names, in board order.
    pub fn racer_names(&self) -> Vec<&'static str> {
        self.boards.iter().map(|b| b.name).collect()
    }

    /// Every board's layout, back to back in racer order (see [`crate::env::snake`]; all
    /// boards have the same size).
    pub fn boards_layout(&self) -> Vec<u16> {
        let mut out = Vec::with_capacity(self.boards.iter().map(|b| b.map_env.layout_len()).sum());
        for board in &self.boards {
            board.map_env.write_layout(board.end, &mut out);
        }
        out
    }

    /// What each race board's planner searched for its newest move, in board order: `None` on a
    /// learner's board, for a planner that does not search (wall follower, random) and before
    /// a board's first move of the round.
    pub fn race_traces(&self) -> Vec<Option<&SearchTrace>> {
        let mut traces = Vec::with_capacity(self.boards.len());
        for board in &self.boards {
            traces.push(match &board.racer {
                Racer::Planner(p) => p.trace(),
                Racer::Learner(_) | Racer::Person(_) => None,
            });
        }
        traces
    }

    /// The race so far, one row per racer (over finished rounds), best first.
    pub fn race_standings(&self) -> Vec<Standing> {
        let mut rows: Vec<Standing> =
            self.boards.iter().map(|b| Standing::of(b.name, "", &b.results)).collect();
        Standing::sort(&mut rows);
        rows
    }
}
