//! The statistics of an experiment, as pure functions of recorded numbers: the aggregates over
//! runs at one point (mean, median, interquartile mean, each robust choice with its 95 %
//! bootstrap interval), a run's initial and final value, the record where it first reaches a
//! threshold, and two groups of runs compared. Every random draw comes from a stream named by
//! the caller ([`stream`]), so the same numbers give the same intervals and p on every target.

use serde::{Deserialize, Serialize};

use crate::rng::Rng;
use crate::stats::{self, Interval};

/// The level of every interval: 95 %.
pub const CONFIDENCE: f64 = 0.95;

/// The seed of the random stream named `parts` under `seed`: each part is folded in through the
/// generator's own seeding (SplitMix64), so streams with any differing part are unrelated, and a
/// point's interval does not depend on how many other points were computed before it.
pub fn stream(seed: u64, parts: &[u64]) -> u64 {
    parts.iter().fold(Rng::seed(seed).next_seed(), |h, &p| Rng::seed(h ^ p).next_seed())
}

/// The aggregates of one value per run.
#[cfg_attr(feature = "ts", derive(specta::Type))]
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Aggregate {
    /// Runs aggregated.
    pub runs: usize,
    /// The mean.
    pub mean: f64,
    /// The median.
    pub median: f64,
    /// The interquartile mean ([`stats::interquartile_mean`]: rliable's IQM).
    pub iqm: f64,
    /// The mean's 95 % bootstrap percentile interval (the runs resampled with replacement).
    pub mean_interval: Interval,
    /// The IQM's 95 % bootstrap percentile interval (as rliable's `get_interval_estimates`
    /// with one task).
    pub iqm_interval: Interval,
}

/// The aggregates of `values` (one per run), their intervals from `resamples` bootstrap
/// resamples drawn from stream `seed` (the mean's and the IQM's from two streams derived from
/// it). A single run gives intervals of zero width; no runs give NaN throughout.
pub fn aggregate(values: &[f64], resamples: usize, seed: u64) -> Aggregate {
    let interval = |statistic: fn(&[f64]) -> f64, which: u64| {
        let mut rng = Rng::seed(stream(seed, &[which]));
        stats::stratified_bootstrap(
            &[values],
            |s| statistic(&s[0]),
            resamples,
            CONFIDENCE,
            &mut rng,
        )
    };
    Aggregate {
        runs: values.len(),
        mean: stats::mean(values),
        median: stats::median(values),
        iqm: stats::interquartile_mean(values),
        mean_interval: interval(stats::mean, 0),
        iqm_interval: interval(stats::interquartile_mean, 1),
    }
}

/// The mean of the first `k` values (all, when there are fewer); `None` for no values.
pub fn initial_value(values: &[f64], k: usize) -> Option<f64> {
    (!values.is_empty()).then(|| stats::mean(&values[..k.min(values.len())]))
}

/// The mean of the last `k` values (all, when there are fewer); `None` for no values.
pub fn final_value(values: &[f64], k: usize) -> Option<f64> {
    (!values.is_empty()).then(|| stats::mean(&values[values.len() - k.min(values.len())..]))
}

/// Which side of a threshold counts as reaching it.
#[cfg_attr(feature = "ts", derive(specta::Type))]
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Goal {
    /// The metric is at most the threshold (steps to the goal, a loss).
    AtMost,
    /// The metric is at least the threshold (a return, a length).
    AtLeast,
}

/// A level the metric should reach.
#[cfg_attr(feature = "ts", derive(specta::Type))]
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Threshold {
    /// The level; finite.
    pub value: f64,
    /// Which side of it counts.
    pub goal: Goal,
}

impl Threshold {
    /// Whether `x` reaches the threshold.
    pub fn reached_by(&self, x: f64) -> bool {
        match self.goal {
            Goal::AtMost => x <= self.value,
            Goal::AtLeast => x >= self.value,
        }
    }
}

/// Where a run first reached a threshold.
#[cfg_attr(feature = "ts", derive(specta::Type))]
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Reached {
    /// The number of the first record (episode or trial, from 1) whose metric reached it.
    pub record: usize,
    /// Learner steps trained up to that record's end: the lab's steps field summed over the
    /// records up to it (`None` when older records were dropped, so the sum is unknown).
    pub steps: Option<u64>,
    /// `steps` in simulated seconds (`None` without simulated time).
    pub seconds: Option<f64>,
}

/// The first record of `metric` (records numbered from `first`) that reaches `threshold`, with
/// the learner steps up to its end from `steps` (the steps field, record by record) and their
/// simulated seconds at `seconds_per_step`; `None` if no record reaches it.
pub fn reached(
    metric: &[f64],
    steps: &[f64],
    first: usize,
    threshold: &Threshold,
    seconds_per_step: Option<f64>,
) -> Option<Reached> {
    let at = metric.iter().position(|&x| threshold.reached_by(x))?;
    let steps = (first == 1).then(|| steps[..=at].iter().map(|&s| s as u64).sum::<u64>());
    Some(Reached {
        record: first + at,
        steps,
        seconds: steps.zip(seconds_per_step).map(|(n, dt)| n as f64 * dt),
    })
}

/// Two groups of runs' values compared.
#[cfg_attr(feature = "ts", derive(specta::Type))]
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Comparison {
    /// Runs in group A.
    pub runs_a: usize,
    /// Runs in group B.
    pub runs_b: usize,
    /// `mean(A) − mean(B)`.
    pub difference: f64,
    /// The difference's 95 % bootstrap percentile interval: A and B each resampled with
    /// replacement to their own size (stratified by group), as independent samples.
    pub interval: Interval,
    /// A two-sided permutation test's p that the groups share one distribution: the labels
    /// shuffled over A ∪ B ([`stats::permutation_p`]); never 0.
    pub p: f64,
}

/// Group `a` against group `b` (see [`Comparison`]), from `resamples` bootstrap resamples and
/// `permutations` permutations drawn from stream `seed`.
pub fn compare(
    a: &[f64],
    b: &[f64],
    resamples: usize,
    permutations: usize,
    seed: u64,
) -> Comparison {
    let mut rng = Rng::seed(stream(seed, &[0]));
    let interval = stats::stratified_bootstrap(
        &[a, b],
        |s| stats::mean(&s[0]) - stats::mean(&s[1]),
        resamples,
        CONFIDENCE,
        &mut rng,
    );
    let mut rng = Rng::seed(stream(seed, &[1]));
    Comparison {
        runs_a: a.len(),
        runs_b: b.len(),
        difference: stats::pooled_difference(&[(a, b)]),
        interval,
        p: stats::permutation_p(&[(a, b)], permutations, &mut rng),
    }
}
