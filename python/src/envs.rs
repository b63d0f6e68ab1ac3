//! Environments for Gymnasium: one (`RustEnv`) or many stepped together (`RustVecEnv`), over
//! the same named environments as the JS `Env` (`snakelab::env::registry`, by Gymnasium id).
//! Observations go out as little-endian bytes (f32 for a box, i64 for a discrete index) that
//! the Python side views as numpy arrays without a copy per element.

use pyo3::prelude::*;
use pyo3::types::PyByteArray;
use snakelab::Space;
use snakelab::env::registry::batch::MAX_BATCH;
use snakelab::env::registry::{self, AnyEnv, Autoreset, EnvBatch, GYM_IDS, Value};

use crate::{arg_err, py_err};

/// The registered environment ids.
#[pyfunction]
pub fn env_ids() -> Vec<&'static str> {
    GYM_IDS.iter().map(|(id, _)| *id).collect()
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

/// The env name `id` stands for and its config read from JSON (`{}` or empty for defaults).
fn name_and_config(id: &str, config: &str) -> PyResult<(&'static str, serde_json::Value)> {
    let name = registry::name_of_id(id).map_err(py_err)?;
    let config = if config.trim().is_empty() {
        serde_json::Value::Null
    } else {
        snakelab::error::config_from_json(config).map_err(py_err)?
    };
    Ok((name, config))
}

/// Appends an observation's bytes: a box's f32s, or a discrete index as one i64.
fn push_obs(out: &mut Vec<u8>, obs: &Value) {
    match obs {
        Value::Index(i) => out.extend_from_slice(&(*i as i64).to_le_bytes()),
        Value::Vector(v) => v.iter().for_each(|x| out.extend_from_slice(&x.to_le_bytes())),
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
) -> PyResult<Value> {
    let (width, dim) = match space {
        Space::Discrete { .. } => (8, 1),
        Space::Box { low, .. } => (4 * low.len(), low.len()),
    };
    let expected = width.saturating_mul(count);
    if data.len() != expected {
        return Err(arg_err(
            what,
            format!(
                "{what}: expected {expected} bytes ({count} × {dim} {}), got {}",
                if dim == 1 && width == 8 { "int64" } else { "float32" },
                data.len()
            ),
        ));
    }
    let chunk = &data[index * width..(index + 1) * width];
    Ok(match space {
        Space::Discrete { .. } => {
            let raw = i64::from_le_bytes(chunk.try_into().unwrap_or_default());
            let index = usize::try_from(raw)
                .map_err(|_| arg_err(what, format!("{what}: negative action {raw}")))?;
            Value::Index(index)
        }
        Space::Box { .. } => Value::Vector(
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
    /// The environment `id` names; `config` is its config as a JSON object (the fields of the JS
    /// `Env`'s config for the same robot, `max_steps` and the serpent's `design` among them),
    /// `seed` seeds its generator.
    #[new]
    #[pyo3(signature = (id, config = "{}", seed = 0))]
    fn new(id: &str, config: &str, seed: u64) -> PyResult<Self> {
        let (name, config) = name_and_config(id, config)?;
        let env = registry::make(name, config, seed).map_err(py_err)?;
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

    /// Steps taken in the running episode.
    fn elapsed(&self) -> usize {
        self.env.elapsed()
    }

    /// What the JS view of this robot draws now, flat (the JS `Env.render()`).
    fn render(&self) -> Vec<f32> {
        self.env.render()
    }

    /// What never changes between steps and is drawn behind the robot (the maze's cells).
    fn scene(&self) -> Vec<f32> {
        self.env.scene()
    }

    /// The records of `render()`'s array as JSON, `{record: {fields: {name: offset}, length}}`
    /// (the JS `Env.renderLayout()`).
    fn render_layout(&self) -> String {
        registry::render::render_layout_json(self.env.name()).to_string()
    }

    /// The env name the id stands for (`maze`, `light-snake`, ...).
    fn name(&self) -> &'static str {
        self.env.name()
    }
}

/// Many copies of one environment stepped together in Rust with the GIL released, resetting
/// an ended copy on its next step (Gymnasium's `NEXT_STEP` autoreset).
#[pyclass(module = "snakelab._core")]
pub struct RustVecEnv {
    batch: EnvBatch,
    action_space: Space,
}

#[pymethods]
impl RustVecEnv {
    /// `num_envs` copies; copy `i` is made with `seed + i`.
    #[new]
    #[pyo3(signature = (id, num_envs, config = "{}", seed = 0))]
    fn new(id: &str, num_envs: usize, config: &str, seed: u64) -> PyResult<Self> {
        if num_envs == 0 || num_envs > MAX_BATCH {
            return Err(arg_err(
                "num_envs",
                format!("num_envs: must be in 1..={MAX_BATCH}, got {num_envs}"),
            ));
        }
        let (name, config) = name_and_config(id, config)?;
        let batch =
            EnvBatch::new(name, config, num_envs, seed, Autoreset::NextStep).map_err(py_err)?;
        let action_space = batch.first().action_space();
        Ok(RustVecEnv { batch, action_space })
    }

    /// One copy's observation space (see `PySpace`).
    fn observation_space(&self) -> PySpace {
        space_py(&self.batch.first().observation_space())
    }

    /// One copy's action space (see `PySpace`).
    fn action_space(&self) -> PySpace {
        space_py(&self.action_space)
    }

    /// Resets every copy (copy `i` with `seed + i` when a seed is given); the observations'
    /// bytes, copy after copy.
    #[pyo3(signature = (seed = None))]
    fn reset<'py>(&mut self, py: Python<'py>, seed: Option<u64>) -> Bound<'py, PyByteArray> {
        let batch = &mut self.batch;
        let out = py.detach(|| {
            let mut out = Vec::new();
            batch.reset(seed).iter().for_each(|obs| push_obs(&mut out, obs));
            out
        });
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
        let count = self.batch.len();
        let parsed = (0..count)
            .map(|i| action_at(&self.action_space, actions, i, count, "actions"))
            .collect::<PyResult<Vec<_>>>()?;
        let batch = &mut self.batch;
        let steps = py.detach(|| batch.step(&parsed)).map_err(py_err)?;
        let mut obs = Vec::new();
        let mut rewards = Vec::with_capacity(8 * count);
        for step in &steps {
            push_obs(&mut obs, &step.obs);
            rewards.extend_from_slice(&step.reward.to_le_bytes());
        }
        let terminated: Vec<u8> = steps.iter().map(|s| s.terminated as u8).collect();
        let truncated: Vec<u8> = steps.iter().map(|s| s.truncated as u8).collect();
        Ok((
            PyByteArray::new(py, &obs),
            PyByteArray::new(py, &rewards),
            PyByteArray::new(py, &terminated),
            PyByteArray::new(py, &truncated),
        ))
    }

    /// Copy `index`'s `render()` (copy 0's when `index` is out of range).
    fn render(&self, index: usize) -> Vec<f32> {
        self.batch.render(index)
    }
}
