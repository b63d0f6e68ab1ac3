//! The matrix multiply every layer runs through, written so that the result is bit-identical on
//! every target and with every instruction set: each output element is `c (+)= Σ_k a·b` summed
//! in increasing `k`, with a separate multiply and add (no fused multiply-add, which wasm lacks)
//! and a fixed block length [`KC`]. Vector width only changes how many elements are computed at
//! once, never the order of one element's sum, so AVX-512, AVX, wasm simd128 and the scalar
//! fallback agree to the last bit.
//!
//! Layout: row-major `C[m×n] = op(A)[m×k] · op(B)[k×n]`, where `op` optionally transposes the
//! stored matrix. B is read in panels of `NR` columns straight from memory when its rows are
//! contiguous, otherwise packed; A is broadcast one element at a time through its strides.

use std::cell::RefCell;

/// Sums longer than this are split into blocks whose partial sums are added to C in order. The
/// same on every target, since it fixes the rounding.
pub const KC: usize = 256;

/// An instruction set the kernel can run with. All of them give the same bits.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kernel {
    /// Plain Rust, any target.
    Scalar,
    /// x86-64 with AVX (8 lanes), detected at run time.
    Avx,
    /// x86-64 with AVX-512F (16 lanes), detected at run time.
    Avx512,
    /// wasm32 built with `+simd128` (4 lanes).
    Simd128,
}

impl Kernel {
    /// The fastest kernel this machine runs.
    pub fn best() -> Kernel {
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx512f") {
                return Kernel::Avx512;
            }
            if std::arch::is_x86_feature_detected!("avx") {
                return Kernel::Avx;
            }
        }
        #[cfg(all(target_arch = "wasm32", target_feature = "simd128"))]
        {
            return Kernel::Simd128;
        }
        #[allow(unreachable_code)]
        Kernel::Scalar
    }

    /// Every kernel this machine can run, for tests that compare them.
    pub fn available() -> Vec<Kernel> {
        [Kernel::Scalar, Kernel::Avx, Kernel::Avx512, Kernel::Simd128].into_iter().filter(|k| k.supported()).collect()
    }

    pub fn supported(self) -> bool {
        match self {
            Kernel::Scalar => true,
            #[cfg(target_arch = "x86_64")]
            Kernel::Avx => std::arch::is_x86_feature_detected!("avx"),
            #[cfg(target_arch = "x86_64")]
            Kernel::Avx512 => std::arch::is_x86_feature_detected!("avx512f"),
            #[cfg(all(target_arch = "wasm32", target_feature = "simd128"))]
            Kernel::Simd128 => true,
            #[allow(unreachable_patterns)]
            _ => false,
        }
    }

    /// Columns of C one micro-kernel call produces.
    fn nr(self) -> usize {
        match self {
            Kernel::Scalar => 8,
            Kernel::Avx => 16,
            Kernel::Avx512 => 32,
            Kernel::Simd128 => 8,
        }
    }
}

/// `C = op(A)·op(B)`, or `C += op(A)·op(B)` with `accumulate`, using [`Kernel::best`].
/// `op(A)` is `m×k`: A is stored `m×k` row-major, or `k×m` when `ta`. Likewise `op(B)` is `k×n`,
/// stored `n×k` when `tb`. C is `m×n` row-major.
///
/// # Panics
/// If a slice is shorter than its shape says (a caller's bug, never a user's input).
#[allow(clippy::too_many_arguments)]
pub fn gemm(m: usize, n: usize, k: usize, a: &[f32], ta: bool, b: &[f32], tb: bool, c: &mut [f32], accumulate: bool) {
    gemm_with(Kernel::best(), m, n, k, a, ta, b, tb, c, accumulate)
}

/// [`gemm`] with a chosen kernel. A kernel this machine cannot run falls back to the scalar one.
#[allow(clippy::too_many_arguments)]
pub fn gemm_with(kernel: Kernel, m: usize, n: usize, k: usize, a: &[f32], ta: bool, b: &[f32], tb: bool, c: &mut [f32], accumulate: bool) {
    assert!(a.len() >= m * k && b.len() >= k * n && c.len() >= m * n, "gemm: slice shorter than its shape");
    if m == 0 || n == 0 {
        return;
    }
    if k == 0 {
        if !accumulate {
            c[..m * n].fill(0.0);
        }
        return;
    }
    if n <= DOT_MAX_N && !ta {
        COLS.with(|cols| dots(m, n, k, a, b, tb, c, accumulate, &mut cols.borrow_mut()));
        return;
    }
    let kernel = if kernel.supported() { kernel } else { Kernel::Scalar };
    let (rsa, csa) = if ta { (1, m) } else { (k, 1) };
    let (rsb, csb) = if tb { (1, k) } else { (n, 1) };
    let mut p = Problem { m, n, k, a: a.as_ptr(), rsa, csa, b: b.as_ptr(), rsb, csb, c: c.as_mut_ptr(), rsc: n, csc: 1, accumulate };
    // A narrow C wastes most of each NR-wide panel; C^T = B^T·A^T is the same sums, element by
    // element, with the long side along the vectors.
    if n < kernel.nr() && m > n {
        p = p.transposed();
    }
    PACK.with(|buf| {
        let mut buf = buf.borrow_mut();
        if buf.len() < KC * 32 {
            buf.resize(KC * 32, 0.0);
        }
        // SAFETY: the assert above bounds every index the problem touches (see `Problem`), and
        // `kernel` is one this machine supports.
        unsafe { run(kernel, &p, &mut buf) }
    });
}

/// Outputs at most this wide, with A's rows contiguous, go through [`dots`]: the tiled path would
/// pad them to a whole panel or pack all of A.
const DOT_MAX_N: usize = 16;

/// Partial sums per dot product in [`dots`]. Fixed, not the vector width, so every target adds
/// the same terms in the same order.
const DOT_SPLIT: usize = 8;

/// `C (+)= A·op(B)` for a narrow C as `m·n` dot products of A's rows with op(B)'s columns. Each
/// dot keeps [`DOT_SPLIT`] partial sums (term `kk` goes to sum `kk % DOT_SPLIT`), joined
/// pairwise; four rows run side by side so their sums overlap in the pipeline.
#[allow(clippy::too_many_arguments)]
fn dots(m: usize, n: usize, k: usize, a: &[f32], b: &[f32], tb: bool, c: &mut [f32], accumulate: bool, cols: &mut Vec<f32>) {
    let bt: &[f32] = if tb {
        &b[..n * k]
    } else {
        cols.clear();
        cols.extend((0..n).flat_map(|j| (0..k).map(move |kk| b[kk * n + j])));
        cols
    };
    const ROWS: usize = 4;
    let whole = k - k % DOT_SPLIT;
    let mut i0 = 0;
    while i0 < m {
        let rows = ROWS.min(m - i0);
        for j in 0..n {
            let col = &bt[j * k..(j + 1) * k];
            let mut part = [[0f32; DOT_SPLIT]; ROWS];
            for r in 0..rows {
                let row = &a[(i0 + r) * k..(i0 + r + 1) * k];
                for (xs, ys) in row[..whole].chunks_exact(DOT_SPLIT).zip(col[..whole].chunks_exact(DOT_SPLIT)) {
                    for l in 0..DOT_SPLIT {
                        part[r][l] += xs[l] * ys[l];
                    }
                }
                for (l, (x, y)) in row[whole..].iter().zip(&col[whole..]).enumerate() {
                    part[r][l] += x * y;
                }
            }
            for (r, p) in part.iter().enumerate().take(rows) {
                let s = ((p[0] + p[1]) + (p[2] + p[3])) + ((p[4] + p[5]) + (p[6] + p[7]));
                let dst = &mut c[(i0 + r) * n + j];
                *dst = if accumulate { *dst + s } else { s };
            }
        }
        i0 += ROWS;
    }
}

thread_local! {
    /// Packed B panels (at most `KC × 32` floats). One per thread; the crate never shares it.
    static PACK: RefCell<Vec<f32>> = const { RefCell::new(Vec::new()) };
    /// op(B)'s columns, made contiguous for [`dots`].
    static COLS: RefCell<Vec<f32>> = const { RefCell::new(Vec::new()) };
}

/// Element `(i, j)` of A is at `a + i*rsa + j*csa`, and so on; all indices stay below the
/// lengths `gemm_with` checked.
#[derive(Clone, Copy)]
struct Problem {
    m: usize,
    n: usize,
    k: usize,
    a: *const f32,
    rsa: usize,
    csa: usize,
    b: *const f32,
    rsb: usize,
    csb: usize,
    c: *mut f32,
    rsc: usize,
    csc: usize,
    accumulate: bool,
}

impl Problem {
    fn transposed(self) -> Problem {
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

unsafe fn run(kernel: Kernel, p: &Problem, buf: &mut [f32]) {
    unsafe {
        match kernel {
            #[cfg(target_arch = "x86_64")]
            Kernel::Avx512 => run_avx512(p, buf),
            #[cfg(target_arch = "x86_64")]
            Kernel::Avx => run_avx(p, buf),
            #[cfg(all(target_arch = "wasm32", target_feature = "simd128"))]
            Kernel::Simd128 => drive::<Simd128, 4, 2>(p, buf),
            _ => drive::<Scalar, 4, 8>(p, buf),
        }
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
unsafe fn run_avx512(p: &Problem, buf: &mut [f32]) {
    unsafe { drive::<Avx512, 8, 2>(p, buf) }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
unsafe fn run_avx(p: &Problem, buf: &mut [f32]) {
    unsafe { drive::<Avx, 6, 2>(p, buf) }
}

/// The few vector operations the micro-kernel needs. `mul` and `add` are separate instructions
/// on purpose (see the module docs).
trait Simd {
    type V: Copy;
    const LANES: usize;
    unsafe fn zero() -> Self::V;
    unsafe fn splat(x: f32) -> Self::V;
    unsafe fn load(p: *const f32) -> Self::V;
    unsafe fn store(p: *mut f32, v: Self::V);
    unsafe fn add(a: Self::V, b: Self::V) -> Self::V;
    unsafe fn mul(a: Self::V, b: Self::V) -> Self::V;
}

struct Scalar;

impl Simd for Scalar {
    type V = f32;
    const LANES: usize = 1;
    #[inline(always)]
    unsafe fn zero() -> f32 {
        0.0
    }
    #[inline(always)]
    unsafe fn splat(x: f32) -> f32 {
        x
    }
    #[inline(always)]
    unsafe fn load(p: *const f32) -> f32 {
        unsafe { *p }
    }
    #[inline(always)]
    unsafe fn store(p: *mut f32, v: f32) {
        unsafe { *p = v }
    }
    #[inline(always)]
    unsafe fn add(a: f32, b: f32) -> f32 {
        a + b
    }
    #[inline(always)]
    unsafe fn mul(a: f32, b: f32) -> f32 {
        a * b
    }
}

#[cfg(target_arch = "x86_64")]
struct Avx512;

#[cfg(target_arch = "x86_64")]
impl Simd for Avx512 {
    type V = std::arch::x86_64::__m512;
    const LANES: usize = 16;
    #[inline(always)]
    unsafe fn zero() -> Self::V {
        unsafe { std::arch::x86_64::_mm512_setzero_ps() }
    }
    #[inline(always)]
    unsafe fn splat(x: f32) -> Self::V {
        unsafe { std::arch::x86_64::_mm512_set1_ps(x) }
    }
    #[inline(always)]
    unsafe fn load(p: *const f32) -> Self::V {
        unsafe { std::arch::x86_64::_mm512_loadu_ps(p) }
    }
    #[inline(always)]
    unsafe fn store(p: *mut f32, v: Self::V) {
        unsafe { std::arch::x86_64::_mm512_storeu_ps(p, v) }
    }
    #[inline(always)]
    unsafe fn add(a: Self::V, b: Self::V) -> Self::V {
        unsafe { std::arch::x86_64::_mm512_add_ps(a, b) }
    }
    #[inline(always)]
    unsafe fn mul(a: Self::V, b: Self::V) -> Self::V {
        unsafe { std::arch::x86_64::_mm512_mul_ps(a, b) }
    }
}

#[cfg(target_arch = "x86_64")]
struct Avx;

#[cfg(target_arch = "x86_64")]
impl Simd for Avx {
    type V = std::arch::x86_64::__m256;
    const LANES: usize = 8;
    #[inline(always)]
    unsafe fn zero() -> Self::V {
        unsafe { std::arch::x86_64::_mm256_setzero_ps() }
    }
    #[inline(always)]
    unsafe fn splat(x: f32) -> Self::V {
        unsafe { std::arch::x86_64::_mm256_set1_ps(x) }
    }
    #[inline(always)]
    unsafe fn load(p: *const f32) -> Self::V {
        unsafe { std::arch::x86_64::_mm256_loadu_ps(p) }
    }
    #[inline(always)]
    unsafe fn store(p: *mut f32, v: Self::V) {
        unsafe { std::arch::x86_64::_mm256_storeu_ps(p, v) }
    }
    #[inline(always)]
    unsafe fn add(a: Self::V, b: Self::V) -> Self::V {
        unsafe { std::arch::x86_64::_mm256_add_ps(a, b) }
    }
    #[inline(always)]
    unsafe fn mul(a: Self::V, b: Self::V) -> Self::V {
        unsafe { std::arch::x86_64::_mm256_mul_ps(a, b) }
    }
}

#[cfg(all(target_arch = "wasm32", target_feature = "simd128"))]
struct Simd128;

#[cfg(all(target_arch = "wasm32", target_feature = "simd128"))]
impl Simd for Simd128 {
    type V = core::arch::wasm32::v128;
    const LANES: usize = 4;
    #[inline(always)]
    unsafe fn zero() -> Self::V {
        core::arch::wasm32::f32x4_splat(0.0)
    }
    #[inline(always)]
    unsafe fn splat(x: f32) -> Self::V {
        core::arch::wasm32::f32x4_splat(x)
    }
    #[inline(always)]
    unsafe fn load(p: *const f32) -> Self::V {
        unsafe { core::arch::wasm32::v128_load(p as *const Self::V) }
    }
    #[inline(always)]
    unsafe fn store(p: *mut f32, v: Self::V) {
        unsafe { core::arch::wasm32::v128_store(p as *mut Self::V, v) }
    }
    #[inline(always)]
    unsafe fn add(a: Self::V, b: Self::V) -> Self::V {
        core::arch::wasm32::f32x4_add(a, b)
    }
    #[inline(always)]
    unsafe fn mul(a: Self::V, b: Self::V) -> Self::V {
        core::arch::wasm32::f32x4_mul(a, b)
    }
}

/// Blocks the problem into `KC`-long sums and `MR×(NV·LANES)` tiles of C.
#[inline(always)]
unsafe fn drive<S: Simd, const MR: usize, const NV: usize>(p: &Problem, buf: &mut [f32]) {
    let nr = NV * S::LANES;
    let mut k0 = 0;
    while k0 < p.k {
        let kc = KC.min(p.k - k0);
        let first = k0 == 0 && !p.accumulate;
        let mut j0 = 0;
        while j0 < p.n {
            let nj = nr.min(p.n - j0);
            let (bp, ldb) = unsafe {
                if p.csb == 1 && nj == nr {
                    (p.b.add(k0 * p.rsb + j0), p.rsb)
                } else {
                    pack(p, k0, kc, j0, nj, nr, buf);
                    (buf.as_ptr(), nr)
                }
            };
            let mut i0 = 0;
            while i0 < p.m {
                let mi = MR.min(p.m - i0);
                let t = Tile {
                    kc,
                    a: unsafe { p.a.add(i0 * p.rsa + k0 * p.csa) },
                    rsa: p.rsa,
                    csa: p.csa,
                    b: bp,
                    ldb,
                    c: unsafe { p.c.add(i0 * p.rsc + j0 * p.csc) },
                    rsc: p.rsc,
                    csc: p.csc,
                    nj,
                    first,
                };
                unsafe {
                    match mi {
                        1 => micro::<S, 1, NV>(&t),
                        2 => micro::<S, 2, NV>(&t),
                        3 => micro::<S, 3, NV>(&t),
                        4 => micro::<S, 4, NV>(&t),
                        5 => micro::<S, 5, NV>(&t),
                        6 => micro::<S, 6, NV>(&t),
                        7 => micro::<S, 7, NV>(&t),
                        _ => micro::<S, 8, NV>(&t),
                    }
                }
                i0 += MR;
            }
            j0 += nr;
        }
        k0 += KC;
    }
}

/// Copies `B[k0.., j0..j0+nj]` into `kc` rows of `nr` floats, zero-padded, walking B along
/// whichever of its axes is contiguous.
#[inline(always)]
unsafe fn pack(p: &Problem, k0: usize, kc: usize, j0: usize, nj: usize, nr: usize, buf: &mut [f32]) {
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

/// One micro-kernel call: `R` rows of A against one B panel, into `R × nj` elements of C.
struct Tile {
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
}

/// Widest tile row any kernel produces (`NV·LANES`).
const MAX_NR: usize = 32;

#[inline(always)]
unsafe fn micro<S: Simd, const R: usize, const NV: usize>(t: &Tile) {
    unsafe {
        let mut acc = [[S::zero(); NV]; R];
        for kk in 0..t.kc {
            let mut bv = [S::zero(); NV];
            for (v, b) in bv.iter_mut().enumerate() {
                *b = S::load(t.b.add(kk * t.ldb + v * S::LANES));
            }
            for (r, row) in acc.iter_mut().enumerate() {
                let av = S::splat(*t.a.add(r * t.rsa + kk * t.csa));
                for (acc, b) in row.iter_mut().zip(bv) {
                    *acc = S::add(*acc, S::mul(av, b));
                }
            }
        }
        if t.csc == 1 && t.nj == NV * S::LANES {
            for (r, row) in acc.iter().enumerate() {
                for (v, acc) in row.iter().enumerate() {
                    let dst = t.c.add(r * t.rsc + v * S::LANES);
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
                    let dst = t.c.add(r * t.rsc + j * t.csc);
                    *dst = if t.first { x } else { *dst + x };
                }
            }
        }
    }
}
