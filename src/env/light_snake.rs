//! The light-seeking passive snake of seed 000: six links on passive joints with rubber springs,
//! two wires to a tail pulley that fix the sum of the joint angles, CdS light cells on every link,
//! and one decision every 2.5 s: turn the tail motor −25°, hold, or +25°.
//!
//! States are the paper's: Table I's seven bins of the light direction x times Table II's five
//! tail angles (−50°…50°), 35 in all, `state = light_bin · 5 + tail_bin`. Actions are Table III's.
//!
//! The paper does not say how the robot moves forward. We assume driven wheels: every link but
//! the head has wheels turning at a constant speed (0.1 m/s), modelled in [`crate::physics::ground`]
//! as wheel-like anisotropic friction relative to the wheel speed (rolling along, c_t = 3 N·s/m;
//! skidding across, c_n = 12 N·s/m). The head, an acute wedge, rides on an unpowered free wheel
//! (low isotropic friction, 0.3 N·s/m). Top view, no gravity in the plane. The light stands at the
//! arena's centre.
//!
//! Reward presets (changing only the reward changes the behaviour, the paper's point):
//! - [`RewardPreset::CircleTheLight`], the paper's: +100 in light state 1 with tail state 1
//!   (light a little ahead of abeam on the right, tail at −25°); −100 and the trial ends in light
//!   states 3–6 or when the light is out of view.
//! - [`RewardPreset::ApproachTheLight`] (seed 000's earlier task): +100 whenever the light is
//!   ahead (light state 3); −100 and the end when it is out of view; reaching it (the head's tip
//!   within `reach_radius`) ends the trial with +100.
//!
//! A trial is 50 s (the [`crate::env::TimeLimit`] wrapper: 20 decisions). A state that diverges
//! (non-finite, or faster than `max_speed` / `max_spin`) truncates the trial with
//! [`TrialEnd::Diverged`] and its reason, so a learner bootstraps and nothing panics.

use serde::{Deserialize, Serialize};

use crate::env::{Env, Step};
use crate::error::{Error, Result, check_range};
use crate::physics::chain::{Chain, ChainSpec, LinkShape, Placement};
use crate::physics::ground::{FrictionModel, GroundConfig, LinkGround};
use crate::physics::obstacles::{PegPhysics, Pegs, ScatterConfig};
use crate::physics::wires::{TailPulley, TailPulleyConfig};
use crate::physics::{Vec2, World, WorldConfig, cos_sin};
use crate::rng::Rng;
use crate::sensors::light::{CdsArray, CdsConfig, LightReading};
use crate::space::Space;

/// Table I: upper bounds of light states 0..=5 (state 6 is (3.80, 5]).
pub const LIGHT_BINS: [f32; 6] = [1.19, 1.45, 2.05, 2.95, 3.55, 3.80];
pub const LIGHT_STATES: usize = 7;
/// Table II: tail angles of body states 0..=4, degrees.
pub const TAIL_ANGLES_DEG: [f32; 5] = [-50.0, -25.0, 0.0, 25.0, 50.0];
pub const BODY_STATES: usize = 5;
pub const STATES: usize = LIGHT_STATES * BODY_STATES;
/// Table III: turn the tail −25°, hold, +25°.
pub const ACTIONS: usize = 3;
pub const ACTION_LABELS: [&str; ACTIONS] = ["tail -25 deg", "hold", "tail +25 deg"];
/// The task name in policy files.
pub const TASK: &str = "light-snake";

/// Table I's bin of a direction x.
pub fn light_bin(x: f32) -> usize {
    LIGHT_BINS.iter().filter(|&&b| x > b).count()
}

pub fn state_index(light: usize, tail: usize) -> usize {
    light * BODY_STATES + tail
}

#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum RewardPreset {
    /// The paper's task. The default.
    #[default]
    CircleTheLight,
    ApproachTheLight,
}

impl RewardPreset {
    pub fn name(self) -> &'static str {
        match self {
            RewardPreset::CircleTheLight => "circle-the-light",
            RewardPreset::ApproachTheLight => "approach-the-light",
        }
    }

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
    pub fn index(self) -> usize {
        self as usize
    }
}

/// A uniformly drawn start: tip-to-light distance in `distance`, bearing in `bearing_deg`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StartConfig {
    pub distance: [f32; 2],
    pub bearing_deg: [f32; 2],
}

impl StartConfig {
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
    OutOfView,
    ReachedLight,
    /// The physics state diverged; the sentence says which body and how.
    Diverged(String),
}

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
    pub fn from_json(json: &str) -> Result<Self> {
        serde_json::from_str(json).map_err(|e| Error::config("config", e.to_string()))
    }

    pub fn start(&self) -> StartConfig {
        self.start.clone().unwrap_or_else(|| self.reward.default_start())
    }

    /// Physics steps per decision.
    pub fn steps_per_decision(&self) -> usize {
        libm::round(self.decision_seconds / self.world.dt).max(1.0) as usize
    }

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

/// Everything one trial simulates.
struct Trial {
    world: World,
    chain: Chain,
    pulley: TailPulley,
    pegs: Pegs,
    tail: usize,
    reading: LightReading,
    /// The side the light was last seen on (true = left), for the out-of-view observation.
    last_left: bool,
    ended: Option<TrialEnd>,
    decisions: usize,
    last_transition: Option<(usize, usize)>,
}

/// The state-graph node of the out-of-view situation (the 35 states are nodes 0..35).
pub const OUT_OF_VIEW_NODE: usize = STATES;
/// Nodes of the state-transition graph: the 35 states and out-of-view.
pub const GRAPH_NODES: usize = STATES + 1;

/// Flat pose layout: see [`LightSnakeEnv::pose`].
pub const POSE_HEADER: usize = 15;
pub const POSE_LINK_STRIDE: usize = 6;
pub const POSE_PEG_STRIDE: usize = 4;

pub struct LightSnakeEnv {
    config: LightSnakeConfig,
    sensor: CdsArray,
    rng: Rng,
    trial: Trial,
    record_every: usize,
    frames: Vec<Vec<f32>>,
}

impl LightSnakeEnv {
    /// Builds the env with a first trial already set up (so it can be drawn before any step).
    pub fn new(config: LightSnakeConfig, seed: u64) -> Result<LightSnakeEnv> {
        config.validate()?;
        let sensor = CdsArray::new(config.sensor.clone(), config.body.links.len())?;
        let mut rng = Rng::seed(seed);
        let trial = Self::build_trial(&config, &sensor, &mut rng)?;
        Ok(LightSnakeEnv { config, sensor, rng, trial, record_every: 0, frames: Vec::new() })
    }

    fn build_trial(config: &LightSnakeConfig, sensor: &CdsArray, rng: &mut Rng) -> Result<Trial> {
        let light = Vec2::new(config.light[0], config.light[1]);
        let start = config.start();
        let lerp = |r: [f32; 2], u: f32| r[0] + (r[1] - r[0]) * u;
        let distance = lerp(start.distance, rng.unit_f32());
        let bearing = lerp(start.bearing_deg, rng.unit_f32()).to_radians();
        let around = 2.0 * std::f32::consts::PI * rng.unit_f32();
        let (c, s) = cos_sin(around);
        let tip = light + Vec2::new(c, s) * distance;
        // The light lies at `around + π` seen from the tip; the heading puts it at `bearing`.
        let heading = around + std::f32::consts::PI - bearing;
        let mut world = World::new(&config.world)?;
        let chain =
            Chain::build(&mut world, &config.body, Placement { x: tip.x, y: tip.y, heading })?;
        let mut pulley = TailPulley::new(config.wires.clone())?;
        pulley.check_stable(world.dt(), &chain)?;
        let placed = match config.arena {
            ArenaKind::Empty => Vec::new(),
            ArenaKind::Pegs => {
                let half_width =
                    config.body.links.iter().map(|l| l.width).fold(0.0, f32::max) / 2.0;
                let mut keep_out: Vec<(Vec2, f32)> = (0..chain.link_count())
                    .map(|i| {
                        (
                            chain.link(&world, i).position,
                            config.body.links[i].length / 2.0 + half_width,
                        )
                    })
                    .collect();
                keep_out.push((light, config.reach_radius.max(0.1)));
                config.pegs.scatter(light, &keep_out, rng)?
            }
        };
        let pegs = Pegs::build(&mut world, &placed, &config.peg_physics)?;
        pulley.reset(TAIL_ANGLES_DEG[2].to_radians());
        let mut trial = Trial {
            world,
            chain,
            pulley,
            pegs,
            tail: 2,
            reading: LightReading { x: None, total: 0.0 },
            last_left: false,
            ended: None,
            decisions: 0,
            last_transition: None,
        };
        trial.reading = Self::read_light(sensor, &trial, light);
        if let Some(x) = trial.reading.x {
            trial.last_left = x > 2.5;
        }
        Ok(trial)
    }

    fn read_light(sensor: &CdsArray, trial: &Trial, light: Vec2) -> LightReading {
        let chain = &trial.chain;
        sensor.read(
            (0..chain.link_count()).map(|i| {
                let s = chain.link(&trial.world, i);
                (s.position, s.angle)
            }),
            light,
        )
    }

    pub fn config(&self) -> &LightSnakeConfig {
        &self.config
    }

    pub fn light(&self) -> Vec2 {
        Vec2::new(self.config.light[0], self.config.light[1])
    }

    /// Takes effect at the next reset.
    pub fn set_reward(&mut self, reward: RewardPreset) {
        self.config.reward = reward;
    }

    /// Takes effect at the next reset.
    pub fn set_arena(&mut self, arena: ArenaKind) {
        self.config.arena = arena;
    }

    pub fn reading(&self) -> LightReading {
        self.trial.reading
    }

    pub fn tail_bin(&self) -> usize {
        self.trial.tail
    }

    /// The state the robot is in now; `None` when the light is out of view.
    pub fn state(&self) -> Option<usize> {
        self.trial.reading.x.map(|x| state_index(light_bin(x), self.trial.tail))
    }

    /// The observation: [`LightSnakeEnv::state`], or when out of view the outermost light bin on
    /// the side the light was last seen (the trial has ended then, so it is never bootstrapped).
    pub fn observation(&self) -> usize {
        self.state().unwrap_or_else(|| {
            state_index(if self.trial.last_left { LIGHT_STATES - 1 } else { 0 }, self.trial.tail)
        })
    }

    /// The graph node the robot is in: its state, or [`OUT_OF_VIEW_NODE`].
    pub fn node(&self) -> usize {
        self.state().unwrap_or(OUT_OF_VIEW_NODE)
    }

    /// `(from, to)` graph nodes of the last decision of this trial.
    pub fn last_transition(&self) -> Option<(usize, usize)> {
        self.trial.last_transition
    }

    /// Decisions taken in this trial.
    pub fn decisions(&self) -> usize {
        self.trial.decisions
    }

    pub fn trial_end(&self) -> Option<&TrialEnd> {
        self.trial.ended.as_ref()
    }

    /// Simulated seconds since the trial started.
    pub fn trial_time(&self) -> f64 {
        self.trial.world.time()
    }

    pub fn world(&self) -> &World {
        &self.trial.world
    }

    pub fn chain(&self) -> &Chain {
        &self.trial.chain
    }

    pub fn pulley(&self) -> &TailPulley {
        &self.trial.pulley
    }

    pub fn pegs(&self) -> &Pegs {
        &self.trial.pegs
    }

    /// Movable pegs now farther than `distance` m from where they were placed.
    pub fn pegs_moved(&self, distance: f32) -> usize {
        let now = self.trial.pegs.current(&self.trial.world);
        now.iter()
            .zip(self.trial.pegs.placed())
            .filter(|(a, b)| (Vec2::new(a.x - b.x, a.y - b.y)).length() > distance)
            .count()
    }

    /// Distance from the head's tip to the light, m.
    pub fn tip_distance(&self) -> f32 {
        (self.trial.chain.tip(&self.trial.world) - self.light()).length()
    }

    /// Changes link `link`'s velocity at once by `(dvx, dvy)` m/s (a poke from the page, or a
    /// test's perturbation).
    pub fn kick(&mut self, link: usize, dvx: f32, dvy: f32) -> Result<()> {
        if link >= self.trial.chain.link_count() {
            return Err(Error::config(
                "link",
                format!("must be < {}, got {link}", self.trial.chain.link_count()),
            ));
        }
        self.trial.chain.kick_link(&mut self.trial.world, link, Vec2::new(dvx, dvy));
        Ok(())
    }

    /// Records a pose every `every` physics steps during `step` (0 turns recording off).
    pub fn set_recording(&mut self, every: usize) {
        self.record_every = every;
        self.frames.clear();
    }

    /// The poses recorded since the last call, oldest first.
    pub fn take_frames(&mut self) -> Vec<Vec<f32>> {
        std::mem::take(&mut self.frames)
    }

    /// The scene as one flat array, for renderers:
    /// - header (`POSE_HEADER` = 15 values): link count N, peg count P, trial time (s),
    ///   light x, light y, sensor x (NaN when out of view), state (−1 when out of view),
    ///   tail angle ψ (rad), tail target (rad), left wire tension (N), right wire tension (N),
    ///   joint-angle sum the wires hold r·ψ/b (rad), actual joint-angle sum (rad),
    ///   light bin (−1 when out of view), tail bin;
    /// - N links front to back (`POSE_LINK_STRIDE` = 6 values each): centre x, centre y,
    ///   angle (rad), length, width, shape (0 box, 1 wedge pointing along +x);
    /// - P pegs (`POSE_PEG_STRIDE` = 4 values each): x, y, radius, movable (0 or 1).
    pub fn pose(&self) -> Vec<f32> {
        let t = &self.trial;
        let n = t.chain.link_count();
        let pegs = t.pegs.current(&t.world);
        let mut out =
            Vec::with_capacity(POSE_HEADER + n * POSE_LINK_STRIDE + pegs.len() * POSE_PEG_STRIDE);
        let light = self.light();
        let (sum, _) = t.chain.bend(&t.world);
        let tensions = t.pulley.tensions();
        let light_bin_now = t.reading.x.map_or(-1.0, |x| light_bin(x) as f32);
        out.extend_from_slice(&[
            n as f32,
            pegs.len() as f32,
            t.world.time() as f32,
            light.x,
            light.y,
            t.reading.x.unwrap_or(f32::NAN),
            self.state().map_or(-1.0, |s| s as f32),
            t.pulley.angle(),
            t.pulley.target(),
            tensions[0],
            tensions[1],
            t.pulley.sum_setting(),
            sum,
            light_bin_now,
            t.tail as f32,
        ]);
        for (i, spec) in t.chain.spec().links.iter().enumerate() {
            let s = t.chain.link(&t.world, i);
            let shape = if spec.shape == LinkShape::Wedge { 1.0 } else { 0.0 };
            out.extend_from_slice(&[
                s.position.x,
                s.position.y,
                s.angle,
                spec.length,
                spec.width,
                shape,
            ]);
        }
        for p in pegs {
            out.extend_from_slice(&[p.x, p.y, p.radius, if p.movable { 1.0 } else { 0.0 }]);
        }
        out
    }

    /// One physics step: forces, wires, solver. Returns a divergence reason, if any.
    fn physics_step(&mut self) -> Option<String> {
        let t = &mut self.trial;
        t.world.clear_forces();
        self.config.ground.apply(&mut t.world, &t.chain);
        t.pulley.apply(&mut t.world, &t.chain);
        t.world.step();
        t.world.check_sane(self.config.max_speed, self.config.max_spin)
    }

    fn reward(&self, reading: LightReading) -> (f64, Option<TrialEnd>) {
        let Some(x) = reading.x else { return (-100.0, Some(TrialEnd::OutOfView)) };
        let bin = light_bin(x);
        match self.config.reward {
            RewardPreset::CircleTheLight => {
                if bin >= 3 {
                    (-100.0, Some(TrialEnd::Penalty))
                } else if bin == 1 && self.trial.tail == 1 {
                    (100.0, None)
                } else {
                    (0.0, None)
                }
            }
            RewardPreset::ApproachTheLight => (if bin == 3 { 100.0 } else { 0.0 }, None),
        }
    }
}

impl Env for LightSnakeEnv {
    type Obs = usize;
    type Action = usize;

    fn observation_space(&self) -> Space {
        Space::Discrete { n: STATES }
    }

    fn action_space(&self) -> Space {
        Space::Discrete { n: ACTIONS }
    }

    fn reset(&mut self, seed: Option<u64>) -> usize {
        if let Some(seed) = seed {
            self.rng = Rng::seed(seed);
        }
        // The config was validated when the env was built and only presets change since, so
        // building a trial cannot fail; keep the old trial if it somehow does.
        if let Ok(trial) = Self::build_trial(&self.config, &self.sensor, &mut self.rng) {
            self.trial = trial;
        }
        self.frames.clear();
        self.observation()
    }

    fn step(&mut self, action: &usize) -> Result<Step<usize>> {
        if self.trial.ended.is_some() {
            return Err(Error::EpisodeOver);
        }
        if *action >= ACTIONS {
            return Err(Error::InvalidAction(format!("{action} is not in 0..{ACTIONS}")));
        }
        let from = self.node();
        let t = &mut self.trial;
        t.tail = (t.tail + *action).saturating_sub(1).min(BODY_STATES - 1);
        t.pulley.set_target(TAIL_ANGLES_DEG[t.tail].to_radians());
        let approach = self.config.reward == RewardPreset::ApproachTheLight;
        let mut reached = false;
        for k in 0..self.config.steps_per_decision() {
            if let Some(reason) = self.physics_step() {
                self.trial.ended = Some(TrialEnd::Diverged(reason));
                self.trial.last_transition = Some((from, self.node()));
                return Ok(Step {
                    obs: self.observation(),
                    reward: 0.0,
                    terminated: false,
                    truncated: true,
                });
            }
            if self.record_every > 0 && (k + 1) % self.record_every == 0 {
                self.trial.reading = Self::read_light(&self.sensor, &self.trial, self.light());
                let pose = self.pose();
                self.frames.push(pose);
            }
            if approach && self.tip_distance() < self.config.reach_radius {
                reached = true;
                break;
            }
        }
        let reading = Self::read_light(&self.sensor, &self.trial, self.light());
        self.trial.reading = reading;
        if let Some(x) = reading.x {
            self.trial.last_left = x > 2.5;
        }
        self.trial.decisions += 1;
        self.trial.last_transition = Some((from, self.node()));
        let (reward, end) =
            if reached { (100.0, Some(TrialEnd::ReachedLight)) } else { self.reward(reading) };
        let terminated = end.is_some();
        self.trial.ended = end;
        Ok(Step { obs: self.observation(), reward, terminated, truncated: false })
    }
}
