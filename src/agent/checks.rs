//! Checks shared by the replay learners (SAC, DQN): their common config fields and the
//! observations they are handed.

use crate::error::{Error, Result, check_range};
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
    if hidden.is_empty() {
        return Err(Error::config("hidden", "needs at least one hidden layer"));
    }
    crate::nn::mlp::check_sizes("hidden", &[1].iter().chain(hidden).copied().collect::<Vec<_>>())?;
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
    check_range("gamma", gamma, 0.0, 1.0)?;
    check_range("tau", tau, 0.0, 1.0)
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
