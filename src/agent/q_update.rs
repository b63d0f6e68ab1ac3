//! What a tabular Q-learner's last update did, with its numbers, so a page can explain a step
//! (`Q(s, a) ← Q + α (r + γ max Q(s′, ·) − Q)`) from the learner's own figures rather than
//! computing them again.

/// The raw figures [`super::q_table::QLearning`] keeps of its newest update: a few stores per
/// step in its hot loop (held to the wasm package's size limit), the rest ([`QUpdate`]: `max
/// Q(s′, ·)`, the target, the update's number) worked out from the table only when asked.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct LastStep {
    pub(crate) state: usize,
    pub(crate) action: usize,
    pub(crate) reward: f64,
    pub(crate) next_state: usize,
    pub(crate) terminated: bool,
    /// `Q(s, a)` before the update.
    pub(crate) old: f64,
    /// ε of the choice: the episode's ε when it explored, 0 for a greedy-only choice.
    pub(crate) epsilon: f64,
    /// Whether the action came from ε's uniform draw rather than the greedy rule.
    pub(crate) explored: bool,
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
    /// The highest value of `state`'s row as the table held it before the update (only
    /// `(s, a)` has changed since: it held `old`), and how many actions share it.
    fn best_before(&self, values: &[f64], actions: usize, state: usize) -> (f64, usize) {
        let (mut best, mut ties) = (f64::NEG_INFINITY, 0);
        for a in 0..actions {
            let v = if (state, a) == (self.state, self.action) {
                self.old
            } else {
                values[state * actions + a]
            };
            if v > best {
                (best, ties) = (v, 1);
            } else if v == best {
                ties += 1;
            }
        }
        (best, ties)
    }

    /// The update explained against `values`, the learner's table (`actions` columns) right
    /// after it; `update` is its number. The target is the update's own expression on the same
    /// numbers, so the same bits. A slice, not the table, so this file and `q_table.rs` do not
    /// use each other.
    pub(crate) fn explain(
        &self,
        values: &[f64],
        actions: usize,
        update: u64,
        alpha: f64,
        gamma: f64,
    ) -> QUpdate {
        let (best, ties) = self.best_before(values, actions, self.state);
        let (max_next, _) = self.best_before(values, actions, self.next_state);
        let target = if self.terminated { self.reward } else { self.reward + gamma * max_next };
        let greedy = self.old == best;
        let uniform = self.epsilon / actions as f64;
        let probability = uniform + if greedy { (1.0 - self.epsilon) / ties as f64 } else { 0.0 };
        QUpdate {
            update,
            state: self.state,
            action: self.action,
            reward: self.reward,
            next_state: self.next_state,
            terminated: self.terminated,
            old: self.old,
            max_next: (!self.terminated).then_some(max_next),
            alpha,
            gamma,
            target,
            td_error: target - self.old,
            new: values[self.state * actions + self.action],
            epsilon: self.epsilon,
            explored: self.explored,
            greedy,
            probability,
        }
    }
}
