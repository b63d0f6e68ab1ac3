//! The memory one lab may ask for, checked from its config before anything is allocated.
//!
//! A wasm instance that runs out of memory (or whose 32-bit `usize` wraps while a size is
//! multiplied) traps and loses everything the page has learned, so sizes that scale with a
//! config are multiplied here in `u64`, with checked arithmetic, and compared to a limit the
//! target can really give. Under the wasm limit every count also fits a 32-bit `usize`.

use crate::error::{Error, Result};

/// Bytes one lab may reserve: 1 GiB in wasm (a 32-bit address space of 4 GiB shared with the
/// page's other labs and the allocator's slack), 8 GiB natively.
pub const MEMORY_LIMIT: u64 = if cfg!(target_arch = "wasm32") { 1 << 30 } else { 8 << 30 };

/// Bytes per stored number (`f32`).
pub const FLOAT_BYTES: u64 = 4;

/// The product of `factors`, or an `InvalidConfig` naming `field` when it overflows `u64`.
pub fn product(field: &'static str, factors: &[u64]) -> Result<u64> {
    factors.iter().try_fold(1u64, |acc, &f| acc.checked_mul(f)).ok_or_else(|| {
        Error::config(field, format!("the product of {factors:?} overflows a 64-bit size"))
    })
}

/// The sum of `terms`, or an `InvalidConfig` naming `field` when it overflows `u64`.
pub fn sum(field: &'static str, terms: &[u64]) -> Result<u64> {
    terms.iter().try_fold(0u64, |acc, &t| acc.checked_add(t)).ok_or_else(|| {
        Error::config(field, format!("the sum of {terms:?} overflows a 64-bit size"))
    })
}

/// Refuses `bytes` over [`MEMORY_LIMIT`] with `Error::TooLarge`; `what` says what needs them.
pub fn check(what: impl FnOnce() -> String, bytes: u64) -> Result<()> {
    if bytes > MEMORY_LIMIT {
        Err(Error::TooLarge { what: what(), bytes, limit: MEMORY_LIMIT })
    } else {
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn products_and_sums_refuse_overflow() {
        assert_eq!(product("x", &[3, 4]), Ok(12));
        assert!(matches!(
            product("x", &[u64::MAX, 2]),
            Err(Error::InvalidConfig { field, .. }) if field == "x"
        ));
        assert!(
            matches!(sum("y", &[u64::MAX, 1]), Err(Error::InvalidConfig { field, .. }) if field == "y")
        );
    }
}
