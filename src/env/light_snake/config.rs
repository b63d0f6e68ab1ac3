//! What a light-snake trial is made of: the body, ground, sensor and world settings, the reward
//! preset, the arena and the start ([`LightSnakeConfig`]), and why a trial can end early.

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result, check_range};
use crate::physics::WorldConfig;
use crate::physics::chain::ChainSpec;
use crate::physics::ground::{FrictionModel, GroundConfig, LinkGround};
use crate::physics::obstacles::{PegPhysics, ScatterConfig};
use crate::physics::wires::TailPulleyConfig;
use crate::sensors::light::CdsConfig;

/// Which task the reward sets (the same robot and states; only the reward changes).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum RewardPreset {
    /// The paper's task. The default.
    #[default]
    CircleTheLight,
    /// Head for the light (\[1\]'s earlier task).
    ApproachTheLight,
}

/// What a reward preset pays for ending a decision in a state.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Payoff {
    /// +100, the trial goes on.
    Reward,
    /// −100 and the trial ends.
    Penalty,
    /// 0.
    Nothing,
}

impl RewardPreset {
    /// What this preset pays in the state of light bin `light` (`None`: out of view) and tail bin
    /// `tail`. The one rule: the environment's reward and the page's state colours both read it.
    pub fn payoff(self, light: Option<usize>, tail: usize) -> Payoff {
        let Some(light) = light else { return Payoff::Penalty };
        match self {
            RewardPreset::CircleTheLight if light >= 3 => Payoff::Penalty,
            RewardPreset::CircleTheLight if light == 1 && tail == 1 => Payoff::Reward,
            RewardPreset::ApproachTheLight if light == 3 => Payoff::Reward,
            _ => Payoff::Nothing,
        }
    }

    /// The name configs and the page use.
    pub fn name(self) -> &'static str {
        match self {
            RewardPreset::CircleTheLight => "circle-the-light",
            RewardPreset::ApproachTheLight => "approach-the-light",
        }
    }

    /// The preset called `name`; an error names the known ones.
    pub fn from_name(name: &str) -> Result<RewardPreset> {
        match name {
            "circle-the-light" | "circle" => Ok(RewardPreset::CircleTheLight),
            "approach-the-light" | "approach" => Ok(RewardPreset::ApproachTheLight),
            other => Err(Error::config(
                "reward",
                format!("unknown preset '{other}' (known: circle-the-light, approach-the-light)"),
            )),
        }
    }

    /// Where trials start: the light's distance from the head's tip, and its bearing from the
    /// heading (negative = right).
    pub fn default_start(self) -> StartConfig {
        match self {
            RewardPreset::CircleTheLight => {
                StartConfig { distance: [0.45, 0.55], bearing_deg: [-100.0, -80.0] }
            }
            RewardPreset::ApproachTheLight => {
                StartConfig { distance: [1.0, 1.8], bearing_deg: [-60.0, 60.0] }
            }
        }
    }
}

/// Where trials run.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ArenaKind {
    /// Nothing but the light (the learning arena). The default.
    #[default]
    Empty,
    /// Random pegs around the light, some movable, scattered anew each trial.
    Pegs,
}

impl ArenaKind {
    /// 0 for the empty arena, 1 for the pegs (the page indexes per-arena data by it).
    pub fn index(self) -> usize {
        self as usize
    }
}

/// A uniformly drawn start: tip-to-light distance in `distance`, bearing in `bearing_deg`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StartConfig {
    /// Tip-to-light distance range `[lo, hi]`, m.
    pub distance: [f32; 2],
    /// Bearing range of the light from the head `[lo, hi]`, degrees.
    pub bearing_deg: [f32; 2],
}

impl StartConfig {
    /// Checks that the ranges are finite and ordered.
    pub fn validate(&self) -> Result<()> {
        for d in self.distance {
            check_range("start.distance", d as f64, 0.0, 100.0)?;
        }
        for b in self.bearing_deg {
            check_range("start.bearing_deg", b as f64, -180.0, 180.0)?;
        }
        if self.distance[0] > self.distance[1] || self.bearing_deg[0] > self.bearing_deg[1] {
            return Err(Error::config("start", "each range must be [low, high] with low <= high"));
        }
        Ok(())
    }
}

/// Why a trial ended before its time limit.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", content = "reason", rename_all = "kebab-case")]
pub enum TrialEnd {
    /// A penalised light state (circle preset: light ahead or on the left).
    Penalty,
    /// The light left the sensors' field of view.
    OutOfView,
    /// The head's tip came within `reach_radius` of the light (approach preset).
    ReachedLight,
    /// The physics state diverged; the sentence says which body and how.
    Diverged(String),
}

/// The light-seeking snake: body, wires, ground, sensors, light, reward, arena and limits.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct LightSnakeConfig {
    /// Default dt 1/200 s, 2 solver iterations (the trajectory moves by under 1 mm in 40 s
    /// against 4 iterations, about 1.2× faster), no gravity.
    pub world: WorldConfig,
    /// Default: six 0.1 m × 0.06 m, 0.15 kg links, a wedge head, ±45° joints with rubber springs
    /// of 0.03 N·m/rad and 0.003 N·m·s/rad.
    pub body: ChainSpec,
    /// Default: the head on a free wheel, the other links on wheels at 0.1 m/s (see the module doc).
    pub ground: GroundConfig,
    /// Default [`TailPulleyConfig::default`] (r/b = 2.3).
    pub wires: TailPulleyConfig,
    /// Default [`CdsConfig::default`].
    pub sensor: CdsConfig,
    /// Default [`RewardPreset::CircleTheLight`].
    pub reward: RewardPreset,
    /// `None`: the preset's [`RewardPreset::default_start`]. Default `None`.
    pub start: Option<StartConfig>,
    /// Default [`ArenaKind::Empty`].
    pub arena: ArenaKind,
    /// Peg layout of the peg arena. Default [`ScatterConfig::default`] (gaps 1.5 × body width).
    pub pegs: ScatterConfig,
    /// Default [`PegPhysics::default`].
    pub peg_physics: PegPhysics,
    /// Simulated seconds per decision. Default 2.5 (the paper's).
    pub decision_seconds: f64,
    /// Light position, m. Default (0, 0).
    pub light: [f32; 2],
    /// Approach preset: the trial is won when the head's tip is this close to the light, m.
    /// Default 0.1.
    pub reach_radius: f32,
    /// Divergence limits: speed in m/s and spin in rad/s. Defaults 5 and 200.
    pub max_speed: f32,
    /// See `max_speed`.
    pub max_spin: f32,
}

impl Default for LightSnakeConfig {
    fn default() -> Self {
        let free_wheel =
            LinkGround { model: FrictionModel::Viscous { c_t: 0.3, c_n: 0.3 }, wheel_speed: 0.0 };
        let wheels = LinkGround { wheel_speed: 0.1, ..LinkGround::default() };
        LightSnakeConfig {
            world: WorldConfig { solver_iterations: 2, ..WorldConfig::default() },
            body: ChainSpec::default(),
            ground: GroundConfig { links: vec![free_wheel, wheels], ..GroundConfig::default() },
            wires: TailPulleyConfig::default(),
            sensor: CdsConfig::default(),
            reward: RewardPreset::default(),
            start: None,
            arena: ArenaKind::default(),
            pegs: ScatterConfig::default(),
            peg_physics: PegPhysics::default(),
            decision_seconds: 2.5,
            light: [0.0, 0.0],
            reach_radius: 0.1,
            max_speed: 5.0,
            max_spin: 200.0,
        }
    }
}

impl LightSnakeConfig {
    /// Reads a config from JSON; missing fields take their defaults.
    pub fn from_json(json: &str) -> Result<Self> {
        crate::error::config_from_json(json)
    }

    /// The start distribution: the configured one, or the reward preset's default.
    pub fn start(&self) -> StartConfig {
        self.start.clone().unwrap_or_else(|| self.reward.default_start())
    }

    /// Physics steps per decision.
    pub fn steps_per_decision(&self) -> usize {
        libm::round(self.decision_seconds / self.world.dt).max(1.0) as usize
    }

    /// Decisions in `seconds` of simulated time, rounded (at least 1).
    pub fn decisions_in(&self, seconds: f64) -> usize {
        libm::round(seconds / self.decision_seconds).max(1.0) as usize
    }

    /// Checks every field, and that the ground friction is stable at this step size.
    pub fn validate(&self) -> Result<()> {
        self.world.validate()?;
        self.body.validate()?;
        self.ground.validate()?;
        self.wires.validate()?;
        self.sensor.validate()?;
        self.start().validate()?;
        self.pegs.validate()?;
        self.peg_physics.validate()?;
        check_range("decision_seconds", self.decision_seconds, self.world.dt, 60.0)?;
        check_range("light[0]", self.light[0] as f64, -1e3, 1e3)?;
        check_range("light[1]", self.light[1] as f64, -1e3, 1e3)?;
        check_range("reach_radius", self.reach_radius as f64, 0.0, 100.0)?;
        check_range("max_speed", self.max_speed as f64, 1e-3, 1e6)?;
        check_range("max_spin", self.max_spin as f64, 1e-3, 1e6)?;
        let masses: Vec<f32> = self.body.links.iter().map(|l| l.mass).collect();
        self.ground.check_stable(self.world.dt as f32, &masses)
    }
}
