//! Steps to a stable forward gait, natively, per seed: the crawler lab (forward reward) trains
//! with a SAC or CrossQ preset (optionally patched), and after every `every`-th finished training episode
//! the greedy policy's first 100 steps from the start pose are run, as the page's Fig. 4 trace
//! is (`bench/chromium_crawler.mjs`: refreshed after a finished episode, at most every 1.5 s,
//! which at the page's ~310 steps/s is every third 200-step episode). "Stable" = three checks in
//! a row travelling at least 15 m; the run stops there or at `budget` steps. The trace runs on
//! the lab's evaluation environment with the greedy action, so checking does not change the
//! training run. Prints one JSON line per seed (the step the gait was first met or `null`, wall
//! seconds, training steps per second) and a summary with the medians (a failed seed counts as
//! never).
//!
//! `cargo run --profile learning --example crawler_gait -- [seeds=0-9] [budget=15000]
//! [preset=crawler] [json] [every=3]`; `preset` is a SAC preset (`crawler`, `browser`, `paper`)
//! or a CrossQ one after `crossq:` (`crossq:crawler`); `json` overrides that learner's preset
//! fields, e.g. `'{"learning_starts":300}'`.

use std::time::Instant;

use serde::Serialize;
use serde::de::DeserializeOwned;
use snakelab::agent::crossq::CrossQConfig;
use snakelab::agent::sac::SacConfig;
use snakelab::env::crawler::{CrawlerConfig, CrawlerReward};
use snakelab::lab::deep::{Algo, DeepLab, DeepLabConfig, DeepTask};

/// The bench's gait: metres the greedy trace must travel, its length, and the checks in a row.
const GAIT_METRES: f64 = 15.0;
const TRACE_STEPS: usize = 100;
const STREAK: usize = 3;

fn bad(field: &'static str, reason: impl ToString) -> snakelab::Error {
    snakelab::Error::InvalidConfig { field: field.into(), reason: reason.to_string() }
}

/// `0-9` or `0,3,5`.
fn parse_seeds(text: &str) -> snakelab::Result<Vec<u64>> {
    let num = |s: &str| s.trim().parse::<u64>().map_err(|e| bad("seeds", e));
    match text.split_once('-') {
        Some((a, b)) => Ok((num(a)?..=num(b)?).collect()),
        None => text.split(',').map(num).collect(),
    }
}

/// A preset's settings with the JSON patch laid over them.
fn patched<C: Serialize + DeserializeOwned>(preset: C, patch: Option<&str>) -> snakelab::Result<C> {
    let mut config = serde_json::to_value(preset).map_err(|e| bad("preset", e))?;
    if let Some(json) = patch {
        let patch: serde_json::Value = serde_json::from_str(json).map_err(|e| bad("json", e))?;
        let (Some(base), Some(patch)) = (config.as_object_mut(), patch.as_object()) else {
            return Err(bad("json", "must be a JSON object"));
        };
        base.extend(patch.clone());
    }
    serde_json::from_value(config).map_err(|e| bad("json", e))
}

/// The lab a preset names (`crossq:NAME` for CrossQ's, else SAC's), patched, on `seed`.
fn lab_config(preset: &str, patch: Option<&str>, seed: u64) -> snakelab::Result<DeepLabConfig> {
    let crawler = CrawlerConfig { reward: CrawlerReward::Forward, ..CrawlerConfig::default() };
    let base = DeepLabConfig { task: DeepTask::Crawler, crawler, seed, ..DeepLabConfig::default() };
    Ok(match preset.strip_prefix("crossq:") {
        Some(name) => DeepLabConfig {
            algo: Some(Algo::CrossQ),
            crossq: Some(patched(CrossQConfig::preset(name)?, patch)?),
            ..base
        },
        None => DeepLabConfig { sac: Some(patched(SacConfig::preset(preset)?, patch)?), ..base },
    })
}

/// What one seed's run found.
struct Run {
    gait_at: Option<u64>,
    wall_s: f64,
    steps: u64,
}

fn run(config: DeepLabConfig, budget: u64, every: usize) -> snakelab::Result<Run> {
    let mut lab = DeepLab::new(config)?;
    let start = Instant::now();
    let (mut episodes, mut streak) = (0, 0);
    while lab.total_steps() < budget {
        let room = (budget - lab.total_steps()) as usize;
        lab.advance_to_episode_end(room)?;
        if !lab.at_episode_boundary() {
            break;
        }
        episodes += 1;
        if episodes % every != 0 {
            continue;
        }
        let distance = lab.crawler_trace(TRACE_STEPS)?.distance;
        streak = if distance >= GAIT_METRES { streak + 1 } else { 0 };
        if streak == STREAK {
            let wall_s = start.elapsed().as_secs_f64();
            return Ok(Run { gait_at: Some(lab.total_steps()), wall_s, steps: lab.total_steps() });
        }
    }
    Ok(Run { gait_at: None, wall_s: start.elapsed().as_secs_f64(), steps: lab.total_steps() })
}

/// The middle value (the upper one of an even count, as the Chromium bench takes it), as JSON:
/// `null` when that seed never found the gait.
fn median(mut v: Vec<f64>) -> String {
    v.sort_by(f64::total_cmp);
    let m = v[v.len() / 2];
    if m.is_finite() { format!("{m:.1}") } else { "null".into() }
}

fn main() -> snakelab::Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let seeds = parse_seeds(args.first().map_or("0-9", String::as_str))?;
    let budget: u64 =
        args.get(1).map_or(Ok(15_000), |s| s.parse()).map_err(|e| bad("budget", e))?;
    let preset = args.get(2).map_or("crawler", String::as_str);
    let patch = args.get(3).map(String::as_str).filter(|s| !s.is_empty());
    let every: usize = args.get(4).map_or(Ok(3), |s| s.parse()).map_err(|e| bad("every", e))?;
    if seeds.is_empty() || every == 0 {
        return Err(bad("seeds", "give at least one seed and every >= 1"));
    }
    let (mut at, mut secs) = (Vec::new(), Vec::new());
    for &seed in &seeds {
        let r = run(lab_config(preset, patch, seed)?, budget, every)?;
        let rate = r.steps as f64 / r.wall_s;
        let found = r.gait_at.map_or("null".to_string(), |s| s.to_string());
        println!(
            "{{\"seed\":{seed},\"gait_at\":{found},\"wall_s\":{:.1},\"steps_per_s\":{rate:.0}}}",
            r.wall_s
        );
        at.push(r.gait_at.map_or(f64::INFINITY, |s| s as f64));
        secs.push(if r.gait_at.is_some() { r.wall_s } else { f64::INFINITY });
    }
    let failed = at.iter().filter(|s| s.is_infinite()).count();
    println!(
        "{{\"summary\":\"crawler steps to a stable forward gait\",\"preset\":\"{preset}\",\"patch\":{},\"seeds\":{},\"budget\":{budget},\"every\":{every},\"median_steps\":{},\"median_s\":{},\"failed\":{failed}}}",
        serde_json::to_string(args.get(3).map_or("", String::as_str)).unwrap_or_default(),
        seeds.len(),
        median(at),
        median(secs)
    );
    Ok(())
}
