//! The crawler's physics: with zero action the chain lies still; the motors never apply more than
//! their 100 N·m (read from rapier's motor impulses); a chain curled up does not pass through
//! itself; 100,000 random actions keep every state finite, slow, above the floor and inside the
//! joint limits; bad configs and actions are refused with a clear error.

use snakelab::env::crawler::{Crawler, CrawlerConfig, CrawlerReward, EPISODE_STEPS, POSE_STRIDE};
use snakelab::env::{Env, TimeLimit};
use snakelab::error::Error;
use snakelab::rng::Rng;

fn random_action(rng: &mut Rng, joints: usize) -> Vec<f32> {
    (0..joints).map(|_| rng.uniform_f32(-1.0, 1.0)).collect()
}

#[test]
fn zero_action_leaves_the_chain_lying_still() {
    let mut env = Crawler::new(CrawlerConfig::default()).unwrap();
    let start = env.reset(None);
    assert_eq!(start, vec![0.0; 5], "starts lying straight");
    let pose0 = env.pose();
    let mut paid = 0.0;
    for _ in 0..EPISODE_STEPS {
        paid += env.step(&vec![0.0; 5]).unwrap().reward;
    }
    let pose = env.pose();
    // Tolerance 1e-3 m / 1e-3 rad over 100 s; the chain only settles into the floor's contact
    // margin (measured 8.8e-5 m) and then stays put.
    let drift = pose0.iter().zip(&pose).map(|(a, b)| (a - b).abs()).fold(0.0f32, f32::max);
    assert!(drift < 1e-3, "the chain drifted by {drift} (pose {pose:?})");
    for m in 0..6 {
        let (vx, vy) = (
            env.chain().link(env.world(), m).velocity.x,
            env.chain().link(env.world(), m).velocity.y,
        );
        assert!(vx.abs() < 1e-3 && vy.abs() < 1e-3, "module {m} still moves at ({vx}, {vy})");
    }
    assert!(
        env.distance().abs() < 1e-3 && paid.abs() < 0.2,
        "distance {} return {paid}",
        env.distance()
    );
}

#[test]
fn motors_never_exceed_their_torque_cap() {
    let mut env = Crawler::new(CrawlerConfig::default()).unwrap();
    let mut rng = Rng::seed(4);
    let mut peak = 0.0f32;
    env.reset(None);
    for k in 0..1_000 {
        if k % 100 == 0 {
            env.reset(None);
        }
        // Hold each random action for two steps, so joints reach their limits and the motors
        // push into them (or lift the chain) at full torque.
        let action = random_action(&mut rng, 5);
        for _ in 0..2 {
            env.step(&action).unwrap();
            peak = peak.max(env.peak_torque());
        }
    }
    println!("peak motor torque {peak} N·m");
    assert!(peak <= 100.0 * (1.0 + 1e-5), "a motor applied {peak} N·m");
    // The cap is reached, so this test sees it bind rather than torques that never come close.
    assert!(peak > 99.0, "motors peaked at {peak} N·m: the cap never bound");
}

#[test]
fn motor_cap_follows_the_config() {
    let config = CrawlerConfig { max_torque: 20.0, ..CrawlerConfig::default() };
    let mut env = Crawler::new(config).unwrap();
    env.reset(None);
    let mut peak = 0.0f32;
    for _ in 0..20 {
        env.step(&vec![1.0; 5]).unwrap();
        peak = peak.max(env.peak_torque());
    }
    assert!(peak <= 20.0 * (1.0 + 1e-5) && peak > 19.0, "peak {peak} N·m with a 20 N·m cap");
}

/// The smallest gap between the capsules of two modules that are not neighbours (negative when
/// they overlap), sampling each capsule's core segment.
fn closest_non_neighbours(env: &Crawler) -> f32 {
    let (half_core, width) =
        ((env.config().module.length - env.config().module.width) / 2.0, env.config().module.width);
    let core = |m: usize| -> Vec<(f32, f32)> {
        let s = env.chain().link(env.world(), m);
        (0..=20)
            .map(|k| {
                let t = half_core * (k as f32 / 10.0 - 1.0);
                (s.position.x + t * s.angle.cos(), s.position.y + t * s.angle.sin())
            })
            .collect()
    };
    let mut gap = f32::MAX;
    for i in 0..6 {
        for j in i + 2..6 {
            for (a, b) in core(i) {
                for (c, d) in core(j) {
                    gap = gap.min(((a - c).powi(2) + (b - d).powi(2)).sqrt() - width);
                }
            }
        }
    }
    gap
}

#[test]
fn a_curled_chain_does_not_pass_through_itself() {
    let mut env = Crawler::new(CrawlerConfig::default()).unwrap();
    env.reset(None);
    let mut gap = f32::MAX;
    // All joints bending the same way at full rate curl the chain into a loop within 2 s; the
    // ends then meet.
    for _ in 0..12 {
        env.step(&vec![1.0; 5]).unwrap();
        gap = gap.min(closest_non_neighbours(&env));
    }
    let angles = env.joint_angles();
    println!("curled: joint angles {angles:?}, closest gap between non-neighbours {gap} m");
    assert!(angles.iter().filter(|a| **a > 1.0).count() >= 3, "the chain did not curl: {angles:?}");
    assert!(gap > -0.03, "two modules overlap by {} m", -gap);
}

/// One thread's share of the random run: the largest speed, spin, floor penetration and joint
/// overshoot seen.
fn random_run(seed: u64, steps: usize) -> [f32; 4] {
    let config = CrawlerConfig { max_speed: 10.0, max_spin: 20.0, ..CrawlerConfig::default() };
    let (limit, half_width, half_core) = (
        config.joint_limit,
        config.module.width / 2.0,
        (config.module.length - config.module.width) / 2.0,
    );
    let mut env = TimeLimit::new(Crawler::new(config).unwrap(), EPISODE_STEPS).unwrap();
    let mut rng = Rng::seed(seed);
    let mut worst = [0.0f32; 4];
    env.reset(None);
    for k in 0..steps {
        let step = env.step(&random_action(&mut rng, 5)).unwrap();
        if let Some(why) = env.inner.diverged() {
            panic!("seed {seed} step {k}: diverged: {why}");
        }
        assert!(
            step.obs.iter().all(|v| v.is_finite()) && step.reward.is_finite(),
            "seed {seed} step {k}: {step:?}"
        );
        let world = env.inner.world();
        for m in 0..6 {
            let s = env.inner.chain().link(world, m);
            worst[0] = worst[0].max(s.velocity.length());
            worst[1] = worst[1].max(s.spin.abs());
            let lowest = s.position.y - half_width - half_core * s.angle.sin().abs();
            worst[2] = worst[2].max(-lowest);
        }
        for a in env.inner.joint_angles() {
            worst[3] = worst[3].max(a.abs() - limit);
        }
        if step.truncated {
            env.reset(None);
        }
    }
    worst
}

#[test]
fn hundred_thousand_random_actions_stay_finite_and_bounded() {
    // Two threads of 50,000 steps (the CI machine has two cores).
    let worst = std::thread::scope(|s| {
        let runs: Vec<_> =
            [1u64, 2].into_iter().map(|seed| s.spawn(move || random_run(seed, 50_000))).collect();
        runs.into_iter()
            .map(|r| r.join().unwrap())
            .fold([0.0f32; 4], |a, b| std::array::from_fn(|i| a[i].max(b[i])))
    });
    println!(
        "over 100,000 random actions: max speed {} m/s, spin {} rad/s, floor penetration {} m, joint overshoot {} rad",
        worst[0], worst[1], worst[2], worst[3]
    );
    assert!(worst[0] < 10.0 && worst[1] < 20.0, "too fast: {worst:?}");
    // Impacts (a lifted part dropped at up to ~3 m/s) sink a module transiently; resting contacts
    // stay within the floor's 1 mm margin (see the zero-action test).
    assert!(worst[2] < 0.03, "a module sank {} m into the floor", worst[2]);
    assert!(worst[3] < 0.1, "a joint overshot its limit by {} rad", worst[3]);
}

#[test]
fn pose_and_observation_have_the_documented_layout() {
    let config = CrawlerConfig { observe_rates: true, ..CrawlerConfig::default() };
    let mut env = Crawler::new(config).unwrap();
    let obs = env.reset(None);
    assert_eq!(obs.len(), 10);
    assert_eq!(env.observation_space().size(), 10);
    assert_eq!(env.action_space().size(), 5);
    let pose = env.pose();
    assert_eq!(pose.len(), 6 * POSE_STRIDE);
    // Front first, 1 m apart, centre of mass at x = 0.
    assert!((pose[0] - 2.5).abs() < 1e-5 && (pose[5 * POSE_STRIDE] + 2.5).abs() < 1e-5, "{pose:?}");
}

#[test]
fn bad_configs_and_actions_are_refused_with_a_reason() {
    let bad = [
        (CrawlerConfig { modules: 1, ..CrawlerConfig::default() }, "modules"),
        (CrawlerConfig { max_torque: f32::NAN, ..CrawlerConfig::default() }, "motor.max_torque"),
        (CrawlerConfig { joint_limit: 4.0, ..CrawlerConfig::default() }, "joint.limit"),
        (CrawlerConfig { action_seconds: 0.0, ..CrawlerConfig::default() }, "action_seconds"),
    ];
    for (config, expected) in bad {
        match Crawler::new(config.clone()) {
            Err(Error::InvalidConfig { field, reason }) => {
                assert_eq!(field, expected, "{config:?} refused for another field: {reason}");
                assert!(!reason.is_empty(), "{field}");
            }
            other => panic!("{config:?} gave {other:?}"),
        }
    }
    let err = CrawlerConfig::from_json(r#"{"modules": 6, "wheels": 2}"#).unwrap_err();
    assert!(err.to_string().contains("wheels"), "{err}");
    assert!(
        CrawlerReward::from_name("sideways").unwrap_err().to_string().contains("paper, forward")
    );

    let mut env = TimeLimit::new(Crawler::new(CrawlerConfig::default()).unwrap(), 3).unwrap();
    env.reset(None);
    for (action, says) in [
        (vec![0.0; 4], "5 joint rates"),
        (vec![0.0, 0.0, 1.5, 0.0, 0.0], "joint rate 2 is 1.5"),
        (vec![0.0, f32::NAN, 0.0, 0.0, 0.0], "joint rate 1 is NaN"),
    ] {
        match env.step(&action) {
            Err(Error::InvalidAction(why)) => {
                assert!(why.contains(says), "'{why}' should say '{says}'")
            }
            other => panic!("{action:?} gave {other:?}"),
        }
    }
    for _ in 0..3 {
        env.step(&vec![0.5; 5]).unwrap();
    }
    assert_eq!(env.step(&vec![0.5; 5]).unwrap_err(), Error::EpisodeOver);
}
