//! Sensors computed from a robot's pose, independent of the learner that reads them.

pub mod light;
