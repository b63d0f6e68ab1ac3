//! CMA-ES, the standard (μ/μ_w, λ) evolution strategy with cumulative step-size adaptation and
//! rank-one plus rank-μ covariance updates (Hansen, "The CMA Evolution Strategy: A Tutorial",
//! 2016, with its default parameters), maximising over the unit box `[0, 1]ⁿ`. Samples outside
//! the box are reflected into it and the reflected point is what the update learns from (the
//! strategy sees the designs that were actually evaluated).

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result, check_range};
use crate::rng::Rng;

/// CMA-ES's settings (the rest are Hansen's defaults for the dimension).
#[cfg_attr(feature = "ts", derive(specta::Type))]
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CmaesConfig {
    /// Initial step size in box widths. Default 0.3.
    pub sigma: f64,
    /// Offspring per generation λ; 0 means the default `4 + ⌊3 ln n⌋` (10 for 8 lengths).
    /// Default 0.
    pub population: usize,
}

impl Default for CmaesConfig {
    fn default() -> Self {
        CmaesConfig { sigma: 0.3, population: 0 }
    }
}

impl CmaesConfig {
    /// Refuses settings out of range, naming the field.
    pub fn validate(&self) -> Result<()> {
        check_range("cmaes.sigma", self.sigma, 1e-6, 10.0)?;
        if self.population == 1 {
            return Err(Error::config(
                "cmaes.population",
                "needs at least 2 offspring (or 0 for the default)",
            ));
        }
        check_range("cmaes.population", self.population as f64, 0.0, 10_000.0)
    }
}

/// (μ/μ_w, λ)-CMA-ES on the unit box, asked for a generation and told its values.
#[derive(Clone, Debug)]
pub struct Cmaes {
    n: usize,
    lambda: usize,
    weights: Vec<f64>,
    mu_eff: f64,
    c_sigma: f64,
    d_sigma: f64,
    c_c: f64,
    c_1: f64,
    c_mu: f64,
    chi_n: f64,
    mean: Vec<f64>,
    sigma: f64,
    /// Covariance, row-major n×n, and its eigendecomposition `C = B diag(D²) Bᵀ`.
    c: Vec<f64>,
    b: Vec<f64>,
    d: Vec<f64>,
    p_sigma: Vec<f64>,
    p_c: Vec<f64>,
    generation: u64,
}

impl Cmaes {
    /// Starts at `mean` (inside the unit box).
    pub fn new(config: &CmaesConfig, mean: &[f64]) -> Result<Cmaes> {
        config.validate()?;
        let n = mean.len();
        if n == 0 || mean.iter().any(|m| !(0.0..=1.0).contains(m)) {
            return Err(Error::config(
                "cmaes mean",
                "needs at least one coordinate, each in [0, 1]",
            ));
        }
        let nf = n as f64;
        let lambda = if config.population == 0 {
            4 + libm::floor(3.0 * libm::log(nf)) as usize
        } else {
            config.population
        };
        let mu = lambda / 2;
        let raw: Vec<f64> =
            (0..mu).map(|i| libm::log(mu as f64 + 0.5) - libm::log(i as f64 + 1.0)).collect();
        let total: f64 = raw.iter().sum();
        let weights: Vec<f64> = raw.iter().map(|w| w / total).collect();
        let mu_eff = 1.0 / weights.iter().map(|w| w * w).sum::<f64>();
        let c_sigma = (mu_eff + 2.0) / (nf + mu_eff + 5.0);
        let d_sigma = 1.0 + 2.0 * (((mu_eff - 1.0) / (nf + 1.0)).sqrt() - 1.0).max(0.0) + c_sigma;
        let c_c = (4.0 + mu_eff / nf) / (nf + 4.0 + 2.0 * mu_eff / nf);
        let c_1 = 2.0 / ((nf + 1.3) * (nf + 1.3) + mu_eff);
        let c_mu = (1.0 - c_1)
            .min(2.0 * (mu_eff - 2.0 + 1.0 / mu_eff) / ((nf + 2.0) * (nf + 2.0) + mu_eff));
        let chi_n = nf.sqrt() * (1.0 - 1.0 / (4.0 * nf) + 1.0 / (21.0 * nf * nf));
        let eye: Vec<f64> = (0..n * n).map(|k| if k / n == k % n { 1.0 } else { 0.0 }).collect();
        Ok(Cmaes {
            n,
            lambda,
            weights,
            mu_eff,
            c_sigma,
            d_sigma,
            c_c,
            c_1,
            c_mu,
            chi_n,
            mean: mean.to_vec(),
            sigma: config.sigma,
            c: eye.clone(),
            b: eye,
            d: vec![1.0; n],
            p_sigma: vec![0.0; n],
            p_c: vec![0.0; n],
            generation: 0,
        })
    }

    /// Offspring per generation.
    pub fn lambda(&self) -> usize {
        self.lambda
    }

    /// The distribution's mean, in the unit box.
    pub fn mean(&self) -> &[f64] {
        &self.mean
    }

    /// The global step size σ.
    pub fn sigma(&self) -> f64 {
        self.sigma
    }

    /// Generations told so far.
    pub fn generation(&self) -> u64 {
        self.generation
    }

    /// One generation of λ points in the unit box.
    pub fn ask(&self, rng: &mut Rng) -> Vec<Vec<f64>> {
        let n = self.n;
        let mut z = vec![0.0f32; n];
        (0..self.lambda)
            .map(|_| {
                rng.fill_normal(&mut z);
                (0..n)
                    .map(|i| {
                        let y: f64 =
                            (0..n).map(|j| self.b[i * n + j] * self.d[j] * z[j] as f64).sum();
                        reflect(self.mean[i] + self.sigma * y)
                    })
                    .collect()
            })
            .collect()
    }

    /// Learns from one generation's points and their values (higher is better).
    pub fn tell(&mut self, points: &[Vec<f64>], values: &[f64]) -> Result<()> {
        let n = self.n;
        if points.len() != self.lambda
            || values.len() != self.lambda
            || points.iter().any(|p| p.len() != n)
        {
            return Err(Error::ShapeMismatch {
                what: "CMA-ES generation",
                expected: format!("{} points of {n}", self.lambda),
                got: format!("{} points", points.len()),
            });
        }
        let mut order: Vec<usize> = (0..self.lambda).collect();
        let key = |i: usize| if values[i].is_finite() { values[i] } else { f64::NEG_INFINITY };
        order.sort_by(|&a, &b| key(b).total_cmp(&key(a)).then(a.cmp(&b)));
        let ys: Vec<Vec<f64>> = order[..self.weights.len()]
            .iter()
            .map(|&i| (0..n).map(|k| (points[i][k] - self.mean[k]) / self.sigma).collect())
            .collect();
        let y_w: Vec<f64> =
            (0..n).map(|k| self.weights.iter().zip(&ys).map(|(w, y)| w * y[k]).sum()).collect();
        for (m, y) in self.mean.iter_mut().zip(&y_w) {
            *m += self.sigma * y;
        }
        // C^{-1/2} y_w = B D⁻¹ Bᵀ y_w.
        let bt_y: Vec<f64> = (0..n)
            .map(|j| (0..n).map(|i| self.b[i * n + j] * y_w[i]).sum::<f64>() / self.d[j])
            .collect();
        let c_inv_half_y: Vec<f64> =
            (0..n).map(|i| (0..n).map(|j| self.b[i * n + j] * bt_y[j]).sum()).collect();
        let ks = (self.c_sigma * (2.0 - self.c_sigma) * self.mu_eff).sqrt();
        for (p, y) in self.p_sigma.iter_mut().zip(&c_inv_half_y) {
            *p = (1.0 - self.c_sigma) * *p + ks * y;
        }
        self.generation += 1;
        let ps_norm = self.p_sigma.iter().map(|p| p * p).sum::<f64>().sqrt();
        let decay = 1.0 - libm::pow(1.0 - self.c_sigma, 2.0 * self.generation as f64);
        let h_sigma = if ps_norm / decay.sqrt() < (1.4 + 2.0 / (n as f64 + 1.0)) * self.chi_n {
            1.0
        } else {
            0.0
        };
        let kc = (self.c_c * (2.0 - self.c_c) * self.mu_eff).sqrt();
        for (p, y) in self.p_c.iter_mut().zip(&y_w) {
            *p = (1.0 - self.c_c) * *p + h_sigma * kc * y;
        }
        let keep =
            1.0 - self.c_1 - self.c_mu + (1.0 - h_sigma) * self.c_1 * self.c_c * (2.0 - self.c_c);
        for i in 0..n {
            for j in 0..n {
                let rank_mu: f64 = self.weights.iter().zip(&ys).map(|(w, y)| w * y[i] * y[j]).sum();
                self.c[i * n + j] = keep * self.c[i * n + j]
                    + self.c_1 * self.p_c[i] * self.p_c[j]
                    + self.c_mu * rank_mu;
            }
        }
        self.sigma *= libm::exp((self.c_sigma / self.d_sigma) * (ps_norm / self.chi_n - 1.0));
        // A step size far larger than the box says nothing more; far smaller has converged.
        self.sigma = self.sigma.clamp(1e-12, 10.0);
        let (eigenvalues, vectors) = jacobi_eigen(&self.c, n);
        self.d = eigenvalues.iter().map(|&e| e.max(1e-20).sqrt()).collect();
        self.b = vectors;
        Ok(())
    }
}

/// `x` folded back into `[0, 1]` as a mirror would.
fn reflect(x: f64) -> f64 {
    let m = x.rem_euclid(2.0);
    if m > 1.0 { 2.0 - m } else { m }
}

/// Eigenvalues and eigenvectors (columns of the row-major result) of a symmetric `n×n` matrix by
/// cyclic Jacobi rotations; exact enough for CMA-ES's small covariances.
fn jacobi_eigen(matrix: &[f64], n: usize) -> (Vec<f64>, Vec<f64>) {
    let mut a = matrix.to_vec();
    // Symmetrise what rounding left uneven.
    for i in 0..n {
        for j in 0..i {
            let s = 0.5 * (a[i * n + j] + a[j * n + i]);
            a[i * n + j] = s;
            a[j * n + i] = s;
        }
    }
    let mut v: Vec<f64> = (0..n * n).map(|k| if k / n == k % n { 1.0 } else { 0.0 }).collect();
    for _sweep in 0..100 {
        let off: f64 = (0..n)
            .flat_map(|i| (0..n).filter(move |&j| j != i).map(move |j| (i, j)))
            .map(|(i, j)| a[i * n + j] * a[i * n + j])
            .sum();
        let diag: f64 = (0..n).map(|i| a[i * n + i] * a[i * n + i]).sum();
        if off <= 1e-30 * diag.max(1e-300) {
            break;
        }
        for p in 0..n {
            for q in p + 1..n {
                let apq = a[p * n + q];
                if apq == 0.0 {
                    continue;
                }
                let theta = (a[q * n + q] - a[p * n + p]) / (2.0 * apq);
                let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
                let c = 1.0 / (t * t + 1.0).sqrt();
                let s = t * c;
                for k in 0..n {
                    let (akp, akq) = (a[k * n + p], a[k * n + q]);
                    a[k * n + p] = c * akp - s * akq;
                    a[k * n + q] = s * akp + c * akq;
                }
                for k in 0..n {
                    let (apk, aqk) = (a[p * n + k], a[q * n + k]);
                    a[p * n + k] = c * apk - s * aqk;
                    a[q * n + k] = s * apk + c * aqk;
                }
                for k in 0..n {
                    let (vkp, vkq) = (v[k * n + p], v[k * n + q]);
                    v[k * n + p] = c * vkp - s * vkq;
                    v[k * n + q] = s * vkp + c * vkq;
                }
            }
        }
    }
    ((0..n).map(|i| a[i * n + i]).collect(), v)
}
