//! wasm32 built with `+simd128` (4 lanes); the build decides, so there is nothing to detect.

use core::arch::wasm32::{self, v128};

use super::Kernel;
use super::lanes::{Scalar8, Simd};
use super::narrow::Dots;
use super::tiled::{TileShape, tiles};

/// simd128, which this build always has.
pub(super) fn best() -> Kernel {
    Kernel::Simd128
}

/// Whether this machine runs a vector kernel (x86's never).
pub(super) fn supported(kernel: Kernel) -> bool {
    kernel == Kernel::Simd128
}

/// The narrow product with `kernel`'s lanes: two simd128 vectors make the eight partial sums.
///
/// # Safety
/// As [`Dots::run`].
pub(super) unsafe fn dots(kernel: Kernel, d: &Dots) {
    unsafe {
        match kernel {
            Kernel::Simd128 => d.run::<Simd128x2>(),
            Kernel::Scalar | Kernel::Avx | Kernel::Avx512 => d.run::<Scalar8>(),
        }
    }
}

/// `kernel`'s tile for an `m × n` output, or `None` for the portable one. One row (a batch-1
/// forward pass) has too few independent sums to hide the adder's latency in a 2-vector tile:
/// it gets a tile 8 vectors wide when C is wide enough.
pub(super) fn tile_shape(kernel: Kernel, m: usize, n: usize) -> Option<&'static TileShape> {
    match kernel {
        Kernel::Simd128 if m == 1 && n >= 32 => Some(&SIMD128_ROW),
        Kernel::Simd128 => Some(&SIMD128),
        Kernel::Scalar | Kernel::Avx | Kernel::Avx512 => None,
    }
}

static SIMD128: TileShape = TileShape { mr: 4, nr: 8, tiles: tiles!(Simd128, [1, 2, 3, 4]) };
static SIMD128_ROW: TileShape = TileShape { mr: 1, nr: 32, tiles: tiles!(Simd128, row) };

/// One simd128 vector.
struct Simd128;

impl Simd for Simd128 {
    type V = v128;
    const LANES: usize = 4;
    #[inline(always)]
    unsafe fn zero() -> Self::V {
        wasm32::f32x4_splat(0.0)
    }
    #[inline(always)]
    unsafe fn splat(x: f32) -> Self::V {
        wasm32::f32x4_splat(x)
    }
    #[inline(always)]
    unsafe fn load(p: *const f32) -> Self::V {
        unsafe { wasm32::v128_load(p as *const Self::V) }
    }
    #[inline(always)]
    unsafe fn store(p: *mut f32, v: Self::V) {
        unsafe { wasm32::v128_store(p as *mut Self::V, v) }
    }
    #[inline(always)]
    unsafe fn add(a: Self::V, b: Self::V) -> Self::V {
        wasm32::f32x4_add(a, b)
    }
    #[inline(always)]
    unsafe fn mul(a: Self::V, b: Self::V) -> Self::V {
        wasm32::f32x4_mul(a, b)
    }
}

/// Two simd128 vectors as eight lanes, for the dot products.
struct Simd128x2;

impl Simd for Simd128x2 {
    type V = [v128; 2];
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
