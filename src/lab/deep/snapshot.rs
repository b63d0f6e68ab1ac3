//! Snapshots of a [`DeepLab`]: its config and its trainer's state (the learner's networks,
//! optimisers, replay and generators; the history; the step count; the generators the
//! environments start their episodes from), taken between training episodes.
//!
//! Why only between episodes: the crawler's rapier world is rebuilt from the config at every
//! reset, but mid-episode it holds solver caches (contact manifolds, warm-start impulses,
//! island order) a snapshot would have to carry bit for bit. Between episodes a restored lab is
//! exactly the lab that was saved; a page saves at its last boundary, losing at most one
//! episode.

use serde::de::IgnoredAny;
use serde::{Deserialize, Serialize};

use super::trainer::{Learner, Measured, Trainer};
use super::{DeepAdvance, DeepEpisode, DeepLab, DeepLabConfig, Session};
use crate::agent::Mode;
use crate::env::Env;
use crate::error::{Error, Result};
use crate::rng::Rng;
use crate::snapshot;

/// The `lab` a deep lab's snapshot names.
const LAB: &str = "deep";

/// A trainer's state between episodes.
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct TrainerState<S> {
    agent: S,
    history: Vec<DeepEpisode>,
    total_steps: u64,
    /// The generators the training and evaluation environments start episodes from (`None`
    /// for the crawler, whose reset draws nothing).
    env_rng: Option<Rng>,
    eval_rng: Option<Rng>,
}

impl<E, A> Trainer<E, A>
where
    E: Env<Obs = Vec<f32>> + Measured,
    A: Learner<Action = E::Action>,
{
    fn at_boundary(&self) -> bool {
        self.mode == Mode::Train && !self.runner.in_episode()
    }

    fn snapshot(&self, config: &DeepLabConfig) -> Result<Vec<u8>> {
        if !self.at_boundary() {
            return Err(Error::Snapshot(
                "a deep lab is saved between training episodes: finish the running episode \
                 first (advanceToEpisodeEnd)"
                    .into(),
            ));
        }
        let state = TrainerState {
            agent: self.agent.state(),
            history: self.history.clone(),
            total_steps: self.total_steps,
            env_rng: self.env.start_rng(),
            eval_rng: self.eval_env.start_rng(),
        };
        Ok(snapshot::encode(LAB, config, &state))
    }

    /// Puts a snapshot's state into this freshly built trainer.
    fn restore(&mut self, bytes: &[u8]) -> Result<()> {
        let (_, state): (IgnoredAny, TrainerState<A::State>) = snapshot::decode(LAB, bytes)?;
        snapshot::check_count("total_steps", state.total_steps)?;
        check_history(&state.history, state.total_steps)?;
        for (what, env, rng) in [
            ("env_rng", &mut self.env, state.env_rng),
            ("eval_rng", &mut self.eval_env, state.eval_rng),
        ] {
            match (env.start_rng().is_some(), rng) {
                (true, Some(rng)) => env.set_start_rng(rng),
                (false, None) => {}
                (wanted, _) => {
                    return Err(Error::Snapshot(format!(
                        "`state.{what}` must be {} for this task",
                        if wanted { "given" } else { "null" }
                    )));
                }
            }
        }
        self.agent.restore(state.agent)?;
        self.history = state.history;
        self.total_steps = state.total_steps;
        Ok(())
    }
}

/// A history must count its episodes from 1 and end them in step order, by the step count.
fn check_history(history: &[DeepEpisode], total_steps: u64) -> Result<()> {
    let mut last_end = 0;
    for (i, e) in history.iter().enumerate() {
        let fits = e.episode == i + 1
            && e.end_step >= last_end
            && e.end_step <= total_steps
            && e.total_reward.is_finite()
            && e.distance.is_none_or(f64::is_finite);
        if !fits {
            return Err(Error::Snapshot(format!(
                "history entry {i} (episode {}, ending at step {}) does not follow the ones \
                 before it within {total_steps} steps, or holds a non-finite figure",
                e.episode, e.end_step
            )));
        }
        last_end = e.end_step;
    }
    Ok(())
}

impl DeepLab {
    /// Trains up to `steps` environment steps like [`DeepLab::advance`] in `Mode::Train`, but
    /// stops right after a training episode ends, so the lab can be
    /// [snapshotted](DeepLab::snapshot). The steps are those `advance` would take.
    pub fn advance_to_episode_end(&mut self, steps: usize) -> Result<DeepAdvance> {
        with_trainer!(&mut self.session, t => t.advance(steps, Mode::Train, true))
    }

    /// True between training episodes (no episode running, not watching), where
    /// [`DeepLab::snapshot`] can be taken.
    pub fn at_episode_boundary(&self) -> bool {
        with_trainer!(&self.session, t => t.at_boundary())
    }

    /// The lab as bytes [`DeepLab::restore`] reads (see [`crate::snapshot`]); refused while a
    /// training or watch episode runs.
    pub fn snapshot(&self) -> Result<Vec<u8>> {
        with_trainer!(&self.session, t => t.snapshot(&self.config))
    }

    /// The lab a [`DeepLab::snapshot`] was taken of: it trains on exactly as the saved lab
    /// would have. A snapshot of another lab, version or shape, or a corrupt one, is refused
    /// with an [`Error`] naming what is wrong.
    pub fn restore(bytes: &[u8]) -> Result<DeepLab> {
        let (config, _): (DeepLabConfig, IgnoredAny) = snapshot::decode(LAB, bytes)?;
        let mut lab = DeepLab::new(config)?;
        with_trainer!(&mut lab.session, t => t.restore(bytes)?);
        Ok(lab)
    }
}
