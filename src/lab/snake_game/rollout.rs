//! Rollouts: a [`SnakePolicy`] (a planner, or a learned agent wrapped as one) playing whole games
//! in an [`Arena`]. The leaderboard, the learners' evaluation and the tests all score policies
//! with [`play`]; [`play_games`] plays a run of consecutive seeds.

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

/// Plays `games` games in `arena` with `policy`, seeded `first_seed`, `first_seed + 1`, …
/// (wrapping), in that order.
pub fn play_games(
    arena: &mut Arena,
    policy: &mut dyn SnakePolicy,
    games: usize,
    first_seed: u64,
) -> Result<Vec<GameResult>> {
    (0..games as u64).map(|g| play(arena, policy, first_seed.wrapping_add(g))).collect()
}
