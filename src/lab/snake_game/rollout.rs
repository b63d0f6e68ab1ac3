//! Rollouts: a [`SnakePolicy`] (a planner, or a learned agent wrapped as one) playing whole games
//! in an [`MapEnv`]. The leaderboard, the learners' evaluation and the tests all score policies
//! with [`play`]; [`play_games`] plays a run of consecutive seeds.

use crate::env::Env;
use crate::env::Step;
use crate::env::snake::{End, GameResult, MapEnv};
use crate::error::Result;
use crate::planner::snake::SnakePolicy;

/// Plays one game in `map_env` from `reset(Some(seed))` to its end with `policy`.
pub fn play(map_env: &mut MapEnv, policy: &mut dyn SnakePolicy, seed: u64) -> Result<GameResult> {
    map_env.reset(Some(seed));
    policy.reset(&map_env.view());
    loop {
        let action = policy.act(&map_env.view())?;
        let Step { terminated, truncated, .. } = map_env.step(&action)?;
        if terminated || truncated {
            let end = map_env.end(truncated).unwrap_or(End::Starved);
            return Ok(GameResult { length: map_env.length(), steps: map_env.steps(), end });
        }
    }
}

/// Plays `games` games in `map_env` with `policy`, seeded `first_seed`, `first_seed + 1`, …
/// (wrapping), in that order.
pub fn play_games(
    map_env: &mut MapEnv,
    policy: &mut dyn SnakePolicy,
    games: usize,
    first_seed: u64,
) -> Result<Vec<GameResult>> {
    (0..games as u64).map(|g| play(map_env, policy, first_seed.wrapping_add(g))).collect()
}
