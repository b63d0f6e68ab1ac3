//! SAC on the crawler of [2], printing the greedy policy's 200-step run (return, distance
//! travelled) every 2,000 training steps, and at the end its gait (joint angles over the last
//! steps). `cargo run --release --example crawler -- [preset] [reward] [steps] [seed] [sac-json]`:
//! preset `crawler` (the page's default; the default) or `paper`, reward `forward` (the default) or
//! `paper`, steps default 30,000; `sac-json` overrides SAC fields, e.g. `'{"hidden":[32,32]}'`.

use std::time::Instant;

use snakelab::agent::Mode;
use snakelab::agent::sac::SacConfig;
use snakelab::env::crawler::{CrawlerConfig, CrawlerReward};
use snakelab::lab::deep::{DeepLab, DeepLabConfig, DeepTask};

fn main() -> snakelab::Result<()> {
    let bad_json = |e: serde_json::Error| snakelab::Error::InvalidConfig {
        field: "sac-json".into(),
        reason: e.to_string(),
    };
    let args: Vec<String> = std::env::args().skip(1).collect();
    let preset = args.first().cloned().unwrap_or_else(|| "crawler".into());
    let reward = CrawlerReward::from_name(args.get(1).map_or("forward", String::as_str))?;
    let steps: u64 = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(30_000);
    let seed: u64 = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(0);
    let mut sac = serde_json::to_value(SacConfig::preset(&preset)?).map_err(bad_json)?;
    if let Some(json) = args.get(4) {
        let patch: serde_json::Value = serde_json::from_str(json).map_err(bad_json)?;
        if let (Some(base), Some(patch)) = (sac.as_object_mut(), patch.as_object()) {
            base.extend(patch.clone());
        }
    }
    let sac: SacConfig = serde_json::from_value(sac).map_err(bad_json)?;
    let crawler = CrawlerConfig { reward, ..CrawlerConfig::default() };
    let config = DeepLabConfig {
        task: DeepTask::Crawler,
        sac: Some(sac),
        crawler,
        seed,
        ..DeepLabConfig::default()
    };
    let mut lab = DeepLab::new(config)?;
    let untrained = lab.crawler_trace(200)?;
    println!(
        "{{\"preset\":\"{preset}\",\"reward\":\"{}\",\"seed\":{seed},\"steps\":0,\"greedy_return\":{:.2},\"greedy_distance\":{:.2}}}",
        reward.name(),
        untrained.total_reward,
        untrained.distance
    );
    let start = Instant::now();
    let mut best = (f64::NEG_INFINITY, 0);
    while lab.total_steps() < steps {
        let done = lab.advance(2_000, Mode::Train)?;
        let trace = lab.crawler_trace(200)?;
        if trace.distance > best.0 {
            best = (trace.distance, lab.total_steps());
        }
        let s = lab.learner_stats();
        println!(
            "{{\"steps\":{},\"greedy_return\":{:.2},\"greedy_distance\":{:.2},\"recent_train_mean\":{:.2},\"alpha\":{:.4},\"wall_s\":{:.1}}}",
            lab.total_steps(),
            trace.total_reward,
            trace.distance,
            done.recent_mean.unwrap_or(f64::NAN),
            s.alpha.unwrap_or(0.0),
            start.elapsed().as_secs_f64()
        );
    }
    let trace = lab.crawler_trace(200)?;
    let joints = trace.actions.len() / trace.steps.max(1);
    println!("gait: joint angles (deg) over the last 8 steps");
    for row in trace.angles.chunks(joints).skip(trace.steps.saturating_sub(8)) {
        println!(
            "  {}",
            row.iter().map(|a| format!("{:7.1}", a.to_degrees())).collect::<Vec<_>>().join(" ")
        );
    }
    println!(
        "{{\"result\":\"crawler\",\"preset\":\"{preset}\",\"reward\":\"{}\",\"seed\":{seed},\"steps\":{},\"untrained_distance\":{:.2},\"final_return\":{:.2},\"final_distance\":{:.2},\"best_distance\":{:.2},\"best_at\":{},\"wall_s\":{:.1}}}",
        reward.name(),
        lab.total_steps(),
        untrained.distance,
        trace.total_reward,
        trace.distance,
        best.0,
        best.1,
        start.elapsed().as_secs_f64()
    );
    Ok(())
}
