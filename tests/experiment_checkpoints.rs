//! Checkpoint evaluations through the experiment's statistics
//! (`snakelab::lab::experiment::checkpoint_records`): on small synthetic runs the summary's
//! curve, first and last evaluations and threshold crossings (checkpoint, steps, simulated
//! seconds) equal hand-computed values; checkpoints that go back or a value that is not finite
//! are refused, naming the checkpoint.

use serde_json::json;
use snakelab::error::Error;
use snakelab::lab::experiment::{
    CHECKPOINT_FIELDS, Checkpoint, ExperimentConfig, Goal, RunHistory, Setting, Threshold,
    checkpoint_info, checkpoint_records, summarise,
};
use snakelab::lab::{Clock, LabInfo};

fn pendulum_info() -> LabInfo {
    LabInfo {
        lab: "deep",
        task: "pendulum",
        clock: Clock { step: "step", seconds_per_step: Some(0.05) },
        record: "episode",
        fields: &["steps", "total_reward", "terminated", "end_step"],
        steps_field: "steps",
        config: json!({}),
    }
}

/// Checkpoints at 0, 1000, 2000, 3000 steps (5 records per 1000 steps) with these values.
fn checkpoints(values: [f64; 4]) -> Vec<Checkpoint> {
    let at = |i: usize| Checkpoint { steps: 1000 * i as u64, records: 5 * i, value: values[i] };
    (0..4).map(at).collect()
}

#[test]
fn checkpoint_evaluations_summarise_to_hand_computed_values() {
    let a = checkpoints([-1400.0, -900.0, -240.0, -150.0]);
    let records = checkpoint_records(&a).unwrap();
    assert_eq!((records.fields, records.first, records.len()), (CHECKPOINT_FIELDS, 1, 4));
    assert_eq!(records.column("steps").unwrap(), vec![0.0, 1000.0, 1000.0, 1000.0]);
    assert_eq!(records.column("records").unwrap(), vec![0.0, 5.0, 10.0, 15.0]);

    let runs: Vec<RunHistory> = [
        (1, a),
        (2, checkpoints([-1300.0, -1000.0, -600.0, -200.0])),
        (3, checkpoints([-1200.0, -1100.0, -1000.0, -900.0])),
    ]
    .into_iter()
    .map(|(seed, c)| RunHistory {
        setting: 0,
        seed,
        steps: 3000,
        records: checkpoint_records(&c).unwrap(),
    })
    .collect();
    let config = ExperimentConfig {
        seeds: vec![1, 2, 3],
        metric: "value".into(),
        final_records: 1,
        threshold: Some(Threshold { value: -250.0, goal: Goal::AtLeast }),
        ..ExperimentConfig::default()
    };
    let info = checkpoint_info(&pendulum_info());
    assert_eq!((info.task, info.clock.seconds_per_step), ("pendulum", Some(0.05)));
    let settings = [Setting { value: None, config: json!({}) }];
    let summary = summarise(&config, &info, &settings, &runs);
    assert_eq!(summary.x, "checkpoint");
    let s = &summary.settings[0];
    assert_eq!(s.curve.x, vec![1, 2, 3, 4]);
    // At the third checkpoint: −240, −600, −1000.
    assert_eq!((s.curve.points[2].mean, s.curve.points[2].median), (-1840.0 / 3.0, -600.0));
    // First and last evaluations: the untrained and the trained policy.
    assert_eq!((s.initials.mean, s.initials.median), (-1300.0, -1300.0));
    assert_eq!((s.finals.mean, s.finals.median), (-1250.0 / 3.0, -200.0));
    // Run 1 reaches −250 at its third checkpoint (2000 steps = 100 s at 0.05 s a step), run 2
    // at its fourth (3000 steps), run 3 never.
    let reached: Vec<_> =
        s.runs.iter().map(|r| r.reached.map(|h| (h.record, h.steps, h.seconds))).collect();
    assert_eq!(
        reached,
        vec![Some((3, Some(2000), Some(100.0))), Some((4, Some(3000), Some(150.0))), None]
    );
}

#[test]
fn checkpoints_that_go_back_or_are_not_finite_are_refused() {
    let field = |c: &[Checkpoint]| match checkpoint_records(c) {
        Err(Error::InvalidConfig { field, .. }) => field,
        other => panic!("refused with the checkpoint named, got {other:?}"),
    };
    let mut back = checkpoints([1.0, 2.0, 3.0, 4.0]);
    back[2].steps = 500;
    assert_eq!(field(&back), "checkpoints[2]");
    let mut fewer = checkpoints([1.0, 2.0, 3.0, 4.0]);
    fewer[3].records = 1;
    assert_eq!(field(&fewer), "checkpoints[3]");
    assert_eq!(field(&checkpoints([1.0, f64::NAN, 3.0, 4.0])), "checkpoints[1]");
    assert!(checkpoint_records(&[]).unwrap().is_empty());
}
