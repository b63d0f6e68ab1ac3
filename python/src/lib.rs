//! `snakelab._core`: the Python facade of the snakelab crate. It only converts types and
//! errors: environments come from `snakelab::lab::envs` (the JS `Env`'s, by Gymnasium id), co-design runs and jobs from
//! `snakelab::codesign`, learners from the labs. Long loops run with the GIL released.

mod codesign;
mod envs;
mod learners;

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

/// A crate error as Python's `ValueError`, with the crate's message (which names the field).
pub(crate) fn py_err(e: snakelab::Error) -> PyErr {
    PyValueError::new_err(e.to_string())
}

#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<envs::RustEnv>()?;
    m.add_class::<envs::RustVecEnv>()?;
    m.add_class::<codesign::CodesignRun>()?;
    m.add_class::<learners::Learner>()?;
    m.add_function(wrap_pyfunction!(codesign::run_job, m)?)?;
    m.add_function(wrap_pyfunction!(envs::env_ids, m)?)?;
    Ok(())
}
