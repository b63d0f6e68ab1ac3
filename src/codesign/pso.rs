//! Particle swarm optimisation over a box, maximising a function evaluated on the whole swarm at
//! once (the surrogate is a batched network pass). Clerc and Kennedy's constriction settings
//! (inertia 0.7298, c₁ = c₂ = 1.49618); positions are clipped to the box and a clipped
//! coordinate's velocity is zeroed; velocities are limited to `max_velocity` of the box's width.

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result, check_range};
use crate::rng::Rng;

/// Particle swarm's settings; the defaults are Clerc's constriction coefficients.
#[cfg_attr(feature = "ts", derive(specta::Type))]
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PsoConfig {
    /// Default 32.
    pub particles: usize,
    /// Default 50.
    pub iterations: usize,
    /// Default 0.7298.
    pub inertia: f64,
    /// Pull towards a particle's own best. Default 1.49618.
    pub cognitive: f64,
    /// Pull towards the swarm's best. Default 1.49618.
    pub social: f64,
    /// Largest speed per iteration, as a fraction of the box's width. Default 0.2.
    pub max_velocity: f64,
}

impl Default for PsoConfig {
    fn default() -> Self {
        PsoConfig {
            particles: 32,
            iterations: 50,
            inertia: 0.7298,
            cognitive: 1.49618,
            social: 1.49618,
            max_velocity: 0.2,
        }
    }
}

impl PsoConfig {
    /// Refuses settings out of range, naming the field.
    pub fn validate(&self) -> Result<()> {
        check_range("pso.particles", self.particles as f64, 1.0, 10_000.0)?;
        check_range("pso.iterations", self.iterations as f64, 0.0, 100_000.0)?;
        check_range("pso.inertia", self.inertia, 0.0, 2.0)?;
        check_range("pso.cognitive", self.cognitive, 0.0, 10.0)?;
        check_range("pso.social", self.social, 0.0, 10.0)?;
        check_range("pso.max_velocity", self.max_velocity, 1e-6, 1.0)
    }
}

/// The search's outcome.
#[derive(Clone, Debug, PartialEq)]
pub struct PsoResult {
    /// The best point found.
    pub best: Vec<f64>,
    /// Its value.
    pub best_value: f64,
    /// The best value among the starting positions.
    pub start_best_value: f64,
}

/// Maximises `f` over the box `[low, high]`. `f` gets `n` points as rows of one slice and returns
/// their `n` values; non-finite values count as worst.
pub fn maximise(
    config: &PsoConfig,
    low: &[f64],
    high: &[f64],
    rng: &mut Rng,
    mut f: impl FnMut(&[f64]) -> Result<Vec<f64>>,
) -> Result<PsoResult> {
    config.validate()?;
    let d = low.len();
    if d == 0
        || high.len() != d
        || low.iter().zip(high).any(|(l, h)| l.partial_cmp(h) != Some(std::cmp::Ordering::Less))
    {
        return Err(Error::config("pso box", "needs low < high in every dimension"));
    }
    let n = config.particles;
    let width: Vec<f64> = low.iter().zip(high).map(|(l, h)| h - l).collect();
    let mut x: Vec<f64> = (0..n * d).map(|k| low[k % d] + width[k % d] * rng.unit_f64()).collect();
    let mut v: Vec<f64> = (0..n * d)
        .map(|k| width[k % d] * config.max_velocity * (2.0 * rng.unit_f64() - 1.0))
        .collect();
    let score = |vals: Vec<f64>| -> Result<Vec<f64>> {
        if vals.len() != n {
            return Err(Error::ShapeMismatch {
                what: "swarm values",
                expected: n.to_string(),
                got: vals.len().to_string(),
            });
        }
        Ok(vals.into_iter().map(|y| if y.is_finite() { y } else { f64::NEG_INFINITY }).collect())
    };
    let mut own_best = x.clone();
    let mut own_value = score(f(&x)?)?;
    let first = argmax(&own_value);
    let start_best_value = own_value[first];
    let mut best = own_best[first * d..(first + 1) * d].to_vec();
    let mut best_value = start_best_value;
    for _ in 0..config.iterations {
        for p in 0..n {
            for k in 0..d {
                let i = p * d + k;
                let (r1, r2) = (rng.unit_f64(), rng.unit_f64());
                let vmax = width[k] * config.max_velocity;
                let vi = config.inertia * v[i]
                    + config.cognitive * r1 * (own_best[i] - x[i])
                    + config.social * r2 * (best[k] - x[i]);
                v[i] = vi.clamp(-vmax, vmax);
                x[i] += v[i];
                if x[i] < low[k] || x[i] > high[k] {
                    x[i] = x[i].clamp(low[k], high[k]);
                    v[i] = 0.0;
                }
            }
        }
        let values = score(f(&x)?)?;
        for (p, &y) in values.iter().enumerate() {
            if y > own_value[p] {
                own_value[p] = y;
                own_best[p * d..(p + 1) * d].copy_from_slice(&x[p * d..(p + 1) * d]);
                if y > best_value {
                    best_value = y;
                    best.copy_from_slice(&x[p * d..(p + 1) * d]);
                }
            }
        }
    }
    Ok(PsoResult { best, best_value, start_best_value })
}

fn argmax(xs: &[f64]) -> usize {
    (0..xs.len()).fold(0, |b, i| if xs[i] > xs[b] { i } else { b })
}
