//! x86-64: AVX (8 lanes) and AVX-512F (16 lanes), detected at run time. Every function that
//! touches their intrinsics is compiled with the matching `target_feature` and only reached
//! after detection says the machine has it.

use super::Kernel;
use super::lanes::{Scalar8, Simd};
use super::narrow::Dots;
use super::tiled::{TileShape, tiles};

/// AVX-512 when the machine has it, else AVX, else the scalar kernel.
pub(super) fn best() -> Kernel {
    if std::arch::is_x86_feature_detected!("avx512f") {
        return Kernel::Avx512;
    }
    if std::arch::is_x86_feature_detected!("avx") {
        return Kernel::Avx;
    }
    Kernel::Scalar
}

/// Whether this machine runs a vector kernel (wasm's never).
pub(super) fn supported(kernel: Kernel) -> bool {
    match kernel {
        Kernel::Avx => std::arch::is_x86_feature_detected!("avx"),
        Kernel::Avx512 => std::arch::is_x86_feature_detected!("avx512f"),
        Kernel::Scalar | Kernel::Simd128 => false,
    }
}

/// The narrow product with `kernel`'s lanes. AVX-512 has no eight-lane vector of its own, so
/// both instruction sets use AVX's.
///
/// # Safety
/// As [`Dots::run`], and this machine runs `kernel`.
pub(super) unsafe fn dots(kernel: Kernel, d: &Dots) {
    unsafe {
        match kernel {
            Kernel::Avx512 | Kernel::Avx => dots_avx(d),
            Kernel::Scalar | Kernel::Simd128 => d.run::<Scalar8>(),
        }
    }
}

#[target_feature(enable = "avx")]
unsafe fn dots_avx(d: &Dots) {
    unsafe { d.run::<Avx>() }
}

/// `kernel`'s tile for an `m × n` output, or `None` for the portable one. One row (a batch-1
/// forward pass) has too few independent sums to hide the adder's latency in a 2-vector tile:
/// it gets a tile 8 vectors wide when C is wide enough.
pub(super) fn tile_shape(kernel: Kernel, m: usize, n: usize) -> Option<&'static TileShape> {
    match kernel {
        Kernel::Avx512 if m == 1 && n >= 128 => Some(&AVX512_ROW),
        Kernel::Avx512 => Some(&AVX512),
        Kernel::Avx if m == 1 && n >= 64 => Some(&AVX_ROW),
        Kernel::Avx => Some(&AVX),
        Kernel::Scalar | Kernel::Simd128 => None,
    }
}

static AVX: TileShape = TileShape { mr: 6, nr: 16, tiles: tiles!(Avx, [1, 2, 3, 4, 5, 6], "avx") };
static AVX_ROW: TileShape = TileShape { mr: 1, nr: 64, tiles: tiles!(Avx, row, "avx") };
static AVX512: TileShape =
    TileShape { mr: 8, nr: 32, tiles: tiles!(Avx512, [1, 2, 3, 4, 5, 6, 7, 8], "avx512f") };
static AVX512_ROW: TileShape = TileShape { mr: 1, nr: 128, tiles: tiles!(Avx512, row, "avx512f") };

/// An x86-64 vector type through its intrinsics (only ever called from functions compiled
/// with the matching `target_feature`).
macro_rules! x86_simd {
    ($name:ident, $v:ident, $lanes:literal, $zero:ident, $set1:ident, $load:ident, $store:ident, $add:ident, $mul:ident) => {
        struct $name;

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
