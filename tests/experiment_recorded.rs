//! Runs trained elsewhere (the page's workers, Ray tasks) summarised from their records
//! (`ExperimentPlan::summarise`): the same records give the summary `Experiment::summary` gives,
//! bit for bit, in any order; bad runs are refused naming the run and field. Also the golden
//! summary every other path (npm, Python, Ray) checks its own against:
//! `tests/fixtures/experiment/` (`SNAKELAB_BLESS=1` rewrites it, see `tests/bless`).

#[path = "bless/mod.rs"]
mod bless;

use serde_json::json;
use snakelab::error::Error;
use snakelab::lab::LabKind;
use snakelab::lab::experiment::{
    Experiment, ExperimentConfig, ExperimentPlan, Goal, RecordedRun, Sweep, Threshold,
};

/// The experiment every path runs (`tests/fixtures/experiment/config.json`: the maze, three
/// seeds, a learning-rate sweep of two values, a threshold) and the steps of its `advance` calls.
fn shared() -> (ExperimentConfig, Vec<usize>) {
    let text = std::fs::read_to_string("tests/fixtures/experiment/config.json").expect("config");
    let fixture: serde_json::Value = serde_json::from_str(&text).expect("JSON");
    let config = ExperimentConfig::from_json(&fixture["experiment"].to_string()).expect("reads");
    let steps = serde_json::from_value(fixture["advance"].clone()).expect("advance: steps");
    (config, steps)
}

fn swept() -> ExperimentConfig {
    ExperimentConfig {
        seeds: vec![3, 1, 2],
        metric: "steps".into(),
        config: json!({"max_steps": 200}),
        sweep: Some(Sweep {
            path: "learning.learning_rate".into(),
            values: vec![json!(0.05), json!(0.5)],
        }),
        threshold: Some(Threshold { value: 50.0, goal: Goal::AtMost }),
        final_records: 3,
        resamples: 300,
        permutations: 300,
        ..ExperimentConfig::default()
    }
}

#[test]
fn recorded_runs_in_any_order_give_the_experiments_summary_bit_for_bit() {
    let mut experiment = Experiment::new(swept()).unwrap();
    experiment.advance(3_000).unwrap();
    let expected = serde_json::to_string(&experiment.summary()).unwrap();
    let mut runs = experiment.recorded();
    assert_eq!(runs.len(), 6);
    runs.reverse();
    runs.swap(1, 4);
    let plan = ExperimentPlan::new(swept()).unwrap();
    let got = serde_json::to_string(&plan.summarise(&runs).unwrap()).unwrap();
    assert_eq!(got, expected);
    // One run fewer steps: the summary says the fewest.
    runs[2].steps = 1_000;
    assert_eq!(plan.summarise(&runs).unwrap().steps, 1_000);
    // Other records, another summary: the records are what it is computed from.
    runs[2].values[0] += 1.0;
    let other = serde_json::to_string(&plan.summarise(&runs).unwrap()).unwrap();
    assert_ne!(other, expected);
}

/// The page's way: each run built from its planned config (the sweep's value set by the crate,
/// the seed in the config), trained on its own, then summarised: the experiment's summary. The
/// shared experiment, whose two learning rates end apart (`max_steps` 400 is not reached by
/// every run), so the comparison is about something.
#[test]
fn runs_built_from_the_planned_configs_give_the_experiments_summary() {
    let (config, advance) = shared();
    let mut experiment = Experiment::new(config.clone()).unwrap();
    for &steps in &advance {
        experiment.advance(steps).unwrap();
    }
    let plan = ExperimentPlan::new(config.clone()).unwrap();
    let planned = plan.runs();
    let order: Vec<(usize, u64)> = planned.iter().map(|r| (r.setting, r.seed)).collect();
    let ids: Vec<_> = (0..experiment.run_count()).map(|i| experiment.run_id(i).unwrap()).collect();
    assert_eq!(order, ids, "the plan's runs are the experiment's, in its order");
    let mut recorded = Vec::new();
    for run in &planned {
        assert_eq!(run.config["learning"]["learning_rate"], *run.value.as_ref().unwrap());
        assert_eq!(run.config["max_steps"], json!(400), "the caller's config is kept");
        assert_eq!(run.config["env"]["encoding"], json!("position"), "the caller's config is kept");
        assert_eq!(run.config["seed"], json!(run.seed));
        // Built as the page builds a run: from the config alone, its seed in it.
        let mut lab = LabKind::Maze.build(&run.config.to_string(), run.seed).unwrap();
        for &steps in &advance {
            lab.advance(steps).unwrap();
        }
        let steps = u64::try_from(advance.iter().sum::<usize>()).unwrap();
        recorded.push(RecordedRun::new(run.setting, run.seed, steps, &lab.records_since(0)));
    }
    let summary = plan.summarise(&recorded).unwrap();
    let got = serde_json::to_string(&summary).unwrap();
    assert_eq!(got, serde_json::to_string(&experiment.summary()).unwrap());
    // Settings swapped, the comparison's sign flips: the values are where the runs say.
    let comparison = &summary.comparisons[0];
    assert_ne!(comparison.finals.difference, 0.0, "two learning rates, one final value");
    let swapped: Vec<RecordedRun> =
        recorded.iter().cloned().map(|r| RecordedRun { setting: 1 - r.setting, ..r }).collect();
    let flipped = &plan.summarise(&swapped).unwrap().comparisons[0];
    assert_eq!(flipped.finals.difference, -comparison.finals.difference);
    // A path that is no setting is refused by the plan, naming it.
    let bad = Sweep { path: "learning.rate".into(), values: vec![json!(0.1), json!(0.2)] };
    let bad = ExperimentConfig { sweep: Some(bad), ..config };
    assert_eq!(field(ExperimentPlan::new(bad).err().unwrap()), "sweep.path");
}

fn field(error: Error) -> String {
    match error {
        Error::InvalidConfig { field, .. } => field,
        other => format!("{other:?}"),
    }
}

#[test]
fn bad_recorded_runs_are_refused_naming_the_run_and_field() {
    let mut experiment = Experiment::new(swept()).unwrap();
    experiment.advance(500).unwrap();
    let plan = ExperimentPlan::new(swept()).unwrap();
    let runs = experiment.recorded();
    let refused = |change: &dyn Fn(&mut Vec<RecordedRun>)| {
        let mut runs = runs.clone();
        change(&mut runs);
        field(plan.summarise(&runs).expect_err("refused"))
    };
    assert_eq!(refused(&|r| r[1].setting = 2), "runs[1].setting");
    assert_eq!(refused(&|r| r[4].seed = 9), "runs[4].seed");
    assert_eq!(refused(&|r| r[3].seed = r[4].seed), "runs[4].seed", "setting 1's seed twice");
    assert_eq!(refused(&|r| r[0].fields.swap(0, 1)), "runs[0].fields");
    assert_eq!(refused(&|r| r[0].fields.pop().map(drop).unwrap_or(())), "runs[0].fields");
    assert_eq!(refused(&|r| r[5].values.push(1.0)), "runs[5].values");
    assert_eq!(refused(&|r| r[2].first = 0), "runs[2].first");
    assert_eq!(refused(&|r| r[2].first = usize::MAX), "runs[2].first");
    assert_eq!(refused(&|r| drop(r.pop())), "runs", "a missing run");
    // The plan refuses what the experiment refuses.
    let bad = ExperimentConfig { metric: "speed".into(), ..swept() };
    assert_eq!(field(ExperimentPlan::new(bad).err().unwrap()), "metric");
    let bad = ExperimentConfig { config: json!({"learning": {"discount": 3}}), ..swept() };
    assert_eq!(field(ExperimentPlan::new(bad).err().unwrap()), "config.learning.discount");
}

/// The shared experiment's summary and history, as the npm, Python and Ray tests compare theirs
/// with: the same numbers on every path, not a re-blessable expectation of any one.
#[test]
fn the_shared_experiment_gives_the_golden_summary_and_history() {
    let (config, advance) = shared();
    let mut experiment = Experiment::new(config.clone()).unwrap();
    for steps in advance {
        experiment.advance(steps).unwrap();
    }
    let summary = serde_json::to_string_pretty(&experiment.summary()).unwrap() + "\n";
    let csv = experiment.history_csv();
    let dir = std::path::Path::new("tests/fixtures/experiment");
    let files = [(dir.join("summary.json"), summary), (dir.join("history.csv"), csv)];
    if bless::blessing() {
        bless::write_and_fail(&files);
    }
    for (path, got) in &files {
        let expected = std::fs::read_to_string(path).expect("the golden (SNAKELAB_BLESS=1)");
        assert!(got == &expected, "{} differs from this run's", path.display());
    }
    let plan = ExperimentPlan::new(config).unwrap();
    let again = serde_json::to_string_pretty(&plan.summarise(&experiment.recorded()).unwrap());
    assert_eq!(again.unwrap() + "\n", files[0].1, "the plan's summary of the same records");
}
