//! CrossQ (Bhatt, Palenicek et al., ICLR 2024): SAC without target networks, with batch
//! renormalisation in its critics, as sb3-contrib's `CrossQ`.
//!
//! The critics ([`RenormCritic`]) normalise every layer by the statistics of the batch they
//! see, so a target computed by the live critic on next states alone would meet statistics it
//! was never normalised with. CrossQ therefore evaluates `(s, a)` and `(s′, a′ ~ π(s′))` as one
//! batch of twice the rows, in training mode: both halves share the batch statistics, the
//! next half gives the targets (its gradient stopped), and no target network is needed. The
//! actor is a plain MLP, narrower than the critics, stepped with the temperature every
//! `policy_delay` critic steps against the critics in evaluation mode (their running
//! statistics). Adam runs with β₁ = 0.5, as in the paper.
//!
//! One gradient step, in order ([`CrossQ::update`]): sample a batch; sample `a′ ~ π(s′)`;
//! run both critics on `[s | s′]`, `[a | a′]` in training mode (folding the joint statistics
//! into their running ones); build `y = r + γ(1 − done)(min Q(s′, a′) − α·logp′)` with the
//! current α; step each critic on `½·mse(Q(s, a), y)`; every `policy_delay`-th step, sample
//! `π(s)`, step the temperature on `−log α·(logp + target)` and the actor on
//! `mean(α·logp − min Q(s, π(s)))`.
//!
//! Actions are squashed into `[-1, 1]` and scaled into the action space's box, which must be
//! finite; the replay buffer stores them in `[-1, 1]`.

mod config;
mod nets;
mod snapshot;
mod update;

use crate::agent::action_box::{action_box, from_unit, to_unit};
use crate::agent::checks::{check_obs, check_reward, observation_box_dim};
use crate::agent::nstep::NStep;
use crate::agent::replay::ReplayBuffer;
use crate::agent::sac::SacStats;
use crate::agent::sac_explain::{SacExplain, explain_sac_family};
use crate::agent::{Agent, Transition};
use crate::error::{Error, Result};
use crate::nn::dist::Squashed;
use crate::nn::nets::ActorData;
use crate::nn::renorm_critic::RenormCriticTape;
use crate::nn::{Actor, Adam, Exploration, RenormCritic};
use crate::rng::Rng;
use crate::space::Space;

pub use config::CrossQConfig;
pub use nets::{CrossQNets, RenormCriticData};
pub use snapshot::CrossQState;
use update::Workspace;

/// A CrossQ learner with its replay buffer (see the module docs). Its last gradient step's
/// figures are SAC's ([`SacStats`]; `critic_loss` sums both critics', the actor's and the
/// temperature's are those of the last actor step).
#[derive(Clone, Debug)]
pub struct CrossQ {
    config: CrossQConfig,
    obs_dim: usize,
    act_dim: usize,
    low: Vec<f32>,
    high: Vec<f32>,
    actor: Actor,
    critics: [RenormCritic; 2],
    log_alpha: f32,
    target_entropy: f32,
    opt_actor: Adam,
    opt_critics: [Adam; 2],
    opt_alpha: Adam,
    buffer: ReplayBuffer,
    /// Transitions waiting for their n-step return before they enter `buffer`.
    nstep: NStep,
    /// Replay indices.
    rng_replay: Rng,
    /// Policy noise and warm-up actions.
    rng_noise: Rng,
    steps: u64,
    updates: u64,
    /// Environment steps since the last training round.
    since_train: usize,
    stats: SacStats,
    ws: Workspace,
}

impl CrossQ {
    /// A fresh agent for these spaces: observations a non-empty box, actions a finite box.
    /// Every random draw (initial weights, replay indices, noise) follows from `seed`.
    pub fn new(
        observation_space: &Space,
        action_space: &Space,
        config: CrossQConfig,
        seed: u64,
    ) -> Result<CrossQ> {
        config.validate()?;
        let obs_dim = observation_box_dim(observation_space, "CrossQ")?;
        let (low, high) = action_box(action_space, "CrossQ")?;
        let act_dim = low.len();
        config.check_memory(obs_dim, act_dim)?;
        let mut rng = Rng::seed(seed);
        let mut init = Rng::seed(rng.next_seed());
        let actor =
            Actor::new(obs_dim, act_dim, &config.actor_hidden, Exploration::Gaussian, &mut init)?;
        let (hidden, layout, renorm) =
            (&config.critic_hidden, config.renorm_layout, config.renorm());
        let critics = [
            RenormCritic::new(obs_dim, act_dim, hidden, layout, renorm, &mut init)?,
            RenormCritic::new(obs_dim, act_dim, hidden, layout, renorm, &mut init)?,
        ];
        let adam = |params: usize| adam(&config, params);
        Ok(CrossQ {
            obs_dim,
            act_dim,
            low,
            high,
            opt_actor: adam(actor.net().params().len()),
            opt_critics: [adam(critics[0].params().len()), adam(critics[1].params().len())],
            // The temperature keeps Adam's usual β₁, as sb3-contrib's does.
            opt_alpha: Adam::new(1, config.learning_rate as f32),
            critics,
            actor,
            log_alpha: libm::log(config.ent_coef) as f32,
            target_entropy: config.target_entropy.unwrap_or(-(act_dim as f64)) as f32,
            buffer: ReplayBuffer::new(config.buffer_size, obs_dim, act_dim)?,
            nstep: NStep::new(config.n_step, config.gamma as f32, obs_dim, act_dim)?,
            rng_replay: Rng::seed(rng.next_seed()),
            rng_noise: Rng::seed(rng.next_seed()),
            steps: 0,
            updates: 0,
            since_train: 0,
            stats: SacStats::default(),
            ws: Workspace::default(),
            config,
        })
    }

    /// An optimiser for `params` actor or critic parameters.
    fn adam(&self, params: usize) -> Adam {
        adam(&self.config, params)
    }

    /// The settings it was made with.
    pub fn config(&self) -> &CrossQConfig {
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

    /// Replaces the actor (after loading a policy file); its sizes must be this agent's and it
    /// must be a plain Gaussian actor (CrossQ has no gSDE). Its optimiser state restarts.
    pub fn set_actor(&mut self, data: &ActorData) -> Result<()> {
        let actor = Actor::from_data(data)?;
        if actor.net().sizes() != self.actor.net().sizes() || actor.log_std().is_some() {
            return Err(Error::ShapeMismatch {
                what: "actor",
                expected: format!("{:?}", self.actor.shape()),
                got: format!(
                    "{:?}{}",
                    actor.shape(),
                    if actor.log_std().is_some() { " with gSDE" } else { "" }
                ),
            });
        }
        self.opt_actor = self.adam(actor.net().params().len());
        self.actor = actor;
        Ok(())
    }

    /// The replay buffer (actions stored in `[-1, 1]`).
    pub fn buffer(&self) -> &ReplayBuffer {
        &self.buffer
    }

    /// The twin critics.
    pub fn critics(&self) -> &[RenormCritic; 2] {
        &self.critics
    }

    /// Environment steps observed.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// Gradient (critic) steps taken.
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

    /// The decision to take `action` (the action space's units) at `obs` as this learner sees
    /// it now: both critics' Q of it in evaluation mode (their running statistics, which stay
    /// as they are), α, the policy's Gaussian at `obs` and the last steps' losses
    /// ([`SacExplain`]). Evaluation only (`&self`, tapes of its own): training goes on with the
    /// same bits whether or not it was asked.
    pub fn explain(&self, obs: &[f32], action: &[f32]) -> Result<SacExplain> {
        explain_sac_family!(self, obs, action, |unit| {
            let mut tape = RenormCriticTape::default();
            self.critics.each_ref().map(|c| c.forward_eval(obs, unit, 1, &mut tape)[0])
        })
    }

    /// The deterministic policy `tanh(mean)`, in the action space's units.
    pub fn greedy_action(&mut self, obs: &[f32]) -> Result<Vec<f32>> {
        check_obs("observation", obs, self.obs_dim)?;
        let ws = &mut self.ws;
        ws.one.resize(self.act_dim, 0.0);
        self.actor.deterministic(obs, 1, &mut ws.tape_act, &mut ws.one);
        Ok(from_unit(&self.low, &self.high, &ws.one))
    }

    /// A training-time action: uniform during the warm-up, then a sample of the squashed
    /// Gaussian policy, in the action space's units.
    fn explore_action(&mut self, obs: &[f32]) -> Vec<f32> {
        let (ws, a) = (&mut self.ws, self.act_dim);
        ws.one.resize(a, 0.0);
        if (self.steps as usize) < self.config.learning_starts {
            ws.one.iter_mut().for_each(|x| *x = self.rng_noise.uniform_f32(-1.0, 1.0));
        } else {
            self.actor.net().forward(obs, 1, &mut ws.tape_act);
            ws.eps.resize(a, 0.0);
            self.rng_noise.fill_normal(&mut ws.eps[..a]);
            let mut logp = [0.0];
            Squashed::forward(ws.tape_act.output(), &ws.eps[..a], a, &mut ws.one, &mut logp);
        }
        from_unit(&self.low, &self.high, &ws.one)
    }
}

/// Adam for `params` actor or critic parameters, with the paper's β₁.
fn adam(config: &CrossQConfig, params: usize) -> Adam {
    let mut adam = Adam::new(params, config.learning_rate as f32);
    adam.beta1 = config.adam_beta1 as f32;
    adam
}

impl Agent for CrossQ {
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
        let ws = &mut self.ws;
        to_unit(&self.low, &self.high, t.action, &mut ws.one);
        let (obs, next_obs) = (t.obs, t.next_obs);
        let reward = (t.reward * self.config.reward_scale) as f32;
        let buffer = &mut self.buffer;
        self.nstep.push(buffer, obs, &ws.one, reward, next_obs, t.terminated, t.truncated)?;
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
