//! Native benchmark of the co-design run: `cargo run --release --example bench_codesign`.
//! Prints one JSON line per figure (`{bench, target, value}`, as `bench/report.mjs` reads them):
//! - the world rebuild for a new design (`SerpentEnv::set_design` + `reset`, µs, best of 9);
//! - one design job of the browser default schedule (60 episodes of 200 steps, (64, 64) SAC,
//!   batch 128), seconds;
//! - designs per hour of the default schedule's first 6 designs (3 rounds of 2: population
//!   training included) with 1 thread and with 2, measured one after the other, and their ratio.
//!
//! `bench/codesign.mjs` runs the same job through the wasm package (one job at a time).

use std::time::Instant;

use snakelab::codesign::CodesignConfig;
use snakelab::codesign::job::DesignJob;
use snakelab::codesign::run::CodesignRun;
use snakelab::env::Env;
use snakelab::env::serpent::{SEGMENTS, SerpentConfig, SerpentEnv};

fn line(bench: &str, value: f64, extra: &str) {
    println!("{{\"bench\":\"{bench}\",\"target\":\"native\",\"value\":{value:.2}{extra}}}");
}

fn main() -> snakelab::Result<()> {
    let mut env = SerpentEnv::new(SerpentConfig::default(), &[0.07; SEGMENTS])?;
    let designs =
        [[0.0; SEGMENTS], [0.149; SEGMENTS], [0.03, 0.1, 0.149, 0.0, 0.07, 0.12, 0.01, 0.09]];
    let rebuild = (0..9)
        .map(|_| {
            let t = Instant::now();
            for d in 0..300 {
                env.set_design(&designs[d % 3]).expect("design");
                std::hint::black_box(env.reset(None));
            }
            t.elapsed().as_secs_f64() / 300.0
        })
        .fold(f64::INFINITY, f64::min);
    line("serpent world rebuild µs (lower is better)", rebuild * 1e6, "");

    let config = CodesignConfig::default();
    let mut run = CodesignRun::new(config.clone())?;
    let job = run.next_jobs()?.remove(0);
    let t = Instant::now();
    let result = DesignJob::new(&job)?.run()?;
    let secs = t.elapsed().as_secs_f64();
    let steps = result.returns.len() * config.env.episode_steps;
    line(
        "codesign one design job s (default schedule, lower is better)",
        secs,
        &format!(",\"env_steps\":{steps}"),
    );

    let short = CodesignConfig { initial_designs: 2, designs: 4, ..config };
    let mut per_hour = [0.0; 2];
    for (k, threads) in [1, 2].into_iter().enumerate() {
        let mut run = CodesignRun::new(short.clone())?;
        let t = Instant::now();
        run.run_to_end(threads)?;
        per_hour[k] = run.designs().len() as f64 / t.elapsed().as_secs_f64() * 3600.0;
        line(
            &format!("codesign designs/hour default schedule, {threads} thread(s)"),
            per_hour[k],
            "",
        );
    }
    line("codesign speed-up 2 threads / 1 thread", per_hour[1] / per_hour[0], "");
    Ok(())
}
