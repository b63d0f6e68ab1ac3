//! CrossQ's contract beside its learning: bad settings are typed errors naming the field, the
//! same seed gives the same bits, a step trains what it should (the critics' running
//! statistics move every step, the actor only every `policy_delay`-th), and a snapshot taken
//! mid-training resumes bit for bit.

use snakelab::agent::crossq::{CrossQ, CrossQConfig, CrossQState};
use snakelab::agent::{Mode, Runner};
use snakelab::env::Env;
use snakelab::env::pendulum::Pendulum;
use snakelab::error::Error;
use snakelab::space::Space;

fn small() -> CrossQConfig {
    CrossQConfig {
        actor_hidden: vec![8, 8],
        critic_hidden: vec![16, 16],
        batch_size: 16,
        learning_starts: 32,
        buffer_size: 1_000,
        renorm_warmup: 40,
        ..CrossQConfig::default()
    }
}

fn pendulum_agent(config: CrossQConfig, seed: u64) -> CrossQ {
    let env = Pendulum::new(0);
    CrossQ::new(&env.observation_space(), &env.action_space(), config, seed).unwrap()
}

/// `steps` training steps on Pendulum seeded `seed`.
fn train(agent: &mut CrossQ, steps: usize, seed: u64) {
    let mut env = Pendulum::v1(seed);
    let mut runner = Runner::default();
    for step in 0..steps {
        runner.step(&mut env, agent, Mode::Train, (step == 0).then_some(seed)).unwrap();
    }
}

/// Every parameter and running statistic, as bits.
fn fingerprint(agent: &CrossQ) -> Vec<u32> {
    let mut bits: Vec<u32> = agent.actor().net().params().iter().map(|v| v.to_bits()).collect();
    for critic in agent.critics() {
        bits.extend(critic.params().iter().map(|v| v.to_bits()));
        for norm in critic.norms() {
            bits.extend(norm.running_mean().iter().chain(norm.running_var()).map(|v| v.to_bits()));
        }
    }
    bits
}

#[test]
fn bad_settings_are_typed_errors_naming_the_field() {
    let cases: Vec<(&str, CrossQConfig)> = vec![
        ("actor_hidden", CrossQConfig { actor_hidden: vec![], ..small() }),
        ("critic_hidden", CrossQConfig { critic_hidden: vec![16, 0], ..small() }),
        ("learning_rate", CrossQConfig { learning_rate: 0.0, ..small() }),
        ("adam_beta1", CrossQConfig { adam_beta1: 1.0, ..small() }),
        ("adam_beta1", CrossQConfig { adam_beta1: f64::NAN, ..small() }),
        ("batch_size", CrossQConfig { batch_size: 2_000, ..small() }),
        ("policy_delay", CrossQConfig { policy_delay: 0, ..small() }),
        ("renorm_momentum", CrossQConfig { renorm_momentum: 0.0, ..small() }),
        ("renorm_eps", CrossQConfig { renorm_eps: -1.0, ..small() }),
        ("r_max", CrossQConfig { r_max: 0.5, ..small() }),
        ("d_max", CrossQConfig { d_max: -1.0, ..small() }),
        ("n_step", CrossQConfig { n_step: 0, ..small() }),
    ];
    let env = Pendulum::new(0);
    for (field, config) in cases {
        match CrossQ::new(&env.observation_space(), &env.action_space(), config, 0) {
            Err(Error::InvalidConfig { field: f, .. }) => assert_eq!(f, field),
            other => panic!("{field}: expected InvalidConfig, got {other:?}"),
        }
    }
    let discrete = Space::Discrete { n: 3 };
    let err = CrossQ::new(&env.observation_space(), &discrete, small(), 0).unwrap_err();
    assert!(matches!(err, Error::InvalidConfig { ref field, .. } if field == "action_space"));
    assert!(CrossQConfig::default().validate().is_ok());
}

#[test]
fn the_same_seed_gives_the_same_bits_and_another_seed_does_not() {
    let run = |seed| {
        let mut agent = pendulum_agent(small(), seed);
        train(&mut agent, 120, 3);
        (fingerprint(&agent), agent.stats().clone())
    };
    let (a, stats_a) = run(7);
    let (b, stats_b) = run(7);
    assert!(a == b && stats_a == stats_b, "two runs of seed 7 differ");
    assert_ne!(a, run(8).0, "seed 8 trained the same networks as seed 7");
}

#[test]
fn every_step_moves_the_critics_and_their_statistics_the_actor_every_policy_delay_steps() {
    let mut agent = pendulum_agent(CrossQConfig { policy_delay: 3, ..small() }, 1);
    train(&mut agent, 33, 1); // learning starts after 32 steps: one update
    assert_eq!(agent.updates(), 1);
    let actor = agent.actor().net().params().to_vec();
    let critic = agent.critics()[0].params().to_vec();
    let steps = agent.critics()[0].norms()[1].steps();
    train(&mut agent, 1, 2);
    assert_eq!(agent.updates(), 2);
    assert_ne!(agent.critics()[0].params(), &critic[..], "a critic step changed no weight");
    assert_eq!(agent.critics()[0].norms()[1].steps(), steps + 1);
    assert_eq!(agent.actor().net().params(), &actor[..], "the actor moved before its turn");
    train(&mut agent, 1, 3);
    assert_eq!(agent.updates(), 3);
    assert_ne!(agent.actor().net().params(), &actor[..], "the third update left the actor");
}

/// Train `n` steps, snapshot (through its JSON), restore into a fresh agent, train `m` more on
/// the same episode: the same bits as `n + m` steps without the break, past the
/// renormalisation's warm-up (40 updates) and with 3-step returns waiting at the break. The
/// test fails when the snapshot leaves out the running statistics (their steps decide when
/// `r` and `d` apply) or the waiting n-step transitions.
#[test]
fn train_n_snapshot_restore_train_m_is_train_n_plus_m_bit_for_bit() {
    let config = CrossQConfig { n_step: 3, ..small() };
    let (n, m, seed) = (70, 50, 4);
    let mut whole = pendulum_agent(config.clone(), 9);
    train(&mut whole, n + m, seed);

    let mut env = Pendulum::v1(seed);
    let mut runner = Runner::default();
    let mut first = pendulum_agent(config.clone(), 9);
    for step in 0..n {
        runner.step(&mut env, &mut first, Mode::Train, (step == 0).then_some(seed)).unwrap();
    }
    let json = serde_json::to_string(&first.state()).unwrap();
    drop(first);
    let state: CrossQState = serde_json::from_str(&json).unwrap();
    let mut resumed = pendulum_agent(config, 123);
    resumed.restore(state).unwrap();
    for _ in 0..m {
        runner.step(&mut env, &mut resumed, Mode::Train, None).unwrap();
    }
    assert!(whole.updates() > 40, "the run stayed inside the warm-up");
    let (a, b) = (fingerprint(&resumed), fingerprint(&whole));
    let differ = a.iter().zip(&b).filter(|(x, y)| x != y).count();
    assert!(a.len() == b.len() && differ == 0, "{differ} of {} numbers differ", b.len());
    assert_eq!(resumed.state(), whole.state(), "optimisers, replay, generators or counters differ");
}

/// A state for other sizes is a typed error, not a panic.
#[test]
fn a_state_of_other_sizes_is_refused() {
    let wide = pendulum_agent(CrossQConfig { critic_hidden: vec![16, 17], ..small() }, 1);
    let mut agent = pendulum_agent(small(), 1);
    let err = agent.restore(wide.state()).unwrap_err();
    assert!(matches!(err, Error::ShapeMismatch { .. }), "{err}");
}
