//! `CodesignRun` and `DesignJob` for JS: the co-design coordinator and one design's training.
//! The coordinator lives in one place (page or worker); each job runs in any worker with its own
//! wasm instance.
//!
//! A job object (from `nextJobs()`, into `new DesignJob(job)`) is
//! `{id, design: number[8] (m), kind: "initial"|"optimised"|"random"|"cmaes", seed, episodes,
//! population: string}`; a result (from `job.result()`, into `run.submit(result)`) is
//! `{id, returns: number[], transitions: Float32Array}`. Both are plain objects, so they cross
//! `postMessage` as they are (a transferable buffer for the transitions).

use crate::wasm::error::ThrownError;
use js_sys::{Array, Float32Array, Object, Reflect};
use wasm_bindgen::prelude::*;

use crate::codesign::job::{self, JobResult, JobSpec};
use crate::codesign::run;
use crate::codesign::{CodesignConfig, DesignKind, length_spread};
use crate::env::registry::render::BODY_POSE_FIELDS;
use crate::env::serpent::{MAX_VARIABLE_LENGTH, SEGMENTS};
use crate::wasm::{
    MAX_DEEP_STEPS_PER_CALL, MAX_JSON_CHARS, MAX_NAME_CHARS, MAX_STEPS_PER_CALL, MAX_VECTOR_LEN,
    config_from_js, count, is_plain_object, numbers, optional_string, record_layout, string, to_js,
};

fn get(obj: &JsValue, key: &str) -> Result<JsValue, ThrownError> {
    let v = Reflect::get(obj, &JsValue::from_str(key))
        .map_err(|_| ThrownError::argument(key, format!("expected an object with `{key}`")))?;
    if v.is_undefined() {
        return Err(ThrownError::argument(key, format!("the object has no `{key}`")));
    }
    Ok(v)
}

fn get_number(obj: &JsValue, key: &str) -> Result<f64, ThrownError> {
    get(obj, key)?
        .as_f64()
        .ok_or_else(|| ThrownError::argument(key, format!("`{key}` must be a number")))
}

fn get_index(obj: &JsValue, key: &str) -> Result<usize, ThrownError> {
    let x = get_number(obj, key)?;
    if x.is_finite() && x >= 0.0 && x.fract() == 0.0 && x <= 9_007_199_254_740_991.0 {
        Ok(x as usize)
    } else {
        Err(ThrownError::argument(key, format!("`{key}` must be a whole number ≥ 0, got {x}")))
    }
}

fn get_numbers(obj: &JsValue, key: &str) -> Result<Vec<f64>, ThrownError> {
    let v = get(obj, key)?;
    if !Array::is_array(&v) {
        return Err(ThrownError::argument(key, format!("`{key}` must be an array of numbers")));
    }
    Array::from(&v)
        .iter()
        .map(|x| {
            x.as_f64().ok_or_else(|| {
                ThrownError::argument(key, format!("`{key}` must hold numbers only"))
            })
        })
        .collect()
}

fn set(obj: &Object, key: &str, value: &JsValue) -> Result<(), ThrownError> {
    Reflect::set(obj, &JsValue::from_str(key), value)
        .map(|_| ())
        .map_err(|_| ThrownError::internal("internal: cannot build the object"))
}

fn kind_from(name: &str) -> Result<DesignKind, ThrownError> {
    crate::error::json_from_str(&format!("\"{name}\"")).map_err(|_| {
        ThrownError::argument(
            "kind",
            format!("unknown design kind '{name}' (known: initial, optimised, random, cmaes)"),
        )
    })
}

#[wasm_bindgen(typescript_custom_section)]
const TS: &str = r#"
/** `{preset: "paper"}`: the paper's whole schedule with its (256, 256) SAC; `{preset:
 * "paper-schedule"}`: the same schedule with the page's (64, 64) SAC. No other field beside it. */
export interface CodesignPreset {
  preset: "paper" | "paper-schedule";
}

/** `CodesignRun.summary()`: the paper's Fig. 2 in numbers. */
export type CodesignFigure = Summary & {
  /** The within-design length spreads of `top`, mm, in the same order. */
  top_spreads_mm: number[];
};

/** `CodesignRun.layout()`: the design box and one segment of `DesignJob.pose()`. */
export interface CodesignRunLayout {
  segments: number;
  /** Each segment's variable length is in `[0, max_variable_length]` m. */
  max_variable_length: number;
  segment_pose: RecordLayout<"x" | "y" | "angle">;
}

/** `DesignJob.result()`, handed to `CodesignRun.submit()`. */
export interface DesignJobResult {
  /** The fingerprint of the run the job came from. */
  run: string;
  id: number;
  /** The job's own seed, as its `JobSpec` gave it: tells this job's result from another's. */
  seed: number;
  returns: number[];
  transitions: Float32Array;
}
"#;

/// The co-design coordinator: schedule, proposer, population networks, finished designs.
#[wasm_bindgen]
pub struct CodesignRun(run::CodesignRun);

#[wasm_bindgen]
impl CodesignRun {
    /// `config` is a plain object with any of the Rust `CodesignConfig`'s fields (`seed`,
    /// `proposer`: "fear" | "random" | "cmaes", `initial_designs`, `designs`, `episodes`, `batch`,
    /// `env`, `sac`, `population_updates`, `pso`, `cmaes`); omitted fields take the browser
    /// defaults. `{preset: "paper"}` gives the paper's schedule; a preset is a whole config,
    /// so beside any other field (or unknown) it throws. Throws on a bad config, naming the
    /// field's path.
    #[wasm_bindgen(constructor)]
    pub fn new(
        #[wasm_bindgen(unchecked_param_type = "CodesignConfig | CodesignPreset")] config: JsValue,
    ) -> Result<CodesignRun, ThrownError> {
        let preset = if is_plain_object(&config) {
            Reflect::get(&config, &JsValue::from_str("preset")).unwrap_or(JsValue::UNDEFINED)
        } else {
            JsValue::UNDEFINED
        };
        let config: CodesignConfig =
            match optional_string("new CodesignRun", "preset", &preset, MAX_NAME_CHARS)? {
                Some(name) => {
                    let keys = Object::keys(config.unchecked_ref::<Object>());
                    let others: Vec<String> = keys
                        .iter()
                        .filter_map(|k| k.as_string())
                        .filter(|k| k != "preset")
                        .collect();
                    CodesignConfig::preset(&name, &others)?
                }
                None => config_from_js(&config)?,
            };
        Ok(CodesignRun(run::CodesignRun::new(config)?))
    }

    /// The jobs of the current round still without a result (starting the next round when the
    /// current one is complete, after the population's owed training): an array of job objects,
    /// empty when every design is done. Calling it again before submitting returns the same
    /// jobs, so after `resume` it re-issues the jobs that were in flight.
    #[wasm_bindgen(js_name = nextJobs, unchecked_return_type = "JobSpec[]")]
    pub fn next_jobs(&mut self) -> Result<Array, ThrownError> {
        let out = Array::new();
        for spec in self.0.next_jobs()? {
            let population = JsValue::from_str(&spec.population);
            let obj: Object = to_js(&JobSpec { population: String::new(), ..spec })?.into();
            set(&obj, "population", &population)?;
            out.push(&obj);
        }
        Ok(out)
    }

    /// Hands in a job's result (`{run, id, seed, returns, transitions}`), in any order. Throws for
    /// a result from another run (`run` is the fingerprint its job carried), a job that is not
    /// running, another job's result under this job's id (`seed` is the one its job carried), a
    /// second result for the same job, or a result of the wrong size.
    pub fn submit(
        &mut self,
        #[wasm_bindgen(unchecked_param_type = "DesignJobResult")] result: JsValue,
    ) -> Result<(), ThrownError> {
        let transitions = get(&result, "transitions")?
            .dyn_into::<Float32Array>()
            .map_err(|_| {
                ThrownError::argument("transitions", "`transitions` must be a Float32Array".into())
            })?
            .to_vec();
        let id = get_index(&result, "id")?;
        let returns = get_numbers(&result, "returns")?;
        let run = Reflect::get(&result, &JsValue::from_str("run")).ok().and_then(|v| v.as_string());
        let run = run.ok_or_else(|| {
            ThrownError::argument(
                "run",
                format!(
                "result for job {id} has no `run` fingerprint, so it may come from another run: \
                 `run` must be the string its job carried"
            ))
        })?;
        let seed = get_index(&result, "seed")? as u64;
        let result = JobResult { run, id, seed, returns, transitions };
        Ok(self.0.submit(result)?)
    }

    /// Takes up to `max` of the population gradient steps a completed round owes (each takes
    /// about a millisecond; `max` an integer in [0, 1000000]), replaying saved rounds after
    /// `resumeSliced` as their turn comes; returns how many steps are left. Optional:
    /// `nextJobs()` does the rest.
    pub fn train(&mut self, max: f64) -> Result<u32, ThrownError> {
        let max = count("CodesignRun.train", "max", max, MAX_STEPS_PER_CALL)?;
        Ok(self.0.train(max)? as u32)
    }

    /// Every finished design: `[{index, kind, design, lengths_mm, total_length, max_return,
    /// returns}]`, in design order.
    #[wasm_bindgen(unchecked_return_type = "DesignRecord[]")]
    pub fn designs(&self) -> Result<JsValue, ThrownError> {
        to_js(&self.0.designs())
    }

    /// `{designs_done, designs_total, round, running: [{id, kind, design}], pending_updates}`.
    #[wasm_bindgen(unchecked_return_type = "Progress")]
    pub fn progress(&self) -> Result<JsValue, ThrownError> {
        to_js(&self.0.progress())
    }

    /// The paper's Fig. 2 in numbers: `{initial, optimised, random, cmaes}` (max returns by kind),
    /// `top` (indices of the 10 best designs, best first), `top_spreads_mm` (their within-design
    /// length spreads, mm, in the same order) and `rho` (Pearson's ρ between total length and
    /// that spread among them; `null` when undefined).
    #[wasm_bindgen(unchecked_return_type = "CodesignFigure")]
    pub fn summary(&self) -> Result<JsValue, ThrownError> {
        #[derive(serde::Serialize)]
        struct Figure<'a> {
            #[serde(flatten)]
            summary: &'a run::Summary,
            top_spreads_mm: Vec<f64>,
        }
        let summary = self.0.summary();
        let designs = self.0.designs();
        let top_spreads_mm =
            summary.top.iter().map(|&i| length_spread(&designs[i].design) * 1000.0).collect();
        to_js(&Figure { summary: &summary, top_spreads_mm })
    }

    /// `{segments, max_variable_length}` (the design box: each of the segments' variable length
    /// is in `[0, max_variable_length]` m) and `segment_pose` (`{fields: {name: offset}, length}`
    /// of one segment in `DesignJob.pose()`).
    #[wasm_bindgen(unchecked_return_type = "CodesignRunLayout")]
    pub fn layout() -> Result<JsValue, ThrownError> {
        to_js(&serde_json::json!({
            "segments": SEGMENTS,
            "max_variable_length": MAX_VARIABLE_LENGTH,
            "segment_pose": record_layout(&BODY_POSE_FIELDS),
        }))
    }

    /// Whether every design of the schedule has been trained.
    pub fn done(&self) -> bool {
        self.0.finished()
    }

    /// The population's value estimate for a design (8 lengths, m), in the learner's units
    /// (rewards times `sac.reward_scale`, discounted). `design` is an array (or typed array) of
    /// numbers. Throws on a design outside the box.
    pub fn surrogate(
        &mut self,
        #[wasm_bindgen(unchecked_param_type = "number[] | Float64Array")] design: JsValue,
    ) -> Result<f64, ThrownError> {
        let design = numbers("CodesignRun.surrogate", "design", &design, MAX_VECTOR_LEN)?;
        Ok(self.0.surrogate(&design)?)
    }

    /// The run's effective config (every field, defaults filled in).
    #[wasm_bindgen(unchecked_return_type = "CodesignConfig")]
    pub fn config(&self) -> Result<JsValue, ThrownError> {
        to_js(self.0.config())
    }

    /// The whole run (config and every finished design) as versioned JSON, for `resume`.
    #[wasm_bindgen(js_name = exportJson)]
    pub fn export_json(&self) -> String {
        self.0.export_json()
    }

    /// One CSV row per training episode of every finished design: its index, kind, lengths (mm),
    /// total length, best return, and the episode's return.
    #[wasm_bindgen(js_name = exportCsv)]
    pub fn export_csv(&self) -> String {
        self.0.export_csv()
    }

    /// Everything needed to continue (configuration and every result received) as JSON.
    #[wasm_bindgen(js_name = saveState)]
    pub fn save_state(&self) -> String {
        self.0.save_state()
    }

    /// Continues a run from `saveState()`'s JSON, redoing the population's training (a few
    /// seconds for the default schedule). `json` is a string of at most 64 Mi characters.
    /// Throws on a file of another kind or version.
    pub fn resume(
        #[wasm_bindgen(unchecked_param_type = "string")] json: JsValue,
    ) -> Result<CodesignRun, ThrownError> {
        let json = string("CodesignRun.resume", "json", &json, MAX_JSON_CHARS)?;
        Ok(CodesignRun(run::CodesignRun::resume(&json)?))
    }

    /// `resume` that returns at once: the saved rounds replay inside `train(max)` calls (their
    /// designs reappear round by round in `designs()`) or all at once in the next `nextJobs()`.
    #[wasm_bindgen(js_name = resumeSliced)]
    pub fn resume_sliced(
        #[wasm_bindgen(unchecked_param_type = "string")] json: JsValue,
    ) -> Result<CodesignRun, ThrownError> {
        let json = string("CodesignRun.resumeSliced", "json", &json, MAX_JSON_CHARS)?;
        Ok(CodesignRun(run::CodesignRun::resume_sliced(&json)?))
    }

    /// True while a `resumeSliced` run is still replaying saved rounds.
    pub fn resuming(&self) -> bool {
        self.0.resuming()
    }
}

/// One design's training, in a worker.
#[wasm_bindgen]
pub struct DesignJob(pub(crate) job::DesignJob);

#[wasm_bindgen]
impl DesignJob {
    /// `job` is one object from `CodesignRun.nextJobs()`. Throws on a design outside the box.
    #[wasm_bindgen(constructor)]
    pub fn new(
        #[wasm_bindgen(unchecked_param_type = "JobSpec")] job: JsValue,
    ) -> Result<DesignJob, ThrownError> {
        let kind = get(&job, "kind")?
            .as_string()
            .ok_or_else(|| ThrownError::argument("kind", "`kind` must be a string".into()))?;
        let population = get(&job, "population")?.as_string().ok_or_else(|| {
            ThrownError::argument(
                "population",
                "`population` must be the string nextJobs() gave".into(),
            )
        })?;
        let run = get(&job, "run")?.as_string().ok_or_else(|| {
            ThrownError::argument(
                "run",
                "`run` must be the fingerprint string nextJobs() gave".into(),
            )
        })?;
        let spec = JobSpec {
            run,
            id: get_index(&job, "id")?,
            design: get_numbers(&job, "design")?,
            kind: kind_from(&kind)?,
            seed: get_index(&job, "seed")? as u64,
            episodes: get_index(&job, "episodes")?,
            population,
        };
        Ok(DesignJob(job::DesignJob::new(&spec)?))
    }

    /// The job's id in its run (results are applied in id order).
    pub fn id(&self) -> u32 {
        self.0.id() as u32
    }

    /// Trains up to `steps` environment steps (0.05 s each; an integer in [0, 10000]). Returns
    /// `{steps_done, episodes_done, episode_return, last_return, done}`.
    #[wasm_bindgen(unchecked_return_type = "JobProgress")]
    pub fn advance(&mut self, steps: f64) -> Result<JsValue, ThrownError> {
        let steps = count("DesignJob.advance", "steps", steps, MAX_DEEP_STEPS_PER_CALL)?;
        to_js(&self.0.advance(steps)?)
    }

    /// Whether the job has trained all its episodes and its result can be taken.
    pub fn done(&self) -> bool {
        self.0.done()
    }

    /// `[x0, y0, angle0, x1, y1, angle1, …]`: the 8 segment centres (m) and headings (rad), head
    /// first; y points up.
    pub fn pose(&self) -> Vec<f32> {
        self.0.env().pose()
    }

    /// Full segment lengths (connector + variable part), m, head first, for drawing to scale.
    pub fn lengths(&self) -> Vec<f32> {
        self.0.env().body().links.iter().map(|l| l.length).collect()
    }

    /// Segment width, m.
    pub fn width(&self) -> f32 {
        self.0.env().config().width
    }

    /// The goal, `[x, y]` m.
    pub fn goal(&self) -> Vec<f32> {
        self.0.env().config().goal.to_vec()
    }

    /// `{run, id, seed, returns, transitions: Float32Array}` once every episode has run; throws
    /// before.
    #[wasm_bindgen(unchecked_return_type = "DesignJobResult")]
    pub fn result(&self) -> Result<Object, ThrownError> {
        let r = self.0.result()?;
        let obj = Object::new();
        set(&obj, "run", &JsValue::from_str(&r.run))?;
        set(&obj, "id", &JsValue::from_f64(r.id as f64))?;
        set(&obj, "seed", &JsValue::from_f64(r.seed as f64))?;
        set(&obj, "returns", &to_js(&r.returns)?)?;
        set(&obj, "transitions", &Float32Array::from(r.transitions.as_slice()).into())?;
        Ok(obj)
    }
}
