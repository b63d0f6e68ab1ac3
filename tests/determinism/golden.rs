//! Golden-file comparison shared by the determinism tests.

/// Compares `actual` with the golden text `expected` (embedded with `include_str!`). Natively,
/// with `SNAKELAB_BLESS=1` (exactly `1`), rewrites `tests/fixtures/<name>` instead; any other
/// value compares, so a stray `SNAKELAB_BLESS=0` cannot re-bless a changed run.
pub fn check(name: &str, expected: &str, actual: &str) {
    #[cfg(not(target_arch = "wasm32"))]
    if std::env::var("SNAKELAB_BLESS").is_ok_and(|v| v == "1") {
        let path =
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures").join(name);
        std::fs::write(&path, actual).expect("write golden file");
        return;
    }
    assert!(
        expected.trim() == actual.trim(),
        "{name}: this build's run differs from the golden run.\n--- golden\n{expected}\n--- this build\n{actual}"
    );
}
