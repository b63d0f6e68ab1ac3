//! What an agent sees of a [`Game`]: the usual 11-bit state, as an integer or as floats, the
//! whole board as planes, and each move's outlook one move ahead.

use super::lookahead::outlooks;
use super::rules::{Game, LEFT, RIGHT, STRAIGHT};
use crate::space::Space;

/// How observations are encoded.
pub trait Observe {
    /// What the encoding produces.
    type Obs: Clone;
    /// Names the encoding in saved policies: `snake/<name>`.
    const NAME: &'static str;
    /// The observation space on a `rows`×`cols` board.
    fn space(rows: usize, cols: usize) -> Space;
    /// The observation of `game`.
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

/// Floats per action in [`SafeMoves`].
const OUTLOOK_FLOATS: usize = 3;

/// Bits of [`state_bits`] after the three danger bits: the heading and the food's direction.
const HEADING_AND_FOOD_BITS: std::ops::Range<usize> = 3..11;

/// Each move's outlook one move ahead (see [`super::outlooks`]), then the heading and the food's
/// direction: length 17.
/// - floats 0–8: for straight, left, right in turn: fatal (0/1), trapped (1 when the tail cannot
///   be reached after the move; 1 for a fatal move), room (free cells the head can reach after
///   the move, as a fraction of the board's cells);
/// - floats 9–12: heading up, right, down, left (one-hot), as bits 3–6 of [`state_bits`];
/// - floats 13–16: food left, right, up, down of the head, as bits 7–10 of [`state_bits`].
#[derive(Clone, Copy, Debug, Default)]
pub struct SafeMoves;

impl Observe for SafeMoves {
    type Obs = Vec<f32>;
    const NAME: &'static str = "safe-moves";
    fn space(_: usize, _: usize) -> Space {
        unit_box(3 * OUTLOOK_FLOATS + HEADING_AND_FOOD_BITS.len())
    }
    fn observe(game: &Game) -> Vec<f32> {
        let cells = game.cells() as f32;
        let mut obs = Vec::with_capacity(3 * OUTLOOK_FLOATS + HEADING_AND_FOOD_BITS.len());
        for outlook in outlooks(game) {
            obs.extend([outlook.fatal as u8 as f32, outlook.trapped as u8 as f32]);
            obs.push(outlook.room as f32 / cells);
        }
        let s = state_bits(game);
        obs.extend(HEADING_AND_FOOD_BITS.map(|i| ((s >> i) & 1) as f32));
        obs
    }
}
