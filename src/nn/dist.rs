//! SAC's tanh-squashed Gaussian policy heads, forward (sample with the reparameterisation trick,
//! log-probability with the tanh correction) and backward (gradients for given upstream
//! gradients of the actions and log-probabilities). Two parameterisations, as SB3's:
//! - [`Squashed`]: state-dependent mean and log σ from the network (`DiagGaussian`), log σ
//!   clamped to `[LOG_STD_MIN, LOG_STD_MAX]`;
//! - [`Gsde`]: generalised state-dependent exploration, noise `latent · E` with one noise matrix
//!   `E = σ ∘ ε` per sample of ε, σ a learned `latent × actions` matrix, the latent features
//!   detached, the mean clipped by a hard tanh.

use crate::nn::gemm::gemm;

/// SB3's clamp on the network's log σ.
pub const LOG_STD_MIN: f32 = -20.0;
/// SB3's upper clamp on the network's log σ.
pub const LOG_STD_MAX: f32 = 2.0;
/// Keeps `log(1 − tanh² + ε)` finite when the action saturates (SB3's `TanhBijector` ε).
pub const TANH_EPS: f32 = 1e-6;
/// Added to gSDE's variance (SB3's `StateDependentNoiseDistribution` ε).
pub const GSDE_EPS: f32 = 1e-6;
const HALF_LN_2PI: f32 = 0.918_938_5;

/// `−log(1 − a² + ε)` and its derivative with respect to the pre-squash `u` (`a = tanh u`).
fn squash_correction(a: f32) -> (f32, f32) {
    let one_minus = 1.0 - a * a;
    (-libm::logf(one_minus + TANH_EPS), 2.0 * a * one_minus / (one_minus + TANH_EPS))
}

/// Diagonal squashed Gaussian: each row of `head` is `[mean (A) | log σ (A)]`.
pub struct Squashed;

impl Squashed {
    /// `actions = tanh(mean + σ·eps)`, `logp = log N(u; mean, σ) − Σ log(1 − a² + ε)`.
    pub fn forward(
        head: &[f32],
        eps: &[f32],
        act_dim: usize,
        actions: &mut [f32],
        logp: &mut [f32],
    ) {
        for (((h, e), a), lp) in head
            .chunks_exact(2 * act_dim)
            .zip(eps.chunks_exact(act_dim))
            .zip(actions.chunks_exact_mut(act_dim))
            .zip(logp.iter_mut())
        {
            let mut sum = 0.0;
            for j in 0..act_dim {
                let log_std = h[act_dim + j].clamp(LOG_STD_MIN, LOG_STD_MAX);
                let u = h[j] + libm::expf(log_std) * e[j];
                a[j] = libm::tanhf(u);
                sum += -0.5 * e[j] * e[j] - log_std - HALF_LN_2PI + squash_correction(a[j]).0;
            }
            *lp = sum;
        }
    }

    /// Writes `∂L/∂head` from `∂L/∂actions` and `∂L/∂logp`. The Gaussian term's dependence on
    /// the mean cancels (`(u − mean)/σ = eps`), leaving `−1` per log σ.
    #[allow(clippy::too_many_arguments)]
    pub fn backward(
        head: &[f32],
        eps: &[f32],
        act_dim: usize,
        actions: &[f32],
        d_actions: &[f32],
        d_logp: &[f32],
        d_head: &mut [f32],
    ) {
        let rows = head
            .chunks_exact(2 * act_dim)
            .zip(eps.chunks_exact(act_dim))
            .zip(actions.chunks_exact(act_dim));
        for ((((h, e), a), da), (&dlp, dh)) in rows
            .zip(d_actions.chunks_exact(act_dim))
            .zip(d_logp.iter().zip(d_head.chunks_exact_mut(2 * act_dim)))
        {
            for j in 0..act_dim {
                let raw = h[act_dim + j];
                let std = libm::expf(raw.clamp(LOG_STD_MIN, LOG_STD_MAX));
                let du = da[j] * (1.0 - a[j] * a[j]) + dlp * squash_correction(a[j]).1;
                dh[j] = du;
                // torch.clamp passes the gradient on the closed interval.
                dh[act_dim + j] = if (LOG_STD_MIN..=LOG_STD_MAX).contains(&raw) {
                    du * std * e[j] - dlp
                } else {
                    0.0
                };
            }
        }
    }
}

/// gSDE's saved forward quantities, reused by the backward pass.
#[derive(Clone, Debug, Default)]
pub struct Gsde {
    batch: usize,
    act_dim: usize,
    latent_dim: usize,
    clip_mean: f32,
    mean_raw: Vec<f32>,
    latent: Vec<f32>,
    latent_sq: Vec<f32>,
    /// `E = σ ∘ ε` (`latent × actions`).
    noise_mat: Vec<f32>,
    /// `σ²` (`latent × actions`).
    var_mat: Vec<f32>,
    /// `latent · E` per row.
    noise: Vec<f32>,
    /// `latent² · σ² + ε` per row.
    var: Vec<f32>,
    scratch: Vec<f32>,
    d_noise: Vec<f32>,
    d_var: Vec<f32>,
}

impl Gsde {
    /// The exploration matrix `E = exp(log σ) ∘ ε` for given standard normals `eps_mat`.
    pub fn noise_matrix(log_std: &[f32], eps_mat: &[f32], out: &mut Vec<f32>) {
        out.clear();
        out.extend(log_std.iter().zip(eps_mat).map(|(&ls, &e)| libm::expf(ls) * e));
    }

    /// The mean action before squashing: the mean head clipped to `±clip_mean` (0 = no clip).
    pub fn clip(x: f32, clip_mean: f32) -> f32 {
        if clip_mean > 0.0 { x.clamp(-clip_mean, clip_mean) } else { x }
    }

    /// The noise's σ per action for one row of latent features: `√(latent²·σ² + ε)`, the
    /// variance summed in [`Gsde::forward`]'s order (the same GEMM), so the same bits.
    pub fn std(latent: &[f32], log_std: &[f32]) -> Vec<f32> {
        let act_dim = log_std.len() / latent.len().max(1);
        let latent_sq: Vec<f32> = latent.iter().map(|x| x * x).collect();
        let var_mat: Vec<f32> = log_std.iter().map(|&ls| libm::expf(2.0 * ls)).collect();
        let mut var = vec![0.0; act_dim];
        gemm(1, act_dim, latent.len(), &latent_sq, false, &var_mat, false, &mut var, false);
        var.iter().map(|&v| libm::sqrtf(v + GSDE_EPS)).collect()
    }

    /// Samples `actions = tanh(clip(mean_raw) + latent·E)` for the `batch` rows of `latent`
    /// (`batch × latent_dim`; `log_std` and `eps_mat` are `latent_dim × actions`) and their
    /// log-probabilities under `N(mean, latent²·σ² + ε)` with the tanh correction.
    #[allow(clippy::too_many_arguments)]
    pub fn forward(
        &mut self,
        mean_raw: &[f32],
        latent: &[f32],
        log_std: &[f32],
        eps_mat: &[f32],
        batch: usize,
        clip_mean: f32,
        actions: &mut [f32],
        logp: &mut [f32],
    ) {
        let latent_dim = latent.len() / batch;
        let act_dim = log_std.len() / latent_dim;
        self.batch = batch;
        self.act_dim = act_dim;
        self.latent_dim = latent_dim;
        self.clip_mean = clip_mean;
        self.mean_raw.clear();
        self.mean_raw.extend_from_slice(&mean_raw[..batch * act_dim]);
        self.latent.clear();
        self.latent.extend_from_slice(&latent[..batch * latent_dim]);
        self.latent_sq.clear();
        self.latent_sq.extend(self.latent.iter().map(|x| x * x));
        Self::noise_matrix(log_std, eps_mat, &mut self.noise_mat);
        self.var_mat.clear();
        self.var_mat.extend(log_std.iter().map(|&ls| libm::expf(2.0 * ls)));
        self.noise.resize(batch * act_dim, 0.0);
        self.var.resize(batch * act_dim, 0.0);
        gemm(
            batch,
            act_dim,
            latent_dim,
            &self.latent,
            false,
            &self.noise_mat,
            false,
            &mut self.noise,
            false,
        );
        gemm(
            batch,
            act_dim,
            latent_dim,
            &self.latent_sq,
            false,
            &self.var_mat,
            false,
            &mut self.var,
            false,
        );
        for (row, lp) in logp.iter_mut().enumerate().take(batch) {
            let mut sum = 0.0;
            for j in 0..act_dim {
                let i = row * act_dim + j;
                self.var[i] += GSDE_EPS;
                let (n, v) = (self.noise[i], self.var[i]);
                actions[i] = libm::tanhf(Self::clip(mean_raw[i], clip_mean) + n);
                sum += -n * n / (2.0 * v) - 0.5 * libm::logf(v) - HALF_LN_2PI
                    + squash_correction(actions[i]).0;
            }
            *lp = sum;
        }
    }

    /// Writes `∂L/∂mean_raw` and adds `∂L/∂log σ` (no gradient reaches the latent features,
    /// which SB3 detaches).
    pub fn backward(
        &mut self,
        actions: &[f32],
        d_actions: &[f32],
        d_logp: &[f32],
        d_mean_raw: &mut [f32],
        d_log_std: &mut [f32],
    ) {
        let (batch, act_dim, latent_dim) = (self.batch, self.act_dim, self.latent_dim);
        self.d_noise.resize(batch * act_dim, 0.0);
        self.d_var.resize(batch * act_dim, 0.0);
        for (row, &dlp) in d_logp.iter().enumerate().take(batch) {
            for j in 0..act_dim {
                let i = row * act_dim + j;
                let a = actions[i];
                let du = d_actions[i] * (1.0 - a * a) + dlp * squash_correction(a).1;
                let raw = self.mean_raw[i];
                // Hardtanh passes the gradient strictly inside its range, as PyTorch's does.
                let inside =
                    self.clip_mean <= 0.0 || (raw > -self.clip_mean && raw < self.clip_mean);
                d_mean_raw[i] = if inside { du } else { 0.0 };
                let (n, v) = (self.noise[i], self.var[i]);
                self.d_noise[i] = du - dlp * n / v;
                self.d_var[i] = dlp * (n * n / (2.0 * v * v) - 0.5 / v);
            }
        }
        self.scratch.resize(latent_dim * act_dim, 0.0);
        gemm(
            latent_dim,
            act_dim,
            batch,
            &self.latent,
            true,
            &self.d_noise,
            false,
            &mut self.scratch,
            false,
        );
        for ((d, &s), &e) in d_log_std.iter_mut().zip(&self.scratch).zip(&self.noise_mat) {
            *d += s * e;
        }
        gemm(
            latent_dim,
            act_dim,
            batch,
            &self.latent_sq,
            true,
            &self.d_var,
            false,
            &mut self.scratch,
            false,
        );
        for ((d, &s), &v) in d_log_std.iter_mut().zip(&self.scratch).zip(&self.var_mat) {
            *d += 2.0 * s * v;
        }
    }
}
