//! SAC and DQN bootstrap through time-limit truncation but not through termination: on a
//! one-state task paying 1 per step, Q learns 1/(1 − γ) = 10 when every step is truncated, and
//! 1 when every step terminates; with n-step returns over 5-step episodes, each row's own
//! discount γᵏ keeps Q at 10 (with γ instead it would learn (1 + γ + γ²)/(1 − γ) = 27.1).

use snakelab::agent::dqn::{Dqn, DqnConfig};
use snakelab::agent::sac::{Sac, SacConfig};
use snakelab::agent::{Mode, Runner};
use snakelab::env::{Env, Step, TimeLimit};
use snakelab::error::Result;
use snakelab::space::Space;

/// One state, reward 1 whatever the action; `terminal` ends the MDP after each step, otherwise
/// the episode only ends by the time limit around it.
#[derive(Clone)]
struct OneState {
    terminal: bool,
    discrete: bool,
}

impl Env for OneState {
    type Obs = Vec<f32>;
    type Action = Vec<f32>;
    fn observation_space(&self) -> Space {
        Space::Box { low: vec![0.0], high: vec![1.0] }
    }
    fn action_space(&self) -> Space {
        if self.discrete {
            Space::Discrete { n: 2 }
        } else {
            Space::Box { low: vec![-1.0], high: vec![1.0] }
        }
    }
    fn reset(&mut self, _seed: Option<u64>) -> Vec<f32> {
        vec![0.5]
    }
    fn step(&mut self, _action: &Vec<f32>) -> Result<Step<Vec<f32>>> {
        Ok(Step { obs: vec![0.5], reward: 1.0, terminated: self.terminal, truncated: false })
    }
}

/// The same task for DQN's integer actions.
#[derive(Clone)]
struct OneStateDiscrete(OneState);

impl Env for OneStateDiscrete {
    type Obs = Vec<f32>;
    type Action = usize;
    fn observation_space(&self) -> Space {
        self.0.observation_space()
    }
    fn action_space(&self) -> Space {
        self.0.action_space()
    }
    fn reset(&mut self, seed: Option<u64>) -> Vec<f32> {
        self.0.reset(seed)
    }
    fn step(&mut self, _action: &usize) -> Result<Step<Vec<f32>>> {
        self.0.step(&vec![0.0])
    }
}

fn sac_q(terminal: bool, n_step: usize, limit: usize) -> f32 {
    let mut env = TimeLimit::new(OneState { terminal, discrete: false }, limit).unwrap();
    let config = SacConfig {
        hidden: vec![16, 16],
        batch_size: 32,
        learning_starts: 50,
        learning_rate: 3e-3,
        gamma: 0.9,
        tau: 0.05,
        auto_entropy: false,
        ent_coef: 1e-4,
        n_step,
        ..SacConfig::default()
    };
    let mut sac = Sac::new(&env.observation_space(), &env.action_space(), config, 1).unwrap();
    let mut runner = Runner::default();
    for _ in 0..1_500 {
        runner.step(&mut env, &mut sac, Mode::Train, None).unwrap();
    }
    sac.stats().mean_q
}

fn dqn_q(terminal: bool) -> f32 {
    let mut env =
        TimeLimit::new(OneStateDiscrete(OneState { terminal, discrete: true }), 1).unwrap();
    let config = DqnConfig {
        hidden: vec![16],
        batch_size: 32,
        buffer_size: 1_000,
        learning_starts: 50,
        train_frequency: 1,
        target_network_frequency: 20,
        learning_rate: 3e-3,
        gamma: 0.9,
        total_timesteps: 1_000,
        ..DqnConfig::default()
    };
    let mut dqn = Dqn::new(&env.observation_space(), &env.action_space(), config, 1).unwrap();
    let mut runner = Runner::default();
    for _ in 0..1_500 {
        runner.step(&mut env, &mut dqn, Mode::Train, None).unwrap();
    }
    dqn.q_values(&[0.5]).unwrap()[0]
}

#[test]
fn sac_bootstraps_through_truncation() {
    let q = sac_q(false, 1, 1);
    assert!((q - 10.0).abs() < 1.0, "Q after truncated steps is {q}, expected about 10");
}

#[test]
fn sac_does_not_bootstrap_through_termination() {
    let q = sac_q(true, 1, 1);
    assert!((q - 1.0).abs() < 0.2, "Q after terminal steps is {q}, expected about 1");
}

#[test]
fn n_step_sac_bootstraps_each_row_with_its_own_horizons_discount() {
    let q = sac_q(false, 3, 5);
    assert!((q - 10.0).abs() < 1.0, "Q with 3-step returns is {q}, expected about 10");
}

#[test]
fn dqn_bootstraps_through_truncation_not_termination() {
    let (truncated, terminated) = (dqn_q(false), dqn_q(true));
    assert!(
        (truncated - 10.0).abs() < 1.0,
        "Q after truncated steps is {truncated}, expected about 10"
    );
    assert!(
        (terminated - 1.0).abs() < 0.2,
        "Q after terminal steps is {terminated}, expected about 1"
    );
}
