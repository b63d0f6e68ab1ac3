//! The machinery behind [`DeepLab`](super::DeepLab): what SAC, CrossQ and DQN share in the lab (stats,
//! snapshots, updates; policy files are [`PolicyFile`]), and the trainer that steps one environment with one learner and keeps
//! the episode history.

use super::{DeepAdvance, DeepEpisode, LearnerStats};
use crate::agent::crossq::{CrossQ, CrossQState};
use crate::agent::dqn::{Dqn, DqnState};
use crate::agent::sac::{Sac, SacState, SacStats};
use crate::agent::{Agent, Mode, Runner, run_episode};
use crate::env::cartpole::CartPole;
use crate::env::crawler::Crawler;
use crate::env::pendulum::Pendulum;
use crate::env::{Env, TimeLimit};
use crate::error::Result;
use crate::lab::policy::PolicyFile;
use crate::rng::Rng;

/// The parts every learner shares in the lab.
pub(super) trait Learner: Agent<Obs = Vec<f32>> + PolicyFile {
    /// The learning state a snapshot stores.
    type State: serde::Serialize + serde::de::DeserializeOwned;
    fn state(&self) -> Self::State;
    fn restore(&mut self, state: Self::State) -> Result<()>;
    fn learner_stats(&self) -> LearnerStats;
    fn train_updates(&mut self, n: usize) -> Result<()>;
}

impl Learner for Sac {
    type State = SacState;

    fn state(&self) -> SacState {
        Sac::state(self)
    }

    fn restore(&mut self, state: SacState) -> Result<()> {
        Sac::restore(self, state)
    }

    fn learner_stats(&self) -> LearnerStats {
        sac_stats(self.stats(), self.updates(), self.alpha())
    }

    fn train_updates(&mut self, n: usize) -> Result<()> {
        (0..n).try_for_each(|_| self.update())
    }
}

impl Learner for CrossQ {
    type State = CrossQState;

    fn state(&self) -> CrossQState {
        CrossQ::state(self)
    }

    fn restore(&mut self, state: CrossQState) -> Result<()> {
        CrossQ::restore(self, state)
    }

    fn learner_stats(&self) -> LearnerStats {
        sac_stats(self.stats(), self.updates(), self.alpha())
    }

    fn train_updates(&mut self, n: usize) -> Result<()> {
        (0..n).try_for_each(|_| self.update())
    }
}

/// The figures SAC and CrossQ (which reports SAC's) both show.
fn sac_stats(s: &SacStats, updates: u64, alpha: f32) -> LearnerStats {
    LearnerStats {
        updates,
        loss: s.critic_loss,
        actor_loss: Some(s.actor_loss),
        alpha: Some(alpha),
        entropy: Some(s.entropy),
        epsilon: None,
        mean_q: s.mean_q,
    }
}

impl Learner for Dqn {
    type State = DqnState;

    fn state(&self) -> DqnState {
        Dqn::state(self)
    }

    fn restore(&mut self, state: DqnState) -> Result<()> {
        Dqn::restore(self, state)
    }

    fn learner_stats(&self) -> LearnerStats {
        let s = self.stats();
        LearnerStats {
            updates: self.updates(),
            loss: s.loss,
            actor_loss: None,
            alpha: None,
            entropy: None,
            epsilon: Some(self.epsilon()),
            mean_q: s.mean_q,
        }
    }

    fn train_updates(&mut self, n: usize) -> Result<()> {
        (0..n).try_for_each(|_| self.update())
    }
}

/// What a task's environment reports about a finished episode (read before the next reset),
/// and the generator its next episode starts from (what a snapshot keeps of it: between
/// episodes everything else is rebuilt by the reset).
pub(super) trait Measured {
    fn episode_distance(&self) -> Option<f64> {
        None
    }
    /// `None` for an environment whose reset draws nothing (the crawler rebuilds its world
    /// from the config).
    fn start_rng(&self) -> Option<Rng> {
        None
    }
    fn set_start_rng(&mut self, _rng: Rng) {}
}

impl Measured for TimeLimit<Pendulum> {
    fn start_rng(&self) -> Option<Rng> {
        Some(self.inner.rng().clone())
    }
    fn set_start_rng(&mut self, rng: Rng) {
        self.inner.set_rng(rng);
    }
}
impl Measured for TimeLimit<CartPole> {
    fn start_rng(&self) -> Option<Rng> {
        Some(self.inner.rng().clone())
    }
    fn set_start_rng(&mut self, rng: Rng) {
        self.inner.set_rng(rng);
    }
}
impl Measured for TimeLimit<Crawler> {
    fn episode_distance(&self) -> Option<f64> {
        Some(self.inner.distance() as f64)
    }
}

/// An environment, its learner, the running episode and the history.
#[derive(Debug)]
pub(super) struct Trainer<E: Env<Obs = Vec<f32>>, A> {
    pub(super) env: E,
    pub(super) eval_env: E,
    pub(super) agent: A,
    pub(super) runner: Runner<Vec<f32>>,
    pub(super) mode: Mode,
    pub(super) history: Vec<DeepEpisode>,
    pub(super) total_steps: u64,
}

impl<E, A> Trainer<E, A>
where
    E: Env<Obs = Vec<f32>> + Measured,
    A: Learner<Action = E::Action>,
{
    /// `eval_env` is a second environment like `env`, for greedy evaluations.
    pub(super) fn new(env: E, eval_env: E, agent: A) -> Self {
        Trainer {
            eval_env,
            env,
            agent,
            runner: Runner::default(),
            mode: Mode::Train,
            history: Vec::new(),
            total_steps: 0,
        }
    }

    /// Up to `steps` steps in `mode`; with `to_episode_end`, stops right after an episode ends.
    pub(super) fn advance(
        &mut self,
        steps: usize,
        mode: Mode,
        to_episode_end: bool,
    ) -> Result<DeepAdvance> {
        if mode != self.mode {
            self.runner.abandon();
            self.mode = mode;
        }
        let mut done = DeepAdvance::default();
        for _ in 0..steps {
            let ended = self.runner.step(&mut self.env, &mut self.agent, mode, None)?;
            done.steps += 1;
            if mode == Mode::Train {
                self.total_steps += 1;
            }
            if let Some(stats) = ended {
                if mode == Mode::Train {
                    self.history.push(DeepEpisode {
                        episode: self.history.len() + 1,
                        steps: stats.steps,
                        total_reward: stats.total_reward,
                        terminated: stats.terminated,
                        end_step: self.total_steps,
                        distance: self.env.episode_distance(),
                    });
                    done.episodes_finished += 1;
                    if to_episode_end {
                        break;
                    }
                } else {
                    done.greedy_episode = Some(stats);
                    break;
                }
            }
        }
        done.total_steps = self.total_steps;
        done.episode_steps = self.runner.current().steps;
        done.episode_return = self.runner.current().total_reward;
        done.last_return = self.history.last().map(|e| e.total_reward);
        let recent = &self.history[self.history.len().saturating_sub(10)..];
        done.recent_mean = (!recent.is_empty())
            .then(|| recent.iter().map(|e| e.total_reward).sum::<f64>() / recent.len() as f64);
        done.learner = self.agent.learner_stats();
        Ok(done)
    }

    /// Greedy episodes on a separate environment, seeded `seed, seed + 1, …`; the training
    /// episode and the learner's random streams are untouched.
    pub(super) fn evaluate(&mut self, episodes: usize, seed: u64) -> Result<Vec<f64>> {
        (0..episodes as u64)
            .map(|i| {
                Ok(run_episode(&mut self.eval_env, &mut self.agent, Mode::Greedy, Some(seed + i))?
                    .total_reward)
            })
            .collect()
    }
}
