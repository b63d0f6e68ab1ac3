//! The two-wire tail pulley of seed 000: two wires run along both sides of the chain, at
//! distance `b` from the joint axes, to a pulley of radius `r` on a tail motor at angle `ψ`.
//!
//! Bending joint `i` by `θ_i` (positive = left) shortens the left side by `b θ_i` and lengthens
//! the right side by as much, while turning the pulley by `ψ` takes in `r ψ` of the left wire and
//! pays out `r ψ` of the right one. Both wires are taut when `b Σθ = r ψ`, so the wires fix the
//! SUM of the joint angles, `Σθ = r ψ / b`, and leave its distribution to the rubbers and to
//! whatever pushes the body. A wire stretched by `δ` pulls with `T = T₀ + k δ + c δ̇` (never
//! below 0: a wire cannot push, and never above what the tail motor can hold), and the internal moment at every joint is the same,
//! `b (T_left − T_right)`: equal torques at every joint.
//!
//! The torques are explicit forces. The sum mode's stiffness is `K = 2 k b²` (both wires taut) and
//! only the end links feel it (inner links get `+τ` and `−τ` from their two joints), so
//! [`TailPulley::check_stable`] asks `K dt² (1/I_front + 1/I_back) ≤ 1.5` and
//! `2 c b² dt (1/I_front + 1/I_back) ≤ 1`.

use serde::{Deserialize, Serialize};

use super::World;
use super::chain::Chain;
use crate::error::{Error, Result, check_range};

/// The tail pulley and its two wires (see the module docs).
#[cfg_attr(feature = "ts", derive(specta::Type))]
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TailPulleyConfig {
    /// Pulley radius r, m. Default 0.046.
    pub pulley_radius: f32,
    /// Wire offset b from the joint axes, m. Default 0.02 (so r/b = 2.3: ψ = 25° bends the body
    /// by 57.5° in total).
    pub wire_offset: f32,
    /// Axial stiffness of each wire, N/m. Default 1875 (sum-mode stiffness 2 k b² = 1.5 N·m/rad).
    pub stiffness: f32,
    /// Axial damping of each wire, N·s/m. Default 5.
    pub damping: f32,
    /// Tension of each wire when the sum is at its setting, N. Default 2.
    pub pretension: f32,
    /// Tail motor speed, rad/s. Default 100°/s (1.745 rad/s).
    pub motor_speed: f32,
    /// Most tension the tail motor can hold in a wire, N (its stall torque over r). A body
    /// pinned by an obstacle then cannot wind a wire up without bound. Default 6.
    pub max_tension: f32,
}

impl Default for TailPulleyConfig {
    fn default() -> Self {
        TailPulleyConfig {
            pulley_radius: 0.046,
            wire_offset: 0.02,
            stiffness: 1875.0,
            damping: 5.0,
            pretension: 2.0,
            motor_speed: 100f32.to_radians(),
            max_tension: 6.0,
        }
    }
}

impl TailPulleyConfig {
    /// Refuses settings out of range, naming the field.
    pub fn validate(&self) -> Result<()> {
        check_range("wires.pulley_radius", self.pulley_radius as f64, 1e-4, 1.0)?;
        check_range("wires.wire_offset", self.wire_offset as f64, 1e-4, 1.0)?;
        check_range("wires.stiffness", self.stiffness as f64, 0.0, 1e8)?;
        check_range("wires.damping", self.damping as f64, 0.0, 1e6)?;
        check_range("wires.pretension", self.pretension as f64, 0.0, 1e4)?;
        check_range("wires.motor_speed", self.motor_speed as f64, 1e-3, 1e3)?;
        check_range("wires.max_tension", self.max_tension as f64, self.pretension as f64, 1e5)
    }

    /// `r / b`: joint-angle sum per radian of tail angle.
    pub fn ratio(&self) -> f32 {
        self.pulley_radius / self.wire_offset
    }
}

/// The tail motor, its two wires, and the tensions of the last step.
#[derive(Clone, Debug, PartialEq)]
pub struct TailPulley {
    config: TailPulleyConfig,
    angle: f32,
    target: f32,
    tensions: [f32; 2],
}

impl TailPulley {
    /// The motor at rest with both wires at the pretension; refuses an invalid config.
    pub fn new(config: TailPulleyConfig) -> Result<TailPulley> {
        config.validate()?;
        let tensions = [config.pretension; 2];
        Ok(TailPulley { config, angle: 0.0, target: 0.0, tensions })
    }

    /// The settings it was made with.
    pub fn config(&self) -> &TailPulleyConfig {
        &self.config
    }

    /// Refuses a wire too stiff or too damped for explicit torques on this chain at this `dt`.
    pub fn check_stable(&self, dt: f32, chain: &Chain) -> Result<()> {
        let links = &chain.spec().links;
        let mobility = 1.0 / links[0].inertia() + 1.0 / links[links.len() - 1].inertia();
        let b2 = self.config.wire_offset * self.config.wire_offset;
        let stiff = 2.0 * self.config.stiffness * b2 * dt * dt * mobility;
        let damp = 2.0 * self.config.damping * b2 * dt * mobility;
        if stiff > 1.5 || damp > 1.0 {
            return Err(Error::config(
                "wires",
                format!(
                    "K·dt²·(1/I) = {stiff:.3} (max 1.5) and D·dt·(1/I) = {damp:.3} (max 1): the wire is too stiff for dt = {dt}; lower stiffness/damping or dt"
                ),
            ));
        }
        Ok(())
    }

    /// Tail motor angle ψ now, rad.
    pub fn angle(&self) -> f32 {
        self.angle
    }

    /// The angle the tail motor is turning to.
    pub fn target(&self) -> f32 {
        self.target
    }

    /// Sets the angle ψ the tail motor turns to, rad.
    pub fn set_target(&mut self, psi: f32) {
        self.target = psi;
    }

    /// Puts the motor at `psi` at once (for resets).
    pub fn reset(&mut self, psi: f32) {
        self.angle = psi;
        self.target = psi;
        self.tensions = [self.config.pretension; 2];
    }

    /// The joint-angle sum the wires hold at the current tail angle, `r ψ / b`.
    pub fn sum_setting(&self) -> f32 {
        self.config.ratio() * self.angle
    }

    /// Wire tensions `[left, right]` of the last step, N.
    pub fn tensions(&self) -> [f32; 2] {
        self.tensions
    }

    /// Turns the motor toward its target for one step, then adds the wires' equal torques to
    /// every joint (call after [`World::clear_forces`]).
    pub fn apply(&mut self, world: &mut World, chain: &Chain) {
        let dt = world.dt();
        let max_turn = self.config.motor_speed * dt;
        let turn = (self.target - self.angle).clamp(-max_turn, max_turn);
        self.angle += turn;
        let psi_rate = turn / dt;
        let (sum, sum_rate) = chain.bend(world);
        let c = &self.config;
        // Left wire stretch: what the body's shape asks of it minus what the pulley lets out.
        let stretch = c.pulley_radius * self.angle - c.wire_offset * sum;
        let stretch_rate = c.pulley_radius * psi_rate - c.wire_offset * sum_rate;
        let pull = c.stiffness * stretch + c.damping * stretch_rate;
        let left = (c.pretension + pull).clamp(0.0, c.max_tension);
        let right = (c.pretension - pull).clamp(0.0, c.max_tension);
        self.tensions = [left, right];
        chain.add_equal_joint_torques(world, c.wire_offset * (left - right));
    }
}
