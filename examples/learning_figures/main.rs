//! The README's and BENCHMARKS.md's learning figures as n-run figures with 95 % intervals: each
//! figure's single-run protocol (config, budget, greedy evaluation) run on several seeds, every
//! run's learned policy evaluated at checkpoints as the single run was, and the checkpoints
//! summarised by the experiment core (`summarise` over `checkpoint_records`: IQM and seeded
//! stratified bootstrap intervals, first and last evaluations, the first checkpoint reaching
//! the figure's threshold).
//!
//! `cargo run --profile learning --example learning_figures -- FIGURE [SEEDS] [THREADS]`, with
//! FIGURE one of `maze`, `light-snake`, `pendulum`, `snake-dqn`, `crawler`, `crawler-crossq`
//! (the crawler's protocol with CrossQ for SAC), SEEDS as `0-9` or
//! `0,3,5` (default 0-9) and THREADS runs at a time (default 1).
//!
//! Each run builds its lab as the experiment core does (`Lab::from_config_json`, the figure's
//! config with the run's seed) and trains it through the same `Lab::advance` (the crawler: to
//! each episode's end, as its bench does). Runs are independent, so they go in any order on
//! any number of threads with the same numbers. A finished run is kept under
//! `target/learning-figures/FIGURE/seed-S.json` and a restart skips it; when every seed has
//! finished, the summary goes to `docs/results/learning-figures/FIGURE.json` and the figure is
//! printed as "median X, IQM Y [95 % CI a, b] over n runs".

mod figures;

use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

use serde::{Deserialize, Serialize};
use snakelab::lab::experiment::{
    Aggregate, Checkpoint, ExperimentConfig, ExperimentSummary, RunHistory, Setting, aggregate,
    checkpoint_info, checkpoint_records, stream, summarise,
};
use snakelab::{Error, Result};

use figures::{Figure, figure};

/// Bootstrap resamples per interval, and the seed of every draw.
const RESAMPLES: usize = 2000;
const DRAWS_SEED: u64 = 0;

fn bad(field: &str, reason: impl ToString) -> Error {
    Error::InvalidConfig { field: field.into(), reason: reason.to_string() }
}

/// One finished run, as kept under `target/`.
#[derive(Serialize, Deserialize)]
struct RunResult {
    seed: u64,
    checkpoints: Vec<Checkpoint>,
    /// Wall-clock seconds natively (on a shared machine: compare steps, not seconds).
    wall_s: f64,
}

/// `0-9` or `0,3,5`.
fn parse_seeds(text: &str) -> Result<Vec<u64>> {
    let num = |s: &str| s.trim().parse::<u64>().map_err(|e| bad("SEEDS", e));
    match text.split_once('-') {
        Some((a, b)) => Ok((num(a)?..=num(b)?).collect()),
        None => text.split(',').map(num).collect(),
    }
}

fn read_run(path: &Path) -> Option<RunResult> {
    serde_json::from_str(&std::fs::read_to_string(path).ok()?).ok()
}

fn write_json(path: &Path, value: &impl Serialize) -> Result<()> {
    let io = |e: std::io::Error| bad("output", format!("{}: {e}", path.display()));
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir).map_err(io)?;
    }
    let text = serde_json::to_string_pretty(value).map_err(|e| bad("output", e))?;
    std::fs::write(path, text + "\n").map_err(io)
}

/// Runs every seed without a kept result, up to `threads` at a time, keeping each as it ends.
fn run_missing(figure: &Figure, seeds: &[u64], threads: usize, dir: &Path) -> Result<()> {
    let path = |seed: u64| dir.join(format!("seed-{seed}.json"));
    let todo: Vec<u64> = seeds.iter().copied().filter(|&s| read_run(&path(s)).is_none()).collect();
    println!(
        "{}: {} of {} runs kept, {} to run",
        figure.name,
        seeds.len() - todo.len(),
        seeds.len(),
        todo.len()
    );
    let (next, failure) = (AtomicUsize::new(0), Mutex::new(None));
    std::thread::scope(|scope| {
        for _ in 0..threads.clamp(1, todo.len().max(1)) {
            scope.spawn(|| {
                while let Some(&seed) = todo.get(next.fetch_add(1, Ordering::Relaxed)) {
                    let start = Instant::now();
                    let done = (figure.run)(&figure.config, seed).and_then(|checkpoints| {
                        let wall_s = start.elapsed().as_secs_f64();
                        let last = checkpoints.last().map_or(f64::NAN, |c| c.value);
                        println!(
                            "{} seed {seed}: {} checkpoints, last {last}, {wall_s:.1} s",
                            figure.name,
                            checkpoints.len()
                        );
                        write_json(&path(seed), &RunResult { seed, checkpoints, wall_s })
                    });
                    if let Err(e) = done {
                        failure.lock().unwrap_or_else(|p| p.into_inner()).get_or_insert(e);
                    }
                }
            });
        }
    });
    failure.into_inner().unwrap_or_else(|p| p.into_inner()).map_or(Ok(()), Err)
}

/// The summary file: the figure, how it was measured, and the core's statistics.
#[derive(Serialize)]
struct FigureSummary<'a> {
    figure: &'a str,
    command: String,
    single_run: &'a str,
    budget: &'a str,
    evaluation: &'a str,
    goal: &'a str,
    /// Runs whose evaluation reached the threshold within the budget.
    reached: usize,
    /// Over the runs that reached it: records (episodes, trials) and learner steps by then.
    records_to_threshold: Aggregate,
    steps_to_threshold: Aggregate,
    /// Native wall-clock seconds per run (shared machine).
    wall_s: Vec<f64>,
    /// The figure as printed.
    lines: Vec<String>,
    summary: ExperimentSummary,
}

/// "median X, IQM Y [95 % CI a, b] over n runs (mean Z)"; the interval is the IQM's.
fn describe(a: &Aggregate) -> String {
    format!(
        "median {}, IQM {} [95 % CI {}, {}] over {} runs (mean {})",
        round(a.median),
        round(a.iqm),
        round(a.iqm_interval.low),
        round(a.iqm_interval.high),
        a.runs,
        round(a.mean)
    )
}

/// Four significant digits, or the whole number when it has more.
fn round(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let decimals = (3 - x.abs().log10().floor() as i32).max(0) as usize;
    let text = format!("{x:.decimals$}");
    if decimals == 0 { text } else { text.trim_end_matches('0').trim_end_matches('.').to_string() }
}

fn summarise_figure(
    figure: &Figure,
    seeds: &[u64],
    command: String,
    dir: &Path,
) -> Result<FigureSummary<'static>> {
    let runs: Vec<RunResult> = seeds
        .iter()
        .map(|&s| {
            read_run(&dir.join(format!("seed-{s}.json")))
                .ok_or_else(|| bad("SEEDS", format!("seed {s} has no kept result")))
        })
        .collect::<Result<_>>()?;
    let info = checkpoint_info(&figure.lab.build(&figure.config.to_string(), seeds[0])?.info());
    let config = ExperimentConfig {
        lab: figure.lab,
        config: figure.config.clone(),
        seeds: seeds.to_vec(),
        metric: "value".into(),
        final_records: 1,
        threshold: Some(figure.threshold),
        resamples: RESAMPLES,
        // About 20 points on the curve: the summary stays small.
        curve_every: (runs.iter().map(|r| r.checkpoints.len()).min().unwrap_or(1) / 20).max(1),
        seed: DRAWS_SEED,
        ..ExperimentConfig::default()
    };
    let histories = runs
        .iter()
        .map(|r| {
            Ok(RunHistory {
                setting: 0,
                seed: r.seed,
                steps: r.checkpoints.last().map_or(0, |c| c.steps),
                records: checkpoint_records(&r.checkpoints)?,
            })
        })
        .collect::<Result<Vec<_>>>()?;
    let settings = [Setting { value: None, config: figure.config.clone() }];
    let summary = summarise(&config, &info, &settings, &histories);
    let s = &summary.settings[0];
    // The records and steps at each run's first checkpoint reaching the threshold.
    let at: Vec<(f64, f64)> = s
        .runs
        .iter()
        .zip(&runs)
        .filter_map(|(summary, run)| {
            let reached = summary.reached?;
            Some((run.checkpoints[reached.record - 1].records as f64, reached.steps? as f64))
        })
        .collect();
    let records: Vec<f64> = at.iter().map(|a| a.0).collect();
    let steps_at: Vec<f64> = at.iter().map(|a| a.1).collect();
    let records_to_threshold = aggregate(&records, RESAMPLES, stream(DRAWS_SEED, &[6, 0]));
    let steps_to_threshold = aggregate(&steps_at, RESAMPLES, stream(DRAWS_SEED, &[6, 1]));
    let n = runs.len();
    let mut lines = vec![
        format!("{}: {} ({}; {})", figure.name, figure.goal, figure.budget, figure.evaluation),
        format!("  reached by {} of {n} runs", at.len()),
    ];
    if !at.is_empty() {
        lines.push(format!(
            "  records (episodes/trials) to it: {}",
            describe(&records_to_threshold)
        ));
        lines.push(format!("  learner steps to it: {}", describe(&steps_to_threshold)));
        if let Some(dt) = info.clock.seconds_per_step {
            let seconds: Vec<f64> = steps_at.iter().map(|s| s * dt).collect();
            let seconds = aggregate(&seconds, RESAMPLES, stream(DRAWS_SEED, &[6, 2]));
            lines.push(format!("  simulated seconds to it: {}", describe(&seconds)));
        }
    }
    lines.push(format!("  first evaluation: {}", describe(&s.initials)));
    lines.push(format!("  last evaluation: {}", describe(&s.finals)));
    lines.push(format!(
        "  last - first: {} [95 % CI {}, {}], permutation p {}",
        round(s.learned.difference),
        round(s.learned.interval.low),
        round(s.learned.interval.high),
        round(s.learned.p)
    ));
    Ok(FigureSummary {
        figure: figure.name,
        command,
        single_run: figure.single_run,
        budget: figure.budget,
        evaluation: figure.evaluation,
        goal: figure.goal,
        reached: at.len(),
        records_to_threshold,
        steps_to_threshold,
        wall_s: runs.iter().map(|r| (r.wall_s * 10.0).round() / 10.0).collect(),
        lines,
        summary,
    })
}

fn main() -> Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let Some(name) = args.first() else {
        return Err(bad(
            "FIGURE",
            "give a figure: maze, light-snake, pendulum, snake-dqn, crawler or crawler-crossq",
        ));
    };
    let figure = figure(name)?;
    let seeds_text = args.get(1).map_or("0-9", String::as_str);
    let seeds = parse_seeds(seeds_text)?;
    let threads: usize = args.get(2).map_or(Ok(1), |t| t.parse()).map_err(|e| bad("THREADS", e))?;
    if seeds.is_empty() {
        return Err(bad("SEEDS", "give at least one seed"));
    }
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let dir = root.join("target/learning-figures").join(figure.name);
    run_missing(&figure, &seeds, threads, &dir)?;
    let command = format!(
        "cargo run --profile learning --example learning_figures -- {} {seeds_text}",
        figure.name
    );
    let out = summarise_figure(&figure, &seeds, command, &dir)?;
    for line in &out.lines {
        println!("{line}");
    }
    let path = root.join("docs/results/learning-figures").join(format!("{}.json", figure.name));
    write_json(&path, &out)?;
    println!("summary: {}", path.display());
    Ok(())
}
