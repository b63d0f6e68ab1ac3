//! Rollouts: a [`SnakePolicy`] (a planner, or a learned agent wrapped as one) playing whole games
//! in an [`Arena`]. The leaderboard, the learners' evaluation and the tests all score policies
//! with [`play`].

use crate::env::Env;
use crate::env::Step;
use crate::env::snake::{Arena, End, GameResult};
use crate::error::Result;
use crate::planner::snake::SnakePolicy;

/// Plays one game in `arena` from `reset(Some(seed))` to its end with `policy`.
pub fn play(arena: &mut Arena, policy: &mut dyn SnakePolicy, seed: u64) -> Result<GameResult> {
    arena.reset(Some(seed));
    policy.reset(&arena.view());
    loop {
        let action = policy.act(&arena.view())?;
        let Step { terminated, truncated, .. } = arena.step(&action)?;
        if terminated || truncated {
            let end = arena.end(truncated).unwrap_or(End::Starved);
            return Ok(GameResult { length: arena.length(), steps: arena.steps(), end });
        }
    }
}
