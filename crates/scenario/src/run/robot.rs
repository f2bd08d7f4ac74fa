//! The robot stage: what the robot reaches (the tracker's limits), the tracker's parameters,
//! and the constants of the paper's analytic energy at the speeds the tracker will command,
//! measured by driving the simulated robot ([`crate::calibrate()`]) once per robot and speeds
//! through the run's [`Calibrations`].

use antnav_robot::DiffDriveModel;
use antnav_sim::SimConfig;
use antnav_track::{RobotLimits, TrackerParams};

use crate::ScenarioError;
use crate::calibrate::{CalibrationScript, Calibrations, EnergyCalibration};

use super::{AccelLimits, RunSpec};

/// What the robot stage hands on.
#[derive(Debug, Clone, PartialEq)]
pub struct Calibrated {
    /// What the tracker is allowed: the speeds the motors reach, the accelerations asked for.
    pub limits: RobotLimits,
    /// The tracker's parameters.
    pub params: TrackerParams,
    /// The energy constants at the tracker's speeds.
    pub calibration: EnergyCalibration,
    /// The speed the tracker commands on straight path, m/s.
    pub cruise_mps: f64,
}

/// The tracker's limits from the robot model and what its motors reach: the top speed and spin
/// rate measured by driving the simulated robot at the wheel speed limit, the accelerations
/// from `accel`.
pub fn robot_limits(
    model: &DiffDriveModel,
    sim: &SimConfig,
    accel: &AccelLimits,
    calibrations: &Calibrations,
) -> Result<RobotLimits, ScenarioError> {
    let reach = calibrations.calibrate(
        model,
        sim,
        model.max_linear_speed_m_s(),
        model.max_angular_speed_rad_s(),
        CalibrationScript::default(),
    )?;
    Ok(RobotLimits {
        max_linear_vel_mps: reach.cruise_speed_mps,
        max_angular_vel_radps: reach.spin_rate_radps,
        max_linear_accel_mps2: accel.linear_mps2,
        max_linear_decel_mps2: accel.linear_decel_mps2,
        max_angular_accel_radps2: accel.angular_radps2,
    })
}

/// The tracker's parameters a run uses for `robot` unless told otherwise: Nav2's fitted to
/// `limits`, with the footprint's circumscribed radius, the grid's resolution as the collision
/// check's, velocity-scaled lookahead and goal tolerances of 0.05 m and 0.1 rad.
pub fn run_tracker_defaults(
    robot: &DiffDriveModel,
    limits: &RobotLimits,
    resolution_m: f64,
) -> TrackerParams {
    let mut p = TrackerParams::for_robot(limits);
    p.circumscribed_radius = robot.footprint.circumscribed_radius_m;
    p.collision_check_resolution = resolution_m;
    // Nav2's own velocity scaling (lookahead_time 1.5 s, 0.3..0.9 m): its fixed 0.6 m
    // lookahead suits robots near its 0.5 m/s default speed; at the Burger's 0.197 m/s it is
    // 3 s ahead and cuts corners by 6-13 cm (measured), into the clearance inflation keeps.
    p.use_velocity_scaled_lookahead_dist = true;
    // A run compares planned with executed paths, so it ends close to the goal: 0.05 m and
    // 0.1 rad instead of Nav2's 0.25 m and 0.25 rad (a quarter metre is a third of a door).
    p.xy_goal_tolerance = 0.05;
    p.yaw_goal_tolerance = 0.1;
    p
}

/// The tracker's parameters for `spec`: its own or [`run_tracker_defaults`], then the
/// overrides, validated.
pub fn tracker_params(
    spec: &RunSpec,
    limits: &RobotLimits,
    resolution_m: f64,
) -> Result<TrackerParams, ScenarioError> {
    let mut params = spec
        .tracker
        .clone()
        .unwrap_or_else(|| run_tracker_defaults(&spec.robot, limits, resolution_m));
    for (key, value) in &spec.tracker_overrides {
        params.set(key, value)?;
    }
    params.validate()?;
    Ok(params)
}

/// The robot's limits, the tracker's parameters and the energy calibration at the speeds the
/// tracker commands with `spec`'s settings: the robot stage of [`super::run()`], and what
/// callers that score paths without driving them use.
pub fn calibrate_for_run(spec: &RunSpec) -> Result<Calibrated, ScenarioError> {
    let limits = robot_limits(&spec.robot, &spec.sim, &spec.accel, &spec.calibrations)?;
    let params = tracker_params(spec, &limits, spec.world.resolution_m)?;
    calibrated(&spec.robot, &spec.sim, limits, params, &spec.calibrations)
}

/// The robot stage for `robot` with a run's default tracker, simulator settings `sim` and
/// accelerations `accel`: what `antnav plan` and the suite score analytic energy and R with.
pub fn calibrate_robot(
    robot: &DiffDriveModel,
    sim: &SimConfig,
    accel: &AccelLimits,
    calibrations: &Calibrations,
) -> Result<Calibrated, ScenarioError> {
    let limits = robot_limits(robot, sim, accel, calibrations)?;
    let params = run_tracker_defaults(robot, &limits, antnav_world::DEFAULT_RESOLUTION_M);
    params.validate()?;
    calibrated(robot, sim, limits, params, calibrations)
}

fn calibrated(
    robot: &DiffDriveModel,
    sim: &SimConfig,
    limits: RobotLimits,
    params: TrackerParams,
    calibrations: &Calibrations,
) -> Result<Calibrated, ScenarioError> {
    let (cruise_mps, spin_radps) = tracker_speeds(&params, &limits);
    let calibration = calibrations.calibrate(
        robot,
        sim,
        cruise_mps,
        spin_radps,
        CalibrationScript::default(),
    )?;
    Ok(Calibrated {
        limits,
        params,
        calibration,
        cruise_mps,
    })
}

/// The speeds the tracker will command on straight path and turning in place: its desired
/// speeds within the robot's limits.
fn tracker_speeds(params: &TrackerParams, limits: &RobotLimits) -> (f64, f64) {
    (
        params.desired_linear_vel.min(limits.max_linear_vel_mps),
        params
            .rotate_to_heading_angular_vel
            .min(limits.max_angular_vel_radps),
    )
}
