//! Checks shared by the replay learners (SAC, CrossQ, DQN): their common config fields and the
//! observations they are handed.

use crate::error::{Error, Result, check_range};
use crate::memory::{self, FLOAT_BYTES};
use crate::space::Space;

/// The dimension of a replay learner's observation space, which must be a non-empty box;
/// `algo` names the learner in the error.
pub(crate) fn observation_box_dim(space: &Space, algo: &str) -> Result<usize> {
    match space {
        Space::Box { low, .. } if !low.is_empty() => Ok(low.len()),
        _ => Err(Error::config(
            "observation_space",
            format!("{algo} needs a non-empty box of observations"),
        )),
    }
}

/// A count that must be at least 1.
pub(crate) fn check_size(field: &'static str, value: usize) -> Result<()> {
    if value == 0 { Err(Error::config(field, "must be at least 1")) } else { Ok(()) }
}

/// The fields every replay learner has: network, step size, replay and discounting.
pub(crate) fn check_common(
    hidden: &[usize],
    learning_rate: f64,
    buffer_size: usize,
    batch_size: usize,
    gamma: f64,
    tau: f64,
) -> Result<()> {
    check_hidden("hidden", hidden)?;
    check_replay(learning_rate, buffer_size, batch_size, gamma)?;
    check_range("tau", tau, 0.0, 1.0)
}

/// Hidden layer sizes: at least one layer, each a width a network may have.
pub(crate) fn check_hidden(field: &'static str, hidden: &[usize]) -> Result<()> {
    if hidden.is_empty() {
        return Err(Error::config(field, "needs at least one hidden layer"));
    }
    crate::nn::mlp::check_sizes(field, &[1].iter().chain(hidden).copied().collect::<Vec<_>>())
}

/// Step size, replay capacity, batch size and discount, as every replay learner has them.
pub(crate) fn check_replay(
    learning_rate: f64,
    buffer_size: usize,
    batch_size: usize,
    gamma: f64,
) -> Result<()> {
    check_range("learning_rate", learning_rate, 0.0, 1.0)?;
    if learning_rate == 0.0 {
        return Err(Error::config("learning_rate", "must be positive"));
    }
    check_size("buffer_size", buffer_size)?;
    check_size("batch_size", batch_size)?;
    if batch_size > buffer_size {
        return Err(Error::config(
            "batch_size",
            format!("{batch_size} is larger than the replay capacity buffer_size = {buffer_size}"),
        ));
    }
    check_range("gamma", gamma, 0.0, 1.0)
}

/// Refuses `obs` unless it is one or more finite rows of `dim` numbers; returns the rows.
pub(crate) fn check_obs_rows(obs: &[f32], dim: usize) -> Result<usize> {
    if obs.is_empty() || !obs.len().is_multiple_of(dim) {
        return Err(Error::ShapeMismatch {
            what: "observations",
            expected: format!("a positive multiple of {dim} numbers"),
            got: obs.len().to_string(),
        });
    }
    check_obs("observations", obs, obs.len())?;
    Ok(obs.len() / dim)
}

/// Checks one observation-like vector: its length and that every entry is finite.
pub(crate) fn check_obs(what: &'static str, obs: &[f32], dim: usize) -> Result<()> {
    if obs.len() != dim {
        return Err(Error::ShapeMismatch {
            what,
            expected: format!("{dim} numbers"),
            got: format!("{} numbers", obs.len()),
        });
    }
    if let Some(i) = obs.iter().position(|v| !v.is_finite()) {
        return Err(Error::NotFinite { what, index: Some(i), value: obs[i] as f64 });
    }
    Ok(())
}

/// A reward must be a finite number.
pub(crate) fn check_reward(reward: f64) -> Result<()> {
    if reward.is_finite() {
        Ok(())
    } else {
        Err(Error::NotFinite { what: "reward", index: None, value: reward })
    }
}

/// What a replay learner will hold at its largest, checked against the memory limit from its
/// config before anything is allocated (so a wasm instance never traps halfway through a step).
pub(crate) struct Footprint<'a> {
    /// The learner, for the message (`SAC`, `DQN`).
    pub algo: &'a str,
    /// Replay capacity, transitions.
    pub capacity: usize,
    /// Numbers per observation.
    pub obs_dim: usize,
    /// Numbers per stored action.
    pub act_dim: usize,
    /// Transitions per gradient step.
    pub batch: usize,
    /// The hidden layers, for the message.
    pub hidden: &'a [usize],
    /// Every network's layer sizes, input first (targets included).
    pub nets: &'a [Vec<usize>],
}

/// Copies of each network's parameters: the weights, their gradients and Adam's two moments.
const PARAM_COPIES: u64 = 4;
/// Copies of each layer's activations per batch: the forward tape and the backward gradients.
const ACTIVATION_COPIES: u64 = 2;

impl Footprint<'_> {
    /// Refuses, with `Error::TooLarge` (or `InvalidConfig` for a size that overflows), a learner
    /// whose replay, networks or batch alone, or all three together, exceed the limit.
    pub(crate) fn check(&self) -> Result<()> {
        let n = |v: usize| v as u64;
        let row =
            memory::sum("buffer_size", &[n(self.obs_dim), n(self.obs_dim), n(self.act_dim), 2])?;
        let replay = memory::product("buffer_size", &[n(self.capacity), row, FLOAT_BYTES])?;
        memory::check(
            || format!("replay buffer of {} × {} observations", self.capacity, self.obs_dim),
            replay,
        )?;
        let mut params = 0u64;
        let mut widths = 0u64;
        for sizes in self.nets {
            for pair in sizes.windows(2) {
                let layer = memory::sum(
                    "hidden",
                    &[memory::product("hidden", &[n(pair[0]), n(pair[1])])?, n(pair[1])],
                )?;
                params = memory::sum("hidden", &[params, layer])?;
            }
            widths = memory::sum("hidden", &[widths, sizes.iter().map(|&s| n(s)).sum()])?;
        }
        let nets = memory::product("hidden", &[params, PARAM_COPIES, FLOAT_BYTES])?;
        memory::check(
            || {
                format!(
                    "{} {} networks with hidden layers {:?} ({params} parameters each with its gradient and Adam moments)",
                    self.algo,
                    self.nets.len(),
                    self.hidden
                )
            },
            nets,
        )?;
        let batch = memory::product(
            "batch_size",
            &[
                n(self.batch),
                memory::sum(
                    "batch_size",
                    &[row, memory::product("hidden", &[widths, ACTIVATION_COPIES])?],
                )?,
                FLOAT_BYTES,
            ],
        )?;
        memory::check(
            || {
                format!(
                    "a batch of {} transitions through hidden layers {:?}",
                    self.batch, self.hidden
                )
            },
            batch,
        )?;
        let total = memory::sum("buffer_size", &[replay, nets, batch])?;
        memory::check(|| format!("{} (replay, networks and batch together)", self.algo), total)
    }
}
