//! What a DQN learner's last gradient step did, with its numbers, so a page can explain a step
//! (`y = r + γ (1 − done) max_a′ Q_target(s′, a′)`, loss `(Q(s, a) − y)²`) from the learner's own
//! figures rather than computing them again.
//!
//! The explained transition is the first of the last minibatch (row 0: the replay sampler's
//! first draw). The update keeps that row's batch entries, its `y` and the batch's loss in its
//! workspace anyway; the hot loop adds only the row's `Q(s, ·)` before the step and `Q_target(s′,
//! ·)` (a few floats copied into kept buffers), because both networks may have moved since (the
//! online one by the step itself, the target one by a refresh after it).

/// The figures [`super::dqn::Dqn::update`] keeps of its newest step besides its workspace: row
/// 0's `Q(s, ·)` before the step and `Q_target(s′, ·)` as the target was computed from.
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct LastUpdate {
    pub(crate) q_before: Vec<f32>,
    pub(crate) next_q: Vec<f32>,
    /// Environment steps observed when the step ran.
    pub(crate) step: u64,
}

/// The current state's greedy action under the online network as it is now.
#[derive(Clone, Debug, PartialEq)]
pub struct DqnGreedy {
    /// `Q(s_now, ·)`.
    pub values: Vec<f32>,
    /// `argmax_a Q(s_now, a)` (the first best, as acting picks it).
    pub action: usize,
    /// `Q(s_now, action)`.
    pub q: f32,
}

/// One DQN gradient step explained on the first transition of its minibatch: the target `y = r
/// + γ (1 − done) max_a′ Q_target(s′, a′)`, `Q(s, a)` before and after the step, that row's
/// squared error (the MSE loss averages them over the batch) and the batch's mean loss; with
/// the ε and explore/greedy of the newest environment action and the greedy action at the
/// learner's current state. Floats are the learner's `f32`s.
#[derive(Clone, Debug, PartialEq)]
pub struct DqnUpdate {
    /// The gradient step's number: 1 for the learner's first.
    pub update: u64,
    /// Environment steps observed when it ran.
    pub step: u64,
    /// Transitions in the minibatch (the explained one is its first).
    pub batch: usize,
    /// `s`, the observation as the network read it.
    pub obs: Vec<f32>,
    /// `a`.
    pub action: usize,
    /// `r`.
    pub reward: f32,
    /// Whether `s′` ended the game (then `y = r`).
    pub terminated: bool,
    /// `s′`.
    pub next_obs: Vec<f32>,
    /// γ as the target used it.
    pub gamma: f32,
    /// `Q_target(s′, ·)` as the target network gave it for this step.
    pub next_q: Vec<f32>,
    /// `argmax_a′ Q_target(s′, a′)`.
    pub next_action: usize,
    /// `max_a′ Q_target(s′, a′)`.
    pub max_next: f32,
    /// `y`, the target (the learner's own number).
    pub target: f32,
    /// `Q(s, ·)` before the step.
    pub q_before: Vec<f32>,
    /// `Q(s, a)` before the step.
    pub q_old: f32,
    /// `Q(s, a)` from the online network now: after the step (it is the newest).
    pub q_new: f32,
    /// `Q(s, a) − y` before the step.
    pub error: f32,
    /// `(Q(s, a) − y)²`: this transition's term of the loss.
    pub loss: f32,
    /// The minibatch's mean loss, `mean((Q(s_i, a_i) − y_i)²)` (the learner's number).
    pub batch_loss: f32,
    /// ε the newest environment action was chosen with (0: greedy only).
    pub epsilon: f64,
    /// Whether ε's draw picked that action at random (else the greedy rule did).
    pub explored: bool,
    /// The greedy action at the learner's current state (`None` between games).
    pub greedy: Option<DqnGreedy>,
}

/// `v` as JSON: the shortest text that reads back to the same `f64` (an `f32` widened, so a
/// reader's number is the learner's value exactly), `null` if not finite.
fn num(v: f64) -> String {
    if v.is_finite() { v.to_string() } else { "null".into() }
}

fn nums(v: &[f32]) -> String {
    let items: Vec<String> = v.iter().map(|&x| num(f64::from(x))).collect();
    format!("[{}]", items.join(","))
}

impl DqnUpdate {
    /// The update as a JSON object, its fields in camelCase (`nextObs`, `maxNext`, `qOld`,
    /// `batchLoss`; `greedy` `{values, action, q}` or `null`); `null` for none. Written by
    /// `format!` rather than a serde derive, as [`super::q_update::QUpdate::json`] is, for the
    /// wasm package's size limit.
    pub fn json(update: Option<&DqnUpdate>) -> String {
        let Some(u) = update else { return "null".into() };
        let f = |v: f32| num(f64::from(v));
        let greedy = u.greedy.as_ref().map_or_else(
            || "null".into(),
            |g| {
                format!(
                    "{{\"values\":{},\"action\":{},\"q\":{}}}",
                    nums(&g.values),
                    g.action,
                    f(g.q)
                )
            },
        );
        format!(
            "{{\"update\":{},\"step\":{},\"batch\":{},\"lossKind\":\"mse\",\"obs\":{},\"action\":{},\
             \"reward\":{},\"terminated\":{},\"nextObs\":{},\"gamma\":{},\"nextQ\":{},\
             \"nextAction\":{},\"maxNext\":{},\"target\":{},\"qBefore\":{},\"qOld\":{},\
             \"qNew\":{},\"error\":{},\"sampleLoss\":{},\"batchLoss\":{},\"epsilon\":{},\
             \"explored\":{},\"greedy\":{greedy}}}",
            u.update,
            u.step,
            u.batch,
            nums(&u.obs),
            u.action,
            f(u.reward),
            u.terminated,
            nums(&u.next_obs),
            f(u.gamma),
            nums(&u.next_q),
            u.next_action,
            f(u.max_next),
            f(u.target),
            nums(&u.q_before),
            f(u.q_old),
            f(u.q_new),
            f(u.error),
            f(u.loss),
            f(u.batch_loss),
            num(u.epsilon),
            u.explored,
        )
    }
}
