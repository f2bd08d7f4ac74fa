//! The score stage: the analytic prediction of the planned path (Eq. 24-28 with calibrated
//! constants, and the time the tracker's approach adds), the safety index (Eq. 20-23) of
//! planned and executed paths scored the same way, the objective R (Eq. 31) both ways, and the
//! [`RunResult`] of planned versus executed.

use antnav_grid::{DistanceField, OccupancyGrid};
use antnav_math::wrap_angle_rad;
use antnav_metrics::{self as metrics, SafetyParams};
use antnav_postprocess as postprocess;
use antnav_sim::EnergyScope;
use antnav_track::TrackerParams;
use nalgebra::Point2;

use crate::ScenarioError;
use crate::calibrate::EnergyCalibration;
use crate::result::{Outcome, RunResult};

use super::RunSpec;
use super::drive::Driven;
use super::grids::Grids;
use super::path::TrackedPath;
use super::robot::Calibrated;

/// The analytic prediction of the planned path, before the drive.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Planned {
    /// Length of the polyline the tracker follows, m.
    pub length_m: f64,
    /// Rotation in place the analytic model adds to the path's heading changes: from the start
    /// heading onto the path and from the path onto the goal heading, rad.
    pub alignment_rad: f64,
    /// Time the analytic model adds for the tracker's approach regulation, s.
    pub approach_extra_s: f64,
    /// Energy and time of Eq. 24-28.
    pub prediction: Prediction,
    /// Safety index S of the planned polyline (Eq. 22).
    pub safety: f64,
    /// R of Eq. 31 with the analytic energy and time.
    pub r: f64,
}

impl Planned {
    /// The time limit of the drive: the spec's, or 60 s plus three times the calibrated time of
    /// the planned path (`t_L + t_θ`).
    pub fn timeout_s(&self, spec: &RunSpec) -> f64 {
        spec.timeout_s
            .unwrap_or(60.0 + 3.0 * (self.prediction.time_s - self.approach_extra_s))
    }
}

/// Predicts the planned path (see [`Planned`]): Eq. 24-28 with its heading changes plus the
/// rotations in place from the start heading onto the path and from the path onto the goal
/// heading; one stop-and-go (μ2) for the start from rest and the stop at the goal; and the time
/// the approach regulation adds at the end, charged at the power at rest.
pub fn predict(
    spec: &RunSpec,
    grids: &Grids,
    tracked: &TrackedPath,
    calibrated: &Calibrated,
    safety: &SafetyParams,
) -> Result<Planned, ScenarioError> {
    let planned_quality = &tracked.processed.after;
    let start_yaw = spec.start_yaw_rad.unwrap_or(tracked.first_heading_rad);
    let alignment_rad = wrap_angle_rad(tracked.first_heading_rad - start_yaw).abs()
        + spec
            .goal_yaw_rad
            .map_or(0.0, |g| wrap_angle_rad(g - tracked.last_heading_rad).abs());
    let length_m = polyline_length(&tracked.path_m);
    let approach_extra_s =
        approach_extra_time_s(length_m, &calibrated.params, calibrated.cruise_mps);
    let prediction = predicted_energy(
        &calibrated.calibration,
        spec.energy_basis,
        length_m,
        planned_quality.total_heading_change_rad + alignment_rad,
        planned_quality.turns,
        approach_extra_s,
    )?;
    let planned_safety = polyline_safety(&tracked.path_m, &grids.raw, &grids.field, safety)?;
    let r = metrics::objective(
        &spec.weights,
        length_m,
        planned_safety,
        prediction.energy_j,
        prediction.time_s,
    )?;
    Ok(Planned {
        length_m,
        alignment_rad,
        approach_extra_s,
        prediction,
        safety: planned_safety,
        r,
    })
}

/// Planned versus executed: the [`RunResult`] of a drive.
pub fn result(
    spec: &RunSpec,
    grids: &Grids,
    tracked: &TrackedPath,
    planned: &Planned,
    driven: &Driven,
    safety: &SafetyParams,
    planning_time_s: f64,
) -> Result<RunResult, ScenarioError> {
    let executed_world: Vec<[f64; 2]> = driven.executed_points.iter().map(|p| [p.x, p.y]).collect();
    let executed_quality = postprocess::polyline_quality(
        &executed_world,
        &grids.field,
        &grids.raw,
        postprocess::DEFAULT_TURN_THRESHOLD_RAD,
    );
    let s = &driven.summary;
    let travel_time_s = s.duration_s;
    let executed_m = s.distance_m;
    let cross = &driven.cross_track_m;
    let n = cross.len().max(1) as f64;
    let executed_safety =
        polyline_safety(&driven.executed_points, &grids.raw, &grids.field, safety)?;
    let r_measured = metrics::objective(
        &spec.weights,
        executed_m,
        executed_safety,
        driven.energy_j,
        travel_time_s,
    )?;
    Ok(RunResult {
        outcome: driven.outcome,
        reached_goal: driven.outcome == Outcome::Reached,
        contacts: s.contact_steps,
        planned_length_m: Some(planned.length_m),
        executed_length_m: executed_m,
        cross_track_mean_m: Some(cross.iter().sum::<f64>() / n),
        cross_track_rms_m: Some((cross.iter().map(|d| d * d).sum::<f64>() / n).sqrt()),
        cross_track_max_m: Some(cross.iter().copied().fold(0.0, f64::max)),
        travel_time_s,
        rotation_time_s: driven.rotation_time_s,
        turns_planned: Some(tracked.processed.after.turns),
        turns_executed: executed_quality.turns,
        min_clearance_m: driven.min_clearance_m,
        energy_j: driven.energy_j,
        energy_translate_j: driven.energy_j - driven.energy_rotate_j,
        energy_rotate_j: driven.energy_rotate_j,
        energy_motion_j: s.energy_motion_j,
        energy_standby_j: s.energy_standby_j,
        energy_baseline_j: s.energy_baseline_j,
        e_analytic_j: Some(planned.prediction.energy_j),
        r_analytic: Some(planned.r),
        r_measured: Some(r_measured),
        planning_time_s,
        sim_wall_time_s: driven.sim_wall_time_s,
    })
}

/// The result of a run that found no path (or was cancelled while planning): nothing driven,
/// the clearance of the footprint where it stands.
pub fn no_path_result(outcome: Outcome, min_clearance_m: f64, planning_time_s: f64) -> RunResult {
    RunResult {
        outcome,
        reached_goal: false,
        contacts: 0,
        planned_length_m: None,
        executed_length_m: 0.0,
        cross_track_mean_m: None,
        cross_track_rms_m: None,
        cross_track_max_m: None,
        travel_time_s: 0.0,
        rotation_time_s: 0.0,
        turns_planned: None,
        turns_executed: 0,
        min_clearance_m,
        energy_j: 0.0,
        energy_translate_j: 0.0,
        energy_rotate_j: 0.0,
        energy_motion_j: 0.0,
        energy_standby_j: 0.0,
        energy_baseline_j: 0.0,
        e_analytic_j: None,
        r_analytic: None,
        r_measured: None,
        planning_time_s,
        sim_wall_time_s: 0.0,
    }
}

/// The safety index S (Eq. 20–23) of a world polyline: the polyline resampled every grid cell
/// of arc length (ends included), each sample's clearance `D_min` read from the raw grid's
/// distance field at its cell. Planned and executed paths are scored the same way, so their S
/// compare.
fn polyline_safety(
    points: &[Point2<f64>],
    raw: &OccupancyGrid,
    field: &DistanceField,
    params: &SafetyParams,
) -> Result<f64, ScenarioError> {
    let step_m = raw.resolution_m();
    let mut samples = Vec::new();
    if let Some(first) = points.first() {
        samples.push(*first);
    }
    let mut carried_m = 0.0;
    for s in points.windows(2) {
        let d = s[1] - s[0];
        let len = d.norm();
        let mut at = step_m - carried_m;
        while at <= len {
            samples.push(s[0] + d * (at / len));
            at += step_m;
        }
        carried_m = len - (at - step_m);
    }
    if let (Some(last), Some(end)) = (samples.last(), points.last())
        && last != end
    {
        samples.push(*end);
    }
    let clamp_m = (raw.width() as f64).hypot(raw.height() as f64) * step_m;
    let clearances = samples.iter().map(|p| {
        raw.cell_from_world(p.x, p.y)
            .map_or(0.0, |c| field.distance_m(c))
    });
    Ok(metrics::safety_index(clearances, params, clamp_m)?.safety)
}

/// The time the tracker's approach regulation adds over the last `approach_dist_m` of a path
/// of `length_m`, beyond driving it at `cruise_mps`, s. Over the last `d` metres Nav2's rule
/// commands `v(s) = max(cruise · s / d, v_min)` at distance `s` from the end, and the goal
/// checker stops the robot at `s = xy_tolerance`; the integral of `1/v − 1/cruise` over that
/// stretch is closed-form (a logarithm where the scaling acts, a constant speed below the
/// floor).
pub fn approach_extra_time_s(length_m: f64, params: &TrackerParams, cruise_mps: f64) -> f64 {
    let d = params.approach_velocity_scaling_dist;
    let v_min = params.min_approach_linear_velocity.min(cruise_mps);
    if !(d > 0.0 && cruise_mps > 0.0 && v_min > 0.0) {
        return 0.0;
    }
    let tol = params.xy_goal_tolerance.max(0.0);
    let top = d.min(length_m);
    if top <= tol {
        return 0.0;
    }
    // Below s_floor the floor speed holds.
    let s_floor = (v_min / cruise_mps * d).clamp(tol, top);
    let scaled_s = d / cruise_mps * (top / s_floor).ln();
    let floor_s = (s_floor - tol) / v_min;
    (scaled_s + floor_s - (top - tol) / cruise_mps).max(0.0)
}

/// Length of a polyline, m.
pub fn polyline_length(points: &[Point2<f64>]) -> f64 {
    points.windows(2).map(|s| (s[1] - s[0]).norm()).sum()
}

/// The analytic energy (Eq. 24–28) of a run's planned path on another basis, J: for comparing
/// the motion part alone with `energy_motion_j`.
pub fn analytic_energy_on(output: &super::RunOutput, basis: EnergyScope) -> Option<f64> {
    let processed = output.processed.as_ref()?;
    predicted_energy(
        &output.calibration,
        basis,
        output.result.planned_length_m?,
        processed.after.total_heading_change_rad + output.alignment_rad,
        processed.after.turns,
        output.approach_extra_s,
    )
    .ok()
    .map(|p| p.energy_j)
}

/// The analytic prediction of a run on `basis`: energy and time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Prediction {
    /// J.
    pub energy_j: f64,
    /// `t_L + t_θ` plus the approach's extra time, s.
    pub time_s: f64,
}

/// Eq. 24-28 with the calibrated constants over a path of `length_m` with `heading_change_rad`
/// turned in `turns` turns, plus one stop-and-go `μ2` for starting from rest and stopping, plus
/// `approach_s` of the tracker's approach regulation charged at the power at rest.
fn predicted_energy(
    calibration: &EnergyCalibration,
    basis: EnergyScope,
    length_m: f64,
    heading_change_rad: f64,
    turns: usize,
    approach_s: f64,
) -> Result<Prediction, ScenarioError> {
    let constants = calibration.constants(basis);
    let e = metrics::energy(length_m, heading_change_rad, turns, &constants)?;
    Ok(Prediction {
        energy_j: e.total
            + constants.mu2_j_per_turn
            + approach_s * calibration.rest_power.on(basis),
        time_s: e.t_translate_s + e.t_rotate_s + approach_s,
    })
}
