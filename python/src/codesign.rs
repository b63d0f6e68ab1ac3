//! Co-design from Python: the coordinator (`CodesignRun`) stays in the driver, and `run_job`
//! is the pure function a Ray task calls (job spec JSON → job result JSON), as the page's job
//! workers do.

use pyo3::prelude::*;
use snakelab::codesign::CodesignConfig;
use snakelab::codesign::job::{DesignJob, JobResult, JobSpec};
use snakelab::error::config_from_json;

use crate::py_err;

fn to_json<T: serde::Serialize>(value: &T) -> String {
    serde_json::to_string(value).unwrap_or_default()
}

/// Trains one design: the spec's JSON in, the result's JSON out, with the GIL released.
#[pyfunction]
pub fn run_job(py: Python<'_>, spec: &str) -> PyResult<String> {
    let spec: JobSpec = config_from_json(spec).map_err(py_err)?;
    py.detach(|| DesignJob::new(&spec).and_then(DesignJob::run).map(|r| to_json(&r)))
        .map_err(py_err)
}

/// A co-design run's coordinator: proposes each round's jobs and applies their results in
/// job order, so the run does not depend on where or in which order the jobs ran.
#[pyclass(module = "snakelab._core")]
pub struct CodesignRun {
    run: snakelab::CodesignRun,
}

#[pymethods]
impl CodesignRun {
    /// A run of the configuration a JSON object describes (missing fields default).
    #[new]
    fn new(config: &str) -> PyResult<Self> {
        let config = CodesignConfig::from_json(config).map_err(py_err)?;
        Ok(CodesignRun { run: snakelab::CodesignRun::new(config).map_err(py_err)? })
    }

    /// The configuration a preset names (`paper`), as JSON.
    #[staticmethod]
    fn preset(name: &str) -> PyResult<String> {
        Ok(to_json(&CodesignConfig::preset(name, &[]).map_err(py_err)?))
    }

    /// The run's effective configuration as JSON.
    fn config(&self) -> String {
        to_json(self.run.config())
    }

    /// The fingerprint every job spec and result of this run carries.
    fn fingerprint(&self) -> &str {
        self.run.fingerprint()
    }

    /// Designs the schedule trains in all.
    fn total_designs(&self) -> usize {
        self.run.config().total_designs()
    }

    /// True once every design is done.
    fn finished(&self) -> bool {
        self.run.finished()
    }

    /// The current round's jobs without a result, as JSON specs (after the population's owed
    /// training, done with the GIL released); empty when the run is done.
    fn next_jobs(&mut self, py: Python<'_>) -> PyResult<Vec<String>> {
        let run = &mut self.run;
        let jobs = py.detach(|| run.next_jobs()).map_err(py_err)?;
        Ok(jobs.iter().map(to_json).collect())
    }

    /// Hands in one job's result (its JSON); refuses one from another run or a duplicate.
    fn submit(&mut self, py: Python<'_>, result: &str) -> PyResult<()> {
        let result: JobResult = config_from_json(result).map_err(py_err)?;
        let run = &mut self.run;
        py.detach(|| run.submit(result)).map_err(py_err)
    }

    /// The population's owed training after the last round (GIL released).
    fn finish(&mut self, py: Python<'_>) -> PyResult<()> {
        let run = &mut self.run;
        py.detach(|| run.train(usize::MAX)).map(|_| ()).map_err(py_err)
    }

    /// Runs every remaining round natively on `threads` threads (the reference the Ray path
    /// must equal).
    fn run_to_end(&mut self, py: Python<'_>, threads: usize) -> PyResult<()> {
        let run = &mut self.run;
        py.detach(|| run.run_to_end(threads)).map_err(py_err)
    }

    /// The finished designs as a JSON list of records.
    fn designs(&self) -> String {
        to_json(&self.run.designs())
    }

    /// The population's networks as JSON (what the determinism golden fingerprints).
    fn population_nets(&self) -> String {
        to_json(&self.run.population().nets())
    }

    /// The surrogate's predicted return for a design.
    fn surrogate(&mut self, design: Vec<f64>) -> PyResult<f64> {
        self.run.surrogate(&design).map_err(py_err)
    }

    /// The whole run in the page's save format (what `CodesignRun::resume` reads).
    fn save_state(&self) -> String {
        self.run.save_state()
    }

    /// The run's report (summary and every design) as the page exports it.
    fn report(&self) -> String {
        self.run.export_json()
    }
}
