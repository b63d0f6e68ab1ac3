//! The deep learners' lab: a SAC or CrossQ agent on Pendulum or on the crawler of \[2\], or a
//! DQN agent on CartPole, trained step by step (so a page can draw between calls), with its episode
//! history, greedy evaluation and policy export/import. The crawler adds its pose, the distance
//! travelled and the paper's Fig. 4 trace of the greedy policy ([`DeepLab::crawler_trace`]).

mod trainer;

use serde::{Deserialize, Serialize};

use crate::agent::crossq::{CrossQ, CrossQConfig};
use crate::agent::dqn::{Dqn, DqnConfig};
use crate::agent::sac::{Sac, SacConfig};
use crate::agent::{Agent, EpisodeStats, Mode};
use crate::env::cartpole::{self, CartPole};
use crate::env::crawler::{self, Crawler, CrawlerConfig};
use crate::env::pendulum::{self, Pendulum};
use crate::env::{Env, TimeLimit};
use crate::error::{Error, Result};
use crate::lab::policy::PolicyFile;
use crate::space::Space;
use continuous::ContinuousEnv;
use trainer::{Learner, Trainer};

/// Which environment the lab trains on.
#[cfg_attr(feature = "ts", derive(specta::Type))]
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum DeepTask {
    /// Gymnasium's `Pendulum-v1` (continuous torque). The default.
    #[default]
    Pendulum,
    /// Gymnasium's `CartPole-v1` (push left or right).
    Cartpole,
    /// The six-module crawler of \[2\] ([`crate::env::crawler`]), with SAC or CrossQ.
    Crawler,
}

impl DeepTask {
    /// The name configs and the page use.
    pub fn name(self) -> &'static str {
        match self {
            DeepTask::Pendulum => "pendulum",
            DeepTask::Cartpole => "cartpole",
            DeepTask::Crawler => crawler::TASK,
        }
    }
}

/// Which learner.
#[cfg_attr(feature = "ts", derive(specta::Type))]
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Algo {
    /// Soft Actor-Critic (continuous actions).
    Sac,
    /// Deep Q-network (discrete actions).
    Dqn,
    /// CrossQ (continuous actions): SAC without target networks, batch-renormalised critics.
    CrossQ,
}

impl Algo {
    /// The name configs and the page use.
    pub fn name(self) -> &'static str {
        match self {
            Algo::Sac => "sac",
            Algo::Dqn => "dqn",
            Algo::CrossQ => "crossq",
        }
    }

    /// The name messages and the page use.
    pub fn label(self) -> &'static str {
        match self {
            Algo::Sac => "SAC",
            Algo::Dqn => "DQN",
            Algo::CrossQ => "CrossQ",
        }
    }
}

/// The task, the learners' settings and the seed.
///
/// Only the settings the run uses may be given: a learner's settings (`sac`, `crossq`, `dqn`)
/// beside another learner, or `crawler` on another task, is refused. A `preset` stands for the
/// learner's settings in full, so `preset` and the learner's settings together are refused too,
/// never merged: give a preset, or the settings.
#[cfg_attr(feature = "ts", derive(specta::Type))]
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DeepLabConfig {
    /// Default [`DeepTask::Pendulum`].
    pub task: DeepTask,
    /// The learner; `None` picks the one the task's actions call for (SAC for Pendulum, DQN
    /// for CartPole). Default `None`.
    pub algo: Option<Algo>,
    /// A named preset for the learner (SAC: `sb3`, `paper`, `pendulum`, `browser`, `crawler`;
    /// CrossQ: `browser`, `crawler`; DQN: `cleanrl`, `cartpole`, `browser`), used when the
    /// learner's settings are absent. Default: `crawler` for the crawler, `browser` otherwise.
    pub preset: Option<String>,
    /// SAC's settings in full (missing fields take SB3's defaults); refused beside `preset`.
    pub sac: Option<SacConfig>,
    /// DQN's settings in full (missing fields take CleanRL's defaults); refused beside
    /// `preset`.
    pub dqn: Option<DqnConfig>,
    /// CrossQ's settings in full (missing fields take [`CrossQConfig::default`]); refused
    /// beside `preset`. Left out of the JSON when absent, so the configs (and snapshots) of
    /// labs without it read as they did before CrossQ.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub crossq: Option<CrossQConfig>,
    /// The crawler's environment (the crawler task only; refused, unless default, on another
    /// task). Default
    /// [`CrawlerConfig::default`].
    pub crawler: CrawlerConfig,
    /// Time limit per episode, 1 ..= [`crate::env::MAX_EPISODE_STEPS`]. Default: the task's
    /// registered one (200 / 500 / 200).
    pub max_steps: Option<usize>,
    /// Seeds the learner and the training environment. Default 0.
    pub seed: u64,
}

impl DeepLabConfig {
    /// Reads a config from JSON; missing fields take their defaults.
    pub fn from_json(json: &str) -> Result<Self> {
        crate::error::config_from_json(json)
    }

    /// The learner the config runs: `algo`, or the one the task's actions call for.
    pub fn learner(&self) -> Algo {
        self.algo.unwrap_or(match self.task {
            DeepTask::Pendulum | DeepTask::Crawler => Algo::Sac,
            DeepTask::Cartpole => Algo::Dqn,
        })
    }

    /// The preset the learner runs when its settings are not given: `preset`, or the task's
    /// default (`crawler` for the crawler, `browser` otherwise).
    pub fn preset_or_default(&self) -> &str {
        match (&self.preset, self.task) {
            (Some(name), _) => name,
            (None, DeepTask::Crawler) => "crawler",
            (None, _) => "browser",
        }
    }

    /// This config with what was left to defaults written out: the learner and, when neither a
    /// preset nor the learner's settings are given, the preset it runs. Builds the same lab.
    pub fn explicit(mut self) -> Self {
        let algo = self.learner();
        if !self.has_settings(algo) {
            self.preset = Some(self.preset_or_default().to_string());
        }
        self.algo = Some(algo);
        self
    }

    /// Whether `algo`'s own settings (`sac`, `crossq` or `dqn`) are given.
    fn has_settings(&self, algo: Algo) -> bool {
        match algo {
            Algo::Sac => self.sac.is_some(),
            Algo::Dqn => self.dqn.is_some(),
            Algo::CrossQ => self.crossq.is_some(),
        }
    }

    /// Refuses settings the chosen task and learner would not use (see the type's docs), so a
    /// misplaced sub-config is never silently ignored.
    pub fn validate(&self) -> Result<()> {
        let algo = self.learner();
        for other in [Algo::Sac, Algo::CrossQ, Algo::Dqn] {
            if other != algo && self.has_settings(other) {
                let field = other.name();
                return Err(Error::config(
                    field,
                    format!("`{field}` is given but the learner is {}", algo.label()),
                ));
            }
        }
        if self.task != DeepTask::Crawler && self.crawler != CrawlerConfig::default() {
            return Err(Error::config(
                "crawler",
                format!("`crawler` is given but the task is {}", self.task.name()),
            ));
        }
        if self.preset.is_some() && self.has_settings(algo) {
            let settings = algo.name();
            return Err(Error::config(
                "preset",
                format!(
                    "`preset` and `{settings}` are both given: a preset stands for all of \
                     `{settings}`, give one or the other"
                ),
            ));
        }
        Ok(())
    }
}

fn sac_config(config: &DeepLabConfig) -> Result<SacConfig> {
    match &config.sac {
        Some(sac) => Ok(sac.clone()),
        None => SacConfig::preset(config.preset_or_default()),
    }
}

/// An environment's observation and action spaces, which a learner is built for.
fn spaces<E: Env>(env: &E) -> (Space, Space) {
    (env.observation_space(), env.action_space())
}

fn crossq_config(config: &DeepLabConfig) -> Result<CrossQConfig> {
    match &config.crossq {
        Some(crossq) => Ok(crossq.clone()),
        None => CrossQConfig::preset(config.preset_or_default()),
    }
}

fn dqn_config(config: &DeepLabConfig) -> Result<DqnConfig> {
    match &config.dqn {
        Some(dqn) => Ok(dqn.clone()),
        None => DqnConfig::preset(config.preset_or_default()),
    }
}

/// One finished training episode.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DeepEpisode {
    /// 1-based.
    pub episode: usize,
    /// Steps it took.
    pub steps: usize,
    /// Reward summed over it.
    pub total_reward: f64,
    /// Whether it ended inside the task (not by the time limit).
    pub terminated: bool,
    /// Environment steps taken in training when it ended.
    pub end_step: u64,
    /// The crawler's forward travel over the episode, m (`None` for other tasks).
    pub distance: Option<f64>,
}

/// The learner's latest training figures, for plots.
#[cfg_attr(feature = "ts", derive(specta::Type))]
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct LearnerStats {
    /// Gradient steps so far.
    pub updates: u64,
    /// SAC's critic loss or DQN's TD loss, at the last gradient step.
    pub loss: f32,
    /// SAC's policy loss.
    pub actor_loss: Option<f32>,
    /// SAC's temperature.
    pub alpha: Option<f32>,
    /// SAC's entropy estimate.
    pub entropy: Option<f32>,
    /// DQN's current ε.
    pub epsilon: Option<f64>,
    /// Mean Q of the last batch.
    pub mean_q: f32,
}

/// What one `advance` call did, and where training stands.
#[cfg_attr(feature = "ts", derive(specta::Type))]
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct DeepAdvance {
    /// Environment steps taken in the call.
    pub steps: usize,
    /// Episodes that ended during the call.
    pub episodes_finished: usize,
    /// Environment steps taken in all.
    pub total_steps: u64,
    /// Steps and return of the running episode.
    pub episode_steps: usize,
    /// See `episode_steps`.
    pub episode_return: f64,
    /// Return of the last finished training episode.
    pub last_return: Option<f64>,
    /// Mean return of the last (up to) 10 training episodes.
    pub recent_mean: Option<f64>,
    /// Set when a greedy (watch) episode ended during the call.
    pub greedy_episode: Option<EpisodeStats>,
    /// The learner's latest figures.
    pub learner: LearnerStats,
}

/// One trainer per learner; the continuous learners' trainers hold either continuous task
/// ([`ContinuousEnv`]), so each learner's code is compiled once.
#[derive(Debug)]
enum Session {
    Sac(Box<Trainer<ContinuousEnv, Sac>>),
    CrossQ(Box<Trainer<ContinuousEnv, CrossQ>>),
    Dqn(Box<Trainer<TimeLimit<CartPole>, Dqn>>),
}

/// Runs `$body` with `$t` bound to whichever trainer the session holds.
macro_rules! with_trainer {
    ($session:expr, $t:ident => $body:expr) => {
        match $session {
            Session::Sac($t) => $body,
            Session::CrossQ($t) => $body,
            Session::Dqn($t) => $body,
        }
    };
}

// After the macro, which it uses.
mod continuous;
mod crawler_task;
mod deploy;
mod snapshot;

pub use crawler_task::{CrawlerTrace, trace_crawler};

/// The deep learners' session: SAC, CrossQ or DQN on one task, its history and its greedy runs.
#[derive(Debug)]
pub struct DeepLab {
    config: DeepLabConfig,
    session: Session,
}

impl DeepLab {
    /// Builds the task and its learner; errors on a config that does not fit (e.g. DQN on a
    /// continuous task).
    pub fn new(config: DeepLabConfig) -> Result<DeepLab> {
        config.validate()?;
        let config = config.explicit();
        let (task, algo) = (config.task, config.learner());
        let mut seeds = crate::rng::Rng::seed(config.seed);
        let (env_seed, agent_seed) = (seeds.next_seed(), seeds.next_seed());
        let pendulum = || -> Result<ContinuousEnv> {
            let steps = config.max_steps.unwrap_or(pendulum::EPISODE_STEPS);
            Ok(ContinuousEnv::Pendulum(TimeLimit::new(Pendulum::new(env_seed), steps)?))
        };
        let crawler = || -> Result<ContinuousEnv> {
            let env = Crawler::new(config.crawler.clone()).map_err(|e| e.within("crawler"))?;
            let steps = config.max_steps.unwrap_or(crawler::EPISODE_STEPS);
            Ok(ContinuousEnv::Crawler(Box::new(TimeLimit::new(env, steps)?)))
        };
        let sac = |(obs, act): (Space, Space)| {
            Sac::new(&obs, &act, sac_config(&config)?, agent_seed).map_err(|e| e.within("sac"))
        };
        let crossq = |(obs, act): (Space, Space)| {
            CrossQ::new(&obs, &act, crossq_config(&config)?, agent_seed)
                .map_err(|e| e.within("crossq"))
        };
        let session = match (task, algo) {
            (DeepTask::Pendulum, Algo::Sac) => {
                let (env, eval_env) = (pendulum()?, pendulum()?);
                let agent = sac(spaces(&env))?;
                Session::Sac(Box::new(Trainer::new(env, eval_env, agent)))
            }
            (DeepTask::Pendulum, Algo::CrossQ) => {
                let (env, eval_env) = (pendulum()?, pendulum()?);
                let agent = crossq(spaces(&env))?;
                Session::CrossQ(Box::new(Trainer::new(env, eval_env, agent)))
            }
            (DeepTask::Cartpole, Algo::Dqn) => {
                let env = TimeLimit::new(
                    CartPole::new(env_seed),
                    config.max_steps.unwrap_or(cartpole::EPISODE_STEPS),
                )?;
                let agent = Dqn::new(
                    &env.observation_space(),
                    &env.action_space(),
                    dqn_config(&config)?,
                    agent_seed,
                )
                .map_err(|e| e.within("dqn"))?;
                Session::Dqn(Box::new(Trainer::new(env.clone(), env, agent)))
            }
            (DeepTask::Crawler, Algo::Sac) => {
                let (env, eval_env) = (crawler()?, crawler()?);
                let agent = sac(spaces(&env))?;
                Session::Sac(Box::new(Trainer::new(env, eval_env, agent)))
            }
            (DeepTask::Crawler, Algo::CrossQ) => {
                let (env, eval_env) = (crawler()?, crawler()?);
                let agent = crossq(spaces(&env))?;
                Session::CrossQ(Box::new(Trainer::new(env, eval_env, agent)))
            }
            (DeepTask::Crawler, Algo::Dqn) => {
                return Err(Error::config(
                    "algo",
                    "DQN needs discrete actions; the crawler's joint rates are continuous: use SAC",
                ));
            }
            (DeepTask::Pendulum, Algo::Dqn) => {
                return Err(Error::config(
                    "algo",
                    "DQN needs discrete actions; Pendulum's torque is continuous: use SAC",
                ));
            }
            (DeepTask::Cartpole, Algo::Sac | Algo::CrossQ) => {
                return Err(Error::config(
                    "algo",
                    format!(
                        "{} needs continuous actions; CartPole's are discrete: use DQN",
                        algo.label()
                    ),
                ));
            }
        };
        Ok(DeepLab { config, session })
    }

    /// The settings it was built with, with the learner and an implicit preset written out
    /// ([`DeepLabConfig::explicit`]), so they say which preset runs.
    pub fn config(&self) -> &DeepLabConfig {
        &self.config
    }

    /// The task it trains on.
    pub fn task(&self) -> DeepTask {
        self.config.task
    }

    /// The learner it trains.
    pub fn algo(&self) -> Algo {
        self.config.learner()
    }

    /// Runs up to `steps` environment steps: training (`Mode::Train`), or watching the greedy
    /// policy (`Mode::Greedy`, which learns nothing and stops when its episode ends).
    /// Switching mode abandons the running episode.
    pub fn advance(&mut self, steps: usize, mode: Mode) -> Result<DeepAdvance> {
        with_trainer!(&mut self.session, t => t.advance(steps, mode, false))
    }

    /// Runs `n` extra gradient steps on the replay buffer without stepping the environment.
    pub fn train_updates(&mut self, n: usize) -> Result<()> {
        with_trainer!(&mut self.session, t => t.agent.train_updates(n))
    }

    /// Returns of `episodes` greedy episodes on a fresh environment seeded `seed, seed + 1, …`.
    pub fn evaluate(&mut self, episodes: usize, seed: u64) -> Result<Vec<f64>> {
        with_trainer!(&mut self.session, t => t.evaluate(episodes, seed))
    }

    /// Finished training episodes, oldest first.
    pub fn history(&self) -> &[DeepEpisode] {
        with_trainer!(&self.session, t => &t.history)
    }

    /// Environment steps taken in training.
    pub fn total_steps(&self) -> u64 {
        with_trainer!(&self.session, t => t.total_steps)
    }

    /// The learner's latest figures.
    pub fn learner_stats(&self) -> LearnerStats {
        with_trainer!(&self.session, t => t.agent.learner_stats())
    }

    /// The running episode so far.
    pub fn current_episode(&self) -> &EpisodeStats {
        with_trainer!(&self.session, t => t.runner.current())
    }

    /// Whether the running episode is a greedy (watch) one.
    pub fn watching(&self) -> bool {
        with_trainer!(&self.session, t => t.mode == Mode::Greedy)
    }

    /// The environment's physical state, for drawing: Pendulum `[θ, θ̇, torque]` (θ in
    /// `[-π, π)`, 0 upright), CartPole `[x, ẋ, θ, θ̇]`, the crawler's joint angles.
    pub fn state(&self) -> Vec<f64> {
        match &self.session {
            Session::Sac(t) => t.env.state(),
            Session::CrossQ(t) => t.env.state(),
            Session::Dqn(t) => t.env.inner.state().to_vec(),
        }
    }

    /// The greedy action for an observation: Pendulum's torque, or CartPole's action index.
    pub fn policy_action(&mut self, obs: &[f32]) -> Result<Vec<f32>> {
        match &mut self.session {
            Session::Sac(t) => t.agent.greedy_action(obs),
            Session::CrossQ(t) => t.agent.greedy_action(obs),
            Session::Dqn(t) => Ok(vec![t.agent.act(&obs.to_vec(), false)? as f32]),
        }
    }

    /// The policy (SAC's or CrossQ's actor, DQN's Q-network) as versioned JSON.
    pub fn export_json(&self) -> String {
        let task = self.task().name();
        with_trainer!(&self.session, t => t.agent.export_policy(task))
    }

    /// Loads a policy saved by [`DeepLab::export_json`]. A file for another task, learner or
    /// shape is refused and the current policy kept. The critics and the replay buffer are
    /// kept; the running episode restarts.
    pub fn import_json(&mut self, json: &str) -> Result<()> {
        let task = self.task().name();
        with_trainer!(&mut self.session, t => {
            t.agent.import_policy(task, json)?;
            t.runner.abandon();
            Ok(())
        })
    }
}
