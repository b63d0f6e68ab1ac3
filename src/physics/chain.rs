//! Chains of links joined by revolute joints, built front to back along the chain's local +x.
//!
//! Each joint can carry a rapier motor with [`MotorModel::ForceBased`], so stiffness and damping
//! are in physical units (N·m/rad, N·m·s/rad). A passive joint with a rubber spring is a motor
//! that targets 0 rad; an actuated joint changes its motor's target; a torque-controlled joint
//! has no motor and gets torques through [`Chain::add_joint_torque`].

use rapier2d::prelude::*;
use serde::{Deserialize, Serialize};

use super::{Vec2, World, cos_sin, robot_groups, self_colliding_groups, wrap_angle};
use crate::error::{Error, Result, check_range};

/// The outline of one link.
#[cfg_attr(feature = "ts", derive(specta::Type))]
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum LinkShape {
    /// A `length × width` rectangle. The default.
    #[default]
    Box,
    /// An acute triangle pointing forward (+x), `width` wide at its back: a head that slides
    /// off obstacles.
    Wedge,
    /// A stadium `length` long tip to tip and `width` thick (a rectangle with half-discs of
    /// radius `width / 2` at both ends): a module that can roll over its ends on a floor.
    Capsule,
}

/// One link's body: its size, mass, shape and friction.
#[cfg_attr(feature = "ts", derive(specta::Type))]
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct LinkSpec {
    /// Along the chain, m. Default 0.1.
    pub length: f32,
    /// Across the chain, m. Default 0.06.
    pub width: f32,
    /// kg. Default 0.15.
    pub mass: f32,
    /// Default [`LinkShape::Box`].
    pub shape: LinkShape,
    /// Coulomb coefficient against colliders (rapier combines the two coefficients of a contact
    /// with its default rule, their average). Default 0.3.
    pub friction: f32,
}

impl Default for LinkSpec {
    fn default() -> Self {
        LinkSpec { length: 0.1, width: 0.06, mass: 0.15, shape: LinkShape::Box, friction: 0.3 }
    }
}

impl LinkSpec {
    /// Refuses settings out of range, naming the field.
    pub fn validate(&self) -> Result<()> {
        check_range("link.length", self.length as f64, 1e-3, 10.0)?;
        check_range("link.width", self.width as f64, 1e-3, 10.0)?;
        check_range("link.mass", self.mass as f64, 1e-4, 1e3)?;
        check_range("link.friction", self.friction as f64, 0.0, 10.0)?;
        if self.shape == LinkShape::Capsule && self.width >= self.length {
            return Err(Error::config(
                "link.width",
                format!("a capsule must be longer ({}) than thick ({})", self.length, self.width),
            ));
        }
        Ok(())
    }

    /// Moment of inertia about the centre of mass, kg·m² (what rapier computes from the shape).
    pub fn inertia(&self) -> f32 {
        let (l, w) = (self.length, self.width);
        match self.shape {
            LinkShape::Box => self.mass * (l * l + w * w) / 12.0,
            // Isosceles triangle: I about its centroid = m (l²/18 + w²/24) for base w, height l.
            LinkShape::Wedge => self.mass * (l * l / 18.0 + w * w / 24.0),
            LinkShape::Capsule => {
                // A (l − w) × w rectangle plus two half-discs of radius r = w/2, mass by area.
                let (r, a) = (w / 2.0, l - w);
                let pi = std::f32::consts::PI;
                let density = self.mass / (a * w + pi * r * r);
                let rect = density * a * w * (a * a + w * w) / 12.0;
                // Half-disc: I about its flat side's centre is m r²/4; its centroid sits 4r/3π from
                // that side; shift to the centroid, then out to a/2 + 4r/3π from the centre.
                let half = density * pi * r * r / 2.0;
                let d = 4.0 * r / (3.0 * pi);
                let own = half * r * r / 4.0 - half * d * d;
                rect + 2.0 * (own + half * (a / 2.0 + d) * (a / 2.0 + d))
            }
        }
    }
}

/// A joint motor in physical units.
#[cfg_attr(feature = "ts", derive(specta::Type))]
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MotorSpec {
    /// Position gain, N·m/rad. Default 0.03 (a soft rubber band).
    pub stiffness: f32,
    /// Velocity gain, N·m·s/rad. Default 0.003.
    pub damping: f32,
    /// Torque limit, N·m; `None` for unlimited. Default `None`.
    pub max_torque: Option<f32>,
}

impl Default for MotorSpec {
    fn default() -> Self {
        MotorSpec { stiffness: 0.03, damping: 0.003, max_torque: None }
    }
}

impl MotorSpec {
    /// Refuses settings out of range, naming the field.
    pub fn validate(&self) -> Result<()> {
        check_range("motor.stiffness", self.stiffness as f64, 0.0, 1e6)?;
        check_range("motor.damping", self.damping as f64, 0.0, 1e6)?;
        if let Some(t) = self.max_torque {
            check_range("motor.max_torque", t as f64, 0.0, 1e6)?;
        }
        Ok(())
    }
}

/// The joints between neighbouring links: their limit and spring.
#[cfg_attr(feature = "ts", derive(specta::Type))]
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct JointSpec {
    /// Symmetric limit ±`limit` rad; `None` for free rotation. Default 45° (0.785 rad).
    pub limit: Option<f32>,
    /// Motor (spring) on the joint; `None` for a free or torque-controlled joint.
    /// Default: a rubber spring, [`MotorSpec::default`].
    pub motor: Option<MotorSpec>,
}

impl Default for JointSpec {
    fn default() -> Self {
        JointSpec { limit: Some(std::f32::consts::FRAC_PI_4), motor: Some(MotorSpec::default()) }
    }
}

impl JointSpec {
    /// Refuses settings out of range, naming the field.
    pub fn validate(&self) -> Result<()> {
        if let Some(l) = self.limit {
            check_range("joint.limit", l as f64, 0.0, std::f64::consts::PI)?;
        }
        if let Some(m) = &self.motor {
            m.validate()?;
        }
        Ok(())
    }
}

/// What to build: links front to back, and one joint spec for every joint.
#[cfg_attr(feature = "ts", derive(specta::Type))]
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ChainSpec {
    /// Front to back. Default: six 0.1 m × 0.06 m, 0.15 kg links, the first a wedge.
    pub links: Vec<LinkSpec>,
    /// Default [`JointSpec::default`].
    pub joint: JointSpec,
    /// Links that are not neighbours collide with each other (neighbours never do: their joint
    /// disables their contacts). Default false (links touch obstacles only).
    pub self_collision: bool,
}

impl Default for ChainSpec {
    fn default() -> Self {
        let mut links = vec![LinkSpec::default(); 6];
        links[0].shape = LinkShape::Wedge;
        ChainSpec { links, joint: JointSpec::default(), self_collision: false }
    }
}

impl ChainSpec {
    /// `n` identical box links.
    pub fn uniform(n: usize, link: LinkSpec, joint: JointSpec) -> ChainSpec {
        ChainSpec { links: vec![link; n], joint, self_collision: false }
    }

    /// Refuses settings out of range, naming the field.
    pub fn validate(&self) -> Result<()> {
        if self.links.len() < 2 || self.links.len() > 64 {
            return Err(Error::config(
                "chain.links",
                format!("needs 2..=64 links, got {}", self.links.len()),
            ));
        }
        for l in &self.links {
            l.validate()?;
        }
        self.joint.validate()
    }

    /// The links' summed length, m.
    pub fn total_length(&self) -> f32 {
        self.links.iter().map(|l| l.length).sum()
    }
}

/// Where a chain starts: the front link's front end, and the heading the chain points along.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Placement {
    /// The front tip's x, m.
    pub x: f32,
    /// The front tip's y, m.
    pub y: f32,
    /// The direction the chain points along, rad.
    pub heading: f32,
}

/// A built chain: body and joint handles into a [`World`].
#[derive(Clone, Debug)]
pub struct Chain {
    spec: ChainSpec,
    links: Vec<RigidBodyHandle>,
    joints: Vec<ImpulseJointHandle>,
}

/// One link's state, read from the world.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinkState {
    /// The link's centre, m.
    pub position: Vec2,
    /// Its heading, rad.
    pub angle: f32,
    /// Its centre's velocity, m/s.
    pub velocity: Vec2,
    /// Its angular velocity, rad/s.
    pub spin: f32,
}

impl Chain {
    /// Builds the chain straight, pointing along `at.heading`, with its front tip at `(at.x, at.y)`.
    /// Links sleep never (the ground forces act every step).
    pub fn build(world: &mut World, spec: &ChainSpec, at: Placement) -> Result<Chain> {
        spec.validate()?;
        let (c, s) = cos_sin(at.heading);
        let dir = Vec2::new(c, s);
        let mut along = 0.0f32;
        let mut links = Vec::with_capacity(spec.links.len());
        for link in &spec.links {
            let centre = Vec2::new(at.x, at.y) - dir * (along + link.length / 2.0);
            along += link.length;
            let body = RigidBodyBuilder::dynamic()
                .translation(centre)
                .rotation(at.heading)
                .can_sleep(false)
                .build();
            let handle = world.rapier.bodies.insert(body);
            let (hl, hw) = (link.length / 2.0, link.width / 2.0);
            let shape = match link.shape {
                LinkShape::Box => ColliderBuilder::cuboid(hl, hw),
                LinkShape::Wedge => ColliderBuilder::triangle(
                    Vec2::new(hl, 0.0),
                    Vec2::new(-hl, hw),
                    Vec2::new(-hl, -hw),
                ),
                LinkShape::Capsule => ColliderBuilder::capsule_x(hl - hw, hw),
            };
            // A wedge's centroid is a third of the way from its base, not at the body origin:
            // give the body the intended mass and inertia directly.
            let collider = shape
                .mass_properties(MassProperties::new(Vec2::ZERO, link.mass, link.inertia()))
                .collision_groups(if spec.self_collision {
                    self_colliding_groups()
                } else {
                    robot_groups()
                })
                .friction(link.friction)
                .build();
            world.rapier.colliders.insert_with_parent(collider, handle, &mut world.rapier.bodies);
            links.push(handle);
        }
        let mut joints = Vec::with_capacity(links.len() - 1);
        for i in 0..links.len() - 1 {
            let (front, back) = (&spec.links[i], &spec.links[i + 1]);
            // body1 = the back link, body2 = the front link, so rapier's angle is φ_front − φ_back.
            let mut joint = RevoluteJointBuilder::new()
                .local_anchor1(Vec2::new(back.length / 2.0, 0.0))
                .local_anchor2(Vec2::new(-front.length / 2.0, 0.0))
                .contacts_enabled(false);
            if let Some(limit) = spec.joint.limit {
                joint = joint.limits([-limit, limit]);
            }
            if let Some(m) = &spec.joint.motor {
                joint = joint.motor_model(MotorModel::ForceBased).motor_position(
                    0.0,
                    m.stiffness,
                    m.damping,
                );
                if let Some(t) = m.max_torque {
                    joint = joint.motor_max_force(t);
                }
            }
            joints.push(world.rapier.impulse_joints.insert(links[i + 1], links[i], joint, true));
        }
        Ok(Chain { spec: spec.clone(), links, joints })
    }

    /// The specification it was built from.
    pub fn spec(&self) -> &ChainSpec {
        &self.spec
    }

    /// Links, front first.
    pub fn link_count(&self) -> usize {
        self.links.len()
    }

    /// Joints (one fewer than links).
    pub fn joint_count(&self) -> usize {
        self.joints.len()
    }

    /// The links' bodies in the world, front first.
    pub fn link_handles(&self) -> &[RigidBodyHandle] {
        &self.links
    }

    /// Link `i`'s state now (`i` below [`Chain::link_count`]).
    pub fn link(&self, world: &World, i: usize) -> LinkState {
        let b = &world.rapier.bodies[self.links[i]];
        LinkState {
            position: b.translation(),
            angle: b.rotation().angle(),
            velocity: b.linvel(),
            spin: b.angvel(),
        }
    }

    /// Joint angles `φ_i − φ_{i+1}`, each wrapped into (−π, π].
    pub fn joint_angles(&self, world: &World) -> Vec<f32> {
        let angles: Vec<f32> =
            self.links.iter().map(|&h| world.rapier.bodies[h].rotation().angle()).collect();
        angles.windows(2).map(|w| wrap_angle(w[0] - w[1])).collect()
    }

    /// Joint rates `ω_i − ω_{i+1}`, rad/s.
    pub fn joint_rates(&self, world: &World) -> Vec<f32> {
        let spins: Vec<f32> = self.links.iter().map(|&h| world.rapier.bodies[h].angvel()).collect();
        spins.windows(2).map(|w| w[0] - w[1]).collect()
    }

    /// Sum of the joint angles (the front link's heading relative to the back link's) and its rate.
    pub fn bend(&self, world: &World) -> (f32, f32) {
        let n = self.links.len();
        let rate = world.rapier.bodies[self.links[0]].angvel()
            - world.rapier.bodies[self.links[n - 1]].angvel();
        (self.joint_angles(world).iter().sum(), rate)
    }

    /// Mass-weighted centre of the links.
    pub fn centre_of_mass(&self, world: &World) -> Vec2 {
        let mut sum = Vec2::ZERO;
        let mut mass = 0.0;
        for (h, spec) in self.links.iter().zip(&self.spec.links) {
            sum += world.rapier.bodies[*h].translation() * spec.mass;
            mass += spec.mass;
        }
        sum / mass
    }

    /// `[x, y, angle]` of every link's centre, front first (m, rad): the flat pose the pages draw.
    pub fn pose(&self, world: &World) -> Vec<f32> {
        (0..self.link_count())
            .flat_map(|i| {
                let s = self.link(world, i);
                [s.position.x, s.position.y, s.angle]
            })
            .collect()
    }

    /// The front link's front tip.
    pub fn tip(&self, world: &World) -> Vec2 {
        let s = self.link(world, 0);
        let (c, si) = cos_sin(s.angle);
        s.position + Vec2::new(c, si) * (self.spec.links[0].length / 2.0)
    }

    /// True when any link is in contact with something (an obstacle: links never touch each
    /// other).
    pub fn touching(&self, world: &World) -> bool {
        let colliders = &world.rapier.colliders;
        let is_link =
            |h| colliders.get(h).and_then(|c| c.parent()).is_some_and(|b| self.links.contains(&b));
        world.rapier.narrow_phase.contact_pairs().any(|pair| {
            pair.has_any_active_contact() && (is_link(pair.collider1) || is_link(pair.collider2))
        })
    }

    /// Adds `torque` across joint `i`: +torque on link `i`, −torque on link `i + 1` (a positive
    /// torque opens the joint counter-clockwise). Cleared by [`World::clear_forces`].
    pub fn add_joint_torque(&self, world: &mut World, i: usize, torque: f32) {
        world.rapier.bodies[self.links[i]].add_torque(torque, true);
        world.rapier.bodies[self.links[i + 1]].add_torque(-torque, true);
    }

    /// Adds the same `torque` across every joint. Inner links get `+torque` and `−torque` from
    /// their two joints, which cancel, so only the end links are touched (exactly, with no
    /// rounding left on the inner links).
    pub fn add_equal_joint_torques(&self, world: &mut World, torque: f32) {
        let n = self.links.len();
        world.rapier.bodies[self.links[0]].add_torque(torque, true);
        world.rapier.bodies[self.links[n - 1]].add_torque(-torque, true);
    }

    /// Points joint `i`'s motor at `angle` rad moving at `velocity` rad/s, keeping its gains.
    /// Does nothing on a joint without a motor.
    pub fn set_joint_target(&self, world: &mut World, i: usize, angle: f32, velocity: f32) {
        let Some(m) = &self.spec.joint.motor else { return };
        if let Some(joint) = world.rapier.impulse_joints.get_mut(self.joints[i], true) {
            joint.data.set_motor(JointAxis::AngX, angle, velocity, m.stiffness, m.damping);
        }
    }

    /// The torque joint `i`'s motor applied in the last physics step, N·m (positive opens the
    /// joint counter-clockwise). Rapier keeps the motor's impulse of the step's last substep,
    /// which lasts `dt / solver_iterations`; limit (end-stop) impulses are not included.
    pub fn motor_torque(&self, world: &World, i: usize) -> f32 {
        let substep = world.dt() / world.rapier.integration_parameters.num_solver_iterations as f32;
        world
            .rapier
            .impulse_joints
            .get(self.joints[i])
            .map_or(0.0, |j| j.data.motors[JointAxis::AngX as usize].impulse / substep)
    }

    /// Adds a force at link `i`'s centre (cleared by [`World::clear_forces`]).
    pub fn push_link(&self, world: &mut World, i: usize, force: Vec2) {
        world.rapier.bodies[self.links[i]].add_force(force, true);
    }

    /// Changes link `i`'s velocity at once (a kick). Used to perturb the body, e.g. in tests and
    /// from the page.
    pub fn kick_link(&self, world: &mut World, i: usize, delta_v: Vec2) {
        let b = &mut world.rapier.bodies[self.links[i]];
        let v = b.linvel();
        b.set_linvel(v + delta_v, true);
    }
}
