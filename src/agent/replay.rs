//! Experience replay of fixed capacity: a ring that overwrites its oldest transition once full
//! and never holds more than `capacity` (memory is reserved as it fills, not up front, so a
//! million-step buffer costs nothing until it is used).

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::rng::Rng;
use crate::snapshot;

/// The longest return a row may sum (its horizon): far beyond what n-step learning uses, and it
/// bounds a learner's waiting rows and discount table.
pub const MAX_HORIZON: usize = 256;

/// Refuses a horizon outside 1 to [`MAX_HORIZON`] steps, naming the field it came from (a row's
/// `horizon`, a learner's `n_step`).
pub fn check_horizon(field: &'static str, n: usize) -> Result<()> {
    if (1..=MAX_HORIZON).contains(&n) {
        Ok(())
    } else {
        Err(Error::config(field, format!("must be 1 to {MAX_HORIZON}, got {n}")))
    }
}

/// Whether a stored `h` is a horizon a row can have: a whole number of steps that
/// [`check_horizon`] accepts (`as` sends negative and huge values out of its range).
fn whole_horizon(h: f32) -> bool {
    h.fract() == 0.0 && check_horizon("horizon", h as usize).is_ok()
}

/// A buffer's contents as a lab snapshot stores them: its rows in storage order (not oldest
/// first, so the same draws sample the same transitions after a restore) and the next slot.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReplayState {
    /// Transitions held.
    pub len: usize,
    /// Slot the next transition goes to.
    pub next: usize,
    /// `len × obs_dim` observations.
    #[serde(with = "snapshot::floats")]
    pub obs: Vec<f32>,
    /// `len × act_dim` actions.
    #[serde(with = "snapshot::floats")]
    pub actions: Vec<f32>,
    /// `len` rewards.
    #[serde(with = "snapshot::floats")]
    pub rewards: Vec<f32>,
    /// `len × obs_dim` next observations.
    #[serde(with = "snapshot::floats")]
    pub next_obs: Vec<f32>,
    /// `len` flags, 1 where the transition ended the MDP.
    #[serde(with = "snapshot::floats")]
    pub terminated: Vec<f32>,
    /// `len` horizons (rewards summed, see [`crate::agent::nstep`]); empty when every row is
    /// one step (and in snapshots taken before n-step returns).
    #[serde(default, with = "snapshot::floats", skip_serializing_if = "Vec::is_empty")]
    pub horizon: Vec<f32>,
}

/// Transitions stored row-major, one array per field, as the deep learners sample them.
#[derive(Clone, Debug)]
pub struct ReplayBuffer {
    capacity: usize,
    obs_dim: usize,
    act_dim: usize,
    len: usize,
    /// Slot the next transition goes to.
    next: usize,
    obs: Vec<f32>,
    actions: Vec<f32>,
    rewards: Vec<f32>,
    next_obs: Vec<f32>,
    /// 1 where the transition ended the MDP (no bootstrap), 0 otherwise (time limits included).
    terminated: Vec<f32>,
    /// Rewards summed in each row's return (1 for a one-step transition; see
    /// [`crate::agent::nstep`]). Empty while every row is one step, so a one-step learner's
    /// buffer and snapshot carry no extra column.
    horizon: Vec<f32>,
}

/// A sampled minibatch, row-major, reused between samples.
#[derive(Clone, Debug, Default)]
pub struct Batch {
    /// Transitions in the batch.
    pub size: usize,
    /// `size × obs_dim` observations.
    pub obs: Vec<f32>,
    /// `size × act_dim` actions.
    pub actions: Vec<f32>,
    /// `size` rewards.
    pub rewards: Vec<f32>,
    /// `size × obs_dim` next observations.
    pub next_obs: Vec<f32>,
    /// `size` flags: 1 where the transition ended the MDP.
    pub terminated: Vec<f32>,
    /// `size` horizons: rewards summed in each return (all 1 for one-step transitions).
    pub horizon: Vec<f32>,
}

/// Grows `v` towards `limit` elements in steps that double, but never past `limit`.
fn reserve_towards(v: &mut Vec<f32>, extra: usize, limit: usize) {
    if v.len() + extra > v.capacity() {
        let target = (v.capacity() * 2).max(v.len() + extra).max(1024).min(limit);
        v.reserve_exact(target - v.len());
    }
}

impl ReplayBuffer {
    /// An empty buffer for `capacity` transitions of these sizes; refuses zero sizes.
    pub fn new(capacity: usize, obs_dim: usize, act_dim: usize) -> Result<ReplayBuffer> {
        if capacity == 0 {
            return Err(Error::config("buffer_size", "must be at least 1"));
        }
        if obs_dim == 0 || act_dim == 0 {
            return Err(Error::config(
                "replay",
                format!(
                    "observation and action sizes must be at least 1, got {obs_dim} and {act_dim}"
                ),
            ));
        }
        Ok(ReplayBuffer {
            capacity,
            obs_dim,
            act_dim,
            len: 0,
            next: 0,
            obs: Vec::new(),
            actions: Vec::new(),
            rewards: Vec::new(),
            next_obs: Vec::new(),
            terminated: Vec::new(),
            horizon: Vec::new(),
        })
    }

    /// Transitions held.
    pub fn len(&self) -> usize {
        self.len
    }

    /// True before the first push.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The most transitions it holds.
    pub fn capacity(&self) -> usize {
        self.capacity
    }

    /// Stores one transition, overwriting the oldest once full; refuses wrong sizes.
    pub fn push(
        &mut self,
        obs: &[f32],
        action: &[f32],
        reward: f32,
        next_obs: &[f32],
        terminated: bool,
    ) -> Result<()> {
        self.push_n(obs, action, reward, next_obs, terminated, 1)
    }

    /// Stores a transition whose reward is a return over `horizon` steps (1 to [`MAX_HORIZON`])
    /// ending at `next_obs`; as [`ReplayBuffer::push`] otherwise.
    pub fn push_n(
        &mut self,
        obs: &[f32],
        action: &[f32],
        reward: f32,
        next_obs: &[f32],
        terminated: bool,
        horizon: usize,
    ) -> Result<()> {
        check_horizon("horizon", horizon)?;
        let check = |what: &'static str, got: usize, want: usize| {
            if got == want {
                Ok(())
            } else {
                Err(Error::ShapeMismatch { what, expected: want.to_string(), got: got.to_string() })
            }
        };
        check("observation", obs.len(), self.obs_dim)?;
        check("next observation", next_obs.len(), self.obs_dim)?;
        check("action", action.len(), self.act_dim)?;
        let (o, a) = (self.obs_dim, self.act_dim);
        let done = if terminated { 1.0 } else { 0.0 };
        // The column starts with the first row of more than one step, the earlier ones all 1.
        if horizon > 1 && self.horizon.is_empty() {
            self.horizon = vec![1.0; self.len];
        }
        let keep_horizon = horizon > 1 || !self.horizon.is_empty();
        if self.len < self.capacity {
            reserve_towards(&mut self.obs, o, self.capacity * o);
            reserve_towards(&mut self.next_obs, o, self.capacity * o);
            reserve_towards(&mut self.actions, a, self.capacity * a);
            reserve_towards(&mut self.rewards, 1, self.capacity);
            reserve_towards(&mut self.terminated, 1, self.capacity);
            self.obs.extend_from_slice(obs);
            self.next_obs.extend_from_slice(next_obs);
            self.actions.extend_from_slice(action);
            self.rewards.push(reward);
            self.terminated.push(done);
            if keep_horizon {
                reserve_towards(&mut self.horizon, 1, self.capacity);
                self.horizon.push(horizon as f32);
            }
            self.len += 1;
        } else {
            let i = self.next;
            self.obs[i * o..(i + 1) * o].copy_from_slice(obs);
            self.next_obs[i * o..(i + 1) * o].copy_from_slice(next_obs);
            self.actions[i * a..(i + 1) * a].copy_from_slice(action);
            self.rewards[i] = reward;
            self.terminated[i] = done;
            if keep_horizon {
                self.horizon[i] = horizon as f32;
            }
        }
        self.next = (self.next + 1) % self.capacity;
        Ok(())
    }

    /// `size` transitions drawn uniformly with replacement (as SB3's `ReplayBuffer.sample`).
    pub fn sample(&self, size: usize, rng: &mut Rng, out: &mut Batch) -> Result<()> {
        if self.len == 0 {
            return Err(Error::config("replay", "cannot sample from an empty replay buffer"));
        }
        let (o, a) = (self.obs_dim, self.act_dim);
        out.size = size;
        out.obs.clear();
        out.next_obs.clear();
        out.actions.clear();
        out.rewards.clear();
        out.terminated.clear();
        out.horizon.clear();
        for _ in 0..size {
            let i = rng.below(self.len);
            out.obs.extend_from_slice(&self.obs[i * o..(i + 1) * o]);
            out.next_obs.extend_from_slice(&self.next_obs[i * o..(i + 1) * o]);
            out.actions.extend_from_slice(&self.actions[i * a..(i + 1) * a]);
            out.rewards.push(self.rewards[i]);
            out.terminated.push(self.terminated[i]);
            out.horizon.push(self.horizon.get(i).copied().unwrap_or(1.0));
        }
        Ok(())
    }

    /// Floats per transition in [`ReplayBuffer::to_flat`]'s layout:
    /// `[obs, action, reward, next_obs, terminated, horizon]`.
    pub fn row_len(&self) -> usize {
        2 * self.obs_dim + self.act_dim + 3
    }

    /// Every stored transition, oldest first, one [`ReplayBuffer::row_len`] row each (to hand a
    /// learner's experience to another learner).
    pub fn to_flat(&self) -> Vec<f32> {
        let (o, a) = (self.obs_dim, self.act_dim);
        let start = if self.len < self.capacity { 0 } else { self.next };
        let mut out = Vec::with_capacity(self.len * self.row_len());
        for k in 0..self.len {
            let i = (start + k) % self.len;
            out.extend_from_slice(&self.obs[i * o..(i + 1) * o]);
            out.extend_from_slice(&self.actions[i * a..(i + 1) * a]);
            out.push(self.rewards[i]);
            out.extend_from_slice(&self.next_obs[i * o..(i + 1) * o]);
            out.push(self.terminated[i]);
            out.push(self.horizon.get(i).copied().unwrap_or(1.0));
        }
        out
    }

    /// The newest `n` (or fewer) stored observations, oldest first: what the policy really saw,
    /// for measuring an exported policy on.
    pub fn recent_observations(&self, n: usize) -> Vec<Vec<f32>> {
        let o = self.obs_dim;
        let take = n.min(self.len);
        (0..take)
            .map(|k| {
                let i = (self.next + self.capacity - take + k) % self.capacity;
                self.obs[i * o..(i + 1) * o].to_vec()
            })
            .collect()
    }

    /// Appends transitions in [`ReplayBuffer::to_flat`]'s layout; refuses a ragged or
    /// non-finite list before storing any of it.
    pub fn extend_flat(&mut self, rows: &[f32]) -> Result<()> {
        let (o, a, w) = (self.obs_dim, self.act_dim, self.row_len());
        if !rows.len().is_multiple_of(w) {
            return Err(Error::ShapeMismatch {
                what: "transitions",
                expected: format!("a multiple of {w} numbers"),
                got: rows.len().to_string(),
            });
        }
        if let Some(i) = rows.iter().position(|v| !v.is_finite()) {
            return Err(Error::NotFinite {
                what: "transitions",
                index: Some(i),
                value: rows[i] as f64,
            });
        }
        if let Some(h) = rows.chunks_exact(w).map(|row| row[w - 1]).find(|&h| !whole_horizon(h)) {
            return Err(Error::config(
                "transitions",
                format!(
                    "a horizon must be a whole number of steps from 1 to {MAX_HORIZON}, got {h}"
                ),
            ));
        }
        for row in rows.chunks_exact(w) {
            self.push_n(
                &row[..o],
                &row[o..o + a],
                row[o + a],
                &row[o + a + 1..2 * o + a + 1],
                row[w - 2] > 0.5,
                row[w - 1] as usize,
            )?;
        }
        Ok(())
    }

    /// The contents, for a snapshot.
    pub fn state(&self) -> ReplayState {
        ReplayState {
            len: self.len,
            next: self.next,
            obs: self.obs.clone(),
            actions: self.actions.clone(),
            rewards: self.rewards.clone(),
            next_obs: self.next_obs.clone(),
            terminated: self.terminated.clone(),
            horizon: self.horizon.clone(),
        }
    }

    /// Replaces the contents with what [`ReplayBuffer::state`] took from a buffer of this
    /// capacity and these sizes; refuses counts and lengths that do not fit, and non-finite rows.
    pub fn restore(&mut self, state: ReplayState) -> Result<()> {
        let ReplayState { len, next, obs, actions, rewards, next_obs, terminated, horizon } = state;
        let slots_ok =
            len <= self.capacity && next < self.capacity && (len == self.capacity || next == len);
        if !slots_ok {
            return Err(Error::Snapshot(format!(
                "replay holds {len} transitions with the next at slot {next}, which does not fit \
                 a buffer of {} (a buffer not yet full fills slots in order)",
                self.capacity
            )));
        }
        // `len ≤ capacity`, and `capacity × sizes` was held to the budget when this was built.
        snapshot::check_lengths(&[
            ("replay observations", obs.len(), len * self.obs_dim),
            ("replay actions", actions.len(), len * self.act_dim),
            ("replay rewards", rewards.len(), len),
            ("replay next observations", next_obs.len(), len * self.obs_dim),
            ("replay flags", terminated.len(), len),
            ("replay horizons", if horizon.is_empty() { len } else { horizon.len() }, len),
        ])?;
        for (what, values) in [
            ("replay observations", &obs),
            ("replay actions", &actions),
            ("replay rewards", &rewards),
            ("replay next observations", &next_obs),
            ("replay flags", &terminated),
        ] {
            snapshot::check_finite(what, values)?;
        }
        if let Some(&h) = horizon.iter().find(|&&h| !whole_horizon(h)) {
            return Err(Error::Snapshot(format!(
                "a replay horizon must be a whole number of steps from 1 to {MAX_HORIZON}, got {h}"
            )));
        }
        (self.len, self.next) = (len, next);
        (self.obs, self.actions, self.rewards) = (obs, actions, rewards);
        (self.next_obs, self.terminated, self.horizon) = (next_obs, terminated, horizon);
        Ok(())
    }

    /// Floats reserved, for tests that check the buffer does not grow past its capacity.
    pub fn reserved_floats(&self) -> usize {
        self.obs.capacity()
            + self.next_obs.capacity()
            + self.actions.capacity()
            + self.rewards.capacity()
            + self.terminated.capacity()
            + self.horizon.capacity()
    }
}
