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
//!
//! The files: this one chooses a path and a kernel; `narrow` computes narrow outputs as dot
//! products; `tiled` blocks, packs and tiles everything else; `lanes` holds the vector
//! operations both are generic over, with the portable lanes; and one module per instruction
//! set supplies its lanes and tile shapes. Which of those modules exists is decided here, once.

mod lanes;
mod narrow;
mod tiled;

use std::cell::Cell;

/// The instruction sets this target can have. Every such module offers the same functions
/// (`best`, `supported`, `dots`, `tile_shape`), so the choice of instruction set is made in
/// these few lines and nowhere else.
#[cfg(target_arch = "x86_64")]
#[path = "x86.rs"]
mod isa;
#[cfg(all(target_arch = "wasm32", target_feature = "simd128"))]
#[path = "simd128.rs"]
mod isa;
#[cfg(not(any(target_arch = "x86_64", all(target_arch = "wasm32", target_feature = "simd128"))))]
#[path = "portable.rs"]
mod isa;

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
        isa::best()
    }

    /// Every kernel this machine can run, for tests that compare them.
    pub fn available() -> Vec<Kernel> {
        [Kernel::Scalar, Kernel::Avx, Kernel::Avx512, Kernel::Simd128]
            .into_iter()
            .filter(|k| k.supported())
            .collect()
    }

    /// Whether this machine can run the kernel (the scalar one runs everywhere).
    pub fn supported(self) -> bool {
        self == Kernel::Scalar || isa::supported(self)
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
    if n <= narrow::DOT_MAX_N && !ta {
        narrow::dots(kernel, m, n, k, a, b, tb, c, accumulate);
        return;
    }
    let (rsa, csa) = if ta { (1, m) } else { (k, 1) };
    let (rsb, csb) = if tb { (1, k) } else { (n, 1) };
    let mut p = tiled::Problem {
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
    // SAFETY: the assert above bounds every index the problem touches (see `Problem`), and
    // `kernel` is one this machine supports.
    unsafe { tiled::run(kernel, &p) }
}

/// Floating-point operations (`2·m·n·k` per call) this thread's products have done, so a
/// benchmark can tell what fraction of the kernel's speed a whole training step reaches.
pub fn flop_count() -> u64 {
    FLOPS.with(Cell::get)
}

thread_local! {
    static FLOPS: Cell<u64> = const { Cell::new(0) };
}
