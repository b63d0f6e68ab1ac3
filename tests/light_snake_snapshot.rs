//! A light snake lab snapshotted between trials (after a reward and arena switch too) and
//! restored runs on bit for bit as the uninterrupted lab: train n, snapshot, restore, train m ==
//! train n + m. A bad or foreign snapshot is a typed error, and none is taken mid-trial.

use snakelab::agent::Mode;
use snakelab::env::light_snake::{ArenaKind, RewardPreset};
use snakelab::error::Error;
use snakelab::lab::light_snake::{LightSnakeLab, LightSnakeLabConfig};
use snakelab::snapshot;

/// Decisions one at a time up to the end of the running trial.
fn finish_trial(lab: &mut LightSnakeLab, mode: Mode) {
    lab.advance_decisions(1, mode).unwrap();
    while !lab.at_trial_boundary() {
        lab.advance_decisions(1, mode).unwrap();
    }
}

#[test]
fn a_light_snake_resumes_bit_for_bit_between_trials() {
    let mut original =
        LightSnakeLab::new(LightSnakeLabConfig { seed: 4, ..Default::default() }).unwrap();
    original.advance_decisions(45, Mode::Train).unwrap();
    finish_trial(&mut original, Mode::Train);
    // Switches the lab's config does not record: the snapshot must.
    original.set_reward(RewardPreset::ApproachTheLight);
    original.set_arena(ArenaKind::Pegs);
    original.advance_decisions(10, Mode::Train).unwrap();
    assert!(matches!(original.snapshot(), Err(Error::Snapshot(_))), "no snapshot mid-trial");
    finish_trial(&mut original, Mode::Train);
    let bytes = original.snapshot().unwrap();
    let mut restored = LightSnakeLab::restore(&bytes).unwrap();
    assert_eq!(restored.snapshot().unwrap(), bytes);
    assert_eq!(restored.arena(), ArenaKind::Pegs);
    assert!(restored.history().len() >= 3);
    for lab in [&mut original, &mut restored] {
        lab.advance_decisions(50, Mode::Train).unwrap();
        finish_trial(lab, Mode::Greedy);
    }
    assert_eq!(restored.history(), original.history());
    assert_eq!(restored.table(), original.table());
    assert_eq!(restored.graph(ArenaKind::Pegs), original.graph(ArenaKind::Pegs));
    assert_eq!(restored.snapshot().unwrap(), original.snapshot().unwrap());
}

#[test]
fn bad_and_foreign_snapshots_are_typed_errors() {
    let mut lab = LightSnakeLab::new(LightSnakeLabConfig::default()).unwrap();
    finish_trial(&mut lab, Mode::Train);
    let text = String::from_utf8(lab.snapshot().unwrap()).unwrap();
    // An edit is refused by the checksum; resealed on purpose, by the checks behind it.
    let edited = text.replacen("\"trial\":1", "\"trial\":2", 1);
    let err = LightSnakeLab::restore(edited.as_bytes()).err().expect("refused");
    assert!(err.to_string().contains("does not match its checksum"), "{err}");
    let refused = |text: &str| match LightSnakeLab::restore(
        &snapshot::reseal(text.as_bytes()).unwrap_or(text.into()),
    ) {
        Ok(_) => panic!("restored: {text}"),
        Err(err) => err,
    };
    assert!(matches!(refused("null"), Error::Snapshot(_)));
    assert!(
        refused(&text.replacen("\"lab\":\"light-snake\"", "\"lab\":\"maze\"", 1))
            .to_string()
            .contains("maze lab")
    );
    assert!(matches!(
        refused(&text.replacen("\"visits\":[", "\"visits\":[1,", 1)),
        Error::ShapeMismatch { .. }
    ));
    assert!(matches!(refused(&text.replacen("\"trial\":1", "\"trial\":2", 1)), Error::Snapshot(_)));
}
