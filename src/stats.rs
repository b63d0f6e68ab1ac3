//! Statistics over repeated runs: robust aggregates (mean, median, interquartile mean),
//! percentile intervals from a seeded stratified bootstrap, permutation tests, and Pearson's ρ.
//!
//! Every random choice comes from the caller's [`Rng`], so the same data and seed give the same
//! interval and p on every target. The conventions follow Agarwal et al. 2021 ("Deep RL at the
//! edge of the statistical precipice") and its `rliable` package: the interquartile mean is
//! SciPy's `trim_mean(x, 0.25)`, intervals are the bootstrap's percentile interval with NumPy's
//! linear interpolation between order statistics.

use crate::rng::Rng;

/// The arithmetic mean (NaN for no values).
pub fn mean(xs: &[f64]) -> f64 {
    xs.iter().sum::<f64>() / xs.len() as f64
}

/// The sample standard deviation, with n − 1 (0 for fewer than two values).
pub fn sample_sd(xs: &[f64]) -> f64 {
    if xs.len() < 2 {
        return 0.0;
    }
    let m = mean(xs);
    (xs.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / (xs.len() - 1) as f64).sqrt()
}

fn sorted(xs: &[f64]) -> Vec<f64> {
    let mut v = xs.to_vec();
    v.sort_by(f64::total_cmp);
    v
}

/// The `q`-quantile (`q` in [0, 1]) of `xs` with linear interpolation between order statistics
/// (NumPy's default); NaN for no values.
pub fn quantile(xs: &[f64], q: f64) -> f64 {
    quantile_of_sorted(&sorted(xs), q)
}

fn quantile_of_sorted(v: &[f64], q: f64) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    let position = q.clamp(0.0, 1.0) * (v.len() - 1) as f64;
    let below = position.floor() as usize;
    let above = (below + 1).min(v.len() - 1);
    v[below] + (v[above] - v[below]) * (position - below as f64)
}

/// The median (NaN for no values).
pub fn median(xs: &[f64]) -> f64 {
    quantile(xs, 0.5)
}

/// The interquartile mean: the mean of what is left after cutting ⌊n/4⌋ values from each end of
/// the sorted values (SciPy's `trim_mean(x, 0.25)`, rliable's IQM); NaN for no values.
pub fn interquartile_mean(xs: &[f64]) -> f64 {
    let v = sorted(xs);
    let cut = v.len() / 4;
    mean(&v[cut..v.len() - cut])
}

/// A two-sided interval estimate.
#[cfg_attr(feature = "ts", derive(specta::Type))]
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Interval {
    /// The lower bound.
    pub low: f64,
    /// The upper bound.
    pub high: f64,
}

/// The `confidence` percentile interval of `statistic` under a stratified bootstrap: each of
/// `strata` is resampled with replacement to its own size, `resamples` times, and `statistic`
/// reads the resampled strata (in the order given). Stratifying keeps each group's size, as
/// rliable's bootstrap keeps each task's runs.
pub fn stratified_bootstrap(
    strata: &[&[f64]],
    statistic: impl Fn(&[Vec<f64>]) -> f64,
    resamples: usize,
    confidence: f64,
    rng: &mut Rng,
) -> Interval {
    let mut drawn: Vec<Vec<f64>> = strata.iter().map(|s| Vec::with_capacity(s.len())).collect();
    let mut values = Vec::with_capacity(resamples);
    for _ in 0..resamples {
        for (out, stratum) in drawn.iter_mut().zip(strata) {
            out.clear();
            out.extend((0..stratum.len()).map(|_| stratum[rng.below(stratum.len())]));
        }
        values.push(statistic(&drawn));
    }
    values.sort_by(f64::total_cmp);
    let tail = (1.0 - confidence) / 2.0;
    Interval {
        low: quantile_of_sorted(&values, tail),
        high: quantile_of_sorted(&values, 1.0 - tail),
    }
}

/// The pooled difference of means, `mean(all a) − mean(all b)`, over strata of `(a, b)` pairs.
pub fn pooled_difference(pairs: &[(&[f64], &[f64])]) -> f64 {
    let a: Vec<f64> = pairs.iter().flat_map(|(a, _)| a.iter().copied()).collect();
    let b: Vec<f64> = pairs.iter().flat_map(|(_, b)| b.iter().copied()).collect();
    mean(&a) - mean(&b)
}

/// A two-sided permutation test of [`pooled_difference`]: the labels a/b are shuffled within each
/// stratum (so a stratum's own level cannot make the difference), `permutations` times; the p
/// value is `(1 + #{|permuted| ≥ |observed|}) / (1 + permutations)`, never 0.
pub fn permutation_p(pairs: &[(&[f64], &[f64])], permutations: usize, rng: &mut Rng) -> f64 {
    let observed = pooled_difference(pairs).abs();
    let mut pooled: Vec<Vec<f64>> =
        pairs.iter().map(|(a, b)| a.iter().chain(b.iter()).copied().collect()).collect();
    let mut at_least = 0usize;
    for _ in 0..permutations {
        for p in pooled.iter_mut() {
            rng.shuffle(p);
        }
        let split: Vec<(&[f64], &[f64])> =
            pooled.iter().zip(pairs).map(|(p, (a, _))| p.split_at(a.len())).collect();
        // A relative tolerance, so that a permutation equal to the observed split up to the
        // order of summation counts as "at least as large".
        if pooled_difference(&split).abs() >= observed * (1.0 - 1e-12) {
            at_least += 1;
        }
    }
    (1 + at_least) as f64 / (1 + permutations) as f64
}

/// Pearson's correlation of two equally long lists (NaN when either is constant).
pub fn pearson(xs: &[f64], ys: &[f64]) -> f64 {
    let n = xs.len().min(ys.len()) as f64;
    let (mx, my) = (xs.iter().sum::<f64>() / n, ys.iter().sum::<f64>() / n);
    let (mut sxy, mut sxx, mut syy) = (0.0, 0.0, 0.0);
    for (x, y) in xs.iter().zip(ys) {
        sxy += (x - mx) * (y - my);
        sxx += (x - mx) * (x - mx);
        syy += (y - my) * (y - my);
    }
    sxy / (sxx * syy).sqrt()
}

/// A two-sided permutation test of Pearson's ρ against no correlation: `ys` is shuffled against
/// `xs`, `permutations` times; p as in [`permutation_p`].
pub fn correlation_p(xs: &[f64], ys: &[f64], permutations: usize, rng: &mut Rng) -> f64 {
    let observed = pearson(xs, ys).abs();
    let mut shuffled = ys.to_vec();
    let mut at_least = 0usize;
    for _ in 0..permutations {
        rng.shuffle(&mut shuffled);
        if pearson(xs, &shuffled).abs() >= observed * (1.0 - 1e-12) {
            at_least += 1;
        }
    }
    (1 + at_least) as f64 / (1 + permutations) as f64
}
