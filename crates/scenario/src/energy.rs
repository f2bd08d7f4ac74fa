//! Power and energy as a run accounts them: the parts the simulator reports (counted in the
//! simulator's [`EnergyScope`], the basis the paper's E is computed on) and the
//! rotation-in-place classification of Eq. 28's `t_θ`.

use antnav_sim::{EnergyScope, SimStep};
use serde::Serialize;

/// Power drawn over one step, split by what causes it, W.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PowerParts {
    /// The servos' draw above their standby: what the path changes.
    pub motion_w: f64,
    /// The servos' standby draw (constant while powered).
    pub standby_w: f64,
    /// The robot's other electronics (board, computer, lidar), when the robot model has them.
    pub baseline_w: f64,
}

impl PowerParts {
    /// The parts the simulator reports for `step`.
    pub fn of(step: &SimStep) -> Self {
        Self {
            motion_w: step.power_motion_w,
            standby_w: step.power_standby_w,
            baseline_w: step.power_baseline_w,
        }
    }

    /// The power counted in `scope`, W.
    pub fn on(&self, scope: EnergyScope) -> f64 {
        scope.power_w(self.motion_w, self.standby_w, self.baseline_w)
    }
}

/// When a step counts as turning in place (the `t_θ` of Eq. 28): forward speed below
/// `max_linear_mps` and yaw rate above `min_angular_radps`, both measured.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RotationThresholds {
    /// Largest |forward speed| of a rotation in place, m/s. Default 0.02 (a tenth of cruise).
    pub max_linear_mps: f64,
    /// Smallest |yaw rate| of a rotation in place, rad/s. Default 0.1.
    pub min_angular_radps: f64,
}

impl Default for RotationThresholds {
    fn default() -> Self {
        Self {
            max_linear_mps: 0.02,
            min_angular_radps: 0.1,
        }
    }
}

impl RotationThresholds {
    /// Whether a measured twist is a rotation in place.
    pub fn rotating_in_place(&self, linear_mps: f64, angular_radps: f64) -> bool {
        linear_mps.abs() < self.max_linear_mps && angular_radps.abs() > self.min_angular_radps
    }
}
