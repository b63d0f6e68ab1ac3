//! Deep Q-learning for discrete actions, as CleanRL's `dqn.py`: an ε-greedy behaviour policy
//! with ε falling linearly from `start_e` to `end_e` over `exploration_fraction ·
//! total_timesteps` steps, a replay buffer, a target network refreshed every
//! `target_network_frequency` steps (blended by τ; τ = 1 copies), and an MSE loss on
//! `r + γ·(1 − terminated)·max_a Q_target(s', a)` — time-limit truncations still bootstrap.
//! The global step counts from 0 and training happens on steps `> learning_starts` that are
//! multiples of `train_frequency`, as in CleanRL.

use serde::{Deserialize, Serialize};

use crate::agent::checks::{
    Footprint, check_common, check_obs, check_reward, check_size, observation_box_dim,
};
use crate::agent::dqn_update::{DqnGreedy, DqnUpdate, LastUpdate};
use crate::agent::replay::{Batch, ReplayBuffer, ReplayState};
use crate::agent::{Agent, Transition};
use crate::error::{Error, Result, check_range};
use crate::nn::mlp::{Mlp, MlpData};
use crate::nn::nets::argmax;
use crate::nn::{Adam, AdamState, QNet, Tape, loss, polyak};
use crate::rng::Rng;
use crate::snapshot::{self, check_finite, copy_into};
use crate::space::Space;

/// Every DQN hyperparameter. `Default` is CleanRL's `dqn.py`; the presets change a few.
#[cfg_attr(feature = "ts", derive(specta::Type))]
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DqnConfig {
    /// Hidden layer sizes. Default `[120, 84]` (CleanRL's).
    pub hidden: Vec<usize>,
    /// Adam step size. Default 2.5e-4.
    pub learning_rate: f64,
    /// Replay capacity. Default 10,000.
    pub buffer_size: usize,
    /// Discount γ. Default 0.99.
    pub gamma: f64,
    /// Target blend on each refresh (1 = copy). Default 1.
    pub tau: f64,
    /// Steps between target refreshes. Default 500.
    pub target_network_frequency: usize,
    /// Minibatch size. Default 128.
    pub batch_size: usize,
    /// ε at step 0. Default 1.
    pub start_e: f64,
    /// ε after the decay. Default 0.05.
    pub end_e: f64,
    /// Fraction of `total_timesteps` over which ε falls. Default 0.5.
    pub exploration_fraction: f64,
    /// The run length ε's schedule is laid out over. Default 500,000.
    pub total_timesteps: usize,
    /// Steps before training starts. Default 10,000.
    pub learning_starts: usize,
    /// Steps between training rounds. Default 10.
    pub train_frequency: usize,
    /// Gradient steps per training round. Default 1 (CleanRL's; SB3 allows more).
    pub gradient_steps: usize,
}

impl Default for DqnConfig {
    fn default() -> Self {
        DqnConfig {
            hidden: vec![120, 84],
            learning_rate: 2.5e-4,
            buffer_size: 10_000,
            gamma: 0.99,
            tau: 1.0,
            target_network_frequency: 500,
            batch_size: 128,
            start_e: 1.0,
            end_e: 0.05,
            exploration_fraction: 0.5,
            total_timesteps: 500_000,
            learning_starts: 10_000,
            train_frequency: 10,
            gradient_steps: 1,
        }
    }
}

impl DqnConfig {
    /// RL Zoo's tuned CartPole-v1 settings (50,000 steps): (256, 256), lr 2.3e-3, batch 64,
    /// training every 256 steps with 128 gradient steps, target refreshed every 10 steps, ε
    /// falling to 0.04 over the first 16%.
    pub fn cartpole() -> Self {
        DqnConfig {
            hidden: vec![256, 256],
            learning_rate: 2.3e-3,
            batch_size: 64,
            buffer_size: 100_000,
            learning_starts: 1_000,
            gamma: 0.99,
            target_network_frequency: 10,
            train_frequency: 256,
            gradient_steps: 128,
            exploration_fraction: 0.16,
            end_e: 0.04,
            total_timesteps: 50_000,
            ..Self::default()
        }
    }

    /// [`DqnConfig::cartpole`] training every 4 steps for 2 gradient steps (the same ratio):
    /// a page's frame never waits for a burst of 128 steps, and it learns as fast.
    pub fn browser() -> Self {
        DqnConfig { train_frequency: 4, gradient_steps: 2, ..Self::cartpole() }
    }

    /// `cleanrl` (the default), `cartpole` or `browser`.
    pub fn preset(name: &str) -> Result<Self> {
        match name {
            "cleanrl" => Ok(Self::default()),
            "cartpole" => Ok(Self::cartpole()),
            "browser" => Ok(Self::browser()),
            other => Err(Error::config(
                "preset",
                format!("unknown DQN preset '{other}' (known: cleanrl, cartpole, browser)"),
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
        check_size("target_network_frequency", self.target_network_frequency)?;
        check_range("start_e", self.start_e, 0.0, 1.0)?;
        check_range("end_e", self.end_e, 0.0, 1.0)?;
        check_range("exploration_fraction", self.exploration_fraction, 0.0, 1.0)?;
        check_size("total_timesteps", self.total_timesteps)?;
        check_size("train_frequency", self.train_frequency)?;
        check_size("gradient_steps", self.gradient_steps)
    }

    /// CleanRL's `linear_schedule`: ε at global step `t`.
    pub fn epsilon(&self, t: u64) -> f64 {
        let duration = self.exploration_fraction * self.total_timesteps as f64;
        if duration <= 0.0 {
            return self.end_e;
        }
        let slope = (self.end_e - self.start_e) / duration;
        (slope * t as f64 + self.start_e).max(self.end_e)
    }
}

/// What the last gradient step measured.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct DqnStats {
    /// The TD loss, `mse(Q(s, a), y)`.
    pub loss: f32,
    /// Mean Q of the batch's taken actions.
    pub mean_q: f32,
}

/// Buffers reused by every step and by acting (`b` = batch size).
#[derive(Clone, Debug, Default)]
struct Workspace {
    batch: Batch,
    actions: Vec<usize>,
    tape: Tape,
    tape_target: Tape,
    tape_act: Tape,
    y: Vec<f32>,
    dq: Vec<f32>,
    grads: Vec<f32>,
    /// The newest step's figures besides the batch and `y` above (`None` before it, and in a
    /// restored learner until it steps: a workspace is not saved).
    last: Option<LastUpdate>,
}

/// A deep Q-network learner with its target network and replay buffer.
///
/// ```
/// use snakelab::agent::dqn::{Dqn, DqnConfig};
/// use snakelab::agent::{Mode, run_episode};
/// use snakelab::env::Env;
/// use snakelab::env::cartpole::CartPole;
///
/// let mut env = CartPole::v1(0);
/// // The browser preset with a tiny network, learning after 32 steps.
/// let config =
///     DqnConfig { hidden: vec![16], batch_size: 16, learning_starts: 32, ..DqnConfig::browser() };
/// let mut dqn = Dqn::new(&env.observation_space(), &env.action_space(), config, 0)?;
/// let mut steps = 0;
/// while steps < 64 {
///     steps += run_episode(&mut env, &mut dqn, Mode::Train, None)?.steps;
/// }
/// assert!(dqn.updates() > 0);
/// # Ok::<(), snakelab::error::Error>(())
/// ```
#[derive(Clone, Debug)]
pub struct Dqn {
    config: DqnConfig,
    obs_dim: usize,
    q: QNet,
    target: QNet,
    opt: Adam,
    buffer: ReplayBuffer,
    /// ε draws and random actions.
    rng_explore: Rng,
    rng_replay: Rng,
    steps: u64,
    updates: u64,
    stats: DqnStats,
    ws: Workspace,
    /// The newest action's ε (0 when it could not explore) and whether it explored.
    chose: (f64, bool),
}

impl Dqn {
    /// A fresh agent for these spaces: observations a non-empty box, actions discrete. Every
    /// random draw (initial weights, replay indices, ε) follows from `seed`.
    pub fn new(
        observation_space: &Space,
        action_space: &Space,
        config: DqnConfig,
        seed: u64,
    ) -> Result<Dqn> {
        config.validate()?;
        let obs_dim = observation_box_dim(observation_space, "DQN")?;
        let actions = match action_space {
            Space::Discrete { n } if *n >= 1 => *n,
            _ => {
                return Err(Error::config(
                    "action_space",
                    "DQN needs discrete actions: use SAC for continuous ones",
                ));
            }
        };
        let q_layers: Vec<usize> = std::iter::once(obs_dim)
            .chain(config.hidden.iter().copied())
            .chain([actions])
            .collect();
        Footprint {
            algo: "DQN",
            capacity: config.buffer_size,
            obs_dim,
            act_dim: 1,
            batch: config.batch_size,
            hidden: &config.hidden,
            nets: &[q_layers.clone(), q_layers],
        }
        .check()?;
        let mut rng = Rng::seed(seed);
        let q = QNet::new(obs_dim, actions, &config.hidden, &mut Rng::seed(rng.next_seed()))?;
        Ok(Dqn {
            obs_dim,
            opt: Adam::new(q.net().params().len(), config.learning_rate as f32),
            target: q.clone(),
            q,
            buffer: ReplayBuffer::new(config.buffer_size, obs_dim, 1)?,
            rng_explore: Rng::seed(rng.next_seed()),
            rng_replay: Rng::seed(rng.next_seed()),
            steps: 0,
            updates: 0,
            stats: DqnStats::default(),
            ws: Workspace::default(),
            chose: (0.0, false),
            config,
        })
    }

    /// The settings it was made with.
    pub fn config(&self) -> &DqnConfig {
        &self.config
    }

    /// The online Q-network.
    pub fn q_net(&self) -> &QNet {
        &self.q
    }

    /// The target network the TD targets are computed with.
    pub fn target_net(&self) -> &QNet {
        &self.target
    }

    /// The replay buffer (the action index stored as one number).
    pub fn buffer(&self) -> &ReplayBuffer {
        &self.buffer
    }

    /// Environment steps observed.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// Gradient steps taken.
    pub fn updates(&self) -> u64 {
        self.updates
    }

    /// What the last gradient step measured.
    pub fn stats(&self) -> &DqnStats {
        &self.stats
    }

    /// ε for the next action.
    pub fn epsilon(&self) -> f64 {
        self.config.epsilon(self.steps)
    }

    /// Q-values of one observation.
    pub fn q_values(&mut self, obs: &[f32]) -> Result<Vec<f32>> {
        check_obs("observation", obs, self.obs_dim)?;
        Ok(self.q.net().forward(obs, 1, &mut self.ws.tape_act).to_vec())
    }

    /// Replaces the Q-network (and its target) after loading a policy file; same shape only.
    pub fn set_q_net(&mut self, data: &MlpData) -> Result<()> {
        let net = Mlp::from_data(data)?;
        if net.sizes() != self.q.net().sizes() {
            return Err(Error::ShapeMismatch {
                what: "Q-network",
                expected: format!("{:?}", self.q.net().sizes()),
                got: format!("{:?}", net.sizes()),
            });
        }
        self.opt = Adam::new(net.params().len(), self.config.learning_rate as f32);
        self.q = QNet::from_mlp(net);
        self.target = self.q.clone();
        Ok(())
    }

    /// One gradient step on a replay batch.
    pub fn update(&mut self) -> Result<()> {
        let b = self.config.batch_size;
        let ws = &mut self.ws;
        self.buffer.sample(b, &mut self.rng_replay, &mut ws.batch)?;
        ws.actions.clear();
        ws.actions.extend(ws.batch.actions.iter().map(|&a| a as usize));
        let n = self.q.actions();
        let next = self.target.net().forward(&ws.batch.next_obs, b, &mut ws.tape_target);
        let gamma = self.config.gamma as f32;
        ws.y.clear();
        ws.y.extend(next.chunks_exact(n).enumerate().map(|(i, row)| {
            let best = row[argmax(row)];
            ws.batch.rewards[i] + gamma * best * (1.0 - ws.batch.terminated[i])
        }));
        // Row 0's target-network values, kept for the explanation (the target may be refreshed
        // before anyone asks).
        let last = ws.last.get_or_insert_with(LastUpdate::default);
        last.next_q.clear();
        last.next_q.extend_from_slice(&next[..n]);
        let q = self.q.net().forward(&ws.batch.obs, b, &mut ws.tape);
        last.q_before.clear();
        last.q_before.extend_from_slice(&q[..n]);
        last.step = self.steps;
        ws.dq.resize(q.len(), 0.0);
        self.stats.mean_q =
            ws.actions.iter().enumerate().map(|(i, &a)| q[i * n + a]).sum::<f32>() / b as f32;
        self.stats.loss = loss::gathered_mse(q, &ws.actions, &ws.y, &mut ws.dq);
        ws.grads.clear();
        ws.grads.resize(self.q.net().params().len(), 0.0);
        self.q.net().backward(&mut ws.tape, &ws.dq, Some(&mut ws.grads), None);
        self.opt.step(self.q.net_mut().params_mut(), &ws.grads);
        self.updates += 1;
        Ok(())
    }

    /// The newest gradient step explained on its minibatch's first transition, with the
    /// newest action's ε and the greedy action at `current` (the observation the learner acts
    /// on next; `None` between games). `None` before the first step and in a restored learner
    /// until it steps. Every figure is the update's own or worked out with its expressions.
    pub fn last_update(&mut self, current: Option<&[f32]>) -> Option<DqnUpdate> {
        let ws = &mut self.ws;
        let last = ws.last.as_ref()?;
        let (o, n) = (self.obs_dim, self.q.actions());
        let action = *ws.actions.first()?;
        let obs = ws.batch.obs.get(..o)?.to_vec();
        let next_action = argmax(&last.next_q);
        let (q_old, target) = (last.q_before[action], ws.y[0]);
        // `loss::gathered_mse`'s term for this row.
        let error = q_old - target;
        let q_new = self.q.net().forward(&obs, 1, &mut ws.tape_act)[action];
        let greedy = current.filter(|s| s.len() == o).map(|s| {
            let values = self.q.net().forward(s, 1, &mut ws.tape_act).to_vec();
            let action = argmax(&values);
            DqnGreedy { q: values[action], values, action }
        });
        Some(DqnUpdate {
            update: self.updates,
            step: last.step,
            batch: ws.batch.size,
            action,
            reward: ws.batch.rewards[0],
            terminated: ws.batch.terminated[0] != 0.0,
            next_obs: ws.batch.next_obs[..o].to_vec(),
            obs,
            gamma: self.config.gamma as f32,
            next_action,
            max_next: last.next_q[next_action],
            next_q: last.next_q.clone(),
            target,
            q_before: last.q_before[..n].to_vec(),
            q_old,
            q_new,
            error,
            loss: error * error,
            batch_loss: self.stats.loss,
            epsilon: self.chose.0,
            explored: self.chose.1,
            greedy,
        })
    }
}

/// DQN's learning state for a lab snapshot: both networks, the optimiser, the replay buffer,
/// the generators and the counters (the settings come from the lab's config).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DqnState {
    #[serde(with = "snapshot::floats")]
    q: Vec<f32>,
    #[serde(with = "snapshot::floats")]
    target: Vec<f32>,
    opt: AdamState,
    buffer: ReplayState,
    rng_explore: Rng,
    rng_replay: Rng,
    steps: u64,
    updates: u64,
    stats: DqnStats,
}

impl Dqn {
    /// The learning state, for a snapshot.
    pub fn state(&self) -> DqnState {
        DqnState {
            q: self.q.net().params().to_vec(),
            target: self.target.net().params().to_vec(),
            opt: self.opt.state(),
            buffer: self.buffer.state(),
            rng_explore: self.rng_explore.clone(),
            rng_replay: self.rng_replay.clone(),
            steps: self.steps,
            updates: self.updates,
            stats: self.stats.clone(),
        }
    }

    /// Puts back a state [`Dqn::state`] took from an agent built with this one's config and
    /// spaces: the networks must have this agent's sizes, every number be finite and every
    /// stored action one of this agent's. On an error the agent may hold part of the state:
    /// restore into a fresh agent and drop it on failure.
    pub fn restore(&mut self, state: DqnState) -> Result<()> {
        check_finite("Q-network", &state.q)?;
        check_finite("target network", &state.target)?;
        snapshot::check_count("DQN steps", state.steps)?;
        snapshot::check_count("DQN updates", state.updates)?;
        let n = self.q.actions();
        if let Some(&a) =
            state.buffer.actions.iter().find(|&&a| !(a >= 0.0 && a < n as f32 && a.fract() == 0.0))
        {
            return Err(Error::InvalidAction(format!("a stored action {a} is not in 0..{n}")));
        }
        copy_into("Q-network", self.q.net_mut().params_mut(), &state.q)?;
        copy_into("target network", self.target.net_mut().params_mut(), &state.target)?;
        self.opt.restore(&state.opt)?;
        self.buffer.restore(state.buffer)?;
        self.rng_explore = state.rng_explore;
        self.rng_replay = state.rng_replay;
        (self.steps, self.updates, self.stats) = (state.steps, state.updates, state.stats);
        Ok(())
    }
}

impl Agent for Dqn {
    type Obs = Vec<f32>;
    type Action = usize;

    fn act(&mut self, obs: &Vec<f32>, explore: bool) -> Result<usize> {
        check_obs("observation", obs, self.obs_dim)?;
        let epsilon = if explore { self.epsilon() } else { 0.0 };
        if explore && self.rng_explore.unit_f64() < epsilon {
            self.chose = (epsilon, true);
            return Ok(self.rng_explore.below(self.q.actions()));
        }
        self.chose = (epsilon, false);
        Ok(self.q.greedy(obs, &mut self.ws.tape_act))
    }

    fn observe(&mut self, t: &Transition<'_, Vec<f32>, usize>) -> Result<()> {
        check_obs("observation", t.obs, self.obs_dim)?;
        check_obs("next observation", t.next_obs, self.obs_dim)?;
        if *t.action >= self.q.actions() {
            return Err(Error::InvalidAction(format!(
                "{} is not in 0..{}",
                t.action,
                self.q.actions()
            )));
        }
        check_reward(t.reward)?;
        self.buffer.push(t.obs, &[*t.action as f32], t.reward as f32, t.next_obs, t.terminated)?;
        let step = self.steps;
        self.steps += 1;
        if step > self.config.learning_starts as u64 {
            if step.is_multiple_of(self.config.train_frequency as u64) {
                for _ in 0..self.config.gradient_steps {
                    self.update()?;
                }
            }
            if step.is_multiple_of(self.config.target_network_frequency as u64) {
                polyak(
                    self.target.net_mut().params_mut(),
                    self.q.net().params(),
                    self.config.tau as f32,
                );
            }
        }
        Ok(())
    }
}
