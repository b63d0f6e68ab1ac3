//! One repetition of the co-design paper's schedule ([3], Fig. 2) natively, to the end, with its
//! summary written for the figures (`examples/codesign_figures.rs`):
//! `cargo run --release --example codesign_paper_schedule -- SEED [THREADS] [LEARNER]`.
//!
//! The run is [`CodesignConfig::paper_schedule`] with `seed` SEED: 5 initial random designs, then
//! 55 alternating surrogate-optimised and random ones, 300 episodes of 200 steps each, the page's
//! (64, 64) SAC, or with LEARNER `crossq` the co-design CrossQ
//! ([`CodesignConfig::default_crossq`]). It writes
//! `docs/results/codesign-paper-schedule/seed-SEED.json` (CrossQ's runs into
//! `docs/results/codesign-paper-schedule-crossq/`): per design its
//! index, kind, lengths (mm), max return (the paper's score), the mean of its last 10 episodes,
//! its steps, and the surrogate's value of it when it was proposed (the population critics' view
//! before the design trained: what item 4 of the investigation compares with the outcome); with
//! the config, its fingerprint, the commit the binary was built from and the wall clock.
//!
//! Long runs survive interruption: after every round the run's saved state (every result so far,
//! hundreds of MB late in a run) goes to `target/codesign-paper-schedule/seed-SEED.state.json`,
//! and starting the same command again resumes from it (the population's training is replayed,
//! so the resumed run is the one that was interrupted, bit for bit). The result does not depend
//! on THREADS (default 2).

use std::fs;
use std::path::{Path, PathBuf};
use std::time::Instant;

use serde::{Deserialize, Serialize};
use snakelab::codesign::run::{CodesignRun, run_jobs};
use snakelab::codesign::{CodesignConfig, CodesignLearner, DesignKind};

/// What the figures read of one design.
#[derive(Serialize)]
struct DesignSummary {
    index: usize,
    kind: DesignKind,
    lengths_mm: Vec<f64>,
    total_length_m: f64,
    max_return: f64,
    final10_mean_return: f64,
    steps: usize,
    surrogate_at_proposal: f64,
}

/// What is known of a design before it finishes, kept beside the checkpoint.
#[derive(Clone, Default, Serialize, Deserialize)]
struct Extra {
    /// `(id, surrogate value when proposed)`.
    surrogate: Vec<(usize, f64)>,
    /// `(id, environment steps trained)`.
    steps: Vec<(usize, usize)>,
    /// Seconds spent before the last interruption.
    seconds: f64,
}

/// A repetition's summary file.
#[derive(Serialize)]
struct RepetitionSummary<'a> {
    task: &'static str,
    version: u32,
    preset: &'static str,
    seed: u64,
    fingerprint: &'a str,
    commit: String,
    threads: usize,
    seconds: f64,
    config: &'a CodesignConfig,
    designs: Vec<DesignSummary>,
}

fn commit() -> String {
    // The binary's own commit: the build script-less way is to ask git at run time, and the
    // summary says "-dirty" when the tree had uncommitted changes.
    std::process::Command::new("git")
        .args(["describe", "--always", "--dirty", "--abbrev=40"])
        .output()
        .ok()
        .and_then(|o| String::from_utf8(o.stdout).ok())
        .map(|s| s.trim().to_string())
        .unwrap_or_else(|| "unknown".into())
}

fn write_whole(path: &Path, text: &str) -> std::io::Result<()> {
    let tmp = path.with_extension("tmp");
    fs::write(&tmp, text)?;
    fs::rename(tmp, path)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let seed: u64 = args.get(1).ok_or("usage: codesign_paper_schedule SEED [THREADS]")?.parse()?;
    let threads: usize = args.get(2).map_or(Ok(2), |t| t.parse())?;
    let (learner, preset) = match args.get(3).map(String::as_str) {
        None | Some("sac") => (CodesignLearner::Sac, "paper-schedule"),
        Some("crossq") => (CodesignLearner::CrossQ, "paper-schedule-crossq"),
        Some(other) => return Err(format!("LEARNER is sac or crossq, not {other:?}").into()),
    };
    let config = CodesignConfig { seed, learner, ..CodesignConfig::paper_schedule() };
    let work = PathBuf::from("target").join(format!("codesign-{preset}"));
    fs::create_dir_all(&work)?;
    let state_path = work.join(format!("seed-{seed}.state.json"));
    let extra_path = work.join(format!("seed-{seed}.extra.json"));
    let out_dir = PathBuf::from("docs/results").join(format!("codesign-{preset}"));
    fs::create_dir_all(&out_dir)?;

    let (mut run, mut extra) = match fs::read_to_string(&state_path) {
        Ok(saved) => {
            let run = CodesignRun::resume(&saved)?;
            if run.config() != &config {
                return Err(format!(
                    "{} holds another run (fingerprint {}, this one {}): remove it to start again",
                    state_path.display(),
                    run.fingerprint(),
                    config.fingerprint()
                )
                .into());
            }
            let extra: Extra = serde_json::from_str(&fs::read_to_string(&extra_path)?)?;
            println!("resumed seed {seed} with {} designs done", run.designs().len());
            (run, extra)
        }
        Err(_) => (CodesignRun::new(config.clone())?, Extra::default()),
    };
    let start = Instant::now();
    loop {
        let jobs = run.next_jobs()?;
        if jobs.is_empty() {
            break;
        }
        for job in &jobs {
            if !extra.surrogate.iter().any(|(id, _)| *id == job.id) {
                let value = run.surrogate(&job.design)?;
                extra.surrogate.push((job.id, value));
            }
        }
        let width = run.population().buffer().row_len();
        for result in run_jobs(&jobs, threads)? {
            extra.steps.push((result.id, result.transitions.len() / width));
            run.submit(result)?;
        }
        let seconds = extra.seconds + start.elapsed().as_secs_f64();
        write_whole(&state_path, &run.save_state())?;
        write_whole(&extra_path, &serde_json::to_string(&Extra { seconds, ..extra.clone() })?)?;
        let last = run.designs().last().map_or(f64::NAN, |r| r.max_return);
        println!(
            "seed {seed}: {} of {} designs done, last max return {last:.1}, {seconds:.0} s",
            run.designs().len(),
            run.config().total_designs()
        );
    }
    run.train(usize::MAX)?;
    let lookup = |pairs: &[(usize, f64)], id| {
        pairs.iter().find(|(i, _)| *i == id).map_or(f64::NAN, |(_, v)| *v)
    };
    let designs = run
        .designs()
        .iter()
        .map(|r| {
            let tail = &r.returns[r.returns.len().saturating_sub(10)..];
            DesignSummary {
                index: r.index,
                kind: r.kind,
                lengths_mm: r.lengths_mm.clone(),
                total_length_m: r.total_length,
                max_return: r.max_return,
                final10_mean_return: tail.iter().sum::<f64>() / tail.len().max(1) as f64,
                steps: extra.steps.iter().find(|(i, _)| *i == r.index).map_or(0, |(_, s)| *s),
                surrogate_at_proposal: lookup(&extra.surrogate, r.index),
            }
        })
        .collect();
    let seconds = extra.seconds + start.elapsed().as_secs_f64();
    let summary = RepetitionSummary {
        task: "serpent-codesign-summary",
        version: 1,
        preset,
        seed,
        fingerprint: run.fingerprint(),
        commit: commit(),
        threads,
        seconds,
        config: run.config(),
        designs,
    };
    let out = out_dir.join(format!("seed-{seed}.json"));
    write_whole(&out, &serde_json::to_string_pretty(&summary)?)?;
    println!("seed {seed}: wrote {} ({seconds:.0} s)", out.display());
    Ok(())
}
