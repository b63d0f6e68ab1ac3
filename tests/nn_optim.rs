//! Adam takes PyTorch's steps (checked against an f64 re-implementation of `torch.optim.Adam`),
//! Polyak averaging blends as SB3's `polyak_update`, and DQN's ε follows CleanRL's linear
//! schedule.

use snakelab::agent::dqn::DqnConfig;
use snakelab::nn::{Adam, polyak};

#[test]
fn adam_matches_pytorchs_update_rule_over_many_steps() {
    let (lr, b1, b2, eps) = (1e-2f64, 0.9f64, 0.999f64, 1e-8f64);
    let mut params = vec![0.5f32, -1.0, 2.0, 0.0];
    let mut reference: Vec<f64> = params.iter().map(|&p| p as f64).collect();
    let (mut m, mut v) = (vec![0.0f64; 4], vec![0.0f64; 4]);
    let mut adam = Adam::new(4, lr as f32);
    for t in 1..=50 {
        // Gradient of Σ (p − target)², a smooth bowl, evaluated at the f32 parameters.
        let target = [1.0f32, 0.0, -1.0, 3.0];
        let grads: Vec<f32> = params.iter().zip(target).map(|(p, c)| 2.0 * (p - c)).collect();
        adam.step(&mut params, &grads);
        for i in 0..4 {
            let g = grads[i] as f64;
            m[i] = b1 * m[i] + (1.0 - b1) * g;
            v[i] = b2 * v[i] + (1.0 - b2) * g * g;
            let step = lr / (1.0 - b1.powi(t));
            reference[i] -= step * m[i] / (v[i].sqrt() / (1.0 - b2.powi(t)).sqrt() + eps);
        }
        for (p, r) in params.iter().zip(&reference) {
            assert!((*p as f64 - r).abs() < 1e-5, "step {t}: {p} vs reference {r}");
        }
    }
    assert_eq!(adam.steps(), 50);
}

#[test]
fn adams_first_step_moves_each_parameter_by_the_learning_rate_against_its_gradient() {
    let mut params = vec![1.0f32, 1.0, 1.0];
    let mut adam = Adam::new(3, 0.1);
    adam.step(&mut params, &[3.0, -0.02, 0.0]);
    assert!((params[0] - 0.9).abs() < 1e-6 && (params[1] - 1.1).abs() < 1e-6, "{params:?}");
    assert_eq!(params[2], 1.0);
}

#[test]
fn polyak_blends_by_tau_and_copies_at_one() {
    let mut target = vec![1.0f32, -2.0];
    polyak(&mut target, &[3.0, 2.0], 0.25);
    assert_eq!(target, vec![1.0 * 0.75 + 0.25 * 3.0, -2.0 * 0.75 + 0.25 * 2.0]);
    polyak(&mut target, &[7.0, -7.0], 1.0);
    assert_eq!(target, vec![7.0, -7.0]);
}

#[test]
fn dqn_epsilon_falls_linearly_then_stays_at_its_floor() {
    let config = DqnConfig::default();
    // CleanRL: duration = 0.5 · 500,000 = 250,000 steps from 1 to 0.05.
    assert_eq!(config.epsilon(0), 1.0);
    assert!((config.epsilon(125_000) - 0.525).abs() < 1e-12);
    assert!((config.epsilon(250_000) - 0.05).abs() < 1e-12);
    assert_eq!(config.epsilon(400_000), 0.05);
    let instant = DqnConfig { exploration_fraction: 0.0, ..DqnConfig::default() };
    assert_eq!(instant.epsilon(0), 0.05);
}
