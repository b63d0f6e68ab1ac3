//! Short training runs learn, judged against the untrained policy on the same seed: SAC on
//! Pendulum and DQN on CartPole, each evaluated greedily on the same held-out episodes. (The
//! full runs, SAC reaching −250 within 15,000 steps and DQN a 100-episode mean of 195, are
//! `examples/sac_pendulum.rs` and `examples/dqn_cartpole.rs`.)

use snakelab::agent::Mode;
use snakelab::agent::dqn::DqnConfig;
use snakelab::agent::sac::SacConfig;
use snakelab::lab::deep::{DeepLab, DeepLabConfig, DeepTask};

fn mean(xs: &[f64]) -> f64 {
    xs.iter().sum::<f64>() / xs.len() as f64
}

#[test]
fn sac_learns_to_swing_the_pendulum_up_far_beyond_the_untrained_policy() {
    let config = DeepLabConfig {
        task: DeepTask::Pendulum,
        sac: Some(SacConfig::browser()),
        seed: 0,
        ..DeepLabConfig::default()
    };
    let mut lab = DeepLab::new(config).unwrap();
    let untrained = mean(&lab.evaluate(10, 1_000).unwrap());
    lab.advance(4_000, Mode::Train).unwrap();
    let trained = mean(&lab.evaluate(10, 1_000).unwrap());
    println!("untrained {untrained:.1}, trained {trained:.1}");
    assert!(
        trained > untrained + 400.0 && trained > -700.0,
        "untrained {untrained:.0}, after 4,000 steps {trained:.0}"
    );
}

#[test]
fn dqn_learns_to_balance_the_cart_pole_far_beyond_the_untrained_policy() {
    let dqn = DqnConfig {
        hidden: vec![64, 64],
        total_timesteps: 12_000,
        train_frequency: 64,
        gradient_steps: 32,
        ..DqnConfig::cartpole()
    };
    let config = DeepLabConfig {
        task: DeepTask::Cartpole,
        dqn: Some(dqn),
        seed: 0,
        ..DeepLabConfig::default()
    };
    let mut lab = DeepLab::new(config).unwrap();
    let untrained = mean(&lab.evaluate(10, 1_000).unwrap());
    lab.advance(12_000, Mode::Train).unwrap();
    let trained = mean(&lab.evaluate(10, 1_000).unwrap());
    println!("untrained {untrained:.1}, trained {trained:.1}");
    assert!(
        trained > 5.0 * untrained && trained > 100.0,
        "untrained {untrained:.0}, after 12,000 steps {trained:.0}"
    );
}
