//! Environments for Gymnasium: one (`RustEnv`) or many stepped together (`RustVecEnv`).
//! Observations go out as little-endian bytes (f32 for a box, i64 for a discrete index) that
//! the Python side views as numpy arrays without a copy per element.

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyByteArray;
use snakelab::Space;
use snakelab::lab::gym::{self, Action, AnyEnv, MakeOptions, Obs};

use crate::py_err;

/// The registered environment ids.
#[pyfunction]
pub fn env_ids() -> Vec<&'static str> {
    gym::IDS.to_vec()
}

/// A space as `(n, None, None)` for a discrete one or `(None, low, high)` for a box: not JSON,
/// which has no infinite bounds.
type PySpace = (Option<usize>, Option<Vec<f32>>, Option<Vec<f32>>);

fn space_py(space: &Space) -> PySpace {
    match space {
        Space::Discrete { n } => (Some(*n), None, None),
        Space::Box { low, high } => (None, Some(low.clone()), Some(high.clone())),
    }
}

fn build(id: &str, options: &str) -> PyResult<Box<dyn AnyEnv>> {
    gym::make(id, &MakeOptions::from_json(options).map_err(py_err)?).map_err(py_err)
}

/// Appends an observation's bytes: a box's f32s, or a discrete index as one i64.
fn push_obs(out: &mut Vec<u8>, obs: &Obs) {
    match obs {
        Obs::Index(i) => out.extend_from_slice(&(*i as i64).to_le_bytes()),
        Obs::Vector(v) => v.iter().for_each(|x| out.extend_from_slice(&x.to_le_bytes())),
    }
}

/// The `index`-th action of `count` from a flat buffer: i64s for a discrete space, `dim` f32s
/// each for a box. Refuses a buffer of the wrong length, naming `what`.
fn action_at(
    space: &Space,
    data: &[u8],
    index: usize,
    count: usize,
    what: &str,
) -> PyResult<Action> {
    let (width, dim) = match space {
        Space::Discrete { .. } => (8, 1),
        Space::Box { low, .. } => (4 * low.len(), low.len()),
    };
    let expected = width.saturating_mul(count);
    if data.len() != expected {
        return Err(PyValueError::new_err(format!(
            "{what}: expected {expected} bytes ({count} × {dim} {}), got {}",
            if dim == 1 && width == 8 { "int64" } else { "float32" },
            data.len()
        )));
    }
    let chunk = &data[index * width..(index + 1) * width];
    Ok(match space {
        Space::Discrete { .. } => {
            let raw = i64::from_le_bytes(chunk.try_into().unwrap_or_default());
            let index = usize::try_from(raw)
                .map_err(|_| PyValueError::new_err(format!("{what}: negative action {raw}")))?;
            Action::Index(index)
        }
        Space::Box { .. } => Action::Vector(
            chunk.chunks_exact(4).map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]])).collect(),
        ),
    })
}

/// One environment, as `snakelab.envs.SnakelabEnv` drives it.
#[pyclass(module = "snakelab._core")]
pub struct RustEnv {
    env: Box<dyn AnyEnv>,
    action_space: Space,
}

#[pymethods]
impl RustEnv {
    /// The environment `id` names; `options` is a JSON object (`seed`, `max_steps`, `config`,
    /// `design`).
    #[new]
    #[pyo3(signature = (id, options = "{}"))]
    fn new(id: &str, options: &str) -> PyResult<Self> {
        let env = build(id, options)?;
        let action_space = env.action_space();
        Ok(RustEnv { env, action_space })
    }

    /// The observation space (see `PySpace`).
    fn observation_space(&self) -> PySpace {
        space_py(&self.env.observation_space())
    }

    /// The action space (see `PySpace`).
    fn action_space(&self) -> PySpace {
        space_py(&self.action_space)
    }

    /// Starts an episode; returns the observation's bytes.
    #[pyo3(signature = (seed = None))]
    fn reset<'py>(&mut self, py: Python<'py>, seed: Option<u64>) -> Bound<'py, PyByteArray> {
        let mut out = Vec::new();
        push_obs(&mut out, &self.env.reset(seed));
        PyByteArray::new(py, &out)
    }

    /// One step with the action's bytes (one i64, or the box's f32s): (obs bytes, reward,
    /// terminated, truncated).
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        action: &[u8],
    ) -> PyResult<(Bound<'py, PyByteArray>, f64, bool, bool)> {
        let action = action_at(&self.action_space, action, 0, 1, "action")?;
        let step = self.env.step(&action).map_err(py_err)?;
        let mut out = Vec::new();
        push_obs(&mut out, &step.obs);
        Ok((PyByteArray::new(py, &out), step.reward, step.terminated, step.truncated))
    }
}

/// Many copies of one environment stepped together in Rust with the GIL released, resetting
/// an ended copy on its next step (Gymnasium's `NEXT_STEP` autoreset).
#[pyclass(module = "snakelab._core")]
pub struct RustVecEnv {
    envs: Vec<Box<dyn AnyEnv>>,
    ended: Vec<bool>,
    action_space: Space,
}

#[pymethods]
impl RustVecEnv {
    /// `num_envs` copies; copy `i` is built with `seed + i`.
    #[new]
    #[pyo3(signature = (id, num_envs, options = "{}"))]
    fn new(id: &str, num_envs: usize, options: &str) -> PyResult<Self> {
        if num_envs == 0 || num_envs > 65_536 {
            return Err(PyValueError::new_err(format!(
                "num_envs: must be in 1..=65536, got {num_envs}"
            )));
        }
        let base = MakeOptions::from_json(options).map_err(py_err)?;
        let envs = (0..num_envs as u64)
            .map(|i| {
                let options = MakeOptions { seed: base.seed.wrapping_add(i), ..base.clone() };
                gym::make(id, &options).map_err(py_err)
            })
            .collect::<PyResult<Vec<_>>>()?;
        let action_space = envs[0].action_space();
        Ok(RustVecEnv { ended: vec![false; num_envs], envs, action_space })
    }

    /// One copy's observation space (see `PySpace`).
    fn observation_space(&self) -> PySpace {
        space_py(&self.envs[0].observation_space())
    }

    /// One copy's action space (see `PySpace`).
    fn action_space(&self) -> PySpace {
        space_py(&self.action_space)
    }

    /// Resets every copy (copy `i` with `seed + i` when a seed is given); the observations'
    /// bytes, copy after copy.
    #[pyo3(signature = (seed = None))]
    fn reset<'py>(&mut self, py: Python<'py>, seed: Option<u64>) -> Bound<'py, PyByteArray> {
        let envs = &mut self.envs;
        let out = py.detach(|| {
            let mut out = Vec::new();
            for (i, env) in envs.iter_mut().enumerate() {
                push_obs(&mut out, &env.reset(seed.map(|s| s.wrapping_add(i as u64))));
            }
            out
        });
        self.ended.iter_mut().for_each(|e| *e = false);
        PyByteArray::new(py, &out)
    }

    /// Steps every copy with its action from the flat `actions` bytes: (observations, rewards
    /// as f64, terminated and truncated as u8), each as bytes, copy after copy.
    #[allow(clippy::type_complexity)]
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        actions: &[u8],
    ) -> PyResult<(
        Bound<'py, PyByteArray>,
        Bound<'py, PyByteArray>,
        Bound<'py, PyByteArray>,
        Bound<'py, PyByteArray>,
    )> {
        let count = self.envs.len();
        let parsed = (0..count)
            .map(|i| action_at(&self.action_space, actions, i, count, "actions"))
            .collect::<PyResult<Vec<_>>>()?;
        let (envs, ended) = (&mut self.envs, &mut self.ended);
        let (obs, rewards, terminated, truncated) = py
            .detach(|| {
                let mut obs = Vec::new();
                let (mut rewards, mut terminated, mut truncated) =
                    (Vec::new(), Vec::new(), Vec::new());
                for ((env, action), ended) in envs.iter_mut().zip(&parsed).zip(ended.iter_mut()) {
                    let (o, r, te, tr) = if *ended {
                        (env.reset(None), 0.0, false, false)
                    } else {
                        let s = env.step(action)?;
                        (s.obs, s.reward, s.terminated, s.truncated)
                    };
                    *ended = te || tr;
                    push_obs(&mut obs, &o);
                    rewards.extend_from_slice(&r.to_le_bytes());
                    terminated.push(te as u8);
                    truncated.push(tr as u8);
                }
                Ok((obs, rewards, terminated, truncated))
            })
            .map_err(py_err)?;
        Ok((
            PyByteArray::new(py, &obs),
            PyByteArray::new(py, &rewards),
            PyByteArray::new(py, &terminated),
            PyByteArray::new(py, &truncated),
        ))
    }
}
