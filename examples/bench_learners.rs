//! Native benchmark of the deep learners: `cargo run --release --example bench_learners`.
//! Prints one JSON line per figure (best of 5 timed runs after a warm-up). The workloads match
//! `bench/learners.mjs`, which runs them through the wasm package.
//!
//! SAC is timed on Swimmer-v5's shapes (8 observations, 2 actions), where the SB3 peers were
//! measured; DQN on CartPole's (4, 2) with CleanRL's (120, 84) network and batch 128.

use std::time::Instant;

use snakelab::agent::dqn::{Dqn, DqnConfig};
use snakelab::agent::sac::{Sac, SacConfig};
use snakelab::agent::{Agent, Transition};
use snakelab::nn::gemm::{self, Kernel, gemm_with};
use snakelab::nn::{Activation, Adam, Mlp, Tape};
use snakelab::rng::Rng;
use snakelab::space::Space;

/// Seconds per call of `f`, best of 5 runs of `reps` calls.
fn best_of(reps: usize, mut f: impl FnMut()) -> f64 {
    for _ in 0..reps.div_ceil(4).max(1) {
        f();
    }
    (0..5)
        .map(|_| {
            let t = Instant::now();
            for _ in 0..reps {
                f();
            }
            t.elapsed().as_secs_f64() / reps as f64
        })
        .fold(f64::INFINITY, f64::min)
}

fn boxed(n: usize, bound: f32) -> Space {
    Space::Box { low: vec![-bound; n], high: vec![bound; n] }
}

fn filled_sac(hidden: &[usize], seed: u64) -> Sac {
    let config = SacConfig { hidden: hidden.to_vec(), learning_starts: usize::MAX, buffer_size: 100_000, ..SacConfig::default() };
    let mut sac = Sac::new(&boxed(8, 10.0), &boxed(2, 1.0), config, seed).expect("sac");
    let mut rng = Rng::seed(seed);
    let mut obs = vec![0.0; 8];
    let mut next = vec![0.0; 8];
    let mut act = vec![0.0; 2];
    for _ in 0..10_000 {
        rng.fill_normal(&mut obs);
        rng.fill_normal(&mut next);
        act.iter_mut().for_each(|a| *a = rng.uniform_f32(-1.0, 1.0));
        let t = Transition { obs: &obs, action: &act, reward: rng.unit_f64() - 0.5, next_obs: &next, terminated: rng.chance(0.01), truncated: false };
        sac.observe(&t).expect("observe");
    }
    sac
}

fn main() {
    let kernel = Kernel::best();
    println!("{{\"figure\":\"kernel\",\"native\":\"{kernel:?}\"}}");
    let mut rng = Rng::seed(1);
    let mut peak: f64 = 0.0;
    for (m, n, k) in [(256, 64, 64), (256, 256, 256)] {
        let mut a = vec![0.0; m * k];
        let mut b = vec![0.0; k * n];
        rng.fill_normal(&mut a);
        rng.fill_normal(&mut b);
        let mut c = vec![0.0; m * n];
        let flops = 2.0 * (m * n * k) as f64;
        let reps = (2e8 / flops) as usize;
        let ours = flops / best_of(reps, || gemm_with(kernel, m, n, k, &a, false, &b, false, &mut c, false)) / 1e9;
        let ours_bits: Vec<u32> = c.iter().map(|x| x.to_bits()).collect();
        let mut c2 = vec![0.0; m * n];
        let mm = flops
            / best_of(reps, || unsafe {
                matrixmultiply::sgemm(m, k, n, 1.0, a.as_ptr(), k as isize, 1, b.as_ptr(), n as isize, 1, 0.0, c2.as_mut_ptr(), n as isize, 1)
            })
            / 1e9;
        let same = c2.iter().map(|x| x.to_bits()).collect::<Vec<_>>() == ours_bits;
        peak = peak.max(ours);
        println!(
            "{{\"figure\":\"matmul_gflops\",\"shape\":\"{m}x{k}·{k}x{n}\",\"snakelab\":{ours:.1},\"matrixmultiply\":{mm:.1},\"matrixmultiply_same_bits\":{same}}}"
        );
    }

    for hidden in [[64, 64], [256, 256]] {
        let mut sac = filled_sac(&hidden, 2);
        let reps = if hidden[0] == 64 { 400 } else { 40 };
        let flops_before = gemm::flop_count();
        sac.update().expect("update");
        let flops_per_update = (gemm::flop_count() - flops_before) as f64;
        let secs = best_of(reps, || sac.update().expect("update"));
        let sb3 = if hidden[0] == 64 { 107.0 } else { 40.0 };
        println!(
            "{{\"figure\":\"sac_updates_per_s\",\"hidden\":[{},{}],\"batch\":256,\"value\":{:.0},\"sb3_steps_per_s\":{sb3},\"ratio_vs_sb3\":{:.1},\"mflop_per_update\":{:.1},\"gflops_in_update\":{:.1},\"fraction_of_kernel_peak\":{:.2}}}",
            hidden[0],
            hidden[1],
            1.0 / secs,
            1.0 / secs / sb3,
            flops_per_update / 1e6,
            flops_per_update / secs / 1e9,
            flops_per_update / secs / 1e9 / peak
        );
        let obs = vec![0.1; 8];
        let latency = best_of(20_000, || {
            std::hint::black_box(sac.greedy_action(std::hint::black_box(&obs)).expect("act"));
        });
        println!("{{\"figure\":\"inference_us\",\"what\":\"sac actor, batch 1\",\"hidden\":[{},{}],\"value\":{:.2},\"torch_us\":25}}", hidden[0], hidden[1], latency * 1e6);
    }

    let config = DqnConfig { learning_starts: usize::MAX, ..DqnConfig::default() };
    let mut dqn = Dqn::new(&boxed(4, 10.0), &Space::Discrete { n: 2 }, config, 3).expect("dqn");
    let mut obs = vec![0.0; 4];
    let mut next = vec![0.0; 4];
    for i in 0..10_000 {
        rng.fill_normal(&mut obs);
        rng.fill_normal(&mut next);
        let t = Transition { obs: &obs, action: &(i % 2), reward: 1.0, next_obs: &next, terminated: i % 50 == 0, truncated: false };
        dqn.observe(&t).expect("observe");
    }
    let secs = best_of(2_000, || dqn.update().expect("update"));
    println!("{{\"figure\":\"dqn_updates_per_s\",\"hidden\":[120,84],\"batch\":128,\"value\":{:.0}}}", 1.0 / secs);

    // The peers' MLP micro-benchmark: 10→64→64→1, batch 256, forward + backward + Adam.
    let mut net = Mlp::new(&[10, 64, 64, 1], Activation::Relu, &mut rng).expect("mlp");
    let mut adam = Adam::new(net.params().len(), 1e-3);
    let mut x = vec![0.0; 256 * 10];
    rng.fill_normal(&mut x);
    let d_out = vec![1.0 / 256.0; 256];
    let mut grads = vec![0.0; net.params().len()];
    let mut tape = Tape::default();
    let secs = best_of(2_000, || {
        net.forward(&x, 256, &mut tape);
        grads.fill(0.0);
        net.backward(&mut tape, &d_out, Some(&mut grads), None);
        adam.step(net.params_mut(), &grads);
    });
    println!("{{\"figure\":\"mlp_update_per_s\",\"sizes\":[10,64,64,1],\"batch\":256,\"value\":{:.0},\"torch_per_s\":1400}}", 1.0 / secs);
}
