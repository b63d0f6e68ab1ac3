//! What an experiment reports: its summary (curves, per-run values, comparisons) and every
//! record of every run as CSV.

use std::fmt::Write;

use serde::Serialize;
use serde_json::Value;

use super::aggregate::{
    Aggregate, Comparison, Reached, Threshold, aggregate, compare, final_value, initial_value,
    reached, stream,
};
use super::{Experiment, ExperimentConfig, Setting};
use crate::lab::{LabInfo, Records};

/// The stream tags of the summary's draws: each interval and p has its own stream, named by
/// what it is about (see [`stream`]).
const CURVE: u64 = 1;
const INITIALS: u64 = 2;
const FINALS: u64 = 3;
const LEARNED: u64 = 4;
const COMPARISON: u64 = 5;

/// The aggregates over runs at a series of record numbers.
#[cfg_attr(feature = "ts", derive(specta::Type))]
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Curve {
    /// Record numbers (episodes or trials, from 1) that every run of the setting has reached,
    /// every `curve_every`-th from the first and the last.
    pub x: Vec<usize>,
    /// The metric's aggregates over the runs at each `x`.
    pub points: Vec<Aggregate>,
}

/// One run, summarised.
#[cfg_attr(feature = "ts", derive(specta::Type))]
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RunSummary {
    /// Its seed.
    pub seed: u64,
    /// Records it has finished.
    pub records: usize,
    /// The metric's mean over its first `final_records` records (`None` before the first).
    pub initial: Option<f64>,
    /// The metric's mean over its last `final_records` records (`None` before the first).
    pub final_value: Option<f64>,
    /// Where it first reached the threshold (`None` if never, or without a threshold).
    pub reached: Option<Reached>,
}

/// One setting (the only one without a sweep), summarised over its runs.
#[cfg_attr(feature = "ts", derive(specta::Type))]
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SettingSummary {
    /// The sweep's value for it (`None` without a sweep).
    pub value: Option<Value>,
    /// The lab config its runs were built from (without their seeds).
    pub config: Value,
    /// Its runs, in seed order.
    pub runs: Vec<RunSummary>,
    /// The metric over the runs, record by record.
    pub curve: Curve,
    /// The runs' initial values aggregated (over the runs that have one).
    pub initials: Aggregate,
    /// The runs' final values aggregated (over the runs that have one).
    pub finals: Aggregate,
    /// Final against initial values (A = finals, B = initials): what training changed.
    pub learned: Comparison,
}

/// Two settings of a sweep compared by their runs' final values.
#[cfg_attr(feature = "ts", derive(specta::Type))]
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SweepComparison {
    /// Setting A's index.
    pub a: usize,
    /// Setting B's index.
    pub b: usize,
    /// Setting A's sweep value.
    pub a_value: Value,
    /// Setting B's sweep value.
    pub b_value: Value,
    /// A's finals against B's.
    pub finals: Comparison,
}

/// An experiment's statistics (see [`Experiment::summary`]).
#[cfg_attr(feature = "ts", derive(specta::Type))]
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ExperimentSummary {
    /// The lab.
    pub lab: &'static str,
    /// Its task.
    pub task: &'static str,
    /// The record field summarised.
    pub metric: String,
    /// What the curves' x counts: the record number, `episode` or `trial`.
    pub x: &'static str,
    /// Learner steps every run has taken.
    pub steps: u64,
    /// Records a run's initial and final values average.
    pub final_records: usize,
    /// The threshold the runs' `reached` is about.
    pub threshold: Option<Threshold>,
    /// The swept setting's path (`None` without a sweep).
    pub sweep: Option<String>,
    /// The settings, in the sweep's order.
    pub settings: Vec<SettingSummary>,
    /// Every pair of settings (A before B in the sweep's order), by final values; empty
    /// without a sweep.
    pub comparisons: Vec<SweepComparison>,
}

/// One run's recorded history, as [`summarise`] reads it.
#[derive(Clone, Debug, PartialEq)]
pub struct RunHistory {
    /// Its setting's index.
    pub setting: usize,
    /// Its seed.
    pub seed: u64,
    /// Learner steps it has taken.
    pub steps: u64,
    /// Its records (kept so far).
    pub records: Records,
}

/// The statistics of recorded histories (what [`Experiment::summary`] reports, as a pure
/// function of the records): per setting, the curve of the metric's mean, median and IQM with
/// their 95 % intervals at each record number every run of the setting has reached, each run's
/// initial and final value and threshold crossing, the initials and finals aggregated, and what
/// training changed; for a sweep, every two settings' finals compared. `info` gives the record
/// layout and clock; the summary's `steps` are the fewest any run has taken; every draw comes
/// from `config.seed`. The runs are trusted to be the settings' (see
/// [`ExperimentPlan::summarise`](super::ExperimentPlan::summarise) for runs that are checked).
pub fn summarise(
    config: &ExperimentConfig,
    info: &LabInfo,
    settings: &[Setting],
    runs: &[RunHistory],
) -> ExperimentSummary {
    let c = config;
    let steps = runs.iter().map(|r| r.steps).min().unwrap_or(0);
    let (seed, resamples, permutations) = (c.seed, c.resamples, c.permutations);
    let mut out = Vec::with_capacity(settings.len());
    for (index, setting) in settings.iter().enumerate() {
        let id = index as u64;
        let columns: Vec<Column> = runs
            .iter()
            .filter(|r| r.setting == index)
            .map(|r| Column {
                seed: r.seed,
                first: r.records.first,
                metric: r.records.column(&c.metric).unwrap_or_default(),
                steps: r.records.column(info.steps_field).unwrap_or_default(),
            })
            .collect();
        let runs: Vec<RunSummary> = columns
            .iter()
            .map(|r| RunSummary {
                seed: r.seed,
                records: r.first.saturating_sub(1) + r.metric.len(),
                initial: initial_value(&r.metric, c.final_records),
                final_value: final_value(&r.metric, c.final_records),
                reached: c.threshold.as_ref().and_then(|t| {
                    reached(&r.metric, &r.steps, r.first, t, info.clock.seconds_per_step)
                }),
            })
            .collect();
        let initials: Vec<f64> = runs.iter().filter_map(|r| r.initial).collect();
        let finals: Vec<f64> = runs.iter().filter_map(|r| r.final_value).collect();
        let curve = curve(&columns, c.curve_every, |x, values| {
            aggregate(values, resamples, stream(seed, &[CURVE, id, x as u64]))
        });
        out.push(SettingSummary {
            value: setting.value.clone(),
            config: setting.config.clone(),
            curve,
            initials: aggregate(&initials, resamples, stream(seed, &[INITIALS, id])),
            finals: aggregate(&finals, resamples, stream(seed, &[FINALS, id])),
            learned: compare(
                &finals,
                &initials,
                resamples,
                permutations,
                stream(seed, &[LEARNED, id]),
            ),
            runs,
        });
    }
    let finals: Vec<Vec<f64>> =
        out.iter().map(|s| s.runs.iter().filter_map(|r| r.final_value).collect()).collect();
    let mut comparisons = Vec::new();
    for a in 0..out.len() {
        for b in a + 1..out.len() {
            let (Some(a_value), Some(b_value)) = (&out[a].value, &out[b].value) else {
                continue;
            };
            let tag = stream(seed, &[COMPARISON, a as u64, b as u64]);
            comparisons.push(SweepComparison {
                a,
                b,
                a_value: a_value.clone(),
                b_value: b_value.clone(),
                finals: compare(&finals[a], &finals[b], resamples, permutations, tag),
            });
        }
    }
    ExperimentSummary {
        lab: info.lab,
        task: info.task,
        metric: c.metric.clone(),
        x: info.record,
        steps,
        final_records: c.final_records,
        threshold: c.threshold,
        sweep: c.sweep.as_ref().map(|s| s.path.clone()),
        settings: out,
        comparisons,
    }
}

/// A run's metric and steps columns, and the number of its first record.
struct Column {
    seed: u64,
    first: usize,
    metric: Vec<f64>,
    steps: Vec<f64>,
}

impl Experiment {
    /// The statistics of the runs as they stand ([`summarise`] over their records): the same
    /// experiment gives the same summary.
    pub fn summary(&self) -> ExperimentSummary {
        let runs: Vec<RunHistory> = self
            .runs
            .iter()
            .map(|r| RunHistory {
                setting: r.setting,
                seed: r.seed,
                steps: self.steps,
                records: r.lab.records_since(0),
            })
            .collect();
        summarise(&self.config, &self.info, &self.settings, &runs)
    }

    /// Every kept record of every run, one row per run per record, runs in order: the setting's
    /// index and sweep value (as JSON; empty without a sweep), the seed, the record number, then
    /// the lab's record fields.
    pub fn history_csv(&self) -> String {
        let mut out = format!("setting,value,seed,{}", self.info.record);
        for field in self.info.fields {
            let _ = write!(out, ",{field}");
        }
        out.push('\n');
        for run in &self.runs {
            let value = self.settings[run.setting].value.as_ref().map(Value::to_string);
            let value = csv_field(value.as_deref().unwrap_or(""));
            let records = run.lab.records_since(0);
            for i in 0..records.len() {
                let _ = write!(out, "{},{value},{},{}", run.setting, run.seed, records.first + i);
                for v in records.row(i).unwrap_or_default() {
                    let _ = write!(out, ",{v}");
                }
                out.push('\n');
            }
        }
        out
    }
}

/// The aggregate `at(x, values)` of the runs' values at every `every`-th record number that all
/// runs have (from the first such, the last always included).
fn curve(runs: &[Column], every: usize, at: impl Fn(usize, &[f64]) -> Aggregate) -> Curve {
    let start = runs.iter().map(|r| r.first).max().unwrap_or(1);
    let end = runs.iter().map(|r| r.first + r.metric.len()).min().unwrap_or(start);
    let mut x: Vec<usize> = (start..end).step_by(every.max(1)).collect();
    if end > start && x.last() != Some(&(end - 1)) {
        x.push(end - 1);
    }
    let points = x
        .iter()
        .map(|&n| {
            let values: Vec<f64> = runs.iter().map(|r| r.metric[n - r.first]).collect();
            at(n, &values)
        })
        .collect();
    Curve { x, points }
}

/// A CSV field, quoted when it holds a comma, quote or line break (RFC 4180).
fn csv_field(text: &str) -> String {
    if text.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", text.replace('"', "\"\""))
    } else {
        text.to_string()
    }
}
