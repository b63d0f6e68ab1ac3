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

use std::cell::{Cell, RefCell};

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
        [Kernel::Scalar, Kernel::Avx, Kernel::Avx512, Kernel::Simd128]
            .into_iter()
            .filter(|k| k.supported())
            .collect()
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
            Kernel::Scalar => 16,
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
pub fn gemm(
    m: usize,
    n: usize,
    k: usize,
    a: &[f32],
    ta: bool,
    b: &[f32],
    tb: bool,
    c: &mut [f32],
    accumulate: bool,
) {
    gemm_with(Kernel::best(), m, n, k, a, ta, b, tb, c, accumulate)
}

/// [`gemm`] with a chosen kernel. A kernel this machine cannot run falls back to the scalar one.
#[allow(clippy::too_many_arguments)]
pub fn gemm_with(
    kernel: Kernel,
    m: usize,
    n: usize,
    k: usize,
    a: &[f32],
    ta: bool,
    b: &[f32],
    tb: bool,
    c: &mut [f32],
    accumulate: bool,
) {
    assert!(
        a.len() >= m * k && b.len() >= k * n && c.len() >= m * n,
        "gemm: slice shorter than its shape"
    );
    FLOPS.with(|f| f.set(f.get() + 2 * (m * n * k) as u64));
    if m == 0 || n == 0 {
        return;
    }
    if k == 0 {
        if !accumulate {
            c[..m * n].fill(0.0);
        }
        return;
    }
    let kernel = if kernel.supported() { kernel } else { Kernel::Scalar };
    if n <= DOT_MAX_N && !ta {
        COLS.with(|cols| dots(kernel, m, n, k, a, b, tb, c, accumulate, &mut cols.borrow_mut()));
        return;
    }
    let (rsa, csa) = if ta { (1, m) } else { (k, 1) };
    let (rsb, csb) = if tb { (1, k) } else { (n, 1) };
    let mut p = Problem {
        m,
        n,
        k,
        a: a.as_ptr(),
        rsa,
        csa,
        b: b.as_ptr(),
        rsb,
        csb,
        c: c.as_mut_ptr(),
        rsc: n,
        csc: 1,
        accumulate,
    };
    // A narrow C wastes most of each NR-wide panel; C^T = B^T·A^T is the same sums, element by
    // element, with the long side along the vectors.
    if n < kernel.nr() && m > n {
        p = p.transposed();
    }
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
        // SAFETY: the assert above bounds every index the problem touches (see `Problem`),
        // the buffers hold a packed panel of B and all of A's rows for one block of the sum,
        // and `kernel` is one this machine supports.
        unsafe { run(kernel, &p, &mut bufs) }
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
/// pairwise. Eight rows advance together so their sums overlap in the pipeline; the wider
/// instruction sets only change how the partial sums are held, not how they are added.
#[allow(clippy::too_many_arguments)]
fn dots(
    kernel: Kernel,
    m: usize,
    n: usize,
    k: usize,
    a: &[f32],
    b: &[f32],
    tb: bool,
    c: &mut [f32],
    accumulate: bool,
    cols: &mut Vec<f32>,
) {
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
    // SAFETY: `gemm_with` checked the lengths of `a` and `c`; `bt` holds `n·k` floats; and only
    // kernels this machine supports reach here.
    unsafe {
        match kernel {
            #[cfg(target_arch = "x86_64")]
            Kernel::Avx512 | Kernel::Avx => dots_avx(&d),
            #[cfg(all(target_arch = "wasm32", target_feature = "simd128"))]
            Kernel::Simd128 => d.run::<Simd128x2>(),
            _ => d.run::<Scalar8>(),
        }
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
unsafe fn dots_avx(d: &Dots) {
    unsafe { d.run::<Avx>() }
}

struct Dots {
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
    /// `S` must have [`DOT_SPLIT`] lanes: lane `l` holds partial sum `l`.
    #[inline(always)]
    unsafe fn run<S: Simd>(&self) {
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

/// Eight scalar lanes, for the portable dot products.
struct Scalar8;

impl Simd for Scalar8 {
    type V = [f32; 8];
    const LANES: usize = 8;
    #[inline(always)]
    unsafe fn zero() -> Self::V {
        [0.0; 8]
    }
    #[inline(always)]
    unsafe fn splat(x: f32) -> Self::V {
        [x; 8]
    }
    #[inline(always)]
    unsafe fn load(p: *const f32) -> Self::V {
        unsafe { std::ptr::read_unaligned(p as *const [f32; 8]) }
    }
    #[inline(always)]
    unsafe fn store(p: *mut f32, v: Self::V) {
        unsafe { std::ptr::write_unaligned(p as *mut [f32; 8], v) }
    }
    #[inline(always)]
    unsafe fn add(a: Self::V, b: Self::V) -> Self::V {
        std::array::from_fn(|l| a[l] + b[l])
    }
    #[inline(always)]
    unsafe fn mul(a: Self::V, b: Self::V) -> Self::V {
        std::array::from_fn(|l| a[l] * b[l])
    }
}

/// Two simd128 vectors as eight lanes, for the dot products.
#[cfg(all(target_arch = "wasm32", target_feature = "simd128"))]
struct Simd128x2;

#[cfg(all(target_arch = "wasm32", target_feature = "simd128"))]
impl Simd for Simd128x2 {
    type V = [core::arch::wasm32::v128; 2];
    const LANES: usize = 8;
    #[inline(always)]
    unsafe fn zero() -> Self::V {
        unsafe { [Simd128::zero(), Simd128::zero()] }
    }
    #[inline(always)]
    unsafe fn splat(x: f32) -> Self::V {
        unsafe { [Simd128::splat(x), Simd128::splat(x)] }
    }
    #[inline(always)]
    unsafe fn load(p: *const f32) -> Self::V {
        unsafe { [Simd128::load(p), Simd128::load(p.add(4))] }
    }
    #[inline(always)]
    unsafe fn store(p: *mut f32, v: Self::V) {
        unsafe {
            Simd128::store(p, v[0]);
            Simd128::store(p.add(4), v[1]);
        }
    }
    #[inline(always)]
    unsafe fn add(a: Self::V, b: Self::V) -> Self::V {
        unsafe { [Simd128::add(a[0], b[0]), Simd128::add(a[1], b[1])] }
    }
    #[inline(always)]
    unsafe fn mul(a: Self::V, b: Self::V) -> Self::V {
        unsafe { [Simd128::mul(a[0], b[0]), Simd128::mul(a[1], b[1])] }
    }
}

/// Floating-point operations (`2·m·n·k` per call) this thread's products have done, so a
/// benchmark can tell what fraction of the kernel's speed a whole training step reaches.
pub fn flop_count() -> u64 {
    FLOPS.with(Cell::get)
}

thread_local! {
    static FLOPS: Cell<u64> = const { Cell::new(0) };
    /// Packing space. One per thread; the crate never shares it.
    static PACK: RefCell<Buffers> = const { RefCell::new(Buffers { a: Vec::new(), b: Vec::new() }) };
    /// op(B)'s columns, made contiguous for [`dots`].
    static COLS: RefCell<Vec<f32>> = const { RefCell::new(Vec::new()) };
}

/// Packed copies of A's rows (`⌈m/MR⌉·MR × KC`) and one panel of B (`KC × NR`).
struct Buffers {
    a: Vec<f32>,
    b: Vec<f32>,
}

/// Strides (in floats) from which walking a matrix across rows makes its cache lines collide
/// (512 bytes: at most eight sets of a 4 KiB-way L1 cache); below it, packing costs more than
/// it saves.
const CONFLICT_STRIDE: usize = 128;

/// Most rows any kernel's tile has.
const MAX_MR: usize = 8;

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

unsafe fn run(kernel: Kernel, p: &Problem, buf: &mut Buffers) {
    // One row (a batch-1 forward pass) has too few independent sums to hide the adder's latency
    // in a 2-vector tile: it gets a tile 8 vectors wide when C is wide enough.
    let shape = match kernel {
        #[cfg(target_arch = "x86_64")]
        Kernel::Avx512 if p.m == 1 && p.n >= 128 => &AVX512_ROW,
        #[cfg(target_arch = "x86_64")]
        Kernel::Avx512 => &AVX512,
        #[cfg(target_arch = "x86_64")]
        Kernel::Avx if p.m == 1 && p.n >= 64 => &AVX_ROW,
        #[cfg(target_arch = "x86_64")]
        Kernel::Avx => &AVX,
        #[cfg(all(target_arch = "wasm32", target_feature = "simd128"))]
        Kernel::Simd128 if p.m == 1 && p.n >= 32 => &SIMD128_ROW,
        #[cfg(all(target_arch = "wasm32", target_feature = "simd128"))]
        Kernel::Simd128 => &SIMD128,
        _ => &SCALAR,
    };
    unsafe { drive(p, buf, shape) }
}

/// A micro-kernel call on one tile; `TileShape::tiles[r - 1]` does `r` rows.
type TileFn = unsafe fn(&Tile);

/// One kernel's tile: at most `mr` rows by `nr` columns.
struct TileShape {
    mr: usize,
    nr: usize,
    tiles: &'static [TileFn],
}

/// Separate, non-inlined functions per row count, each compiled with its instruction set:
/// inlined into one loop nest, the eight variants' set-up was hoisted ahead of every call.
macro_rules! tiles {
    ($simd:ty, [$($r:literal),+] $(, $feature:literal)?) => {{
        $(#[target_feature(enable = $feature)])?
        #[inline(never)]
        unsafe fn tile<const R: usize>(t: &Tile) {
            unsafe { micro::<$simd, R>(t) }
        }
        &[$(tile::<$r> as TileFn),+]
    }};
    ($simd:ty, row $(, $feature:literal)?) => {{
        $(#[target_feature(enable = $feature)])?
        #[inline(never)]
        unsafe fn tile(t: &Tile) {
            unsafe { micro_row::<$simd>(t) }
        }
        &[tile as TileFn]
    }};
}

static SCALAR: TileShape = TileShape { mr: 4, nr: 16, tiles: tiles!(Scalar8, [1, 2, 3, 4]) };
#[cfg(target_arch = "x86_64")]
static AVX: TileShape = TileShape { mr: 6, nr: 16, tiles: tiles!(Avx, [1, 2, 3, 4, 5, 6], "avx") };
#[cfg(target_arch = "x86_64")]
static AVX_ROW: TileShape = TileShape { mr: 1, nr: 64, tiles: tiles!(Avx, row, "avx") };
#[cfg(target_arch = "x86_64")]
static AVX512: TileShape =
    TileShape { mr: 8, nr: 32, tiles: tiles!(Avx512, [1, 2, 3, 4, 5, 6, 7, 8], "avx512f") };
#[cfg(target_arch = "x86_64")]
static AVX512_ROW: TileShape = TileShape { mr: 1, nr: 128, tiles: tiles!(Avx512, row, "avx512f") };
#[cfg(all(target_arch = "wasm32", target_feature = "simd128"))]
static SIMD128: TileShape = TileShape { mr: 4, nr: 8, tiles: tiles!(Simd128, [1, 2, 3, 4]) };
#[cfg(all(target_arch = "wasm32", target_feature = "simd128"))]
static SIMD128_ROW: TileShape = TileShape { mr: 1, nr: 32, tiles: tiles!(Simd128, row) };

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

/// An x86-64 vector type through its intrinsics (only ever called from functions compiled
/// with the matching `target_feature`).
macro_rules! x86_simd {
    ($name:ident, $v:ident, $lanes:literal, $zero:ident, $set1:ident, $load:ident, $store:ident, $add:ident, $mul:ident) => {
        #[cfg(target_arch = "x86_64")]
        struct $name;

        #[cfg(target_arch = "x86_64")]
        impl Simd for $name {
            type V = std::arch::x86_64::$v;
            const LANES: usize = $lanes;
            #[inline(always)]
            unsafe fn zero() -> Self::V {
                unsafe { std::arch::x86_64::$zero() }
            }
            #[inline(always)]
            unsafe fn splat(x: f32) -> Self::V {
                unsafe { std::arch::x86_64::$set1(x) }
            }
            #[inline(always)]
            unsafe fn load(p: *const f32) -> Self::V {
                unsafe { std::arch::x86_64::$load(p) }
            }
            #[inline(always)]
            unsafe fn store(p: *mut f32, v: Self::V) {
                unsafe { std::arch::x86_64::$store(p, v) }
            }
            #[inline(always)]
            unsafe fn add(a: Self::V, b: Self::V) -> Self::V {
                unsafe { std::arch::x86_64::$add(a, b) }
            }
            #[inline(always)]
            unsafe fn mul(a: Self::V, b: Self::V) -> Self::V {
                unsafe { std::arch::x86_64::$mul(a, b) }
            }
        }
    };
}

x86_simd!(
    Avx512,
    __m512,
    16,
    _mm512_setzero_ps,
    _mm512_set1_ps,
    _mm512_loadu_ps,
    _mm512_storeu_ps,
    _mm512_add_ps,
    _mm512_mul_ps
);
x86_simd!(
    Avx,
    __m256,
    8,
    _mm256_setzero_ps,
    _mm256_set1_ps,
    _mm256_loadu_ps,
    _mm256_storeu_ps,
    _mm256_add_ps,
    _mm256_mul_ps
);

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
            let mut i0 = 0;
            while i0 < p.m {
                let mi = mr.min(p.m - i0);
                let (a, rsa, csa) = if pack_a {
                    (unsafe { bufs.a.as_ptr().add(i0 * kc) }, 1, mr)
                } else {
                    (unsafe { p.a.add(i0 * p.rsa + k0 * p.csa) }, p.rsa, p.csa)
                };
                let t = Tile {
                    kc,
                    a,
                    rsa,
                    csa,
                    b: bp,
                    ldb,
                    c: unsafe { p.c.add(i0 * p.rsc + j0 * p.csc) },
                    rsc: p.rsc,
                    csc: p.csc,
                    nj,
                    first,
                };
                unsafe { (shape.tiles[mi - 1])(&t) };
                i0 += mr;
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

/// Widest tile row any kernel produces (`NV·LANES`; the one-row tiles are the widest).
const MAX_NR: usize = 128;

/// `R ≤ 8` rows against a panel two vectors wide. The accumulators are named locals rather
/// than an array so that even the dev profile (opt-level 1, which does not unroll the loops an
/// array would need) keeps them in registers.
#[inline(always)]
unsafe fn micro<S: Simd, const R: usize>(t: &Tile) {
    let (kc, a, rsa, csa, b, ldb) = (t.kc, t.a, t.rsa, t.csa, t.b, t.ldb);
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
        write_tile::<S, 2>(t, &acc[..R]);
    }
}

/// One row against a panel eight vectors wide (see [`run`]).
#[inline(always)]
unsafe fn micro_row<S: Simd>(t: &Tile) {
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
        write_tile::<S, 8>(t, &[[c0, c1, c2, c3, c4, c5, c6, c7]]);
    }
}

/// `C = acc` (first block of the sum) or `C += acc`, straight from the vectors when the tile is
/// whole and C's rows are contiguous, else through a buffer.
#[inline(always)]
unsafe fn write_tile<S: Simd, const NV: usize>(t: &Tile, acc: &[[S::V; NV]]) {
    unsafe {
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
