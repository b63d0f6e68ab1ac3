//! A Snake game lab snapshotted between its learners' training episodes and restored trains on
//! bit for bit as the uninterrupted lab: train n, snapshot, restore, train m == train n + m, for
//! the tabular learner on the board and the endless map and for DQN on features and on the grid.
//! A bad or foreign snapshot is a typed error.

use snakelab::env::snake::{EndlessConfig, Features, MapConfig};
use snakelab::error::Error;
use snakelab::lab::snake_game::{AgentKind, LearnerKind, SnakeGameLab, SnakeGameLabConfig};
use snakelab::planner::snake::PlannerKind;
use snakelab::snapshot;

fn learners(lab: &SnakeGameLab) -> Vec<LearnerKind> {
    [LearnerKind::TabularQ, LearnerKind::Dqn]
        .into_iter()
        .filter(|&k| lab.learner(k).is_ok())
        .collect()
}

/// Trains every learner `steps` steps, then each to the end of its running episode.
fn train_then_finish_episodes(lab: &mut SnakeGameLab, steps: usize) {
    for kind in learners(lab) {
        lab.learner_mut(kind).unwrap().train(steps).unwrap();
        lab.train_to_episode_end(kind, 1_000_000).unwrap();
    }
    assert!(lab.at_episode_boundary());
}

fn records(lab: &SnakeGameLab) -> String {
    let mut out = String::new();
    for kind in learners(lab) {
        let learner = lab.learner(kind).unwrap();
        let history: Vec<_> = learner.history().since(0).cloned().collect();
        out += &format!(
            "{kind:?} {} {history:?} {:?}\n",
            learner.steps_trained(),
            learner.evaluations()
        );
    }
    out
}

fn resumes_bit_for_bit(config: SnakeGameLabConfig, n: usize, m: usize) {
    let mut original = SnakeGameLab::new(config).unwrap();
    original.race_step(150).unwrap();
    train_then_finish_episodes(&mut original, n);
    let bytes = original.snapshot().unwrap();
    let mut restored = SnakeGameLab::restore(&bytes).unwrap();
    assert_eq!(restored.snapshot().unwrap(), bytes, "a restored lab saves the same bytes");
    assert_eq!(records(&restored), records(&original));
    assert_eq!(restored.race_standings(), original.race_standings());
    let fresh = SnakeGameLab::new(original.config().clone()).unwrap();
    assert_ne!(records(&fresh), records(&restored), "the snapshot holds a trained lab");
    for lab in [&mut original, &mut restored] {
        for kind in learners(lab) {
            lab.learner_mut(kind).unwrap().train(m).unwrap();
        }
    }
    assert_eq!(records(&restored), records(&original));
    assert_eq!(restored.table(), original.table());
    for kind in learners(&original) {
        assert!(original.learner(kind).unwrap().history().total() > 3, "{kind:?} trained");
        assert_eq!(
            restored.learner(kind).unwrap().export_json(),
            original.learner(kind).unwrap().export_json()
        );
    }
}

#[test]
fn the_tabular_learner_resumes_bit_for_bit_on_the_board() {
    let config =
        SnakeGameLabConfig { seed: 4, eval_every: 20, eval_games: 5, ..Default::default() };
    resumes_bit_for_bit(config, 3_001, 4_000);
}

#[test]
fn the_tabular_learner_resumes_bit_for_bit_on_the_endless_map() {
    let config = SnakeGameLabConfig {
        map: MapConfig::Endless(EndlessConfig::default()),
        racers: vec![
            AgentKind::Learner(LearnerKind::TabularQ),
            AgentKind::Planner(PlannerKind::Random),
        ],
        seed: 7,
        eval_every: 0,
        ..Default::default()
    };
    resumes_bit_for_bit(config, 2_001, 3_000);
}

fn with_dqn(features: Features) -> SnakeGameLabConfig {
    let mut config = SnakeGameLabConfig {
        racers: vec![
            AgentKind::Learner(LearnerKind::TabularQ),
            AgentKind::Learner(LearnerKind::Dqn),
        ],
        dqn_features: features,
        seed: 5,
        eval_every: 10,
        eval_games: 3,
        ..Default::default()
    };
    // Small and quick, but past learning_starts, so the networks and replay are trained.
    config.dqn.hidden = vec![16];
    config.dqn.learning_starts = 200;
    config.dqn.buffer_size = 600;
    config
}

#[test]
fn dqn_on_features_resumes_bit_for_bit() {
    resumes_bit_for_bit(with_dqn(Features::default()), 801, 500);
}

#[test]
fn dqn_on_the_grid_resumes_bit_for_bit() {
    resumes_bit_for_bit(with_dqn(Features::Grid), 701, 400);
}

#[test]
fn a_snapshot_mid_episode_is_refused_and_bad_snapshots_are_typed_errors() {
    let mut lab = SnakeGameLab::new(with_dqn(Features::default())).unwrap();
    lab.learner_mut(LearnerKind::TabularQ).unwrap().train(5).unwrap();
    assert!(!lab.at_episode_boundary());
    assert!(matches!(lab.snapshot(), Err(Error::Snapshot(_))));
    train_then_finish_episodes(&mut lab, 300);
    let text = String::from_utf8(lab.snapshot().unwrap()).unwrap();
    // An edit is refused by the checksum; resealed on purpose, by the checks behind it.
    let edited = text.replacen("\"rounds\":", "\"rounds\":1", 1);
    let err = SnakeGameLab::restore(edited.as_bytes()).err().expect("refused");
    assert!(err.to_string().contains("does not match its checksum"), "{err}");
    let refused = |text: &str| {
        let bytes = snapshot::reseal(text.as_bytes()).unwrap_or(text.into());
        SnakeGameLab::restore(&bytes).err().expect("refused")
    };
    assert!(matches!(refused("{}"), Error::Snapshot(_)));
    let foreign = text.replacen("\"lab\":\"snake-game\"", "\"lab\":\"maze\"", 1);
    assert!(refused(&foreign).to_string().contains("maze lab"));
    let edited = |edit: &dyn Fn(&mut serde_json::Value)| {
        let mut value: serde_json::Value = serde_json::from_str(&text).unwrap();
        edit(&mut value);
        refused(&value.to_string())
    };
    let err = edited(&|v| v["state"]["dqn"] = serde_json::Value::Null);
    assert!(err.to_string().contains("`state.dqn` must be given"), "{err}");
    let err = edited(&|v| v["state"]["tabular"]["steps_trained"] = 0.into());
    assert!(err.to_string().contains("do not fit 0 training steps"), "{err}");
    let err = edited(&|v| v["state"]["rounds"] = (1u64 << 60).into());
    assert!(matches!(err, Error::Snapshot(_)), "{err}");
    let err = edited(&|v| v["state"]["results"] = serde_json::json!([[]]));
    assert!(err.to_string().contains("race results for 1 boards"), "{err}");
    let err = edited(&|v| v["state"]["tabular"]["env_rng"] = "seven".into());
    assert!(matches!(err, Error::Snapshot(_)), "{err}");
}

#[test]
fn training_in_chunks_records_what_one_call_records() {
    let mut whole = SnakeGameLab::new(with_dqn(Features::default())).unwrap();
    let mut chunked = SnakeGameLab::new(with_dqn(Features::default())).unwrap();
    for kind in learners(&whole) {
        whole.learner_mut(kind).unwrap().train(1_500).unwrap();
        // Calls ending mid-episode: the records (ε included) must not show where they ended.
        for n in [7, 300, 13, 680, 500] {
            chunked.learner_mut(kind).unwrap().train(n).unwrap();
        }
    }
    assert_eq!(records(&chunked), records(&whole));
}
