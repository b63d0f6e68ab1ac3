//! The serpent builds the body its design describes (lengths, masses), refuses designs outside
//! the box with a message naming the segment, pays the paper's reward, and moves only on
//! anisotropic friction.

use snakelab::Error;
use snakelab::env::Env;
use snakelab::env::serpent::{
    JOINTS, MAX_VARIABLE_LENGTH, OBS_DIM, SEGMENTS, SerpentConfig, SerpentEnv,
};
use snakelab::physics::ground::{FrictionModel, GroundConfig, LinkGround};

const MID: [f64; SEGMENTS] = [0.07; SEGMENTS];

#[test]
fn a_design_outside_the_box_is_refused_with_a_clear_message() {
    let config = SerpentConfig::default();
    let mut too_long = MID;
    too_long[3] = 0.2;
    let err = SerpentEnv::new(config.clone(), &too_long).err().expect("refused").to_string();
    assert!(err.contains("segment 3") && err.contains("0.2") && err.contains("outside"), "{err}");
    let mut negative = MID;
    negative[0] = -0.01;
    let err = SerpentEnv::new(config.clone(), &negative).err().expect("refused");
    assert!(matches!(&err, Error::InvalidDesign(why) if why.contains("segment 0")), "{err}");
    let mut nan = MID;
    nan[7] = f64::NAN;
    let err = SerpentEnv::new(config.clone(), &nan).err().expect("refused").to_string();
    assert!(err.contains("segment 7") && err.contains("NaN"), "{err}");
    let err = SerpentEnv::new(config.clone(), &[0.05; 7]).err().expect("refused").to_string();
    assert!(err.contains("8 segment lengths") && err.contains("got 7"), "{err}");
    let mut env = SerpentEnv::new(config, &MID).expect("env");
    let err = env.set_design(&too_long).unwrap_err();
    assert!(matches!(&err, Error::InvalidDesign(why) if why.contains("segment 3")), "{err}");
    assert_eq!(env.design(), &MID, "a refused design leaves the old one in place");
    assert!(SerpentEnv::new(SerpentConfig::default(), &[0.0; SEGMENTS]).is_ok());
    assert!(SerpentEnv::new(SerpentConfig::default(), &[MAX_VARIABLE_LENGTH; SEGMENTS]).is_ok());
}

#[test]
fn a_new_design_rebuilds_the_body_with_its_lengths_and_masses() {
    let config = SerpentConfig::default();
    let mut env = SerpentEnv::new(config.clone(), &MID).expect("env");
    let design = [0.0, 0.02, 0.04, 0.06, 0.08, 0.1, 0.12, 0.149];
    env.set_design(&design).expect("new design");
    env.reset(None);
    let body = env.body();
    assert_eq!(body.links.len(), SEGMENTS);
    for (i, (link, x)) in body.links.iter().zip(design).enumerate() {
        let length = config.connector_length + x as f32;
        let mass = config.servo_mass + config.density * x as f32;
        assert!(
            (link.length - length).abs() < 1e-6,
            "segment {i}: length {} != {length}",
            link.length
        );
        assert!((link.mass - mass).abs() < 1e-6, "segment {i}: mass {} != {mass}", link.mass);
    }
    // The built bodies carry those masses, and the chain lies straight with its tip at the origin.
    let world = env.world();
    for (h, link) in env.chain().link_handles().iter().zip(&body.links) {
        assert!((world.rapier.bodies[*h].mass() - link.mass).abs() < 1e-5);
    }
    let pose = env.pose();
    let total: f32 = body.links.iter().map(|l| l.length).sum();
    let tail_centre = -(total - body.links[7].length / 2.0);
    assert!(
        (pose[21] - tail_centre).abs() < 1e-5 && pose[22].abs() < 1e-6,
        "tail at {:?}",
        &pose[21..24]
    );
    let obs = env.reset(None);
    assert_eq!(obs.len(), OBS_DIM);
    assert_eq!(obs[OBS_DIM - SEGMENTS], -1.0);
    assert_eq!(obs[OBS_DIM - 1], 1.0);
    assert_eq!(obs, SerpentEnv::start_observation(&config, &design));
}

#[test]
fn the_reward_is_the_papers() {
    let d: f32 = 2.0;
    let r = SerpentEnv::reward(d, &[1.0, -0.5, 0.0, 0.0, 0.0, 0.0, 0.0]);
    let d2 = d as f64 * d as f64;
    let expected = 0.8 * (-d2 - (d2 + 1e-3).ln()) - 0.2 * (1.5 / 7.0);
    assert!((r - expected).abs() < 1e-9, "{r} vs {expected}");
    let mut env = SerpentEnv::new(SerpentConfig::default(), &MID).expect("env");
    env.reset(None);
    let err = env.step(&vec![0.0; JOINTS - 1]).unwrap_err();
    assert!(matches!(&err, Error::InvalidAction(why) if why.contains("got 6")), "{err}");
    let err = env.step(&vec![1.5; JOINTS]).unwrap_err();
    assert!(matches!(&err, Error::InvalidAction(why) if why.contains("torque 1.5")), "{err}");
    let step = env.step(&vec![0.0; JOINTS]).expect("step");
    let d0 = (2.0f64 * 2.0 + 2.0 * 2.0).sqrt() as f32;
    assert!(
        (step.reward - SerpentEnv::reward(d0, &[0.0; JOINTS])).abs() < 1e-3,
        "at rest the reward is the start distance's"
    );
}

/// A travelling wave of joint torques (amplitude 0.2, 1 Hz, a fifth of a period between
/// joints) for 20 s; returns how far the centre of mass moved in the last 15 s (after the start's
/// transient), m.
fn crawl(ground: GroundConfig) -> f32 {
    let config = SerpentConfig { ground, episode_steps: 10_000, ..SerpentConfig::default() };
    let mut env = SerpentEnv::new(config.clone(), &MID).expect("env");
    env.reset(None);
    let mut start = env.chain().centre_of_mass(env.world());
    for k in 0..400 {
        if k == 100 {
            start = env.chain().centre_of_mass(env.world());
        }
        let t = k as f64 * config.control_period;
        let action: Vec<f32> = (0..JOINTS)
            .map(|i| (2.0 * std::f64::consts::PI * (t - 0.2 * i as f64)).sin() as f32 * 0.2)
            .collect();
        env.step(&action).expect("step");
        assert!(env.diverged().is_none(), "{:?}", env.diverged());
    }
    (env.chain().centre_of_mass(env.world()) - start).length()
}

#[test]
fn isotropic_friction_cannot_propel_the_serpent_and_anisotropic_does() {
    let coulomb = |mu_t, mu_n| {
        GroundConfig::uniform(LinkGround {
            model: FrictionModel::Coulomb { mu_t, mu_n, eps: 0.05 },
            wheel_speed: 0.0,
        })
    };
    let aniso = crawl(SerpentConfig::default().ground);
    let iso = crawl(coulomb(0.45, 0.45));
    println!("15 s of a torque wave: anisotropic {aniso:.3} m, isotropic {iso:.3} m");
    assert!(aniso > 0.2, "anisotropic friction moved the serpent only {aniso} m");
    assert!(aniso > 8.0 * iso, "isotropic {iso} m vs anisotropic {aniso} m");
}

#[test]
fn full_torque_on_every_joint_keeps_the_joints_inside_their_limits() {
    for design in [[0.0; SEGMENTS], [MAX_VARIABLE_LENGTH; SEGMENTS]] {
        let config = SerpentConfig::default();
        let mut env = SerpentEnv::new(config.clone(), &design).expect("env");
        env.reset(None);
        let mut worst: f32 = 0.0;
        for k in 0..200 {
            // Curl one way and the other, then alternate joints against each other.
            let s = if (k / 10) % 2 == 0 { 1.0 } else { -1.0 };
            let action: Vec<f32> =
                (0..JOINTS).map(|i| if k < 100 || i % 2 == 0 { s } else { -s }).collect();
            env.step(&action).expect("step");
            assert!(env.diverged().is_none(), "design {design:?}, step {k}: {:?}", env.diverged());
            worst = env.chain().joint_angles(env.world()).iter().fold(worst, |w, a| w.max(a.abs()));
        }
        assert!(
            worst < config.joint_limit + 0.1,
            "design {design:?}: a joint reached {worst} rad (limit {})",
            config.joint_limit
        );
    }
}
