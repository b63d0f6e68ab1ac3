//! Golden-file comparison shared by the determinism tests.

/// Compares `actual` with the golden text `expected` (embedded with `include_str!`). Natively,
/// with `SNAKELAB_BLESS=1`, rewrites `tests/fixtures/<name>` instead.
pub fn check(name: &str, expected: &str, actual: &str) {
    #[cfg(not(target_arch = "wasm32"))]
    if std::env::var_os("SNAKELAB_BLESS").is_some() {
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
