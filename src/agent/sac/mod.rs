//! Soft Actor-Critic for continuous actions, as Stable-Baselines3's `SAC` with its defaults
//! (and CleanRL's `sac_continuous_action.py`, which differs only in scheduling): twin Q
//! critics with Polyak-averaged targets, a tanh-squashed Gaussian policy with the log-prob
//! correction, an automatically tuned temperature with target entropy `−|A|`, and targets that
//! bootstrap through time-limit truncation but not through termination. gSDE exploration is an
//! option, as seed 001 used it.
//!
//! One gradient step follows SB3's `SAC.train` in order: sample a batch (and, with gSDE, a
//! fresh noise matrix); sample policy actions for it; step the temperature on
//! `−log α·(logp + target)`; build `y = r + γ(1 − done)(min Q'(s', a') − α·logp')` with the
//! pre-step α; step each critic on `½·mse(Q, y)`; step the actor on `mean(α·logp − min Q(s, π))`
//! through the updated critics; Polyak-average the targets.
//!
//! Actions are squashed into `[-1, 1]` and rescaled to the action space's box, which must be
//! finite. The replay buffer stores them in `[-1, 1]`.

use serde::{Deserialize, Serialize};

use crate::agent::checks::{check_common, check_obs, check_reward, check_size};
use crate::agent::replay::{Batch, ReplayBuffer};
use crate::agent::{Agent, Transition};
use crate::error::{Error, Result, check_range};
use crate::nn::dist::{Gsde, Squashed};
use crate::nn::mlp::MlpData;
use crate::nn::nets::ActorData;
use crate::nn::{Actor, Adam, Critic, Exploration, Tape, loss, polyak};
use crate::rng::Rng;
use crate::space::Space;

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

    /// The crawler's browser default: tuned so a page learns a forward gait within minutes
    /// (see BENCHMARKS.md, "Crawler").
    pub fn crawler() -> Self {
        SacConfig {
            hidden: vec![64, 64],
            learning_rate: 1e-3,
            buffer_size: 100_000,
            learning_starts: 1000,
            gamma: 0.98,
            tau: 0.02,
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
        check_range("reward_scale", self.reward_scale, 1e-6, 1e6)
    }
}

/// What the last gradient step measured.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct SacStats {
    pub critic_loss: f32,
    pub actor_loss: f32,
    /// Temperature used by the last step.
    pub alpha: f32,
    pub alpha_loss: f32,
    /// Mean Q of the batch's stored actions (first critic).
    pub mean_q: f32,
    /// Mean `−logp` of the policy's actions, an entropy estimate.
    pub entropy: f32,
}

/// A SAC agent's networks and temperature, to start another agent from them (FEAR's individual
/// networks begin as copies of the population's).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SacNets {
    pub actor: ActorData,
    pub critics: [MlpData; 2],
    pub targets: [MlpData; 2],
    pub log_alpha: f32,
}

/// Buffers reused by every step, so training allocates only on its first step.
#[derive(Clone, Debug, Default)]
struct Workspace {
    batch: Batch,
    tape_pi: Tape,
    tape_next: Tape,
    tape_q: [Tape; 2],
    tape_target: [Tape; 2],
    tape_act: Tape,
    gsde_pi: Gsde,
    gsde_next: Gsde,
    eps: Vec<f32>,
    eps_next: Vec<f32>,
    eps_mat: Vec<f32>,
    a_pi: Vec<f32>,
    logp_pi: Vec<f32>,
    a_next: Vec<f32>,
    logp_next: Vec<f32>,
    y: Vec<f32>,
    dq: [Vec<f32>; 2],
    g_actor: Vec<f32>,
    g_log_std: Vec<f32>,
    g_critic: [Vec<f32>; 2],
    d_in: Vec<f32>,
    d_a: Vec<f32>,
    d_logp: Vec<f32>,
    d_head: Vec<f32>,
    one: Vec<f32>,
    noise: Vec<f32>,
}

#[derive(Clone, Debug)]
pub struct Sac {
    config: SacConfig,
    obs_dim: usize,
    act_dim: usize,
    low: Vec<f32>,
    high: Vec<f32>,
    actor: Actor,
    critics: [Critic; 2],
    targets: [Critic; 2],
    log_alpha: f32,
    target_entropy: f32,
    opt_actor: Adam,
    opt_log_std: Adam,
    opt_critics: [Adam; 2],
    opt_alpha: Adam,
    buffer: ReplayBuffer,
    /// Replay indices.
    rng_replay: Rng,
    /// Policy noise and warm-up actions.
    rng_noise: Rng,
    /// gSDE's exploration matrix for rollouts (`latent × actions`).
    explore_noise: Vec<f32>,
    steps: u64,
    updates: u64,
    since_train: usize,
    stats: SacStats,
    ws: Workspace,
}

/// The box an action space must be for SAC: finite, with `low < high` everywhere.
fn action_box(space: &Space) -> Result<(Vec<f32>, Vec<f32>)> {
    match space {
        Space::Box { low, high }
            if !low.is_empty()
                && low.iter().zip(high).all(|(l, h)| l.is_finite() && h.is_finite() && l < h) =>
        {
            Ok((low.clone(), high.clone()))
        }
        Space::Box { .. } => Err(Error::config(
            "action_space",
            "SAC needs a non-empty action box with finite bounds, low < high",
        )),
        Space::Discrete { n } => Err(Error::config(
            "action_space",
            format!("SAC needs continuous actions, this space is discrete ({n} actions): use DQN"),
        )),
    }
}

impl Sac {
    pub fn new(
        observation_space: &Space,
        action_space: &Space,
        config: SacConfig,
        seed: u64,
    ) -> Result<Sac> {
        config.validate()?;
        let obs_dim = match observation_space {
            Space::Box { low, .. } if !low.is_empty() => low.len(),
            _ => {
                return Err(Error::config(
                    "observation_space",
                    "SAC needs a non-empty box of observations",
                ));
            }
        };
        let (low, high) = action_box(action_space)?;
        let act_dim = low.len();
        let mut rng = Rng::seed(seed);
        let mut init = Rng::seed(rng.next_seed());
        let exploration = if config.use_sde {
            Exploration::Gsde {
                log_std_init: config.log_std_init as f32,
                clip_mean: config.clip_mean as f32,
            }
        } else {
            Exploration::Gaussian
        };
        let actor = Actor::new(obs_dim, act_dim, &config.hidden, exploration, &mut init)?;
        let critics = [
            Critic::new(obs_dim, act_dim, &config.hidden, &mut init)?,
            Critic::new(obs_dim, act_dim, &config.hidden, &mut init)?,
        ];
        let lr = config.learning_rate as f32;
        let log_std_len = actor.log_std().map_or(0, <[f32]>::len);
        let opt_critics = [
            Adam::new(critics[0].net().params().len(), lr),
            Adam::new(critics[1].net().params().len(), lr),
        ];
        Ok(Sac {
            obs_dim,
            act_dim,
            low,
            high,
            opt_actor: Adam::new(actor.net().params().len(), lr),
            opt_log_std: Adam::new(log_std_len, lr),
            opt_critics,
            opt_alpha: Adam::new(1, lr),
            targets: critics.clone(),
            critics,
            actor,
            log_alpha: libm::log(config.ent_coef) as f32,
            target_entropy: config.target_entropy.unwrap_or(-(act_dim as f64)) as f32,
            buffer: ReplayBuffer::new(config.buffer_size, obs_dim, act_dim)?,
            rng_replay: Rng::seed(rng.next_seed()),
            rng_noise: Rng::seed(rng.next_seed()),
            explore_noise: Vec::new(),
            steps: 0,
            updates: 0,
            since_train: 0,
            stats: SacStats::default(),
            ws: Workspace::default(),
            config,
        })
    }

    pub fn config(&self) -> &SacConfig {
        &self.config
    }

    pub fn actor(&self) -> &Actor {
        &self.actor
    }

    pub fn critics(&self) -> &[Critic; 2] {
        &self.critics
    }

    pub fn buffer(&self) -> &ReplayBuffer {
        &self.buffer
    }

    pub fn obs_dim(&self) -> usize {
        self.obs_dim
    }

    pub fn act_dim(&self) -> usize {
        self.act_dim
    }

    /// Environment steps observed.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// Gradient steps taken.
    pub fn updates(&self) -> u64 {
        self.updates
    }

    pub fn alpha(&self) -> f32 {
        libm::expf(self.log_alpha)
    }

    pub fn stats(&self) -> &SacStats {
        &self.stats
    }

    /// Replaces the actor (after loading a policy file); its shape and exploration kind must
    /// match this agent's. Its optimiser state restarts.
    pub fn set_actor(&mut self, data: &ActorData) -> Result<()> {
        let actor = Actor::from_data(data)?;
        if actor.net().sizes() != self.actor.net().sizes()
            || actor.log_std().is_some() != self.actor.log_std().is_some()
        {
            return Err(Error::ShapeMismatch {
                what: "actor",
                expected: format!(
                    "{:?}{}",
                    self.actor.shape(),
                    if self.config.use_sde { " with gSDE" } else { "" }
                ),
                got: format!(
                    "{:?}{}",
                    actor.shape(),
                    if actor.log_std().is_some() { " with gSDE" } else { "" }
                ),
            });
        }
        let lr = self.config.learning_rate as f32;
        self.opt_actor = Adam::new(actor.net().params().len(), lr);
        self.opt_log_std = Adam::new(actor.log_std().map_or(0, <[f32]>::len), lr);
        self.actor = actor;
        Ok(())
    }

    pub fn nets(&self) -> SacNets {
        SacNets {
            actor: self.actor.to_data(),
            critics: [self.critics[0].net().to_data(), self.critics[1].net().to_data()],
            targets: [self.targets[0].net().to_data(), self.targets[1].net().to_data()],
            log_alpha: self.log_alpha,
        }
    }

    /// Takes over another agent's networks and temperature (same shapes); the optimisers
    /// restart, the replay buffer and counters are kept.
    pub fn load_nets(&mut self, nets: &SacNets) -> Result<()> {
        self.set_actor(&nets.actor)?;
        let mut critics = self.critics.clone();
        let mut targets = self.targets.clone();
        for (c, data) in critics
            .iter_mut()
            .chain(targets.iter_mut())
            .zip(nets.critics.iter().chain(&nets.targets))
        {
            let net = crate::nn::Mlp::from_data(data)?;
            if net.sizes() != c.net().sizes() {
                return Err(Error::ShapeMismatch {
                    what: "critic",
                    expected: format!("{:?}", c.net().sizes()),
                    got: format!("{:?}", net.sizes()),
                });
            }
            *c.net_mut() = net;
        }
        if !nets.log_alpha.is_finite() {
            return Err(Error::PolicyFile(format!(
                "log_alpha is {}, not a finite number",
                nets.log_alpha
            )));
        }
        self.critics = critics;
        self.targets = targets;
        self.log_alpha = nets.log_alpha;
        let lr = self.config.learning_rate as f32;
        self.opt_critics = [
            Adam::new(self.critics[0].net().params().len(), lr),
            Adam::new(self.critics[1].net().params().len(), lr),
        ];
        self.opt_alpha = Adam::new(1, lr);
        Ok(())
    }

    /// Stores transitions (in [`ReplayBuffer::to_flat`]'s layout, actions in `[-1, 1]`) without
    /// learning from them.
    pub fn store_flat(&mut self, rows: &[f32]) -> Result<()> {
        self.buffer.extend_flat(rows)
    }

    /// `min(Q₁, Q₂)(s, tanh(mean(s)))` for each of the rows of `obs`: what the critics expect of
    /// the deterministic policy from those states.
    pub fn greedy_values(&mut self, obs: &[f32]) -> Result<Vec<f32>> {
        let o = self.obs_dim;
        if obs.is_empty() || !obs.len().is_multiple_of(o) {
            return Err(Error::ShapeMismatch {
                what: "observations",
                expected: format!("a positive multiple of {o} numbers"),
                got: obs.len().to_string(),
            });
        }
        check_obs("observations", obs, obs.len())?;
        let b = obs.len() / o;
        let ws = &mut self.ws;
        ws.a_pi.resize(b * self.act_dim, 0.0);
        self.actor.deterministic(obs, b, &mut ws.tape_act, &mut ws.a_pi);
        let [t0, t1] = &mut ws.tape_q;
        let q0 = self.critics[0].forward(obs, &ws.a_pi, b, t0);
        let q1 = self.critics[1].forward(obs, &ws.a_pi, b, t1);
        Ok(q0.iter().zip(q1).map(|(&a, &b)| if a <= b { a } else { b }).collect())
    }

    fn scale(&self, unit: &[f32]) -> Vec<f32> {
        unit.iter()
            .zip(self.low.iter().zip(&self.high))
            .map(|(&a, (&lo, &hi))| lo + 0.5 * (a + 1.0) * (hi - lo))
            .collect()
    }

    /// An action back in `[-1, 1]`, for storage (SB3's `scale_action`).
    fn unscale(&self, action: &[f32], out: &mut Vec<f32>) {
        out.clear();
        out.extend(
            action
                .iter()
                .zip(self.low.iter().zip(&self.high))
                .map(|(&a, (&lo, &hi))| (2.0 * (a - lo) / (hi - lo) - 1.0).clamp(-1.0, 1.0)),
        );
    }

    /// The deterministic policy `tanh(mean)`, in the action space's units.
    pub fn greedy_action(&mut self, obs: &[f32]) -> Result<Vec<f32>> {
        check_obs("observation", obs, self.obs_dim)?;
        let mut unit = std::mem::take(&mut self.ws.one);
        unit.resize(self.act_dim, 0.0);
        self.actor.deterministic(obs, 1, &mut self.ws.tape_act, &mut unit);
        let action = self.scale(&unit);
        self.ws.one = unit;
        Ok(action)
    }

    fn explore_action(&mut self, obs: &[f32]) -> Vec<f32> {
        let ws = &mut self.ws;
        let a = self.act_dim;
        ws.one.resize(a, 0.0);
        if (self.steps as usize) < self.config.learning_starts {
            for x in &mut ws.one {
                *x = self.rng_noise.uniform_f32(-1.0, 1.0);
            }
        } else {
            self.actor.net().forward(obs, 1, &mut ws.tape_act);
            match self.actor.log_std() {
                None => {
                    ws.eps.resize(a, 0.0);
                    self.rng_noise.fill_normal(&mut ws.eps[..a]);
                    let mut logp = [0.0];
                    Squashed::forward(
                        ws.tape_act.output(),
                        &ws.eps[..a],
                        a,
                        &mut ws.one,
                        &mut logp,
                    );
                }
                Some(log_std) => {
                    let resample = self.explore_noise.is_empty()
                        || self.since_train == 0
                        || (self.config.sde_sample_freq > 0
                            && self.steps.is_multiple_of(self.config.sde_sample_freq as u64));
                    if resample {
                        ws.eps_mat.resize(log_std.len(), 0.0);
                        self.rng_noise.fill_normal(&mut ws.eps_mat);
                        Gsde::noise_matrix(log_std, &ws.eps_mat, &mut self.explore_noise);
                    }
                    let latent_dim = self.actor.latent_dim();
                    ws.noise.resize(a, 0.0);
                    crate::nn::gemm::gemm(
                        1,
                        a,
                        latent_dim,
                        ws.tape_act.layer_input(self.actor.net().layers() - 1),
                        false,
                        &self.explore_noise,
                        false,
                        &mut ws.noise,
                        false,
                    );
                    let clip = self.actor.clip_mean();
                    for ((x, &m), &n) in ws.one.iter_mut().zip(ws.tape_act.output()).zip(&ws.noise)
                    {
                        *x = libm::tanhf(Gsde::clip(m, clip) + n);
                    }
                }
            }
        }
        let unit = std::mem::take(&mut self.ws.one);
        let action = self.scale(&unit);
        self.ws.one = unit;
        action
    }

    /// One gradient step on a batch from the replay buffer (see the module docs for the order).
    pub fn update(&mut self) -> Result<()> {
        let (b, o, a) = (self.config.batch_size, self.obs_dim, self.act_dim);
        let ws = &mut self.ws;
        self.buffer.sample(b, &mut self.rng_replay, &mut ws.batch)?;
        if let Some(log_std) = self.actor.log_std() {
            ws.eps_mat.resize(log_std.len(), 0.0);
            self.rng_noise.fill_normal(&mut ws.eps_mat);
        }
        for v in [&mut ws.a_pi, &mut ws.a_next, &mut ws.eps, &mut ws.eps_next, &mut ws.d_a] {
            v.resize(b * a, 0.0);
        }
        let [dq0, dq1] = &mut ws.dq;
        for v in [&mut ws.logp_pi, &mut ws.logp_next, &mut ws.y, &mut ws.d_logp, dq0, dq1] {
            v.resize(b, 0.0);
        }

        let policy = Policy { actor: &self.actor, eps_mat: &ws.eps_mat, batch: b };
        policy.sample(
            &ws.batch.obs,
            &mut ws.tape_pi,
            &mut ws.gsde_pi,
            &mut ws.eps,
            &mut self.rng_noise,
            &mut ws.a_pi,
            &mut ws.logp_pi,
        );
        let alpha = libm::expf(self.log_alpha);
        self.stats.alpha = alpha;
        self.stats.entropy = -ws.logp_pi.iter().sum::<f32>() / b as f32;
        if self.config.auto_entropy {
            let (loss, grad) = loss::entropy_coef(self.log_alpha, &ws.logp_pi, self.target_entropy);
            let mut p = [self.log_alpha];
            self.opt_alpha.step(&mut p, &[grad]);
            self.log_alpha = p[0];
            self.stats.alpha_loss = loss;
        }

        policy.sample(
            &ws.batch.next_obs,
            &mut ws.tape_next,
            &mut ws.gsde_next,
            &mut ws.eps_next,
            &mut self.rng_noise,
            &mut ws.a_next,
            &mut ws.logp_next,
        );
        let [t0, t1] = &mut ws.tape_target;
        let q_next0 = self.targets[0].forward(&ws.batch.next_obs, &ws.a_next, b, t0);
        let q_next1 = self.targets[1].forward(&ws.batch.next_obs, &ws.a_next, b, t1);
        let gamma = self.config.gamma as f32;
        for i in 0..b {
            let q_min = if q_next0[i] <= q_next1[i] { q_next0[i] } else { q_next1[i] };
            let soft = q_min - alpha * ws.logp_next[i];
            ws.y[i] = ws.batch.rewards[i] + (1.0 - ws.batch.terminated[i]) * gamma * soft;
        }

        let mut critic_loss = 0.0;
        for c in 0..2 {
            let q = self.critics[c].forward(&ws.batch.obs, &ws.batch.actions, b, &mut ws.tape_q[c]);
            if c == 0 {
                self.stats.mean_q = q.iter().sum::<f32>() / b as f32;
            }
            critic_loss += 0.5 * loss::mse(q, &ws.y, &mut ws.dq[c]);
            ws.dq[c].iter_mut().for_each(|d| *d *= 0.5);
            let g = &mut ws.g_critic[c];
            g.clear();
            g.resize(self.critics[c].net().params().len(), 0.0);
            self.critics[c].net().backward(&mut ws.tape_q[c], &ws.dq[c], Some(g), None);
            self.opt_critics[c].step(self.critics[c].net_mut().params_mut(), g);
        }
        self.stats.critic_loss = critic_loss;

        let [tq0, tq1] = &mut ws.tape_q;
        let q0 = self.critics[0].forward(&ws.batch.obs, &ws.a_pi, b, tq0);
        let q1 = self.critics[1].forward(&ws.batch.obs, &ws.a_pi, b, tq1);
        let [dq0, dq1] = &mut ws.dq;
        self.stats.actor_loss =
            loss::soft_actor(alpha, &ws.logp_pi, q0, q1, &mut ws.d_logp, dq0, dq1);
        ws.d_in.resize(b * a, 0.0);
        for c in 0..2 {
            let d_in = if c == 0 { &mut ws.d_a } else { &mut ws.d_in };
            self.critics[c].net().backward_cols(
                &mut ws.tape_q[c],
                &ws.dq[c],
                None,
                Some((d_in, o..o + a)),
            );
        }
        ws.d_a.iter_mut().zip(&ws.d_in).for_each(|(d, &g)| *d += g);
        ws.g_actor.clear();
        ws.g_actor.resize(self.actor.net().params().len(), 0.0);
        ws.d_head.resize(b * self.actor.net().outputs(), 0.0);
        match self.actor.log_std_mut() {
            None => {
                Squashed::backward(
                    ws.tape_pi.output(),
                    &ws.eps,
                    a,
                    &ws.a_pi,
                    &ws.d_a,
                    &ws.d_logp,
                    &mut ws.d_head,
                );
                self.actor.net().backward(&mut ws.tape_pi, &ws.d_head, Some(&mut ws.g_actor), None);
            }
            Some(log_std) => {
                ws.g_log_std.clear();
                ws.g_log_std.resize(log_std.len(), 0.0);
                ws.gsde_pi.backward(
                    &ws.a_pi,
                    &ws.d_a,
                    &ws.d_logp,
                    &mut ws.d_head,
                    &mut ws.g_log_std,
                );
                self.opt_log_std.step(log_std, &ws.g_log_std);
                self.actor.net().backward(&mut ws.tape_pi, &ws.d_head, Some(&mut ws.g_actor), None);
            }
        }
        self.opt_actor.step(self.actor.net_mut().params_mut(), &ws.g_actor);

        self.updates += 1;
        if self.updates.is_multiple_of(self.config.target_update_interval as u64) {
            let tau = self.config.tau as f32;
            for c in 0..2 {
                polyak(self.targets[c].net_mut().params_mut(), self.critics[c].net().params(), tau);
            }
        }
        Ok(())
    }
}

/// Samples the policy on a batch: one forward pass, then the squashed Gaussian or gSDE head.
struct Policy<'a> {
    actor: &'a Actor,
    eps_mat: &'a [f32],
    batch: usize,
}

impl Policy<'_> {
    #[allow(clippy::too_many_arguments)]
    fn sample(
        &self,
        obs: &[f32],
        tape: &mut Tape,
        gsde: &mut Gsde,
        eps: &mut [f32],
        rng: &mut Rng,
        actions: &mut [f32],
        logp: &mut [f32],
    ) {
        let net = self.actor.net();
        net.forward(obs, self.batch, tape);
        match self.actor.log_std() {
            None => {
                rng.fill_normal(eps);
                Squashed::forward(tape.output(), eps, self.actor.act_dim(), actions, logp);
            }
            Some(log_std) => {
                let latent = tape.layer_input(net.layers() - 1);
                gsde.forward(
                    tape.output(),
                    latent,
                    log_std,
                    self.eps_mat,
                    self.batch,
                    self.actor.clip_mean(),
                    actions,
                    logp,
                );
            }
        }
    }
}

impl Agent for Sac {
    type Obs = Vec<f32>;
    type Action = Vec<f32>;

    fn act(&mut self, obs: &Vec<f32>, explore: bool) -> Result<Vec<f32>> {
        if !explore {
            return self.greedy_action(obs);
        }
        check_obs("observation", obs, self.obs_dim)?;
        Ok(self.explore_action(obs))
    }

    fn observe(&mut self, t: &Transition<'_, Vec<f32>, Vec<f32>>) -> Result<()> {
        check_obs("observation", t.obs, self.obs_dim)?;
        check_obs("next observation", t.next_obs, self.obs_dim)?;
        check_obs("action", t.action, self.act_dim)?;
        check_reward(t.reward)?;
        let mut unit = std::mem::take(&mut self.ws.one);
        self.unscale(t.action, &mut unit);
        let pushed = self.buffer.push(
            t.obs,
            &unit,
            (t.reward * self.config.reward_scale) as f32,
            t.next_obs,
            t.terminated,
        );
        self.ws.one = unit;
        pushed?;
        self.steps += 1;
        self.since_train += 1;
        if self.since_train >= self.config.train_freq {
            self.since_train = 0;
            if self.steps > self.config.learning_starts as u64 {
                for _ in 0..self.config.gradient_steps {
                    self.update()?;
                }
            }
        }
        Ok(())
    }
}
