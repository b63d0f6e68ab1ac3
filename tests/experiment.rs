//! Experiments (`snakelab::lab::experiment`): the statistics equal hand-computed values on small
//! synthetic histories and rliable's on the same per-run numbers; the same experiment gives the
//! same summary on any number of threads; its runs are the labs built on their own; the maze
//! measurably learns (its interval excludes no change); a sweep's two settings are compared; bad
//! input is a typed error.

use serde_json::{Value, json};
use snakelab::agent::Mode;
use snakelab::error::Error;
use snakelab::lab::experiment::{
    Experiment, ExperimentConfig, Goal, RunHistory, Setting, Sweep, Threshold, aggregate, compare,
    final_value, initial_value, reached, stream, summarise,
};
use snakelab::lab::maze::{MazeLab, MazeLabConfig};
use snakelab::lab::{Clock, LabInfo, Records};

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * b.abs().max(1.0)
}

const FIELDS: &[&str] = &["steps", "total_reward"];

/// A run of `steps` records numbered from `first` (total_reward = −steps), after 99 steps.
fn run(setting: usize, seed: u64, first: usize, steps: &[f64]) -> RunHistory {
    let values = steps.iter().flat_map(|&s| [s, -s]).collect();
    RunHistory { setting, seed, steps: 99, records: Records { fields: FIELDS, first, values } }
}

fn synthetic_info() -> LabInfo {
    LabInfo {
        lab: "maze",
        task: "maze",
        clock: Clock { step: "move", seconds_per_step: Some(0.5) },
        record: "episode",
        fields: FIELDS,
        steps_field: "steps",
        config: json!({}),
    }
}

fn one_setting() -> Vec<Setting> {
    vec![Setting { value: None, config: json!({}) }]
}

fn maze(seeds: std::ops::Range<u64>) -> ExperimentConfig {
    ExperimentConfig {
        seeds: seeds.collect(),
        metric: "steps".into(),
        config: json!({"max_steps": 400}),
        ..ExperimentConfig::default()
    }
}

/// The maze with position states (no aliasing) and exploration from ε = 1, as
/// tests/maze_learning.rs learns a shortest route with.
fn learning_maze(seeds: std::ops::Range<u64>) -> ExperimentConfig {
    let config = json!({
        "max_steps": 400,
        "env": {"encoding": "position"},
        "learning": {"learning_rate": 0.2, "epsilon": {"start": 1.0, "decay": 0.9, "min": 0.0}},
    });
    ExperimentConfig { config, ..maze(seeds) }
}

#[test]
fn aggregates_equal_hand_computed_values() {
    let values = [1.0, 2.0, 3.0, 4.0, 100.0, 5.0, 6.0, 7.0];
    let a = aggregate(&values, 500, 9);
    // Sorted 1..7, 100: the mean 128 / 8; the median between 4 and 5; the IQM cuts two from
    // each end: mean of 3, 4, 5, 6.
    assert_eq!((a.runs, a.mean, a.median, a.iqm), (8, 16.0, 4.5, 4.5));
    assert!(a.iqm_interval.low <= a.iqm && a.iqm <= a.iqm_interval.high);
    assert!(a.iqm_interval.low >= 1.0 && a.mean_interval.high <= 100.0);
    assert_eq!(aggregate(&values, 500, 9), a, "seeded: the same stream, the same intervals");
    assert_ne!(aggregate(&values, 500, 10).mean_interval, a.mean_interval);
    let one = aggregate(&[3.5], 100, 0);
    assert_eq!((one.mean_interval.low, one.iqm_interval.high), (3.5, 3.5));
    assert!(aggregate(&[], 100, 0).mean.is_nan());

    assert_eq!(initial_value(&[4.0, 2.0, 9.0], 2), Some(3.0));
    assert_eq!(final_value(&[4.0, 2.0, 9.0], 2), Some(5.5));
    assert_eq!(final_value(&[4.0, 2.0, 9.0], 10), Some(5.0), "fewer records than k: all");
    assert_eq!(final_value(&[], 3), None);

    let at_most = Threshold { value: 6.0, goal: Goal::AtMost };
    let hit = reached(&[10.0, 8.0, 6.0, 4.0], &[10.0, 8.0, 6.0, 4.0], 1, &at_most, Some(0.5));
    let hit = hit.expect("6 is at most 6");
    assert_eq!((hit.record, hit.steps, hit.seconds), (3, Some(24), Some(12.0)));
    let dropped = reached(&[10.0, 5.0], &[10.0, 5.0], 41, &at_most, None).unwrap();
    assert_eq!((dropped.record, dropped.steps), (42, None), "older records dropped: no sum");
    let at_least = Threshold { value: 11.0, goal: Goal::AtLeast };
    assert_eq!(reached(&[10.0, 8.0], &[1.0, 1.0], 1, &at_least, None), None);

    // Two groups of constants: the difference has no spread; the labels' permutations reach
    // |difference| 9 in 2 of the C(6, 3) = 20 splits, so p is near 0.1.
    let c = compare(&[10.0; 3], &[1.0; 3], 2000, 2000, 4);
    assert_eq!((c.difference, c.interval.low, c.interval.high), (9.0, 9.0, 9.0));
    assert!((0.07..0.13).contains(&c.p), "p {}", c.p);
    assert_eq!(compare(&[10.0; 3], &[1.0; 3], 2000, 2000, 4), c);
    assert_eq!(stream(1, &[2, 3]), stream(1, &[2, 3]));
    assert_ne!(stream(1, &[2, 3]), stream(1, &[3, 2]));
}

#[test]
fn a_summary_of_synthetic_histories_equals_hand_computed_values() {
    let config = ExperimentConfig {
        seeds: vec![1, 2, 3],
        metric: "steps".into(),
        final_records: 2,
        threshold: Some(Threshold { value: 6.0, goal: Goal::AtMost }),
        curve_every: 2,
        ..ExperimentConfig::default()
    };
    let runs = [
        run(0, 1, 1, &[10.0, 8.0, 6.0, 4.0]),
        run(0, 2, 1, &[12.0, 9.0, 5.0, 3.0, 2.0]),
        run(0, 3, 1, &[20.0, 10.0, 7.0, 7.0]),
    ];
    let summary = summarise(&config, &synthetic_info(), &one_setting(), &runs);
    assert_eq!((summary.x, summary.steps, summary.metric.as_str()), ("episode", 99, "steps"));
    let s = &summary.settings[0];
    // Every run has episodes 1..=4; every 2nd from the first, and the last.
    assert_eq!(s.curve.x, vec![1, 3, 4]);
    let at = |i: usize| (s.curve.points[i].mean, s.curve.points[i].median);
    assert_eq!(at(0), (14.0, 12.0)); // 10, 12, 20
    assert_eq!(at(1), (6.0, 6.0)); // 6, 5, 7
    assert_eq!(at(2), (14.0 / 3.0, 4.0)); // 4, 3, 7
    assert_eq!(s.curve.points[0].iqm, 14.0, "three runs: the IQM cuts nothing");
    let per_run: Vec<_> =
        s.runs.iter().map(|r| (r.seed, r.records, r.initial, r.final_value)).collect();
    assert_eq!(
        per_run,
        vec![
            (1, 4, Some(9.0), Some(5.0)),
            (2, 5, Some(10.5), Some(2.5)),
            (3, 4, Some(15.0), Some(7.0))
        ]
    );
    let reached: Vec<_> = s.runs.iter().map(|r| r.reached.map(|h| (h.record, h.steps))).collect();
    assert_eq!(reached, vec![Some((3, Some(24))), Some((3, Some(26))), None]);
    assert_eq!(s.runs[0].reached.unwrap().seconds, Some(12.0));
    assert_eq!((s.initials.mean, s.initials.median), (11.5, 10.5));
    assert_eq!((s.finals.mean, s.finals.median), (14.5 / 3.0, 5.0));
    assert!(close(s.learned.difference, 14.5 / 3.0 - 11.5));
    assert!(summary.comparisons.is_empty(), "no sweep, nothing to compare");
}

#[test]
fn a_synthetic_sweep_compares_its_settings_finals() {
    let config = ExperimentConfig {
        seeds: vec![1, 2],
        metric: "steps".into(),
        final_records: 1,
        sweep: Some(Sweep {
            path: "learning.learning_rate".into(),
            values: vec![json!(0.1), json!(0.5)],
        }),
        ..ExperimentConfig::default()
    };
    let settings = vec![
        Setting { value: Some(json!(0.1)), config: json!({}) },
        Setting { value: Some(json!(0.5)), config: json!({}) },
    ];
    let runs = [
        run(0, 1, 1, &[30.0, 20.0]),
        run(0, 2, 1, &[30.0, 24.0]),
        run(1, 1, 1, &[30.0, 10.0]),
        run(1, 2, 1, &[30.0, 12.0]),
    ];
    let summary = summarise(&config, &synthetic_info(), &settings, &runs);
    assert_eq!(summary.sweep.as_deref(), Some("learning.learning_rate"));
    let [c] = summary.comparisons.as_slice() else { panic!("one pair: {:?}", summary.comparisons) };
    assert_eq!((c.a, c.b, &c.a_value, &c.b_value), (0, 1, &json!(0.1), &json!(0.5)));
    // Finals 20, 24 against 10, 12: 22 − 11.
    assert_eq!(c.finals.difference, 11.0);
    // Every resample of {20, 24} and {10, 12} differs by 8 ..= 14.
    assert!(8.0 <= c.finals.interval.low && c.finals.interval.high <= 14.0);
    assert!(c.finals.interval.low < 11.0 && 11.0 < c.finals.interval.high);
    // All four finals relabelled: |difference| ≥ 11 in 2 of C(4, 2) = 6 splits.
    assert!((0.28..0.39).contains(&c.finals.p), "p {}", c.finals.p);
}

#[test]
fn the_same_experiment_gives_the_same_summary_on_any_number_of_threads() {
    let config = ExperimentConfig { seed: 5, ..learning_maze(0..5) };
    let mut summaries = Vec::new();
    for threads in [1, 2, 4] {
        let mut experiment = Experiment::new(config.clone()).unwrap();
        experiment.set_threads(threads);
        experiment.advance(8_000).unwrap();
        experiment.advance(4_000).unwrap();
        let summary = experiment.summary();
        summaries.push((serde_json::to_string(&summary).unwrap(), experiment.history_csv()));
        assert_eq!(summary.steps, 12_000);
    }
    assert!(summaries.iter().all(|s| *s == summaries[0]), "threads change nothing");
    // Another bootstrap seed: the same runs, other intervals.
    let (mut a, mut b) = (
        Experiment::new(config.clone()).unwrap(),
        Experiment::new(ExperimentConfig { seed: 6, ..config }).unwrap(),
    );
    a.advance(12_000).unwrap();
    b.advance(12_000).unwrap();
    assert_eq!(a.history_csv(), b.history_csv(), "the bootstrap seed trains nothing");
    let (sa, sb) = (a.summary(), b.summary());
    assert_eq!(sa.settings[0].finals.mean, sb.settings[0].finals.mean);
    assert_ne!(sa.settings[0].finals.mean_interval, sb.settings[0].finals.mean_interval);
}

#[test]
fn an_eight_seed_maze_experiment_runs_the_labs_built_on_their_own() {
    let config = learning_maze(0..8);
    let mut experiment = Experiment::new(config.clone()).unwrap();
    experiment.advance(5_000).unwrap();
    experiment.advance(15_000).unwrap();
    let lab_config: MazeLabConfig = serde_json::from_value(config.config).unwrap();
    assert_eq!(experiment.run_count(), 8);
    for run in 0..8 {
        let (setting, seed) = experiment.run_id(run).unwrap();
        assert_eq!((setting, seed), (0, run as u64));
        let mut lab = MazeLab::new(MazeLabConfig { seed, ..lab_config.clone() }).unwrap();
        lab.advance(5_000, Mode::Train).unwrap();
        lab.advance(15_000, Mode::Train).unwrap();
        let expected: Vec<u64> = lab
            .history()
            .since(0)
            .flat_map(|e| [e.steps as f64, e.total_reward, e.reached_goal as u8 as f64, e.epsilon])
            .map(f64::to_bits)
            .collect();
        let records = experiment.records(run).unwrap();
        let got: Vec<u64> = records.values.iter().map(|v| v.to_bits()).collect();
        assert_eq!(got, expected, "seed {seed}");
        assert_eq!(records.first, 1);
    }
    let runs: Vec<Vec<f64>> = (0..8).map(|r| experiment.records(r).unwrap().values).collect();
    assert!(runs.iter().skip(1).all(|r| *r != runs[0]), "the seeds give different runs");
    let csv = experiment.history_csv();
    let rows: usize = (0..8).map(|r| experiment.records(r).unwrap().len()).sum();
    assert_eq!(csv.lines().count(), rows + 1);
    assert_eq!(
        csv.lines().next(),
        Some("setting,value,seed,episode,steps,total_reward,reached_goal,epsilon")
    );
    let first = experiment.records(0).unwrap();
    let row = first.row(0).unwrap();
    assert_eq!(
        csv.lines().nth(1),
        Some(format!("0,,0,1,{},{},{},{}", row[0], row[1], row[2], row[3]).as_str())
    );
}

#[test]
fn the_maze_learns_beyond_the_bootstrap_interval_of_no_change() {
    // The same seeds' first 20 episodes (the untrained start: a table of zeros, ε from 1)
    // against their last 20 after 30,000 steps.
    let config = ExperimentConfig {
        final_records: 20,
        threshold: Some(Threshold { value: 40.0, goal: Goal::AtMost }),
        ..learning_maze(10..18)
    };
    let mut experiment = Experiment::new(config).unwrap();
    experiment.advance(30_000).unwrap();
    let summary = experiment.summary();
    let s = &summary.settings[0];
    assert!(s.runs.iter().all(|r| r.records >= 40), "{:?}", s.runs);
    let learned = &s.learned;
    assert!(
        learned.interval.high < 0.0,
        "final − initial steps per episode: {} in [{}, {}]; finals {:?}, initials {:?}",
        learned.difference,
        learned.interval.low,
        learned.interval.high,
        s.finals,
        s.initials
    );
    assert!(learned.p < 0.01, "p {}", learned.p);
    assert!(s.runs.iter().all(|r| r.reached.is_some()), "every seed reaches 40 steps");
}

#[test]
fn a_learning_rate_sweep_reports_a_difference_with_its_interval_and_p() {
    // α 0.05 (the paper's) against 0.5 on the learning maze: after 12,000 steps the slow learner
    // still wanders (steps per episode near the 400-step limit), the fast one has found shorter
    // routes.
    let sweep =
        Sweep { path: "learning.learning_rate".into(), values: vec![json!(0.05), json!(0.5)] };
    let config = ExperimentConfig { sweep: Some(sweep), final_records: 20, ..learning_maze(0..6) };
    let mut experiment = Experiment::new(config).unwrap();
    assert_eq!(experiment.run_count(), 12);
    experiment.advance(12_000).unwrap();
    for (run, rate) in [(0, 0.05), (6, 0.5)] {
        let config = &experiment.lab(run).unwrap().info().config;
        assert_eq!(config["learning"]["learning_rate"], json!(rate));
        assert_eq!(config["learning"]["epsilon"]["start"], json!(1.0), "the rest as given");
        assert_eq!(config["max_steps"], json!(400));
    }
    let summary = experiment.summary();
    let [c] = summary.comparisons.as_slice() else { panic!("{:?}", summary.comparisons) };
    assert_eq!((&c.a_value, &c.b_value), (&json!(0.05), &json!(0.5)));
    let finals = |s: usize| -> Vec<f64> {
        summary.settings[s].runs.iter().map(|r| r.final_value.unwrap()).collect()
    };
    let mean = |v: Vec<f64>| v.iter().sum::<f64>() / v.len() as f64;
    let c = &c.finals;
    assert!(close(c.difference, mean(finals(0)) - mean(finals(1))));
    assert!(c.interval.low <= c.difference && c.difference <= c.interval.high);
    assert!(
        c.interval.low > 0.0 && c.p < 0.05,
        "α 0.05 − α 0.5 final steps per episode: {} in [{}, {}], p {}",
        c.difference,
        c.interval.low,
        c.interval.high,
        c.p
    );
    let csv = experiment.history_csv();
    assert!(csv.lines().any(|l| l.starts_with("1,0.5,5,1,")), "setting 1's seed 5 episode 1");
}

fn field(error: Error) -> String {
    match error {
        Error::InvalidConfig { field, .. } => field.to_string(),
        Error::ConfigFormat { path, .. } => path,
        other => format!("{other:?}"),
    }
}

#[test]
fn bad_experiments_are_refused_naming_the_setting() {
    let refused = |config: ExperimentConfig| field(Experiment::new(config).err().expect("refused"));
    let sweep = |path: &str, values: Vec<Value>| Some(Sweep { path: path.into(), values });
    assert_eq!(refused(maze(0..0)), "seeds");
    assert_eq!(refused(ExperimentConfig { seeds: vec![1, 2, 1], ..maze(0..0) }), "seeds");
    assert_eq!(refused(maze(0..65)), "seeds", "65 runs");
    let many = ExperimentConfig {
        sweep: sweep("learning.learning_rate", vec![json!(0.1), json!(0.2), json!(0.3)]),
        ..maze(0..22)
    };
    assert_eq!(refused(many), "seeds", "22 seeds x 3 values = 66 runs");
    let unknown = ExperimentConfig {
        sweep: sweep("learning.rate", vec![json!(0.1), json!(0.2)]),
        ..maze(0..2)
    };
    let error = Experiment::new(unknown).err().unwrap();
    assert!(error.to_string().contains("learning_rate"), "lists the known settings: {error}");
    assert_eq!(field(error), "sweep.path");
    let into_a_number =
        ExperimentConfig { sweep: sweep("max_steps.x", vec![json!(1), json!(2)]), ..maze(0..2) };
    assert_eq!(refused(into_a_number), "sweep.path");
    assert_eq!(
        refused(ExperimentConfig { sweep: sweep("seed", vec![json!(1), json!(2)]), ..maze(0..2) }),
        "sweep.path"
    );
    assert_eq!(
        refused(ExperimentConfig { sweep: sweep("max_steps", vec![json!(100)]), ..maze(0..2) }),
        "sweep.values"
    );
    assert_eq!(
        refused(ExperimentConfig {
            sweep: sweep("max_steps", vec![json!(9), json!(9)]),
            ..maze(0..2)
        }),
        "sweep.values"
    );
    let wrong_type = ExperimentConfig {
        sweep: sweep("max_steps", vec![json!(100), json!("many")]),
        ..maze(0..2)
    };
    assert_eq!(refused(wrong_type), "config.max_steps");
    assert_eq!(refused(ExperimentConfig { metric: "speed".into(), ..maze(0..2) }), "metric");
    assert_eq!(refused(ExperimentConfig { config: json!([1]), ..maze(0..2) }), "config");
    assert_eq!(
        refused(ExperimentConfig { config: json!({"seed": 3}), ..maze(0..2) }),
        "config.seed"
    );
    assert_eq!(refused(ExperimentConfig { resamples: 0, ..maze(0..2) }), "resamples");
    assert_eq!(refused(ExperimentConfig { permutations: 100_001, ..maze(0..2) }), "permutations");
    assert_eq!(refused(ExperimentConfig { final_records: 0, ..maze(0..2) }), "final_records");
    assert_eq!(refused(ExperimentConfig { curve_every: 0, ..maze(0..2) }), "curve_every");
    let nan = Some(Threshold { value: f64::NAN, goal: Goal::AtLeast });
    assert_eq!(refused(ExperimentConfig { threshold: nan, ..maze(0..2) }), "threshold.value");
    let bad_lab =
        ExperimentConfig { config: json!({"learning": {"learning_rate": 3}}), ..maze(0..2) };
    assert_eq!(refused(bad_lab), "config.learning.learning_rate");
    let tasks = ExperimentConfig {
        lab: snakelab::lab::LabKind::Deep,
        sweep: sweep("task", vec![json!("pendulum"), json!("crawler")]),
        ..maze(0..1)
    };
    assert_eq!(refused(tasks), "sweep.path", "two tasks' records do not aggregate");
    let json_error = Experiment::from_json(r#"{"seeds": [1], "lab": "mace"}"#).err().unwrap();
    assert_eq!(field(json_error), "lab");
    let mut ok = Experiment::new(maze(0..2)).unwrap();
    ok.advance(10).unwrap();
    assert_eq!(ok.steps(), 10);
}

/// The IQM equals rliable's to 1e-12; each interval bound falls inside the range of rliable's
/// bounds over 20 bootstrap seeds (at our resample count), widened by half that range's width
/// on each side: 20 draws span about 90 % of a bound's Monte Carlo spread, so the widening lets
/// a bound as far out as the 20 draws' own range reaches again, while a wrong level (90 %), a
/// wrong quantile rule or an unstratified resample moves a bound by many widths.
#[test]
fn iqm_and_intervals_agree_with_rliable() {
    let text = std::fs::read_to_string("tests/fixtures/rliable/iqm_intervals.json").unwrap();
    let fixture: Value = serde_json::from_str(&text).unwrap();
    let reps = fixture["reps"].as_u64().unwrap() as usize;
    let floats = |v: &Value| -> Vec<f64> {
        v.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect()
    };
    for (i, case) in fixture["cases"].as_array().unwrap().iter().enumerate() {
        let name = case["name"].as_str().unwrap();
        let values = floats(&case["values"]);
        let ours = aggregate(&values, reps, stream(2021, &[i as u64]));
        for (stat, point, interval) in
            [("iqm", ours.iqm, ours.iqm_interval), ("mean", ours.mean, ours.mean_interval)]
        {
            let theirs = &case[stat];
            let expected = theirs["point"].as_f64().unwrap();
            assert!(close(point, expected), "{name} {stat}: {point} vs rliable {expected}");
            let intervals: Vec<Vec<f64>> =
                theirs["intervals"].as_array().unwrap().iter().map(floats).collect();
            for (bound, ours) in [(0, interval.low), (1, interval.high)] {
                let theirs: Vec<f64> = intervals.iter().map(|iv| iv[bound]).collect();
                let lo = theirs.iter().copied().fold(f64::INFINITY, f64::min);
                let hi = theirs.iter().copied().fold(f64::NEG_INFINITY, f64::max);
                let widen = (hi - lo) / 2.0;
                assert!(
                    lo - widen <= ours && ours <= hi + widen,
                    "{name} {stat} bound {bound}: ours {ours}, rliable's over 20 seeds {lo} ..= {hi}"
                );
            }
        }
    }
}
