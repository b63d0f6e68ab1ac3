//! A maze lab snapshotted at any step (mid-episode included, after wall edits) and restored runs
//! on bit for bit as the uninterrupted lab: train n, snapshot, restore, train m == train n + m.
//! A bad or foreign snapshot is a typed error.

use snakelab::agent::Mode;
use snakelab::env::maze::{Encoding, MazeConfig};
use snakelab::error::Error;
use snakelab::lab::maze::{MazeLab, MazeLabConfig};
use snakelab::snapshot;

fn resumes_bit_for_bit(config: MazeLabConfig, edit: bool, n: usize, m: usize) {
    let mut original = MazeLab::new(config).unwrap();
    original.advance(n, Mode::Train).unwrap();
    if edit {
        // An edit the lab keeps (the config then holds the edited maze): the first cell whose
        // toggle leaves the goal reachable.
        let cells = (1..10).flat_map(|r| (1..10).map(move |c| (r, c)));
        let edited = cells.into_iter().find(|&cell| original.toggle_wall(cell).is_ok());
        assert!(edited.is_some());
        original.advance(n / 2, Mode::Train).unwrap();
    }
    assert!(original.current_episode().steps > 0, "the snapshot is taken mid-episode");
    let bytes = original.snapshot();
    let mut restored = MazeLab::restore(&bytes).unwrap();
    assert_eq!(restored.snapshot(), bytes);
    assert_eq!(restored.table(), original.table());
    let fresh = MazeLab::new(original.config().clone()).unwrap();
    assert_ne!(fresh.table(), restored.table(), "the snapshot holds a trained table");
    for lab in [&mut original, &mut restored] {
        lab.advance(m, Mode::Train).unwrap();
        lab.advance(7, Mode::Greedy).unwrap();
    }
    assert_eq!(restored.snapshot(), original.snapshot());
    let records = |lab: &MazeLab| lab.history().since(0).cloned().collect::<Vec<_>>();
    assert_eq!(records(&restored), records(&original));
    assert!(records(&original).len() > 3);
    assert_eq!(restored.pose(), original.pose());
}

#[test]
fn the_paper_maze_resumes_bit_for_bit_mid_episode() {
    resumes_bit_for_bit(MazeLabConfig { seed: 2, ..MazeLabConfig::default() }, false, 3_001, 5_000);
}

#[test]
fn an_edited_maze_with_positions_resumes_bit_for_bit() {
    let env = MazeConfig { encoding: Encoding::Position, ..MazeConfig::default() };
    resumes_bit_for_bit(
        MazeLabConfig { env, seed: 9, ..MazeLabConfig::default() },
        true,
        2_003,
        4_000,
    );
}

#[test]
fn bad_and_foreign_snapshots_are_typed_errors() {
    let mut lab = MazeLab::new(MazeLabConfig::default()).unwrap();
    lab.advance(501, Mode::Train).unwrap();
    let text = String::from_utf8(lab.snapshot()).unwrap();
    // An edit is refused by the checksum; resealed on purpose, by the checks behind it.
    let edited = text.replacen("\"states\":8", "\"states\":9", 1);
    let err = MazeLab::restore(edited.as_bytes()).unwrap_err();
    assert!(err.to_string().contains("does not match its checksum"), "{err}");
    let refused = |text: &str| {
        MazeLab::restore(&snapshot::reseal(text.as_bytes()).unwrap_or(text.into())).unwrap_err()
    };
    assert!(matches!(refused("{}"), Error::Snapshot(_)));
    assert!(
        refused(&text.replacen("\"lab\":\"maze\"", "\"lab\":\"deep\"", 1))
            .to_string()
            .contains("deep lab")
    );
    assert!(matches!(
        refused(&text.replacen("\"cursor\":{\"state\":", "\"cursor\":{\"state\":9999", 1)),
        Error::Snapshot(_)
    ));
    assert!(matches!(
        refused(&text.replacen("\"states\":8", "\"states\":9", 1)),
        Error::ShapeMismatch { .. }
    ));
    assert!(matches!(
        refused(&text.replacen("\"episodes_done\":", "\"episodes_done\":1", 1)),
        Error::Snapshot(_)
    ));
}
