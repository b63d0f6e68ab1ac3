//! What a tabular Q-learner's last update did, with its numbers, so a page can explain a step
//! (`Q(s, a) ← Q + α (r + γ max Q(s′, ·) − Q)`) from the learner's own figures rather than
//! computing them again.

/// The raw figures [`super::q_table::QLearning`] keeps of its newest update: a few stores per
/// step in its hot loop, the rest ([`QUpdate`]) worked out only when asked.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct LastStep {
    pub(crate) state: usize,
    pub(crate) action: usize,
    pub(crate) reward: f64,
    pub(crate) next_state: usize,
    pub(crate) terminated: bool,
    /// `Q(s, a)` before the update.
    pub(crate) old: f64,
    /// `max Q(s′, ·)` as the update read it (unused when `terminated`).
    pub(crate) max_next: f64,
    /// `r`, or `r + γ max Q(s′, ·)`, as the update computed it.
    pub(crate) target: f64,
    /// ε of the choice: the episode's ε when it explored, 0 for a greedy-only choice.
    pub(crate) epsilon: f64,
    /// Whether the action came from ε's uniform draw rather than the greedy rule.
    pub(crate) explored: bool,
    /// The update's number (the learner's update count after it).
    pub(crate) update: u64,
}

/// One Q-learning update with its numbers: `new = old + alpha · (target − old)`, where `target`
/// is `reward` at a terminal state and `reward + gamma · max_next` otherwise, and how the action
/// was chosen (ε-greedy). [`QUpdate::json`] writes it for the page.
#[derive(Clone, Debug, PartialEq)]
pub struct QUpdate {
    /// The update's number: 1 for the learner's first.
    pub update: u64,
    /// `s`, the table's row.
    pub state: usize,
    /// `a`, the table's column.
    pub action: usize,
    /// `r`.
    pub reward: f64,
    /// `s′`.
    pub next_state: usize,
    /// Whether `s′` ended the episode (then the target is `r` alone).
    pub terminated: bool,
    /// `Q(s, a)` before the update.
    pub old: f64,
    /// `max Q(s′, ·)` before the update; `None` at a terminal `s′`.
    pub max_next: Option<f64>,
    /// α.
    pub alpha: f64,
    /// γ.
    pub gamma: f64,
    /// The TD target.
    pub target: f64,
    /// The TD error, `target − old`.
    pub td_error: f64,
    /// `Q(s, a)` after the update (the table's value now).
    pub new: f64,
    /// ε the action was chosen with (0: greedy only).
    pub epsilon: f64,
    /// Whether ε's draw picked the action at random (else the greedy rule did).
    pub explored: bool,
    /// Whether the action was one of the greedy (highest-valued) ones before the update.
    pub greedy: bool,
    /// The probability ε-greedy gave the action: `ε / actions`, plus `(1 − ε) / ties` for one
    /// of the `ties` greedy actions.
    pub probability: f64,
}

impl QUpdate {
    /// The update as a JSON object, its fields in camelCase (`nextState`, `maxNext`: `null` at a
    /// terminal `s′`, `tdError`); `null` for none. Written by `format!` rather than a serde
    /// derive: the wasm package is held to a size limit (BENCHMARKS.md "Package size") and this
    /// is a fifth of the code. The numbers are finite (the table's are), and `{}` writes each
    /// in the shortest form that reads back to the same `f64`, which is valid JSON.
    pub fn json(update: Option<&QUpdate>) -> String {
        let Some(u) = update else { return "null".into() };
        let max_next = u.max_next.map_or_else(|| "null".into(), |m| m.to_string());
        format!(
            "{{\"update\":{},\"state\":{},\"action\":{},\"reward\":{},\"nextState\":{},\
             \"terminated\":{},\"old\":{},\"maxNext\":{max_next},\"alpha\":{},\"gamma\":{},\
             \"target\":{},\"tdError\":{},\"new\":{},\"epsilon\":{},\"explored\":{},\
             \"greedy\":{},\"probability\":{}}}",
            u.update,
            u.state,
            u.action,
            u.reward,
            u.next_state,
            u.terminated,
            u.old,
            u.alpha,
            u.gamma,
            u.target,
            u.td_error,
            u.new,
            u.epsilon,
            u.explored,
            u.greedy,
            u.probability
        )
    }
}

impl LastStep {
    /// The update explained against `now`, the row of `s` right after it (it differs from what
    /// the choice saw only in `a`, which held `old`). A row, not the table, so this file and
    /// `q_table.rs` do not use each other.
    pub(crate) fn explain(&self, now: &[f64], alpha: f64, gamma: f64) -> QUpdate {
        let new = now[self.action];
        // The row as the choice saw it.
        let row = now.iter().enumerate().map(|(a, &v)| if a == self.action { self.old } else { v });
        let best = row.clone().fold(f64::NEG_INFINITY, |m, v| if v > m { v } else { m });
        let ties = row.filter(|&v| v == best).count() as f64;
        let greedy = self.old == best;
        let uniform = self.epsilon / now.len() as f64;
        let probability = uniform + if greedy { (1.0 - self.epsilon) / ties } else { 0.0 };
        QUpdate {
            update: self.update,
            state: self.state,
            action: self.action,
            reward: self.reward,
            next_state: self.next_state,
            terminated: self.terminated,
            old: self.old,
            max_next: (!self.terminated).then_some(self.max_next),
            alpha,
            gamma,
            target: self.target,
            td_error: self.target - self.old,
            new,
            epsilon: self.epsilon,
            explored: self.explored,
            greedy,
            probability,
        }
    }
}
