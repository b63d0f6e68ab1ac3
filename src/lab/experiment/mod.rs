//! An experiment: one task's config trained on several seeds (and, optionally, one setting swept
//! over a few values), each run a [`Lab`], with the statistics that tell learning from luck
//! (Agarwal et al. 2021, "Deep RL at the edge of the statistical precipice"): at every record
//! number the mean, median and interquartile mean over runs with 95 % stratified bootstrap
//! intervals, each run's initial and final value and where it first reaches a threshold, and a
//! sweep's settings compared by the bootstrap interval of their difference and a permutation
//! test's p ([`Experiment::summary`]); a run's learned policy evaluated at checkpoints goes
//! through the same statistics ([`checkpoint_records`]). Every interval and p is drawn from the
//! experiment's own `seed`, so the same experiment gives the same summary.
//!
//! Runs are independent and each is deterministic, so they may run on any number of threads
//! (natively, [`Experiment::set_threads`]; one in wasm) with the same results bit for bit.
//! Runs trained elsewhere (one per worker or Ray task) are summarised from their records by
//! [`ExperimentPlan::summarise`], the same function of the same numbers.
//!
//! ```
//! use snakelab::lab::experiment::{Experiment, ExperimentConfig};
//!
//! let config = ExperimentConfig {
//!     seeds: vec![1, 2, 3],
//!     metric: "steps".into(),
//!     ..ExperimentConfig::default()
//! };
//! let mut experiment = Experiment::new(config)?;
//! experiment.advance(2_000)?;
//! let summary = experiment.summary();
//! assert_eq!((summary.x, summary.settings[0].runs.len()), ("episode", 3));
//! assert!(experiment.history_csv().starts_with("setting,value,seed,episode,steps,"));
//! # Ok::<(), snakelab::Error>(())
//! ```

mod aggregate;
mod checkpoints;
mod plan;
mod summary;
mod sweep;

use serde::{Deserialize, Serialize};
use serde_json::Value;

pub use aggregate::{
    Aggregate, CONFIDENCE, Comparison, Goal, Reached, Threshold, aggregate, compare, final_value,
    initial_value, reached, stream,
};
pub use checkpoints::{CHECKPOINT_FIELDS, Checkpoint, checkpoint_info, checkpoint_records};
pub use plan::{ExperimentPlan, PlannedRun, RecordedRun};
pub use summary::{
    Curve, ExperimentSummary, RunHistory, RunSummary, SettingSummary, SweepComparison, summarise,
};
pub use sweep::{MAX_SWEEP_VALUES, Sweep};

use crate::error::{Error, Result};
use crate::lab::{Lab, LabInfo, LabKind, Records};

/// Runs an experiment may hold (seeds × sweep values), at most.
pub const MAX_RUNS: usize = 64;
/// Bootstrap resamples or permutations an experiment may ask for, at most.
pub const MAX_DRAWS: usize = 100_000;
/// Records a run's initial and final values may average, at most.
pub const MAX_FINAL_RECORDS: usize = 100_000;

/// The task, its seeds, the optional sweep and how to summarise.
#[cfg_attr(feature = "ts", derive(specta::Type))]
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ExperimentConfig {
    /// The lab. Default [`LabKind::Maze`].
    pub lab: LabKind,
    /// The lab's config as JSON (an object; missing fields take the lab's defaults), without
    /// `seed`: each run's seed is one of `seeds`. Default `{}`.
    pub config: Value,
    /// One run per seed (per sweep value): 1 or more, distinct, at most [`MAX_RUNS`] runs in
    /// all. Default none (refused: give the seeds).
    pub seeds: Vec<u64>,
    /// One setting tried at a few values. Default none.
    pub sweep: Option<Sweep>,
    /// The record field summarised (see [`LabInfo::fields`]). Default `total_reward`.
    pub metric: String,
    /// A run's initial (final) value is the mean of the metric over its first (last) this many
    /// records, 1 ..= [`MAX_FINAL_RECORDS`]. Default 10.
    pub final_records: usize,
    /// The level whose first crossing each run reports. Default none.
    pub threshold: Option<Threshold>,
    /// Bootstrap resamples per interval, 1 ..= [`MAX_DRAWS`]. Default 2000.
    pub resamples: usize,
    /// Permutations per test, 1 ..= [`MAX_DRAWS`]. Default 2000.
    pub permutations: usize,
    /// The curve aggregates every this many records (the last one always), ≥ 1. Default 1.
    pub curve_every: usize,
    /// Seeds the bootstrap and permutation draws. Default 0.
    pub seed: u64,
}

impl Default for ExperimentConfig {
    fn default() -> Self {
        ExperimentConfig {
            lab: LabKind::default(),
            config: Value::Object(Default::default()),
            seeds: Vec::new(),
            sweep: None,
            metric: "total_reward".into(),
            final_records: 10,
            threshold: None,
            resamples: 2000,
            permutations: 2000,
            curve_every: 1,
            seed: 0,
        }
    }
}

impl ExperimentConfig {
    /// Reads a config from JSON; missing fields take their defaults.
    pub fn from_json(json: &str) -> Result<Self> {
        crate::error::config_from_json(json)
    }

    /// Checks what does not need the lab: seeds, run count, sweep shape, draw counts.
    fn validate(&self) -> Result<()> {
        if self.seeds.is_empty() {
            return Err(Error::config("seeds", "an experiment needs at least one seed"));
        }
        for (i, seed) in self.seeds.iter().enumerate() {
            if self.seeds[..i].contains(seed) {
                return Err(Error::config(
                    "seeds",
                    format!("seed {seed} is given twice (the same run twice is not two runs)"),
                ));
            }
        }
        let settings = match &self.sweep {
            Some(sweep) => {
                sweep.validate()?;
                sweep.values.len()
            }
            None => 1,
        };
        let runs = self.seeds.len().saturating_mul(settings);
        if runs > MAX_RUNS {
            return Err(Error::config(
                "seeds",
                format!(
                    "{} seeds × {settings} settings are {runs} runs, over the {MAX_RUNS} an \
                     experiment may hold",
                    self.seeds.len()
                ),
            ));
        }
        match &self.config {
            Value::Object(fields) if fields.contains_key("seed") => {
                return Err(Error::config(
                    "config.seed",
                    "each run's seed comes from `seeds`: leave `seed` out of `config`",
                ));
            }
            Value::Object(_) => {}
            other => {
                return Err(Error::config(
                    "config",
                    format!("must be a JSON object of the lab's settings, got {other}"),
                ));
            }
        }
        let counts = [
            ("final_records", self.final_records, MAX_FINAL_RECORDS),
            ("resamples", self.resamples, MAX_DRAWS),
            ("permutations", self.permutations, MAX_DRAWS),
            ("curve_every", self.curve_every, usize::MAX),
        ];
        for (field, value, max) in counts {
            if !(1..=max).contains(&value) {
                return Err(Error::config(field, format!("must be in 1..={max}, got {value}")));
            }
        }
        if let Some(t) = &self.threshold
            && !t.value.is_finite()
        {
            return Err(Error::config("threshold.value", "must be a finite number"));
        }
        Ok(())
    }
}

/// One setting of an experiment.
#[derive(Clone, Debug, PartialEq)]
pub struct Setting {
    /// The sweep's value (`None` without a sweep).
    pub value: Option<Value>,
    /// The lab config its runs are built from (without their seeds).
    pub config: Value,
}

/// One run: its setting (an index into the settings), its seed and its lab.
struct Run {
    setting: usize,
    seed: u64,
    lab: Box<dyn Lab>,
}

/// Seeds × settings runs of one lab, trained in step and summarised together.
pub struct Experiment {
    config: ExperimentConfig,
    info: LabInfo,
    settings: Vec<Setting>,
    /// Setting by setting, seeds in the config's order within each.
    runs: Vec<Run>,
    steps: u64,
    threads: usize,
}

impl Experiment {
    /// Builds every run; refuses a bad config with the field it is about (`seeds`,
    /// `sweep.path`, `metric`, `config.…` for the lab's own settings, …).
    pub fn new(config: ExperimentConfig) -> Result<Experiment> {
        let (config, settings, info) = ExperimentPlan::new(config)?.into_parts();
        let mut runs = Vec::with_capacity(settings.len() * config.seeds.len());
        for (index, setting) in settings.iter().enumerate() {
            let json = setting.config.to_string();
            for &seed in &config.seeds {
                let lab = config.lab.build(&json, seed).map_err(|e| e.within("config"))?;
                runs.push(Run { setting: index, seed, lab });
            }
        }
        Ok(Experiment { config, info, settings, runs, steps: 0, threads: default_threads() })
    }

    /// Reads the config from JSON and builds the experiment.
    pub fn from_json(json: &str) -> Result<Experiment> {
        Experiment::new(ExperimentConfig::from_json(json)?)
    }

    /// The config it was built with.
    pub fn config(&self) -> &ExperimentConfig {
        &self.config
    }

    /// The first run's lab info (every run's clock and record layout are alike).
    pub fn info(&self) -> &LabInfo {
        &self.info
    }

    /// Its settings: one, or one per sweep value in the sweep's order.
    pub fn settings(&self) -> &[Setting] {
        &self.settings
    }

    /// Learner steps every run has taken.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// Runs: seeds × settings.
    pub fn run_count(&self) -> usize {
        self.runs.len()
    }

    /// Run `run`'s setting index and seed (runs go setting by setting, seeds in order).
    pub fn run_id(&self, run: usize) -> Option<(usize, u64)> {
        self.runs.get(run).map(|r| (r.setting, r.seed))
    }

    /// Run `run`'s lab.
    pub fn lab(&self, run: usize) -> Option<&dyn Lab> {
        self.runs.get(run).map(|r| r.lab.as_ref())
    }

    /// Run `run`'s records kept so far.
    pub fn records(&self, run: usize) -> Option<Records> {
        self.lab(run).map(|lab| lab.records_since(0))
    }

    /// Every run's records as [`ExperimentPlan::summarise`] reads them, runs in order.
    pub fn recorded(&self) -> Vec<RecordedRun> {
        let steps = self.steps;
        self.runs
            .iter()
            .map(|r| RecordedRun::new(r.setting, r.seed, steps, &r.lab.records_since(0)))
            .collect()
    }

    /// Threads [`Experiment::advance`] spreads the runs over natively (default: the machine's
    /// available parallelism; at least 1). The results do not depend on it. In wasm the runs
    /// always go one after the other.
    pub fn set_threads(&mut self, threads: usize) {
        self.threads = threads.max(1);
    }

    /// Trains every run `steps` more learner steps. On an error (the first, in run order) the
    /// runs that did not fail have taken their steps, and [`Experiment::steps`] is unchanged.
    pub fn advance(&mut self, steps: usize) -> Result<()> {
        let total = self.steps.checked_add(steps as u64).ok_or_else(|| {
            Error::config("steps", format!("{} + {steps} steps overflow", self.steps))
        })?;
        for result in each_run(&mut self.runs, self.threads, |run| run.lab.advance(steps)) {
            result?;
        }
        self.steps = total;
        Ok(())
    }
}

fn default_threads() -> usize {
    #[cfg(not(target_arch = "wasm32"))]
    return std::thread::available_parallelism().map_or(1, |n| n.get());
    #[cfg(target_arch = "wasm32")]
    1
}

/// `f` on every run, in run order, spread over up to `threads` threads natively (each thread
/// takes a contiguous block of runs); the results in run order. The seam for running runs
/// elsewhere: each call touches its own run only.
fn each_run<T: Send>(runs: &mut [Run], threads: usize, f: impl Fn(&mut Run) -> T + Sync) -> Vec<T> {
    #[cfg(not(target_arch = "wasm32"))]
    if threads > 1 && runs.len() > 1 {
        let block = runs.len().div_ceil(threads);
        return std::thread::scope(|scope| {
            let f = &f;
            let handles: Vec<_> = runs
                .chunks_mut(block)
                .map(|chunk| scope.spawn(move || chunk.iter_mut().map(f).collect::<Vec<T>>()))
                .collect();
            handles
                .into_iter()
                .flat_map(|h| h.join().unwrap_or_else(|panic| std::panic::resume_unwind(panic)))
                .collect()
        });
    }
    // No threads in wasm: the runs go one after the other.
    #[cfg(target_arch = "wasm32")]
    let _ = threads;
    runs.iter_mut().map(f).collect()
}
