//! Same seed, same numbers on every target: each module computes a seeded run and compares it
//! with the golden file written by the native build (`SNAKELAB_BLESS=1 cargo test --test
//! determinism` rewrites them, then fails: see `tests/bless`). The same file runs natively and
//! under wasm-bindgen-test, so a difference between native and wasm fails one of the two runs.

#[cfg(not(target_arch = "wasm32"))]
#[path = "../bless/mod.rs"]
mod bless;
mod codesign;
mod crawler;
mod golden;
mod learners;
mod light_snake;
mod maze;
mod py_trajectories;
mod snake_game;
mod snapshot;
