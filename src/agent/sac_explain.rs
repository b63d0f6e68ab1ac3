//! What a SAC-family learner (SAC, CrossQ) makes of one decision and where its training stands,
//! with its numbers, so a page can explain a step from the learner's own figures: the twin
//! critics' Q of the action taken, the temperature α, the policy's Gaussian at that state, and
//! the last gradient step's losses. The losses are the ones the update already keeps
//! ([`super::sac::SacStats`]); the rest is worked out only when asked, by evaluation passes that
//! change nothing the learner trains with (no tape, generator or running statistic of its own).

use crate::agent::action_box::from_unit;
use crate::agent::checks::check_obs;
use crate::error::Result;
use crate::nn::Actor;

/// One decision explained: at observation `s` the action `a` was taken; the critics value it
/// at `q`; the policy at `s` is `tanh(N(mean, std²))` scaled into the action box. Every vector
/// holds one number per action (the crawler: per joint). [`SacExplain::json`] writes it for the
/// page.
#[derive(Clone, Debug, PartialEq)]
pub struct SacExplain {
    /// Gradient steps taken so far (0 before the first: then the losses are 0).
    pub update: u64,
    /// Environment steps observed.
    pub steps: u64,
    /// Steps of uniform random warm-up before the first gradient step.
    pub learning_starts: usize,
    /// `Q₁(s, a)` and `Q₂(s, a)` of the action taken, the critics as they are now (CrossQ's in
    /// evaluation mode).
    pub q: [f32; 2],
    /// The temperature α now.
    pub alpha: f32,
    /// The last gradient step's critic loss (both critics' `½·mse`, summed).
    pub critic_loss: f32,
    /// The last actor step's loss, `mean(α·logp − min Q(s, π(s)))`.
    pub actor_loss: f32,
    /// The action taken, in the action space's units.
    pub action: Vec<f32>,
    /// The policy's Gaussian mean at `s`, before the tanh.
    pub mean: Vec<f32>,
    /// Its standard deviation ([`Actor::gaussian`]).
    pub std: Vec<f32>,
    /// The greedy action `tanh(mean)`, in the action space's units.
    pub greedy: Vec<f32>,
    /// `tanh(mean − std)` and `tanh(mean + std)` in the action space's units: the ±σ band.
    pub band_low: Vec<f32>,
    /// See `band_low`.
    pub band_high: Vec<f32>,
    /// The action box.
    pub low: Vec<f32>,
    /// See `low`.
    pub high: Vec<f32>,
}

/// What a learner hands [`SacExplain::new`]: its figures and its box; the rest it works out.
/// Filled from a learner's fields by [`explain_sac_family`].
pub(crate) struct Figures<'a> {
    pub(crate) update: u64,
    pub(crate) steps: u64,
    pub(crate) learning_starts: usize,
    pub(crate) alpha: f32,
    pub(crate) critic_loss: f32,
    pub(crate) actor_loss: f32,
    pub(crate) low: &'a [f32],
    pub(crate) high: &'a [f32],
}

/// `SacExplain::new` for the SAC-family learner `$learner` (a `&Sac` or a `&CrossQ`) at
/// `($obs, $action)`, its critics evaluated by `$q` (as [`SacExplain::new`] takes it): the one
/// place that reads a learner's [`Figures`]. A macro rather than a function because what the
/// two learners share is their fields' names and meanings (`updates`, `steps`,
/// `config.learning_starts`, `stats`, `actor`, `low`, `high`), not a type; a trait would have
/// each write the same accessors out again. It expands inside the learner's own module, whose
/// private fields it reads.
macro_rules! explain_sac_family {
    ($learner:expr, $obs:expr, $action:expr, $q:expr) => {{
        let learner = $learner;
        let figures = $crate::agent::sac_explain::Figures {
            update: learner.updates,
            steps: learner.steps,
            learning_starts: learner.config.learning_starts,
            alpha: learner.alpha(),
            critic_loss: learner.stats.critic_loss,
            actor_loss: learner.stats.actor_loss,
            low: &learner.low,
            high: &learner.high,
        };
        $crate::agent::sac_explain::SacExplain::new(figures, &learner.actor, $obs, $action, $q)
    }};
}
pub(crate) use explain_sac_family;

impl SacExplain {
    /// The decision `(obs, action)` explained by `actor` and `q`, which evaluates both critics
    /// at `(obs, action in [-1, 1])`. Refuses an observation or action of the wrong length or
    /// with a non-finite number.
    pub(crate) fn new(
        f: Figures<'_>,
        actor: &Actor,
        obs: &[f32],
        action: &[f32],
        q: impl FnOnce(&[f32]) -> [f32; 2],
    ) -> Result<SacExplain> {
        check_obs("observation", obs, actor.obs_dim())?;
        check_obs("action", action, f.low.len())?;
        let mut unit = Vec::new();
        crate::agent::action_box::to_unit(f.low, f.high, action, &mut unit);
        let (mean, std) = actor.gaussian(obs);
        let squash = |shift: f32| -> Vec<f32> {
            let u: Vec<f32> =
                mean.iter().zip(&std).map(|(&m, &s)| libm::tanhf(m + shift * s)).collect();
            from_unit(f.low, f.high, &u)
        };
        Ok(SacExplain {
            update: f.update,
            steps: f.steps,
            learning_starts: f.learning_starts,
            q: q(&unit),
            alpha: f.alpha,
            critic_loss: f.critic_loss,
            actor_loss: f.actor_loss,
            action: action.to_vec(),
            greedy: squash(0.0),
            band_low: squash(-1.0),
            band_high: squash(1.0),
            mean,
            std,
            low: f.low.to_vec(),
            high: f.high.to_vec(),
        })
    }

    /// As a JSON object, its fields in camelCase (`learningStarts`, `criticLoss`, `bandLow`);
    /// `null` for none; a non-finite number (a diverged critic) as `null`. Written by `format!`
    /// rather than a serde derive, as [`super::q_update::QUpdate::json`] is, for the wasm
    /// package's size; `{}` writes each `f32` in the shortest form that reads back to it.
    pub fn json(explain: Option<&SacExplain>) -> String {
        let Some(e) = explain else { return "null".into() };
        let num = |v: f32| if v.is_finite() { v.to_string() } else { "null".into() };
        let list =
            |vs: &[f32]| format!("[{}]", vs.iter().map(|&v| num(v)).collect::<Vec<_>>().join(","));
        format!(
            "{{\"update\":{},\"steps\":{},\"learningStarts\":{},\"q\":{},\"alpha\":{},\
             \"criticLoss\":{},\"actorLoss\":{},\"action\":{},\"mean\":{},\"std\":{},\
             \"greedy\":{},\"bandLow\":{},\"bandHigh\":{},\"low\":{},\"high\":{}}}",
            e.update,
            e.steps,
            e.learning_starts,
            list(&e.q),
            num(e.alpha),
            num(e.critic_loss),
            num(e.actor_loss),
            list(&e.action),
            list(&e.mean),
            list(&e.std),
            list(&e.greedy),
            list(&e.band_low),
            list(&e.band_high),
            list(&e.low),
            list(&e.high)
        )
    }
}
