//! Experiments from Python: `Experiment` trains its runs on native threads with the GIL
//! released; `ExperimentPlan` is what a Ray driver needs (each run's lab config, and the summary
//! of runs recorded by Ray tasks). Configs and summaries cross as JSON, records as lists of
//! numbers (a NaN in them stays a float; JSON would turn it into null).

use std::sync::{Mutex, PoisonError};

use pyo3::prelude::*;
use snakelab::lab::experiment::{self as core, ExperimentConfig, RecordedRun};

use crate::{arg_err, py_err};

/// One run's records as Python holds them: `(setting, seed, steps, fields, first, values)`.
type PyRun = (usize, u64, u64, Vec<String>, usize, Vec<f64>);

fn to_py(run: RecordedRun) -> PyRun {
    (run.setting, run.seed, run.steps, run.fields, run.first, run.values)
}

fn from_py((setting, seed, steps, fields, first, values): PyRun) -> RecordedRun {
    RecordedRun { setting, seed, steps, fields, first, values }
}

fn to_json<T: serde::Serialize>(value: &T) -> String {
    serde_json::to_string(value).unwrap_or_default()
}

/// Seeds × settings runs of one lab (the config is the Rust `ExperimentConfig` as JSON).
#[pyclass(module = "snakelab._core")]
pub struct Experiment {
    /// In a `Mutex` only to be `Sync`, as a Python class must be: its runs' labs are `Send`, not
    /// `Sync`. Every method takes `&mut self` (pyo3 borrows exclusively), so `get_mut` reaches
    /// it without locking, and an exclusive borrow may leave the GIL's thread.
    experiment: Mutex<core::Experiment>,
}

impl Experiment {
    fn get(&mut self) -> &mut core::Experiment {
        // A panic while held would poison it; there is none to carry on from here.
        self.experiment.get_mut().unwrap_or_else(PoisonError::into_inner)
    }
}

#[pymethods]
impl Experiment {
    /// Builds every run; refuses a bad config naming its field.
    #[new]
    fn new(config: &str) -> PyResult<Self> {
        let config = ExperimentConfig::from_json(config).map_err(py_err)?;
        Ok(Experiment { experiment: Mutex::new(core::Experiment::new(config).map_err(py_err)?) })
    }

    /// Threads `advance` spreads the runs over (1 or more; the numbers do not depend on it).
    fn set_threads(&mut self, threads: usize) -> PyResult<()> {
        if threads == 0 {
            return Err(arg_err("threads", "threads: must be 1 or more, got 0".into()));
        }
        self.get().set_threads(threads);
        Ok(())
    }

    /// Trains every run `steps` more learner steps, the GIL released.
    fn advance(&mut self, py: Python<'_>, steps: usize) -> PyResult<()> {
        let experiment = self.get();
        py.detach(|| experiment.advance(steps)).map_err(py_err)
    }

    /// Learner steps every run has taken.
    fn steps(&mut self) -> u64 {
        self.get().steps()
    }

    /// Runs: seeds × settings.
    fn run_count(&mut self) -> usize {
        self.get().run_count()
    }

    /// The summary as JSON (computed with the GIL released).
    fn summary(&mut self, py: Python<'_>) -> String {
        let experiment = self.get();
        py.detach(move || to_json(&experiment.summary()))
    }

    /// Every kept record of every run as CSV.
    fn history_csv(&mut self) -> String {
        self.get().history_csv()
    }

    /// Every run's records, runs in order.
    fn recorded(&mut self) -> Vec<PyRun> {
        self.get().recorded().into_iter().map(to_py).collect()
    }
}

/// An experiment's config checked, for runs trained elsewhere (Ray tasks).
#[pyclass(module = "snakelab._core")]
pub struct ExperimentPlan {
    plan: core::ExperimentPlan,
}

#[pymethods]
impl ExperimentPlan {
    /// Checks the config (JSON) as `Experiment` does.
    #[new]
    fn new(config: &str) -> PyResult<Self> {
        let config = ExperimentConfig::from_json(config).map_err(py_err)?;
        Ok(ExperimentPlan { plan: core::ExperimentPlan::new(config).map_err(py_err)? })
    }

    /// The checked config as JSON, defaults written out.
    fn config(&self) -> String {
        to_json(self.plan.config())
    }

    /// Each setting's lab config (JSON, without a seed), in the sweep's order.
    fn setting_configs(&self) -> Vec<String> {
        self.plan.settings().iter().map(|s| s.config.to_string()).collect()
    }

    /// The summary (JSON) of runs recorded elsewhere, one per seed per setting in any order:
    /// what `Experiment.summary` gives for the same records.
    fn summarise(&self, py: Python<'_>, runs: Vec<PyRun>) -> PyResult<String> {
        let runs: Vec<RecordedRun> = runs.into_iter().map(from_py).collect();
        let plan = &self.plan;
        py.detach(|| plan.summarise(&runs).map(|s| to_json(&s))).map_err(py_err)
    }
}
