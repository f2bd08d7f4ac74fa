//! Power and energy as a run accounts them: the parts the simulator reports, the basis the
//! paper's E is computed on, and the rotation-in-place classification of Eq. 28's `t_θ`.

use antnav_sim::SimStep;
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

    /// The power counted on `basis`, W.
    pub fn on(&self, basis: EnergyBasis) -> f64 {
        match basis {
            EnergyBasis::Motion => self.motion_w,
            EnergyBasis::Servos => self.motion_w + self.standby_w,
            EnergyBasis::Robot => self.motion_w + self.standby_w + self.baseline_w,
        }
    }
}

/// Which power the paper's E (Eq. 24–28) counts, measured and analytic alike; the same
/// choice as the simulator's [`antnav_sim::EnergyScope`], with the same names and default.
///
/// Default [`EnergyBasis::Motion`]: the servos' draw above standby, what the path's length and
/// turns change. Standby and the other electronics grow with the duration alone, so scoring
/// with them ranks paths by time; `Servos` adds the standby, `Robot` everything the battery
/// supplies (a whole-robot budget).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum EnergyBasis {
    /// The servos' draw above standby.
    #[default]
    Motion,
    /// Both servos' whole draw (motion + standby).
    Servos,
    /// Servos plus the robot's other electronics.
    Robot,
}

impl From<EnergyBasis> for antnav_sim::EnergyScope {
    fn from(b: EnergyBasis) -> Self {
        match b {
            EnergyBasis::Motion => Self::Motion,
            EnergyBasis::Servos => Self::Servos,
            EnergyBasis::Robot => Self::Robot,
        }
    }
}

impl EnergyBasis {
    /// Every basis, in order.
    pub const ALL: [EnergyBasis; 3] =
        [EnergyBasis::Motion, EnergyBasis::Servos, EnergyBasis::Robot];

    /// The name used in flags and files.
    pub fn name(self) -> &'static str {
        match self {
            EnergyBasis::Motion => "motion",
            EnergyBasis::Servos => "servos",
            EnergyBasis::Robot => "robot",
        }
    }
}

impl std::str::FromStr for EnergyBasis {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Self::ALL
            .into_iter()
            .find(|b| b.name() == s)
            .ok_or_else(|| format!("unknown energy basis `{s}` (known: motion, servos, robot)"))
    }
}

impl std::fmt::Display for EnergyBasis {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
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
