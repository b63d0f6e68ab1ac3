//! CdS light cells, combined into one direction as seed 000's analog circuit does: every link
//! carries a module of cells facing different ways, the cells facing the same way on all links
//! are summed into one channel, and the direction is the channels' equilibrium point (their
//! weighted centroid), `x = 5 · Σ k C_k / ((K − 1) Σ C_k)` for channels `k = 0..K` ordered
//! right to left. So `x ∈ [0, 5]`, 2.5 is straight ahead and `x < 2.5` means the light is on the
//! right.
//!
//! A cell's response is a cardioid lobe `((1 + cos Δ) / 2)^p` around its axis (CdS cells answer
//! best from the front) times the lamp's illuminance `1 / (d² + h²)` for a lamp at height `h`.
//! A module sees nothing beyond `field_of_view` of its link's heading (the body shades it), so
//! light from behind reads as darkness. "Out of view" is the paper's "out of the observable
//! range": the total is below what a straight body sees of the light straight ahead at `range`.
//!
//! With the defaults (cells at −75°…75° by 30°, p = 1) a straight body reads x ≈ 2.5 + 1.3·β/90°
//! for a bearing β up to ±120°: abeam on the right (β = −90°) gives 1.30, inside Table I's
//! state 1.

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result, check_range};
use crate::physics::{Vec2, wrap_angle};

/// The cells' layout and response (see the module docs); `Default` is seed 000's.
#[cfg_attr(feature = "ts", derive(specta::Type))]
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CdsConfig {
    /// Cell axes relative to the link's heading, degrees, right (negative) to left.
    /// Default −75, −45, −15, 15, 45, 75.
    pub cell_axes_deg: Vec<f32>,
    /// Lobe exponent p. Default 1.
    pub lobe_power: f32,
    /// A module sees the light only within ± this of its link's heading, degrees. Default 135.
    pub field_of_view_deg: f32,
    /// Lamp height above the ground, m. Default 0.2.
    pub lamp_height: f32,
    /// The light is out of view when darker than straight ahead at this distance, m. Default 3.
    pub range: f32,
}

impl Default for CdsConfig {
    fn default() -> Self {
        CdsConfig {
            cell_axes_deg: vec![-75.0, -45.0, -15.0, 15.0, 45.0, 75.0],
            lobe_power: 1.0,
            field_of_view_deg: 135.0,
            lamp_height: 0.2,
            range: 3.0,
        }
    }
}

impl CdsConfig {
    /// Refuses settings out of range, naming the field.
    pub fn validate(&self) -> Result<()> {
        if self.cell_axes_deg.len() < 2 || self.cell_axes_deg.len() > 64 {
            return Err(Error::config(
                "sensor.cell_axes_deg",
                format!("needs 2..=64 cells, got {}", self.cell_axes_deg.len()),
            ));
        }
        for a in &self.cell_axes_deg {
            check_range("sensor.cell_axes_deg", *a as f64, -180.0, 180.0)?;
        }
        check_range("sensor.lobe_power", self.lobe_power as f64, 0.1, 32.0)?;
        check_range("sensor.field_of_view_deg", self.field_of_view_deg as f64, 1.0, 180.0)?;
        check_range("sensor.lamp_height", self.lamp_height as f64, 1e-3, 100.0)?;
        check_range("sensor.range", self.range as f64, 1e-2, 1e3)
    }
}

/// One reading of the whole body.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct LightReading {
    /// Direction in [0, 5]; `None` when out of view.
    pub x: Option<f32>,
    /// Summed response of every cell.
    pub total: f32,
}

/// A module on each of `modules` links.
#[derive(Clone, Debug, PartialEq)]
pub struct CdsArray {
    config: CdsConfig,
    axes: Vec<f32>,
    threshold: f32,
}

impl CdsArray {
    /// The cells of `config` on each of `modules` links; refuses an invalid config or no modules.
    pub fn new(config: CdsConfig, modules: usize) -> Result<CdsArray> {
        config.validate()?;
        if modules == 0 {
            return Err(Error::config("sensor", "needs at least one module"));
        }
        let axes: Vec<f32> = config.cell_axes_deg.iter().map(|a| a.to_radians()).collect();
        let mut array = CdsArray { config, axes, threshold: 0.0 };
        let ahead: f32 = array.axes.iter().map(|&a| array.lobe(-a)).sum();
        array.threshold = modules as f32 * ahead * array.illuminance(array.config.range);
        Ok(array)
    }

    /// The settings it was made with.
    pub fn config(&self) -> &CdsConfig {
        &self.config
    }

    fn lobe(&self, delta: f32) -> f32 {
        let base = 0.5 * (1.0 + libm::cosf(delta));
        if self.config.lobe_power == 1.0 { base } else { libm::powf(base, self.config.lobe_power) }
    }

    fn illuminance(&self, d: f32) -> f32 {
        1.0 / (d * d + self.config.lamp_height * self.config.lamp_height)
    }

    /// Reads the light from modules at `(position, heading)`.
    pub fn read(
        &self,
        modules: impl IntoIterator<Item = (Vec2, f32)>,
        light: Vec2,
    ) -> LightReading {
        let fov = self.config.field_of_view_deg.to_radians();
        let k = self.axes.len();
        let (mut total, mut moment) = (0.0f32, 0.0f32);
        for (at, heading) in modules {
            let to = light - at;
            let bearing = wrap_angle(libm::atan2f(to.y, to.x) - heading);
            if bearing.abs() > fov {
                continue;
            }
            let lux = self.illuminance(to.length());
            for (i, &axis) in self.axes.iter().enumerate() {
                let c = lux * self.lobe(bearing - axis);
                total += c;
                moment += i as f32 * c;
            }
        }
        if total < self.threshold || total <= 0.0 {
            return LightReading { x: None, total };
        }
        LightReading { x: Some((5.0 * moment / ((k - 1) as f32 * total)).clamp(0.0, 5.0)), total }
    }
}
