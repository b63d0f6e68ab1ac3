//! The co-design paper's Figure 2 ([3]) from the committed repetitions of the paper schedule
//! (`examples/codesign_paper_schedule.rs`): `cargo run --release --example codesign_figures`.
//!
//! Reads `docs/results/codesign-paper-schedule/seed-*.json` and writes, beside them:
//! - `fig2a.svg`: max return of the optimised and the random designs (after the 5 initial ones)
//!   per repetition, with their means;
//! - `fig2b.svg`: total length against within-design length sd among the top 10 designs;
//! - `fig2c.svg`: the top 10 designs drawn to scale, head purple;
//!
//! and `www/tasks/codesign/paper-schedule-results.json`, which the co-design lab's "paper
//! schedule results" view loads (no retraining), with the numbers: per repetition and pooled,
//! the optimised − random difference of mean max returns with its 95 % stratified bootstrap
//! interval and a permutation test's p (labels shuffled within each repetition); ρ of Fig. 2b
//! with its permutation p; the top 10; and the investigation's figures (how far each proposal
//! lies from the designs trained before it, how many of its lengths sit on the box's bounds, and
//! how the surrogate's value of a design at its proposal ranks against the return it then
//! reached).
//!
//! Every random draw is seeded, so the same summaries give the same figures.

mod svg;

use std::fs;
use std::path::Path;

use serde::{Deserialize, Serialize};
use snakelab::codesign::length_spread;
use snakelab::rng::Rng;
use snakelab::stats::{
    Interval, correlation_p, mean, pearson, permutation_p, pooled_difference, sample_sd,
    stratified_bootstrap,
};

const DIR: &str = "docs/results/codesign-paper-schedule";
const FIGURES: &str = "www/tasks/codesign/paper-schedule-results.json";
const RESAMPLES: usize = 10_000;
const PERMUTATIONS: usize = 10_000;
/// The box's upper bound, mm (`MAX_VARIABLE_LENGTH`).
const MAX_MM: f64 = 149.0;

/// One design of a summary (the fields the figures read).
#[derive(Clone, Debug, Deserialize, Serialize)]
pub struct Design {
    pub index: usize,
    pub kind: String,
    pub lengths_mm: Vec<f64>,
    pub total_length_m: f64,
    pub max_return: f64,
    pub final10_mean_return: f64,
    pub steps: usize,
    pub surrogate_at_proposal: f64,
}

#[derive(Deserialize)]
struct Summary {
    seed: u64,
    fingerprint: String,
    commit: String,
    seconds: f64,
    designs: Vec<Design>,
}

/// Optimised against random designs within one group of repetitions.
#[derive(Serialize)]
pub struct Comparison {
    pub n_optimised: usize,
    pub n_random: usize,
    pub optimised_mean: f64,
    pub optimised_sd: f64,
    pub random_mean: f64,
    pub random_sd: f64,
    /// Optimised mean − random mean.
    pub difference: f64,
    pub difference_ci95: Interval,
    pub permutation_p: f64,
}

#[derive(Serialize)]
pub struct Repetition {
    pub seed: u64,
    pub fingerprint: String,
    pub commit: String,
    pub minutes: f64,
    pub comparison: Comparison,
    pub designs: Vec<Design>,
}

#[derive(Serialize)]
pub struct Top {
    pub seed: u64,
    #[serde(flatten)]
    pub design: Design,
    pub spread_mm: f64,
}

/// What item 4 of the investigation measures, per kind of proposal.
#[derive(Serialize)]
struct Proposals {
    kind: String,
    n: usize,
    /// Mean Euclidean distance (mm, over the 8 lengths) to the nearest design trained before.
    nearest_trained_mm: f64,
    /// Share of the lengths at 0 or 149 mm (within 0.5 mm).
    on_bounds: f64,
    /// Mean surrogate value at proposal.
    surrogate_mean: f64,
}

#[derive(Serialize)]
struct Investigation {
    proposals: Vec<Proposals>,
    /// Pearson ρ of surrogate value at proposal against the max return then reached, over the
    /// designs after the initial ones, per repetition.
    surrogate_vs_return_rho: Vec<f64>,
    /// Pearson ρ of the optimised designs' returns against their distance from trained designs.
    distance_vs_return_rho: f64,
}

#[derive(Serialize)]
struct Figures {
    preset: &'static str,
    repetitions: Vec<Repetition>,
    pooled: Comparison,
    top10: Vec<Top>,
    rho_top10: f64,
    rho_top10_p: f64,
    rho_all: f64,
    investigation: Investigation,
}

fn returns_of(designs: &[Design], kind: &str) -> Vec<f64> {
    designs.iter().filter(|d| d.kind == kind).map(|d| d.max_return).collect()
}

fn compare(groups: &[(Vec<f64>, Vec<f64>)], rng: &mut Rng) -> Comparison {
    let pairs: Vec<(&[f64], &[f64])> =
        groups.iter().map(|(a, b)| (a.as_slice(), b.as_slice())).collect();
    let strata: Vec<&[f64]> = pairs.iter().flat_map(|(a, b)| [*a, *b]).collect();
    let ci = stratified_bootstrap(
        &strata,
        |s| {
            let split: Vec<(&[f64], &[f64])> =
                s.chunks_exact(2).map(|c| (c[0].as_slice(), c[1].as_slice())).collect();
            pooled_difference(&split)
        },
        RESAMPLES,
        0.95,
        rng,
    );
    let o: Vec<f64> = groups.iter().flat_map(|g| g.0.iter().copied()).collect();
    let r: Vec<f64> = groups.iter().flat_map(|g| g.1.iter().copied()).collect();
    Comparison {
        n_optimised: o.len(),
        n_random: r.len(),
        optimised_mean: mean(&o),
        optimised_sd: sample_sd(&o),
        random_mean: mean(&r),
        random_sd: sample_sd(&r),
        difference: pooled_difference(&pairs),
        difference_ci95: ci,
        permutation_p: permutation_p(&pairs, PERMUTATIONS, rng),
    }
}

fn distance_mm(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum::<f64>().sqrt()
}

fn investigate(reps: &[Repetition]) -> Investigation {
    let mut proposals = Vec::new();
    let mut optimised_pairs = (Vec::new(), Vec::new());
    for kind in ["optimised", "random"] {
        let (mut nearest, mut bounds, mut lengths, mut surrogate) =
            (Vec::new(), 0usize, 0, Vec::new());
        for rep in reps {
            for (i, d) in rep.designs.iter().enumerate().filter(|(_, d)| d.kind == kind) {
                let near = rep.designs[..i]
                    .iter()
                    .map(|e| distance_mm(&d.lengths_mm, &e.lengths_mm))
                    .fold(f64::INFINITY, f64::min);
                nearest.push(near);
                if kind == "optimised" {
                    optimised_pairs.0.push(near);
                    optimised_pairs.1.push(d.max_return);
                }
                bounds +=
                    d.lengths_mm.iter().filter(|&&l| !(0.5..=MAX_MM - 0.5).contains(&l)).count();
                lengths += d.lengths_mm.len();
                surrogate.push(d.surrogate_at_proposal);
            }
        }
        proposals.push(Proposals {
            kind: kind.into(),
            n: nearest.len(),
            nearest_trained_mm: mean(&nearest),
            on_bounds: bounds as f64 / lengths.max(1) as f64,
            surrogate_mean: mean(&surrogate),
        });
    }
    let surrogate_vs_return_rho = reps
        .iter()
        .map(|rep| {
            let later: Vec<&Design> = rep.designs.iter().filter(|d| d.kind != "initial").collect();
            let s: Vec<f64> = later.iter().map(|d| d.surrogate_at_proposal).collect();
            let r: Vec<f64> = later.iter().map(|d| d.max_return).collect();
            pearson(&s, &r)
        })
        .collect();
    Investigation {
        proposals,
        surrogate_vs_return_rho,
        distance_vs_return_rho: pearson(&optimised_pairs.0, &optimised_pairs.1),
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut summaries: Vec<Summary> = Vec::new();
    for entry in fs::read_dir(DIR)? {
        let path = entry?.path();
        let name = path.file_name().and_then(|n| n.to_str()).unwrap_or_default();
        if name.starts_with("seed-") && name.ends_with(".json") {
            summaries.push(serde_json::from_str(&fs::read_to_string(&path)?)?);
        }
    }
    summaries.sort_by_key(|s| s.seed);
    if summaries.is_empty() {
        return Err(format!("no repetition summaries in {DIR}").into());
    }
    let mut rng = Rng::seed(2026);
    let mut groups = Vec::new();
    let repetitions: Vec<Repetition> = summaries
        .into_iter()
        .map(|s| {
            let group = (returns_of(&s.designs, "optimised"), returns_of(&s.designs, "random"));
            let comparison = compare(std::slice::from_ref(&group), &mut rng);
            groups.push(group);
            Repetition {
                seed: s.seed,
                fingerprint: s.fingerprint,
                commit: s.commit,
                minutes: s.seconds / 60.0,
                comparison,
                designs: s.designs,
            }
        })
        .collect();
    let pooled = compare(&groups, &mut rng);
    let mut all: Vec<Top> = repetitions
        .iter()
        .flat_map(|rep| {
            rep.designs.iter().map(|d| Top {
                seed: rep.seed,
                spread_mm: length_spread(&d.lengths_mm),
                design: d.clone(),
            })
        })
        .collect();
    let rho_all = pearson(
        &all.iter().map(|t| t.design.total_length_m).collect::<Vec<_>>(),
        &all.iter().map(|t| t.spread_mm).collect::<Vec<_>>(),
    );
    all.sort_by(|a, b| {
        b.design.max_return.total_cmp(&a.design.max_return).then(a.seed.cmp(&b.seed))
    });
    all.truncate(10);
    let totals: Vec<f64> = all.iter().map(|t| t.design.total_length_m).collect();
    let spreads: Vec<f64> = all.iter().map(|t| t.spread_mm).collect();
    let figures = Figures {
        preset: "paper-schedule",
        rho_top10: pearson(&totals, &spreads),
        rho_top10_p: correlation_p(&totals, &spreads, PERMUTATIONS, &mut rng),
        rho_all,
        investigation: investigate(&repetitions),
        top10: all,
        pooled,
        repetitions,
    };
    let dir = Path::new(DIR);
    fs::write(dir.join("fig2a.svg"), svg::fig2a(&figures.repetitions))?;
    fs::write(dir.join("fig2b.svg"), svg::fig2b(&figures.top10, figures.rho_top10))?;
    fs::write(dir.join("fig2c.svg"), svg::fig2c(&figures.top10))?;
    fs::write(FIGURES, serde_json::to_string(&figures)?)?;
    print_report(&figures);
    Ok(())
}

fn print_report(f: &Figures) {
    println!("| repetition | optimised (n) | random (n) | difference [95 % CI] | p | minutes |");
    println!("|---|---|---|---|---|---|");
    let row = |label: String, c: &Comparison, minutes: String| {
        println!(
            "| {label} | {:.1} ± {:.1} ({}) | {:.1} ± {:.1} ({}) | {:.1} [{:.1}, {:.1}] | {:.3} | {minutes} |",
            c.optimised_mean,
            c.optimised_sd,
            c.n_optimised,
            c.random_mean,
            c.random_sd,
            c.n_random,
            c.difference,
            c.difference_ci95.low,
            c.difference_ci95.high,
            c.permutation_p
        )
    };
    for rep in &f.repetitions {
        row(format!("seed {}", rep.seed), &rep.comparison, format!("{:.1}", rep.minutes));
    }
    row("pooled".into(), &f.pooled, String::new());
    println!(
        "\nrho(total length, within-design sd) among the top 10: {:.3} (permutation p {:.3}; paper -0.977); over all designs {:.3}",
        f.rho_top10, f.rho_top10_p, f.rho_all
    );
    println!("\n| rank | seed | design | kind | lengths (mm) | total (m) | sd (mm) | max return |");
    println!("|---|---|---|---|---|---|---|---|");
    for (k, t) in f.top10.iter().enumerate() {
        let mm: Vec<String> = t.design.lengths_mm.iter().map(|l| format!("{l:.0}")).collect();
        println!(
            "| {} | {} | {} | {} | {} | {:.3} | {:.1} | {:.1} |",
            k + 1,
            t.seed,
            t.design.index,
            t.design.kind,
            mm.join(", "),
            t.design.total_length_m,
            t.spread_mm,
            t.design.max_return
        );
    }
    let inv = &f.investigation;
    for p in &inv.proposals {
        println!(
            "{} designs (n {}): nearest trained design {:.1} mm away on average, {:.0} % of lengths on the box's bounds, mean surrogate value {:.2}",
            p.kind,
            p.n,
            p.nearest_trained_mm,
            p.on_bounds * 100.0,
            p.surrogate_mean
        );
    }
    println!(
        "surrogate at proposal vs max return reached (designs after the initial ones), rho per repetition: {:.2?}",
        inv.surrogate_vs_return_rho
    );
    println!(
        "optimised designs: rho(distance from trained designs, max return) {:.2}",
        inv.distance_vs_return_rho
    );
}
