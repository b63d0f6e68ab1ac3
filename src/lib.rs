//! snakelab: snake-like robots that learn to move by reinforcement learning, natively and in the
//! browser. The core is plain Rust; `wasm` holds the thin `#[wasm_bindgen]` facades.

pub mod agent;
pub mod codesign;
pub mod env;
pub mod error;
pub mod export;
pub mod lab;
pub mod nn;
pub mod physics;
pub mod planner;
pub mod policy;
pub mod rng;
pub mod sensors;
pub mod space;

#[cfg(target_arch = "wasm32")]
pub mod wasm;

pub use error::{Error, Result};
