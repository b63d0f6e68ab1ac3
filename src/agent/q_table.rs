//! Tabular Q-learning with an ε-greedy behaviour policy.

use serde::{Deserialize, Serialize};

use crate::agent::q_update::{LastStep, QUpdate};
use crate::agent::{Agent, EpisodeStats, Transition};
use crate::env::tabular::{ModelCursor, TabularModel};
use crate::error::{Error, Result, check_range};
use crate::memory;
use crate::rng::Rng;

/// ε after `k` finished episodes is `max(min, start · decay^k)`.
#[cfg_attr(feature = "ts", derive(specta::Type))]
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
    /// ε after `episodes_done` finished episodes.
    pub fn at(&self, episodes_done: usize) -> f64 {
        let decayed = self.start * libm::pow(self.decay, episodes_done.min(100_000) as f64);
        decayed.max(self.min)
    }

    /// Refuses values outside `[0, 1]`, naming the field.
    pub fn validate(&self) -> Result<()> {
        check_range("epsilon.start", self.start, 0.0, 1.0)?;
        check_range("epsilon.decay", self.decay, 0.0, 1.0)?;
        check_range("epsilon.min", self.min, 0.0, 1.0)
    }
}

/// Q-learning's settings; `Default` is the paper's.
#[cfg_attr(feature = "ts", derive(specta::Type))]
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
        QLearningConfig {
            learning_rate: 0.05,
            discount: 0.9,
            epsilon: EpsilonSchedule::default(),
            initial_value: 0.0,
        }
    }
}

impl QLearningConfig {
    /// The paper's table settings (the default).
    pub fn paper() -> Self {
        Self::default()
    }

    /// The paper's other description: exploration starts at ε = 1 and decays by 0.9.
    pub fn paper_explore_first() -> Self {
        QLearningConfig {
            epsilon: EpsilonSchedule { start: 1.0, ..EpsilonSchedule::default() },
            ..Self::default()
        }
    }

    /// A preset by name: `paper` or `paper-explore-first`.
    pub fn preset(name: &str) -> Result<Self> {
        match name {
            "paper" => Ok(Self::paper()),
            "paper-explore-first" => Ok(Self::paper_explore_first()),
            other => Err(Error::config(
                "preset",
                format!("unknown preset '{other}' (known: paper, paper-explore-first)"),
            )),
        }
    }

    /// Refuses settings out of range, naming the field.
    pub fn validate(&self) -> Result<()> {
        check_range("learning_rate", self.learning_rate, 0.0, 1.0)?;
        check_range("discount", self.discount, 0.0, 1.0)?;
        check_range("initial_value", self.initial_value, -1e9, 1e9)?;
        self.epsilon.validate()
    }
}

/// Entries are finite (`QTable::validate`), so plain comparisons do; `f64::max` is a call to
/// `fmax` in wasm and took a fifth of the training time there.
#[inline(always)]
fn row_max(row: &[f64]) -> f64 {
    let mut best = row[0];
    for &v in &row[1..] {
        if v > best {
            best = v;
        }
    }
    best
}

/// `values[state * actions + action]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct QTable {
    /// Rows: one per state.
    pub states: usize,
    /// Columns: one per action.
    pub actions: usize,
    /// `states × actions` values, row-major.
    pub values: Vec<f64>,
}

impl QTable {
    /// A `states × actions` table with every entry `initial`; refuses an empty shape or one over
    /// the memory limit.
    pub fn new(states: usize, actions: usize, initial: f64) -> Result<QTable> {
        if states == 0 || actions == 0 {
            return Err(Error::config(
                "q_table",
                format!("needs at least one state and one action, got {states}x{actions}"),
            ));
        }
        let bytes = memory::product(
            "q_table",
            &[states as u64, actions as u64, std::mem::size_of::<f64>() as u64],
        )?;
        memory::check(|| format!("a Q-table of {states} states × {actions} actions"), bytes)?;
        Ok(QTable { states, actions, values: vec![initial; states * actions] })
    }

    /// The values of `state`'s actions.
    ///
    /// # Panics
    /// If `state` is not below `states` (a caller's bug).
    pub fn row(&self, state: usize) -> &[f64] {
        &self.values[state * self.actions..(state + 1) * self.actions]
    }

    /// The highest value in `state`'s row.
    pub fn max(&self, state: usize) -> f64 {
        row_max(self.row(state))
    }

    /// The first action with the highest value (what a deployed table does, ties included).
    pub fn argmax(&self, state: usize) -> usize {
        let row = self.row(state);
        (0..row.len()).fold(0, |best, a| if row[a] > row[best] { a } else { best })
    }

    /// Checks shape and finiteness, for tables that come from files.
    pub fn validate(&self) -> Result<()> {
        // A file's sizes are anyone's numbers: their product may overflow `usize`.
        let cells = self.states.checked_mul(self.actions);
        if cells != Some(self.values.len()) {
            return Err(Error::ShapeMismatch {
                what: "q-table values",
                expected: match cells {
                    Some(n) => format!("{n} = {}x{}", self.states, self.actions),
                    None => format!("{}x{} (more than memory holds)", self.states, self.actions),
                },
                got: self.values.len().to_string(),
            });
        }
        if let Some(i) = self.values.iter().position(|v| !v.is_finite()) {
            return Err(Error::PolicyFile(format!(
                "values[{i}] is {}, not a finite number",
                self.values[i]
            )));
        }
        Ok(())
    }
}

/// How [`QLearning::run_model`] runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ModelRun {
    /// Most steps to take.
    pub steps: usize,
    /// Episodes are truncated after this many steps.
    pub max_steps: usize,
    /// Update the table (training); false runs the policy as it is.
    pub learn: bool,
    /// ε-greedy (true) or greedy (false) actions.
    pub explore: bool,
    /// Return as soon as an episode ends.
    pub stop_after_episode: bool,
}

/// A Q-learner's state for a lab snapshot (the settings come from the lab's config).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct QLearningState {
    table: QTable,
    rng: Rng,
    episodes_done: usize,
    epsilon: f64,
    updates: u64,
}

/// Tabular Q-learning: `Q(s, a) += α·(r + γ·max Q(s', ·) − Q(s, a))`, acting ε-greedily.
///
/// ```
/// use snakelab::agent::q_table::{QLearning, QLearningConfig};
/// use snakelab::agent::{Agent, Transition};
///
/// let mut q = QLearning::new(2, 2, QLearningConfig::paper(), 3)?;
/// // In state 0, action 1 pays 1 and ends the episode.
/// let (obs, action, next_obs) = (&0, &1, &1);
/// let t = Transition { obs, action, reward: 1.0, next_obs, terminated: true, truncated: false };
/// for _ in 0..20 {
///     q.observe(&t)?;
/// }
/// assert_eq!(q.table().argmax(0), 1);
/// assert_eq!(q.act(&0, false)?, 1);
/// assert!(q.act(&2, false).is_err(), "there is no state 2");
/// # Ok::<(), snakelab::error::Error>(())
/// ```
#[derive(Clone, Debug)]
pub struct QLearning {
    config: QLearningConfig,
    table: QTable,
    rng: Rng,
    episodes_done: usize,
    /// ε for the running episode, cached: `act` runs every step and `pow` is not cheap.
    epsilon: f64,
    updates: u64,
    /// The newest choice's ε (0 when it could not explore) and whether it explored, for the
    /// update that follows it.
    chose: (f64, bool),
    /// The newest update's figures (not saved: a restored learner has none until it learns).
    last: Option<LastStep>,
}

impl QLearning {
    /// A table of `states × actions` entries at `config.initial_value`; ε's draws follow from
    /// `seed`.
    pub fn new(
        states: usize,
        actions: usize,
        config: QLearningConfig,
        seed: u64,
    ) -> Result<QLearning> {
        config.validate()?;
        let table = QTable::new(states, actions, config.initial_value)?;
        let epsilon = config.epsilon.at(0);
        Ok(QLearning {
            config,
            table,
            rng: Rng::seed(seed),
            episodes_done: 0,
            epsilon,
            updates: 0,
            chose: (0.0, false),
            last: None,
        })
    }

    /// What the newest update did, with its numbers (`None` before the first, and after a
    /// table is loaded or restored).
    pub fn last_update(&self) -> Option<QUpdate> {
        let (alpha, gamma) = (self.config.learning_rate, self.config.discount);
        let (values, actions) = (&self.table.values, self.table.actions);
        self.last.map(|step| step.explain(values, actions, self.updates, alpha, gamma))
    }

    /// [`QLearning::last_update`] as the page's frames carry it ([`QUpdate::json`]).
    pub fn last_update_json(&self) -> String {
        QUpdate::json(self.last_update().as_ref())
    }

    /// The learned table.
    pub fn table(&self) -> &QTable {
        &self.table
    }

    /// The settings it was made with.
    pub fn config(&self) -> &QLearningConfig {
        &self.config
    }

    /// ε for the running episode.
    pub fn epsilon(&self) -> f64 {
        self.epsilon
    }

    /// Training episodes finished.
    pub fn episodes_done(&self) -> usize {
        self.episodes_done
    }

    /// Table updates made.
    pub fn updates(&self) -> u64 {
        self.updates
    }

    /// The table, generator and counters, for a snapshot.
    pub fn state(&self) -> QLearningState {
        QLearningState {
            table: self.table.clone(),
            rng: self.rng.clone(),
            episodes_done: self.episodes_done,
            epsilon: self.epsilon,
            updates: self.updates,
        }
    }

    /// Puts back what [`QLearning::state`] took from a learner of this shape and config; the
    /// table must fit and ε be the one its episode count gives.
    pub fn restore(&mut self, state: QLearningState) -> Result<()> {
        crate::snapshot::check_count("Q-learning updates", state.updates)?;
        crate::snapshot::check_count("Q-learning episodes", state.episodes_done as u64)?;
        if state.epsilon != self.config.epsilon.at(state.episodes_done) {
            return Err(Error::Snapshot(format!(
                "ε {} is not the one {} episodes give",
                state.epsilon, state.episodes_done
            )));
        }
        self.set_table(state.table)?;
        self.rng = state.rng;
        (self.episodes_done, self.epsilon, self.updates) =
            (state.episodes_done, state.epsilon, state.updates);
        Ok(())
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
        self.last = None;
        Ok(())
    }

    fn check_state(&self, state: usize) -> Result<()> {
        if state >= self.table.states {
            return Err(Error::ShapeMismatch {
                what: "state",
                expected: format!("< {}", self.table.states),
                got: state.to_string(),
            });
        }
        Ok(())
    }

    /// ε-greedy choice; greedy ties are broken at random, so an untrained table explores evenly.
    /// `state` must be in range (callers check it).
    /// `A` is the number of actions when known at compile time (0: read it from the table), so
    /// the compiled-model loop gets straight-line code for the common 3- and 4-action tables.
    #[inline(always)]
    fn choose<const A: usize>(&mut self, state: usize, explore: bool) -> usize {
        let actions = if A == 0 { self.table.actions } else { A };
        let explored = explore && self.rng.chance(self.epsilon);
        self.chose = (if explore { self.epsilon } else { 0.0 }, explored);
        if explored {
            return self.rng.below(actions);
        }
        let row = &self.table.values[state * actions..(state + 1) * actions];
        let (mut best, mut best_action, mut ties) = (row[0], 0, 1);
        for (a, &v) in row.iter().enumerate().skip(1) {
            if v > best {
                (best, best_action, ties) = (v, a, 1);
            } else if v == best {
                ties += 1;
            }
        }
        if ties == 1 {
            return best_action;
        }
        let pick = self.rng.below(ties);
        row.iter()
            .enumerate()
            .filter(|&(_, &v)| v == best)
            .nth(pick)
            .map_or(best_action, |(a, _)| a)
    }

    /// The Q-learning update; indices must be in range (callers check them).
    #[inline(always)]
    fn learn<const A: usize>(
        &mut self,
        state: usize,
        action: usize,
        reward: f64,
        next_state: usize,
        terminated: bool,
    ) {
        let actions = if A == 0 { self.table.actions } else { A };
        let target = if terminated {
            reward
        } else {
            let row = &self.table.values[next_state * actions..(next_state + 1) * actions];
            reward + self.config.discount * row_max(row)
        };
        let q = &mut self.table.values[state * actions + action];
        let old = *q;
        *q += self.config.learning_rate * (target - old);
        self.updates += 1;
        let (epsilon, explored) = self.chose;
        self.last = Some(LastStep {
            state,
            action,
            reward,
            next_state,
            terminated,
            old,
            epsilon,
            explored,
        });
    }

    /// Runs up to `run.steps` steps on a compiled model from `cursor`, in the same act → step →
    /// update order (and with the same random draws) as [`crate::agent::Runner`] on the
    /// environment. `trail` gets the hidden states of the running episode, start first (a
    /// finished episode's stay until the next step). `on_episode` sees each finished episode
    /// with the ε it ran with. Returns the steps taken.
    pub fn run_model(
        &mut self,
        model: &TabularModel,
        cursor: &mut ModelCursor,
        run: ModelRun,
        trail: &mut Vec<u32>,
        on_episode: impl FnMut(EpisodeStats, f64),
    ) -> Result<usize> {
        if model.states() == 0
            || model.obs.iter().any(|&o| o as usize >= self.table.states)
            || model.actions != self.table.actions
        {
            return Err(Error::ShapeMismatch {
                what: "tabular model",
                expected: format!(
                    "observations < {} and {} actions",
                    self.table.states, self.table.actions
                ),
                got: format!("{} actions", model.actions),
            });
        }
        Ok(match model.actions {
            3 => self.run_model_with::<3>(model, cursor, run, trail, on_episode),
            4 => self.run_model_with::<4>(model, cursor, run, trail, on_episode),
            _ => self.run_model_with::<0>(model, cursor, run, trail, on_episode),
        })
    }

    fn run_model_with<const A: usize>(
        &mut self,
        model: &TabularModel,
        cursor: &mut ModelCursor,
        run: ModelRun,
        trail: &mut Vec<u32>,
        mut on_episode: impl FnMut(EpisodeStats, f64),
    ) -> usize {
        let ModelRun { steps, max_steps, learn, explore, stop_after_episode } = run;
        let actions = if A == 0 { model.actions } else { A };
        // A local copy keeps the cursor in registers; it is written back on every exit.
        let mut at = *cursor;
        let mut obs = model.obs[at.state as usize] as usize;
        for done in 1..=steps {
            if at.steps == 0 {
                trail.clear();
                trail.push(model.start);
            }
            let state = at.state as usize;
            let action = self.choose::<A>(obs, explore);
            let next = model.next[state * actions + action];
            let reward = model.reward[state * actions + action];
            let terminated = model.terminal[next as usize];
            let next_obs = model.obs[next as usize] as usize;
            at.steps += 1;
            at.total_reward += reward;
            let truncated = !terminated && at.steps >= max_steps;
            if learn {
                self.learn::<A>(obs, action, reward, next_obs, terminated);
            }
            trail.push(next);
            if terminated || truncated {
                let stats = EpisodeStats {
                    steps: at.steps,
                    total_reward: at.total_reward,
                    terminated,
                    truncated,
                };
                on_episode(stats, self.epsilon);
                if learn {
                    self.end_episode();
                }
                at = model.cursor();
                obs = model.obs[at.state as usize] as usize;
                if stop_after_episode {
                    *cursor = at;
                    return done;
                }
            } else {
                at.state = next;
                obs = next_obs;
            }
        }
        *cursor = at;
        steps
    }
}

impl Agent for QLearning {
    type Obs = usize;
    type Action = usize;

    fn act(&mut self, state: &usize, explore: bool) -> Result<usize> {
        self.check_state(*state)?;
        Ok(self.choose::<0>(*state, explore))
    }

    fn observe(&mut self, t: &Transition<'_, usize, usize>) -> Result<()> {
        self.check_state(*t.obs)?;
        self.check_state(*t.next_obs)?;
        if *t.action >= self.table.actions {
            return Err(Error::InvalidAction(format!(
                "{} is not in 0..{}",
                t.action, self.table.actions
            )));
        }
        self.learn::<0>(*t.obs, *t.action, t.reward, *t.next_obs, t.terminated);
        Ok(())
    }

    fn end_episode(&mut self) {
        self.episodes_done += 1;
        self.epsilon = self.config.epsilon.at(self.episodes_done);
    }
}
