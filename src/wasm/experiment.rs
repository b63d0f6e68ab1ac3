//! `Experiment` for JS: a lab's config on several seeds (and one swept setting) in one wasm
//! instance, the runs one after the other, summarised by the crate's own statistics; and
//! `Experiment.summarizeRuns`, the same summary of runs trained elsewhere (one worker each),
//! from the records every lab facade hands out with `recordsSince`.

use js_sys::{Array, Float64Array, Object, Reflect};
use wasm_bindgen::JsCast;
use wasm_bindgen::prelude::*;

use crate::lab::experiment::{self as core, ExperimentConfig, ExperimentPlan, RecordedRun};
use crate::lab::{Lab, LabKind};
use crate::wasm::deep::DeepLab;
use crate::wasm::error::ThrownError;
use crate::wasm::light_snake::LightSnakeLab;
use crate::wasm::maze::MazeLab;
use crate::wasm::snake_game::SnakeGameLab;
use crate::wasm::{
    MAX_DEEP_STEPS_PER_CALL, MAX_INDEX, MAX_NAME_CHARS, MAX_STEPS_PER_CALL, config_from_js, count,
    is_plain_object, kind_name, numbers, seed, string, to_js,
};

/// Most numbers one run's records may hold (the labs keep at most 100,000 records of at most 5
/// fields).
const MAX_RUN_NUMBERS: u32 = 1 << 20;
/// Most numbers all runs' records together may hold: 128 MB of wasm memory.
const MAX_TOTAL_NUMBERS: usize = 16 << 20;
/// Most fields a record may name.
const MAX_FIELDS: u32 = 64;

#[wasm_bindgen(typescript_custom_section)]
const RECORDS_TS: &str = r#"
/**
 * A lab's records as `recordsSince(from)` hands them out: the learning curve the experiments
 * summarise, `fields.length` numbers per record, records numbered from `first`.
 */
export interface LabRecords {
  fields: string[];
  first: number;
  values: Float64Array;
}

/**
 * One run trained elsewhere, for `Experiment.summarizeRuns`: its setting's index (0 without a
 * sweep), its seed, the learner steps it has taken and its records (`lab.recordsSince(0)`).
 */
export interface RecordedRun extends LabRecords {
  setting: number;
  seed: number;
  steps: number;
}
"#;

/// `recordsSince` on every lab facade: the records [`Lab::records_since`] holds, as the
/// experiments read them.
macro_rules! records_since {
    ($($facade:ident),*) => {$(
        #[wasm_bindgen]
        impl $facade {
            /// The training records numbered `from + 1` and later that are still kept (`from`
            /// an integer in [0, 2^32 - 1]; 0 for all), as `{fields, first, values}`: the
            /// learning curve an experiment summarises (`Experiment.summarizeRuns`),
            /// `fields.length` numbers per record in `values` (a `Float64Array`).
            #[wasm_bindgen(js_name = recordsSince, unchecked_return_type = "LabRecords")]
            pub fn records_since(&self, from: f64) -> Result<JsValue, ThrownError> {
                let method = concat!(stringify!($facade), ".recordsSince");
                let from = count(method, "from", from, MAX_INDEX)?;
                let records = Lab::records_since(&self.0, from);
                Ok(records_object(records.fields, records.first, &records.values).into())
            }
        }
    )*};
}

records_since!(MazeLab, LightSnakeLab, DeepLab, SnakeGameLab);

/// `{fields, first, values}` as a JS object. Setting a plain property on a fresh object cannot
/// fail, so the results of `Reflect::set` are not needed.
fn records_object(fields: &[impl AsRef<str>], first: usize, values: &[f64]) -> Object {
    let out = Object::new();
    let fields: Array = fields.iter().map(|f| JsValue::from_str(f.as_ref())).collect();
    let _ = Reflect::set(&out, &"fields".into(), &fields);
    let _ = Reflect::set(&out, &"first".into(), &JsValue::from_f64(first as f64));
    let _ = Reflect::set(&out, &"values".into(), &Float64Array::from(values));
    out
}

/// Seeds × settings runs of one lab, trained one after the other in this instance.
#[wasm_bindgen]
pub struct Experiment(core::Experiment);

#[wasm_bindgen]
impl Experiment {
    /// `config` is a plain object: `lab` (`"maze"`, `"light-snake"`, `"deep"`, `"snake-game"`),
    /// `config` (the lab's own config, without `seed`), `seeds` (one run per seed), optionally
    /// `sweep: {path, values}` (one setting at 2 to 8 values, every value on every seed),
    /// `metric`, `final_records`, `threshold: {value, goal}`, `resamples`, `permutations`,
    /// `curve_every` and `seed` (of the bootstrap draws); see the Rust `ExperimentConfig`.
    /// Builds every run; throws on a bad config naming its field (`seeds`, `sweep.path`,
    /// `config.learning.learning_rate`, …).
    #[wasm_bindgen(constructor)]
    pub fn new(
        #[wasm_bindgen(unchecked_param_type = "ExperimentConfig")] config: JsValue,
    ) -> Result<Experiment, ThrownError> {
        let config: ExperimentConfig = config_from_js(&config)?;
        Ok(Experiment(core::Experiment::new(config)?))
    }

    /// Trains every run `steps` more learner steps, run after run (each run's steps in one
    /// go: the runs are independent, so the order changes no number; call it in slices to see
    /// them progress together). `steps` is an integer in [0, 1000000], in [0, 10000] for the
    /// deep and Snake labs (whose steps cost milliseconds), and each run takes them.
    pub fn advance(&mut self, steps: f64) -> Result<(), ThrownError> {
        let max = match self.0.config().lab {
            LabKind::Deep | LabKind::SnakeGame => MAX_DEEP_STEPS_PER_CALL,
            LabKind::Maze | LabKind::LightSnake => MAX_STEPS_PER_CALL,
        };
        let steps = count("Experiment.advance", "steps", steps, max)?;
        Ok(self.0.advance(steps)?)
    }

    /// Learner steps every run has taken.
    pub fn steps(&self) -> f64 {
        self.0.steps() as f64
    }

    /// Runs: seeds × settings.
    #[wasm_bindgen(js_name = runCount)]
    pub fn run_count(&self) -> usize {
        self.0.run_count()
    }

    /// The statistics of the runs as they stand: per setting the curve (mean, median, IQM with
    /// their 95 % bootstrap intervals at each record number), each run's initial and final
    /// value and threshold crossing, the initials and finals aggregated, what training changed;
    /// for a sweep every two settings' finals compared (difference, its interval, a permutation
    /// test's p). The same experiment gives the same summary, here, natively and in Python.
    #[wasm_bindgen(unchecked_return_type = "ExperimentSummary")]
    pub fn summary(&self) -> Result<JsValue, ThrownError> {
        to_js(&self.0.summary())
    }

    /// Every kept record of every run as CSV: `setting,value,seed,<record>,<fields…>`.
    #[wasm_bindgen(js_name = historyCsv)]
    pub fn history_csv(&self) -> String {
        self.0.history_csv()
    }

    /// Every run's records as `summarizeRuns` reads them, runs in order.
    #[wasm_bindgen(unchecked_return_type = "RecordedRun[]")]
    pub fn recorded(&self) -> Array {
        self.0
            .recorded()
            .iter()
            .map(|run| {
                let out = records_object(&run.fields, run.first, &run.values);
                for (key, value) in [("setting", run.setting as f64), ("seed", run.seed as f64)] {
                    let _ = Reflect::set(&out, &key.into(), &JsValue::from_f64(value));
                }
                let _ = Reflect::set(&out, &"steps".into(), &JsValue::from_f64(run.steps as f64));
                JsValue::from(out)
            })
            .collect()
    }

    /// Each run of `config` as a process that trains it elsewhere builds it (one worker each),
    /// in the order `summarizeRuns` numbers settings and an `Experiment` holds its runs (setting
    /// by setting, the seeds in order within each): `{setting, value, seed, config}`, `config`
    /// the lab's config with the sweep's setting set to `value` (by the crate, so a partial
    /// config keeps everything else as written) and `seed` set. Throws on a bad config as the
    /// constructor does (`sweep.path` not a setting, `sweep.values` repeated, …).
    #[wasm_bindgen(js_name = runConfigs, unchecked_return_type = "PlannedRun[]")]
    pub fn run_configs(
        #[wasm_bindgen(unchecked_param_type = "ExperimentConfig")] config: JsValue,
    ) -> Result<JsValue, ThrownError> {
        let plan = ExperimentPlan::new(config_from_js(&config)?)?;
        to_js(&plan.runs())
    }

    /// What `summary()` returns for runs of `config` trained elsewhere (one worker each):
    /// `runs` holds one `{setting, seed, steps, fields, first, values}` per seed per setting, in
    /// any order, each with its lab's `recordsSince(0)`. The same records give the same summary
    /// bit for bit; `steps` is the fewest any run has taken. Throws on a bad config as the
    /// constructor does, and on a bad run naming it (`runs[2].seed`: not a seed, or given twice;
    /// `runs[0].fields`: another lab's records; `runs`: a run missing).
    #[wasm_bindgen(js_name = summarizeRuns, unchecked_return_type = "ExperimentSummary")]
    pub fn summarize_runs(
        #[wasm_bindgen(unchecked_param_type = "ExperimentConfig")] config: JsValue,
        #[wasm_bindgen(unchecked_param_type = "RecordedRun[]")] runs: JsValue,
    ) -> Result<JsValue, ThrownError> {
        let runs = recorded_runs(&runs)?;
        let plan = ExperimentPlan::new(config_from_js(&config)?)?;
        to_js(&plan.summarise(&runs)?)
    }
}

/// `runs` read from JS: an array of at most [`core::MAX_RUNS`] plain objects, each field checked.
fn recorded_runs(value: &JsValue) -> Result<Vec<RecordedRun>, ThrownError> {
    const METHOD: &str = "Experiment.summarizeRuns";
    let array = value.dyn_ref::<Array>().ok_or_else(|| {
        ThrownError::argument(
            "runs",
            format!("{METHOD}: `runs` must be an array of runs, got {}", kind_name(value)),
        )
    })?;
    let max = core::MAX_RUNS as u32;
    if array.length() > max {
        return Err(ThrownError::argument(
            "runs",
            format!("{METHOD}: `runs` must hold at most {max} runs, got {}", array.length()),
        ));
    }
    let mut total: usize = 0;
    let mut runs = Vec::with_capacity(array.length() as usize);
    for (i, run) in array.iter().enumerate() {
        let name = |field: &str| format!("runs[{i}].{field}");
        if !is_plain_object(&run) {
            return Err(ThrownError::argument(
                &format!("runs[{i}]"),
                format!("{METHOD}: `runs[{i}]` must be a plain object, got {}", kind_name(&run)),
            ));
        }
        let get = |field: &str| Reflect::get(&run, &field.into()).unwrap_or_default();
        // A number first, so a string is refused as one, not as NaN.
        let number = |field: &str| -> Result<f64, ThrownError> {
            let value = get(field);
            value.as_f64().ok_or_else(|| {
                let at = name(field);
                let got = kind_name(&value);
                ThrownError::argument(&at, format!("{METHOD}: `{at}` must be a number, got {got}"))
            })
        };
        let setting = count(METHOD, &name("setting"), number("setting")?, core::MAX_RUNS as u32)?;
        // Steps are integers JS numbers hold exactly, as seeds are.
        let steps = seed(METHOD, &name("steps"), number("steps")?)?;
        let seed = seed(METHOD, &name("seed"), number("seed")?)?;
        let first = count(METHOD, &name("first"), number("first")?, MAX_INDEX)?;
        let fields_value = get("fields");
        let fields_array = fields_value.dyn_ref::<Array>().ok_or_else(|| {
            ThrownError::argument(
                &name("fields"),
                format!(
                    "{METHOD}: `{}` must be an array of field names, got {}",
                    name("fields"),
                    kind_name(&fields_value)
                ),
            )
        })?;
        if fields_array.length() > MAX_FIELDS {
            return Err(ThrownError::argument(
                &name("fields"),
                format!("{METHOD}: `{}` must name at most {MAX_FIELDS} fields", name("fields")),
            ));
        }
        let fields = fields_array
            .iter()
            .enumerate()
            .map(|(j, f)| string(METHOD, &format!("{}[{j}]", name("fields")), &f, MAX_NAME_CHARS))
            .collect::<Result<Vec<_>, _>>()?;
        let values = numbers(METHOD, &name("values"), &get("values"), MAX_RUN_NUMBERS)?;
        total = total.saturating_add(values.len());
        if total > MAX_TOTAL_NUMBERS {
            return Err(ThrownError::argument(
                "runs",
                format!(
                    "{METHOD}: the runs' records must hold at most {MAX_TOTAL_NUMBERS} numbers \
                     together"
                ),
            ));
        }
        runs.push(RecordedRun { setting, seed, steps, fields, first, values });
    }
    Ok(runs)
}
