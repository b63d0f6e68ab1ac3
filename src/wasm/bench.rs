//! The benchmark handles (only with the `bench` feature, so the default package carries none of
//! them): `LearnerBench`, the workloads of `bench/learners.mjs`, and `CrawlerBench`, those of
//! `bench/crawler.mjs`. The workloads themselves are `snakelab::lab::bench`'s, shared with the
//! native benchmarks; JS times the calls.

use crate::wasm::error::ThrownError;
use wasm_bindgen::prelude::*;

use crate::agent::dqn::Dqn;
use crate::agent::sac::Sac;
use crate::lab::bench::{self, CrawlerRandom, Matmul, MlpStep};

/// The benchmark workloads (see `snakelab::lab::bench`); JS times the calls.
#[wasm_bindgen]
pub struct LearnerBench {
    sac: Option<Sac>,
    dqn: Option<Dqn>,
    mlp: Option<MlpStep>,
    matmul: Option<Matmul>,
}

#[wasm_bindgen]
impl LearnerBench {
    /// An empty bench: each `setup…` call builds the learner its timed calls run.
    #[wasm_bindgen(constructor)]
    pub fn new() -> LearnerBench {
        LearnerBench { sac: None, dqn: None, mlp: None, matmul: None }
    }

    /// SAC with hidden sizes `(h1, h2)` on `obs_dim` observations and `act_dim` actions, its
    /// replay buffer filled with random transitions.
    #[wasm_bindgen(js_name = setupSac)]
    pub fn setup_sac(
        &mut self,
        obs_dim: u32,
        act_dim: u32,
        h1: u32,
        h2: u32,
    ) -> Result<(), ThrownError> {
        self.sac =
            Some(bench::sac(obs_dim as usize, act_dim as usize, &[h1 as usize, h2 as usize], 2)?);
        Ok(())
    }

    /// `n` SAC gradient steps on the filled replay buffer.
    #[wasm_bindgen(js_name = sacUpdates)]
    pub fn sac_updates(&mut self, n: u32) -> Result<(), ThrownError> {
        let sac = self.sac.as_mut().ok_or_else(|| ThrownError::internal("call setupSac first"))?;
        (0..n).try_for_each(|_| sac.update())?;
        Ok(())
    }

    /// `n` batch-1 greedy actions of the SAC actor on a fixed observation.
    #[wasm_bindgen(js_name = sacInference)]
    pub fn sac_inference(&mut self, n: u32) -> Result<f32, ThrownError> {
        let sac = self.sac.as_mut().ok_or_else(|| ThrownError::internal("call setupSac first"))?;
        let obs = vec![0.1; sac.obs_dim()];
        let mut last = 0.0;
        for _ in 0..n {
            last = sac.greedy_action(&obs)?[0];
        }
        Ok(last)
    }

    /// DQN on `obs_dim` observations and `actions` actions, its replay buffer filled with random
    /// transitions.
    #[wasm_bindgen(js_name = setupDqn)]
    pub fn setup_dqn(&mut self, obs_dim: u32, actions: u32) -> Result<(), ThrownError> {
        self.dqn = Some(bench::dqn(obs_dim as usize, actions as usize, 3)?);
        Ok(())
    }

    /// `n` DQN gradient steps on the filled replay buffer.
    #[wasm_bindgen(js_name = dqnUpdates)]
    pub fn dqn_updates(&mut self, n: u32) -> Result<(), ThrownError> {
        let dqn = self.dqn.as_mut().ok_or_else(|| ThrownError::internal("call setupDqn first"))?;
        (0..n).try_for_each(|_| dqn.update())?;
        Ok(())
    }

    /// `n` forward, backward and Adam steps of the 10-64-64-1 MLP on a batch of 256.
    #[wasm_bindgen(js_name = mlpSteps)]
    pub fn mlp_steps(&mut self, n: u32) -> Result<(), ThrownError> {
        if self.mlp.is_none() {
            self.mlp = Some(MlpStep::new(4)?);
        }
        if let Some(mlp) = self.mlp.as_mut() {
            (0..n).for_each(|_| mlp.step());
        }
        Ok(())
    }

    /// `reps` products of fixed `m×k` and `k×n` matrices; returns one element of the result.
    pub fn matmul(&mut self, m: u32, n: u32, k: u32, reps: u32) -> f32 {
        let (m, n, k) = (m as usize, n as usize, k as usize);
        if self.matmul.as_ref().map(Matmul::shape) != Some((m, n, k)) {
            self.matmul = Some(Matmul::new(m, n, k, 1));
        }
        self.matmul.as_mut().map_or(0.0, |mm| mm.run(reps as usize))
    }

    /// Floating-point operations of the products so far, to compute a SAC update's share.
    #[wasm_bindgen(js_name = flopCount)]
    pub fn flop_count(&self) -> f64 {
        crate::nn::gemm::flop_count() as f64
    }
}

impl Default for LearnerBench {
    fn default() -> Self {
        Self::new()
    }
}

/// The crawler's benchmark workloads (see `snakelab::lab::bench`); JS times the calls.
#[wasm_bindgen]
pub struct CrawlerBench {
    random: CrawlerRandom,
    lab: Option<crate::lab::deep::DeepLab>,
}

#[wasm_bindgen]
impl CrawlerBench {
    /// The random-rates workload with this seed (the training lab comes with `setupTraining`).
    #[wasm_bindgen(constructor)]
    pub fn new(seed: u32) -> Result<CrawlerBench, ThrownError> {
        Ok(CrawlerBench { random: CrawlerRandom::new(seed as u64)?, lab: None })
    }

    /// `n` environment steps with random joint rates; returns the last reward.
    #[wasm_bindgen(js_name = envSteps)]
    pub fn env_steps(&mut self, n: u32) -> Result<f64, ThrownError> {
        Ok(self.random.run(n as usize)?)
    }

    /// A crawler lab with SAC's `preset`, past its warm-up.
    #[wasm_bindgen(js_name = setupTraining)]
    pub fn setup_training(&mut self, preset: &str) -> Result<(), ThrownError> {
        self.lab = Some(bench::crawler_lab(preset, 1)?);
        Ok(())
    }

    /// `n` training steps (environment step plus learning).
    #[wasm_bindgen(js_name = trainSteps)]
    pub fn train_steps(&mut self, n: u32) -> Result<(), ThrownError> {
        let lab =
            self.lab.as_mut().ok_or_else(|| ThrownError::internal("call setupTraining first"))?;
        lab.advance(n as usize, crate::agent::Mode::Train)?;
        Ok(())
    }
}
