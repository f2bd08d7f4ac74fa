//! What a run reports: planned versus executed, with measured energy and the objective R.

use serde::{Deserialize, Serialize};

/// How a run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Outcome {
    /// The goal checker passed (position, and heading when one was asked for).
    Reached,
    /// The robot touched an obstacle; the run stopped at the first contact.
    Collision,
    /// The time limit passed before the goal was reached.
    Timeout,
    /// The robot made no progress for the stall time (see [`crate::RunSpec::stall_time_s`]).
    Stalled,
    /// The planner found no path; nothing was driven.
    NoPath,
    /// The caller asked the run to stop (Ctrl-C in `antnav run`): the result covers what was
    /// planned and driven until then.
    Cancelled,
}

impl Outcome {
    /// The name used in JSON and reports.
    pub fn name(self) -> &'static str {
        match self {
            Outcome::Reached => "reached",
            Outcome::Collision => "collision",
            Outcome::Timeout => "timeout",
            Outcome::Stalled => "stalled",
            Outcome::NoPath => "no_path",
            Outcome::Cancelled => "cancelled",
        }
    }
}

impl std::fmt::Display for Outcome {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// One run, planned versus executed. Its JSON keys are the stable machine interface of
/// `antnav run --format json`.
///
/// Which terms are measured:
/// - `r_measured` (Eq. 31) takes the executed length for L, the safety index S (Eq. 20–23) of
///   the executed trajectory, the measured energy `energy_j` for E, and the measured travel
///   time for T (`t_L + t_θ` as driven).
/// - `r_analytic` takes the planned (post-processed) path's length and S, the analytic E of
///   Eq. 24–28 with the calibrated constants (`e_analytic_j`), and T = `t_L + t_θ` of that
///   model.
///
/// Both use the same weights (Table 5's by default) and the same energy basis (see
/// [`crate::EnergyScope`]). Planning compute time is reported apart (`planning_time_s`) and is
/// not part of either R, so R is reproducible. Fields that need a path are `None` for
/// `no_path`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunResult {
    /// How the run ended.
    pub outcome: Outcome,
    /// Whether the goal checker passed.
    pub reached_goal: bool,
    /// Simulation steps with at least one contact (0 or 1: a run stops at its first contact).
    pub contacts: u64,
    /// Length of the path the tracker was given (after post-processing), m.
    pub planned_length_m: Option<f64>,
    /// Length travelled by the robot's base origin, m.
    pub executed_length_m: f64,
    /// Mean distance of the base origin from the planned path, sampled at the control rate, m.
    pub cross_track_mean_m: Option<f64>,
    /// Root mean square of the same, m.
    pub cross_track_rms_m: Option<f64>,
    /// Largest value of the same, m.
    pub cross_track_max_m: Option<f64>,
    /// Simulated time from the start of driving to the end of the run, s.
    pub travel_time_s: f64,
    /// Simulated time spent turning in place, s (see [`crate::RotationThresholds`]).
    pub rotation_time_s: f64,
    /// Turns of the planned path (post-processed, the turn rule of `antnav_postprocess`).
    pub turns_planned: Option<usize>,
    /// Turns of the executed trajectory, same rule.
    pub turns_executed: usize,
    /// Smallest distance between the robot's footprint and the true obstacle shapes over the
    /// run, sampled at the control rate, m.
    pub min_clearance_m: f64,
    /// Measured energy on the run's basis, J.
    pub energy_j: f64,
    /// The part of `energy_j` drawn while not turning in place, J.
    pub energy_translate_j: f64,
    /// The part of `energy_j` drawn while turning in place, J.
    pub energy_rotate_j: f64,
    /// Energy the servos drew above standby (what the path changes), J.
    pub energy_motion_j: f64,
    /// Energy of the servos' standby, J.
    pub energy_standby_j: f64,
    /// Energy of the robot's other electronics, J (0 when the robot model has none).
    pub energy_baseline_j: f64,
    /// Analytic energy of the planned path with the calibrated constants, J: Eq. 24–28 over
    /// the path's length, turns and heading changes (plus the rotations in place onto the path
    /// at the start and onto the goal heading), and one stop-and-go `μ2` for starting from rest
    /// and stopping at the goal, and the time the tracker's approach regulation adds near the
    /// goal at the power at rest (see `antnav_scenario::run::approach_extra_time_s`).
    pub e_analytic_j: Option<f64>,
    /// Objective R (Eq. 31) of the planned path with the analytic terms.
    pub r_analytic: Option<f64>,
    /// Objective R (Eq. 31) of the run with the measured terms.
    pub r_measured: Option<f64>,
    /// Wall time of planning, s.
    pub planning_time_s: f64,
    /// Wall time of tracking and simulation, s.
    pub sim_wall_time_s: f64,
}

impl RunResult {
    /// The result with its wall-clock fields set to 0: what must be identical between two
    /// runs of the same inputs and seed.
    pub fn without_timing(&self) -> Self {
        Self {
            planning_time_s: 0.0,
            sim_wall_time_s: 0.0,
            ..self.clone()
        }
    }
}

/// Wall time of each stage of a run, s.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct StageTimes {
    /// Loading nothing: rasterising and inflating the world.
    pub grid_s: f64,
    /// Calibrating the robot's energy constants and reach.
    pub calibration_s: f64,
    /// The planner.
    pub planning_s: f64,
    /// Post-processing the path.
    pub post_processing_s: f64,
    /// The tracker's control ticks.
    pub tracking_s: f64,
    /// The simulator's steps.
    pub simulation_s: f64,
    /// Clearance, cross-track and result bookkeeping during the drive.
    pub bookkeeping_s: f64,
}
