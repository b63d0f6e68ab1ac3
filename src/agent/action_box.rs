//! The box a continuous-action learner (SAC, CrossQ) acts in: its policy's actions are
//! squashed into `[-1, 1]` and scaled into the action space's box, and the replay stores them
//! back in `[-1, 1]`.

use crate::error::{Error, Result};
use crate::space::Space;

/// The box `(low, high)` an action space must be: non-empty, finite, with `low < high`
/// everywhere; `algo` names the learner in the error.
pub(crate) fn action_box(space: &Space, algo: &str) -> Result<(Vec<f32>, Vec<f32>)> {
    match space {
        Space::Box { low, high }
            if !low.is_empty()
                && low.iter().zip(high).all(|(l, h)| l.is_finite() && h.is_finite() && l < h) =>
        {
            Ok((low.clone(), high.clone()))
        }
        Space::Box { .. } => Err(Error::config(
            "action_space",
            format!("{algo} needs a non-empty action box with finite bounds, low < high"),
        )),
        Space::Discrete { n } => Err(Error::config(
            "action_space",
            format!(
                "{algo} needs continuous actions, this space is discrete ({n} actions): use DQN"
            ),
        )),
    }
}

/// An action from `[-1, 1]` into the box `(low, high)`.
pub(crate) fn from_unit(low: &[f32], high: &[f32], unit: &[f32]) -> Vec<f32> {
    unit.iter()
        .zip(low.iter().zip(high))
        .map(|(&a, (&lo, &hi))| lo + 0.5 * (a + 1.0) * (hi - lo))
        .collect()
}

/// An action of the box `(low, high)` back in `[-1, 1]`, for storage (SB3's `scale_action`).
pub(crate) fn to_unit(low: &[f32], high: &[f32], action: &[f32], out: &mut Vec<f32>) {
    out.clear();
    out.extend(
        action
            .iter()
            .zip(low.iter().zip(high))
            .map(|(&a, (&lo, &hi))| (2.0 * (a - lo) / (hi - lo) - 1.0).clamp(-1.0, 1.0)),
    );
}
