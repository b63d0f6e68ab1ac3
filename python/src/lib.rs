//! `snakelab._core`: the Python facade of the snakelab crate. It only converts types and
//! errors: environments come from `snakelab::env::registry` (the JS `Env`'s, by Gymnasium id), co-design runs and jobs from
//! `snakelab::codesign`, learners from the labs, experiments from `snakelab::lab::experiment`. Long loops run with the GIL released.

mod codesign;
mod envs;
mod experiment;
mod learners;

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

/// A crate error as the `snakelab` exception of its family (`snakelab.errors`: `ConfigError`,
/// `MazeError`, ..., each a `ValueError`), with the crate's message, `kind` and `field`.
pub(crate) fn py_err(e: snakelab::Error) -> PyErr {
    exception(&e.to_string(), e.kind(), e.field())
}

/// A refused argument of a facade call: `snakelab.ArgumentError`, `kind` `"argument"`, `field`
/// the argument's name.
pub(crate) fn arg_err(name: &str, message: String) -> PyErr {
    exception(&message, "argument", Some(name))
}

/// The exception `snakelab.errors.from_kind` builds. Only a broken install (no
/// `snakelab.errors`) falls back to a plain `ValueError`, the message kept.
fn exception(message: &str, kind: &str, field: Option<&str>) -> PyErr {
    Python::attach(|py| {
        let made = py
            .import("snakelab.errors")
            .and_then(|errors| errors.getattr("from_kind"))
            .and_then(|from_kind| from_kind.call1((message, kind, field)));
        match made {
            Ok(error) => PyErr::from_value(error),
            Err(_) => PyValueError::new_err(message.to_string()),
        }
    })
}

#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<envs::RustEnv>()?;
    m.add_class::<envs::RustVecEnv>()?;
    m.add_class::<codesign::CodesignRun>()?;
    m.add_class::<learners::Learner>()?;
    m.add_class::<experiment::Experiment>()?;
    m.add_class::<experiment::ExperimentPlan>()?;
    m.add_function(wrap_pyfunction!(codesign::run_job, m)?)?;
    m.add_function(wrap_pyfunction!(envs::env_ids, m)?)?;
    Ok(())
}
