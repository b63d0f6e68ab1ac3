//! A greedy run of a table, measured decision by decision: how near the light the tip stays, on
//! which side the light is, contact with pegs, and the states it passes through.

use serde::{Deserialize, Serialize};

use super::{StateGraph, end_name};
use crate::agent::Agent;
use crate::agent::q_table::QLearning;
use crate::env::light_snake::{LightSnakeConfig, LightSnakeEnv};
use crate::env::{Env, TimeLimit};
use crate::error::Result;

/// What a greedy run of a table did, decision by decision.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Evaluation {
    /// Decisions taken.
    pub decisions: usize,
    /// Physics time, s.
    pub seconds: f64,
    /// `time-limit` when it ran to the end.
    pub end: String,
    /// Tip-to-light distance after each decision: min, max, mean, m.
    pub min_distance: f32,
    /// See `min_distance`.
    pub max_distance: f32,
    /// See `min_distance`.
    pub mean_distance: f32,
    /// Share of decisions that ended with the light in view on the right (x < 2.5).
    pub light_right_fraction: f64,
    /// Share of decisions that ended with the body touching a peg.
    pub touching_fraction: f64,
    /// Movable pegs displaced by more than 1 cm by the end.
    pub pegs_moved: usize,
    /// State transitions counted during the run.
    pub graph: StateGraph,
}

impl Evaluation {
    /// Whether the run ended with the head at the light.
    pub fn reached_light(&self) -> bool {
        self.end == "reached-light"
    }
}

/// One line for reports: duration and end, distance band, light side, contact with pegs.
impl std::fmt::Display for Evaluation {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{:5.1} s {:<12} tip-to-light {:.2}-{:.2} m (mean {:.2}), light right {:3.0}%, touching pegs {:3.0}%, {} pegs pushed",
            self.seconds,
            self.end,
            self.min_distance,
            self.max_distance,
            self.mean_distance,
            100.0 * self.light_right_fraction,
            100.0 * self.touching_fraction,
            self.pegs_moved
        )
    }
}

/// Runs `agent`'s greedy policy (ties broken by its generator, so an untrained table acts at
/// random) for up to `seconds` of one trial of `config`, seeded by `seed`. Learns nothing.
pub fn evaluate(
    config: &LightSnakeConfig,
    agent: &QLearning,
    seconds: f64,
    seed: u64,
) -> Result<Evaluation> {
    let decisions = libm::round(seconds / config.decision_seconds).max(1.0) as usize;
    let mut env = TimeLimit::new(LightSnakeEnv::new(config.clone(), seed)?, decisions)?;
    let mut agent = agent.clone();
    let mut obs = env.reset(None);
    let mut graph = StateGraph::default();
    let (mut min_d, mut max_d, mut sum_d) = (f32::INFINITY, 0.0f32, 0.0f32);
    let (mut n, mut right, mut touching) = (0usize, 0usize, 0usize);
    loop {
        let action = agent.act(&obs, false)?;
        let step = env.step(&action)?;
        n += 1;
        if let Some((from, to)) = env.inner.last_transition() {
            graph.record(from, to);
        }
        let d = env.inner.tip_distance();
        min_d = min_d.min(d);
        max_d = max_d.max(d);
        sum_d += d;
        if env.inner.reading().x.is_some_and(|x| x < 2.5) {
            right += 1;
        }
        touching += env.inner.chain().touching(env.inner.world()) as usize;
        obs = step.obs;
        if step.terminated || step.truncated {
            break;
        }
    }
    Ok(Evaluation {
        decisions: n,
        seconds: env.inner.trial_time(),
        end: end_name(env.inner.trial_end()),
        min_distance: min_d,
        max_distance: max_d,
        mean_distance: sum_d / n as f32,
        light_right_fraction: right as f64 / n as f64,
        touching_fraction: touching as f64 / n as f64,
        pegs_moved: env.inner.pegs_moved(0.01),
        graph,
    })
}
