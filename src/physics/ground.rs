//! Ground friction for top-view robots, applied as one force and one torque per link each step.
//!
//! Per link with tangential unit `t` (its +x), normal `n` and centre velocity `v`:
//! - viscous: `f = −(c_t (v·t − u) t + c_n (v·n) n)`;
//! - regularised Coulomb: `f = −m g (μ_t s(v·t − u) t + μ_n s(v·n) n)`, `s(x) = x / √(x² + ε²)`.
//!
//! `u` is the speed of the link's driven wheels (0 for unpowered links): a wheel turning at `u`
//! pulls the link until it rolls forward at `u`, so the same term is both the wheels' traction
//! and their rolling resistance. A spinning link also feels the lateral term over its length,
//! a torque `−c_n ℓ² ω` (viscous) or `−m g μ_n ℓ s(ℓ ω)` with ℓ = length/√12.
//!
//! Isotropic friction (`c_t = c_n`) cannot propel an undulating chain; wheel-like anisotropy
//! (`c_n ≫ c_t`) can. The forces are explicit, so `dt · c_n / m` (viscous) and `dt · g μ_n / ε`
//! (Coulomb) must stay below 1: [`GroundConfig::check_stable`] refuses larger values.

use serde::{Deserialize, Serialize};

use super::{Vec2, World};
use crate::error::{Error, Result, check_range};

/// How the ground resists a link's motion, along (`_t`) and across (`_n`) it.
#[cfg_attr(feature = "ts", derive(specta::Type))]
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum FrictionModel {
    /// Coefficients in N·s/m per link.
    Viscous {
        /// Along the link.
        c_t: f32,
        /// Across the link.
        c_n: f32,
    },
    /// Friction coefficients and the regularising speed ε, m/s.
    Coulomb {
        /// Along the link.
        mu_t: f32,
        /// Across the link.
        mu_n: f32,
        /// The speed over which the force turns smoothly from one sign to the other, m/s.
        eps: f32,
    },
}

impl FrictionModel {
    /// Refuses settings out of range, naming the field.
    pub fn validate(&self) -> Result<()> {
        match *self {
            FrictionModel::Viscous { c_t, c_n } => {
                check_range("ground.c_t", c_t as f64, 0.0, 1e4)?;
                check_range("ground.c_n", c_n as f64, 0.0, 1e4)
            }
            FrictionModel::Coulomb { mu_t, mu_n, eps } => {
                check_range("ground.mu_t", mu_t as f64, 0.0, 10.0)?;
                check_range("ground.mu_n", mu_n as f64, 0.0, 10.0)?;
                check_range("ground.eps", eps as f64, 1e-5, 10.0)
            }
        }
    }

    /// The largest `dt · (stiffest friction slope) / m` this model gives a link of mass `m`.
    fn explicit_gain(&self, dt: f32, mass: f32, g: f32) -> f32 {
        match *self {
            FrictionModel::Viscous { c_t, c_n } => dt * c_t.max(c_n) / mass,
            FrictionModel::Coulomb { mu_t, mu_n, eps } => dt * g * mu_t.max(mu_n) / eps,
        }
    }
}

/// One link's contact with the ground.
#[cfg_attr(feature = "ts", derive(specta::Type))]
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct LinkGround {
    /// Default: viscous, c_t 3, c_n 12 N·s/m (wheels: rolling along, skidding across).
    pub model: FrictionModel,
    /// Driven-wheel speed along the link's +x, m/s. Default 0 (unpowered).
    pub wheel_speed: f32,
}

impl Default for LinkGround {
    fn default() -> Self {
        LinkGround { model: FrictionModel::Viscous { c_t: 3.0, c_n: 12.0 }, wheel_speed: 0.0 }
    }
}

/// The ground under every link of a chain (or any list of bodies).
#[cfg_attr(feature = "ts", derive(specta::Type))]
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct GroundConfig {
    /// One entry per link, front to back; a shorter list repeats its last entry.
    /// Default: one [`LinkGround::default`].
    pub links: Vec<LinkGround>,
    /// m/s², the normal load of Coulomb friction. Default 9.81.
    pub g: f32,
}

impl Default for GroundConfig {
    fn default() -> Self {
        GroundConfig { links: vec![LinkGround::default()], g: 9.81 }
    }
}

impl GroundConfig {
    /// The same contact under every link.
    pub fn uniform(link: LinkGround) -> GroundConfig {
        GroundConfig { links: vec![link], ..GroundConfig::default() }
    }

    /// Refuses settings out of range, naming the field.
    pub fn validate(&self) -> Result<()> {
        if self.links.is_empty() {
            return Err(Error::config("ground.links", "needs at least one entry"));
        }
        for l in &self.links {
            l.model.validate()?;
            check_range("ground.wheel_speed", l.wheel_speed as f64, -100.0, 100.0)?;
        }
        check_range("ground.g", self.g as f64, 0.0, 100.0)
    }

    /// Link `i`'s contact: its own entry, or the last one for links past the list.
    pub fn for_link(&self, i: usize) -> &LinkGround {
        &self.links[i.min(self.links.len() - 1)]
    }

    /// Refuses friction too stiff for explicit forces at this `dt` with these link masses.
    pub fn check_stable(&self, dt: f32, masses: &[f32]) -> Result<()> {
        for (i, &m) in masses.iter().enumerate() {
            let gain = self.for_link(i).model.explicit_gain(dt, m, self.g);
            if gain > 1.0 {
                return Err(Error::config(
                    "ground",
                    format!(
                        "link {i}: dt·(friction slope)/m = {gain:.3} > 1 makes the explicit friction unstable; lower the friction or dt"
                    ),
                ));
            }
        }
        Ok(())
    }
}

/// Regularised sign, `x / √(x² + ε²)`.
fn soft_sign(x: f32, eps: f32) -> f32 {
    x / libm::sqrtf(x * x + eps * eps)
}

/// The ground force and torque on one body moving with `v` and spin `w`, its +x along `t`
/// (a unit vector).
pub fn friction(
    ground: &LinkGround,
    g: f32,
    mass: f32,
    length: f32,
    t: Vec2,
    v: Vec2,
    w: f32,
) -> (Vec2, f32) {
    let (c, s) = (t.x, t.y);
    let n = Vec2::new(-s, c);
    let (vt, vn) = (v.dot(t) - ground.wheel_speed, v.dot(n));
    let ell = length * (1.0 / 12f32.sqrt());
    match ground.model {
        FrictionModel::Viscous { c_t, c_n } => {
            (-(t * (c_t * vt) + n * (c_n * vn)), -c_n * ell * ell * w)
        }
        FrictionModel::Coulomb { mu_t, mu_n, eps } => {
            let load = mass * g;
            (
                -(t * (load * mu_t * soft_sign(vt, eps)) + n * (load * mu_n * soft_sign(vn, eps))),
                -load * mu_n * ell * soft_sign(ell * w, eps),
            )
        }
    }
}

impl GroundConfig {
    /// Adds each link's ground force and torque (call after [`World::clear_forces`]).
    pub fn apply(&self, world: &mut World, chain: &super::chain::Chain) {
        for (i, (&h, spec)) in chain.link_handles().iter().zip(&chain.spec().links).enumerate() {
            let body = &mut world.rapier.bodies[h];
            let (f, tau) = friction(
                self.for_link(i),
                self.g,
                spec.mass,
                spec.length,
                Vec2::new(body.rotation().cos(), body.rotation().sin()),
                body.linvel(),
                body.angvel(),
            );
            body.add_force(f, false);
            body.add_torque(tau, false);
        }
    }
}
