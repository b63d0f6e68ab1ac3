//! The replay buffer never holds or reserves more than its capacity, overwrites its oldest
//! transition once full, and samples only what it holds.

use snakelab::agent::replay::{Batch, ReplayBuffer};
use snakelab::error::Error;
use snakelab::rng::Rng;

#[test]
fn a_full_buffer_overwrites_its_oldest_transitions_and_does_not_grow() {
    let (capacity, obs_dim, act_dim) = (1_000, 3, 2);
    let mut buffer = ReplayBuffer::new(capacity, obs_dim, act_dim).unwrap();
    for i in 0..2_500usize {
        let x = i as f32;
        buffer.push(&[x; 3], &[x; 2], x, &[x + 1.0; 3], i.is_multiple_of(7)).unwrap();
        assert_eq!(buffer.len(), (i + 1).min(capacity));
    }
    let per_transition = 2 * obs_dim + act_dim + 2;
    assert!(
        buffer.reserved_floats() <= capacity * per_transition,
        "reserved {} floats",
        buffer.reserved_floats()
    );
    let mut rng = Rng::seed(1);
    let mut batch = Batch::default();
    let mut seen = std::collections::HashSet::new();
    for _ in 0..50 {
        buffer.sample(256, &mut rng, &mut batch).unwrap();
        for (r, (&reward, obs)) in batch.rewards.iter().zip(batch.obs.chunks(obs_dim)).enumerate() {
            assert!(
                (1_500.0..2_500.0).contains(&reward),
                "transition {reward} should have been overwritten"
            );
            assert_eq!(obs, [reward; 3]);
            assert_eq!(batch.next_obs[r * obs_dim], reward + 1.0);
            assert_eq!(
                batch.terminated[r],
                if (reward as usize).is_multiple_of(7) { 1.0 } else { 0.0 }
            );
            seen.insert(reward as usize);
        }
    }
    assert!(
        seen.len() > 990,
        "uniform sampling should reach nearly every slot, saw {}",
        seen.len()
    );
}

#[test]
fn wrong_sizes_and_an_empty_buffer_are_errors() {
    let err = ReplayBuffer::new(0, 3, 1).expect_err("an empty capacity is refused");
    assert!(matches!(&err, Error::InvalidConfig { field, .. } if field == "buffer_size"), "{err}");
    let mut buffer = ReplayBuffer::new(10, 3, 1).unwrap();
    let mut batch = Batch::default();
    let err = buffer.sample(4, &mut Rng::seed(0), &mut batch).unwrap_err();
    assert!(matches!(&err, Error::InvalidConfig { field, .. } if field == "replay"), "{err}");
    let err = buffer.push(&[0.0; 2], &[0.0], 0.0, &[0.0; 3], false).unwrap_err();
    assert_eq!(
        err,
        Error::ShapeMismatch { what: "observation", expected: "3".into(), got: "2".into() }
    );
    let err = buffer.push(&[0.0; 3], &[0.0; 2], 0.0, &[0.0; 3], false).unwrap_err();
    assert!(matches!(err, Error::ShapeMismatch { what: "action", .. }), "{err}");
    assert!(buffer.is_empty());
}

#[test]
fn a_horizon_column_appears_with_the_first_longer_row_and_restores() {
    let mut buffer = ReplayBuffer::new(4, 1, 1).unwrap();
    buffer.push(&[0.0], &[0.0], 0.0, &[1.0], false).unwrap();
    assert!(buffer.state().horizon.is_empty(), "one-step rows keep no column");
    buffer.push_n(&[1.0], &[0.0], 0.0, &[4.0], false, 3).unwrap();
    buffer.push(&[2.0], &[0.0], 0.0, &[3.0], false).unwrap();
    let state = buffer.state();
    assert_eq!(state.horizon, [1.0, 3.0, 1.0]);
    let mut batch = Batch::default();
    buffer.sample(64, &mut Rng::seed(2), &mut batch).unwrap();
    for (obs, &h) in batch.obs.iter().zip(&batch.horizon) {
        assert_eq!(h, if *obs == 1.0 { 3.0 } else { 1.0 }, "row {obs}");
    }
    let mut other = ReplayBuffer::new(4, 1, 1).unwrap();
    other.restore(state.clone()).unwrap();
    assert_eq!(other.state(), state);
    let longest = snakelab::agent::replay::MAX_HORIZON as f32;
    for bad in [0.5, 0.0, -3.0, longest + 1.0, f32::NAN, f32::INFINITY] {
        let broken = snakelab::agent::replay::ReplayState {
            horizon: vec![1.0, bad, longest],
            ..state.clone()
        };
        assert!(matches!(other.restore(broken), Err(Error::Snapshot(_))), "horizon {bad}");
    }
    let longest_ok =
        snakelab::agent::replay::ReplayState { horizon: vec![1.0, longest, 1.0], ..state };
    other.restore(longest_ok).unwrap();
}
