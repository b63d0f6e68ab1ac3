//! The light-seeking passive snake of \[1\]: six links on passive joints with rubber springs,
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
//! - [`RewardPreset::ApproachTheLight`] (\[1\]'s earlier task): +100 whenever the light is
//!   ahead (light state 3); −100 and the end when it is out of view; reaching it (the head's tip
//!   within `reach_radius`) ends the trial with +100.
//!
//! A trial is 50 s (the [`crate::env::TimeLimit`] wrapper: 20 decisions). A state that diverges
//! (non-finite, or faster than `max_speed` / `max_spin`) truncates the trial with
//! [`TrialEnd::Diverged`] and its reason, so a learner bootstraps and nothing panics.

mod config;
mod env;

pub use config::{ArenaKind, LightSnakeConfig, Payoff, RewardPreset, StartConfig, TrialEnd};
pub use env::{
    GRAPH_NODES, LightSnakeEnv, OUT_OF_VIEW_NODE, POSE_HEADER, POSE_LINK_STRIDE, POSE_PEG_STRIDE,
};

/// Table I: upper bounds of light states 0..=5 (state 6 is (3.80, 5]).
pub const LIGHT_BINS: [f32; 6] = [1.19, 1.45, 2.05, 2.95, 3.55, 3.80];
/// Light states (Table I): seven bins of the direction x.
pub const LIGHT_STATES: usize = 7;
/// Table II: tail angles of body states 0..=4, degrees.
pub const TAIL_ANGLES_DEG: [f32; 5] = [-50.0, -25.0, 0.0, 25.0, 50.0];
/// Body states (Table II): five tail angles.
pub const BODY_STATES: usize = 5;
/// States in all: light state × tail state.
pub const STATES: usize = LIGHT_STATES * BODY_STATES;
/// Table III: turn the tail −25°, hold, +25°.
pub const ACTIONS: usize = 3;
/// Names of the actions, by number.
pub const ACTION_LABELS: [&str; ACTIONS] = ["tail -25 deg", "hold", "tail +25 deg"];
/// The task name in policy files.
pub const TASK: &str = "light-snake";
/// Simulated seconds per trial unless a config says otherwise: the paper's 20 decisions of 2.5 s.
pub const TRIAL_SECONDS: f64 = 50.0;

/// Table I's bin of a direction x.
pub fn light_bin(x: f32) -> usize {
    LIGHT_BINS.iter().filter(|&&b| x > b).count()
}

/// The state number of a light bin and a tail bin: `light · 5 + tail`.
pub fn state_index(light: usize, tail: usize) -> usize {
    light * BODY_STATES + tail
}

/// Table II's body state of a tail angle in degrees: the nearest of [`TAIL_ANGLES_DEG`], the
/// first on a tie (as the exported header's `tail_state` decides a robot's reading).
pub fn tail_state(tail_deg: f32) -> usize {
    (1..BODY_STATES).fold(0, |best, i| {
        let (d, e) = (tail_deg - TAIL_ANGLES_DEG[i], tail_deg - TAIL_ANGLES_DEG[best]);
        if d * d < e * e { i } else { best }
    })
}
