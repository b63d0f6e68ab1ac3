//! The committed paper-schedule summaries (`docs/results/codesign-paper-schedule/`, written by
//! `examples/codesign_paper_schedule.rs`) are what the code computes: the first initial design of
//! repetition 0, trained again from scratch, reaches its committed max return bit for bit, and
//! the summary's fingerprint is the preset's. About a minute optimised on one core: run it as
//! `cargo test --profile learning --test codesign_paper_schedule` (the test command does); with
//! debug assertions on it is ignored, as `codesign_learning` is.
//!
//! It can fail: a summary edited by hand (another max return, design or fingerprint), or a
//! change to the serpent, SAC or the run's seeding that changes what the schedule trains.

use snakelab::codesign::job::DesignJob;
use snakelab::codesign::run::CodesignRun;
use snakelab::codesign::CodesignConfig;

const SUMMARY: &str = "docs/results/codesign-paper-schedule/seed-0.json";

#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "a minute optimised: cargo test --profile learning --test codesign_paper_schedule"
)]
fn the_first_initial_design_of_repetition_0_trains_to_its_committed_max_return() {
    let text = std::fs::read_to_string(SUMMARY).expect("the committed summary of repetition 0");
    let summary: serde_json::Value = serde_json::from_str(&text).expect("a JSON summary");
    let config = CodesignConfig { seed: 0, ..CodesignConfig::paper_schedule() };
    assert_eq!(summary["fingerprint"].as_str(), Some(config.fingerprint().as_str()));
    assert_eq!(summary["designs"].as_array().map(Vec::len), Some(config.total_designs()));
    let committed = &summary["designs"][0];
    assert_eq!(committed["index"], 0);
    assert_eq!(committed["kind"], "initial");

    let mut run = CodesignRun::new(config).expect("the preset is valid");
    let jobs = run.next_jobs().expect("the first round");
    let spec = jobs.iter().find(|j| j.id == 0).expect("design 0 is in the first round");
    let lengths_mm: Vec<f64> = spec.design.iter().map(|m| m * 1000.0).collect();
    let committed_mm: Vec<f64> = committed["lengths_mm"]
        .as_array()
        .expect("lengths")
        .iter()
        .map(|v| v.as_f64().expect("a length"))
        .collect();
    assert_eq!(lengths_mm, committed_mm, "design 0's lengths");
    let result = DesignJob::new(spec).and_then(DesignJob::run).expect("design 0 trains");
    let max_return = result.returns.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let committed_max = committed["max_return"].as_f64().expect("a max return");
    assert_eq!(max_return.to_bits(), committed_max.to_bits(), "{max_return} vs {committed_max}");
    assert_eq!(committed["steps"].as_u64(), Some(result.transitions.len() as u64 / run.population().buffer().row_len() as u64));
}
