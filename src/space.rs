//! Observation and action spaces, as Gymnasium names them.

use serde::{Deserialize, Serialize};

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase")]
pub enum Space {
    /// The integers `0..n`.
    Discrete { n: usize },
    /// A box of `low.len()` floats, each inside `[low[i], high[i]]`.
    Box { low: Vec<f32>, high: Vec<f32> },
}

impl Space {
    pub fn contains_index(&self, x: usize) -> bool {
        matches!(self, Space::Discrete { n } if x < *n)
    }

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
