//! `TaskLab` for JS: any lab the page runs, by task name, behind one class (the lab layer's
//! `PageLab`). The page's worker drives every such task through it with one adapter
//! (`www/tasks/lab-task.js`); the per-task classes (`MazeLab`, `LightSnakeLab`) stay for the
//! package's users. Frames keep their typed arrays; the rest crosses as plain data.

use js_sys::{Array, Float32Array, Float64Array, Object, Reflect, Uint8Array, Uint16Array};
use wasm_bindgen::prelude::*;

use crate::lab::page::{
    Arg, ArgKind, Args, CommandSpec, Frame, FrameValue, Pace, PageLab, PageTask,
};
use crate::wasm::error::ThrownError;
use crate::wasm::{
    MAX_NAME_CHARS, MAX_SNAPSHOT_BYTES, MAX_STEPS_PER_CALL, bytes, config_json, count,
    is_plain_object, string, to_js, type_name,
};

#[wasm_bindgen(typescript_custom_section)]
const TASK_TS: &str = r#"
/** What one step of a `TaskLab`'s page clock is, and the chunk the worker advances by. */
export interface TaskClock {
  /** Simulated seconds per page step; `null` where the task has no simulated time. */
  stepSeconds: number | null;
  /** Learner steps per page step. */
  learnerSteps: number;
  /** Page steps advanced at most between looks at the time slice. */
  chunk: number;
}

/**
 * A `TaskLab` command: its name, whether it changes saved state, whether the worker repeats it
 * within its time slice until the result's `done`, its arguments.
 */
export interface TaskCommand {
  name: string;
  saves: boolean;
  sliced: boolean;
  args: { name: string; kind: unknown }[];
}

/** `TaskLab.info()`: the task's own data (config, defaults, layout, …) and the page's clock. */
export interface TaskLabInfo {
  task: string;
  clock: TaskClock;
  commands: TaskCommand[];
  [field: string]: unknown;
}

/** One of `TaskLab.historyFiles()`: a CSV file's name and its records, fields in column order. */
export interface TaskHistoryFile {
  file: string;
  records: Record<string, unknown>[];
}

/** `TaskLab.frame()`: what to draw now, typed arrays kept typed. */
export type TaskFrame = Record<string, unknown>;
"#;

/// The task called `name` (an argument of `method`).
fn task(method: &str, name: &JsValue) -> Result<PageTask, ThrownError> {
    let name = string(method, "task", name, MAX_NAME_CHARS)?;
    PageTask::from_name(&name).ok_or_else(|| {
        ThrownError::argument("task", format!("{method}: {}", PageTask::unknown(&name)))
    })
}

/// JSON text the lab layer wrote, as a JS value.
fn parsed(text: &str) -> Result<JsValue, ThrownError> {
    js_sys::JSON::parse(text).map_err(|_| ThrownError::internal("internal: produced invalid JSON"))
}

/// A frame's value for JS: vectors as typed arrays, records as plain objects.
fn frame_value(value: &FrameValue) -> Result<JsValue, ThrownError> {
    Ok(match value {
        FrameValue::F32(v) => Float32Array::from(&v[..]).into(),
        FrameValue::F64(v) => Float64Array::from(&v[..]).into(),
        FrameValue::U16(v) => Uint16Array::from(&v[..]).into(),
        FrameValue::U8(v) => Uint8Array::from(&v[..]).into(),
        FrameValue::Json(text) => parsed(text)?,
        FrameValue::Record(inner) => frame_object(inner)?,
    })
}

/// A frame as a plain object, its vectors as typed arrays.
fn frame_object(frame: &Frame) -> Result<JsValue, ThrownError> {
    let object = Object::new();
    for (name, value) in &frame.fields {
        let value = frame_value(value)?;
        // Setting a property of a fresh plain object cannot fail.
        let _ = Reflect::set(&object, &JsValue::from_str(name), &value);
    }
    Ok(object.into())
}

/// A command's `args` read by its spec: each argument checked, named in the refusal.
fn command_args(method: &str, spec: &CommandSpec, args: &JsValue) -> Result<Args, ThrownError> {
    let given = !(args.is_undefined() || args.is_null());
    if given && !is_plain_object(args) {
        return Err(ThrownError::argument(
            "args",
            format!("{method}: `args` must be a plain object, got {}", type_name(args)),
        ));
    }
    let mut out = Vec::with_capacity(spec.args.len());
    for arg in spec.args {
        let value = if given {
            Reflect::get(args, &JsValue::from_str(arg.name)).unwrap_or(JsValue::UNDEFINED)
        } else {
            JsValue::UNDEFINED
        };
        let absent = value.is_undefined() || value.is_null();
        let read = match arg.kind {
            ArgKind::Count { default: Some(default), .. } if absent => Arg::Count(default as usize),
            ArgKind::Count { max, .. } => match value.as_f64() {
                Some(n) => Arg::Count(count(method, arg.name, n, max)?),
                None => {
                    return Err(ThrownError::argument(
                        arg.name,
                        format!(
                            "{method}: `{}` must be an integer in [0, {max}], got {}",
                            arg.name,
                            type_name(&value)
                        ),
                    ));
                }
            },
            ArgKind::Text { max_chars } => Arg::Text(string(method, arg.name, &value, max_chars)?),
            ArgKind::OptionalText { .. } if absent => Arg::OptionalText(None),
            ArgKind::OptionalText { max_chars } => {
                Arg::OptionalText(Some(string(method, arg.name, &value, max_chars)?))
            }
            ArgKind::Object => Arg::Object(config_json(&value).map_err(|_| {
                ThrownError::argument(
                    arg.name,
                    format!(
                        "{method}: `{}` must be a plain object of plain data, got {}",
                        arg.name,
                        type_name(&value)
                    ),
                )
            })?),
        };
        out.push((arg.name, read));
    }
    Ok(Args(out))
}

/// Any lab the page runs, by task name (`"maze"`, `"light-snake"`, `"crawler"`, `"snake-game"`): info, advance in page
/// steps, frames, named commands, snapshot and restore.
#[wasm_bindgen]
pub struct TaskLab(Box<dyn PageLab>);

#[wasm_bindgen]
impl TaskLab {
    /// The lab of `task` built from `config`, a plain object laid over the task's defaults at any
    /// depth (`undefined` or `null`: the defaults). Throws on an unknown task, naming the known
    /// ones, and on a bad config, naming the field.
    #[wasm_bindgen(constructor)]
    pub fn new(
        #[wasm_bindgen(unchecked_param_type = "string")] task: JsValue,
        #[wasm_bindgen(unchecked_param_type = "object | undefined")] config: JsValue,
    ) -> Result<TaskLab, ThrownError> {
        let task = self::task("TaskLab", &task)?;
        Ok(TaskLab(task.build(config_json(&config)?)?))
    }

    /// The tasks this class runs.
    pub fn tasks() -> Vec<String> {
        PageTask::ALL.iter().map(|t| t.name().to_string()).collect()
    }

    /// The lab of `task` a `snapshot()` was taken of (`bytes` a Uint8Array of at most 512 MiB),
    /// with the page state `savedState()` gave beside it (a plain object, or `undefined`).
    /// Throws, saying why, on a foreign or corrupt snapshot.
    pub fn restore(
        #[wasm_bindgen(unchecked_param_type = "string")] task: JsValue,
        #[wasm_bindgen(unchecked_param_type = "Uint8Array")] bytes: JsValue,
        #[wasm_bindgen(unchecked_param_type = "object | undefined")] state: JsValue,
    ) -> Result<TaskLab, ThrownError> {
        let method = "TaskLab.restore";
        let task = self::task(method, &task)?;
        let bytes = self::bytes(method, "bytes", &bytes, MAX_SNAPSHOT_BYTES)?;
        let state = config_json(&state).map_err(|_| {
            ThrownError::argument("state", format!("{method}: `state` must be a plain object"))
        })?;
        Ok(TaskLab(task.restore(&bytes, &state)?))
    }

    /// The task's name.
    pub fn task(&self) -> String {
        self.0.task().to_string()
    }

    /// What does not change between frames: the task's data (`config`, `defaults`, `layout`,
    /// …), `task`, `clock` (`{stepSeconds, learnerSteps, chunk}`) and `commands`.
    #[wasm_bindgen(unchecked_return_type = "TaskLabInfo")]
    pub fn info(&self) -> Result<JsValue, ThrownError> {
        let info = parsed(&self.0.info()?)?;
        let set = |name: &str, value: JsValue| {
            // Setting a property of a plain object the lab wrote cannot fail.
            let _ = Reflect::set(&info, &JsValue::from_str(name), &value);
        };
        set("task", JsValue::from_str(self.0.task()));
        set("clock", to_js(&self.0.clock())?);
        set("commands", to_js(&self.0.commands())?);
        Ok(info)
    }

    /// Runs up to `steps` page steps (an integer in [0, 1000000]), learning or with `greedy`
    /// watching the greedy policy; `fast` (as fast as it goes) lets a task with a playback run a
    /// whole decision instead. Returns the page steps done.
    pub fn advance(&mut self, steps: f64, greedy: bool, fast: bool) -> Result<f64, ThrownError> {
        let steps = count("TaskLab.advance", "steps", steps, MAX_STEPS_PER_CALL)?;
        Ok(self.0.advance(steps, Pace::of(greedy, fast))? as f64)
    }

    /// Runs like `advance` (the same steps) when a save is due, but stops early where
    /// `canSnapshot()` becomes true, so the worker can save there.
    #[wasm_bindgen(js_name = advanceToSave)]
    pub fn advance_to_save(
        &mut self,
        steps: f64,
        greedy: bool,
        fast: bool,
    ) -> Result<f64, ThrownError> {
        let steps = count("TaskLab.advanceToSave", "steps", steps, MAX_STEPS_PER_CALL)?;
        Ok(self.0.advance_to_save(steps, Pace::of(greedy, fast))? as f64)
    }

    /// What to draw now, with the history and `events` since the last frame.
    #[wasm_bindgen(unchecked_return_type = "TaskFrame")]
    pub fn frame(&mut self) -> Result<JsValue, ThrownError> {
        frame_object(&self.0.frame())
    }

    /// Runs the command `name` with `args` (a plain object; see `info().commands`); returns its
    /// result (`null` for none). Throws, naming the argument, on an unknown command or a bad
    /// argument.
    #[wasm_bindgen(unchecked_return_type = "unknown")]
    pub fn command(
        &mut self,
        #[wasm_bindgen(unchecked_param_type = "string")] name: JsValue,
        #[wasm_bindgen(unchecked_param_type = "object | undefined")] args: JsValue,
    ) -> Result<JsValue, ThrownError> {
        let name = string("TaskLab.command", "name", &name, MAX_NAME_CHARS)?;
        let commands = self.0.commands();
        let Some(spec) = commands.iter().find(|c| c.name == name) else {
            let known: Vec<&str> = commands.iter().map(|c| c.name).collect();
            return Err(ThrownError::argument(
                "name",
                format!(
                    "TaskLab.command: unknown {} command '{name}' (known: {})",
                    self.0.task(),
                    known.join(", ")
                ),
            ));
        };
        let method = format!("{}.{}", self.0.task(), spec.name);
        let args = command_args(&method, spec, &args)?;
        frame_value(&self.0.command_value(spec.name, &args)?)
    }

    /// Whether `snapshot()` can be taken now.
    #[wasm_bindgen(js_name = canSnapshot)]
    pub fn can_snapshot(&self) -> bool {
        self.0.can_snapshot()
    }

    /// The lab as bytes `TaskLab.restore` reads; throws where the lab cannot be saved now.
    pub fn snapshot(&self) -> Result<Vec<u8>, ThrownError> {
        Ok(self.0.snapshot()?)
    }

    /// Page state to save beside the snapshot and hand back to `TaskLab.restore`.
    #[wasm_bindgen(js_name = savedState, unchecked_return_type = "Record<string, unknown>")]
    pub fn saved_state(&self) -> Result<JsValue, ThrownError> {
        parsed(&self.0.saved_state())
    }

    /// Every kept record of each history, one `{file, records}` per CSV file: records as
    /// objects by field name, in column order.
    #[wasm_bindgen(js_name = historyFiles, unchecked_return_type = "TaskHistoryFile[]")]
    pub fn history_files(&self) -> Result<Array, ThrownError> {
        let files = Array::new();
        for file in self.0.history_files() {
            let object = Object::new();
            // Setting a property of a fresh plain object cannot fail.
            let _ = Reflect::set(&object, &"file".into(), &JsValue::from_str(&file.file));
            let _ = Reflect::set(&object, &"records".into(), &parsed(&file.records)?);
            files.push(&object);
        }
        Ok(files)
    }
}
