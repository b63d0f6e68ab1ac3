//! The crawler, natively: environment steps per second (random joint rates, 50 physics steps
//! each) and SAC training steps per second (an environment step plus learning) with the browser
//! preset (`crawler`: (64, 64), one gradient step per step) and the paper's ((256, 256), gSDE,
//! 8 gradient steps every 8 steps). `bench/crawler.mjs` runs the same workloads through the wasm
//! package. Prints one JSON line per figure.
//!
//! cargo run --release --example bench_crawler

use std::time::Instant;

use snakelab::agent::Mode;
use snakelab::lab::bench::{CrawlerRandom, crawler_lab};

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn rate(n: usize, mut run: impl FnMut(usize) -> snakelab::Result<()>) -> snakelab::Result<f64> {
    let t0 = Instant::now();
    run(n)?;
    Ok(n as f64 / t0.elapsed().as_secs_f64())
}

fn main() -> snakelab::Result<()> {
    let mut env = CrawlerRandom::new(1)?;
    env.run(1000)?;
    let env_rates: Vec<f64> =
        (0..5).map(|_| rate(2000, |n| env.run(n).map(|_| ()))).collect::<Result<_, _>>()?;
    println!(
        "{{\"bench\":\"crawler env steps/s\",\"target\":\"native\",\"value\":{:.0}}}",
        median(env_rates)
    );
    for (preset, n) in [("crawler", 2000), ("paper", 400)] {
        let mut lab = crawler_lab(preset, 1)?;
        let runs: Vec<f64> = (0..3)
            .map(|_| rate(n, |k| lab.advance(k, Mode::Train).map(|_| ())))
            .collect::<Result<_, _>>()?;
        println!(
            "{{\"bench\":\"crawler SAC training steps/s ({preset})\",\"target\":\"native\",\"value\":{:.1}}}",
            median(runs)
        );
    }
    Ok(())
}
