//! The light-snake lab as the page drives it: time-stepped watching plays poses back in the
//! documented layout, decisions count into the current arena's state graph, "apply in the peg
//! arena" leaves the table unchanged, the reward preset switches, and tables round-trip through
//! versioned JSON while files for other tasks are refused.

use snakelab::Error;
use snakelab::agent::Mode;
use snakelab::env::light_snake::{
    ArenaKind, GRAPH_NODES, POSE_HEADER, POSE_LINK_STRIDE, POSE_PEG_STRIDE, RewardPreset,
};
use snakelab::lab::light_snake::{LightSnakeLab, LightSnakeLabConfig};
use snakelab::lab::maze::{MazeLab, MazeLabConfig};

fn lab(seed: u64) -> LightSnakeLab {
    LightSnakeLab::new(LightSnakeLabConfig { seed, ..LightSnakeLabConfig::default() }).unwrap()
}

fn check_layout(pose: &[f32]) -> (usize, usize) {
    let (n, p) = (pose[0] as usize, pose[1] as usize);
    assert_eq!(pose.len(), POSE_HEADER + n * POSE_LINK_STRIDE + p * POSE_PEG_STRIDE);
    assert_eq!(n, 6);
    assert_eq!(pose[POSE_HEADER + 5], 1.0, "link 0 is the wedge head");
    (n, p)
}

#[test]
fn advancing_by_time_plays_back_poses_and_decides_every_two_and_a_half_seconds() {
    let mut lab = lab(2);
    let start = lab.pose();
    check_layout(&start);
    let mut decisions = 0;
    let mut last_time = -1.0;
    // 5 s of display in 1/60 s frames: two decisions, poses moving on in time.
    for _ in 0..300 {
        decisions += lab.advance_time(1.0 / 60.0, Mode::Train).unwrap().decisions;
        let pose = lab.pose();
        check_layout(&pose);
        assert!(
            pose[2] >= last_time || pose[2] < 0.1,
            "time went back: {} after {last_time}",
            pose[2]
        );
        last_time = pose[2];
    }
    assert!((2..=3).contains(&decisions), "{decisions} decisions in 5 s");
    // Unless a trial ended (and the clock restarted), the shown moment is 5 s into the trial.
    assert!(!lab.history().is_empty() || (last_time - 5.0).abs() < 0.05, "shown time {last_time}");
    let tension = lab.pose()[9];
    assert!((0.0..=6.0).contains(&tension), "tension {tension}");
}

#[test]
fn peg_arena_transfer_keeps_the_table_and_fills_its_own_graph() {
    let mut lab = lab(3);
    lab.train_trials(3).unwrap();
    let table = lab.table().clone();
    let empty_visits = lab.graph(ArenaKind::Empty).total();
    assert!(empty_visits > 0);
    lab.apply_in_pegs();
    lab.advance_decisions(30, Mode::Greedy).unwrap();
    assert_eq!(lab.table(), &table, "watching among pegs changed the table");
    assert_eq!(lab.arena(), ArenaKind::Pegs);
    assert_eq!(lab.graph(ArenaKind::Empty).total(), empty_visits);
    assert_eq!(lab.graph(ArenaKind::Pegs).total(), 30);
    let (_, pegs) = check_layout(&lab.pose());
    assert!(pegs >= 20, "{pegs} pegs in the peg arena");
    let g = lab.graph(ArenaKind::Pegs);
    assert_eq!(g.transitions.len(), GRAPH_NODES * GRAPH_NODES);
    assert_eq!(g.transitions.iter().sum::<u64>(), 30);
    let d = lab.graph_distance();
    assert!((0.0..=1.0).contains(&d));
    assert!(
        lab.history().iter().filter(|t| t.arena == ArenaKind::Pegs).all(|t| t.mode == "greedy")
    );
}

#[test]
fn reward_preset_switch_changes_the_task_and_keeps_the_table() {
    let mut lab = lab(4);
    lab.train_trials(2).unwrap();
    let table = lab.table().clone();
    lab.set_reward(RewardPreset::ApproachTheLight);
    assert_eq!(lab.reward_preset(), RewardPreset::ApproachTheLight);
    assert_eq!(lab.table(), &table);
    lab.train_trials(1).unwrap();
    assert_eq!(lab.history().last().unwrap().reward_preset, RewardPreset::ApproachTheLight);
    lab.reset_learning().unwrap();
    assert!(lab.history().is_empty() && lab.table().values.iter().all(|v| *v == 0.0));
}

#[test]
fn tables_round_trip_through_json_and_foreign_files_are_refused() {
    let mut a = lab(5);
    a.train_trials(3).unwrap();
    let json = a.export_json();
    let mut b = lab(6);
    b.import_json(&json).unwrap();
    assert_eq!(a.table(), b.table());
    let maze = MazeLab::new(MazeLabConfig::default()).unwrap().export_json();
    let before = b.table().clone();
    let err = b.import_json(&maze).unwrap_err();
    assert!(err.to_string().contains("task"), "{err}");
    assert_eq!(b.table(), &before);
    assert!(matches!(b.import_json("{not json"), Err(Error::PolicyFile(_))));
}

#[test]
fn same_seed_same_trials() {
    let (mut a, mut b) = (lab(8), lab(8));
    assert_eq!(a.train_trials(3).unwrap(), b.train_trials(3).unwrap());
    assert_eq!(a.pose(), b.pose());
    let err = LightSnakeLabConfig::from_json(r#"{"trial_seconds": 0}"#)
        .and_then(|c| LightSnakeLab::new(c).map(|_| ()))
        .unwrap_err();
    assert!(
        matches!(&err, Error::InvalidConfig { field, .. } if field == "trial_seconds"),
        "{err}"
    );
}
