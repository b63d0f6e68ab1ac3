//! A run's fingerprint: a short hash of its effective configuration (seed included), carried by
//! every job spec and result so that a result from another run — another seed, schedule or
//! learner, a stale worker after a reset — is refused instead of being mixed into this one.

use crate::codesign::CodesignConfig;

/// FNV-1a's 64-bit offset basis and prime.
const FNV_OFFSET: u64 = 0xcbf2_9ce4_8422_2325;
const FNV_PRIME: u64 = 0x0000_0100_0000_01b3;

/// 64-bit FNV-1a of `bytes`: small, deterministic on every target, and plenty to tell runs
/// apart (it guards against mix-ups, not against forgery).
fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(FNV_OFFSET, |hash, &b| (hash ^ u64::from(b)).wrapping_mul(FNV_PRIME))
}

impl CodesignConfig {
    /// The run's fingerprint: FNV-1a of the configuration's canonical JSON (fields in declaration
    /// order, floats round-tripped), as 16 hex digits. The same config gives the same
    /// fingerprint natively and in wasm, and after a save and resume.
    pub fn fingerprint(&self) -> String {
        // Serialising plain numbers, strings and options cannot fail.
        let json = serde_json::to_string(self).unwrap_or_default();
        format!("{:016x}", fnv1a(json.as_bytes()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fnv1a_matches_its_reference_values() {
        assert_eq!(fnv1a(b""), 0xcbf2_9ce4_8422_2325);
        assert_eq!(fnv1a(b"a"), 0xaf63_dc4c_8601_ec8c);
    }

    #[test]
    fn the_seed_changes_the_fingerprint() {
        let a = CodesignConfig::default();
        let b = CodesignConfig { seed: a.seed + 1, ..a.clone() };
        assert_eq!(a.fingerprint(), a.clone().fingerprint());
        assert_ne!(a.fingerprint(), b.fingerprint());
        assert_eq!(a.fingerprint().len(), 16);
    }
}
