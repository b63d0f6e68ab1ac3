//! The co-design lab's default schedule trained with SAC and with CrossQ, seed by seed, and the
//! two compared (issue 27, item 3: "the co-design default schedule's best design"):
//! `cargo run --release --example codesign_learners -- [SEEDS] [THREADS]`, e.g. `-- 0-9 2`.
//!
//! Every run is [`CodesignConfig::default`] (FEAR: 5 initial random designs, then 15 alternating
//! surrogate-optimised and random ones, 60 episodes of 200 steps each) with `learner` `sac` or
//! `crossq` (CrossQ at [`CodesignConfig::default_crossq`]); the two learners of a seed see the
//! same initial designs. Each finished run writes
//! `docs/results/codesign-learners/LEARNER-seed-SEED.json` (per design its kind, lengths and max
//! return; the best design's; seconds; fingerprint; commit), and a run whose file exists is not
//! run again, so the command resumes where an interruption left it, run by run. At the end it
//! reads every file there and writes `summary.json` beside them and prints a table: per learner
//! the best design's max return over the seeds (mean, median, IQM with 95 % bootstrap
//! intervals), and CrossQ against SAC (difference of means, its interval, permutation p) over
//! the seeds both have.

use std::fs;
use std::path::{Path, PathBuf};
use std::time::Instant;

use serde::{Deserialize, Serialize};
use snakelab::codesign::run::CodesignRun;
use snakelab::codesign::{CodesignConfig, CodesignLearner, DesignKind};
use snakelab::lab::experiment::{Aggregate, Comparison, aggregate, compare};

/// Bootstrap resamples and permutations, as the experiments use.
const RESAMPLES: usize = 10_000;
/// The seed of the intervals' streams.
const STATS_SEED: u64 = 27;

/// One design of a run.
#[derive(Serialize, Deserialize)]
struct DesignSummary {
    index: usize,
    kind: DesignKind,
    lengths_mm: Vec<f64>,
    max_return: f64,
}

/// One finished run's file.
#[derive(Serialize, Deserialize)]
struct RunSummary {
    learner: CodesignLearner,
    seed: u64,
    best_max_return: f64,
    seconds: f64,
    threads: usize,
    fingerprint: String,
    commit: String,
    designs: Vec<DesignSummary>,
}

/// Both learners over the seeds.
#[derive(Serialize)]
struct Summary {
    seeds_sac: Vec<u64>,
    seeds_crossq: Vec<u64>,
    sac: Aggregate,
    crossq: Aggregate,
    /// CrossQ minus SAC over the seeds both have.
    crossq_minus_sac: Comparison,
    /// Seeds where CrossQ's best design beat SAC's, of the seeds both have.
    crossq_wins: usize,
}

fn commit() -> String {
    std::process::Command::new("git")
        .args(["describe", "--always", "--dirty", "--abbrev=40"])
        .output()
        .ok()
        .and_then(|o| String::from_utf8(o.stdout).ok())
        .map(|s| s.trim().to_string())
        .unwrap_or_else(|| "unknown".into())
}

/// `0-9`, `0,3,5` or a mix.
fn parse_seeds(text: &str) -> Result<Vec<u64>, Box<dyn std::error::Error>> {
    let mut seeds = Vec::new();
    for part in text.split(',') {
        match part.split_once('-') {
            Some((a, b)) => seeds.extend(a.parse::<u64>()?..=b.parse::<u64>()?),
            None => seeds.push(part.parse()?),
        }
    }
    Ok(seeds)
}

fn name(learner: CodesignLearner) -> &'static str {
    match learner {
        CodesignLearner::Sac => "sac",
        CodesignLearner::CrossQ => "crossq",
    }
}

fn run_one(
    learner: CodesignLearner,
    seed: u64,
    threads: usize,
    path: &Path,
) -> Result<(), Box<dyn std::error::Error>> {
    let start = Instant::now();
    let mut run = CodesignRun::new(CodesignConfig { seed, learner, ..CodesignConfig::default() })?;
    run.run_to_end(threads)?;
    let designs: Vec<DesignSummary> = run
        .designs()
        .iter()
        .map(|r| DesignSummary {
            index: r.index,
            kind: r.kind,
            lengths_mm: r.lengths_mm.clone(),
            max_return: r.max_return,
        })
        .collect();
    let summary = RunSummary {
        learner,
        seed,
        best_max_return: designs.iter().map(|d| d.max_return).fold(f64::NEG_INFINITY, f64::max),
        seconds: start.elapsed().as_secs_f64(),
        threads,
        fingerprint: run.fingerprint().to_string(),
        commit: commit(),
        designs,
    };
    let tmp = path.with_extension("tmp");
    fs::write(&tmp, serde_json::to_string_pretty(&summary)?)?;
    fs::rename(tmp, path)?;
    println!(
        "{} seed {seed}: best design max return {:.1} ({:.0} s)",
        name(learner),
        summary.best_max_return,
        summary.seconds
    );
    Ok(())
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let seeds = parse_seeds(args.get(1).map_or("0-9", String::as_str))?;
    let threads: usize = args.get(2).map_or(Ok(2), |t| t.parse())?;
    let dir = PathBuf::from("docs/results/codesign-learners");
    fs::create_dir_all(&dir)?;
    let learners = [CodesignLearner::Sac, CodesignLearner::CrossQ];
    let path = |learner, seed| dir.join(format!("{}-seed-{seed}.json", name(learner)));
    // Seed by seed, both learners, so an interrupted command leaves paired seeds behind.
    for &seed in &seeds {
        for learner in learners {
            if !path(learner, seed).exists() {
                run_one(learner, seed, threads, &path(learner, seed))?;
            }
        }
    }

    let mut best: [Vec<(u64, f64)>; 2] = [Vec::new(), Vec::new()];
    for (i, learner) in learners.into_iter().enumerate() {
        for seed in 0..1000 {
            if let Ok(text) = fs::read_to_string(path(learner, seed)) {
                let run: RunSummary = serde_json::from_str(&text)?;
                best[i].push((seed, run.best_max_return));
            }
        }
    }
    let paired: Vec<(f64, f64)> = best[0]
        .iter()
        .filter_map(|&(seed, sac)| {
            best[1].iter().find(|(s, _)| *s == seed).map(|&(_, crossq)| (sac, crossq))
        })
        .collect();
    let values = |i: usize| best[i].iter().map(|(_, v)| *v).collect::<Vec<_>>();
    let (sac_paired, crossq_paired): (Vec<f64>, Vec<f64>) = paired.iter().copied().unzip();
    let summary = Summary {
        seeds_sac: best[0].iter().map(|(s, _)| *s).collect(),
        seeds_crossq: best[1].iter().map(|(s, _)| *s).collect(),
        sac: aggregate(&values(0), RESAMPLES, STATS_SEED),
        crossq: aggregate(&values(1), RESAMPLES, STATS_SEED + 1),
        crossq_minus_sac: compare(&crossq_paired, &sac_paired, RESAMPLES, RESAMPLES, STATS_SEED),
        crossq_wins: paired.iter().filter(|(sac, crossq)| crossq > sac).count(),
    };
    fs::write(dir.join("summary.json"), serde_json::to_string_pretty(&summary)?)?;
    println!(
        "| learner | runs | best design's max return: mean [95 % CI] | median | IQM [95 % CI] |"
    );
    println!("|---|---:|---:|---:|---:|");
    for (label, a) in [("SAC", &summary.sac), ("CrossQ", &summary.crossq)] {
        println!(
            "| {label} | {} | {:.1} [{:.1}, {:.1}] | {:.1} | {:.1} [{:.1}, {:.1}] |",
            a.runs,
            a.mean,
            a.mean_interval.low,
            a.mean_interval.high,
            a.median,
            a.iqm,
            a.iqm_interval.low,
            a.iqm_interval.high
        );
    }
    let c = &summary.crossq_minus_sac;
    println!(
        "CrossQ − SAC over {} seeds both have: {:.1} [{:.1}, {:.1}], p = {:.3}; CrossQ better on {} of them",
        paired.len(),
        c.difference,
        c.interval.low,
        c.interval.high,
        c.p,
        summary.crossq_wins
    );
    Ok(())
}
