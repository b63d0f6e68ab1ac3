//! [`LightSnakeEnv`]: one trial simulated in rapier2d, a decision every `decision_seconds`, the
//! light read through the CdS cells and binned into the paper's states.

use super::config::{ArenaKind, LightSnakeConfig, Payoff, RewardPreset, TrialEnd};
use super::{ACTIONS, BODY_STATES, LIGHT_STATES, STATES, TAIL_ANGLES_DEG, light_bin, state_index};
use crate::env::{Env, Step};
use crate::error::{Error, Result};
use crate::physics::chain::{Chain, LinkShape, Placement};
use crate::physics::obstacles::Pegs;
use crate::physics::wires::TailPulley;
use crate::physics::{Vec2, World, cos_sin};
use crate::rng::Rng;
use crate::sensors::light::{CdsArray, LightReading};
use crate::space::Space;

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
/// Values per link in the pose layout.
pub const POSE_LINK_STRIDE: usize = 6;
/// Values per peg in the pose layout.
pub const POSE_PEG_STRIDE: usize = 4;

/// The light-seeking snake behind Gymnasium's contract: one step is one decision of the tail motor.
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

    /// The settings it was built with.
    pub fn config(&self) -> &LightSnakeConfig {
        &self.config
    }

    /// Where the light stands, m.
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

    /// The generator the next unseeded `reset` draws the trial's start (and pegs) from (a lab
    /// snapshot stores it, so a resumed run starts the same trials).
    pub fn rng(&self) -> &Rng {
        &self.rng
    }

    /// Replaces the generator [`LightSnakeEnv::rng`] returns.
    pub fn set_rng(&mut self, rng: Rng) {
        self.rng = rng;
    }

    /// The CdS cells' last reading.
    pub fn reading(&self) -> LightReading {
        self.trial.reading
    }

    /// The tail state (Table II bin, 0..5).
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

    /// Why the running trial ended, if it has.
    pub fn trial_end(&self) -> Option<&TrialEnd> {
        self.trial.ended.as_ref()
    }

    /// Simulated seconds since the trial started.
    pub fn trial_time(&self) -> f64 {
        self.trial.world.time()
    }

    /// The physics world of the running trial.
    pub fn world(&self) -> &World {
        &self.trial.world
    }

    /// The links and their joints.
    pub fn chain(&self) -> &Chain {
        &self.trial.chain
    }

    /// The two-wire tail pulley.
    pub fn pulley(&self) -> &TailPulley {
        &self.trial.pulley
    }

    /// The pegs of the arena (none in the empty one).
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
        let light = reading.x.map(light_bin);
        match (self.config.reward.payoff(light, self.trial.tail), light) {
            (Payoff::Penalty, None) => (-100.0, Some(TrialEnd::OutOfView)),
            (Payoff::Penalty, Some(_)) => (-100.0, Some(TrialEnd::Penalty)),
            (Payoff::Reward, _) => (100.0, None),
            (Payoff::Nothing, _) => (0.0, None),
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
