//! Tabular Q-learning with an ε-greedy behaviour policy.

use serde::{Deserialize, Serialize};

use crate::agent::{Agent, Transition};
use crate::error::{Error, Result, check_range};
use crate::rng::Rng;

/// ε after `k` finished episodes is `max(min, start · decay^k)`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct EpsilonSchedule {
    /// ε for the first episode. Default 0.1 (the paper's).
    pub start: f64,
    /// Factor applied after every episode. Default 0.9 (the paper's).
    pub decay: f64,
    /// Floor. Default 0.
    pub min: f64,
}

impl Default for EpsilonSchedule {
    fn default() -> Self {
        EpsilonSchedule { start: 0.1, decay: 0.9, min: 0.0 }
    }
}

impl EpsilonSchedule {
    pub fn at(&self, episodes_done: usize) -> f64 {
        let decayed = self.start * libm::pow(self.decay, episodes_done.min(100_000) as f64);
        decayed.max(self.min)
    }

    pub fn validate(&self) -> Result<()> {
        check_range("epsilon.start", self.start, 0.0, 1.0)?;
        check_range("epsilon.decay", self.decay, 0.0, 1.0)?;
        check_range("epsilon.min", self.min, 0.0, 1.0)
    }
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct QLearningConfig {
    /// α. Default 0.05 (the paper's).
    pub learning_rate: f64,
    /// γ. Default 0.9 (the paper's).
    pub discount: f64,
    /// Default 0.1 decaying by 0.9 per episode (the paper's).
    pub epsilon: EpsilonSchedule,
    /// Value every entry starts at. Default 0.
    pub initial_value: f64,
}

impl Default for QLearningConfig {
    fn default() -> Self {
        QLearningConfig { learning_rate: 0.05, discount: 0.9, epsilon: EpsilonSchedule::default(), initial_value: 0.0 }
    }
}

impl QLearningConfig {
    /// The paper's table settings (the default).
    pub fn paper() -> Self {
        Self::default()
    }

    /// The paper's other description: exploration starts at ε = 1 and decays by 0.9.
    pub fn paper_explore_first() -> Self {
        QLearningConfig { epsilon: EpsilonSchedule { start: 1.0, ..EpsilonSchedule::default() }, ..Self::default() }
    }

    /// A preset by name: `paper` or `paper-explore-first`.
    pub fn preset(name: &str) -> Result<Self> {
        match name {
            "paper" => Ok(Self::paper()),
            "paper-explore-first" => Ok(Self::paper_explore_first()),
            other => Err(Error::config("preset", format!("unknown preset '{other}' (known: paper, paper-explore-first)"))),
        }
    }

    pub fn validate(&self) -> Result<()> {
        check_range("learning_rate", self.learning_rate, 0.0, 1.0)?;
        check_range("discount", self.discount, 0.0, 1.0)?;
        check_range("initial_value", self.initial_value, -1e9, 1e9)?;
        self.epsilon.validate()
    }
}

/// `values[state * actions + action]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct QTable {
    pub states: usize,
    pub actions: usize,
    pub values: Vec<f64>,
}

impl QTable {
    pub fn new(states: usize, actions: usize, initial: f64) -> Result<QTable> {
        if states == 0 || actions == 0 {
            return Err(Error::config("q_table", format!("needs at least one state and one action, got {states}x{actions}")));
        }
        Ok(QTable { states, actions, values: vec![initial; states * actions] })
    }

    pub fn row(&self, state: usize) -> &[f64] {
        &self.values[state * self.actions..(state + 1) * self.actions]
    }

    pub fn max(&self, state: usize) -> f64 {
        self.row(state).iter().copied().fold(f64::NEG_INFINITY, f64::max)
    }

    /// The first action with the highest value (what a deployed table does, ties included).
    pub fn argmax(&self, state: usize) -> usize {
        let row = self.row(state);
        (0..row.len()).fold(0, |best, a| if row[a] > row[best] { a } else { best })
    }

    /// Checks shape and finiteness, for tables that come from files.
    pub fn validate(&self) -> Result<()> {
        if self.values.len() != self.states * self.actions {
            return Err(Error::ShapeMismatch {
                what: "q-table values",
                expected: format!("{} = {}x{}", self.states * self.actions, self.states, self.actions),
                got: self.values.len().to_string(),
            });
        }
        if let Some(i) = self.values.iter().position(|v| !v.is_finite()) {
            return Err(Error::PolicyFile(format!("q-table entry {i} is not a finite number")));
        }
        Ok(())
    }
}

#[derive(Clone, Debug)]
pub struct QLearning {
    config: QLearningConfig,
    table: QTable,
    rng: Rng,
    episodes_done: usize,
    /// ε for the running episode, cached: `act` runs every step and `pow` is not cheap.
    epsilon: f64,
    updates: u64,
}

impl QLearning {
    pub fn new(states: usize, actions: usize, config: QLearningConfig, seed: u64) -> Result<QLearning> {
        config.validate()?;
        let table = QTable::new(states, actions, config.initial_value)?;
        let epsilon = config.epsilon.at(0);
        Ok(QLearning { config, table, rng: Rng::seed(seed), episodes_done: 0, epsilon, updates: 0 })
    }

    pub fn table(&self) -> &QTable {
        &self.table
    }

    pub fn config(&self) -> &QLearningConfig {
        &self.config
    }

    pub fn epsilon(&self) -> f64 {
        self.epsilon
    }

    pub fn episodes_done(&self) -> usize {
        self.episodes_done
    }

    pub fn updates(&self) -> u64 {
        self.updates
    }

    /// Replaces the table (after a load); the shape must match.
    pub fn set_table(&mut self, table: QTable) -> Result<()> {
        table.validate()?;
        if (table.states, table.actions) != (self.table.states, self.table.actions) {
            return Err(Error::ShapeMismatch {
                what: "q-table",
                expected: format!("{}x{}", self.table.states, self.table.actions),
                got: format!("{}x{}", table.states, table.actions),
            });
        }
        self.table = table;
        Ok(())
    }

    fn check_state(&self, state: usize) -> Result<()> {
        if state >= self.table.states {
            return Err(Error::ShapeMismatch { what: "state", expected: format!("< {}", self.table.states), got: state.to_string() });
        }
        Ok(())
    }

    /// Greedy with ties broken at random, so an untrained table explores evenly.
    fn greedy_random_ties(&mut self, state: usize) -> usize {
        let best = self.table.max(state);
        let row = self.table.row(state);
        let ties = row.iter().filter(|&&v| v == best).count();
        let mut pick = if ties > 1 { self.rng.below(ties) } else { 0 };
        for (a, &v) in row.iter().enumerate() {
            if v == best {
                if pick == 0 {
                    return a;
                }
                pick -= 1;
            }
        }
        0
    }
}

impl Agent for QLearning {
    type Obs = usize;
    type Action = usize;

    fn act(&mut self, state: &usize, explore: bool) -> Result<usize> {
        self.check_state(*state)?;
        if explore && self.rng.chance(self.epsilon) {
            return Ok(self.rng.below(self.table.actions));
        }
        Ok(self.greedy_random_ties(*state))
    }

    fn observe(&mut self, t: &Transition<'_, usize, usize>) -> Result<()> {
        self.check_state(*t.obs)?;
        self.check_state(*t.next_obs)?;
        if *t.action >= self.table.actions {
            return Err(Error::InvalidAction(format!("{} is not in 0..{}", t.action, self.table.actions)));
        }
        let target = if t.terminated { t.reward } else { t.reward + self.config.discount * self.table.max(*t.next_obs) };
        let q = &mut self.table.values[*t.obs * self.table.actions + *t.action];
        *q += self.config.learning_rate * (target - *q);
        self.updates += 1;
        Ok(())
    }

    fn end_episode(&mut self) {
        self.episodes_done += 1;
        self.epsilon = self.config.epsilon.at(self.episodes_done);
    }
}
