//! The general path: the sum blocked into [`KC`]-long pieces, C cut into tiles of `mr × nr`, B
//! (and, when it pays, A) packed into contiguous panels, and one micro-kernel call per tile.

use std::cell::RefCell;

use super::lanes::{Scalar8, Simd};
use super::{KC, Kernel, isa};

/// Element `(i, j)` of A is at `a + i*rsa + j*csa`, and so on; all indices stay below the
/// lengths `gemm_with` checked.
#[derive(Clone, Copy)]
pub(super) struct Problem {
    pub(super) m: usize,
    pub(super) n: usize,
    pub(super) k: usize,
    pub(super) a: *const f32,
    pub(super) rsa: usize,
    pub(super) csa: usize,
    pub(super) b: *const f32,
    pub(super) rsb: usize,
    pub(super) csb: usize,
    pub(super) c: *mut f32,
    pub(super) rsc: usize,
    pub(super) csc: usize,
    pub(super) accumulate: bool,
}

impl Problem {
    /// `C^T = B^T·A^T`: the same sums with the roles of rows and columns swapped.
    pub(super) fn transposed(self) -> Problem {
        Problem {
            m: self.n,
            n: self.m,
            k: self.k,
            a: self.b,
            rsa: self.csb,
            csa: self.rsb,
            b: self.a,
            rsb: self.csa,
            csb: self.rsa,
            c: self.c,
            rsc: self.csc,
            csc: self.rsc,
            accumulate: self.accumulate,
        }
    }
}

/// Packed copies of A's rows (`⌈m/MR⌉·MR × KC`) and one panel of B (`KC × NR`).
struct Buffers {
    a: Vec<f32>,
    b: Vec<f32>,
}

thread_local! {
    /// Packing space. One per thread; the crate never shares it.
    static PACK: RefCell<Buffers> = const { RefCell::new(Buffers { a: Vec::new(), b: Vec::new() }) };
}

/// Strides (in floats) from which walking a matrix across rows makes its cache lines collide
/// (512 bytes: at most eight sets of a 4 KiB-way L1 cache); below it, packing costs more than
/// it saves.
const CONFLICT_STRIDE: usize = 128;

/// Most rows any kernel's tile has.
const MAX_MR: usize = 8;

/// Widest tile row any kernel produces (`NV·LANES`; the one-row tiles are the widest).
const MAX_NR: usize = 128;

/// Computes `p` with `kernel`'s tile shape.
///
/// # Safety
/// Every index `p` describes lies inside its matrices, and this machine runs `kernel`.
pub(super) unsafe fn run(kernel: Kernel, p: &Problem) {
    let shape = isa::tile_shape(kernel, p.m, p.n).unwrap_or(&SCALAR);
    PACK.with(|bufs| {
        let mut bufs = bufs.borrow_mut();
        if bufs.b.len() < KC * MAX_NR {
            bufs.b.resize(KC * MAX_NR, 0.0);
        }
        // ⌈m/MR⌉·MR < m + MAX_MR rows for every kernel's MR.
        let a_len = (p.m + MAX_MR) * KC.min(p.k);
        if bufs.a.len() < a_len {
            bufs.a.resize(a_len, 0.0);
        }
        // SAFETY: the buffers hold a packed panel of B and all of A's rows for one block of the
        // sum; the caller vouches for the rest.
        unsafe { drive(p, &mut bufs, shape) }
    });
}

/// Whether one tile call computes all of a panel's whole row blocks, stepping A and C itself
/// (wasm), or one block (native). In wasm a call is an indirect one that reads the tile's fields
/// from memory, about a fifth of a 64-term 4 × 8 tile (55 → 63–66 GFLOP/s in one call); natively a
/// call is cheap and the tile compiled without a block loop 7% faster.
const ONE_CALL_PER_PANEL: bool = cfg!(target_arch = "wasm32");

/// A micro-kernel call on one tile; `TileShape::tiles[r - 1]` does `r` rows.
pub(super) type TileFn = unsafe fn(&Tile);

/// One kernel's tile: at most `mr` rows by `nr` columns.
pub(super) struct TileShape {
    /// Rows of the tallest tile.
    pub(super) mr: usize,
    /// Columns of every tile.
    pub(super) nr: usize,
    /// The micro-kernel for each row count.
    pub(super) tiles: &'static [TileFn],
}

/// Separate, non-inlined functions per row count, each compiled with its instruction set:
/// inlined into one loop nest, the eight variants' set-up was hoisted ahead of every call.
macro_rules! tiles {
    ($simd:ty, [$($r:literal),+] $(, $feature:literal)?) => {{
        $(#[target_feature(enable = $feature)])?
        #[inline(never)]
        unsafe fn tile<const R: usize>(t: &$crate::nn::gemm::tiled::Tile) {
            unsafe { $crate::nn::gemm::tiled::micro::<$simd, R>(t) }
        }
        &[$(tile::<$r> as $crate::nn::gemm::tiled::TileFn),+]
    }};
    ($simd:ty, row $(, $feature:literal)?) => {{
        $(#[target_feature(enable = $feature)])?
        #[inline(never)]
        unsafe fn tile(t: &$crate::nn::gemm::tiled::Tile) {
            unsafe { $crate::nn::gemm::tiled::micro_row::<$simd>(t) }
        }
        &[tile as $crate::nn::gemm::tiled::TileFn]
    }};
}
pub(super) use tiles;

/// The portable tile, for [`Kernel::Scalar`] and any kernel without its own shape.
static SCALAR: TileShape = TileShape { mr: 4, nr: 16, tiles: tiles!(Scalar8, [1, 2, 3, 4]) };

/// Blocks the problem into `KC`-long sums and tiles of C.
unsafe fn drive(p: &Problem, bufs: &mut Buffers, shape: &TileShape) {
    let (mr, nr) = (shape.mr, shape.nr);
    // A read along a strided sum (a transposed A) touches one cache line per term; when several
    // panels reuse A and the stride is long enough for those lines to collide in the cache, one
    // contiguous copy is cheaper.
    let pack_a = p.csa >= CONFLICT_STRIDE && p.n > nr;
    let mut k0 = 0;
    while k0 < p.k {
        let kc = KC.min(p.k - k0);
        let first = k0 == 0 && !p.accumulate;
        if pack_a {
            unsafe { pack_rows(p, k0, kc, mr, &mut bufs.a) };
        }
        let mut j0 = 0;
        while j0 < p.n {
            let nj = nr.min(p.n - j0);
            let (bp, ldb) = unsafe {
                // Reading B in place saves the copy; when many row blocks reuse a panel whose
                // rows lie far apart, a contiguous copy avoids cache-set conflicts.
                if p.csb == 1 && nj == nr && (p.m <= mr || p.rsb < CONFLICT_STRIDE) {
                    (p.b.add(k0 * p.rsb + j0), p.rsb)
                } else {
                    pack(p, k0, kc, j0, nj, nr, &mut bufs.b);
                    (bufs.b.as_ptr(), nr)
                }
            };
            // The whole `mr`-row blocks ([`ONE_CALL_PER_PANEL`]), then the rest.
            let (a, rsa, csa, a_step) = if pack_a {
                (bufs.a.as_ptr(), 1, mr, mr * kc)
            } else {
                (unsafe { p.a.add(k0 * p.csa) }, p.rsa, p.csa, mr * p.rsa)
            };
            let c = unsafe { p.c.add(j0 * p.csc) };
            let (whole, rest) = (p.m / mr, p.m % mr);
            let tile = |rows: usize, blocks: usize, skip: usize| {
                let t = Tile {
                    kc,
                    a: a.wrapping_add(skip * a_step),
                    rsa,
                    csa,
                    b: bp,
                    ldb,
                    c: c.wrapping_add(skip * mr * p.rsc),
                    rsc: p.rsc,
                    csc: p.csc,
                    nj,
                    first,
                    blocks,
                    a_step,
                    c_step: mr * p.rsc,
                };
                unsafe { (shape.tiles[rows - 1])(&t) };
            };
            let per_call = if ONE_CALL_PER_PANEL { whole.max(1) } else { 1 };
            for skip in (0..whole).step_by(per_call) {
                tile(mr, per_call.min(whole - skip), skip);
            }
            if rest > 0 {
                tile(rest, 1, whole);
            }
            j0 += nr;
        }
        k0 += KC;
    }
}

/// Copies `A[.., k0..k0+kc]` into blocks of `mr` rows, each stored term by term
/// (`[kk][r]`), the layout the micro-kernel broadcasts from with `rsa = 1, csa = mr`.
#[inline(always)]
unsafe fn pack_rows(p: &Problem, k0: usize, kc: usize, mr: usize, buf: &mut [f32]) {
    debug_assert!(buf.len() >= p.m.div_ceil(mr) * mr * kc);
    let dst = buf.as_mut_ptr();
    unsafe {
        let mut i0 = 0;
        while i0 < p.m {
            let rows = mr.min(p.m - i0);
            let block = dst.add(i0 * kc);
            for kk in 0..kc {
                let src = p.a.add(i0 * p.rsa + (k0 + kk) * p.csa);
                for r in 0..rows {
                    *block.add(kk * mr + r) = *src.add(r * p.rsa);
                }
            }
            i0 += mr;
        }
    }
}

/// Copies `B[k0.., j0..j0+nj]` into `kc` rows of `nr` floats, zero-padded, walking B along
/// whichever of its axes is contiguous.
#[inline(always)]
unsafe fn pack(
    p: &Problem,
    k0: usize,
    kc: usize,
    j0: usize,
    nj: usize,
    nr: usize,
    buf: &mut [f32],
) {
    debug_assert!(buf.len() >= kc * nr);
    let dst = buf.as_mut_ptr();
    unsafe {
        let base = p.b.add(k0 * p.rsb + j0 * p.csb);
        if p.rsb < p.csb {
            for jj in 0..nj {
                let src = base.add(jj * p.csb);
                for kk in 0..kc {
                    *dst.add(kk * nr + jj) = *src.add(kk * p.rsb);
                }
            }
        } else {
            for kk in 0..kc {
                let src = base.add(kk * p.rsb);
                for jj in 0..nj {
                    *dst.add(kk * nr + jj) = *src.add(jj * p.csb);
                }
            }
        }
        for kk in 0..kc {
            for jj in nj..nr {
                *dst.add(kk * nr + jj) = 0.0;
            }
        }
    }
}

/// One micro-kernel call: `blocks` blocks of `R` rows of A against one B panel, each into
/// `R × nj` elements of C; block `i` starts `i·a_step` floats into A and `i·c_step` into C.
pub(super) struct Tile {
    kc: usize,
    a: *const f32,
    rsa: usize,
    csa: usize,
    b: *const f32,
    ldb: usize,
    c: *mut f32,
    rsc: usize,
    csc: usize,
    nj: usize,
    first: bool,
    blocks: usize,
    a_step: usize,
    c_step: usize,
}

/// `R ≤ 8` rows against a panel two vectors wide. The accumulators are named locals rather
/// than an array so that even the dev profile (opt-level 1, which does not unroll the loops an
/// array would need) keeps them in registers.
#[inline(always)]
pub(super) unsafe fn micro<S: Simd, const R: usize>(t: &Tile) {
    debug_assert!(ONE_CALL_PER_PANEL || t.blocks == 1);
    // A count known at compile time keeps the block loop out of the native tile.
    let blocks = if ONE_CALL_PER_PANEL { t.blocks } else { 1 };
    for block in 0..blocks {
        let (a, c) = (t.a.wrapping_add(block * t.a_step), t.c.wrapping_add(block * t.c_step));
        // SAFETY: the caller's `Tile` spans `blocks` blocks inside A and C.
        unsafe { micro_block::<S, R>(t, a, c) }
    }
}

/// One block of [`micro`]: `R` rows from `a`, written to `c`.
#[inline(always)]
unsafe fn micro_block<S: Simd, const R: usize>(t: &Tile, a: *const f32, c: *mut f32) {
    let (kc, rsa, csa, b, ldb) = (t.kc, t.rsa, t.csa, t.b, t.ldb);
    unsafe {
        let z = S::zero();
        let (mut c00, mut c01, mut c10, mut c11, mut c20, mut c21, mut c30, mut c31) =
            (z, z, z, z, z, z, z, z);
        let (mut c40, mut c41, mut c50, mut c51, mut c60, mut c61, mut c70, mut c71) =
            (z, z, z, z, z, z, z, z);
        for kk in 0..kc {
            let b0 = S::load(b.add(kk * ldb));
            let b1 = S::load(b.add(kk * ldb + S::LANES));
            let ak = a.add(kk * csa);
            macro_rules! row {
                ($r:literal, $x0:ident, $x1:ident) => {
                    if $r < R {
                        let av = S::splat(*ak.add($r * rsa));
                        $x0 = S::add($x0, S::mul(av, b0));
                        $x1 = S::add($x1, S::mul(av, b1));
                    }
                };
            }
            row!(0, c00, c01);
            row!(1, c10, c11);
            row!(2, c20, c21);
            row!(3, c30, c31);
            row!(4, c40, c41);
            row!(5, c50, c51);
            row!(6, c60, c61);
            row!(7, c70, c71);
        }
        let acc = [
            [c00, c01],
            [c10, c11],
            [c20, c21],
            [c30, c31],
            [c40, c41],
            [c50, c51],
            [c60, c61],
            [c70, c71],
        ];
        write_tile::<S, 2>(t, c, &acc[..R]);
    }
}

/// One row against a panel eight vectors wide (see [`super::isa::tile_shape`]).
#[inline(always)]
pub(super) unsafe fn micro_row<S: Simd>(t: &Tile) {
    // One row: a single block.
    debug_assert_eq!(t.blocks, 1);
    let (kc, a, csa, b, ldb) = (t.kc, t.a, t.csa, t.b, t.ldb);
    let l = S::LANES;
    unsafe {
        let z = S::zero();
        let (mut c0, mut c1, mut c2, mut c3, mut c4, mut c5, mut c6, mut c7) =
            (z, z, z, z, z, z, z, z);
        for kk in 0..kc {
            let av = S::splat(*a.add(kk * csa));
            let bk = b.add(kk * ldb);
            c0 = S::add(c0, S::mul(av, S::load(bk)));
            c1 = S::add(c1, S::mul(av, S::load(bk.add(l))));
            c2 = S::add(c2, S::mul(av, S::load(bk.add(2 * l))));
            c3 = S::add(c3, S::mul(av, S::load(bk.add(3 * l))));
            c4 = S::add(c4, S::mul(av, S::load(bk.add(4 * l))));
            c5 = S::add(c5, S::mul(av, S::load(bk.add(5 * l))));
            c6 = S::add(c6, S::mul(av, S::load(bk.add(6 * l))));
            c7 = S::add(c7, S::mul(av, S::load(bk.add(7 * l))));
        }
        write_tile::<S, 8>(t, t.c, &[[c0, c1, c2, c3, c4, c5, c6, c7]]);
    }
}

/// `C = acc` at `c` (first block of the sum) or `C += acc`, straight from the vectors when the
/// tile is whole and C's rows are contiguous, else through a buffer.
#[inline(always)]
unsafe fn write_tile<S: Simd, const NV: usize>(t: &Tile, c: *mut f32, acc: &[[S::V; NV]]) {
    unsafe {
        if t.csc == 1 && t.nj == NV * S::LANES {
            for (r, row) in acc.iter().enumerate() {
                for (v, acc) in row.iter().enumerate() {
                    let dst = c.add(r * t.rsc + v * S::LANES);
                    S::store(dst, if t.first { *acc } else { S::add(S::load(dst), *acc) });
                }
            }
        } else {
            let mut tile = [0f32; MAX_NR];
            for (r, row) in acc.iter().enumerate() {
                for (v, acc) in row.iter().enumerate() {
                    S::store(tile.as_mut_ptr().add(v * S::LANES), *acc);
                }
                for (j, &x) in tile.iter().enumerate().take(t.nj) {
                    let dst = c.add(r * t.rsc + j * t.csc);
                    *dst = if t.first { x } else { *dst + x };
                }
            }
        }
    }
}
