//! State-visit and transition counts over the light snake's graph nodes (the paper's Figs. 11–12).

use serde::{Deserialize, Serialize};

use crate::env::light_snake::GRAPH_NODES;

/// Visit and transition counts over the 36 graph nodes (35 states, then out-of-view).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct StateGraph {
    /// `visits[node]`: decisions taken from `node`.
    pub visits: Vec<u64>,
    /// `transitions[from * 36 + to]`.
    pub transitions: Vec<u64>,
}

impl Default for StateGraph {
    fn default() -> Self {
        StateGraph { visits: vec![0; GRAPH_NODES], transitions: vec![0; GRAPH_NODES * GRAPH_NODES] }
    }
}

impl StateGraph {
    /// Counts one transition from state node `from` to `to`.
    pub fn record(&mut self, from: usize, to: usize) {
        self.visits[from] += 1;
        self.transitions[from * GRAPH_NODES + to] += 1;
    }

    /// Transitions counted.
    pub fn total(&self) -> u64 {
        self.visits.iter().sum()
    }

    /// Visits as a probability distribution (all zeros when empty).
    pub fn distribution(&self) -> Vec<f64> {
        let total = self.total().max(1) as f64;
        self.visits.iter().map(|&v| v as f64 / total).collect()
    }

    /// Total variation distance between the two visit distributions, in [0, 1].
    pub fn total_variation(&self, other: &StateGraph) -> f64 {
        0.5 * self
            .distribution()
            .iter()
            .zip(other.distribution())
            .map(|(p, q)| (p - q).abs())
            .sum::<f64>()
    }

    /// Adds `other`'s counts to these.
    pub fn merge(&mut self, other: &StateGraph) {
        for (a, b) in self.visits.iter_mut().zip(&other.visits) {
            *a += b;
        }
        for (a, b) in self.transitions.iter_mut().zip(&other.transitions) {
            *a += b;
        }
    }
}
