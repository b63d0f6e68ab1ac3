//! Classic Snake (\[4\], section 4.3): a grid board, one food at a time placed by the game's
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
//! `max_steps_per_food` steps without eating truncates (the snake is not dead, it only used up its
//! budget, so learners bootstrap from there).

mod endless;
mod env;
mod lookahead;
mod map;
mod observe;
mod rules;

pub use endless::{EndlessConfig, EndlessEnv, WorldCell};
pub use env::{SnakeConfig, SnakeEnv, SnakeRewards};
pub use lookahead::{MoveOutlook, outlooks};
pub use map::{End, Featured, Features, GameResult, LAYOUT_HEADER, MapConfig, MapEnv};
pub use observe::{
    GridPlanes, Observe, STATE_COUNT, SafeMoves, StateBits, StateFeatures, state_bits,
};
pub use rules::{
    ACTION_LABELS, Death, Game, GameSpec, LEFT, MAX_SIDE, Outcome, RIGHT, STRAIGHT, Status,
    action_towards, turned,
};
