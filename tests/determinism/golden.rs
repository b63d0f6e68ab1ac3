//! Golden-file comparison shared by the determinism tests.

/// Compares `actual` with the golden text `expected` (embedded with `include_str!`). Natively,
/// with `SNAKELAB_BLESS=1` (exactly `1`), rewrites `tests/fixtures/<name>` instead and fails,
/// naming it (`tests/bless`).
pub fn check(name: &str, expected: &str, actual: &str) {
    #[cfg(not(target_arch = "wasm32"))]
    if super::bless::blessing() {
        let path =
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures").join(name);
        super::bless::write_and_fail(&[(path, actual.to_string())]);
    }
    assert!(
        expected.trim() == actual.trim(),
        "{name}: this build's run differs from the golden run.\n--- golden\n{expected}\n--- this build\n{actual}"
    );
}
