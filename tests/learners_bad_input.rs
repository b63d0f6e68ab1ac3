//! Bad learner configurations and wrongly sized inputs are refused with errors that name the
//! problem, from Rust and from the JSON the page sends; nothing panics.

use snakelab::agent::dqn::{Dqn, DqnConfig};
use snakelab::agent::sac::{Sac, SacConfig};
use snakelab::agent::{Agent, Mode, Transition};
use snakelab::error::Error;
use snakelab::lab::deep::{Algo, DeepLab, DeepLabConfig, DeepTask};
use snakelab::space::Space;

fn obs_space(n: usize) -> Space {
    Space::Box { low: vec![-1.0; n], high: vec![1.0; n] }
}

fn sac_error(config: SacConfig) -> String {
    Sac::new(&obs_space(3), &obs_space(1), config, 0).unwrap_err().to_string()
}

fn dqn_error(config: DqnConfig) -> String {
    Dqn::new(&obs_space(4), &Space::Discrete { n: 2 }, config, 0).unwrap_err().to_string()
}

#[test]
fn sac_rejects_zero_sizes_nan_rates_and_batches_larger_than_the_buffer() {
    let cases: Vec<(SacConfig, &str)> = vec![
        (SacConfig { hidden: vec![64, 0], ..SacConfig::default() }, "`hidden`"),
        (SacConfig { hidden: vec![], ..SacConfig::default() }, "`hidden`"),
        (
            SacConfig { learning_rate: f64::NAN, ..SacConfig::default() },
            "`learning_rate`: must be a finite number",
        ),
        (SacConfig { learning_rate: -1e-3, ..SacConfig::default() }, "`learning_rate`"),
        (
            SacConfig { learning_rate: 0.0, ..SacConfig::default() },
            "`learning_rate`: must be positive",
        ),
        (SacConfig { batch_size: 0, ..SacConfig::default() }, "`batch_size`: must be at least 1"),
        (SacConfig { buffer_size: 0, ..SacConfig::default() }, "`buffer_size`: must be at least 1"),
        (
            SacConfig { buffer_size: 100, batch_size: 256, ..SacConfig::default() },
            "`batch_size`: 256 is larger than the replay capacity buffer_size = 100",
        ),
        (SacConfig { gamma: 1.5, ..SacConfig::default() }, "`gamma`"),
        (SacConfig { tau: f64::INFINITY, ..SacConfig::default() }, "`tau`"),
        (SacConfig { train_freq: 0, ..SacConfig::default() }, "`train_freq`"),
        (SacConfig { gradient_steps: 0, ..SacConfig::default() }, "`gradient_steps`"),
        (SacConfig { ent_coef: 0.0, ..SacConfig::default() }, "`ent_coef`"),
        (SacConfig { target_entropy: Some(f64::NAN), ..SacConfig::default() }, "`target_entropy`"),
    ];
    for (config, expected) in cases {
        let err = sac_error(config);
        assert!(err.contains(expected), "expected {expected:?} in {err:?}");
    }
}

#[test]
fn dqn_rejects_zero_sizes_nan_rates_and_batches_larger_than_the_buffer() {
    let cases: Vec<(DqnConfig, &str)> = vec![
        (DqnConfig { hidden: vec![0], ..DqnConfig::default() }, "`hidden`"),
        (
            DqnConfig { learning_rate: f64::NAN, ..DqnConfig::default() },
            "`learning_rate`: must be a finite number",
        ),
        (DqnConfig { start_e: f64::NAN, ..DqnConfig::default() }, "`start_e`"),
        (DqnConfig { end_e: 2.0, ..DqnConfig::default() }, "`end_e`"),
        (
            DqnConfig { batch_size: 20_000, ..DqnConfig::default() },
            "`batch_size`: 20000 is larger than the replay capacity buffer_size = 10000",
        ),
        (DqnConfig { train_frequency: 0, ..DqnConfig::default() }, "`train_frequency`"),
        (
            DqnConfig { target_network_frequency: 0, ..DqnConfig::default() },
            "`target_network_frequency`",
        ),
    ];
    for (config, expected) in cases {
        let err = dqn_error(config);
        assert!(err.contains(expected), "expected {expected:?} in {err:?}");
    }
}

#[test]
fn learners_refuse_the_wrong_kind_of_action_space() {
    let err =
        Sac::new(&obs_space(4), &Space::Discrete { n: 2 }, SacConfig::default(), 0).unwrap_err();
    assert!(err.to_string().contains("SAC needs continuous actions"), "{err}");
    let err = Sac::new(
        &obs_space(4),
        &Space::Box { low: vec![f32::NEG_INFINITY], high: vec![1.0] },
        SacConfig::default(),
        0,
    )
    .unwrap_err();
    assert!(err.to_string().contains("finite bounds"), "{err}");
    let err = Dqn::new(&obs_space(4), &obs_space(1), DqnConfig::default(), 0).unwrap_err();
    assert!(err.to_string().contains("DQN needs discrete actions"), "{err}");
    for (task, algo) in [(DeepTask::Cartpole, Algo::Sac), (DeepTask::Pendulum, Algo::Dqn)] {
        let err =
            DeepLab::new(DeepLabConfig { task, algo: Some(algo), ..DeepLabConfig::default() })
                .unwrap_err();
        assert!(matches!(&err, Error::InvalidConfig { field, .. } if field == "algo"), "{err}");
    }
}

#[test]
fn json_configs_with_negative_sizes_unknown_fields_or_unknown_presets_are_refused() {
    for (json, expected) in [
        (r#"{"sac": {"batch_size": -1}}"#, "invalid value: integer `-1`"),
        (r#"{"sac": {"hidden": [64, -3]}}"#, "invalid value: integer `-3`"),
        (r#"{"sac": {"learning_rat": 0.1}}"#, "unknown field `learning_rat`"),
        (r#"{"task": "acrobot"}"#, "unknown variant `acrobot`"),
    ] {
        let err = DeepLabConfig::from_json(json).unwrap_err().to_string();
        assert!(err.contains(expected), "{json}: expected {expected:?} in {err:?}");
    }
    let err =
        DeepLab::new(DeepLabConfig { preset: Some("fastest".into()), ..DeepLabConfig::default() })
            .unwrap_err();
    assert!(err.to_string().contains("unknown SAC preset 'fastest'"), "{err}");
}

#[test]
fn wrong_observation_and_action_sizes_are_refused_at_step_time() {
    let mut sac = Sac::new(
        &obs_space(3),
        &obs_space(1),
        SacConfig { hidden: vec![8, 8], ..SacConfig::default() },
        0,
    )
    .unwrap();
    let err = sac.act(&vec![0.0; 4], true).unwrap_err();
    assert_eq!(
        err,
        Error::ShapeMismatch {
            what: "observation",
            expected: "3 numbers".into(),
            got: "4 numbers".into()
        }
    );
    assert_eq!(
        sac.act(&vec![0.0, f32::NAN, 0.0], false).unwrap_err().to_string(),
        "observation entry 1 is NaN, not a finite number"
    );
    let (o, a) = (vec![0.0; 3], vec![0.0]);
    let err = sac
        .observe(&Transition {
            obs: &o,
            action: &a,
            reward: f64::INFINITY,
            next_obs: &o,
            terminated: false,
            truncated: false,
        })
        .unwrap_err();
    assert_eq!(err.to_string(), "reward is inf, not a finite number");
    let (obs, next) = (vec![0.0; 3], vec![0.0; 3]);
    let bad_action = vec![0.0, 0.0];
    let err = sac
        .observe(&Transition {
            obs: &obs,
            action: &bad_action,
            reward: 0.0,
            next_obs: &next,
            terminated: false,
            truncated: false,
        })
        .unwrap_err();
    assert!(matches!(err, Error::ShapeMismatch { what: "action", .. }), "{err}");
    let short = vec![0.0; 2];
    let err = sac
        .observe(&Transition {
            obs: &obs,
            action: &vec![0.0],
            reward: 0.0,
            next_obs: &short,
            terminated: false,
            truncated: false,
        })
        .unwrap_err();
    assert!(matches!(err, Error::ShapeMismatch { what: "next observation", .. }), "{err}");

    let mut dqn = Dqn::new(
        &obs_space(4),
        &Space::Discrete { n: 2 },
        DqnConfig { hidden: vec![8], ..DqnConfig::default() },
        0,
    )
    .unwrap();
    assert!(matches!(dqn.act(&vec![0.0; 3], false), Err(Error::ShapeMismatch { .. })));
    let (o4, n4) = (vec![0.0; 4], vec![0.0; 4]);
    let err = dqn
        .observe(&Transition {
            obs: &o4,
            action: &5,
            reward: 1.0,
            next_obs: &n4,
            terminated: false,
            truncated: false,
        })
        .unwrap_err();
    assert!(matches!(err, Error::InvalidAction(_)), "{err}");

    let mut lab = DeepLab::new(DeepLabConfig {
        sac: Some(SacConfig { hidden: vec![8, 8], ..SacConfig::default() }),
        ..DeepLabConfig::default()
    })
    .unwrap();
    assert!(matches!(lab.policy_action(&[1.0]), Err(Error::ShapeMismatch { .. })));
    lab.advance(5, Mode::Train).unwrap();
}

#[test]
fn policy_files_for_another_task_learner_or_shape_are_refused_and_the_policy_kept() {
    let small = |hidden: Vec<usize>| DeepLabConfig {
        sac: Some(SacConfig { hidden, ..SacConfig::default() }),
        ..DeepLabConfig::default()
    };
    let mut lab = DeepLab::new(small(vec![8, 8])).unwrap();
    let before = lab.export_json();
    let other_shape = DeepLab::new(small(vec![16, 8])).unwrap().export_json();
    let err = lab.import_json(&other_shape).unwrap_err();
    assert!(err.to_string().contains("shape [3, 16, 8, 1], expected [3, 8, 8, 1]"), "{err}");
    let cartpole =
        DeepLab::new(DeepLabConfig { task: DeepTask::Cartpole, ..DeepLabConfig::default() })
            .unwrap()
            .export_json();
    let err = lab.import_json(&cartpole).unwrap_err();
    assert!(err.to_string().contains("for task 'cartpole', not 'pendulum'"), "{err}");
    let tampered = before.replacen("\"weight\": [", "\"weight\": [1.0, ", 1);
    assert!(matches!(lab.import_json(&tampered), Err(Error::PolicyFile(_))));
    assert!(matches!(lab.import_json("{not json"), Err(Error::PolicyFile(_))));
    assert_eq!(lab.export_json(), before);
}
