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

mod config;
mod snapshot;
mod update;

use serde::{Deserialize, Serialize};

use crate::agent::action_box::{action_box, from_unit, to_unit};
use crate::agent::checks::{check_obs, check_obs_rows, check_reward, observation_box_dim};
use crate::agent::nstep::NStep;
use crate::agent::replay::ReplayBuffer;
use crate::agent::sac_explain::{SacExplain, explain_sac_family};
use crate::agent::{Agent, Transition};
use crate::error::{Error, Result};
use crate::nn::dist::{Gsde, Squashed};
use crate::nn::mlp::MlpData;
use crate::nn::nets::ActorData;
use crate::nn::{Actor, Adam, Critic, Exploration};
use crate::rng::Rng;
use crate::space::Space;

pub use config::SacConfig;
pub use snapshot::SacState;
use update::Workspace;

/// What the last gradient step measured.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct SacStats {
    /// The two critics' `½·mse(Q, y)`, summed.
    pub critic_loss: f32,
    /// `mean(α·logp − min Q(s, π(s)))`.
    pub actor_loss: f32,
    /// Temperature used by the last step.
    pub alpha: f32,
    /// The temperature's loss (0 while it is fixed).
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
    /// The policy.
    pub actor: ActorData,
    /// The twin critics.
    pub critics: [MlpData; 2],
    /// Their Polyak-averaged targets.
    pub targets: [MlpData; 2],
    /// `log α`, the temperature's logarithm.
    pub log_alpha: f32,
}

/// A Soft Actor-Critic learner with its replay buffer (see the module docs).
///
/// ```
/// use snakelab::agent::sac::{Sac, SacConfig};
/// use snakelab::agent::{Agent, Transition};
/// use snakelab::space::Space;
///
/// let observations = Space::Box { low: vec![-1.0; 3], high: vec![1.0; 3] };
/// let actions = Space::Box { low: vec![-2.0], high: vec![2.0] };
/// // The browser preset with tiny networks, learning after 8 steps.
/// let browser = SacConfig::preset("browser")?;
/// let config = SacConfig { hidden: vec![16, 16], batch_size: 8, learning_starts: 8, ..browser };
/// let mut sac = Sac::new(&observations, &actions, config, 0)?;
/// let state = vec![0.1, -0.2, 0.3];
/// for _ in 0..12 {
///     let action = sac.act(&state, true)?;
///     assert!((-2.0..=2.0).contains(&action[0]));
///     let reward = -f64::from(action[0].abs());
///     let (obs, next_obs) = (&state, &state);
///     let (terminated, truncated) = (false, false);
///     sac.observe(&Transition { obs, action: &action, reward, next_obs, terminated, truncated })?;
/// }
/// assert_eq!((sac.steps(), sac.updates()), (12, 4));
/// let greedy = sac.greedy_action(&state)?;
/// assert!((-2.0..=2.0).contains(&greedy[0]));
/// # Ok::<(), snakelab::error::Error>(())
/// ```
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
    /// Transitions waiting for their n-step return before they enter `buffer`.
    nstep: NStep,
    /// Replay indices.
    rng_replay: Rng,
    /// Policy noise and warm-up actions.
    rng_noise: Rng,
    /// gSDE's exploration matrix for rollouts (`latent × actions`).
    explore_noise: Vec<f32>,
    steps: u64,
    updates: u64,
    /// Environment steps since the last training round.
    since_train: usize,
    stats: SacStats,
    ws: Workspace,
}

impl Sac {
    /// A fresh agent for these spaces: observations a non-empty box, actions a finite box.
    /// Every random draw (initial weights, replay indices, noise) follows from `seed`.
    pub fn new(
        observation_space: &Space,
        action_space: &Space,
        config: SacConfig,
        seed: u64,
    ) -> Result<Sac> {
        config.validate()?;
        let obs_dim = observation_box_dim(observation_space, "SAC")?;
        let (low, high) = action_box(action_space, "SAC")?;
        let act_dim = low.len();
        config.check_memory(obs_dim, act_dim)?;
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
            nstep: NStep::new(config.n_step, config.gamma as f32, obs_dim, act_dim)?,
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

    /// The settings it was made with.
    pub fn config(&self) -> &SacConfig {
        &self.config
    }

    /// The action space's box `(low, high)`, which the greedy action is scaled into.
    pub fn action_bounds(&self) -> (&[f32], &[f32]) {
        (&self.low, &self.high)
    }

    /// The policy network.
    pub fn actor(&self) -> &Actor {
        &self.actor
    }

    /// The twin critics.
    pub fn critics(&self) -> &[Critic; 2] {
        &self.critics
    }

    /// The replay buffer (actions stored in `[-1, 1]`, rewards scaled).
    pub fn buffer(&self) -> &ReplayBuffer {
        &self.buffer
    }

    /// Numbers per observation.
    pub fn obs_dim(&self) -> usize {
        self.obs_dim
    }

    /// Numbers per action.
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

    /// The current temperature α.
    pub fn alpha(&self) -> f32 {
        libm::expf(self.log_alpha)
    }

    /// What the last gradient step measured.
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

    /// A copy of the networks and temperature, for [`Sac::load_nets`] on another agent.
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
        let b = check_obs_rows(obs, self.obs_dim)?;
        let ws = &mut self.ws;
        ws.a_pi.resize(b * self.act_dim, 0.0);
        self.actor.deterministic(obs, b, &mut ws.tape_act, &mut ws.a_pi);
        let [t0, t1] = &mut ws.tape_q;
        let q0 = self.critics[0].forward(obs, &ws.a_pi, b, t0);
        let q1 = self.critics[1].forward(obs, &ws.a_pi, b, t1);
        Ok(q0.iter().zip(q1).map(|(&a, &b)| if a <= b { a } else { b }).collect())
    }

    /// The decision to take `action` (the action space's units) at `obs` as this learner sees
    /// it now: both critics' Q of it, α, the policy's Gaussian at `obs` and the last update's
    /// losses ([`SacExplain`]). Evaluation only (`&self`, tapes of its own): training goes on
    /// with the same bits whether or not it was asked.
    pub fn explain(&self, obs: &[f32], action: &[f32]) -> Result<SacExplain> {
        explain_sac_family!(self, obs, action, |unit| {
            let mut tape = crate::nn::Tape::default();
            self.critics.each_ref().map(|c| c.forward(obs, unit, 1, &mut tape)[0])
        })
    }

    /// An action from `[-1, 1]` into the action space's box.
    fn scale(&self, unit: &[f32]) -> Vec<f32> {
        from_unit(&self.low, &self.high, unit)
    }

    /// An action back in `[-1, 1]`, for storage.
    fn unscale(&self, action: &[f32], out: &mut Vec<f32>) {
        to_unit(&self.low, &self.high, action, out);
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

    /// A training-time action: uniform during the warm-up, then the squashed Gaussian or gSDE
    /// policy's sample, in the action space's units.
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
        let pushed = self.nstep.push(
            &mut self.buffer,
            t.obs,
            &unit,
            (t.reward * self.config.reward_scale) as f32,
            t.next_obs,
            t.terminated,
            t.truncated,
        );
        self.ws.one = unit;
        pushed?;
        self.steps += 1;
        self.since_train += 1;
        if self.since_train >= self.config.train_freq {
            self.since_train = 0;
            // An n-step learner's first transitions may still be waiting for their return.
            if self.steps > self.config.learning_starts as u64 && !self.buffer.is_empty() {
                for _ in 0..self.config.gradient_steps {
                    self.update()?;
                }
            }
        }
        Ok(())
    }
}
