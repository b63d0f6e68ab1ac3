//! CrossQ's settings: the paper's algorithm at sizes a browser tab can afford, and their checks.

use serde::{Deserialize, Serialize};

use crate::agent::checks::{Footprint, check_hidden, check_replay, check_size};
use crate::agent::nstep::check_n_step;
use crate::error::{Error, Result, check_range};
use crate::nn::{RenormLayout, RenormSettings};

/// Every CrossQ hyperparameter. `Default` is sb3-contrib's `CrossQ` defaults (which are the
/// paper's) except the network sizes, which are ours: the paper's critics of 2048 (sb3-contrib:
/// 1024) units and actor of 256 run at 12 steps/s on the crawler, far too slow for a page.
#[cfg_attr(feature = "ts", derive(specta::Type))]
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CrossQConfig {
    /// The actor's hidden layer sizes. Default `[64, 64]`: what our SAC learns Pendulum and the
    /// crawler with in a tab.
    pub actor_hidden: Vec<usize>,
    /// Each critic's hidden layer sizes. Default `[256, 256]`: wider than the actor, as the
    /// paper has it, and the widest our SAC runs at page speed (its SB3 default).
    pub critic_hidden: Vec<usize>,
    /// Adam step size for actor, critics and temperature. Default 1e-3.
    pub learning_rate: f64,
    /// Adam's first-moment decay β₁ for actor and critics. Default 0.5 (the paper's).
    pub adam_beta1: f64,
    /// Replay capacity in transitions. Default 1,000,000.
    pub buffer_size: usize,
    /// Steps of uniformly random actions, without training, before learning starts. Default 100.
    pub learning_starts: usize,
    /// Minibatch size (the critics see twice as many rows: the batch and its next states).
    /// Default 256.
    pub batch_size: usize,
    /// Discount γ. Default 0.99.
    pub gamma: f64,
    /// Environment steps between training rounds. Default 1.
    pub train_freq: usize,
    /// Gradient steps per training round. Default 1.
    pub gradient_steps: usize,
    /// Critic steps per actor (and temperature) step. Default 3 (the paper's).
    pub policy_delay: usize,
    /// Tune the temperature α to reach `target_entropy`. Default true.
    pub auto_entropy: bool,
    /// α's initial value when tuned, its fixed value otherwise. Default 1.
    pub ent_coef: f64,
    /// Entropy target; `None` means `−(action dimension)`. Default `None`.
    pub target_entropy: Option<f64>,
    /// How far the critics' running statistics move towards each batch's. Default 0.01.
    pub renorm_momentum: f64,
    /// Added to every variance the critics' normalisations divide by. Default 0.001.
    pub renorm_eps: f64,
    /// Critic steps of plain batch norm before the renormalisation's `r` and `d` apply.
    /// Default 100,000.
    pub renorm_warmup: u64,
    /// Bound on the renormalisation's scale correction `r`, at least 1. Default 3.
    pub r_max: f64,
    /// Bound on the renormalisation's shift correction `d`, at least 0. Default 5.
    pub d_max: f64,
    /// Where the critics' hidden layers renormalise: before their ReLU or, as the paper's code
    /// and sb3-contrib do, after it. Default [`RenormLayout::BeforeRelu`].
    pub renorm_layout: RenormLayout,
    /// Rewards are multiplied by this before they are stored (co-design scales its returns of
    /// about −800 down). Default 1.
    pub reward_scale: f64,
    /// Rewards summed before the critic targets bootstrap (n-step returns, see
    /// [`crate::agent::nstep`]); 1 is the paper's one-step target. Default 1.
    pub n_step: usize,
}

impl Default for CrossQConfig {
    fn default() -> Self {
        CrossQConfig {
            actor_hidden: vec![64, 64],
            critic_hidden: vec![256, 256],
            learning_rate: 1e-3,
            adam_beta1: 0.5,
            buffer_size: 1_000_000,
            learning_starts: 100,
            batch_size: 256,
            gamma: 0.99,
            train_freq: 1,
            gradient_steps: 1,
            policy_delay: 3,
            auto_entropy: true,
            ent_coef: 1.0,
            target_entropy: None,
            renorm_momentum: 0.01,
            renorm_eps: 1e-3,
            renorm_warmup: 100_000,
            r_max: 3.0,
            d_max: 5.0,
            renorm_layout: RenormLayout::BeforeRelu,
            reward_scale: 1.0,
            n_step: 1,
        }
    }
}

impl CrossQConfig {
    /// The crawler's settings: the defaults with the environment-side settings of SAC's
    /// crawler preset ([`crate::agent::sac::SacConfig::crawler`]: replay, warm-up, discount,
    /// 4-step returns), so the two learners differ only in what CrossQ changes.
    pub fn crawler() -> Self {
        CrossQConfig {
            buffer_size: 100_000,
            learning_starts: 1000,
            gamma: 0.98,
            n_step: 4,
            ..Self::default()
        }
    }

    /// `browser` (the defaults) or `crawler`.
    pub fn preset(name: &str) -> Result<Self> {
        match name {
            "browser" => Ok(Self::default()),
            "crawler" => Ok(Self::crawler()),
            other => Err(Error::config(
                "preset",
                format!("unknown CrossQ preset '{other}' (known: browser, crawler)"),
            )),
        }
    }

    /// Refuses settings out of range, naming the field.
    pub fn validate(&self) -> Result<()> {
        check_hidden("actor_hidden", &self.actor_hidden)?;
        check_hidden("critic_hidden", &self.critic_hidden)?;
        check_replay(self.learning_rate, self.buffer_size, self.batch_size, self.gamma)?;
        check_range("adam_beta1", self.adam_beta1, 0.0, 1.0)?;
        if self.adam_beta1 == 1.0 {
            return Err(Error::config("adam_beta1", "must be below 1 (Adam divides by 1 − β₁ᵗ)"));
        }
        check_size("train_freq", self.train_freq)?;
        check_size("gradient_steps", self.gradient_steps)?;
        check_size("policy_delay", self.policy_delay)?;
        check_range("ent_coef", self.ent_coef, 1e-8, 1e8)?;
        if let Some(t) = self.target_entropy {
            check_range("target_entropy", t, -1e6, 1e6)?;
        }
        check_range("renorm_momentum", self.renorm_momentum, 0.0, 1.0)?;
        if self.renorm_momentum == 0.0 {
            return Err(Error::config("renorm_momentum", "must be positive"));
        }
        check_range("renorm_eps", self.renorm_eps, 1e-8, 1.0)?;
        check_range("r_max", self.r_max, 1.0, 1e6)?;
        check_range("d_max", self.d_max, 0.0, 1e6)?;
        check_range("reward_scale", self.reward_scale, 1e-6, 1e6)?;
        check_n_step(self.n_step)
    }

    /// The critics' batch-renormalisation settings.
    pub fn renorm(&self) -> RenormSettings {
        RenormSettings {
            momentum: self.renorm_momentum as f32,
            eps: self.renorm_eps as f32,
            warmup: self.renorm_warmup,
            r_max: self.r_max as f32,
            d_max: self.d_max as f32,
        }
    }

    /// Refuses, before anything is allocated, a learner of these sizes whose replay, networks
    /// or joint batch (twice `batch_size` rows through the critics) would not fit the memory
    /// limit ([`crate::memory::MEMORY_LIMIT`]).
    pub fn check_memory(&self, obs_dim: usize, act_dim: usize) -> Result<()> {
        let net = |input: usize, hidden: &[usize], output: usize| -> Vec<usize> {
            std::iter::once(input).chain(hidden.iter().copied()).chain([output]).collect()
        };
        let inputs = obs_dim
            .checked_add(act_dim)
            .ok_or_else(|| Error::config("observation_space", "too many numbers"))?;
        let critic = net(inputs, &self.critic_hidden, 1);
        let joint = self
            .batch_size
            .checked_mul(2)
            .ok_or_else(|| Error::config("batch_size", "twice it overflows"))?;
        Footprint {
            algo: "CrossQ",
            capacity: self.buffer_size,
            obs_dim,
            act_dim,
            batch: joint,
            hidden: &self.critic_hidden,
            nets: &[net(obs_dim, &self.actor_hidden, 2 * act_dim), critic.clone(), critic],
        }
        .check()
    }
}
