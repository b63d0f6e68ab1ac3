//! The Arm-Z-like modular crawler of \[2\], in a side view: six identical modules in a chain
//! lying on a floor under gravity, five joints driven by velocity motors, one action every 0.5 s.
//!
//! Geometry and physics (SI units, x along the floor, y up):
//! - A module is a 1 m × 0.3 m capsule (a stadium: rounded ends, so a module can roll over its
//!   end on the floor as the paper's round modules do) of 1 kg. Joints sit at the modules' tips.
//!   Modules that are not neighbours collide with each other, as the real ones do (a curled
//!   chain cannot pass through itself); neighbours do not (their joint disables the contact), and
//!   the joint limit keeps them from folding onto each other.
//! - The floor is a fixed half-plane `y < 0`. Friction: 1.0 on the floor and on the modules;
//!   rapier combines a contact's two coefficients with its default rule, the average, so the
//!   contact coefficient is 1.0 (the paper's lateral friction 1.0; PyBullet's rolling and
//!   spinning friction have no planar counterpart).
//! - Joint `i` (1..=5 in the paper, 0-based here) joins module `i` and `i + 1`, module 0 being
//!   the front (+x end). Its angle is the front module's heading minus the back one's, 0 when
//!   straight, limited to ±90°: at that bend the capsules touch only around the joint.
//! - Each joint has a rapier velocity motor (force-based: stiffness 0, damping 1000 N·m·s/rad as
//!   the velocity gain, torque capped at 100 N·m). The action sets the five target rates
//!   (rad/s, each in [−1, 1]); the motors then hold them for 0.5 s of physics. PyBullet's
//!   velocity control (the paper's engine) is a hard velocity constraint capped at the same
//!   force; a gain of 1000 tracks to within 0.1 rad/s unless the cap binds.
//! - Physics step 1/100 s (50 steps per action) with rapier's 4 solver substeps (2.5 ms each).
//!   Substeps of 5 ms let a module dropped at 2.7 m/s sink 3–5 cm into the floor before the
//!   contact catches it (1.8 cm here), and changed a fixed bang-bang gait's joint amplitude by
//!   25% against 1.25 ms substeps (2.5 ms: 15%); 50 steps per action still run ~3,000 actions/s
//!   natively. The zero-action chain lies still to within 1e-4 m and 100,000 random actions stay
//!   sane (`tests/crawler_physics.rs`).
//!
//! Planar approximation of Arm-Z: the real modules carry a twist joint between slanted faces
//! (face angle ζ); twisting one module relative to its neighbour by `s` tilts the chain's axis by
//! an angle that depends on `s` and ζ, in and out of the vertical plane, and `s = π` is straight.
//! A side view has no out-of-plane motion, so we drive the in-plane bend directly: the joint
//! angle here plays the paper's `s_i − π` and the action its ω_i.
//!
//! Rewards (per step `t`, after the action's 0.5 s; `x_i` is module `i`'s centre):
//! - [`CrawlerReward::Paper`]: `r_t = Σ_i |x_i(t) − x̄₀| − Σ_i |x_i(0) − x̄₀|`, m, `x̄₀` the
//!   centre of mass at the start. The paper pays "the sum of the distances of module centres
//!   from the centre of the coordinate system"; its robot starts lying across that centre, and
//!   its ground plane projects onto our x line, so the distance is `|x_i − x̄₀|`. We subtract the
//!   start's value (9 m for six 1 m modules) so lying still pays 0: a constant does not change
//!   which policy is best, and it keeps returns readable. Travelling `d` pays about `6 d − 9`
//!   per step once the whole chain is past the start; curling up pays less than lying straight
//!   (the ends come in), so it is no shortcut. The reward pays motion in either direction and
//!   every step, so the return rewards getting far early. (It depends on where the robot is,
//!   which the joint angles do not say: the critic learns its average.)
//! - [`CrawlerReward::Forward`]: `r_t = x̄(t) − x̄(t − 1)`, m per step, `x̄` the centre of mass;
//!   the return is the distance travelled forward (+x, the front's side) in the episode.
//!
//! Observation: the five joint angles (rad), plus the five joint rates (rad/s) with
//! `observe_rates`. Episodes are 200 steps through [`crate::env::TimeLimit`]; a diverging state
//! (non-finite, or faster than `max_speed` / `max_spin`) truncates the episode and is reported.

use serde::{Deserialize, Serialize};

use crate::env::{Env, Step};
use crate::error::{Error, Result, check_range};
use crate::physics::chain::{
    Chain, ChainSpec, JointSpec, LinkShape, LinkSpec, MotorSpec, Placement,
};
use crate::physics::{World, WorldConfig, add_floor};
use crate::space::Space;

/// The task name in policy files.
pub const TASK: &str = "crawler";
/// The paper's time horizon.
pub const EPISODE_STEPS: usize = 200;
/// Floats per module in [`Crawler::pose`]: centre x, centre y, angle.
pub const POSE_STRIDE: usize = 3;

/// What the crawler is paid for.
#[cfg_attr(feature = "ts", derive(specta::Type))]
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum CrawlerReward {
    /// Summed distance of the module centres from the start's centre, less its start value.
    /// The default.
    #[default]
    Paper,
    /// Forward progress of the centre of mass.
    Forward,
}

impl CrawlerReward {
    /// The name configs and the page use.
    pub fn name(self) -> &'static str {
        match self {
            CrawlerReward::Paper => "paper",
            CrawlerReward::Forward => "forward",
        }
    }

    /// The reward called `name`; an error names the known ones.
    pub fn from_name(name: &str) -> Result<CrawlerReward> {
        match name {
            "paper" => Ok(CrawlerReward::Paper),
            "forward" => Ok(CrawlerReward::Forward),
            other => Err(Error::config(
                "reward",
                format!("unknown crawler reward '{other}' (known: paper, forward)"),
            )),
        }
    }
}

/// The crawler: its modules, joints, ground, rewards and limits.
#[cfg_attr(feature = "ts", derive(specta::Type))]
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CrawlerConfig {
    /// Default dt 1/100 s, 4 solver iterations, gravity (0, −9.81).
    pub world: WorldConfig,
    /// Number of modules. Default 6.
    pub modules: usize,
    /// One module. Default a 1 m × 0.3 m capsule of 1 kg, friction 1.0.
    pub module: LinkSpec,
    /// Symmetric joint limit, rad. Default π/2.
    pub joint_limit: f32,
    /// Velocity gain of the joint motors, N·m·s/rad. Default 1000.
    pub motor_gain: f32,
    /// Torque cap of the joint motors, N·m. Default 100.
    pub max_torque: f32,
    /// Largest commanded joint rate, rad/s (actions lie in ±this). Default 1.
    pub max_rate: f32,
    /// Simulated seconds per action. Default 0.5.
    pub action_seconds: f64,
    /// The floor's friction coefficient. Default 1.0.
    pub ground_friction: f32,
    /// Default [`CrawlerReward::Paper`].
    pub reward: CrawlerReward,
    /// Append the joint rates to the observation. Default false.
    pub observe_rates: bool,
    /// Divergence limits: speed in m/s and spin in rad/s. Defaults 50 and 100.
    pub max_speed: f32,
    /// See `max_speed`.
    pub max_spin: f32,
}

impl Default for CrawlerConfig {
    fn default() -> Self {
        CrawlerConfig {
            world: WorldConfig { dt: 1.0 / 100.0, solver_iterations: 4, gravity: [0.0, -9.81] },
            modules: 6,
            module: LinkSpec {
                length: 1.0,
                width: 0.3,
                mass: 1.0,
                shape: LinkShape::Capsule,
                friction: 1.0,
            },
            joint_limit: std::f32::consts::FRAC_PI_2,
            motor_gain: 1000.0,
            max_torque: 100.0,
            max_rate: 1.0,
            action_seconds: 0.5,
            ground_friction: 1.0,
            reward: CrawlerReward::default(),
            observe_rates: false,
            max_speed: 50.0,
            max_spin: 100.0,
        }
    }
}

impl CrawlerConfig {
    /// Reads a config from JSON; missing fields take their defaults.
    pub fn from_json(json: &str) -> Result<Self> {
        crate::error::config_from_json(json)
    }

    /// Physics steps per action.
    pub fn steps_per_action(&self) -> usize {
        libm::round(self.action_seconds / self.world.dt).max(1.0) as usize
    }

    /// Joints between the modules (one fewer than the modules).
    pub fn joints(&self) -> usize {
        self.modules.saturating_sub(1)
    }

    /// What [`Chain::build`] gets: identical modules, limited joints with velocity motors.
    pub fn chain_spec(&self) -> ChainSpec {
        let motor = MotorSpec {
            stiffness: 0.0,
            damping: self.motor_gain,
            max_torque: Some(self.max_torque),
        };
        ChainSpec {
            self_collision: true,
            ..ChainSpec::uniform(
                self.modules,
                self.module.clone(),
                JointSpec { limit: Some(self.joint_limit), motor: Some(motor) },
            )
        }
    }

    /// Checks every field, and that the ground friction is stable at this step size.
    pub fn validate(&self) -> Result<()> {
        self.world.validate()?;
        if !(2..=16).contains(&self.modules) {
            return Err(Error::config(
                "modules",
                format!("needs 2..=16 modules, got {}", self.modules),
            ));
        }
        self.chain_spec().validate()?;
        check_range("joint_limit", self.joint_limit as f64, 0.05, std::f64::consts::PI * 0.9)?;
        check_range("motor_gain", self.motor_gain as f64, 1e-3, 1e6)?;
        check_range("max_torque", self.max_torque as f64, 1e-3, 1e5)?;
        check_range("max_rate", self.max_rate as f64, 1e-3, 100.0)?;
        check_range("action_seconds", self.action_seconds, self.world.dt, 10.0)?;
        check_range("ground_friction", self.ground_friction as f64, 0.0, 10.0)?;
        check_range("max_speed", self.max_speed as f64, 1e-3, 1e6)?;
        check_range("max_spin", self.max_spin as f64, 1e-3, 1e6)
    }
}

/// The crawler environment. Observations and actions are `Vec<f32>`.
pub struct Crawler {
    config: CrawlerConfig,
    world: World,
    chain: Chain,
    /// `Σ_i |x_i(0) − x̄₀|`, the paper reward's baseline.
    start_spread: f32,
    start_com_x: f32,
    last_com_x: f32,
    steps: usize,
    ended: bool,
    diverged: Option<String>,
    last_action: Vec<f32>,
    peak_torque: f32,
}

impl std::fmt::Debug for Crawler {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Crawler")
            .field("config", &self.config)
            .field("steps", &self.steps)
            .field("pose", &self.pose())
            .finish_non_exhaustive()
    }
}

impl Crawler {
    /// Builds the world: the floor and the chain at rest in its start pose.
    pub fn new(config: CrawlerConfig) -> Result<Crawler> {
        config.validate()?;
        let (world, chain) = Self::build(&config)?;
        let joints = config.joints();
        let mut crawler = Crawler {
            config,
            world,
            chain,
            start_spread: 0.0,
            start_com_x: 0.0,
            last_com_x: 0.0,
            steps: 0,
            ended: false,
            diverged: None,
            last_action: vec![0.0; joints],
            peak_torque: 0.0,
        };
        crawler.mark_start();
        Ok(crawler)
    }

    /// The chain lying straight on the floor, its centre of mass above x = 0, front towards +x.
    fn build(config: &CrawlerConfig) -> Result<(World, Chain)> {
        let mut world = World::new(&config.world)?;
        add_floor(&mut world, 0.0, config.ground_friction)?;
        let spec = config.chain_spec();
        let tip = spec.total_length() / 2.0;
        let chain = Chain::build(
            &mut world,
            &spec,
            Placement { x: tip, y: config.module.width / 2.0, heading: 0.0 },
        )?;
        Ok((world, chain))
    }

    fn mark_start(&mut self) {
        self.start_com_x = self.chain.centre_of_mass(&self.world).x;
        self.start_spread = self.spread();
        self.last_com_x = self.start_com_x;
        self.steps = 0;
        self.ended = false;
        self.diverged = None;
        self.last_action.iter_mut().for_each(|a| *a = 0.0);
        self.peak_torque = 0.0;
    }

    /// The settings it was built with.
    pub fn config(&self) -> &CrawlerConfig {
        &self.config
    }

    /// The physics world.
    pub fn world(&self) -> &World {
        &self.world
    }

    /// The modules and their joints.
    pub fn chain(&self) -> &Chain {
        &self.chain
    }

    /// Changes the reward from the next step on (the episode goes on).
    pub fn set_reward(&mut self, reward: CrawlerReward) {
        self.config.reward = reward;
    }

    /// `[x, y, angle]` of every module, front first (see [`POSE_STRIDE`]).
    pub fn pose(&self) -> Vec<f32> {
        self.chain.pose(&self.world)
    }

    /// Joint angles, rad, from the head.
    pub fn joint_angles(&self) -> Vec<f32> {
        self.chain.joint_angles(&self.world)
    }

    /// Forward travel of the centre of mass since the episode started, m.
    pub fn distance(&self) -> f32 {
        self.chain.centre_of_mass(&self.world).x - self.start_com_x
    }

    /// Centre of module `i` (0 = front).
    pub fn module_centre(&self, i: usize) -> [f32; 2] {
        let p = self.chain.link(&self.world, i.min(self.chain.link_count() - 1)).position;
        [p.x, p.y]
    }

    /// Steps taken in this episode.
    pub fn steps(&self) -> usize {
        self.steps
    }

    /// The action being executed (zeros at the start).
    pub fn last_action(&self) -> &[f32] {
        &self.last_action
    }

    /// The largest |motor torque| over the physics steps of the last action, N·m.
    pub fn peak_torque(&self) -> f32 {
        self.peak_torque
    }

    /// Why the episode was cut, if the physics diverged.
    pub fn diverged(&self) -> Option<&str> {
        self.diverged.as_deref()
    }

    fn observation(&self) -> Vec<f32> {
        let mut obs = self.chain.joint_angles(&self.world);
        if self.config.observe_rates {
            obs.extend(self.chain.joint_rates(&self.world));
        }
        obs
    }

    /// `Σ_i |x_i − x̄₀|`.
    fn spread(&self) -> f32 {
        (0..self.chain.link_count())
            .map(|i| (self.chain.link(&self.world, i).position.x - self.start_com_x).abs())
            .sum()
    }

    fn reward(&self, com_x: f32) -> f64 {
        match self.config.reward {
            CrawlerReward::Paper => (self.spread() - self.start_spread) as f64,
            CrawlerReward::Forward => (com_x - self.last_com_x) as f64,
        }
    }

    fn check_action(&self, action: &[f32]) -> Result<()> {
        let n = self.config.joints();
        if action.len() != n {
            return Err(Error::InvalidAction(format!(
                "the crawler takes {n} joint rates, got {}",
                action.len()
            )));
        }
        let max = self.config.max_rate;
        if let Some((i, v)) = action.iter().enumerate().find(|(_, v)| v.is_nan() || v.abs() > max) {
            return Err(Error::InvalidAction(format!(
                "joint rate {i} is {v} rad/s, outside [-{max}, {max}]"
            )));
        }
        Ok(())
    }
}

impl Env for Crawler {
    type Obs = Vec<f32>;
    type Action = Vec<f32>;

    /// Angles in `[-π, π]`, where they are wrapped, not `±joint_limit`: the solver holds the
    /// limit softly and lets a joint pressed against it overshoot (by 3e-5 rad in the env
    /// goldens). Rates are unbounded: the step that diverges reports whatever it reached.
    fn observation_space(&self) -> Space {
        let n = self.config.joints();
        let pi = std::f32::consts::PI;
        let (mut low, mut high) = (vec![-pi; n], vec![pi; n]);
        if self.config.observe_rates {
            low.extend(vec![f32::NEG_INFINITY; n]);
            high.extend(vec![f32::INFINITY; n]);
        }
        Space::Box { low, high }
    }

    fn action_space(&self) -> Space {
        let n = self.config.joints();
        Space::Box { low: vec![-self.config.max_rate; n], high: vec![self.config.max_rate; n] }
    }

    /// Rebuilds the chain lying straight. The crawler has no randomness, so `seed` changes
    /// nothing.
    fn reset(&mut self, _seed: Option<u64>) -> Vec<f32> {
        // The config was validated when the env was built, so building cannot fail; keep the
        // old world if it somehow does.
        if let Ok((world, chain)) = Self::build(&self.config) {
            (self.world, self.chain) = (world, chain);
        }
        self.mark_start();
        self.observation()
    }

    fn step(&mut self, action: &Vec<f32>) -> Result<Step<Vec<f32>>> {
        if self.ended {
            return Err(Error::EpisodeOver);
        }
        self.check_action(action)?;
        for (i, &rate) in action.iter().enumerate() {
            self.chain.set_joint_target(&mut self.world, i, 0.0, rate);
        }
        self.last_action.copy_from_slice(action);
        self.peak_torque = 0.0;
        for _ in 0..self.config.steps_per_action() {
            self.world.step();
            for j in 0..self.chain.joint_count() {
                self.peak_torque =
                    self.peak_torque.max(self.chain.motor_torque(&self.world, j).abs());
            }
        }
        self.steps += 1;
        if let Some(reason) = self.world.check_sane(self.config.max_speed, self.config.max_spin) {
            self.diverged = Some(reason);
            self.ended = true;
            return Ok(Step {
                obs: self
                    .observation()
                    .iter()
                    .map(|v| if v.is_finite() { *v } else { 0.0 })
                    .collect(),
                reward: 0.0,
                terminated: false,
                truncated: true,
            });
        }
        let com_x = self.chain.centre_of_mass(&self.world).x;
        let reward = self.reward(com_x);
        self.last_com_x = com_x;
        Ok(Step { obs: self.observation(), reward, terminated: false, truncated: false })
    }
}
