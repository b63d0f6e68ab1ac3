//! snakelab: snake-like robots that learn to move by reinforcement learning, natively and in the
//! browser. The core is plain Rust; `wasm` holds the thin `#[wasm_bindgen]` facades.
//!
//! The crate root re-exports what a Rust user needs: the environments and their contract
//! ([`Env`], [`Step`], [`TimeLimit`]), the learners ([`Agent`], [`Runner`], [`Sac`], [`Dqn`],
//! [`QLearning`]), the labs (an environment, a learner and their history behind one object, as
//! the page drives them) and the error type. The modules hold the rest, layered bottom up:
//! `error`, `rng`, `space`, `grid`, `stats` → `nn`, `physics`, `sensors` → `env` → `agent`, `planner` →
//! `lab`, `codesign`, `export` → `wasm` (`tests/layers.rs` checks that no module reaches up).
//!
//! Sources are cited by number as in the README's References: \[1\] the light-seeking passive
//! snake, \[2\] Szklarski, Zawidzka, Zawidzki on the hyper-redundant modular crawler, \[3\] the
//! co-adapted snake robot designs, \[4\] Giri, Manandhar, Pokhrel, Nepal's autonomous agent (the
//! maze robot and the Snake game).
//!
//! ```
//! use snakelab::{Env, MazeConfig, MazeEnv, Maze, TimeLimit};
//!
//! let env = MazeEnv::new(Maze::paper_repaired(), MazeConfig::default())?;
//! let mut env = TimeLimit::new(env, 200)?;
//! let state = env.reset(Some(0));
//! let step = env.step(&2)?; // forward
//! assert!(state < 8 && step.obs < 8 && !step.terminated);
//! # Ok::<(), snakelab::Error>(())
//! ```

#![warn(missing_docs)]

pub mod agent;
pub mod codesign;
pub mod env;
pub mod error;
pub mod export;
pub mod grid;
pub mod lab;
pub mod memory;
pub mod nn;
pub mod physics;
pub mod planner;
pub mod rng;
pub mod sensors;
pub mod size;
pub mod snapshot;
pub mod space;
pub mod stats;

#[cfg(target_arch = "wasm32")]
pub mod wasm;

pub use agent::crossq::{CrossQ, CrossQConfig};
pub use agent::dqn::{Dqn, DqnConfig};
pub use agent::q_table::{QLearning, QLearningConfig, QTable};
pub use agent::sac::{Sac, SacConfig};
pub use agent::{Agent, Mode, Runner};
pub use codesign::run::CodesignRun;
pub use env::cartpole::CartPole;
pub use env::crawler::{Crawler, CrawlerConfig};
pub use env::light_snake::{LightSnakeConfig, LightSnakeEnv};
pub use env::maze::{Maze, MazeConfig, MazeEnv, MazeRobot, MazeRobotConfig};
pub use env::pendulum::Pendulum;
pub use env::serpent::{SerpentConfig, SerpentEnv};
pub use env::snake::{EndlessConfig, EndlessEnv, Game, MapConfig, MapEnv, SnakeConfig, SnakeEnv};
pub use env::{Env, Step, TimeLimit};
pub use error::{Error, Result};
pub use lab::deep::{DeepLab, DeepLabConfig};
pub use lab::light_snake::{LightSnakeLab, LightSnakeLabConfig};
pub use lab::maze::{MazeLab, MazeLabConfig};
pub use lab::snake_game::{SnakeGameLab, SnakeGameLabConfig};
pub use space::Space;
