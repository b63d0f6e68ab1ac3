//! Rigid-body building blocks on rapier2d, shared by the physical robots: a [`World`] with a fixed
//! step, [`chain`]s of links and revolute joints, per-link [`ground`] friction for top-view robots,
//! the two-wire tail pulley ([`wires`]) and pegs as [`obstacles`].
//!
//! Conventions: SI units; link 0 is the front of a chain and lies along its local +x; joint `i`
//! joins link `i` to link `i + 1` and its angle is `φ_i − φ_{i+1}` (positive: the front part turned
//! counter-clockwise, i.e. to the left when seen from above). Rapier's user forces persist
//! between steps, so every component that adds forces does so after [`World::clear_forces`].
//!
//! Joints are rapier impulse joints: for a 6-link chain they stepped about 3× faster than
//! multibody joints here (wasm 75–135k vs 28–34k steps/s). The same blocks serve a side-view
//! robot (gravity in [`WorldConfig`], its own ground collider, velocity motors: a [`chain::MotorSpec`]
//! with zero stiffness) and torque-controlled joints (no motor, [`chain::Chain::add_joint_torque`]).
//!
//! rapier2d is built with `enhanced-determinism` and our own transcendental functions go through
//! `libm`, so the same seed gives bit-identical states natively and in wasm.

pub mod chain;
pub mod ground;
pub mod obstacles;
pub mod wires;

use rapier2d::prelude::*;
use serde::{Deserialize, Serialize};

use crate::error::{Result, check_range};

pub use rapier2d::math::Vector as Vec2;

/// Collision group of robot links: links never collide with each other, only with obstacles.
pub(crate) const ROBOT_GROUP: Group = Group::GROUP_1;
/// Collision group of obstacles.
pub(crate) const OBSTACLE_GROUP: Group = Group::GROUP_2;

/// Stepping parameters.
#[cfg_attr(feature = "ts", derive(specta::Type))]
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct WorldConfig {
    /// Physics step in seconds. Default 1/200.
    pub dt: f64,
    /// Rapier's velocity-solver iterations per step. Default 4 (rapier's default).
    pub solver_iterations: usize,
    /// Gravity, m/s² (top-view robots use zero; ground friction carries the weight). Default (0, 0).
    pub gravity: [f32; 2],
}

impl Default for WorldConfig {
    fn default() -> Self {
        WorldConfig { dt: 1.0 / 200.0, solver_iterations: 4, gravity: [0.0, 0.0] }
    }
}

impl WorldConfig {
    /// Refuses settings out of range, naming the field.
    pub fn validate(&self) -> Result<()> {
        check_range("world.dt", self.dt, 1e-4, 0.05)?;
        check_range("world.solver_iterations", self.solver_iterations as f64, 1.0, 64.0)?;
        check_range("world.gravity[0]", self.gravity[0] as f64, -100.0, 100.0)?;
        check_range("world.gravity[1]", self.gravity[1] as f64, -100.0, 100.0)
    }
}

/// A rapier world stepped at a fixed `dt`, with its clock.
pub struct World {
    /// The rapier world the bodies, colliders and joints live in.
    pub rapier: PhysicsWorld,
    /// The configured step, kept in f64 so that the clock reads whole numbers of seconds.
    dt: f64,
    steps: u64,
}

impl World {
    /// An empty world; refuses an invalid config.
    pub fn new(config: &WorldConfig) -> Result<World> {
        config.validate()?;
        let mut rapier = PhysicsWorld::new();
        rapier.gravity = Vec2::new(config.gravity[0], config.gravity[1]);
        rapier.integration_parameters.dt = config.dt as f32;
        rapier.integration_parameters.num_solver_iterations = config.solver_iterations;
        Ok(World { rapier, dt: config.dt, steps: 0 })
    }

    /// The step, s.
    pub fn dt(&self) -> f32 {
        self.rapier.integration_parameters.dt
    }

    /// Simulated seconds since the world was built.
    pub fn time(&self) -> f64 {
        self.steps as f64 * self.dt
    }

    /// Steps taken.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// Drops every user force and torque (rapier keeps them from one step to the next).
    pub fn clear_forces(&mut self) {
        for (_, body) in self.rapier.bodies.iter_mut() {
            if body.is_dynamic() {
                body.reset_forces(false);
                body.reset_torques(false);
            }
        }
    }

    /// Advances the world one step.
    pub fn step(&mut self) {
        self.rapier.step();
        self.steps += 1;
    }

    /// The first body whose state is not finite or moves faster than the given limits, as a
    /// sentence; `None` when every body is sane.
    pub(crate) fn check_sane(&self, max_speed: f32, max_spin: f32) -> Option<String> {
        for (handle, body) in self.rapier.bodies.iter() {
            let p = body.translation();
            let v = body.linvel();
            let w = body.angvel();
            let a = body.rotation().angle();
            if !(p.x.is_finite()
                && p.y.is_finite()
                && v.x.is_finite()
                && v.y.is_finite()
                && w.is_finite()
                && a.is_finite())
            {
                return Some(format!(
                    "body {} has a non-finite state at t = {:.3} s",
                    handle.into_raw_parts().0,
                    self.time()
                ));
            }
            let speed = v.length();
            if speed > max_speed {
                return Some(format!(
                    "body {} moves at {speed:.3e} m/s (limit {max_speed}) at t = {:.3} s",
                    handle.into_raw_parts().0,
                    self.time()
                ));
            }
            if w.abs() > max_spin {
                return Some(format!(
                    "body {} spins at {w:.3e} rad/s (limit {max_spin}) at t = {:.3} s",
                    handle.into_raw_parts().0,
                    self.time()
                ));
            }
        }
        None
    }
}

/// `a` wrapped into `(-π, π]`.
pub(crate) fn wrap_angle(a: f32) -> f32 {
    let two_pi = 2.0 * std::f32::consts::PI;
    let w = a - two_pi * libm::floorf((a + std::f32::consts::PI) / two_pi);
    if w <= -std::f32::consts::PI { w + two_pi } else { w }
}

/// `(cos a, sin a)` through libm, so every target agrees bit for bit.
pub(crate) fn cos_sin(a: f32) -> (f32, f32) {
    (libm::cosf(a), libm::sinf(a))
}

/// The collision groups of robot links (they touch obstacles, not each other).
pub(crate) fn robot_groups() -> InteractionGroups {
    InteractionGroups::new(ROBOT_GROUP, OBSTACLE_GROUP, InteractionTestMode::And)
}

/// The collision groups of robot links that also touch each other (a chain whose far-apart
/// links must not pass through each other).
pub(crate) fn self_colliding_groups() -> InteractionGroups {
    InteractionGroups::new(ROBOT_GROUP, OBSTACLE_GROUP | ROBOT_GROUP, InteractionTestMode::And)
}

/// A fixed floor: the half-plane below `y = height` (side view), an obstacle for the robots, with
/// Coulomb coefficient `friction` (rapier averages it with the other collider's). Returns its
/// collider.
pub(crate) fn add_floor(world: &mut World, height: f32, friction: f32) -> Result<ColliderHandle> {
    check_range("floor.height", height as f64, -1e4, 1e4)?;
    check_range("floor.friction", friction as f64, 0.0, 10.0)?;
    let floor = ColliderBuilder::new(SharedShape::halfspace(Vec2::Y))
        .translation(Vec2::new(0.0, height))
        .friction(friction)
        .collision_groups(obstacle_groups());
    Ok(world.rapier.insert_collider(floor, None))
}

/// The collision groups of obstacles (they touch robots and each other).
pub(crate) fn obstacle_groups() -> InteractionGroups {
    InteractionGroups::new(OBSTACLE_GROUP, ROBOT_GROUP | OBSTACLE_GROUP, InteractionTestMode::And)
}
