//! The reduced-scale co-design experiment ([3], Fig. 2), natively:
//! `cargo run --release --example codesign -- [SEEDS] [THREADS] [EPISODES] [DESIGNS] [PROPOSERS] [TRUST_MM]`,
//! e.g. `-- 0,1,2 2 60 9`, or `-- 0,1,2 2 60 9 fear 30` for FEAR alone with its swarm kept within
//! ±30 mm of the best finished design (`CodesignConfig::trust_region`).
//!
//! `CODESIGN_CONFIG` (optional) is a JSON `CodesignConfig` object, read as the page reads one
//! (fields left out keep their defaults, a partial `sac` keeps [`CodesignConfig::default_sac`]'s),
//! that replaces the default schedule under the arguments (seed, proposer, episodes, designs and
//! trust region still come from them), to screen a cheaper training, e.g.
//! `CODESIGN_CONFIG='{"sac":{"batch_size":64,"train_freq":2}}'` (BENCHMARKS.md, "Co-design").
//!
//! For every seed it runs the browser default schedule (`CodesignConfig::default()`: 5 initial
//! random designs, then 15, 60 episodes of 200 steps each), or with EPISODES episodes per design
//! and DESIGNS designs after the initial ones, three times: FEAR
//! (surrogate-PSO alternating with uniformly random designs) and the two baselines on the same
//! budget, random search and CMA-ES on the simulated return. It prints one line per design, then:
//! - optimised vs random designs within the FEAR runs (the paper's Fig. 2a): mean max return of
//!   each kind per seed, the difference, and its spread over the seeds;
//! - the top-10 designs pooled over the FEAR runs (Fig. 2c) and Pearson's ρ between their total
//!   length and their within-design length spread (Fig. 2b; the paper's ρ = −0.977);
//! - per proposer, the best design's max return per seed (mean ± sd).

use std::time::Instant;

use snakelab::codesign::run::{CodesignRun, DesignRecord};
use snakelab::codesign::{CodesignConfig, DesignKind, ProposerKind, length_spread, pearson};

fn mean_sd(xs: &[f64]) -> (f64, f64) {
    let n = xs.len() as f64;
    let m = xs.iter().sum::<f64>() / n;
    let var = if xs.len() > 1 {
        xs.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / (n - 1.0)
    } else {
        0.0
    };
    (m, var.sqrt())
}

fn mean_of(records: &[DesignRecord], kind: DesignKind) -> f64 {
    mean_sd(&records.iter().filter(|r| r.kind == kind).map(|r| r.max_return).collect::<Vec<_>>()).0
}

fn main() -> snakelab::Result<()> {
    let args: Vec<String> = std::env::args().collect();
    let seeds: Vec<u64> = args
        .get(1)
        .map_or(vec![0, 1, 2], |s| s.split(',').filter_map(|x| x.parse().ok()).collect());
    let threads: usize = args.get(2).and_then(|t| t.parse().ok()).unwrap_or(2);
    let base: CodesignConfig = match std::env::var("CODESIGN_CONFIG") {
        Ok(json) => CodesignConfig::from_json(&json)?,
        Err(_) => CodesignConfig::default(),
    };
    let episodes: usize = args.get(3).and_then(|t| t.parse().ok()).unwrap_or(base.episodes);
    let designs: usize = args.get(4).and_then(|t| t.parse().ok()).unwrap_or(base.designs);
    let proposers: Vec<ProposerKind> = match args.get(5) {
        Some(list) => list
            .split(',')
            .map(|p| {
                serde_json::from_value(serde_json::Value::String(p.to_string())).map_err(|e| {
                    snakelab::Error::InvalidConfig {
                        field: "proposers".into(),
                        reason: e.to_string(),
                    }
                })
            })
            .collect::<Result<_, _>>()?,
        None => vec![ProposerKind::Fear, ProposerKind::Random, ProposerKind::Cmaes],
    };
    let trust_region: Option<f64> =
        args.get(6).and_then(|t| t.parse::<f64>().ok()).map(|mm| mm / 1000.0);
    println!("config under the arguments: {}", serde_json::to_string(&base).unwrap_or_default());
    let start = Instant::now();
    let mut fear_records: Vec<(u64, DesignRecord)> = Vec::new();
    let mut best: Vec<(ProposerKind, Vec<f64>)> = Vec::new();
    let mut diffs = Vec::new();
    for proposer in proposers {
        let mut bests = Vec::new();
        for &seed in &seeds {
            let t = Instant::now();
            let mut run = CodesignRun::new(CodesignConfig {
                seed,
                proposer,
                episodes,
                designs,
                // FEAR's own setting: the baselines refuse it.
                trust_region: trust_region.filter(|_| proposer == ProposerKind::Fear),
                ..base.clone()
            })?;
            run.run_to_end(threads)?;
            for r in run.designs() {
                let mm: Vec<String> = r.lengths_mm.iter().map(|l| format!("{l:5.1}")).collect();
                let first = r.returns.first().copied().unwrap_or(f64::NAN);
                let last = r.returns.last().copied().unwrap_or(f64::NAN);
                println!(
                    "{proposer:?} seed {seed} design {:2} {:9?} [{}] total {:.3} m  max {:8.1}  first {:8.1}  last {:8.1}",
                    r.index,
                    r.kind,
                    mm.join(" "),
                    r.total_length,
                    r.max_return,
                    first,
                    last
                );
            }
            let records = run.designs();
            let top = records.iter().map(|r| r.max_return).fold(f64::NEG_INFINITY, f64::max);
            bests.push(top);
            if proposer == ProposerKind::Fear {
                let (o, r) =
                    (mean_of(records, DesignKind::Optimised), mean_of(records, DesignKind::Random));
                println!(
                    "FEAR seed {seed}: optimised mean max return {o:.1}, random {r:.1}, difference {:.1}",
                    o - r
                );
                diffs.push((o, r));
                fear_records.extend(records.iter().cloned().map(|r| (seed, r)));
            }
            println!(
                "{proposer:?} seed {seed}: best design max return {top:.1} ({:.0} s)",
                t.elapsed().as_secs_f64()
            );
        }
        best.push((proposer, bests));
    }

    println!("\n== optimised vs random designs (FEAR runs, seeds {seeds:?}) ==");
    let d: Vec<f64> = diffs.iter().map(|(o, r)| o - r).collect();
    let (dm, ds) = mean_sd(&d);
    let (om, os) = mean_sd(&diffs.iter().map(|x| x.0).collect::<Vec<_>>());
    let (rm, rs) = mean_sd(&diffs.iter().map(|x| x.1).collect::<Vec<_>>());
    println!(
        "per-seed mean max return: optimised {om:.1} ± {os:.1}, random {rm:.1} ± {rs:.1}; difference {dm:.1} ± {ds:.1} (sd over seeds; per seed {d:.1?})"
    );
    let pooled = |kind| {
        fear_records
            .iter()
            .filter(|(_, r)| r.kind == kind)
            .map(|(_, r)| r.max_return)
            .collect::<Vec<_>>()
    };
    let (po, ps) = mean_sd(&pooled(DesignKind::Optimised));
    let (pr, prs) = mean_sd(&pooled(DesignKind::Random));
    println!(
        "pooled designs: optimised {po:.1} ± {ps:.1} (n {}), random {pr:.1} ± {prs:.1} (n {})",
        pooled(DesignKind::Optimised).len(),
        pooled(DesignKind::Random).len()
    );

    println!("\n== top-10 designs over the FEAR runs ==");
    let mut top: Vec<&(u64, DesignRecord)> = fear_records.iter().collect();
    top.sort_by(|a, b| b.1.max_return.total_cmp(&a.1.max_return));
    top.truncate(10);
    for (seed, r) in &top {
        let mm: Vec<String> = r.lengths_mm.iter().map(|l| format!("{l:5.1}")).collect();
        println!(
            "seed {seed} design {:2} {:9?} [{}] total {:.3} m spread {:.4} m max {:.1}",
            r.index,
            r.kind,
            mm.join(" "),
            r.total_length,
            length_spread(&r.design),
            r.max_return
        );
    }
    let totals: Vec<f64> = top.iter().map(|(_, r)| r.total_length).collect();
    let spreads: Vec<f64> = top.iter().map(|(_, r)| length_spread(&r.design)).collect();
    println!(
        "Pearson rho(total length, within-design sd) among the top 10: {:.3} (paper: -0.977)",
        pearson(&totals, &spreads)
    );
    let all_t: Vec<f64> = fear_records.iter().map(|(_, r)| r.total_length).collect();
    let all_s: Vec<f64> = fear_records.iter().map(|(_, r)| length_spread(&r.design)).collect();
    println!("the same over all {} FEAR designs: {:.3}", all_t.len(), pearson(&all_t, &all_s));

    println!(
        "\n== best design per run (same budget: 5 + {designs} designs x {episodes} episodes) =="
    );
    for (proposer, bests) in &best {
        let (m, s) = mean_sd(bests);
        println!("{proposer:?}: {m:.1} ± {s:.1} over seeds {bests:.1?}");
    }
    println!("total {:.0} s with {threads} threads", start.elapsed().as_secs_f64());
    Ok(())
}
