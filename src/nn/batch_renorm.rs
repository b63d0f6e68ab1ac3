//! Batch renormalisation (Ioffe, 2017), the normalisation CrossQ puts in its critics.
//!
//! In training a layer normalises each feature by the batch's own mean `μ_B` and standard
//! deviation `σ_B = √(var_B + ε)`, then corrects towards the running statistics `(μ, σ)`:
//! `x̂ = r·(x − μ_B)/σ_B + d` with `r = clip(σ_B/σ, 1/r_max, r_max)` and
//! `d = clip((μ_B − μ)/σ, −d_max, d_max)`, both treated as constants by the backward pass (the
//! paper's stop-gradient). For its first `warmup` training passes it is plain batch norm
//! (`r = 1`, `d = 0`), while the running statistics settle. In evaluation it uses the running
//! statistics alone: `x̂ = (x − μ)/σ`. Either way the output is `scale·x̂ + shift`, one learned
//! pair per feature.
//!
//! The running statistics move by `momentum` towards each training batch's mean and unbiased
//! variance (PyTorch's convention for the running variance); the batch itself is normalised by
//! its biased variance, as batch norm does. A forward pass does not change the layer: the batch
//! statistics it measured stay on its tape until [`BatchRenorm::commit`] folds them in, so a
//! pass can be checked, or repeated, without side effects.
//!
//! Deterministic: sums run over the rows in order, and the only function beyond the four
//! operations is the square root, which IEEE arithmetic rounds exactly on every target.

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::snapshot;

/// A layer's fixed settings (the same for every layer of a network).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RenormSettings {
    /// How far the running statistics move towards each training batch's, in `(0, 1]`.
    pub momentum: f32,
    /// Added to every variance before its square root.
    pub eps: f32,
    /// Training passes that run as plain batch norm before `r` and `d` apply.
    pub warmup: u64,
    /// Bound on the scale correction `r` (at least 1).
    pub r_max: f32,
    /// Bound on the shift correction `d` (at least 0).
    pub d_max: f32,
}

/// Whether a pass normalises by the batch (training) or by the running statistics.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum NormMode {
    /// Batch statistics, corrected by `r` and `d` after the warm-up.
    Train,
    /// The running statistics.
    Eval,
}

/// One layer's running statistics, as a snapshot stores them.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RenormState {
    /// Running mean per feature.
    #[serde(with = "snapshot::floats")]
    pub mean: Vec<f32>,
    /// Running variance per feature (never negative).
    #[serde(with = "snapshot::floats")]
    pub var: Vec<f32>,
    /// Training passes committed.
    pub steps: u64,
}

/// The running statistics of one batch-renormalisation layer over `features` features (its
/// `scale` and `shift` live in the network's parameter vector, so one optimiser sees them).
#[derive(Clone, Debug, PartialEq)]
pub struct BatchRenorm {
    settings: RenormSettings,
    mean: Vec<f32>,
    var: Vec<f32>,
    steps: u64,
}

/// What a forward pass keeps for its backward pass and for [`BatchRenorm::commit`].
#[derive(Clone, Debug, Default)]
pub struct RenormTape {
    batch: usize,
    mode: Option<NormMode>,
    /// `batch × features`: `(x − μ_B)/σ_B` in training, `(x − μ)/σ` in evaluation.
    z: Vec<f32>,
    /// `1/σ_B` in training, `1/σ` in evaluation.
    inv_std: Vec<f32>,
    /// The corrections of this pass (1 and 0 in evaluation and during the warm-up).
    r: Vec<f32>,
    d: Vec<f32>,
    /// The batch's mean and biased variance (training only), for `commit`.
    batch_mean: Vec<f32>,
    batch_var: Vec<f32>,
    /// Backward scratch: per-feature means of `∂L/∂z` and of `∂L/∂z · z`.
    mean_dz: Vec<f32>,
    mean_dz_z: Vec<f32>,
}

impl RenormTape {
    /// The normalised batch `z` of the last pass (`batch × features`).
    pub fn normalised(&self) -> &[f32] {
        &self.z
    }

    /// The scale corrections `r` of the last pass, per feature.
    pub fn r(&self) -> &[f32] {
        &self.r
    }

    /// The shift corrections `d` of the last pass, per feature.
    pub fn d(&self) -> &[f32] {
        &self.d
    }
}

impl BatchRenorm {
    /// A layer over `features` features, its running statistics at mean 0 and variance 1.
    pub fn new(features: usize, settings: RenormSettings) -> BatchRenorm {
        BatchRenorm { settings, mean: vec![0.0; features], var: vec![1.0; features], steps: 0 }
    }

    /// Numbers per row.
    pub fn features(&self) -> usize {
        self.mean.len()
    }

    /// The running mean per feature.
    pub fn running_mean(&self) -> &[f32] {
        &self.mean
    }

    /// The running variance per feature.
    pub fn running_var(&self) -> &[f32] {
        &self.var
    }

    /// Training passes committed so far (the warm-up counts these).
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// Whether the next training pass is still plain batch norm.
    pub fn warming_up(&self) -> bool {
        self.steps < self.settings.warmup
    }

    /// `y = scale·x̂ + shift` for `batch` rows of `x` (`batch × features`, as `y`), `x̂` as
    /// `mode` says (see the module docs); recorded on `tape`. Changes nothing in the layer.
    #[allow(clippy::too_many_arguments)]
    pub fn forward(
        &self,
        x: &[f32],
        batch: usize,
        scale: &[f32],
        shift: &[f32],
        mode: NormMode,
        tape: &mut RenormTape,
        y: &mut [f32],
    ) {
        let n = self.features();
        let s = &self.settings;
        tape.batch = batch;
        tape.mode = Some(mode);
        tape.z.resize(batch * n, 0.0);
        for v in [&mut tape.inv_std, &mut tape.r, &mut tape.d, &mut tape.batch_mean] {
            v.resize(n, 0.0);
        }
        tape.batch_var.resize(n, 0.0);
        match mode {
            NormMode::Train => {
                let mean = &mut tape.batch_mean;
                mean.fill(0.0);
                for row in x.chunks_exact(n).take(batch) {
                    mean.iter_mut().zip(row).for_each(|(m, &v)| *m += v);
                }
                let rows = batch as f32;
                mean.iter_mut().for_each(|m| *m /= rows);
                let var = &mut tape.batch_var;
                var.fill(0.0);
                for row in x.chunks_exact(n).take(batch) {
                    var.iter_mut().zip(row).zip(mean.iter()).for_each(|((v, &x), &m)| {
                        let e = x - m;
                        *v += e * e;
                    });
                }
                var.iter_mut().for_each(|v| *v /= rows);
                let warm = self.warming_up();
                for j in 0..n {
                    let std = (var[j] + s.eps).sqrt();
                    tape.inv_std[j] = 1.0 / std;
                    if warm {
                        tape.r[j] = 1.0;
                        tape.d[j] = 0.0;
                    } else {
                        let running_std = (self.var[j] + s.eps).sqrt();
                        tape.r[j] = (std / running_std).clamp(1.0 / s.r_max, s.r_max);
                        tape.d[j] =
                            ((mean[j] - self.mean[j]) / running_std).clamp(-s.d_max, s.d_max);
                    }
                }
            }
            NormMode::Eval => {
                for j in 0..n {
                    tape.inv_std[j] = 1.0 / (self.var[j] + s.eps).sqrt();
                    tape.batch_mean[j] = self.mean[j];
                }
                tape.r.fill(1.0);
                tape.d.fill(0.0);
            }
        }
        // Evaluation centres on the running mean, which `batch_mean` holds then.
        let rows = x.chunks_exact(n).zip(tape.z.chunks_exact_mut(n)).zip(y.chunks_exact_mut(n));
        for ((x, z), y) in rows.take(batch) {
            for j in 0..n {
                z[j] = (x[j] - tape.batch_mean[j]) * tape.inv_std[j];
                y[j] = scale[j] * (tape.r[j] * z[j] + tape.d[j]) + shift[j];
            }
        }
    }

    /// Folds a training pass's batch statistics into the running ones and counts the pass (an
    /// evaluation pass changes nothing).
    pub fn commit(&mut self, tape: &RenormTape) {
        if tape.mode != Some(NormMode::Train) {
            return;
        }
        let m = self.settings.momentum;
        // The running variance is unbiased (n / (n − 1)), as PyTorch's; a single row has none.
        let unbias = if tape.batch > 1 { tape.batch as f32 / (tape.batch - 1) as f32 } else { 1.0 };
        for j in 0..self.features() {
            self.mean[j] += m * (tape.batch_mean[j] - self.mean[j]);
            self.var[j] += m * (tape.batch_var[j] * unbias - self.var[j]);
        }
        self.steps += 1;
    }

    /// Backward pass for the forward pass on `tape`, given `d_y = ∂L/∂y`: adds `∂L/∂scale`
    /// and `∂L/∂shift` into `d_scale` and `d_shift` and writes `∂L/∂x` into `d_x` (each
    /// `batch × features`). In training the gradient flows through the batch statistics (every
    /// row's input reaches every row's output) but not through `r` and `d`.
    pub fn backward(
        &self,
        tape: &mut RenormTape,
        scale: &[f32],
        d_y: &[f32],
        d_scale: &mut [f32],
        d_shift: &mut [f32],
        d_x: &mut [f32],
    ) {
        let (n, batch) = (self.features(), tape.batch);
        let RenormTape { z, inv_std, r, d, mean_dz, mean_dz_z, mode, .. } = tape;
        for (dy, z) in d_y.chunks_exact(n).zip(z.chunks_exact(n)).take(batch) {
            for j in 0..n {
                d_scale[j] += dy[j] * (r[j] * z[j] + d[j]);
                d_shift[j] += dy[j];
            }
        }
        if *mode == Some(NormMode::Eval) {
            for (dx, dy) in d_x.chunks_exact_mut(n).zip(d_y.chunks_exact(n)).take(batch) {
                for j in 0..n {
                    dx[j] = dy[j] * scale[j] * inv_std[j];
                }
            }
            return;
        }
        // ∂L/∂z = ∂L/∂y·scale·r; through z = (x − μ_B)/σ_B,
        // ∂L/∂x = (∂L/∂z − mean(∂L/∂z) − z·mean(∂L/∂z·z)) / σ_B.
        mean_dz.clear();
        mean_dz.resize(n, 0.0);
        mean_dz_z.clear();
        mean_dz_z.resize(n, 0.0);
        for (dy, z) in d_y.chunks_exact(n).zip(z.chunks_exact(n)).take(batch) {
            for j in 0..n {
                let dz = dy[j] * scale[j] * r[j];
                mean_dz[j] += dz;
                mean_dz_z[j] += dz * z[j];
            }
        }
        let rows = batch as f32;
        mean_dz.iter_mut().for_each(|v| *v /= rows);
        mean_dz_z.iter_mut().for_each(|v| *v /= rows);
        let rows = d_x.chunks_exact_mut(n).zip(d_y.chunks_exact(n)).zip(z.chunks_exact(n));
        for ((dx, dy), z) in rows.take(batch) {
            for j in 0..n {
                let dz = dy[j] * scale[j] * r[j];
                dx[j] = (dz - mean_dz[j] - z[j] * mean_dz_z[j]) * inv_std[j];
            }
        }
    }

    /// The running statistics, for a snapshot.
    pub fn state(&self) -> RenormState {
        RenormState { mean: self.mean.clone(), var: self.var.clone(), steps: self.steps }
    }

    /// Puts back what [`BatchRenorm::state`] took: this layer's width, finite, variances not
    /// negative.
    pub fn restore(&mut self, state: &RenormState) -> Result<()> {
        snapshot::check_finite("running mean", &state.mean)?;
        snapshot::check_finite("running variance", &state.var)?;
        if state.var.iter().any(|&v| v < 0.0) {
            return Err(Error::Snapshot("a running variance is negative".into()));
        }
        snapshot::check_count("batch renorm step count", state.steps)?;
        snapshot::copy_into("running means", &mut self.mean, &state.mean)?;
        snapshot::copy_into("running variances", &mut self.var, &state.var)?;
        self.steps = state.steps;
        Ok(())
    }
}
