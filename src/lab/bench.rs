//! The benchmark workloads (only with the `bench` feature), shared by the bench examples
//! (native) and the wasm package's `LearnerBench` and `CrawlerBench` (run by `bench/*.mjs`), so
//! both time the same code. Each setup is seeded; only the timing around it differs.

use crate::agent::dqn::{Dqn, DqnConfig};
use crate::agent::sac::{Sac, SacConfig};
use crate::agent::{Agent, Transition};
use crate::error::Result;
use crate::nn::gemm::gemm;
use crate::nn::{Activation, Adam, Mlp, Tape};
use crate::rng::Rng;
use crate::space::Space;

/// Transitions put in the replay buffer before timing updates.
pub const REPLAY_FILL: usize = 10_000;

fn boxed(n: usize, bound: f32) -> Space {
    Space::Box { low: vec![-bound; n], high: vec![bound; n] }
}

/// A SAC agent (SB3 defaults with the given hidden sizes, batch 256) whose replay buffer holds
/// [`REPLAY_FILL`] random transitions, ready for `update()`.
pub fn sac(obs_dim: usize, act_dim: usize, hidden: &[usize], seed: u64) -> Result<Sac> {
    let config = SacConfig {
        hidden: hidden.to_vec(),
        learning_starts: usize::MAX,
        buffer_size: 100_000,
        ..SacConfig::default()
    };
    let mut sac = Sac::new(&boxed(obs_dim, 10.0), &boxed(act_dim, 1.0), config, seed)?;
    let mut rng = Rng::seed(seed);
    let (mut obs, mut next, mut act) = (vec![0.0; obs_dim], vec![0.0; obs_dim], vec![0.0; act_dim]);
    for _ in 0..REPLAY_FILL {
        rng.fill_normal(&mut obs);
        rng.fill_normal(&mut next);
        act.iter_mut().for_each(|a| *a = rng.uniform_f32(-1.0, 1.0));
        let terminated = rng.chance(0.01);
        sac.observe(&Transition {
            obs: &obs,
            action: &act,
            reward: rng.unit_f64() - 0.5,
            next_obs: &next,
            terminated,
            truncated: false,
        })?;
    }
    Ok(sac)
}

/// A DQN agent with CleanRL's defaults ((120, 84), batch 128) and [`REPLAY_FILL`] random
/// transitions.
pub fn dqn(obs_dim: usize, actions: usize, seed: u64) -> Result<Dqn> {
    let config = DqnConfig { learning_starts: usize::MAX, ..DqnConfig::default() };
    let mut dqn = Dqn::new(&boxed(obs_dim, 10.0), &Space::Discrete { n: actions }, config, seed)?;
    let mut rng = Rng::seed(seed);
    let (mut obs, mut next) = (vec![0.0; obs_dim], vec![0.0; obs_dim]);
    for i in 0..REPLAY_FILL {
        rng.fill_normal(&mut obs);
        rng.fill_normal(&mut next);
        dqn.observe(&Transition {
            obs: &obs,
            action: &(i % actions),
            reward: 1.0,
            next_obs: &next,
            terminated: i % 50 == 0,
            truncated: false,
        })?;
    }
    Ok(dqn)
}

/// The peers' MLP micro-benchmark: a 10→64→64→1 ReLU network, forward + backward + Adam on
/// a batch of 256.
pub struct MlpStep {
    net: Mlp,
    adam: Adam,
    x: Vec<f32>,
    d_out: Vec<f32>,
    grads: Vec<f32>,
    tape: Tape,
}

impl MlpStep {
    /// The network and a batch of inputs, drawn from `seed`.
    pub fn new(seed: u64) -> Result<MlpStep> {
        let mut rng = Rng::seed(seed);
        let net = Mlp::new(&[10, 64, 64, 1], Activation::Relu, &mut rng)?;
        let mut x = vec![0.0; 256 * 10];
        rng.fill_normal(&mut x);
        Ok(MlpStep {
            adam: Adam::new(net.params().len(), 1e-3),
            grads: vec![0.0; net.params().len()],
            net,
            x,
            d_out: vec![1.0 / 256.0; 256],
            tape: Tape::default(),
        })
    }

    /// One forward and backward pass over the batch.
    pub fn step(&mut self) {
        self.net.forward(&self.x, 256, &mut self.tape);
        self.grads.fill(0.0);
        self.net.backward(&mut self.tape, &self.d_out, Some(&mut self.grads), None);
        self.adam.step(self.net.params_mut(), &self.grads);
    }
}

/// Fixed `m×k` and `k×n` matrices to multiply repeatedly.
pub struct Matmul {
    m: usize,
    n: usize,
    k: usize,
    a: Vec<f32>,
    b: Vec<f32>,
    c: Vec<f32>,
}

impl Matmul {
    /// Random `m×k` and `k×n` inputs drawn from `seed`.
    pub fn new(m: usize, n: usize, k: usize, seed: u64) -> Matmul {
        let mut rng = Rng::seed(seed);
        let (mut a, mut b) = (vec![0.0; m * k], vec![0.0; k * n]);
        rng.fill_normal(&mut a);
        rng.fill_normal(&mut b);
        Matmul { m, n, k, a, b, c: vec![0.0; m * n] }
    }

    /// `(m, n, k)`.
    pub fn shape(&self) -> (usize, usize, usize) {
        (self.m, self.n, self.k)
    }

    /// Floating-point operations one product takes (`2·m·n·k`).
    pub fn flops(&self) -> f64 {
        2.0 * (self.m * self.n * self.k) as f64
    }

    /// `reps` products `C = A·B`; returns one element so the work cannot be skipped.
    pub fn run(&mut self, reps: usize) -> f32 {
        for _ in 0..reps {
            gemm(self.m, self.n, self.k, &self.a, false, &self.b, false, &mut self.c, false);
        }
        self.c[0]
    }

    /// The last product, `m×n` row-major.
    pub fn output(&self) -> &[f32] {
        &self.c
    }

    /// `(a, b)`, for comparing with another implementation.
    pub fn inputs(&self) -> (&[f32], &[f32]) {
        (&self.a, &self.b)
    }
}

/// The crawler stepped with uniformly random joint rates (a new action every step, a reset
/// every 200), for environment steps per second.
pub struct CrawlerRandom {
    env: crate::env::TimeLimit<crate::env::crawler::Crawler>,
    rng: Rng,
    action: Vec<f32>,
}

impl CrawlerRandom {
    /// The crawler with its time limit, and a generator for the actions, seeded with `seed`.
    pub fn new(seed: u64) -> Result<CrawlerRandom> {
        use crate::env::Env;
        use crate::env::crawler::{Crawler, CrawlerConfig, EPISODE_STEPS};
        let mut env =
            crate::env::TimeLimit::new(Crawler::new(CrawlerConfig::default())?, EPISODE_STEPS)?;
        env.reset(None);
        Ok(CrawlerRandom {
            action: vec![0.0; env.inner.config().joints()],
            env,
            rng: Rng::seed(seed),
        })
    }

    /// `n` environment steps; returns the last reward.
    pub fn run(&mut self, n: usize) -> Result<f64> {
        use crate::env::Env;
        let mut last = 0.0;
        for _ in 0..n {
            for a in &mut self.action {
                *a = self.rng.uniform_f32(-1.0, 1.0);
            }
            let step = self.env.step(&self.action)?;
            last = step.reward;
            if step.truncated || step.terminated {
                self.env.reset(None);
            }
        }
        Ok(last)
    }
}

/// The crawler lab with SAC's `preset`, trained past its warm-up (`learning_starts` steps), so
/// that every further step is an environment step plus the preset's share of gradient steps.
pub fn crawler_lab(preset: &str, seed: u64) -> Result<crate::lab::deep::DeepLab> {
    use crate::lab::deep::{DeepLab, DeepLabConfig, DeepTask};
    let sac = SacConfig::preset(preset)?;
    let warm_up = sac.learning_starts + sac.batch_size;
    let mut lab = DeepLab::new(DeepLabConfig {
        task: DeepTask::Crawler,
        sac: Some(sac),
        seed,
        ..DeepLabConfig::default()
    })?;
    lab.advance(warm_up, crate::agent::Mode::Train)?;
    Ok(lab)
}
