//! Issue 12, item 3: configs name the field path of a bad value, refuse non-finite numbers in
//! every float field, refuse sub-configs the run does not use, and refuse a preset beside the
//! settings it stands for. The rules live in the core (these tests); the wasm facade only reads
//! the JS value (tests/node/bad_input_cases.mjs).

use snakelab::agent::crossq::CrossQConfig;
use snakelab::codesign::CodesignConfig;
use snakelab::error::config_from_json;
use snakelab::lab::deep::{Algo, DeepTask};
use snakelab::{
    DeepLab, DeepLabConfig, DqnConfig, Error, LightSnakeLabConfig, MazeLabConfig, QLearningConfig,
    SacConfig, SnakeGameLab, SnakeGameLabConfig,
};

/// The message of the error `result` holds, which must name `expected`.
fn refused<T: std::fmt::Debug>(result: snakelab::Result<T>, expected: &str) {
    let err = result.expect_err("refused").to_string();
    assert!(err.contains(expected), "expected {expected:?} in {err:?}");
}

/// A default config with one change.
fn with<C: Default>(change: impl FnOnce(&mut C)) -> C {
    let mut config = C::default();
    change(&mut config);
    config
}

#[test]
fn a_json_config_error_names_the_field_path() {
    refused(MazeLabConfig::from_json(r#"{"learning": {"epsilon": 1}}"#), "`learning.epsilon`");
    refused(
        MazeLabConfig::from_json(r#"{"learning": {"epsilon": 1}}"#),
        "expected struct EpsilonSchedule",
    );
    refused(DeepLabConfig::from_json(r#"{"sac": {"hidden": [8, -1]}}"#), "`sac.hidden[1]`");
    refused(LightSnakeLabConfig::from_json(r#"{"learning": {"discount": "x"}}"#), "discount");
    refused(config_from_json::<SnakeGameLabConfig>(r#"{"racers": ["bfs", "sarsa"]}"#), "racers[1]");
    refused(CodesignConfig::from_json(r#"{"designs": -1}"#), "`designs`");
    refused(MazeLabConfig::from_json(r#"{"seed": 1} trailing"#), "trailing");
    let err = MazeLabConfig::from_json(r#"{"nonsense": true}"#).unwrap_err();
    assert!(matches!(err, Error::ConfigFormat { .. }), "{err:?}");
    assert!(err.to_string().contains("unknown field `nonsense`"), "{err}");
}

#[test]
fn absent_and_null_optional_fields_take_their_defaults() {
    let config = DeepLabConfig::from_json(r#"{"algo": null, "max_steps": null, "preset": null}"#)
        .expect("nulls are absent");
    assert_eq!(config, DeepLabConfig::default());
}

#[test]
fn every_float_field_refuses_nan_and_infinity() {
    for x in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        refused(with(|c: &mut SacConfig| c.target_entropy = Some(x)).validate(), "target_entropy");
        refused(with(|c: &mut SacConfig| c.learning_rate = x).validate(), "learning_rate");
        refused(with(|c: &mut SacConfig| c.gamma = x).validate(), "gamma");
        refused(with(|c: &mut SacConfig| c.tau = x).validate(), "tau");
        refused(with(|c: &mut SacConfig| c.ent_coef = x).validate(), "ent_coef");
        refused(with(|c: &mut SacConfig| c.reward_scale = x).validate(), "reward_scale");
        refused(with(|c: &mut DqnConfig| c.learning_rate = x).validate(), "learning_rate");
        refused(with(|c: &mut DqnConfig| c.start_e = x).validate(), "start_e");
        refused(
            with(|c: &mut DqnConfig| c.exploration_fraction = x).validate(),
            "exploration_fraction",
        );
        refused(with(|c: &mut QLearningConfig| c.learning_rate = x).validate(), "learning_rate");
        refused(with(|c: &mut QLearningConfig| c.discount = x).validate(), "discount");
        refused(with(|c: &mut QLearningConfig| c.epsilon.start = x).validate(), "epsilon.start");
        refused(with(|c: &mut CodesignConfig| c.trust_region = Some(x)).validate(), "trust_region");
        refused(
            with(|c: &mut CodesignConfig| c.population_updates = x).validate(),
            "population_updates",
        );
        let mut light = LightSnakeLabConfig { trial_seconds: x, ..LightSnakeLabConfig::default() };
        refused(light.validate(), "trial_seconds");
        light.trial_seconds = LightSnakeLabConfig::default().trial_seconds;
        light.learning.discount = x;
        refused(light.validate(), "discount");
    }
}

#[test]
fn a_deep_lab_refuses_the_sub_configs_its_run_does_not_use() {
    let sac_with_dqn = DeepLabConfig {
        dqn: Some(DqnConfig { learning_rate: -1.0, hidden: vec![], ..DqnConfig::default() }),
        ..DeepLabConfig::default()
    };
    refused(DeepLab::new(sac_with_dqn), "`dqn` is given but the learner is SAC");
    let dqn_with_sac = DeepLabConfig {
        task: DeepTask::Cartpole,
        sac: Some(SacConfig { batch_size: 0, ..SacConfig::default() }),
        ..DeepLabConfig::default()
    };
    refused(DeepLab::new(dqn_with_sac), "`sac` is given but the learner is DQN");
    let crawler_on_pendulum =
        DeepLabConfig::from_json(r#"{"crawler": {"modules": 1000}}"#).expect("reads");
    refused(crawler_on_pendulum.validate(), "`crawler` is given but the task is pendulum");
    let crawler_on_cartpole =
        DeepLabConfig::from_json(r#"{"task": "cartpole", "crawler": {"reward": "forward"}}"#)
            .expect("reads");
    refused(crawler_on_cartpole.validate(), "the task is cartpole");
    let explicit =
        DeepLabConfig { algo: Some(Algo::Dqn), task: DeepTask::Cartpole, ..Default::default() };
    assert_eq!(explicit.learner(), Algo::Dqn);
    explicit.validate().expect("nothing unused");
}

#[test]
fn a_deep_lab_refuses_a_preset_beside_its_settings_and_unknown_presets() {
    let both = DeepLabConfig {
        preset: Some("browser".into()),
        sac: Some(SacConfig::browser()),
        ..DeepLabConfig::default()
    };
    refused(both.validate(), "`preset` and `sac` are both given");
    let unknown_beside =
        DeepLabConfig { preset: Some("fastest".into()), sac: Some(SacConfig::browser()), ..both };
    refused(DeepLab::new(unknown_beside), "preset");
    let dqn_both = DeepLabConfig {
        task: DeepTask::Cartpole,
        preset: Some("cartpole".into()),
        dqn: Some(DqnConfig::browser()),
        ..DeepLabConfig::default()
    };
    refused(dqn_both.validate(), "`preset` and `dqn` are both given");
    let wrong_learner =
        DeepLabConfig { preset: Some("cleanrl".into()), ..DeepLabConfig::default() };
    refused(DeepLab::new(wrong_learner), "unknown SAC preset 'cleanrl'");
    let alone = DeepLabConfig { preset: Some("pendulum".into()), ..DeepLabConfig::default() };
    DeepLab::new(alone).expect("a preset alone");
}

#[test]
fn a_deep_lab_with_crossq_refuses_what_it_would_not_use_naming_the_field() {
    let field = |config: DeepLabConfig| {
        let err = DeepLab::new(config).expect_err("refused");
        (err.kind(), err.field().map(str::to_string), err.to_string())
    };
    let crossq = |task| DeepLabConfig { task, algo: Some(Algo::CrossQ), ..Default::default() };
    let (kind, name, why) = field(crossq(DeepTask::Cartpole));
    assert_eq!((kind, name.as_deref()), ("config", Some("algo")), "{why}");
    assert!(why.contains("CrossQ needs continuous actions"), "{why}");
    let beside_sac =
        DeepLabConfig { sac: Some(SacConfig::browser()), ..crossq(DeepTask::Pendulum) };
    let (_, name, why) = field(beside_sac);
    assert_eq!(name.as_deref(), Some("sac"), "{why}");
    assert!(why.contains("the learner is CrossQ"), "{why}");
    let under_sac = DeepLabConfig { crossq: Some(CrossQConfig::default()), ..Default::default() };
    let (_, name, why) = field(under_sac);
    assert_eq!(name.as_deref(), Some("crossq"), "{why}");
    let both = DeepLabConfig {
        preset: Some("crawler".into()),
        crossq: Some(CrossQConfig::crawler()),
        ..crossq(DeepTask::Crawler)
    };
    refused(both.validate(), "`preset` and `crossq` are both given");
    let unknown = DeepLabConfig { preset: Some("sb3".into()), ..crossq(DeepTask::Pendulum) };
    refused(DeepLab::new(unknown), "unknown CrossQ preset 'sb3'");
    let bad = DeepLabConfig {
        crossq: Some(CrossQConfig { r_max: 0.5, ..CrossQConfig::default() }),
        ..crossq(DeepTask::Pendulum)
    };
    let (_, name, why) = field(bad);
    assert!(name.as_deref().is_some_and(|f| f.ends_with("r_max")), "{why}");
    let from_json = DeepLabConfig::from_json(
        r#"{"task": "crawler", "algo": "crossq", "crossq": {"policy_delay": 2}}"#,
    )
    .expect("reads");
    let lab = DeepLab::new(from_json).expect("CrossQ on the crawler");
    assert_eq!((lab.algo(), lab.algo().name()), (Algo::CrossQ, "crossq"));
    let default = DeepLab::new(crossq(DeepTask::Crawler)).expect("the crawler preset");
    assert_eq!(default.config().preset.as_deref(), Some("crawler"));
}

#[test]
fn a_snake_game_lab_refuses_dqn_settings_when_dqn_does_not_race() {
    let not_racing = SnakeGameLabConfig {
        dqn: DqnConfig { batch_size: 0, ..snakelab::lab::snake_game::learners::snake_dqn() },
        ..SnakeGameLabConfig::default()
    };
    refused(SnakeGameLab::new(not_racing).map(|_| ()), "`dqn` is given but \"dqn\" does not race");
    let features = config_from_json::<SnakeGameLabConfig>(
        r#"{"racers": ["tabular-q"], "dqn_features": "grid"}"#,
    )
    .expect("reads");
    refused(features.validate(), "`dqn_features` is given");
    let racing = config_from_json::<SnakeGameLabConfig>(
        r#"{"racers": ["dqn", "bfs"], "dqn": {"learning_rate": 0.01}, "dqn_features": "grid"}"#,
    )
    .expect("reads");
    racing.validate().expect("dqn races");
    let tabular_only = config_from_json::<SnakeGameLabConfig>(
        r#"{"racers": ["bfs"], "learning": {"discount": 0.5}}"#,
    )
    .expect("reads");
    tabular_only.validate().expect("the tabular learner always exists");
}

#[test]
fn a_codesign_preset_is_a_whole_config() {
    assert_eq!(CodesignConfig::preset("paper", &[]).expect("paper"), CodesignConfig::paper());
    let beside = ["designs".to_string(), "nonsense".to_string()];
    refused(CodesignConfig::preset("paper", &beside), "got `designs` too");
    assert_eq!(
        CodesignConfig::preset("paper-schedule", &[]).expect("paper-schedule"),
        CodesignConfig::paper_schedule()
    );
    refused(
        CodesignConfig::preset("fast", &[]),
        "unknown preset 'fast' (known: paper, paper-schedule)",
    );
    refused(CodesignConfig::preset("fast", &beside), "unknown preset 'fast'");
}

#[test]
fn a_codesign_run_refuses_another_proposers_settings() {
    let pso = r#""pso": {"particles": 8}"#;
    let cmaes = r#""cmaes": {"population": 4}"#;
    let read = |json: &str| CodesignConfig::from_json(json).expect("reads");
    refused(
        read(&format!(r#"{{"proposer": "random", {pso}}}"#)).validate(),
        "`pso` is given but the proposer is random",
    );
    refused(
        read(&format!(r#"{{"proposer": "cmaes", {pso}}}"#)).validate(),
        "the proposer is cmaes",
    );
    refused(
        read(r#"{"proposer": "cmaes", "trust_region": 0.03}"#).validate(),
        "`trust_region` is given",
    );
    refused(
        read(&format!(r#"{{"proposer": "fear", {cmaes}}}"#)).validate(),
        "`cmaes` is given but the proposer is fear",
    );
    read(&format!(r#"{{"proposer": "fear", {pso}, "trust_region": 0.03}}"#))
        .validate()
        .expect("FEAR's own");
    read(&format!(r#"{{"proposer": "cmaes", {cmaes}}}"#)).validate().expect("CMA-ES's own");
    read(r#"{"proposer": "random", "pso": {}, "cmaes": {}}"#)
        .validate()
        .expect("defaults are not settings");
}

#[test]
fn a_bad_learner_setting_is_named_by_its_path_in_the_lab_config() {
    let sac = DeepLabConfig::from_json(r#"{"sac": {"batch_size": 0}}"#).expect("reads");
    refused(DeepLab::new(sac), "`sac.batch_size`");
    let dqn = DeepLabConfig::from_json(r#"{"task": "cartpole", "dqn": {"learning_rate": -1}}"#)
        .expect("reads");
    refused(DeepLab::new(dqn), "`dqn.learning_rate`");
    let maze = MazeLabConfig::from_json(r#"{"learning": {"discount": 2}}"#).expect("reads");
    refused(snakelab::MazeLab::new(maze), "`learning.discount`");
    let snake =
        config_from_json::<SnakeGameLabConfig>(r#"{"racers": ["dqn"], "dqn": {"batch_size": 0}}"#)
            .expect("reads");
    refused(snake.validate(), "`dqn.batch_size`");
    let codesign = CodesignConfig::from_json(r#"{"sac": {"learning_rate": -1}}"#).expect("reads");
    refused(codesign.validate(), "`sac.learning_rate`");
}

#[test]
fn n_step_outside_one_to_the_longest_horizon_is_refused_by_name() {
    for n in [0, snakelab::agent::replay::MAX_HORIZON + 1] {
        refused(with(|c: &mut SacConfig| c.n_step = n).validate(), "n_step");
    }
    with(|c: &mut SacConfig| c.n_step = snakelab::agent::replay::MAX_HORIZON).validate().unwrap();
}
