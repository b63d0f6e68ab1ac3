//! What an experiment is before any run trains: its checked config, its settings and the
//! record layout every run shares. An [`Experiment`](super::Experiment) builds its runs from a
//! plan; runs trained elsewhere (the page's workers, Ray tasks) are summarised against one
//! ([`ExperimentPlan::summarise`]), by the same [`summarise`] as
//! [`Experiment::summary`](super::Experiment::summary), so the same records give the same
//! summary bit for bit.

use serde::{Deserialize, Serialize};
use serde_json::Value;

use super::summary::{ExperimentSummary, RunHistory, summarise};
use super::{ExperimentConfig, MAX_RUNS, Setting, sweep};
use crate::error::{Error, Result};
use crate::lab::{Lab, LabInfo, Records};

/// An experiment's config checked, with its settings and the runs' shared record layout.
#[derive(Clone, Debug, PartialEq)]
pub struct ExperimentPlan {
    config: ExperimentConfig,
    settings: Vec<Setting>,
    info: LabInfo,
}

impl ExperimentPlan {
    /// Checks `config` and builds one lab per setting (on the first seed) to read the records'
    /// layout; refuses a bad config with the field it is about, as
    /// [`Experiment::new`](super::Experiment::new) does.
    pub fn new(config: ExperimentConfig) -> Result<ExperimentPlan> {
        config.validate()?;
        let settings = settings(&config)?;
        let labs = settings
            .iter()
            .map(|s| config.lab.build(&s.config.to_string(), config.seeds[0]))
            .collect::<Result<Vec<_>>>()
            .map_err(|e| e.within("config"))?;
        let info = shared_info(&config, labs.iter().map(|lab| lab.as_ref()))?;
        Ok(ExperimentPlan { config, settings, info })
    }

    /// The checked config.
    pub fn config(&self) -> &ExperimentConfig {
        &self.config
    }

    /// Its settings: one, or one per sweep value in the sweep's order.
    pub fn settings(&self) -> &[Setting] {
        &self.settings
    }

    /// The first setting's lab info (every run's clock and record layout are alike).
    pub fn info(&self) -> &LabInfo {
        &self.info
    }

    /// Every run as a process that trains it elsewhere builds it (the page's workers), in the
    /// order an [`Experiment`](super::Experiment) holds them: setting by setting, the seeds in
    /// the config's order within each.
    pub fn runs(&self) -> Vec<PlannedRun> {
        let mut runs = Vec::with_capacity(self.settings.len() * self.config.seeds.len());
        for (setting, s) in self.settings.iter().enumerate() {
            for &seed in &self.config.seeds {
                let mut config = s.config.clone();
                // `validate` has checked that the config is an object without a seed.
                if let Value::Object(fields) = &mut config {
                    fields.insert("seed".into(), seed.into());
                }
                runs.push(PlannedRun { setting, value: s.value.clone(), seed, config });
            }
        }
        runs
    }

    /// The config and its parts, for the experiment built from it.
    pub(super) fn into_parts(self) -> (ExperimentConfig, Vec<Setting>, LabInfo) {
        (self.config, self.settings, self.info)
    }

    /// The summary of runs recorded elsewhere: exactly one per seed per setting, in any order,
    /// each with the plan's record fields, records numbered from 1 or later. Equal to what an
    /// [`Experiment`](super::Experiment) of this config reports for the same records, with
    /// `steps` the fewest any run has taken. Refuses (as [`Error::InvalidConfig`] of field
    /// `runs[i].…`) a run of an unknown setting or seed, a run given twice or missing, and
    /// records of other fields, of a partial record, or numbered past `usize`.
    pub fn summarise(&self, runs: &[RecordedRun]) -> Result<ExperimentSummary> {
        let seeds = &self.config.seeds;
        let mut slots: Vec<Option<RunHistory>> = vec![None; self.settings.len() * seeds.len()];
        for (i, run) in runs.iter().enumerate() {
            let at = |field: &str| format!("runs[{i}].{field}");
            if run.setting >= self.settings.len() {
                return Err(Error::config(
                    &at("setting"),
                    format!(
                        "setting {} is not one of the experiment's {}",
                        run.setting,
                        self.settings.len()
                    ),
                ));
            }
            let seed = seeds.iter().position(|&s| s == run.seed).ok_or_else(|| {
                Error::config(
                    &at("seed"),
                    format!("{} is not one of the seeds {seeds:?}", run.seed),
                )
            })?;
            let fields = self.info.fields;
            if run.fields.len() != fields.len()
                || run.fields.iter().zip(fields).any(|(a, b)| a != b)
            {
                return Err(Error::config(
                    &at("fields"),
                    format!(
                        "the records have fields {} but the {} lab's are {}",
                        run.fields.join(", "),
                        self.info.lab,
                        fields.join(", ")
                    ),
                ));
            }
            if run.values.len() % fields.len() != 0 {
                return Err(Error::config(
                    &at("values"),
                    format!(
                        "{} numbers are not whole records of {} fields",
                        run.values.len(),
                        fields.len()
                    ),
                ));
            }
            let count = run.values.len() / fields.len();
            if run.first == 0 || run.first.checked_add(count).is_none() {
                return Err(Error::config(
                    &at("first"),
                    format!("must be 1 or more with {count} records after it, got {}", run.first),
                ));
            }
            let records = Records { fields, first: run.first, values: run.values.clone() };
            let history =
                RunHistory { setting: run.setting, seed: run.seed, steps: run.steps, records };
            if slots[run.setting * seeds.len() + seed].replace(history).is_some() {
                return Err(Error::config(
                    &at("seed"),
                    format!("setting {}'s seed {} is given twice", run.setting, run.seed),
                ));
            }
        }
        let mut ordered = Vec::with_capacity(slots.len());
        for (slot, run) in slots.into_iter().enumerate() {
            let run = run.ok_or_else(|| {
                let (setting, seed) = (slot / seeds.len(), seeds[slot % seeds.len()]);
                Error::config("runs", format!("setting {setting}'s seed {seed} has no run"))
            })?;
            ordered.push(run);
        }
        Ok(summarise(&self.config, &self.info, &self.settings, &ordered))
    }
}

/// One run of a plan, as a process that trains it elsewhere builds it ([`ExperimentPlan::runs`]):
/// the lab config with the sweep's setting set by the experiment, not by the caller.
#[cfg_attr(feature = "ts", derive(specta::Type))]
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PlannedRun {
    /// Its setting's index (0 without a sweep; the sweep value's index with one).
    pub setting: usize,
    /// The sweep's value for it (`None` without a sweep).
    pub value: Option<Value>,
    /// Its seed: one of the experiment's.
    pub seed: u64,
    /// The lab config to build it from: its setting's config with `seed` set to its seed.
    pub config: Value,
}

/// One run's records as a process that trained it elsewhere hands them over: what a lab's
/// [`Lab::records_since`] holds, its fields by name, with the run's setting, seed and steps.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RecordedRun {
    /// Its setting's index (0 without a sweep; the sweep value's index with one).
    pub setting: usize,
    /// Its seed: one of the experiment's.
    pub seed: u64,
    /// Learner steps it has taken.
    pub steps: u64,
    /// The records' field names, as [`LabInfo::fields`].
    pub fields: Vec<String>,
    /// The number of the first record (from 1).
    pub first: usize,
    /// The values record by record, `fields.len()` per record.
    pub values: Vec<f64>,
}

impl RecordedRun {
    /// Run `setting`/`seed`'s `records` after `steps` learner steps.
    pub fn new(setting: usize, seed: u64, steps: u64, records: &Records) -> RecordedRun {
        RecordedRun {
            setting,
            seed,
            steps,
            fields: records.fields.iter().map(|f| f.to_string()).collect(),
            first: records.first,
            values: records.values.clone(),
        }
    }
}

/// The settings `config` describes: its lab config alone, or that config with the swept
/// setting set to each value.
fn settings(config: &ExperimentConfig) -> Result<Vec<Setting>> {
    let Some(sweep) = &config.sweep else {
        return Ok(vec![Setting { value: None, config: config.config.clone() }]);
    };
    let full = config.lab.full_config(&config.config.to_string());
    let full = full.map_err(|e| e.within("config"))?;
    sweep
        .values
        .iter()
        .map(|value| {
            let swept = sweep::set(&config.config, &full, &sweep.path, value)?;
            Ok(Setting { value: Some(value.clone()), config: swept })
        })
        .collect()
}

/// The first lab's info, once every lab gives records of the same fields, and those fields hold
/// the config's metric.
fn shared_info<'a>(
    config: &ExperimentConfig,
    mut labs: impl Iterator<Item = &'a dyn Lab>,
) -> Result<LabInfo> {
    let Some(first) = labs.next() else {
        return Err(Error::config("seeds", format!("an experiment needs 1 to {MAX_RUNS} runs")));
    };
    let info = first.info();
    // A sweep may change the task (the deep lab's `task`), and with it the records.
    if let Some(other) = labs.map(|lab| lab.info()).find(|i| i.fields != info.fields) {
        return Err(Error::config(
            "sweep.path",
            format!(
                "the settings give records of different fields ({} and {}): sweep a setting \
                 of one task",
                info.fields.join(", "),
                other.fields.join(", ")
            ),
        ));
    }
    if !info.fields.contains(&config.metric.as_str()) {
        return Err(Error::config(
            "metric",
            format!(
                "`{}` is not a field of the {} lab's records (they have: {})",
                config.metric,
                info.lab,
                info.fields.join(", ")
            ),
        ));
    }
    Ok(info)
}
