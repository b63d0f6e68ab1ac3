//! Targets without a vector kernel of ours (wasm32 without simd128, other architectures): the
//! scalar kernel only.

use super::Kernel;
use super::lanes::Scalar8;
use super::narrow::Dots;
use super::tiled::TileShape;

/// The scalar kernel, the only one here.
pub(super) fn best() -> Kernel {
    Kernel::Scalar
}

/// No vector kernel runs here.
pub(super) fn supported(_kernel: Kernel) -> bool {
    false
}

/// The narrow product with the portable lanes.
///
/// # Safety
/// As [`Dots::run`].
pub(super) unsafe fn dots(_kernel: Kernel, d: &Dots) {
    unsafe { d.run::<Scalar8>() }
}

/// Always the portable tile.
pub(super) fn tile_shape(_kernel: Kernel, _m: usize, _n: usize) -> Option<&'static TileShape> {
    None
}
