//! 100,000 physics steps of random tail actions among pegs stay finite and slow (no link faster
//! than 1 m/s, ten times the wheel speed, none spinning faster than 30 rad/s) while the snake
//! does push pegs (so the contacts are exercised), and a diverging state truncates the trial
//! with its reason instead of crashing.

use snakelab::agent::q_table::QLearning;
use snakelab::agent::{Mode, run_episode};
use snakelab::env::light_snake::{
    ACTIONS, ArenaKind, LightSnakeConfig, LightSnakeEnv, RewardPreset, STATES, TrialEnd,
};
use snakelab::env::{Env, TimeLimit};
use snakelab::error::Error;
use snakelab::lab::light_snake::paper_learning;

#[test]
fn hundred_thousand_random_steps_stay_finite_and_bounded() {
    // Divergence limits far below the defaults turn "bounded speeds" into a trial end we check.
    let config = LightSnakeConfig {
        arena: ArenaKind::Pegs,
        reward: RewardPreset::ApproachTheLight,
        max_speed: 1.0,
        max_spin: 30.0,
        ..LightSnakeConfig::default()
    };
    let per_decision = config.steps_per_decision() as u64;
    let mut env = TimeLimit::new(LightSnakeEnv::new(config, 11).unwrap(), 20).unwrap();
    // An untrained table breaks its all-zero ties at random: random actions.
    let mut agent = QLearning::new(STATES, ACTIONS, paper_learning(), 5).unwrap();
    let (mut steps, mut trials, mut pushes) = (0u64, 0, 0usize);
    while steps < 100_000 {
        let stats = run_episode(&mut env, &mut agent, Mode::Greedy, None).unwrap();
        steps += stats.steps as u64 * per_decision;
        trials += 1;
        let moved = env.inner.pegs_moved(1e-3);
        pushes += moved;
        if let Some(TrialEnd::Diverged(why)) = env.inner.trial_end() {
            panic!("trial {trials} diverged after {steps} steps: {why}");
        }
    }
    println!("{steps} physics steps in {trials} trials, {pushes} peg displacements, no divergence");
    assert!(pushes > 0, "no peg was pushed in {trials} trials: the contacts were never exercised");
}

#[test]
fn diverging_state_truncates_the_trial_with_a_reason() {
    // A NaN spreads through the joints within the step, so whichever body is checked first names it.
    for (dv, word) in [(1e4f32, "m/s"), (f32::NAN, "body")] {
        let mut env = LightSnakeEnv::new(LightSnakeConfig::default(), 3).unwrap();
        env.reset(None);
        env.kick(2, dv, 0.0).unwrap();
        let step = env.step(&1).unwrap();
        assert!(step.truncated && !step.terminated, "{step:?}");
        match env.trial_end() {
            Some(TrialEnd::Diverged(why)) => {
                assert!(why.contains(word), "reason '{why}' should mention {word}")
            }
            other => panic!("expected a divergence, got {other:?}"),
        }
        assert_eq!(env.step(&1).unwrap_err(), Error::EpisodeOver);
        // The next trial starts clean.
        env.reset(None);
        assert!(env.step(&1).is_ok());
    }
}

#[test]
fn bad_actions_and_configs_are_errors() {
    let mut env = LightSnakeEnv::new(LightSnakeConfig::default(), 3).unwrap();
    assert!(matches!(env.step(&3), Err(Error::InvalidAction(_))));
    let err = env.kick(6, 0.0, 0.0).unwrap_err();
    assert!(matches!(&err, Error::InvalidConfig { field, .. } if field == "link"), "{err}");
    let stiff = LightSnakeConfig::from_json(r#"{"wires": {"stiffness": 1e6}}"#).unwrap();
    let err = LightSnakeEnv::new(stiff, 0).err().expect("too stiff a wire must be refused");
    assert!(matches!(&err, Error::InvalidConfig { field, .. } if field == "wires"), "{err}");
    assert!(err.to_string().contains("too stiff"), "{err}");
    let err =
        LightSnakeConfig::from_json(r#"{"decision_seconds": -1}"#).unwrap().validate().unwrap_err();
    assert!(
        matches!(&err, Error::InvalidConfig { field, .. } if field == "decision_seconds"),
        "{err}"
    );
    let err = LightSnakeConfig::from_json(r#"{"no_such_field": 1}"#).unwrap_err();
    assert!(err.to_string().contains("unknown field `no_such_field`"), "{err}");
}
