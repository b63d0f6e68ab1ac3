//! Adam, as PyTorch's `torch.optim.Adam` with its defaults (β = (0.9, 0.999), ε = 1e-8, no
//! weight decay, bias-corrected).

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::nn::elementwise::widest;
use crate::snapshot;

/// Adam's moments and step count, as a lab snapshot stores them (the hyperparameters come from
/// the lab's config).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AdamState {
    /// The first-moment estimates.
    #[serde(with = "snapshot::floats")]
    pub m: Vec<f32>,
    /// The second-moment estimates (never negative).
    #[serde(with = "snapshot::floats")]
    pub v: Vec<f32>,
    /// Steps taken.
    pub t: u64,
}

/// Adam's state for one parameter vector: the moment estimates and the step count.
#[derive(Clone, Debug, PartialEq)]
pub struct Adam {
    /// Step size.
    pub lr: f32,
    /// Decay of the first-moment (mean) estimate.
    pub beta1: f32,
    /// Decay of the second-moment estimate.
    pub beta2: f32,
    /// Added to the second moment's root, so a zero gradient does not divide by zero.
    pub eps: f32,
    m: Vec<f32>,
    v: Vec<f32>,
    t: u64,
}

impl Adam {
    /// Fresh state for `params` parameters at step size `lr`, PyTorch's other defaults.
    pub fn new(params: usize, lr: f32) -> Adam {
        Adam {
            lr,
            beta1: 0.9,
            beta2: 0.999,
            eps: 1e-8,
            m: vec![0.0; params],
            v: vec![0.0; params],
            t: 0,
        }
    }

    /// Steps taken.
    pub fn steps(&self) -> u64 {
        self.t
    }

    /// The moments and step count, for a snapshot.
    pub fn state(&self) -> AdamState {
        AdamState { m: self.m.clone(), v: self.v.clone(), t: self.t }
    }

    /// Puts back what [`Adam::state`] took; the moments must have this optimiser's length and
    /// be finite, the second ones not negative.
    pub fn restore(&mut self, state: &AdamState) -> Result<()> {
        snapshot::check_finite("adam moment", &state.m)?;
        snapshot::check_finite("adam moment", &state.v)?;
        if state.v.iter().any(|&v| v < 0.0) {
            return Err(Error::Snapshot("an adam second moment is negative".into()));
        }
        snapshot::check_count("adam step count", state.t)?;
        snapshot::copy_into("adam first moments", &mut self.m, &state.m)?;
        snapshot::copy_into("adam second moments", &mut self.v, &state.v)?;
        self.t = state.t;
        Ok(())
    }

    /// One update of `params` along `grads`.
    pub fn step(&mut self, params: &mut [f32], grads: &[f32]) {
        assert!(
            params.len() == self.m.len() && grads.len() == self.m.len(),
            "adam: parameter count changed"
        );
        self.t += 1;
        let t = self.t.min(i32::MAX as u64) as i32;
        let bc1 = 1.0 - libm::pow(self.beta1 as f64, t as f64);
        let bc2 = 1.0 - libm::pow(self.beta2 as f64, t as f64);
        let step = (self.lr as f64 / bc1) as f32;
        let bc2_sqrt = bc2.sqrt() as f32;
        let k = Coefficients { b1: self.beta1, b2: self.beta2, eps: self.eps, step, bc2_sqrt };
        update(&k, params, grads, &mut self.m, &mut self.v);
    }
}

struct Coefficients {
    b1: f32,
    b2: f32,
    eps: f32,
    step: f32,
    bc2_sqrt: f32,
}

widest! {
    /// The element-wise update; square root and division are exact in IEEE arithmetic, so wider
    /// vectors give the same bits.
    fn update(k: &Coefficients, params: &mut [f32], grads: &[f32], m: &mut [f32], v: &mut [f32]) {
        for (((p, &g), m), v) in params.iter_mut().zip(grads).zip(m).zip(v) {
            *m = k.b1 * *m + (1.0 - k.b1) * g;
            *v = k.b2 * *v + (1.0 - k.b2) * g * g;
            *p -= k.step * *m / (v.sqrt() / k.bc2_sqrt + k.eps);
        }
    }
}
