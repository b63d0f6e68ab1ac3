//! Native benchmark of the deep learners: `cargo run --release --example bench_learners`.
//! Prints one JSON line per figure (`{bench, target, value}`, as `bench/report.mjs` reads them;
//! best of 9 timed runs after a warm-up). The workloads are `snakelab::lab::bench`'s, which
//! `bench/learners.mjs` runs through the wasm package. The peers (SB3 SAC, PyTorch) are measured
//! in the same run by `scripts/bench.sh --peers` (`bench/peer_lines.mjs`), never quoted here.
//!
//! SAC is timed on Swimmer-v5's shapes (8 observations, 2 actions), where the SB3 peers were
//! measured; DQN on CartPole's (4, 2) with CleanRL's (120, 84) network and batch 128.

use std::time::Instant;

use snakelab::lab::bench::{self, Matmul, MlpStep};
use snakelab::nn::gemm::{self, Kernel};

/// Seconds per call of `f`, best of 9 runs of `reps` calls (the machine is shared: the fastest
/// run is the least disturbed).
fn best_of(reps: usize, mut f: impl FnMut()) -> f64 {
    for _ in 0..reps.div_ceil(4).max(1) {
        f();
    }
    (0..9)
        .map(|_| {
            let t = Instant::now();
            for _ in 0..reps {
                f();
            }
            t.elapsed().as_secs_f64() / reps as f64
        })
        .fold(f64::INFINITY, f64::min)
}

fn line(bench: &str, target: &str, value: f64, extra: &str) {
    println!("{{\"bench\":\"{bench}\",\"target\":\"{target}\",\"value\":{value:.2}{extra}}}");
}

fn main() -> snakelab::Result<()> {
    let kernel = format!(",\"kernel\":\"{:?}\"", Kernel::best());
    let mut peak: f64 = 0.0;
    for (m, n, k) in [(256, 64, 64), (256, 256, 256)] {
        let mut mm = Matmul::new(m, n, k, 1);
        let reps = (2e8 / mm.flops()) as usize;
        let ours = mm.flops() * reps as f64
            / best_of(1, || {
                mm.run(reps);
            })
            / 1e9;
        let (a, b) = mm.inputs();
        let mut c = vec![0.0; m * n];
        let theirs = mm.flops()
            / best_of(reps, || unsafe {
                matrixmultiply::sgemm(
                    m,
                    k,
                    n,
                    1.0,
                    a.as_ptr(),
                    k as isize,
                    1,
                    b.as_ptr(),
                    n as isize,
                    1,
                    0.0,
                    c.as_mut_ptr(),
                    n as isize,
                    1,
                )
            })
            / 1e9;
        let same = c.iter().zip(mm.output()).all(|(x, y)| x.to_bits() == y.to_bits());
        peak = peak.max(ours);
        line(&format!("matmul GFLOP/s {m}x{k}·{k}x{n}"), "native", ours, &kernel);
        line(
            &format!("matmul GFLOP/s {m}x{k}·{k}x{n} (matrixmultiply crate, FMA)"),
            "native",
            theirs,
            &format!(",\"same_bits_as_ours\":{same}"),
        );
    }

    for hidden in [[64, 64], [256, 256]] {
        let name = format!("({},{})", hidden[0], hidden[1]);
        let mut sac = bench::sac(8, 2, &hidden, 2)?;
        let flops_before = gemm::flop_count();
        sac.update()?;
        let flops = (gemm::flop_count() - flops_before) as f64;
        let reps = if hidden[0] == 64 { 400 } else { 40 };
        let secs = best_of(reps, || sac.update().expect("update"));
        let gflops = flops / secs / 1e9;
        line(&format!("sac updates/s {name} batch 256"), "native", 1.0 / secs, "");
        line(
            &format!("sac {name} update GFLOP/s"),
            "native",
            gflops,
            &format!(
                ",\"mflop_per_update\":{:.1},\"fraction_of_matmul_peak\":{:.2}",
                flops / 1e6,
                gflops / peak
            ),
        );
        let obs = vec![0.1; 8];
        let latency = best_of(20_000, || {
            std::hint::black_box(sac.greedy_action(std::hint::black_box(&obs)).expect("act"));
        });
        line(
            &format!("sac {name} batch-1 inference µs (lower is better)"),
            "native",
            latency * 1e6,
            "",
        );
    }

    let mut dqn = bench::dqn(4, 2, 3)?;
    let secs = best_of(2_000, || dqn.update().expect("update"));
    line("dqn updates/s (120,84) batch 128", "native", 1.0 / secs, "");

    let mut step = MlpStep::new(4)?;
    let secs = best_of(2_000, || step.step());
    line("mlp 10-64-64-1 fwd+bwd+adam/s batch 256", "native", 1.0 / secs, "");
    Ok(())
}
