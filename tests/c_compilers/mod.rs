//! Whether the tests that compile the C exports run: they need `cc` and `c++` (scripts/setup.sh
//! installs Debian's `build-essential` and `g++` where they are missing). A machine without them
//! fails these tests rather than passing them unrun; `SNAKELAB_SKIP_CC=1` opts out, said so on
//! stderr. Shared by `tests/export_c.rs` and `tests/maze_export.rs` (`#[path]`-included).

use std::process::Command;

/// True when the C compilers are there; false only with `SNAKELAB_SKIP_CC=1`; panics otherwise.
pub fn available(what: &str) -> bool {
    if std::env::var("SNAKELAB_SKIP_CC").is_ok_and(|v| v == "1") {
        eprintln!("SKIPPED by SNAKELAB_SKIP_CC=1: {what} is not compiled");
        return false;
    }
    for compiler in ["cc", "c++"] {
        let runs =
            Command::new(compiler).arg("--version").output().is_ok_and(|o| o.status.success());
        assert!(
            runs,
            "`{compiler}` does not run on this machine, so {what} cannot be tested: install it \
             (scripts/setup.sh does) or set SNAKELAB_SKIP_CC=1 to skip these tests on purpose"
        );
    }
    true
}
