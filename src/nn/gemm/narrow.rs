//! Narrow outputs (at most [`DOT_MAX_N`] columns) as dot products of A's rows with op(B)'s
//! columns, which the tiled path would pad to a whole panel or pack all of A for.

use std::cell::RefCell;

use super::Kernel;
use super::isa;
use super::lanes::Simd;

/// Outputs at most this wide, with A's rows contiguous, go through [`dots`]: the tiled path would
/// pad them to a whole panel or pack all of A.
pub(super) const DOT_MAX_N: usize = 16;

/// Partial sums per dot product in [`dots`]. Fixed, not the vector width, so every target adds
/// the same terms in the same order.
const DOT_SPLIT: usize = 8;

thread_local! {
    /// op(B)'s columns, made contiguous for [`dots`].
    static COLS: RefCell<Vec<f32>> = const { RefCell::new(Vec::new()) };
}

/// `C (+)= A·op(B)` for a narrow C as `m·n` dot products of A's rows with op(B)'s columns. Each
/// dot keeps [`DOT_SPLIT`] partial sums (term `kk` goes to sum `kk % DOT_SPLIT`), joined
/// pairwise. Eight rows advance together so their sums overlap in the pipeline; the wider
/// instruction sets only change how the partial sums are held, not how they are added.
///
/// The caller has checked that `a`, `b` and `c` hold their shapes and that `kernel` runs here.
#[allow(clippy::too_many_arguments)]
pub(super) fn dots(
    kernel: Kernel,
    m: usize,
    n: usize,
    k: usize,
    a: &[f32],
    b: &[f32],
    tb: bool,
    c: &mut [f32],
    accumulate: bool,
) {
    COLS.with(|cols| {
        let cols = &mut *cols.borrow_mut();
        let bt: &[f32] = if tb {
            &b[..n * k]
        } else {
            cols.resize(n * k, 0.0);
            for (kk, row) in b[..k * n].chunks_exact(n).enumerate() {
                for (j, &x) in row.iter().enumerate() {
                    cols[j * k + kk] = x;
                }
            }
            cols
        };
        let d = Dots { m, n, k, a: a.as_ptr(), bt: bt.as_ptr(), c: c.as_mut_ptr(), accumulate };
        // SAFETY: `gemm_with` checked the lengths of `a` and `c`; `bt` holds `n·k` floats; and
        // only kernels this machine supports reach here.
        unsafe { isa::dots(kernel, &d) }
    })
}

/// One narrow product, through raw pointers so the lanes can load from them.
pub(super) struct Dots {
    m: usize,
    n: usize,
    k: usize,
    /// `m × k`, row-major.
    a: *const f32,
    /// op(B)'s columns, each contiguous: `n × k`.
    bt: *const f32,
    /// `m × n`, row-major.
    c: *mut f32,
    accumulate: bool,
}

impl Dots {
    /// Computes every element. `S` must have [`DOT_SPLIT`] lanes: lane `l` holds partial sum `l`.
    #[inline(always)]
    pub(super) unsafe fn run<S: Simd>(&self) {
        debug_assert_eq!(S::LANES, DOT_SPLIT);
        let mut i0 = 0;
        while i0 < self.m {
            unsafe {
                match (self.m - i0).min(8) {
                    8 => self.rows::<S, 8>(i0),
                    7 => self.rows::<S, 7>(i0),
                    6 => self.rows::<S, 6>(i0),
                    5 => self.rows::<S, 5>(i0),
                    4 => self.rows::<S, 4>(i0),
                    3 => self.rows::<S, 3>(i0),
                    2 => self.rows::<S, 2>(i0),
                    _ => self.rows::<S, 1>(i0),
                }
            }
            i0 += 8;
        }
    }

    /// Rows `i0..i0 + R` of C, advancing together.
    #[inline(always)]
    unsafe fn rows<S: Simd, const R: usize>(&self, i0: usize) {
        let (n, k) = (self.n, self.k);
        let whole = k - k % DOT_SPLIT;
        unsafe {
            let block = self.a.add(i0 * k);
            for j in 0..n {
                let col = self.bt.add(j * k);
                let mut acc = [S::zero(); R];
                let mut kk = 0;
                while kk < whole {
                    let y = S::load(col.add(kk));
                    for (r, acc) in acc.iter_mut().enumerate() {
                        *acc = S::add(*acc, S::mul(S::load(block.add(r * k + kk)), y));
                    }
                    kk += DOT_SPLIT;
                }
                for (r, acc) in acc.iter().enumerate() {
                    let mut p = [0f32; DOT_SPLIT];
                    S::store(p.as_mut_ptr(), *acc);
                    for (l, kk) in (whole..k).enumerate() {
                        p[l] += *block.add(r * k + kk) * *col.add(kk);
                    }
                    let s = ((p[0] + p[1]) + (p[2] + p[3])) + ((p[4] + p[5]) + (p[6] + p[7]));
                    let dst = self.c.add((i0 + r) * n + j);
                    *dst = if self.accumulate { *dst + s } else { s };
                }
            }
        }
    }
}
