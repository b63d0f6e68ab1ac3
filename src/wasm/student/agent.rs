//! A student's JS agent as a Rust [`Agent`]: each call goes to the agent object `loadAgent`
//! (`www/tasks/student.js`) builds over the student's module: `act(obs, {step, greedy})`, and
//! where the module has them `learn(transition)`, `reset({greedy})`, `values()` and `epsilon()`.
//! A throw comes back as [`Error::Agent`] with the message `loadAgent` gave it (the function and
//! the line in the student's file); an action outside the task's action space is refused naming
//! `act()`. Nothing here panics whatever the module does.

use std::marker::PhantomData;

use js_sys::{Array, Float32Array, Float64Array, Function, JSON, Object, Reflect};
use wasm_bindgen::{JsCast, JsValue};

use crate::agent::{Agent, Transition};
use crate::error::{Error, Result};
use crate::lab::student::StudentAgent;
use crate::space::Space;
use crate::wasm::{MAX_VECTOR_LEN, numbers};

/// Most numbers a `values()` export may hand over (a larger table is not shown).
const MAX_VALUES: u32 = 1 << 22;

/// An observation or action as the student's functions see it.
pub(crate) trait JsSide: Sized {
    /// The value as JS sees it: a number (a Discrete index) or a Float32Array (a Box point).
    fn to_js(&self) -> JsValue;
    /// What `act` returned as an action of `space`; `Err` says why it is not one.
    fn from_act(value: &JsValue, space: &Space) -> std::result::Result<Self, String>;
}

impl JsSide for usize {
    fn to_js(&self) -> JsValue {
        (*self as f64).into()
    }

    fn from_act(value: &JsValue, space: &Space) -> std::result::Result<Self, String> {
        let n = match space {
            Space::Discrete { n } => *n,
            Space::Box { .. } => return Err("this task's actions are arrays of numbers".into()),
        };
        let wrong = || format!("an action must be an integer in [0, {}]", n.saturating_sub(1));
        let x = value.as_f64().ok_or_else(wrong)?;
        if x.fract() != 0.0 || x < 0.0 || x >= n as f64 {
            return Err(wrong());
        }
        Ok(x as usize)
    }
}

impl JsSide for Vec<f32> {
    fn to_js(&self) -> JsValue {
        Float32Array::from(self.as_slice()).into()
    }

    fn from_act(value: &JsValue, space: &Space) -> std::result::Result<Self, String> {
        let dim = match space {
            Space::Box { low, .. } => low.len(),
            Space::Discrete { .. } => return Err("this task's actions are integers".into()),
        };
        let wrong =
            || format!("an action must be {dim} finite numbers (an array or a typed array)");
        let x = numbers("act", "action", value, MAX_VECTOR_LEN).map_err(|_| wrong())?;
        if x.len() != dim || x.iter().any(|v| !v.is_finite()) {
            return Err(wrong());
        }
        Ok(x.into_iter().map(|v| v as f32).collect())
    }
}

/// A plain object with these fields (setting a field of a fresh object cannot fail).
pub(crate) fn fields(pairs: &[(&str, JsValue)]) -> JsValue {
    let out = Object::new();
    for (key, value) in pairs {
        let _ = Reflect::set(&out, &JsValue::from_str(key), value);
    }
    out.into()
}

/// What a throw says: an `Error`'s message, or the thrown value as text.
fn thrown_message(err: &JsValue) -> String {
    match err.dyn_ref::<js_sys::Error>() {
        Some(e) => String::from(e.message()),
        None => err.as_string().unwrap_or_else(|| shown(err)),
    }
}

/// A value as the messages show it: its JSON, or its type when it has none.
fn shown(value: &JsValue) -> String {
    JSON::stringify(value)
        .ok()
        .and_then(|s| s.as_string())
        .unwrap_or_else(|| value.js_typeof().as_string().unwrap_or_default())
}

/// The student's agent, acting in a space of `A` actions on observations `O`.
pub(crate) struct JsAgent<O, A> {
    agent: JsValue,
    act: Function,
    space: Space,
    /// Steps taken in the running episode.
    steps: usize,
    types: PhantomData<fn(O) -> A>,
}

impl<O, A> JsAgent<O, A> {
    /// The agent object `loadAgent` made, for an env whose actions come from `space`. One
    /// without a function `act` is refused, naming it.
    pub(crate) fn new(agent: JsValue, space: Space) -> Result<Self> {
        let act = method(&agent, "act").ok_or_else(|| {
            Error::Agent("your agent must export a function act(obs, info)".into())
        })?;
        Ok(JsAgent { agent, act, space, steps: 0, types: PhantomData })
    }

    /// Calls `name` (if the agent has it) with `args`.
    fn call(&self, name: &str, args: &[JsValue]) -> Result<Option<JsValue>> {
        match method(&self.agent, name) {
            None => Ok(None),
            Some(f) => call(&self.agent, &f, args).map(Some),
        }
    }
}

fn method(agent: &JsValue, name: &str) -> Option<Function> {
    Reflect::get(agent, &JsValue::from_str(name)).ok()?.dyn_into::<Function>().ok()
}

fn call(this: &JsValue, f: &Function, args: &[JsValue]) -> Result<JsValue> {
    let args: Array = args.iter().collect();
    f.apply(this, &args).map_err(|err| Error::Agent(thrown_message(&err)))
}

impl<O: JsSide, A: JsSide> Agent for JsAgent<O, A> {
    type Obs = O;
    type Action = A;

    fn act(&mut self, obs: &O, explore: bool) -> Result<A> {
        let info = fields(&[("step", (self.steps as f64).into()), ("greedy", (!explore).into())]);
        let value = call(&self.agent, &self.act, &[obs.to_js(), info])?;
        self.steps += 1;
        A::from_act(&value, &self.space).map_err(|why| {
            Error::Agent(format!(
                "your agent's act() returned {}, which is refused: {why}",
                shown(&value)
            ))
        })
    }

    fn observe(&mut self, t: &Transition<'_, O, A>) -> Result<()> {
        let transition = fields(&[
            ("obs", t.obs.to_js()),
            ("action", t.action.to_js()),
            ("reward", t.reward.into()),
            ("nextObs", t.next_obs.to_js()),
            ("terminated", t.terminated.into()),
            ("truncated", t.truncated.into()),
            ("info", fields(&[("elapsed", (self.steps as f64).into())])),
        ]);
        self.call("learn", &[transition]).map(drop)
    }
}

impl<O: JsSide, A: JsSide> StudentAgent for JsAgent<O, A> {
    fn begin_episode(&mut self, greedy: bool) -> Result<()> {
        self.steps = 0;
        self.call("reset", &[fields(&[("greedy", greedy.into())])]).map(drop)
    }

    fn epsilon(&mut self) -> Result<f64> {
        let e = self.call("epsilon", &[])?.and_then(|v| v.as_f64());
        Ok(e.filter(|e| e.is_finite()).unwrap_or(0.0))
    }

    fn values(&mut self) -> Result<Option<Vec<f64>>> {
        let Some(values) = self.call("values", &[])? else { return Ok(None) };
        let array_like = Array::is_array(&values) || js_sys::ArrayBuffer::is_view(&values);
        let length = Reflect::get(&values, &"length".into()).ok().and_then(|l| l.as_f64());
        match length {
            Some(n) if array_like && n <= MAX_VALUES as f64 => {
                Ok(Some(Float64Array::new(&values).to_vec()))
            }
            _ => Ok(None),
        }
    }
}
