//! Seeded SAC (plain Gaussian and gSDE) and CrossQ on Pendulum and DQN on CartPole give the same episode
//! returns, losses and final networks, bit for bit, natively and in wasm (whose matrix kernels
//! differ: AVX-512 or AVX natively, simd128 in wasm).

use snakelab::agent::Mode;
use snakelab::agent::crossq::CrossQConfig;
use snakelab::agent::dqn::DqnConfig;
use snakelab::agent::sac::SacConfig;
use snakelab::lab::deep::{Algo, DeepLab, DeepLabConfig, DeepTask};

/// FNV-1a, to fold a whole exported network into one line of the golden file.
fn fnv(text: &str) -> u64 {
    text.bytes().fold(0xcbf2_9ce4_8422_2325, |h, b| (h ^ b as u64).wrapping_mul(0x0100_0000_01b3))
}

pub(super) fn bits32(x: f32) -> String {
    format!("{:08x}", x.to_bits())
}

/// The run as text: each training episode's return, the learner's last losses, greedy actions
/// on fixed observations, and a hash of the exported policy.
pub(super) fn summarize(lab: &mut DeepLab, probes: &[Vec<f32>]) -> String {
    let mut out: Vec<String> = lab
        .history()
        .iter()
        .map(|e| format!("episode {} {} {:016x}", e.episode, e.steps, e.total_reward.to_bits()))
        .collect();
    let s = lab.learner_stats();
    out.push(format!(
        "updates {} loss {} actor_loss {} alpha {} mean_q {}",
        s.updates,
        bits32(s.loss),
        s.actor_loss.map_or("-".into(), bits32),
        s.alpha.map_or("-".into(), bits32),
        bits32(s.mean_q)
    ));
    for obs in probes {
        let action = lab.policy_action(obs).expect("action");
        out.push(format!(
            "action {}",
            action.iter().map(|&a| bits32(a)).collect::<Vec<_>>().join(" ")
        ));
    }
    let policy = lab.export_json();
    out.push(format!("policy {} bytes fnv {:016x}", policy.len(), fnv(&policy)));
    out.join("\n") + "\n"
}

fn sac_run(use_sde: bool, n_step: usize, steps: usize) -> String {
    let sac = SacConfig {
        hidden: vec![64, 64],
        batch_size: 64,
        learning_starts: 100,
        learning_rate: 1e-3,
        use_sde,
        n_step,
        ..SacConfig::default()
    };
    let mut lab = DeepLab::new(DeepLabConfig {
        task: DeepTask::Pendulum,
        sac: Some(sac),
        seed: 3,
        ..DeepLabConfig::default()
    })
    .expect("lab");
    lab.advance(steps, Mode::Train).expect("train");
    summarize(&mut lab, &[vec![1.0, 0.0, 0.0], vec![-1.0, 0.0, 1.5], vec![0.6, 0.8, -4.0]])
}

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test::wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn sac_pendulum_run_matches_golden() {
    super::golden::check(
        "sac_pendulum_seed3.txt",
        include_str!("../fixtures/sac_pendulum_seed3.txt"),
        &sac_run(false, 1, 800),
    );
}

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test::wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn sac_gsde_pendulum_run_matches_golden() {
    super::golden::check(
        "sac_gsde_pendulum_seed3.txt",
        include_str!("../fixtures/sac_gsde_pendulum_seed3.txt"),
        &sac_run(true, 1, 400),
    );
}

/// n-step returns (4 steps; Pendulum's 200-step episodes end by the time limit, so the run
/// stores the shorter horizons each episode flushes).
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test::wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn sac_n_step_pendulum_run_matches_golden() {
    super::golden::check(
        "sac_n_step_pendulum_seed3.txt",
        include_str!("../fixtures/sac_n_step_pendulum_seed3.txt"),
        &sac_run(false, 4, 800),
    );
}

/// CrossQ past its renormalisation warm-up (300 updates of 700), so the run covers both the
/// plain batch norm and the corrected one, the joint forward pass and the delayed actor.
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test::wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn crossq_pendulum_run_matches_golden() {
    let crossq = CrossQConfig {
        actor_hidden: vec![64, 64],
        critic_hidden: vec![128, 128],
        batch_size: 64,
        renorm_warmup: 300,
        ..CrossQConfig::default()
    };
    let mut lab = DeepLab::new(DeepLabConfig {
        task: DeepTask::Pendulum,
        algo: Some(Algo::CrossQ),
        crossq: Some(crossq),
        seed: 3,
        ..DeepLabConfig::default()
    })
    .expect("lab");
    lab.advance(800, Mode::Train).expect("train");
    let actual =
        summarize(&mut lab, &[vec![1.0, 0.0, 0.0], vec![-1.0, 0.0, 1.5], vec![0.6, 0.8, -4.0]]);
    super::golden::check(
        "crossq_pendulum_seed3.txt",
        include_str!("../fixtures/crossq_pendulum_seed3.txt"),
        &actual,
    );
}

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test::wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn dqn_cartpole_run_matches_golden() {
    let dqn = DqnConfig {
        hidden: vec![64, 64],
        batch_size: 32,
        buffer_size: 2_000,
        learning_starts: 200,
        train_frequency: 1,
        target_network_frequency: 100,
        total_timesteps: 3_000,
        learning_rate: 1e-3,
        ..DqnConfig::default()
    };
    let mut lab = DeepLab::new(DeepLabConfig {
        task: DeepTask::Cartpole,
        dqn: Some(dqn),
        seed: 3,
        ..DeepLabConfig::default()
    })
    .expect("lab");
    lab.advance(3_000, Mode::Train).expect("train");
    let actual = summarize(
        &mut lab,
        &[vec![0.0, 0.0, 0.0, 0.0], vec![0.1, -0.3, 0.05, 0.4], vec![-1.0, 0.5, -0.1, -0.8]],
    );
    super::golden::check(
        "dqn_cartpole_seed3.txt",
        include_str!("../fixtures/dqn_cartpole_seed3.txt"),
        &actual,
    );
}
