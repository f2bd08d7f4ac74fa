//! What the simulator reports each step, the observer that receives it, and a run summary.

use std::collections::VecDeque;

use nalgebra::{Isometry2, Point2, Vector2};

/// The window [`TrajectorySummary::peak_power_w`] averages over, s (one step when the step is
/// longer). 10 ms: long enough that the peak does not depend on the physics rate at 100 Hz and
/// above, short enough to show a start or a stop.
pub const PEAK_POWER_WINDOW_S: f64 = 0.010;

/// The robot's velocity at the base origin, in the robot frame.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Twist {
    /// Forward speed, m/s.
    pub forward_m_s: f64,
    /// Leftward (lateral) speed, m/s.
    pub lateral_m_s: f64,
    /// Yaw rate, rad/s (counter-clockwise positive).
    pub yaw_rate_rad_s: f64,
}

/// One wheel's state over a step.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct WheelTelemetry {
    /// Commanded wheel speed (after the speed limit), rad/s.
    pub commanded_rad_s: f64,
    /// The servo's profiled set point (the command reached at the profile acceleration), rad/s.
    pub set_point_rad_s: f64,
    /// Wheel speed at the end of the step, rad/s.
    pub speed_rad_s: f64,
    /// Motor terminal voltage set by the velocity loop (within ±supply), V.
    pub voltage_v: f64,
    /// Winding current, A (signed): its mean over the step (the speed averaged over the step).
    pub current_a: f64,
    /// The largest |winding current| over the step's servo control periods, A.
    pub peak_current_a: f64,
    /// Torque at the servo's output shaft, net of gear friction, N·m (signed).
    pub torque_n_m: f64,
    /// Electrical power drawn from the supply by this servo, standby included, W.
    pub power_w: f64,
    /// Longitudinal ground force on the robot at this wheel, N (forward positive).
    pub traction_force_n: f64,
    /// Lateral ground force on the robot at this wheel, N (leftward positive).
    pub lateral_force_n: f64,
    /// Longitudinal slip at the end of the step: ground speed of the contact point minus rim
    /// speed, m/s.
    pub slip_m_s: f64,
}

/// A contact between the robot and an obstacle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Contact {
    /// Index of the obstacle in `World::obstacles`.
    pub obstacle_index: usize,
    /// Deepest contact point on the robot, world frame, m.
    pub point_world_m: Point2<f64>,
    /// Contact normal pointing from the obstacle towards the robot, world frame.
    pub normal_world: Vector2<f64>,
    /// Impulse the obstacle applied to the robot during the step, N·s.
    pub impulse_n_s: f64,
    /// Penetration depth (0 when only touching), m.
    pub depth_m: f64,
}

/// Everything the simulator reports for one step.
#[derive(Debug, Clone, PartialEq)]
pub struct SimStep {
    /// Step index, from 1.
    pub index: u64,
    /// Simulated time at the end of the step, s.
    pub time_s: f64,
    /// Step length, s.
    pub dt_s: f64,
    /// The robot's pose: `p_world = world_from_robot * p_robot` (robot frame = base link
    /// projected to the ground).
    pub world_from_robot: Isometry2<f64>,
    /// Velocity, robot frame.
    pub twist: Twist,
    /// Left and right wheel.
    pub wheels: [WheelTelemetry; 2],
    /// Electrical power of both servos over the step, standby included, W
    /// (`power_motion_w + power_standby_w`).
    pub power_w: f64,
    /// Energy drawn since the start: the sum of `power_w · dt_s` over the steps so far, J.
    pub energy_j: f64,
    /// The servos' draw above their standby, W: what the path changes (motor, gear and tyre
    /// losses, mechanical work).
    pub power_motion_w: f64,
    /// The servos' standby draw, W (`2 · U · I_standby`, constant).
    pub power_standby_w: f64,
    /// The robot's other electronics (board, computer, lidar; the sidecar's `[[electronics]]`
    /// parts, each with its source), W, constant. Not part of `power_w`.
    pub power_baseline_w: f64,
    /// Cumulative `power_motion_w · dt_s` since the start, J.
    pub energy_motion_j: f64,
    /// Cumulative `power_standby_w · dt_s` since the start, J.
    pub energy_standby_j: f64,
    /// Cumulative `power_baseline_w · dt_s` since the start, J.
    pub energy_baseline_j: f64,
    /// Contacts with obstacles at the end of the step.
    pub contacts: Vec<Contact>,
}

impl SimStep {
    /// Forward speed, m/s.
    pub fn speed_m_s(&self) -> f64 {
        self.twist.forward_m_s
    }

    /// Heading, rad in (−π, π].
    pub fn yaw_rad(&self) -> f64 {
        self.world_from_robot.rotation.angle()
    }
}

/// Receives every step (a recorder, a plot, a test).
pub trait SimObserver {
    /// Called once per step, after the step.
    fn on_step(&mut self, step: &SimStep);
}

/// An observer that ignores everything.
#[derive(Debug, Default, Clone, Copy)]
pub struct NoopSimObserver;

impl SimObserver for NoopSimObserver {
    fn on_step(&mut self, _step: &SimStep) {}
}

impl<F: FnMut(&SimStep)> SimObserver for F {
    fn on_step(&mut self, step: &SimStep) {
        self(step);
    }
}

/// A summary of a run, accumulated step by step (itself an observer).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct TrajectorySummary {
    /// Steps seen.
    pub steps: u64,
    /// Simulated duration, s.
    pub duration_s: f64,
    /// Pose at the start (set by [`TrajectorySummary::new`]).
    pub start: Option<Isometry2<f64>>,
    /// Pose after the last step.
    pub end: Option<Isometry2<f64>>,
    /// Path length of the base origin, m.
    pub distance_m: f64,
    /// Total absolute heading change, rad.
    pub turned_rad: f64,
    /// Largest |forward speed|, m/s.
    pub max_speed_m_s: f64,
    /// Steps with at least one contact.
    pub contact_steps: u64,
    /// Obstacles touched, sorted, each once.
    pub obstacles_touched: Vec<usize>,
    /// Energy drawn by the servos (motion + standby), J.
    pub energy_j: f64,
    /// Largest servo power (motion + standby) over a single step, W: its window is the step, so it
    /// depends on the physics rate; see [`TrajectorySummary::peak_power_w`].
    pub max_power_w: f64,
    /// The servos' energy above standby, J (see [`SimStep::power_motion_w`]).
    pub energy_motion_j: f64,
    /// The servos' standby energy, J.
    pub energy_standby_j: f64,
    /// The other electronics' energy, J (not in `energy_j`).
    pub energy_baseline_j: f64,
    /// Largest servo power (motion + standby) averaged over a trailing window of
    /// `peak_power_window_s` (whole steps: [`PEAK_POWER_WINDOW_S`] = 10 ms, or one step when the
    /// step is longer), W.
    pub peak_power_w: f64,
    /// The window of `peak_power_w`, s.
    pub peak_power_window_s: f64,
    /// Largest |winding current| of one servo in a servo control period, A (the servo's supply
    /// current is this plus its standby current; compare with the stall current less standby).
    pub peak_winding_current_a: f64,
    /// The last steps' servo energies, for the windowed peak.
    window_j: VecDeque<f64>,
}

/// Which parts of the measured energy a path is scored with (the measured replacement of the
/// paper's analytic E, Eq. 24-28).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum EnergyScope {
    /// The servos' draw above standby only (default): what the path changes. Standby and
    /// baseline grow with the duration alone, so scoring with them minimises time rather than
    /// energy spent on motion, and the paper's E (motion work) has no such term.
    #[default]
    Motion,
    /// Both servos' full draw, motion + standby.
    Servos,
    /// Everything the battery supplies: motion + standby + baseline.
    Robot,
}

impl EnergyScope {
    /// Every scope, in order.
    pub const ALL: [EnergyScope; 3] =
        [EnergyScope::Motion, EnergyScope::Servos, EnergyScope::Robot];

    /// The scope's name as flags and files spell it.
    pub fn name(self) -> &'static str {
        match self {
            Self::Motion => "motion",
            Self::Servos => "servos",
            Self::Robot => "robot",
        }
    }

    /// The power counted in this scope from a step's three parts, W (motion, plus standby,
    /// plus the other electronics, added in that order).
    pub fn power_w(self, motion_w: f64, standby_w: f64, baseline_w: f64) -> f64 {
        match self {
            Self::Motion => motion_w,
            Self::Servos => motion_w + standby_w,
            Self::Robot => motion_w + standby_w + baseline_w,
        }
    }
}

impl std::str::FromStr for EnergyScope {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Self::ALL
            .into_iter()
            .find(|b| b.name() == s)
            .ok_or_else(|| format!("unknown energy basis `{s}` (known: motion, servos, robot)"))
    }
}

impl std::fmt::Display for EnergyScope {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl TrajectorySummary {
    /// A summary starting from pose `start`.
    pub fn new(start: Isometry2<f64>) -> Self {
        Self {
            start: Some(start),
            ..Self::default()
        }
    }

    /// Mean speed: distance over duration, m/s (0 for an empty run).
    pub fn mean_speed_m_s(&self) -> f64 {
        if self.duration_s > 0.0 {
            self.distance_m / self.duration_s
        } else {
            0.0
        }
    }

    /// The energy in `scope`, J.
    pub fn energy_in_j(&self, scope: EnergyScope) -> f64 {
        match scope {
            EnergyScope::Motion => self.energy_motion_j,
            EnergyScope::Servos => self.energy_motion_j + self.energy_standby_j,
            EnergyScope::Robot => {
                self.energy_motion_j + self.energy_standby_j + self.energy_baseline_j
            }
        }
    }

    /// Mean power of the servos: energy over duration, W.
    pub fn mean_power_w(&self) -> f64 {
        if self.duration_s > 0.0 {
            self.energy_j / self.duration_s
        } else {
            0.0
        }
    }
}

impl SimObserver for TrajectorySummary {
    fn on_step(&mut self, step: &SimStep) {
        if let Some(previous) = self.end.or(self.start) {
            self.distance_m +=
                (step.world_from_robot.translation.vector - previous.translation.vector).norm();
            self.turned_rad += previous
                .rotation
                .angle_to(&step.world_from_robot.rotation)
                .abs();
        }
        self.end = Some(step.world_from_robot);
        self.steps += 1;
        self.duration_s = step.time_s;
        self.max_speed_m_s = self.max_speed_m_s.max(step.twist.forward_m_s.abs());
        self.max_power_w = self.max_power_w.max(step.power_w);
        self.energy_j = step.energy_j;
        self.energy_motion_j = step.energy_motion_j;
        self.energy_standby_j = step.energy_standby_j;
        self.energy_baseline_j = step.energy_baseline_j;
        let window_steps = ((PEAK_POWER_WINDOW_S / step.dt_s).round() as usize).max(1);
        self.window_j.push_back(step.power_w * step.dt_s);
        while self.window_j.len() > window_steps {
            self.window_j.pop_front();
        }
        let window_s = self.window_j.len() as f64 * step.dt_s;
        let window_power_w = self.window_j.iter().sum::<f64>() / window_s;
        if window_power_w > self.peak_power_w {
            self.peak_power_w = window_power_w;
        }
        self.peak_power_window_s = window_steps as f64 * step.dt_s;
        for wheel in &step.wheels {
            self.peak_winding_current_a = self.peak_winding_current_a.max(wheel.peak_current_a);
        }
        if !step.contacts.is_empty() {
            self.contact_steps += 1;
            for c in &step.contacts {
                if let Err(at) = self.obstacles_touched.binary_search(&c.obstacle_index) {
                    self.obstacles_touched.insert(at, c.obstacle_index);
                }
            }
        }
    }
}
