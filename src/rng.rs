//! The seeded generator every component owns. xoshiro256++ (seeded through SplitMix64) gives
//! the same stream on every target,
//! and the helpers below only draw `u32`/`u64` so no sample depends on `usize`'s width
//! (rand's `usize` ranges differ between 32-bit wasm and 64-bit native).

use rand::{Rng as _, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;
use serde::{Deserialize, Serialize};

/// A seeded generator: the same seed gives the same draws on every target.
///
/// ```
/// use snakelab::rng::Rng;
///
/// let mut a = Rng::seed(7);
/// let mut b = Rng::seed(7);
/// let draws: Vec<usize> = (0..4).map(|_| a.below(10)).collect();
/// assert!(draws.iter().all(|&d| d < 10));
/// assert_eq!(draws, (0..4).map(|_| b.below(10)).collect::<Vec<_>>());
///
/// // A child component gets its own stream, independent of the parent's later draws.
/// let mut child = Rng::seed(a.next_seed());
/// let x = child.unit_f64();
/// assert!((0.0..1.0).contains(&x));
/// ```
/// Its state serializes (as xoshiro's four words), so a lab snapshot resumes the same stream.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Rng(Xoshiro256PlusPlus);

impl Rng {
    /// The generator for `seed`.
    pub fn seed(seed: u64) -> Self {
        Rng(Xoshiro256PlusPlus::seed_from_u64(seed))
    }

    /// A uniform integer in `0..n`; `n` must be positive.
    pub fn below(&mut self, n: usize) -> usize {
        debug_assert!(n > 0 && n <= u32::MAX as usize);
        // Lemire's multiply-shift: unbiased enough for n << 2^32 and identical on every target.
        let x = self.0.next_u32() as u64;
        ((x * n as u64) >> 32) as usize
    }

    /// A uniform float in `[0, 1)` with 53 random bits.
    pub fn unit_f64(&mut self) -> f64 {
        (self.0.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// A uniform float in `[0, 1)` with 24 random bits.
    pub fn unit_f32(&mut self) -> f32 {
        (self.0.next_u32() >> 8) as f32 * (1.0 / (1u32 << 24) as f32)
    }

    /// True with probability `p`.
    pub fn chance(&mut self, p: f64) -> bool {
        self.unit_f64() < p
    }

    /// A fresh seed for a child component, so components stay independent of each other's draws.
    pub fn next_seed(&mut self) -> u64 {
        self.0.next_u64()
    }

    /// Fisher-Yates shuffle.
    pub fn shuffle<T>(&mut self, items: &mut [T]) {
        for i in (1..items.len()).rev() {
            let j = self.below(i + 1);
            items.swap(i, j);
        }
    }

    /// Fills `out` with standard normal samples (Marsaglia's polar method on 53-bit uniforms,
    /// with `libm`'s logarithm, so every target draws the same numbers).
    pub fn fill_normal(&mut self, out: &mut [f32]) {
        for pair in out.chunks_mut(2) {
            let (u, v, s) = loop {
                let u = 2.0 * self.unit_f64() - 1.0;
                let v = 2.0 * self.unit_f64() - 1.0;
                let s = u * u + v * v;
                if s > 0.0 && s < 1.0 {
                    break (u, v, s);
                }
            };
            // Square root is exact in IEEE arithmetic, so std's (one instruction in wasm) is portable.
            let scale = (-2.0 * libm::log(s) / s).sqrt();
            pair[0] = (u * scale) as f32;
            if let Some(second) = pair.get_mut(1) {
                *second = (v * scale) as f32;
            }
        }
    }

    /// A uniform float in `[lo, hi)`.
    pub fn uniform_f32(&mut self, lo: f32, hi: f32) -> f32 {
        lo + (hi - lo) * self.unit_f32()
    }
}
