//! Blessing: `SNAKELAB_BLESS=1` (exactly `1`) rewrites generated and golden files instead of
//! comparing with them. Shared by the tests that own such files (`#[path]`-included, not a test
//! of its own). A blessing run names every file it wrote and then fails, so that a re-bless is
//! never mistaken for a pass: review `git diff`, then run again without the variable.

use std::path::PathBuf;

/// Whether this run rewrites the files. Any other value than `1` compares, so a stray
/// `SNAKELAB_BLESS=0` cannot re-bless a changed run.
pub fn blessing() -> bool {
    std::env::var("SNAKELAB_BLESS").is_ok_and(|v| v == "1")
}

/// Writes each `(path, contents)`, prints the paths, and fails the test that blessed them.
pub fn write_and_fail(files: &[(PathBuf, String)]) -> ! {
    for (path, contents) in files {
        std::fs::write(path, contents)
            .unwrap_or_else(|e| panic!("SNAKELAB_BLESS=1: writing {}: {e}", path.display()));
    }
    let names: Vec<String> = files.iter().map(|(path, _)| path.display().to_string()).collect();
    let list = names.join("\n  ");
    eprintln!("SNAKELAB_BLESS=1 wrote:\n  {list}");
    panic!(
        "SNAKELAB_BLESS=1 wrote {} file(s) instead of comparing:\n  {list}\nthis is not a pass: \
         review `git diff`, then run again without SNAKELAB_BLESS",
        files.len()
    );
}
