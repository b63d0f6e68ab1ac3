//! Observation and action spaces, as Gymnasium names them.

use serde::{Deserialize, Serialize};

/// What an environment observes or accepts, as Gymnasium's `Discrete` and `Box`.
///
/// ```
/// use snakelab::space::Space;
///
/// let actions = Space::Discrete { n: 4 };
/// assert!(actions.contains_index(3) && !actions.contains_index(4));
/// assert_eq!(actions.size(), 4);
///
/// let observations = Space::Box { low: vec![-1.0, 0.0], high: vec![1.0, 5.0] };
/// assert!(observations.contains_vec(&[0.5, 2.5]));
/// assert!(!observations.contains_vec(&[0.5, 6.0]));
/// assert_eq!(observations.size(), 2);
/// ```
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase")]
pub enum Space {
    /// The integers `0..n`.
    Discrete {
        /// How many values.
        n: usize,
    },
    /// A box of `low.len()` floats, each inside `[low[i], high[i]]`.
    Box {
        /// Lower bounds, one per float.
        low: Vec<f32>,
        /// Upper bounds, one per float.
        high: Vec<f32>,
    },
}

impl Space {
    /// True when `x` is one of a discrete space's values (never for a box).
    pub fn contains_index(&self, x: usize) -> bool {
        matches!(self, Space::Discrete { n } if x < *n)
    }

    /// True when `x` lies in a box, bounds included (never for a discrete space).
    pub fn contains_vec(&self, x: &[f32]) -> bool {
        match self {
            Space::Box { low, high } => {
                x.len() == low.len()
                    && x.iter()
                        .zip(low.iter().zip(high))
                        .all(|(v, (lo, hi))| *v >= *lo && *v <= *hi)
            }
            Space::Discrete { .. } => false,
        }
    }

    /// Number of discrete values, or the box's dimension.
    pub fn size(&self) -> usize {
        match self {
            Space::Discrete { n } => *n,
            Space::Box { low, .. } => low.len(),
        }
    }
}
