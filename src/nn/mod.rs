//! Small dense neural networks in f32, built for reinforcement learning in the browser: exact
//! (gradient-checked), the same bits on every target, and fast at the sizes RL uses (batches
//! of 256, layers of 64–256).

pub mod activation;
pub mod adam;
pub mod batch_renorm;
pub mod dist;
mod elementwise;
pub mod gemm;
pub mod loss;
pub mod mlp;
pub mod nets;
pub mod renorm_critic;

pub use activation::Activation;
pub use adam::{Adam, AdamState};
pub use batch_renorm::{BatchRenorm, NormMode, RenormSettings};
pub use mlp::{Mlp, Tape, polyak};
pub use nets::{Actor, Critic, Exploration, QNet};
pub use renorm_critic::{RenormCritic, RenormLayout};
