//! SAC's settings: SB3's defaults, the presets the labs and the paper use, and their checks.

use serde::{Deserialize, Serialize};

use crate::agent::checks::{Footprint, check_common, check_size};
use crate::agent::nstep::check_n_step;
use crate::error::{Error, Result, check_range};

/// Every SAC hyperparameter. `Default` is SB3's `SAC` defaults; the presets change a few.
#[cfg_attr(feature = "ts", derive(specta::Type))]
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SacConfig {
    /// Hidden layer sizes of the actor and of each critic. Default `[256, 256]` (SB3's).
    pub hidden: Vec<usize>,
    /// Adam step size for actor, critics and temperature. Default 3e-4.
    pub learning_rate: f64,
    /// Replay capacity in transitions. Default 1,000,000.
    pub buffer_size: usize,
    /// Steps of uniformly random actions, without training, before learning starts. Default 100.
    pub learning_starts: usize,
    /// Minibatch size. Default 256.
    pub batch_size: usize,
    /// Polyak rate of the target critics. Default 0.005.
    pub tau: f64,
    /// Discount γ. Default 0.99.
    pub gamma: f64,
    /// Environment steps between training rounds. Default 1.
    pub train_freq: usize,
    /// Gradient steps per training round. Default 1.
    pub gradient_steps: usize,
    /// Tune the temperature α to reach `target_entropy`. Default true (SB3's `ent_coef="auto"`).
    pub auto_entropy: bool,
    /// α's initial value when tuned, its fixed value otherwise. Default 1.
    pub ent_coef: f64,
    /// Entropy target; `None` means `−(action dimension)`. Default `None`.
    pub target_entropy: Option<f64>,
    /// Gradient steps between target updates. Default 1.
    pub target_update_interval: usize,
    /// Explore with gSDE instead of independent Gaussian noise. Default false.
    pub use_sde: bool,
    /// gSDE's initial log σ. Default -3 (SB3's for SAC).
    pub log_std_init: f64,
    /// With gSDE, steps between noise-matrix samples; 0 samples once per training round (SB3's
    /// `sde_sample_freq=-1`). Default 0.
    pub sde_sample_freq: usize,
    /// With gSDE, the hard-tanh bound on the mean before squashing (0 = none). Default 2.
    pub clip_mean: f64,
    /// Factor on every reward before it is stored (the SAC paper's reward scale; the replay
    /// holds scaled rewards). Default 1.
    pub reward_scale: f64,
    /// Rewards summed before the critic targets bootstrap (n-step returns, see
    /// [`crate::agent::nstep`]); 1 is SB3's one-step target. Default 1. Left out of the
    /// serialized config at 1, so a one-step config's text (and a co-design run's fingerprint of
    /// it) is what it was before the field.
    #[serde(skip_serializing_if = "is_one_step")]
    pub n_step: usize,
}

fn is_one_step(n: &usize) -> bool {
    *n == 1
}

impl Default for SacConfig {
    fn default() -> Self {
        SacConfig {
            hidden: vec![256, 256],
            learning_rate: 3e-4,
            buffer_size: 1_000_000,
            learning_starts: 100,
            batch_size: 256,
            tau: 0.005,
            gamma: 0.99,
            train_freq: 1,
            gradient_steps: 1,
            auto_entropy: true,
            ent_coef: 1.0,
            target_entropy: None,
            target_update_interval: 1,
            use_sde: false,
            log_std_init: -3.0,
            sde_sample_freq: 0,
            clip_mean: 2.0,
            reward_scale: 1.0,
            n_step: 1,
        }
    }
}

impl SacConfig {
    /// Seed 001's settings (lr 7.3e-4, batch 256, γ 0.98, τ 0.02, train freq 8 with 8 gradient
    /// steps, (256, 256), gSDE); what the paper leaves unstated keeps SB3's defaults.
    pub fn paper() -> Self {
        SacConfig {
            learning_rate: 7.3e-4,
            gamma: 0.98,
            tau: 0.02,
            train_freq: 8,
            gradient_steps: 8,
            use_sde: true,
            ..Self::default()
        }
    }

    /// RL Zoo's tuned `Pendulum-v1` settings: SB3's defaults with lr 1e-3.
    pub fn pendulum() -> Self {
        SacConfig { learning_rate: 1e-3, ..Self::default() }
    }

    /// [`SacConfig::pendulum`] with (64, 64) networks: learns Pendulum as well in a tenth of
    /// the time, which is what a page training in a browser tab wants.
    pub fn browser() -> Self {
        SacConfig { hidden: vec![64, 64], ..Self::pendulum() }
    }

    /// The crawler's browser default: tuned so a page learns a forward gait within seconds
    /// (see BENCHMARKS.md, "Crawler"); with 4-step returns every seed of 0-9 found the gait
    /// in Chromium, the median in about a fifth fewer steps than with one-step targets.
    pub fn crawler() -> Self {
        SacConfig {
            hidden: vec![64, 64],
            learning_rate: 1e-3,
            buffer_size: 100_000,
            learning_starts: 1000,
            gamma: 0.98,
            tau: 0.02,
            n_step: 4,
            ..Self::default()
        }
    }

    /// `sb3` (the default), `paper`, `pendulum`, `browser` or `crawler`.
    pub fn preset(name: &str) -> Result<Self> {
        match name {
            "sb3" => Ok(Self::default()),
            "paper" => Ok(Self::paper()),
            "pendulum" => Ok(Self::pendulum()),
            "browser" => Ok(Self::browser()),
            "crawler" => Ok(Self::crawler()),
            other => Err(Error::config(
                "preset",
                format!(
                    "unknown SAC preset '{other}' (known: sb3, paper, pendulum, browser, crawler)"
                ),
            )),
        }
    }

    /// Refuses settings out of range, naming the field.
    pub fn validate(&self) -> Result<()> {
        check_common(
            &self.hidden,
            self.learning_rate,
            self.buffer_size,
            self.batch_size,
            self.gamma,
            self.tau,
        )?;
        check_size("train_freq", self.train_freq)?;
        check_size("gradient_steps", self.gradient_steps)?;
        check_size("target_update_interval", self.target_update_interval)?;
        check_range("ent_coef", self.ent_coef, 1e-8, 1e8)?;
        if let Some(t) = self.target_entropy {
            check_range("target_entropy", t, -1e6, 1e6)?;
        }
        check_range("log_std_init", self.log_std_init, -20.0, 2.0)?;
        check_range("clip_mean", self.clip_mean, 0.0, 1e6)?;
        check_range("reward_scale", self.reward_scale, 1e-6, 1e6)?;
        check_n_step(self.n_step)
    }

    /// Refuses, before anything is allocated, a learner of these sizes whose replay, networks
    /// or batch would not fit the memory limit ([`crate::memory::MEMORY_LIMIT`]). `Sac::new`
    /// calls it; a co-design run calls it for the jobs it will issue.
    pub fn check_memory(&self, obs_dim: usize, act_dim: usize) -> Result<()> {
        let actor_out = if self.use_sde { act_dim } else { 2 * act_dim };
        let layers = |input: usize, output: usize| -> Vec<usize> {
            std::iter::once(input).chain(self.hidden.iter().copied()).chain([output]).collect()
        };
        let critic = layers(obs_dim + act_dim, 1);
        Footprint {
            algo: "SAC",
            capacity: self.buffer_size,
            obs_dim,
            act_dim,
            batch: self.batch_size,
            hidden: &self.hidden,
            nets: &[
                layers(obs_dim, actor_out),
                critic.clone(),
                critic.clone(),
                critic.clone(),
                critic,
            ],
        }
        .check()
    }
}
