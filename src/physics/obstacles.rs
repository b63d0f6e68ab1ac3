//! Pegs: fixed ones, and movable ones that stay put until pushed harder than their ground
//! friction and then slide.
//!
//! A movable peg's ground friction is exact Coulomb friction, done by the solver: a joint to
//! the ground with every axis free and, on each axis, a velocity motor aiming at 0 whose force
//! is capped at `μ m g` (box-shaped friction: each axis capped on its own). Being implicit, it
//! holds a peg still under any push below the cap, which explicit friction forces cannot.

use rapier2d::prelude::*;
use serde::{Deserialize, Serialize};

use super::{Vec2, World, cos_sin, obstacle_groups};
use crate::error::{Error, Result, check_range};
use crate::rng::Rng;

/// A round peg on the floor.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Peg {
    /// Centre x, m.
    pub x: f32,
    /// Centre y, m.
    pub y: f32,
    /// m.
    pub radius: f32,
    /// Whether a strong enough push moves it (else it is fixed).
    pub movable: bool,
}

/// How movable pegs behave.
#[cfg_attr(feature = "ts", derive(specta::Type))]
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PegPhysics {
    /// kg. Default 0.1.
    pub mass: f32,
    /// Ground friction coefficient: the peg slides once pushed with more than μ m g. Default 0.5.
    pub friction: f32,
    /// m/s², for the friction's normal load. Default 9.81.
    pub g: f32,
}

impl Default for PegPhysics {
    fn default() -> Self {
        PegPhysics { mass: 0.1, friction: 0.5, g: 9.81 }
    }
}

impl PegPhysics {
    /// Refuses settings out of range, naming the field.
    pub fn validate(&self) -> Result<()> {
        check_range("pegs.mass", self.mass as f64, 1e-4, 1e3)?;
        check_range("pegs.friction", self.friction as f64, 0.0, 10.0)?;
        check_range("pegs.g", self.g as f64, 0.0, 100.0)
    }

    /// The push a movable peg resists before it slides, N (per axis).
    pub fn breakaway_force(&self) -> f32 {
        self.friction * self.mass * self.g
    }
}

/// Random pegs in a ring around a centre, no closer to each other than `gap` (surface to surface).
#[cfg_attr(feature = "ts", derive(specta::Type))]
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ScatterConfig {
    /// Pegs wanted; fewer are placed when the ring is full. Default 30.
    pub count: usize,
    /// m. Default 0.025 (plastic pipes).
    pub radius: f32,
    /// Smallest gap between two pegs, m. Default 0.09 (1.5 × the default 0.06 m body width).
    pub gap: f32,
    /// Share of pegs that are movable. Default 0.3.
    pub movable_fraction: f64,
    /// Ring around the centre, m. Default 0.25 to 1.1.
    pub inner: f32,
    /// The ring's outer radius, m.
    pub outer: f32,
}

impl Default for ScatterConfig {
    fn default() -> Self {
        ScatterConfig {
            count: 30,
            radius: 0.025,
            gap: 0.09,
            movable_fraction: 0.3,
            inner: 0.25,
            outer: 1.1,
        }
    }
}

impl ScatterConfig {
    /// Refuses settings out of range, naming the field.
    pub fn validate(&self) -> Result<()> {
        check_range("pegs.count", self.count as f64, 0.0, 2000.0)?;
        check_range("pegs.radius", self.radius as f64, 1e-3, 1.0)?;
        check_range("pegs.gap", self.gap as f64, 0.0, 10.0)?;
        check_range("pegs.movable_fraction", self.movable_fraction, 0.0, 1.0)?;
        check_range("pegs.inner", self.inner as f64, 0.0, 100.0)?;
        check_range("pegs.outer", self.outer as f64, 0.0, 100.0)?;
        if self.outer <= self.inner {
            return Err(Error::config(
                "pegs.outer",
                format!("must be larger than inner ({} m), got {} m", self.inner, self.outer),
            ));
        }
        Ok(())
    }

    /// Dart throwing: uniform candidates in the ring, kept when they clear the other pegs by
    /// `gap` and every keep-out disc `(centre, radius)` by `gap`.
    pub fn scatter(
        &self,
        centre: Vec2,
        keep_out: &[(Vec2, f32)],
        rng: &mut Rng,
    ) -> Result<Vec<Peg>> {
        self.validate()?;
        let mut pegs: Vec<Peg> = Vec::with_capacity(self.count);
        let spacing = 2.0 * self.radius + self.gap;
        let (r0, r1) = (self.inner * self.inner, self.outer * self.outer);
        for _ in 0..self.count * 200 {
            if pegs.len() == self.count {
                break;
            }
            // Uniform over the ring's area: radius from the square root of a uniform r².
            let r = libm::sqrtf(r0 + (r1 - r0) * rng.unit_f32());
            let (c, s) = cos_sin(2.0 * std::f32::consts::PI * rng.unit_f32());
            let p = centre + Vec2::new(c, s) * r;
            let clear_pegs = pegs.iter().all(|q| (Vec2::new(q.x, q.y) - p).length() >= spacing);
            let clear_zones =
                keep_out.iter().all(|(z, zr)| (*z - p).length() >= zr + self.radius + self.gap);
            if clear_pegs && clear_zones {
                pegs.push(Peg { x: p.x, y: p.y, radius: self.radius, movable: false });
            }
        }
        for peg in pegs.iter_mut() {
            peg.movable = rng.chance(self.movable_fraction);
        }
        Ok(pegs)
    }
}

/// Built pegs: one body each, and the ground body movable pegs are tied to.
#[derive(Clone, Debug)]
pub struct Pegs {
    pegs: Vec<Peg>,
    bodies: Vec<RigidBodyHandle>,
}

impl Pegs {
    /// Puts `pegs` into the world, the movable ones held by friction-like motors.
    pub fn build(world: &mut World, pegs: &[Peg], physics: &PegPhysics) -> Result<Pegs> {
        physics.validate()?;
        let ground = world.rapier.bodies.insert(RigidBodyBuilder::fixed().build());
        let mut bodies = Vec::with_capacity(pegs.len());
        for peg in pegs {
            let at = Vec2::new(peg.x, peg.y);
            let body =
                if peg.movable { RigidBodyBuilder::dynamic() } else { RigidBodyBuilder::fixed() };
            let handle = world.rapier.bodies.insert(body.translation(at).build());
            let collider = ColliderBuilder::ball(peg.radius)
                .mass(physics.mass)
                .collision_groups(obstacle_groups())
                .friction(0.3)
                .build();
            world.rapier.colliders.insert_with_parent(collider, handle, &mut world.rapier.bodies);
            if peg.movable {
                let cap = physics.breakaway_force();
                // Damping far above m/dt makes each motor stop the peg within one step when it can.
                let damping = 1e3 * physics.mass / world.dt();
                let mut joint = GenericJointBuilder::new(JointAxesMask::empty())
                    .local_anchor1(at)
                    .contacts_enabled(false);
                for axis in [JointAxis::LinX, JointAxis::LinY, JointAxis::AngX] {
                    let axis_cap = if axis == JointAxis::AngX { cap * peg.radius } else { cap };
                    joint = joint
                        .motor_model(axis, MotorModel::ForceBased)
                        .motor_velocity(axis, 0.0, damping)
                        .motor_max_force(axis, axis_cap);
                }
                world.rapier.impulse_joints.insert(ground, handle, joint.build(), true);
            }
            bodies.push(handle);
        }
        Ok(Pegs { pegs: pegs.to_vec(), bodies })
    }

    /// The pegs as placed.
    pub fn placed(&self) -> &[Peg] {
        &self.pegs
    }

    /// Pegs placed.
    pub fn len(&self) -> usize {
        self.pegs.len()
    }

    /// True when there are none.
    pub fn is_empty(&self) -> bool {
        self.pegs.is_empty()
    }

    /// The pegs where they are now.
    pub fn current(&self, world: &World) -> Vec<Peg> {
        self.pegs
            .iter()
            .zip(&self.bodies)
            .map(|(peg, &h)| {
                let p = world.rapier.bodies[h].translation();
                Peg { x: p.x, y: p.y, ..*peg }
            })
            .collect()
    }

    /// Peg `i`'s body in the world.
    pub fn body(&self, i: usize) -> RigidBodyHandle {
        self.bodies[i]
    }
}
