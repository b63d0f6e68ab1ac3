//! The co-designed serpent of \[3\], seen from above: 8 segments joined by 7 torque-controlled
//! servo joints, sliding on anisotropic ground friction, learning to reach the goal (2, 2) m.
//!
//! The design ξ is the 8 variable segment lengths, each in `[0, 0.149]` m (the paper's 0–149 mm);
//! every segment also has a fixed connector ([`SerpentConfig::connector_length`], default 40 mm:
//! an XL430 servo housing is 46.5 × 28.5 × 34 mm and lies across the chain), so no segment has
//! zero length. Mass follows length: `servo_mass + density · ξ_i` (defaults 0.07 kg — the XL430's
//! 57 g plus a 13 g printed connector — and 0.25 kg/m of printed shell, our assumptions; the paper
//! gives neither). Head and tail segments carry the same fixed mass (electronics, end caps).
//!
//! Actions are in `[-1, 1]` and become ±1.4 N·m (the XL430's stall torque at 12 V) through
//! [`Chain::add_joint_torque`]. A servo's torque falls with speed (its speed-torque line:
//! 1.4 N·m at rest, zero at the ~6 rad/s no-load speed), modelled as joint damping of
//! 0.23 N·m·s/rad, implicit through a damping-only rapier motor so it is stable at any step;
//! joints stop at ±90° (the printed parts meet there). Every segment's rotational inertia also
//! carries the servo's rotor seen through its 258.5:1 gearbox (MuJoCo's "armature"), 2e-3 kg·m²
//! (a rotor of ~3e-8 kg·m², our estimate): without it a 40 mm, 70 g segment
//! (2.4e-5 kg·m²) under 1.4 N·m gains ~300 rad/s in one 5 ms step, and full torque on every
//! joint of the shortest design drove the joints 1 rad past their limits and the head past 5 m/s
//! within 0.2 s; with it nothing diverges and the limits hold to within 0.06 rad.
//!
//! Ground: regularised Coulomb friction (see [`crate::physics::ground`]), μ_t = 0.1 along a
//! segment, μ_n = 0.8 across it, ε = 0.05 m/s, at dt = 5 ms (`dt·g·μ_n/ε` = 0.78 < 1: stable).
//!
//! Reward (the paper's, w = v = 1, α = 3, w_g = 0.8, w_c = 0.2): `R = 0.8·Rg − 0.2·Rc` with
//! `Rg = −d² − log(d² + 10⁻³)`, `d` the head tip's distance to the goal, and `Rc = mean |a_i|`.
//! The paper states neither its control period nor its episode length: we decide every 0.05 s
//! (20 Hz, 10 physics steps) and run episodes of 200 decisions (10 s, the
//! [`crate::env::TimeLimit`] wrapper, see [`SerpentConfig::episode_steps`]). Every episode starts
//! from the same pose — straight, head tip at the origin, pointing along +x, at rest — so the
//! start state depends on the design alone (the surrogate of [`crate::codesign`] relies on it).
//! Every reset rebuilds the world, so episodes never depend on what came before (it costs tens of
//! microseconds, see BENCHMARKS.md).
//!
//! Observation (28 numbers): 7 joint angles (rad), 7 joint rates / 10 (rad/s), goal minus head tip
//! (m), cos and sin of the head's heading, the head's velocity (m/s), and the design normalised to
//! `[-1, 1]` (`2ξ/0.149 − 1`). A diverged state (non-finite, or faster than `max_speed` /
//! `max_spin`) truncates the episode and [`SerpentEnv::diverged`] says why.

use rapier2d::prelude::MassProperties;
use serde::{Deserialize, Serialize};

use crate::env::{Env, Step};
use crate::error::{Error, Result, check_range};
use crate::physics::chain::{
    Chain, ChainSpec, JointSpec, LinkShape, LinkSpec, MotorSpec, Placement,
};
use crate::physics::ground::{FrictionModel, GroundConfig, LinkGround};
use crate::physics::{Vec2, World, WorldConfig};
use crate::space::Space;

/// Segments of the serpent.
pub const SEGMENTS: usize = 8;
/// Torque-controlled joints between them.
pub const JOINTS: usize = SEGMENTS - 1;
/// Largest variable length of a segment, m (the paper's 149 mm).
pub const MAX_VARIABLE_LENGTH: f64 = 0.149;
/// Length of an observation: joint angles and rates, head pose and goal, segment lengths.
pub const OBS_DIM: usize = 2 * JOINTS + 6 + SEGMENTS;
/// The task name in files.
pub const TASK: &str = "serpent";

/// A design: the 8 variable segment lengths, head to tail, m, each in `[0, 0.149]`.
pub type Design = [f64; SEGMENTS];

/// Checks a design given as a list: 8 finite lengths inside the box. The message names the
/// segment and its value.
pub fn check_design(design: &[f64]) -> Result<Design> {
    if design.len() != SEGMENTS {
        return Err(Error::InvalidDesign(format!(
            "a design has {SEGMENTS} segment lengths, got {}",
            design.len()
        )));
    }
    let mut out = [0.0; SEGMENTS];
    for (i, (&x, o)) in design.iter().zip(&mut out).enumerate() {
        if !x.is_finite() {
            return Err(Error::InvalidDesign(format!(
                "segment {i} length is {x}, not a finite number"
            )));
        }
        if !(0.0..=MAX_VARIABLE_LENGTH).contains(&x) {
            return Err(Error::InvalidDesign(format!(
                "segment {i} length {x} m is outside the box [0, {MAX_VARIABLE_LENGTH}] m (0-149 mm of variable part)"
            )));
        }
        *o = x;
    }
    Ok(out)
}

/// The design scaled to `[-1, 1]`, as the observation carries it.
pub fn normalised(design: &Design) -> [f32; SEGMENTS] {
    design.map(|x| (2.0 * x / MAX_VARIABLE_LENGTH - 1.0) as f32)
}

/// The serpent's world, ground, goal, rewards and limits (the body comes from the design).
#[cfg_attr(feature = "ts", derive(specta::Type))]
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SerpentConfig {
    /// Default dt 1/200 s, 4 solver iterations, no gravity in the plane.
    pub world: WorldConfig,
    /// Fixed part of every segment, m. Default 0.04.
    pub connector_length: f32,
    /// Across the chain, m. Default 0.05.
    pub width: f32,
    /// Fixed mass of every segment (servo and connector), kg. Default 0.07.
    pub servo_mass: f32,
    /// Mass per metre of variable length, kg/m. Default 0.25.
    pub density: f32,
    /// Torque at action ±1, N·m. Default 1.4.
    pub max_torque: f32,
    /// Joint damping (the servo's speed-torque slope), N·m·s/rad. Default 0.23.
    pub joint_damping: f32,
    /// Joint limit ± rad. Default π/2.
    pub joint_limit: f32,
    /// Rotational inertia added to every segment, kg·m²: the servo's rotor seen through its
    /// gearbox (MuJoCo calls it armature). Default 2e-3 (see the module docs).
    pub armature: f32,
    /// Default Coulomb μ_t 0.1, μ_n 0.8, ε 0.05 m/s under every segment, g 9.81.
    pub ground: GroundConfig,
    /// m. Default (2, 2).
    pub goal: [f32; 2],
    /// Seconds per decision. Default 0.05.
    pub control_period: f64,
    /// Decisions per episode (the time limit). Default 200 (10 s).
    pub episode_steps: usize,
    /// Divergence limits, m/s and rad/s. Defaults 5 and 200.
    pub max_speed: f32,
    /// See `max_speed`.
    pub max_spin: f32,
}

impl Default for SerpentConfig {
    fn default() -> Self {
        SerpentConfig {
            world: WorldConfig::default(),
            connector_length: 0.04,
            width: 0.05,
            servo_mass: 0.07,
            density: 0.25,
            max_torque: 1.4,
            joint_damping: 0.23,
            joint_limit: std::f32::consts::FRAC_PI_2,
            armature: 2e-3,
            ground: GroundConfig::uniform(LinkGround {
                model: FrictionModel::Coulomb { mu_t: 0.1, mu_n: 0.8, eps: 0.05 },
                wheel_speed: 0.0,
            }),
            goal: [2.0, 2.0],
            control_period: 0.05,
            episode_steps: 200,
            max_speed: 5.0,
            max_spin: 200.0,
        }
    }
}

impl SerpentConfig {
    /// Physics steps per decision.
    pub fn substeps(&self) -> usize {
        libm::round(self.control_period / self.world.dt).max(1.0) as usize
    }

    /// Checks every field, and that the ground friction is stable at this step size.
    pub fn validate(&self) -> Result<()> {
        self.world.validate()?;
        check_range("connector_length", self.connector_length as f64, 1e-3, 1.0)?;
        check_range("width", self.width as f64, 1e-3, 1.0)?;
        check_range("servo_mass", self.servo_mass as f64, 1e-3, 10.0)?;
        check_range("density", self.density as f64, 0.0, 100.0)?;
        check_range("max_torque", self.max_torque as f64, 0.0, 100.0)?;
        check_range("joint_damping", self.joint_damping as f64, 0.0, 100.0)?;
        check_range("joint_limit", self.joint_limit as f64, 0.01, std::f64::consts::PI)?;
        check_range("armature", self.armature as f64, 0.0, 1.0)?;
        self.ground.validate()?;
        check_range("goal[0]", self.goal[0] as f64, -100.0, 100.0)?;
        check_range("goal[1]", self.goal[1] as f64, -100.0, 100.0)?;
        check_range("control_period", self.control_period, self.world.dt, 1.0)?;
        check_range("episode_steps", self.episode_steps as f64, 1.0, 1e6)?;
        check_range("max_speed", self.max_speed as f64, 1e-3, 1e6)?;
        check_range("max_spin", self.max_spin as f64, 1e-3, 1e6)?;
        // Coulomb friction's stability does not depend on mass; the lightest segment bounds the
        // viscous case.
        self.ground.check_stable(self.world.dt as f32, &[self.servo_mass; SEGMENTS])
    }

    /// The body a design builds: segment lengths `connector + ξ_i`, masses `servo + density·ξ_i`.
    pub fn body(&self, design: &Design) -> ChainSpec {
        let links = design
            .iter()
            .map(|&x| LinkSpec {
                length: self.connector_length + x as f32,
                width: self.width,
                mass: self.servo_mass + self.density * x as f32,
                shape: LinkShape::Box,
                ..LinkSpec::default()
            })
            .collect();
        let motor = (self.joint_damping > 0.0).then_some(MotorSpec {
            stiffness: 0.0,
            damping: self.joint_damping,
            max_torque: None,
        });
        ChainSpec {
            links,
            joint: JointSpec { limit: Some(self.joint_limit), motor },
            self_collision: false,
        }
    }
}

/// The co-designed serpent behind Gymnasium's contract, built for one design.
pub struct SerpentEnv {
    config: SerpentConfig,
    design: Design,
    body: ChainSpec,
    world: World,
    chain: Chain,
    diverged: Option<String>,
}

impl SerpentEnv {
    /// Builds the serpent for `design` (one variable length per segment, m); errors on a design
    /// outside its box.
    pub fn new(config: SerpentConfig, design: &[f64]) -> Result<SerpentEnv> {
        config.validate()?;
        let design = check_design(design)?;
        let body = config.body(&design);
        let (world, chain) = Self::build(&config, &body)?;
        Ok(SerpentEnv { config, design, body, world, chain, diverged: None })
    }

    fn build(config: &SerpentConfig, body: &ChainSpec) -> Result<(World, Chain)> {
        let mut world = World::new(&config.world)?;
        let chain = Chain::build(&mut world, body, Placement { x: 0.0, y: 0.0, heading: 0.0 })?;
        if config.armature > 0.0 {
            let extra = MassProperties::new(Vec2::ZERO, 0.0, config.armature);
            for &h in chain.link_handles() {
                world.rapier.bodies[h].set_additional_mass_properties(extra, false);
            }
        }
        Ok((world, chain))
    }

    /// Switches to another design; the next episode starts on the new body.
    pub fn set_design(&mut self, design: &[f64]) -> Result<()> {
        let design = check_design(design)?;
        let body = self.config.body(&design);
        let (world, chain) = Self::build(&self.config, &body)?;
        *self =
            SerpentEnv { config: self.config.clone(), design, body, world, chain, diverged: None };
        Ok(())
    }

    /// The settings it was built with.
    pub fn config(&self) -> &SerpentConfig {
        &self.config
    }

    /// The design it was built for.
    pub fn design(&self) -> &Design {
        &self.design
    }

    /// The body as built: lengths and masses per segment.
    pub fn body(&self) -> &ChainSpec {
        self.chain.spec()
    }

    /// The physics world.
    pub fn world(&self) -> &World {
        &self.world
    }

    /// The segments and their joints.
    pub fn chain(&self) -> &Chain {
        &self.chain
    }

    /// Why the last episode was cut short, if its state diverged.
    pub fn diverged(&self) -> Option<&str> {
        self.diverged.as_deref()
    }

    /// The front tip of the head, m.
    pub fn head_tip(&self) -> Vec2 {
        self.chain.tip(&self.world)
    }

    /// Distance from the head's tip to the goal, m.
    pub fn goal_distance(&self) -> f32 {
        (Vec2::new(self.config.goal[0], self.config.goal[1]) - self.head_tip()).length()
    }

    /// `[x, y, angle]` of every segment's centre, head first (m, rad).
    pub fn pose(&self) -> Vec<f32> {
        self.chain.pose(&self.world)
    }

    /// The observation of the start pose, which is the same for every design but for its last 8
    /// entries (the normalised design).
    pub fn start_observation(config: &SerpentConfig, design: &Design) -> Vec<f32> {
        let mut obs = vec![0.0; OBS_DIM];
        let o = 2 * JOINTS;
        obs[o] = config.goal[0];
        obs[o + 1] = config.goal[1];
        obs[o + 2] = 1.0;
        obs[OBS_DIM - SEGMENTS..].copy_from_slice(&normalised(design));
        obs
    }

    fn observe(&self) -> Vec<f32> {
        let mut obs = Vec::with_capacity(OBS_DIM);
        obs.extend(self.chain.joint_angles(&self.world));
        obs.extend(self.chain.joint_rates(&self.world).iter().map(|r| r * 0.1));
        let tip = self.head_tip();
        obs.extend([self.config.goal[0] - tip.x, self.config.goal[1] - tip.y]);
        let head = self.chain.link(&self.world, 0);
        let (c, s) = crate::physics::cos_sin(head.angle);
        obs.extend([c, s, head.velocity.x, head.velocity.y]);
        obs.extend(normalised(&self.design));
        obs
    }

    /// The paper's reward for goal distance `d` and normalised actions `a`.
    pub fn reward(d: f32, action: &[f32]) -> f64 {
        let d2 = d as f64 * d as f64;
        let rg = -d2 - libm::log(d2 + 1e-3);
        let rc = action.iter().map(|a| a.abs() as f64).sum::<f64>() / action.len() as f64;
        0.8 * rg - 0.2 * rc
    }
}

impl Env for SerpentEnv {
    type Obs = Vec<f32>;
    type Action = Vec<f32>;

    fn observation_space(&self) -> Space {
        Space::Box { low: vec![f32::NEG_INFINITY; OBS_DIM], high: vec![f32::INFINITY; OBS_DIM] }
    }

    fn action_space(&self) -> Space {
        Space::Box { low: vec![-1.0; JOINTS], high: vec![1.0; JOINTS] }
    }

    /// Rebuilds the world with the body straight at the start pose (the serpent has no random
    /// start, so the seed is unused).
    fn reset(&mut self, _seed: Option<u64>) -> Vec<f32> {
        // The body was validated when the design was set; building it again cannot fail.
        if let Ok((world, chain)) = Self::build(&self.config, &self.body) {
            self.world = world;
            self.chain = chain;
        }
        self.diverged = None;
        self.observe()
    }

    fn step(&mut self, action: &Vec<f32>) -> Result<Step<Vec<f32>>> {
        if action.len() != JOINTS {
            return Err(Error::InvalidAction(format!(
                "the serpent takes {JOINTS} joint torques, got {}",
                action.len()
            )));
        }
        if let Some((i, a)) =
            action.iter().enumerate().find(|(_, a)| !a.is_finite() || a.abs() > 1.0)
        {
            return Err(Error::InvalidAction(format!("joint {i} torque {a} is outside [-1, 1]")));
        }
        for _ in 0..self.config.substeps() {
            self.world.clear_forces();
            for (i, &a) in action.iter().enumerate() {
                self.chain.add_joint_torque(&mut self.world, i, a * self.config.max_torque);
            }
            self.config.ground.apply(&mut self.world, &self.chain);
            self.world.step();
        }
        let diverged = self.world.check_sane(self.config.max_speed, self.config.max_spin);
        let truncated = diverged.is_some();
        self.diverged = diverged;
        let d = self.goal_distance();
        let reward = Self::reward(if d.is_finite() { d.min(1e3) } else { 1e3 }, action);
        let mut obs = self.observe();
        if truncated {
            // A diverged state must not poison the learner's replay.
            obs.iter_mut().filter(|v| !v.is_finite()).for_each(|v| *v = 0.0);
        }
        Ok(Step { obs, reward, terminated: false, truncated })
    }
}
