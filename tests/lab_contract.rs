//! Every lab behind the one contract (`snakelab::lab::Lab`): built from its config JSON with a
//! seed, it trains exactly as the lab's own methods do (same records bit for bit, same
//! snapshot), reports its clock from its config, reads its history as numbered records, and
//! saves and restores through the contract.

use snakelab::agent::Mode;
use snakelab::error::Error;
use snakelab::lab::deep::{DeepLab, DeepLabConfig};
use snakelab::lab::light_snake::{LightSnakeLab, LightSnakeLabConfig};
use snakelab::lab::maze::{MazeLab, MazeLabConfig};
use snakelab::lab::snake_game::{LearnerKind, SnakeGameLab, SnakeGameLabConfig};
use snakelab::lab::{LabKind, Records};

const PENDULUM: &str = r#"{"task": "pendulum", "max_steps": 50,
    "sac": {"hidden": [16, 16], "batch_size": 16, "learning_starts": 30}}"#;
const CARTPOLE: &str = r#"{"task": "cartpole",
    "dqn": {"hidden": [16], "batch_size": 16, "learning_starts": 30, "buffer_size": 200}}"#;
const CRAWLER: &str = r#"{"task": "crawler", "max_steps": 20,
    "sac": {"hidden": [16, 16], "batch_size": 16, "learning_starts": 10}}"#;
const CROSSQ_PENDULUM: &str = r#"{"task": "pendulum", "max_steps": 50, "algo": "crossq",
    "crossq": {"actor_hidden": [8, 8], "critic_hidden": [16, 16], "batch_size": 16,
    "learning_starts": 30, "renorm_warmup": 40}}"#;
const CROSSQ_CRAWLER: &str = r#"{"task": "crawler", "max_steps": 20, "algo": "crossq",
    "crossq": {"actor_hidden": [8, 8], "critic_hidden": [16, 16], "batch_size": 16,
    "learning_starts": 10}}"#;

/// The records' values as bits, so equal means equal bit for bit (NaN included).
fn bits(records: &Records) -> Vec<u64> {
    records.values.iter().map(|v| v.to_bits()).collect()
}

fn rows(values: impl Iterator<Item = Vec<f64>>) -> Vec<u64> {
    values.flatten().map(f64::to_bits).collect()
}

#[test]
fn the_maze_trains_through_the_contract_as_through_its_own_advance() {
    // Position states and ε from 1: runs that reach the goal, differently for each seed.
    let json = r#"{"max_steps": 200, "env": {"encoding": "position"},
        "learning": {"learning_rate": 0.2, "epsilon": {"start": 1.0, "decay": 0.9, "min": 0.0}}}"#;
    let mut contract = LabKind::Maze.build(json, 5).unwrap();
    let mut own =
        MazeLab::new(MazeLabConfig { seed: 5, ..MazeLabConfig::from_json(json).unwrap() }).unwrap();
    for steps in [1, 333, 20_000] {
        assert_eq!(contract.advance(steps).unwrap(), steps);
        own.advance(steps, Mode::Train).unwrap();
    }
    let records = contract.records_since(0);
    assert!(records.len() > 10, "{} episodes", records.len());
    let expected = own
        .history()
        .since(0)
        .map(|e| vec![e.steps as f64, e.total_reward, e.reached_goal as u8 as f64, e.epsilon]);
    assert_eq!(bits(&records), rows(expected));
    assert!(contract.snapshot().unwrap() == own.snapshot(), "the same lab, byte for byte");
    let mut other = LabKind::Maze.build(json, 6).unwrap();
    other.advance(20_334).unwrap();
    assert_ne!(bits(&other.records_since(0)), bits(&records), "another seed, another run");
}

#[test]
fn the_light_snake_trains_through_the_contract_as_through_its_own_decisions() {
    let config = r#"{"trial_seconds": 10}"#;
    let mut contract = LabKind::LightSnake.build(config, 9).unwrap();
    let own_config =
        LightSnakeLabConfig { seed: 9, ..LightSnakeLabConfig::from_json(config).unwrap() };
    let mut own = LightSnakeLab::new(own_config).unwrap();
    assert_eq!(contract.advance(12).unwrap(), 12);
    own.advance_decisions(12, Mode::Train).unwrap();
    let records = contract.records_since(0);
    assert_eq!((records.first, records.len()), (1, own.history().len()));
    assert!(!records.is_empty());
    let expected = own
        .history()
        .iter()
        .map(|t| vec![t.decisions as f64, t.total_reward, t.seconds, t.epsilon]);
    assert_eq!(bits(&records), rows(expected));
}

#[test]
fn the_deep_lab_trains_through_the_contract_as_through_its_own_advance() {
    let cases = [
        (PENDULUM, 130),
        (CARTPOLE, 200),
        (CRAWLER, 45),
        (CROSSQ_PENDULUM, 130),
        (CROSSQ_CRAWLER, 45),
    ];
    for (json, steps) in cases {
        let mut contract = LabKind::Deep.build(json, 3).unwrap();
        let mut own =
            DeepLab::new(DeepLabConfig { seed: 3, ..DeepLabConfig::from_json(json).unwrap() })
                .unwrap();
        assert_eq!(contract.advance(steps).unwrap(), steps);
        own.advance(steps, Mode::Train).unwrap();
        let crawler = own.task().name() == "crawler";
        let expected = own.history().iter().map(|e| {
            let mut row = vec![e.steps as f64, e.total_reward, e.terminated as u8 as f64];
            row.push(e.end_step as f64);
            if crawler {
                row.push(e.distance.expect("the crawler measures its travel"));
            }
            row
        });
        let records = contract.records_since(0);
        assert!(!records.is_empty(), "{json}");
        assert_eq!(bits(&records), rows(expected), "{json}");
        assert_eq!(contract.info().task, own.task().name());
    }
}

#[test]
fn the_snake_game_trains_its_learners_through_the_contract() {
    let mut contract = LabKind::SnakeGame.build("{}", 2).unwrap();
    let mut own = SnakeGameLab::new(SnakeGameLabConfig { seed: 2, ..Default::default() }).unwrap();
    assert_eq!(contract.advance(3_000).unwrap(), 3_000);
    own.learner_mut(LearnerKind::TabularQ).unwrap().train(3_000).unwrap();
    let history = own.learner(LearnerKind::TabularQ).unwrap().history();
    let expected =
        history.since(0).map(|e| vec![e.length as f64, e.steps as f64, e.total_reward, e.epsilon]);
    let records = contract.records_since(0);
    assert!(records.len() > 5);
    assert_eq!(bits(&records), rows(expected));
    assert_eq!(contract.record_count(), history.total());
}

#[test]
fn each_lab_reports_its_clock_from_its_config() {
    let clock = |kind: LabKind, json: &str| {
        let info = kind.build(json, 0).unwrap().info();
        (info.clock.step, info.clock.seconds_per_step)
    };
    assert_eq!(clock(LabKind::Maze, "{}"), ("move", None));
    assert_eq!(clock(LabKind::SnakeGame, "{}"), ("move", None));
    // The light snake's decision: 500 physics steps of 1/200 s by default; a decision of 1 s
    // at dt = 1/400 s is 400 steps of 0.0025 s.
    assert_eq!(clock(LabKind::LightSnake, "{}"), ("decision", Some(500.0 / 200.0)));
    let faster = r#"{"env": {"decision_seconds": 1.0, "world": {"dt": 0.0025}}}"#;
    assert_eq!(clock(LabKind::LightSnake, faster), ("decision", Some(400.0 * 0.0025)));
    assert_eq!(clock(LabKind::Deep, PENDULUM), ("step", Some(0.05)));
    assert_eq!(clock(LabKind::Deep, CARTPOLE), ("step", Some(0.02)));
    assert_eq!(clock(LabKind::Deep, CRAWLER), ("action", Some(50.0 * 0.01)));
    let quick = r#"{"task": "crawler", "crawler": {"action_seconds": 0.25}}"#;
    assert_eq!(clock(LabKind::Deep, quick), ("action", Some(25.0 * 0.01)));
}

#[test]
fn records_since_reads_the_numbered_tail() {
    let mut lab = LabKind::Maze.build("{}", 1).unwrap();
    lab.advance(5_000).unwrap();
    let all = lab.records_since(0);
    let total = lab.record_count();
    assert_eq!((all.first, all.len()), (1, total));
    let tail = lab.records_since(total - 3);
    assert_eq!((tail.first, tail.len()), (total - 2, 3));
    assert_eq!(tail.row(0), all.row(total - 3));
    assert!(lab.records_since(total + 5).is_empty());
    let info = lab.info();
    assert_eq!(info.fields, all.fields);
    assert_eq!(info.config["seed"], 1, "the seed given replaces the config's");
}

#[test]
fn a_lab_saved_and_restored_through_the_contract_trains_on_bit_for_bit() {
    let mut original = LabKind::Maze.build("{}", 4).unwrap();
    original.advance(1_234).unwrap();
    let bytes = original.snapshot().unwrap();
    let mut restored = LabKind::Maze.restore(&bytes).unwrap();
    for lab in [&mut original, &mut restored] {
        lab.advance(2_000).unwrap();
    }
    assert_eq!(bits(&restored.records_since(0)), bits(&original.records_since(0)));
    // The deep lab saves between episodes only, as its own snapshot does.
    let mut deep = LabKind::Deep.build(CARTPOLE, 1).unwrap();
    deep.advance(7).unwrap();
    assert!(matches!(deep.snapshot(), Err(Error::Snapshot(_))));
    assert!(matches!(LabKind::Deep.restore(&bytes), Err(Error::Snapshot(_))), "a maze's bytes");
    // A CrossQ lab saves and restores through the contract too, at an episode's end.
    let mut original = LabKind::Deep.build(CROSSQ_PENDULUM, 2).unwrap();
    original.advance(100).unwrap();
    let bytes = original.snapshot().unwrap();
    let mut restored = LabKind::Deep.restore(&bytes).unwrap();
    for lab in [&mut original, &mut restored] {
        lab.advance(150).unwrap();
    }
    assert_eq!(bits(&restored.records_since(0)), bits(&original.records_since(0)));
    assert_eq!(restored.snapshot().unwrap(), original.snapshot().unwrap());
}

#[test]
fn a_bad_lab_name_or_config_is_a_typed_error() {
    assert!(
        matches!(LabKind::parse("mace"), Err(Error::InvalidConfig { field, .. }) if field == "lab")
    );
    assert_eq!(LabKind::parse("light-snake").unwrap(), LabKind::LightSnake);
    let unknown = LabKind::Maze.build(r#"{"learning": {"rate": 1}}"#, 0).err().unwrap();
    assert!(
        matches!(&unknown, Error::ConfigFormat { path, .. } if path == "learning.rate"),
        "{unknown}"
    );
    let range = LabKind::Maze.build(r#"{"learning": {"learning_rate": 7}}"#, 0).err().unwrap();
    assert!(range.to_string().contains("learning_rate"), "{range}");
    assert!(LabKind::Deep.build("[1]", 0).is_err());
}
