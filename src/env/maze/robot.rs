//! The maze robot deployed in physics, as the paper deploys its table on the real robot: a
//! differential-drive disc in the same maze built from wall colliders (rapier2d, top view), three
//! ray-cast range sensors (left, right, ahead) read as "obstacle within 30 cm", 90° turns on the
//! spot to a compass heading (the paper's magnetometer), and "forward" as one cell's drive to
//! the next cell centre. A learned 8-state table drives it unchanged.
//!
//! The wheels are ideal velocity motors: each physics step sets the body's velocity from the
//! commanded wheel speeds and rapier resolves contacts with the walls. A forward move with the
//! ahead sensor blocked does not drive (the grid's "bump, stay").

use rapier2d::prelude::*;
use serde::{Deserialize, Serialize};

use super::{Maze, Pose};
use crate::error::{Error, Result, check_range};
use crate::grid::{Cell, Heading};
use crate::physics::{Vec2, World, WorldConfig, obstacle_groups, robot_groups, wrap_angle};

/// The physical robot and its sensors.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MazeRobotConfig {
    /// Side of one maze cell, m. Default 0.5.
    pub cell_size: f32,
    /// Radius of the robot's disc, m. Default 0.12.
    pub radius: f32,
    /// Distance between the wheels, m. Default 0.2.
    pub wheel_base: f32,
    /// Top wheel speed, m/s. Default 0.4.
    pub max_wheel_speed: f32,
    /// A sensor reads "obstacle" below this range, measured from the robot's rim, m. Default 0.30
    /// (the paper's 30 cm).
    pub sensor_threshold: f32,
    /// Longest a single action may take before it is reported stuck, s. Default 10.
    pub max_action_seconds: f32,
    /// Physics step, s. Default 1/100.
    pub dt: f64,
}

impl Default for MazeRobotConfig {
    fn default() -> Self {
        MazeRobotConfig {
            cell_size: 0.5,
            radius: 0.12,
            wheel_base: 0.2,
            max_wheel_speed: 0.4,
            sensor_threshold: 0.30,
            max_action_seconds: 10.0,
            dt: 1.0 / 100.0,
        }
    }
}

impl MazeRobotConfig {
    /// Checks every field, and that the disc fits through a corridor.
    pub fn validate(&self) -> Result<()> {
        check_range("cell_size", self.cell_size as f64, 0.1, 10.0)?;
        check_range("radius", self.radius as f64, 0.01, self.cell_size as f64 * 0.45)?;
        check_range("wheel_base", self.wheel_base as f64, 0.01, 2.0 * self.radius as f64)?;
        check_range("max_wheel_speed", self.max_wheel_speed as f64, 0.01, 10.0)?;
        check_range("sensor_threshold", self.sensor_threshold as f64, 0.01, self.cell_size as f64)?;
        check_range("max_action_seconds", self.max_action_seconds as f64, 0.1, 600.0)?;
        check_range("dt", self.dt, 1e-4, 0.05)
    }
}

/// Compass angle of a grid heading in the world frame (x = columns, y = up = decreasing rows).
fn heading_angle(h: Heading) -> f32 {
    use std::f32::consts::{FRAC_PI_2, PI};
    match h {
        Heading::Right => 0.0,
        Heading::Up => FRAC_PI_2,
        Heading::Left => PI,
        Heading::Down => -FRAC_PI_2,
    }
}

/// The robot in a rapier2d world built from the maze's walls.
pub struct MazeRobot {
    world: World,
    body: RigidBodyHandle,
    maze: Maze,
    config: MazeRobotConfig,
    /// The compass heading the robot holds between turns.
    heading: Heading,
    trajectory: Vec<[f32; 3]>,
}

/// One deployment run.
#[cfg_attr(feature = "ts", derive(specta::Type))]
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Deployment {
    /// Cell after each action, start first.
    pub cells: Vec<Cell>,
    /// Sensor state read before each action.
    pub states: Vec<usize>,
    /// Action taken in each state.
    pub actions: Vec<usize>,
    /// Whether the goal cell was reached within the allowed actions.
    pub reached_goal: bool,
    /// Physics time the run took, s.
    pub simulated_seconds: f64,
    /// `[x, y, angle]` of the robot every `TRAJECTORY_EVERY` physics steps, for playback.
    pub trajectory: Vec<[f32; 3]>,
}

/// Physics steps between two recorded trajectory samples.
pub const TRAJECTORY_EVERY: u64 = 5;

impl MazeRobot {
    /// Builds the maze's walls (and a border) as fixed colliders and puts the robot on the
    /// start cell, facing the start heading.
    pub fn new(maze: &Maze, config: MazeRobotConfig) -> Result<MazeRobot> {
        config.validate()?;
        let mut world = World::new(&WorldConfig { dt: config.dt, ..WorldConfig::default() })?;
        let s = config.cell_size;
        let wall = |world: &mut World, r: isize, c: isize| {
            let centre = Vec2::new((c as f32 + 0.5) * s, -(r as f32 + 0.5) * s);
            world.rapier.insert_collider(
                ColliderBuilder::cuboid(s / 2.0, s / 2.0)
                    .translation(centre)
                    .collision_groups(obstacle_groups()),
                None,
            );
        };
        for r in -1..=maze.rows() as isize {
            for c in -1..=maze.cols() as isize {
                let border =
                    r < 0 || c < 0 || r == maze.rows() as isize || c == maze.cols() as isize;
                if border || maze.is_wall((r as usize, c as usize)) {
                    wall(&mut world, r, c);
                }
            }
        }
        let body = world
            .rapier
            .insert_body(RigidBodyBuilder::dynamic().can_sleep(false).linear_damping(0.0));
        world.rapier.insert_collider(
            ColliderBuilder::ball(config.radius)
                .density(100.0)
                .friction(0.0)
                .collision_groups(robot_groups()),
            Some(body),
        );
        let mut robot = MazeRobot {
            world,
            body,
            maze: maze.clone(),
            config,
            heading: maze.start_heading(),
            trajectory: Vec::new(),
        };
        robot.place(Pose { cell: maze.start(), heading: maze.start_heading() });
        Ok(robot)
    }

    /// Puts the robot at rest on a cell's centre, facing `pose.heading`.
    pub fn place(&mut self, pose: Pose) {
        let s = self.config.cell_size;
        let body = &mut self.world.rapier.bodies[self.body];
        body.set_translation(
            Vec2::new((pose.cell.1 as f32 + 0.5) * s, -(pose.cell.0 as f32 + 0.5) * s),
            true,
        );
        body.set_rotation(Rotation::from_angle(heading_angle(pose.heading)), true);
        body.set_linvel(Vec2::ZERO, true);
        body.set_angvel(0.0, true);
        self.heading = pose.heading;
        // One step so the broad phase knows every collider before the first ray cast.
        self.world.step();
    }

    /// `(x, y, angle)` of the robot in metres and radians.
    pub fn position(&self) -> (f32, f32, f32) {
        let b = &self.world.rapier.bodies[self.body];
        (b.translation().x, b.translation().y, b.rotation().angle())
    }

    /// The cell the robot's centre is in.
    pub fn cell(&self) -> Cell {
        let (x, y, _) = self.position();
        let s = self.config.cell_size;
        ((-y / s).max(0.0) as usize, (x / s).max(0.0) as usize)
    }

    /// Physics time simulated since the robot was built, s.
    pub fn simulated_seconds(&self) -> f64 {
        self.world.time()
    }

    /// Ranges from the rim to the nearest wall: left, right, ahead (m).
    pub fn ranges(&self) -> [f32; 3] {
        let (x, y, angle) = self.position();
        let range = |offset: f32| {
            let a = angle + offset;
            let ray = Ray::new(Vec2::new(x, y), Vec2::new(libm::cosf(a), libm::sinf(a)));
            let filter = QueryFilter::default().exclude_rigid_body(self.body);
            let far = 10.0 * self.config.cell_size;
            self.world.rapier.cast_ray(&ray, far, true, filter).map_or(far, |(_, toi)| toi)
                - self.config.radius
        };
        use std::f32::consts::FRAC_PI_2;
        [range(FRAC_PI_2), range(-FRAC_PI_2), range(0.0)]
    }

    /// The paper's 3-bit state from the three range sensors (bit 2 left, bit 1 right, bit 0 ahead).
    pub fn sensor_state(&self) -> usize {
        let [left, right, ahead] = self.ranges();
        let t = self.config.sensor_threshold;
        super::sensor_bits(left < t, right < t, ahead < t)
    }

    fn drive(&mut self, forward: f32, spin: f32) {
        let v_max = self.config.max_wheel_speed;
        // Wheel speeds v ± ω·b/2, each within the motor's limit.
        let half = self.config.wheel_base / 2.0;
        let spin = spin.clamp(-v_max / half, v_max / half);
        let forward = forward.clamp(-(v_max - spin.abs() * half), v_max - spin.abs() * half);
        let (_, _, angle) = self.position();
        let body = &mut self.world.rapier.bodies[self.body];
        body.set_linvel(Vec2::new(forward * libm::cosf(angle), forward * libm::sinf(angle)), true);
        body.set_angvel(spin, true);
        self.world.step();
        if self.world.steps().is_multiple_of(TRAJECTORY_EVERY) {
            let (x, y, a) = self.position();
            self.trajectory.push([x, y, a]);
        }
    }

    fn stop(&mut self) {
        let body = &mut self.world.rapier.bodies[self.body];
        body.set_linvel(Vec2::ZERO, true);
        body.set_angvel(0.0, true);
    }

    /// Carries out one of the paper's actions (0 turn left, 1 turn right, 2 forward) with the
    /// heading and distance controllers; errors when it takes longer than `max_action_seconds`.
    pub fn execute(&mut self, action: usize) -> Result<()> {
        let limit = (self.config.max_action_seconds as f64 / self.config.dt) as usize;
        match action {
            0 | 1 => {
                self.heading = if action == 0 {
                    self.heading.turned_left()
                } else {
                    self.heading.turned_right()
                };
                let target = heading_angle(self.heading);
                for _ in 0..limit {
                    let (_, _, angle) = self.position();
                    let error = wrap_angle(target - angle);
                    if error.abs() < 0.002 {
                        self.stop();
                        return Ok(());
                    }
                    self.drive(0.0, 12.0 * error);
                }
            }
            2 => {
                let ahead_blocked = self.sensor_state() & 1 == 1;
                let Some(next) = (!ahead_blocked)
                    .then(|| self.maze.open_neighbour(self.cell(), self.heading))
                    .flatten()
                else {
                    return Ok(());
                };
                let s = self.config.cell_size;
                let goal = Vec2::new((next.1 as f32 + 0.5) * s, -(next.0 as f32 + 0.5) * s);
                let target = heading_angle(self.heading);
                for _ in 0..limit {
                    let (x, y, angle) = self.position();
                    let (c, si) = (libm::cosf(target), libm::sinf(target));
                    let along = (goal.x - x) * c + (goal.y - y) * si;
                    let across = -(goal.x - x) * si + (goal.y - y) * c;
                    if along.abs() < 0.002 {
                        self.stop();
                        return Ok(());
                    }
                    self.drive(6.0 * along, 8.0 * wrap_angle(target - angle) + 20.0 * across);
                }
            }
            other => {
                return Err(Error::InvalidAction(format!(
                    "{other} is not in 0..3 (turn left, turn right, forward)"
                )));
            }
        }
        Err(Error::InvalidAction(format!(
            "action {action} did not finish within {} s",
            self.config.max_action_seconds
        )))
    }

    /// Drives the robot from the start with `policy` (sensor state 0..8 → action 0..3) until it
    /// reaches the goal or `max_actions` have been taken. The lab hands it a learned table's
    /// greedy action, as the exported C `act()` does.
    pub fn deploy(
        &mut self,
        mut policy: impl FnMut(usize) -> usize,
        max_actions: usize,
    ) -> Result<Deployment> {
        self.place(Pose { cell: self.maze.start(), heading: self.maze.start_heading() });
        self.trajectory.clear();
        let started = self.simulated_seconds();
        let mut run = Deployment {
            cells: vec![self.cell()],
            states: Vec::new(),
            actions: Vec::new(),
            reached_goal: false,
            simulated_seconds: 0.0,
            trajectory: Vec::new(),
        };
        for _ in 0..max_actions {
            let state = self.sensor_state();
            let action = policy(state);
            self.execute(action)?;
            run.states.push(state);
            run.actions.push(action);
            run.cells.push(self.cell());
            if self.cell() == self.maze.goal() {
                run.reached_goal = true;
                break;
            }
        }
        run.simulated_seconds = self.simulated_seconds() - started;
        run.trajectory = std::mem::take(&mut self.trajectory);
        Ok(run)
    }
}
