//! n-step returns: each stored transition carries the discounted sum of the next `n` rewards
//! and its horizon; an episode's end flushes the waiting ones with the steps that are left
//! (bootstrapping after a time limit, not after a termination); `n = 1` stores what a one-step
//! learner does; a snapshot of the waiting rows restores, and a bad one is refused.

use snakelab::agent::nstep::{NStep, NStepState};
use snakelab::agent::replay::ReplayBuffer;
use snakelab::error::Error;

const OBS: usize = 1;
const ACT: usize = 1;

/// One stored row of `to_flat`: (obs, action, return, next_obs, terminated, horizon).
fn rows(buffer: &ReplayBuffer) -> Vec<(f32, f32, f32, f32, f32, f32)> {
    buffer
        .to_flat()
        .chunks_exact(buffer.row_len())
        .map(|r| (r[0], r[1], r[2], r[3], r[4], r[5]))
        .collect()
}

/// Feeds transitions `i → i + 1` with reward `rewards[i]`; `end` = (terminated, truncated) on
/// the last one.
fn feed(nstep: &mut NStep, buffer: &mut ReplayBuffer, rewards: &[f32], end: (bool, bool)) {
    for (i, &r) in rewards.iter().enumerate() {
        let last = i + 1 == rewards.len();
        let (terminated, truncated) = if last { end } else { (false, false) };
        let x = i as f32;
        nstep.push(buffer, &[x], &[-x], r, &[x + 1.0], terminated, truncated).unwrap();
    }
}

#[test]
fn a_row_holds_the_discounted_sum_of_n_rewards_and_ends_n_steps_on() {
    let mut buffer = ReplayBuffer::new(100, OBS, ACT).unwrap();
    let mut nstep = NStep::new(3, 0.5, OBS, ACT).unwrap();
    let mut stored = Vec::new();
    for (i, r) in [1.0, 2.0, 3.0, 4.0, 5.0].into_iter().enumerate() {
        let x = i as f32;
        nstep.push(&mut buffer, &[x], &[-x], r, &[x + 1.0], false, false).unwrap();
        stored.push(buffer.len());
    }
    assert_eq!(stored, [0, 0, 1, 2, 3], "a row waits until its n rewards are in");
    assert_eq!(nstep.waiting(), 2);
    assert_eq!(
        rows(&buffer),
        [
            (0.0, -0.0, 1.0 + 0.5 * 2.0 + 0.25 * 3.0, 3.0, 0.0, 3.0),
            (1.0, -1.0, 2.0 + 0.5 * 3.0 + 0.25 * 4.0, 4.0, 0.0, 3.0),
            (2.0, -2.0, 3.0 + 0.5 * 4.0 + 0.25 * 5.0, 5.0, 0.0, 3.0),
        ]
    );
    assert_eq!((nstep.discount(3), nstep.discount(1)), (0.125, 0.5));
}

#[test]
fn a_time_limit_flushes_the_waiting_rows_each_with_its_shorter_horizon() {
    let mut buffer = ReplayBuffer::new(100, OBS, ACT).unwrap();
    let mut nstep = NStep::new(3, 0.5, OBS, ACT).unwrap();
    feed(&mut nstep, &mut buffer, &[1.0, 2.0], (false, true));
    assert_eq!(nstep.waiting(), 0);
    // Both bootstrap from the last state (2), after two steps and after one.
    assert_eq!(rows(&buffer), [(0.0, -0.0, 2.0, 2.0, 0.0, 2.0), (1.0, -1.0, 2.0, 2.0, 0.0, 1.0)]);
}

#[test]
fn a_termination_flushes_the_waiting_rows_without_bootstrap() {
    let mut buffer = ReplayBuffer::new(100, OBS, ACT).unwrap();
    let mut nstep = NStep::new(4, 0.5, OBS, ACT).unwrap();
    feed(&mut nstep, &mut buffer, &[1.0, 2.0, 4.0], (true, false));
    assert_eq!(
        rows(&buffer),
        [
            (0.0, -0.0, 1.0 + 1.0 + 1.0, 3.0, 1.0, 3.0),
            (1.0, -1.0, 2.0 + 2.0, 3.0, 1.0, 2.0),
            (2.0, -2.0, 4.0, 3.0, 1.0, 1.0)
        ]
    );
    // The next episode's rows start afresh.
    nstep.push(&mut buffer, &[9.0], &[0.0], 1.0, &[10.0], false, false).unwrap();
    assert_eq!((buffer.len(), nstep.waiting()), (3, 1));
}

#[test]
fn one_step_stores_each_transition_as_a_one_step_learner_does() {
    let mut plain = ReplayBuffer::new(100, OBS, ACT).unwrap();
    let mut through = ReplayBuffer::new(100, OBS, ACT).unwrap();
    let mut nstep = NStep::new(1, 0.9, OBS, ACT).unwrap();
    for i in 0..6 {
        let (x, done) = (i as f32, i == 3);
        plain.push(&[x], &[x], x * 2.0, &[x + 1.0], done).unwrap();
        nstep.push(&mut through, &[x], &[x], x * 2.0, &[x + 1.0], done, i == 5).unwrap();
    }
    assert_eq!(plain.state(), through.state());
    assert!(plain.state().horizon.is_empty(), "a one-step buffer keeps no horizon column");
    assert_eq!(nstep.discount(1), 0.9);
}

#[test]
fn waiting_rows_restore_and_a_bad_snapshot_is_refused() {
    let mut buffer = ReplayBuffer::new(100, OBS, ACT).unwrap();
    let mut nstep = NStep::new(3, 0.5, OBS, ACT).unwrap();
    feed(&mut nstep, &mut buffer, &[1.0, 2.0], (false, false));
    let saved = nstep.state();
    let mut other = NStep::new(3, 0.5, OBS, ACT).unwrap();
    other.restore(saved.clone()).unwrap();
    let (mut a, mut b) = (buffer.clone(), buffer.clone());
    nstep.push(&mut a, &[2.0], &[-2.0], 3.0, &[3.0], false, false).unwrap();
    other.push(&mut b, &[2.0], &[-2.0], 3.0, &[3.0], false, false).unwrap();
    assert_eq!(a.state(), b.state());
    assert_eq!(rows(&a), [(0.0, -0.0, 1.0 + 1.0 + 0.75, 3.0, 0.0, 3.0)]);

    let too_many = NStepState { obs: vec![0.0; 3], actions: vec![0.0; 3], rewards: vec![0.0; 3] };
    assert!(matches!(other.restore(too_many), Err(Error::Snapshot(_))));
    let ragged = NStepState { obs: vec![0.0; 1], ..saved.clone() };
    assert!(matches!(other.restore(ragged), Err(Error::ShapeMismatch { .. })));
    let nan = NStepState { rewards: vec![f32::NAN, 0.0], ..saved };
    assert!(matches!(other.restore(nan), Err(Error::NotFinite { .. })));
    let err = NStep::new(0, 0.9, OBS, ACT).unwrap_err();
    assert!(matches!(&err, Error::InvalidConfig { field, .. } if field == "n_step"), "{err}");
}

#[test]
fn a_horizon_outside_one_to_the_limit_is_refused() {
    let mut buffer = ReplayBuffer::new(10, OBS, ACT).unwrap();
    for horizon in [0, snakelab::agent::replay::MAX_HORIZON + 1] {
        let err = buffer.push_n(&[0.0], &[0.0], 0.0, &[0.0], false, horizon).unwrap_err();
        assert!(matches!(&err, Error::InvalidConfig { field, .. } if field == "horizon"), "{err}");
    }
    let mut row = vec![0.0; buffer.row_len()];
    *row.last_mut().unwrap() = 1.5;
    let err = buffer.extend_flat(&row).unwrap_err();
    assert!(matches!(&err, Error::InvalidConfig { field, .. } if field == "transitions"), "{err}");
    assert!(buffer.is_empty());
}

#[test]
fn a_sac_state_taken_mid_episode_resumes_bit_for_bit() {
    use snakelab::agent::sac::{Sac, SacConfig};
    use snakelab::agent::{Agent, Transition};
    use snakelab::space::Space;

    let observations = Space::Box { low: vec![-1.0; 2], high: vec![1.0; 2] };
    let actions = Space::Box { low: vec![-1.0], high: vec![1.0] };
    let config = SacConfig {
        hidden: vec![8, 8],
        batch_size: 8,
        learning_starts: 10,
        n_step: 3,
        ..SacConfig::default()
    };
    let new = || Sac::new(&observations, &actions, config.clone(), 4).unwrap();
    // Steps of a 7-step episode: mid-episode after 12, with rows waiting.
    let step = |sac: &mut Sac, i: usize| {
        let obs = vec![(i % 7) as f32 / 7.0, 0.5];
        let action = sac.act(&obs, true).unwrap();
        let next_obs = vec![((i + 1) % 7) as f32 / 7.0, 0.5];
        let (terminated, truncated) = (false, i % 7 == 6);
        let reward = f64::from(action[0]);
        sac.observe(&Transition {
            obs: &obs,
            action: &action,
            reward,
            next_obs: &next_obs,
            terminated,
            truncated,
        })
        .unwrap();
    };
    let mut whole = new();
    for i in 0..12 {
        step(&mut whole, i);
    }
    let mut resumed = new();
    resumed.restore(whole.state()).unwrap();
    for i in 12..30 {
        step(&mut whole, i);
        step(&mut resumed, i);
    }
    assert_eq!(whole.state(), resumed.state());
    assert!(whole.updates() > 0);
}
