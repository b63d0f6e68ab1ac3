//! A planar chain undulating on isotropic ground friction makes no net progress; with wheel-like
//! anisotropic friction (lateral ≫ longitudinal) the same gait moves it forward.

use snakelab::physics::chain::{Chain, ChainSpec, JointSpec, LinkSpec, MotorSpec, Placement};
use snakelab::physics::ground::{FrictionModel, GroundConfig, LinkGround};
use snakelab::physics::{World, WorldConfig};

/// Drives a travelling wave through six stiff position motors for `seconds`; returns the
/// centre of mass's displacement, m.
fn undulate(model: FrictionModel, seconds: f64) -> f32 {
    let mut world = World::new(&WorldConfig::default()).unwrap();
    let joint = JointSpec {
        limit: None,
        motor: Some(MotorSpec { stiffness: 2.0, damping: 0.05, max_torque: None }),
    };
    let chain = Chain::build(
        &mut world,
        &ChainSpec::uniform(6, LinkSpec::default(), joint),
        Placement { x: 0.0, y: 0.0, heading: 0.0 },
    )
    .unwrap();
    let ground = GroundConfig::uniform(LinkGround { model, wheel_speed: 0.0 });
    ground.check_stable(world.dt(), &[0.15; 6]).unwrap();
    let start = chain.centre_of_mass(&world);
    let (amplitude, omega, lag) =
        (0.5f32, 2.0 * std::f32::consts::PI * 0.5, 2.0 * std::f32::consts::PI / 5.0);
    while world.time() < seconds {
        let t = world.time() as f32;
        for i in 0..chain.joint_count() {
            let phase = omega * t - lag * i as f32;
            chain.set_joint_target(
                &mut world,
                i,
                amplitude * libm::sinf(phase),
                amplitude * omega * libm::cosf(phase),
            );
        }
        world.clear_forces();
        ground.apply(&mut world, &chain);
        world.step();
    }
    (chain.centre_of_mass(&world) - start).length()
}

#[test]
fn isotropic_viscous_friction_gives_no_progress_and_anisotropic_does() {
    let iso = undulate(FrictionModel::Viscous { c_t: 4.0, c_n: 4.0 }, 8.0);
    let aniso = undulate(FrictionModel::Viscous { c_t: 1.0, c_n: 12.0 }, 8.0);
    println!("8 s of undulation: isotropic {iso:.5} m, anisotropic {aniso:.4} m");
    assert!(iso < 0.002, "isotropic friction moved the chain by {iso} m");
    assert!(
        aniso > 0.05 && aniso > 50.0 * iso,
        "anisotropic friction moved it only {aniso} m (isotropic {iso} m)"
    );
}

#[test]
fn isotropic_coulomb_friction_gives_far_less_progress_than_anisotropic() {
    let iso = undulate(FrictionModel::Coulomb { mu_t: 0.5, mu_n: 0.5, eps: 0.05 }, 8.0);
    let aniso = undulate(FrictionModel::Coulomb { mu_t: 0.1, mu_n: 0.9, eps: 0.05 }, 8.0);
    println!("8 s of undulation (Coulomb): isotropic {iso:.5} m, anisotropic {aniso:.4} m");
    assert!(aniso > 0.05 && aniso > 10.0 * iso, "anisotropic {aniso} m vs isotropic {iso} m");
}

#[test]
fn friction_too_stiff_for_the_step_is_refused() {
    let ground = GroundConfig::uniform(LinkGround {
        model: FrictionModel::Viscous { c_t: 1.0, c_n: 100.0 },
        wheel_speed: 0.0,
    });
    let err = ground.check_stable(0.005, &[0.15; 6]).unwrap_err();
    assert!(err.to_string().contains("unstable"), "{err}");
}
