//! The end-to-end run: world → rasterise → inflate by the robot's radius → plan → post-process
//! → drive with regulated pure pursuit in the physics simulation → planned versus executed.
//!
//! The tracker runs at its `controller_frequency` (20 Hz by default) over the simulator's fixed
//! step (200 Hz by default): each control tick reads the simulated pose and twist, computes one
//! command and holds it for `round(physics_hz / controller_frequency)` physics steps. The run
//! ends when the goal checker passes, at the first contact, when the robot has not moved for
//! [`RunSpec::stall_time_s`], or at the time limit.

use std::time::Instant;

use antnav_grid::distance::distance_transform;
use antnav_grid::{CellState, DiagonalRule, DistanceField, GridCoord, OccupancyGrid, inflate};
use antnav_metrics::{self as metrics, MetricsConfig, ObjectiveWeights, SafetyParams};
use antnav_planners as registry;
use antnav_planners::{IterationSnapshot, PlanObserver, PlanRequest};
use antnav_postprocess::{self as postprocess, PostProcess, Processed, SmoothParams};
use antnav_robot::DiffDriveModel;
use antnav_sim::{DriveCommand, Sim, SimConfig, SimStep};
use antnav_track::{
    CollisionChecker, Goal, RobotLimits, TrackOutput, TrackPath, TrackStatus, Tracker,
    TrackerParams, VelocityCommand,
};
use antnav_world::{ClearanceQuery, World};
use nalgebra::{Isometry2, Point2, Vector2};
use serde::Serialize;

use crate::ScenarioError;
use crate::calibrate::{CalibrationScript, EnergyCalibration, calibrate};
use crate::energy::{EnergyBasis, PowerParts, RotationThresholds};
use crate::result::{Outcome, RunResult, StageTimes};

/// Acceleration limits of the drive the tracker respects.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct AccelLimits {
    /// Linear acceleration, m/s². Default 2.5 (Nav2's TurtleBot3 profile).
    pub linear_mps2: f64,
    /// Linear deceleration, m/s². Default 2.5 (the same profile).
    pub linear_decel_mps2: f64,
    /// Angular acceleration, rad/s². Default 3.2 (Nav2 RPP's `max_angular_accel`).
    pub angular_radps2: f64,
}

impl Default for AccelLimits {
    fn default() -> Self {
        Self {
            linear_mps2: 2.5,
            linear_decel_mps2: 2.5,
            angular_radps2: 3.2,
        }
    }
}

/// Everything a run needs.
#[derive(Debug, Clone)]
pub struct RunSpec {
    /// The world (true shapes; rasterised at its own resolution).
    pub world: World,
    /// The robot.
    pub robot: DiffDriveModel,
    /// Start position, world frame, m.
    pub start_m: [f64; 2],
    /// Start heading, rad; `None`: facing the first segment of the path.
    pub start_yaw_rad: Option<f64>,
    /// Goal position, world frame, m.
    pub goal_m: [f64; 2],
    /// Goal heading, rad; `None`: no final heading is required.
    pub goal_yaw_rad: Option<f64>,
    /// Planner name (see `antnav_planners::registry`).
    pub planner: String,
    /// Planner parameter overrides, `(key, value)`.
    pub overrides: Vec<(String, String)>,
    /// Seed of the planner.
    pub seed: u64,
    /// Diagonal rule of the grid search.
    pub diagonal: DiagonalRule,
    /// Post-processing of the planned path.
    pub post: PostProcess,
    /// Smoother parameters.
    pub smooth: SmoothParams,
    /// Tracker parameters (Nav2's names); `None`: Nav2's defaults fitted to the robot
    /// ([`TrackerParams::for_robot`] with the limits the motors reach), with
    /// `circumscribed_radius` the footprint's, `collision_check_resolution` the grid's and
    /// `use_velocity_scaled_lookahead_dist` on and goal tolerances 0.05 m and 0.1 rad (see
    /// [`tracker_params`]).
    pub tracker: Option<TrackerParams>,
    /// Tracker parameter overrides by Nav2 name, applied after the above.
    pub tracker_overrides: Vec<(String, String)>,
    /// Simulation settings.
    pub sim: SimConfig,
    /// Inflation radius, m; `None`: [`default_inflation_m`], the footprint's circumscribed
    /// radius plus half a cell diagonal.
    pub inflation_radius_m: Option<f64>,
    /// Acceleration limits the tracker respects.
    pub accel: AccelLimits,
    /// The run stalls when the robot moves less than 0.02 m and turns less than 0.05 rad in
    /// this long, s. Default 10.
    pub stall_time_s: f64,
    /// Time limit, simulated s; `None`: 60 s plus three times the calibrated time of the
    /// planned path (`t_L + t_θ`).
    pub timeout_s: Option<f64>,
    /// Which power E counts.
    pub energy_basis: EnergyBasis,
    /// Weights of R (Eq. 31).
    pub weights: ObjectiveWeights,
    /// Safety index parameters; `None`: `R_s` = inflation radius + one cell.
    pub safety: Option<SafetyParams>,
    /// What counts as turning in place.
    pub rotation: RotationThresholds,
    /// Set by the caller to stop the run (planning stops between iterations, driving at the
    /// next control tick); the result's outcome is then `cancelled`. `None`: never stopped.
    pub cancel: Option<std::sync::Arc<std::sync::atomic::AtomicBool>>,
}

impl RunSpec {
    /// A run of `planner` from `start_m` to `goal_m` with every other setting at its default.
    pub fn new(
        world: World,
        robot: DiffDriveModel,
        start_m: [f64; 2],
        goal_m: [f64; 2],
        planner: &str,
    ) -> Self {
        Self {
            world,
            robot,
            start_m,
            start_yaw_rad: None,
            goal_m,
            goal_yaw_rad: None,
            planner: planner.to_string(),
            overrides: Vec::new(),
            seed: 1,
            diagonal: DiagonalRule::NoCornerCutting,
            post: PostProcess::Smooth,
            smooth: SmoothParams::default(),
            tracker: None,
            tracker_overrides: Vec::new(),
            sim: SimConfig::default(),
            inflation_radius_m: None,
            accel: AccelLimits::default(),
            stall_time_s: 10.0,
            timeout_s: None,
            energy_basis: EnergyBasis::default(),
            weights: ObjectiveWeights::default(),
            safety: None,
            rotation: RotationThresholds::default(),
            cancel: None,
        }
    }

    /// The inflation radius in use, m.
    pub fn inflation_m(&self) -> f64 {
        self.inflation_radius_m
            .unwrap_or_else(|| default_inflation_m(&self.robot, self.world.resolution_m))
    }
}

/// The default inflation radius for `robot` on a grid of `resolution_m`: the footprint's
/// circumscribed radius `R_c` plus half a cell diagonal `h/√2`.
///
/// Why: the raw raster marks every cell an obstacle touches, and the tracker's collision check
/// ([`FootprintChecker`]) asks whether any footprint point lies in such a cell. Any point of an
/// occupied cell is within `h/√2` of its centre, and every footprint point is within `R_c` of
/// the robot's origin; so a robot centred on a free cell of a grid inflated by `R_c + h/√2`
/// (distances measured between cell centres) has its whole footprint over free cells, at every
/// heading. With `R_c` alone the check can fire on the planned path itself (measured: 15 of 20
/// office and warehouse runs stopped with "collision ahead" while 5-9 cm from every obstacle).
pub fn default_inflation_m(robot: &DiffDriveModel, resolution_m: f64) -> f64 {
    robot.footprint.circumscribed_radius_m + resolution_m * std::f64::consts::FRAC_1_SQRT_2
}

/// Receives a run's progress (a recorder, a plot, a test). Every method has a no-op default.
pub trait RunObserver {
    /// The raw and inflated grids, before planning.
    fn on_grids(&mut self, raw: &OccupancyGrid, inflated: &OccupancyGrid) {
        let _ = (raw, inflated);
    }
    /// One colony iteration (iterative planners only).
    fn on_plan_iteration(&mut self, snapshot: &IterationSnapshot<'_>, grid: &OccupancyGrid) {
        let _ = (snapshot, grid);
    }
    /// Whether colony snapshots should carry the pheromone field.
    fn wants_pheromone(&self) -> bool {
        false
    }
    /// The planned path (cell centres) and the post-processed path the tracker follows, world
    /// frame, m; and the start and goal poses.
    fn on_paths(
        &mut self,
        planned_world_m: &[Point2<f64>],
        processed_world_m: &[Point2<f64>],
        start: &Isometry2<f64>,
        goal: &Isometry2<f64>,
    ) {
        let _ = (planned_world_m, processed_world_m, start, goal);
    }
    /// One control tick: the time and the tracker's output.
    fn on_control(&mut self, time_s: f64, output: &TrackOutput) {
        let _ = (time_s, output);
    }
    /// One physics step.
    fn on_step(&mut self, step: &SimStep, power: &PowerParts) {
        let _ = (step, power);
    }
    /// The result, at the end.
    fn on_result(&mut self, result: &RunResult) {
        let _ = result;
    }
}

/// A run observer that ignores everything.
#[derive(Debug, Default, Clone, Copy)]
pub struct NoopRunObserver;

impl RunObserver for NoopRunObserver {}

/// Forwards a planner's iterations to a run observer.
struct PlanForward<'a> {
    observer: &'a mut dyn RunObserver,
    grid: &'a OccupancyGrid,
}

impl PlanObserver for PlanForward<'_> {
    fn on_iteration(&mut self, snapshot: &IterationSnapshot<'_>) {
        self.observer.on_plan_iteration(snapshot, self.grid);
    }
    fn wants_pheromone(&self) -> bool {
        self.observer.wants_pheromone()
    }
}

/// One executed sample (every physics step).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TrajectorySample {
    /// Simulated time, s.
    pub time_s: f64,
    /// Base origin, world frame, m.
    pub x_m: f64,
    /// Base origin, world frame, m.
    pub y_m: f64,
    /// Heading, rad.
    pub yaw_rad: f64,
    /// Forward speed, m/s.
    pub linear_mps: f64,
    /// Yaw rate, rad/s.
    pub angular_radps: f64,
    /// Power on the run's energy basis, W.
    pub power_w: f64,
}

/// Everything a run produced: the result and what it was computed from.
#[derive(Debug, Clone)]
pub struct RunOutput {
    /// The result (the JSON interface).
    pub result: RunResult,
    /// Why the run ended, in words.
    pub detail: String,
    /// Start pose used (yaw resolved).
    pub start: Isometry2<f64>,
    /// Planned path, cell centres, world frame, m (empty for `no_path`).
    pub planned_world_m: Vec<[f64; 2]>,
    /// Post-processing result (absent for `no_path`).
    pub processed: Option<Processed>,
    /// Every physics step.
    pub trajectory: Vec<TrajectorySample>,
    /// The calibration the analytic terms used.
    pub calibration: EnergyCalibration,
    /// What the tracker was allowed.
    pub limits: RobotLimits,
    /// Inflation radius used, m.
    pub inflation_radius_m: f64,
    /// Rotation in place the analytic model adds to the path's heading changes: from the start
    /// heading onto the path and from the path onto the goal heading, rad.
    pub alignment_rad: f64,
    /// Time the analytic model adds for the tracker's approach regulation, s
    /// ([`approach_extra_time_s`]).
    pub approach_extra_s: f64,
    /// Wall time per stage.
    pub stages: StageTimes,
}

/// The tracker's collision check: the robot's footprint (its boundary, sampled at half a cell)
/// against the occupied cells of the raw grid, as Nav2 checks the footprint against lethal
/// cost. The raw raster marks every cell an obstacle touches, so a footprint over free cells is
/// free of the true shapes. Positions off the grid count as collisions.
pub struct FootprintChecker<'a> {
    grid: &'a OccupancyGrid,
    samples_robot_m: Vec<Vector2<f64>>,
}

impl<'a> FootprintChecker<'a> {
    /// A checker of `footprint_robot_m` (polygon, robot frame) against `grid`.
    pub fn new(grid: &'a OccupancyGrid, footprint_robot_m: &[Point2<f64>]) -> Self {
        let step_m = grid.resolution_m() / 2.0;
        let mut samples_robot_m = Vec::new();
        let n = footprint_robot_m.len();
        for i in 0..n {
            let a = footprint_robot_m[i].coords;
            let b = footprint_robot_m[(i + 1) % n].coords;
            let k = ((b - a).norm() / step_m).ceil().max(1.0) as usize;
            for j in 0..k {
                samples_robot_m.push(a + (b - a) * (j as f64 / k as f64));
            }
        }
        Self {
            grid,
            samples_robot_m,
        }
    }
}

impl CollisionChecker for FootprintChecker<'_> {
    fn in_collision(&self, world_from_robot: &Isometry2<f64>) -> bool {
        self.samples_robot_m.iter().any(|p| {
            let w = world_from_robot * Point2::from(*p);
            self.grid
                .cell_from_world(w.x, w.y)
                .is_none_or(|c| self.grid.get(c) != CellState::Free)
        })
    }
}

/// The tracker's limits from the robot model and what its motors reach: the top speed and spin
/// rate measured by driving the simulated robot at the wheel speed limit, the accelerations
/// from `accel`.
pub fn robot_limits(
    model: &DiffDriveModel,
    sim: &SimConfig,
    accel: &AccelLimits,
) -> Result<RobotLimits, ScenarioError> {
    let reach = calibrate(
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

/// The tracker's parameters for `spec`: its own or Nav2's fitted to `limits`, then the
/// overrides, validated.
pub fn tracker_params(
    spec: &RunSpec,
    limits: &RobotLimits,
    resolution_m: f64,
) -> Result<TrackerParams, ScenarioError> {
    let mut params = spec.tracker.clone().unwrap_or_else(|| {
        let mut p = TrackerParams::for_robot(limits);
        p.circumscribed_radius = spec.robot.footprint.circumscribed_radius_m;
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
    });
    for (key, value) in &spec.tracker_overrides {
        params.set(key, value)?;
    }
    params.validate()?;
    Ok(params)
}

/// The robot's limits and its energy calibration at the speeds a run's tracker commands with
/// `spec`'s tracker settings: what [`run()`] uses, for callers that score paths without driving
/// them (`antnav plan`).
pub fn calibrate_for_run(
    spec: &RunSpec,
) -> Result<(RobotLimits, TrackerParams, EnergyCalibration), ScenarioError> {
    let limits = robot_limits(&spec.robot, &spec.sim, &spec.accel)?;
    let params = tracker_params(spec, &limits, spec.world.resolution_m)?;
    let (cruise_mps, spin_radps) = tracker_speeds(&params, &limits);
    let calibration = calibrate(
        &spec.robot,
        &spec.sim,
        cruise_mps,
        spin_radps,
        CalibrationScript::default(),
    )?;
    Ok((limits, params, calibration))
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

fn point_text(p: [f64; 2]) -> String {
    format!("({:.3}, {:.3}) m", p[0], p[1])
}

/// Checks that a position is inside the world's bounds and not inside an obstacle.
fn check_position(
    input: &str,
    p: [f64; 2],
    world: &World,
    raw: &OccupancyGrid,
) -> Result<GridCoord, ScenarioError> {
    if !(p[0].is_finite() && p[1].is_finite()) {
        return Err(ScenarioError::bad_input(
            input,
            "coordinates must be finite",
        ));
    }
    let b = &world.bounds;
    let cell = raw
        .cell_from_world(p[0], p[1])
        .filter(|_| b.contains(Point2::new(p[0], p[1])))
        .ok_or_else(|| {
            ScenarioError::bad_input(
                input,
                format!(
                    "{} is outside the world `{}` (x {}..{} m, y {}..{} m)",
                    point_text(p),
                    world.name,
                    b.min_m.x,
                    b.max_m.x,
                    b.min_m.y,
                    b.max_m.y
                ),
            )
        })?;
    if raw.get(cell) != CellState::Free {
        return Err(ScenarioError::bad_input(
            input,
            format!(
                "{} is inside an obstacle of `{}`",
                point_text(p),
                world.name
            ),
        ));
    }
    Ok(cell)
}

/// Distance from `p` to the polyline `path`, m.
fn distance_to_polyline(p: Point2<f64>, path: &[Point2<f64>]) -> f64 {
    if path.len() == 1 {
        return (p - path[0]).norm();
    }
    path.windows(2)
        .map(|s| {
            let d = s[1] - s[0];
            let len2 = d.norm_squared();
            let t = if len2 > 0.0 {
                ((p - s[0]).dot(&d) / len2).clamp(0.0, 1.0)
            } else {
                0.0
            };
            (p - (s[0] + d * t)).norm()
        })
        .fold(f64::INFINITY, f64::min)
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

/// Runs `spec` once. Bad input is an error; a run that does not reach the goal is a result.
pub fn run(spec: &RunSpec, observer: &mut dyn RunObserver) -> Result<RunOutput, ScenarioError> {
    let mut stages = StageTimes::default();
    for (name, v) in [("stall_time_s", spec.stall_time_s)] {
        if !(v.is_finite() && v > 0.0) {
            return Err(ScenarioError::bad_input(
                name,
                format!("{v} must be a finite positive time"),
            ));
        }
    }
    if let Some(t) = spec.timeout_s
        && !(t.is_finite() && t > 0.0)
    {
        return Err(ScenarioError::bad_input(
            "timeout_s",
            format!("{t} must be a finite positive time"),
        ));
    }
    let inflation_m = spec.inflation_m();
    if !(inflation_m.is_finite() && inflation_m >= 0.0) {
        return Err(ScenarioError::bad_input(
            "inflation_radius_m",
            format!("{inflation_m} must be a finite non-negative radius"),
        ));
    }
    for (name, v) in [
        ("accel.linear_mps2", spec.accel.linear_mps2),
        ("accel.linear_decel_mps2", spec.accel.linear_decel_mps2),
        ("accel.angular_radps2", spec.accel.angular_radps2),
    ] {
        if !(v.is_finite() && v > 0.0) {
            return Err(ScenarioError::bad_input(
                name,
                format!("{v} must be a finite positive acceleration"),
            ));
        }
    }
    spec.sim.validate()?;
    spec.smooth.validate()?;
    spec.weights.validate()?;
    if let Some(yaw) = spec
        .start_yaw_rad
        .into_iter()
        .chain(spec.goal_yaw_rad)
        .find(|y| !y.is_finite())
    {
        return Err(ScenarioError::bad_input(
            "yaw",
            format!("{yaw} is not finite"),
        ));
    }

    // Grids.
    let t0 = Instant::now();
    let raw = spec.world.rasterise()?;
    let start_cell = check_position("start", spec.start_m, &spec.world, &raw)?;
    let goal_cell = check_position("goal", spec.goal_m, &spec.world, &raw)?;
    let inflated = inflate::inflate(&raw, inflation_m)?;
    let field = distance_transform(&raw);
    for (input, p, c) in [
        ("start", spec.start_m, start_cell),
        ("goal", spec.goal_m, goal_cell),
    ] {
        if !inflated.is_free(c) {
            return Err(ScenarioError::bad_input(
                input,
                format!(
                    "{} is within the inflation radius {inflation_m:.3} m of an obstacle: the planning grid marks its cell occupied",
                    point_text(p)
                ),
            ));
        }
    }
    observer.on_grids(&raw, &inflated);
    stages.grid_s = t0.elapsed().as_secs_f64();

    // Calibration: what the robot reaches, then the energy constants at the tracker's speeds.
    let t0 = Instant::now();
    let (limits, tracker_params, calibration) = calibrate_for_run(spec)?;
    let (cruise_mps, _) = tracker_speeds(&tracker_params, &limits);
    let constants = calibration.constants(spec.energy_basis);
    let safety = spec
        .safety
        .unwrap_or_else(|| SafetyParams::for_robot(inflation_m, raw.resolution_m()));
    safety.validate()?;
    stages.calibration_s = t0.elapsed().as_secs_f64();

    // Plan.
    let objective = MetricsConfig {
        safety,
        energy: Some(constants),
        weights: spec.weights,
        time_term_s: 0.0,
    };
    let planner = registry::make_planner_for(&spec.planner, &spec.overrides, &objective)?;
    let mut request =
        PlanRequest::new(&inflated, start_cell, goal_cell).with_diagonal(spec.diagonal);
    request.budget.cancel = spec.cancel.as_deref();
    let cancelled = || {
        spec.cancel
            .as_ref()
            .is_some_and(|c| c.load(std::sync::atomic::Ordering::Relaxed))
    };
    let t0 = Instant::now();
    let planned = {
        let mut forward = PlanForward {
            observer: &mut *observer,
            grid: &inflated,
        };
        planner.plan(&request, spec.seed, &mut forward)
    };
    stages.planning_s = t0.elapsed().as_secs_f64();
    let start_guess = Isometry2::new(
        Vector2::new(spec.start_m[0], spec.start_m[1]),
        spec.start_yaw_rad.unwrap_or(0.0),
    );
    let outcome = match planned {
        Ok(o) => o,
        // No path, or a planner that stopped without one, is a result; bad input an error.
        Err(e) if !e.is_bad_input() => {
            let result = RunResult {
                outcome: if e.is_cancelled() {
                    Outcome::Cancelled
                } else {
                    Outcome::NoPath
                },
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
                min_clearance_m: ClearanceQuery::new(&spec.world)?
                    .footprint_clearance_m(&start_guess, &spec.robot.footprint.vertices_base_m)
                    .unwrap_or(0.0),
                energy_j: 0.0,
                energy_translate_j: 0.0,
                energy_rotate_j: 0.0,
                energy_motion_j: 0.0,
                energy_standby_j: 0.0,
                energy_baseline_j: 0.0,
                e_analytic_j: None,
                r_analytic: None,
                r_measured: None,
                planning_time_s: stages.planning_s,
                sim_wall_time_s: 0.0,
            };
            observer.on_result(&result);
            return Ok(RunOutput {
                result,
                detail: if e.is_cancelled() {
                    "interrupted while planning".to_string()
                } else {
                    format!("no path: {e}")
                },
                start: start_guess,
                planned_world_m: Vec::new(),
                processed: None,
                trajectory: Vec::new(),
                calibration,
                limits,
                inflation_radius_m: inflation_m,
                alignment_rad: 0.0,
                approach_extra_s: 0.0,
                stages,
            });
        }
        Err(e) => return Err(e.into()),
    };

    // Post-process.
    let t0 = Instant::now();
    let processed = postprocess::post_process(
        &outcome.path,
        &inflated,
        &field,
        spec.diagonal,
        spec.post,
        &spec.smooth,
    )?;
    stages.post_processing_s = t0.elapsed().as_secs_f64();
    let planned_world_m: Vec<[f64; 2]> = outcome
        .path
        .iter()
        .map(|&c| inflated.world_from_cell(c))
        .collect();
    // The tracker drives from the exact start to the exact goal: the post-processed path's end
    // points are cell centres, so the requested positions replace them.
    let mut path_m: Vec<Point2<f64>> = processed
        .points_world_m
        .iter()
        .map(|p| Point2::new(p[0], p[1]))
        .collect();
    if let Some(first) = path_m.first_mut() {
        *first = Point2::new(spec.start_m[0], spec.start_m[1]);
    }
    if let Some(last) = path_m.last_mut() {
        *last = Point2::new(spec.goal_m[0], spec.goal_m[1]);
    }
    path_m.dedup_by(|a, b| (*a - *b).norm() < 1e-9);
    if path_m.len() == 1 {
        path_m.push(path_m[0]);
    }
    let first_heading = path_m
        .windows(2)
        .find(|s| (s[1] - s[0]).norm() > 1e-9)
        .map_or(0.0, |s| (s[1].y - s[0].y).atan2(s[1].x - s[0].x));
    let last_heading = path_m
        .windows(2)
        .rev()
        .find(|s| (s[1] - s[0]).norm() > 1e-9)
        .map_or(first_heading, |s| (s[1].y - s[0].y).atan2(s[1].x - s[0].x));
    let start_yaw = spec.start_yaw_rad.unwrap_or(first_heading);
    let start = Isometry2::new(Vector2::new(spec.start_m[0], spec.start_m[1]), start_yaw);
    let goal_pose = Isometry2::new(
        Vector2::new(spec.goal_m[0], spec.goal_m[1]),
        spec.goal_yaw_rad.unwrap_or(last_heading),
    );
    let clearance = ClearanceQuery::new(&spec.world)?;
    let footprint = &spec.robot.footprint.vertices_base_m;
    let start_clearance = clearance
        .footprint_clearance_m(&start, footprint)
        .unwrap_or(0.0);
    if start_clearance <= 0.0 {
        return Err(ScenarioError::bad_input(
            "start",
            format!(
                "the robot's footprint at {} heading {:.1}° overlaps an obstacle",
                point_text(spec.start_m),
                start_yaw.to_degrees()
            ),
        ));
    }
    observer.on_paths(
        &planned_world_m
            .iter()
            .map(|p| Point2::new(p[0], p[1]))
            .collect::<Vec<_>>(),
        &path_m,
        &start,
        &goal_pose,
    );

    // Analytic prediction of the planned path: Eq. 24-28 with its heading changes plus the
    // rotations in place from the start heading onto the path and from the path onto the goal
    // heading; one stop-and-go (μ2) for the start from rest and the stop at the goal; and the
    // time the approach regulation adds at the end, charged at the power at rest.
    let planned_quality = &processed.after;
    let align_rad = antnav_math::wrap_angle_rad(first_heading - start_yaw).abs()
        + spec
            .goal_yaw_rad
            .map_or(0.0, |g| antnav_math::wrap_angle_rad(g - last_heading).abs());
    let planned_length_m = polyline_length(&path_m);
    let approach_s = approach_extra_time_s(planned_length_m, &tracker_params, cruise_mps);
    let analytic = predicted_energy(
        &calibration,
        spec.energy_basis,
        planned_length_m,
        planned_quality.total_heading_change_rad + align_rad,
        planned_quality.turns,
        approach_s,
    )?;
    let planned_safety = polyline_safety(&path_m, &raw, &field, &safety)?;
    let r_analytic = metrics::objective(
        &spec.weights,
        planned_length_m,
        planned_safety,
        analytic.energy_j,
        analytic.time_s,
    )?;
    let timeout_s = spec
        .timeout_s
        .unwrap_or(60.0 + 3.0 * (analytic.time_s - approach_s));

    // Drive.
    let mut tracker = Tracker::new(tracker_params.clone(), limits)?;
    tracker.set_path(
        TrackPath::new(path_m.clone())?,
        Goal {
            position_world_m: Point2::new(spec.goal_m[0], spec.goal_m[1]),
            yaw_rad: spec.goal_yaw_rad,
        },
    );
    let checker = FootprintChecker::new(&raw, footprint);
    let mut sim = Sim::new(&spec.world, &spec.robot, start, spec.sim.clone())?;
    let steps_per_tick =
        ((spec.sim.physics_hz / tracker_params.controller_frequency).round() as u64).max(1);
    let tick_dt_s = steps_per_tick as f64 * sim.dt_s();

    let drive_t0 = Instant::now();
    let mut trajectory = Vec::new();
    let mut measured = VelocityCommand {
        linear_mps: 0.0,
        angular_radps: 0.0,
    };
    let (mut energy, mut energy_rotate, mut parts_j) = (0.0, 0.0, [0.0; 3]);
    let (mut executed_m, mut rotation_time_s) = (0.0, 0.0);
    let mut cross = Vec::new();
    let mut min_clearance_m = start_clearance;
    let mut contacts = 0u64;
    let mut last_position = start.translation.vector;
    let mut executed_points = vec![Point2::from(last_position)];
    let mut progress_pose = start;
    let mut progress_time_s = 0.0;
    let (outcome_kind, detail);
    loop {
        let time_s = sim.time_s();
        let pose = sim.world_from_robot();
        let tb = Instant::now();
        cross.push(distance_to_polyline(
            Point2::from(pose.translation.vector),
            &path_m,
        ));
        if let Some(c) = clearance.footprint_clearance_m(&pose, footprint) {
            min_clearance_m = min_clearance_m.min(c);
        }
        stages.bookkeeping_s += tb.elapsed().as_secs_f64();
        let tt = Instant::now();
        let output = tracker.compute(&pose, measured, &checker, tick_dt_s);
        stages.tracking_s += tt.elapsed().as_secs_f64();
        observer.on_control(time_s, &output);
        if output.status == TrackStatus::GoalReached {
            outcome_kind = Outcome::Reached;
            detail = format!("goal reached at {time_s:.2} s");
            break;
        }
        if cancelled() {
            outcome_kind = Outcome::Cancelled;
            detail = format!("interrupted at {time_s:.2} s");
            break;
        }
        if time_s >= timeout_s {
            outcome_kind = Outcome::Timeout;
            detail = format!("time limit {timeout_s:.1} s passed");
            break;
        }
        let moved_m = (pose.translation.vector - progress_pose.translation.vector).norm();
        let turned_rad = progress_pose.rotation.angle_to(&pose.rotation).abs();
        if moved_m >= 0.02 || turned_rad >= 0.05 {
            progress_pose = pose;
            progress_time_s = time_s;
        } else if time_s - progress_time_s >= spec.stall_time_s {
            outcome_kind = Outcome::Stalled;
            detail = format!(
                "no progress for {:.1} s (tracker: {:?})",
                spec.stall_time_s, output.status
            );
            break;
        }
        let command = DriveCommand::Unicycle {
            v_m_s: output.command.linear_mps,
            omega_rad_s: output.command.angular_radps,
        };
        let mut hit = None;
        let ts = Instant::now();
        for _ in 0..steps_per_tick {
            let step = sim.step(command);
            let power = PowerParts::of(&step);
            let p_w = power.on(spec.energy_basis);
            energy += p_w * step.dt_s;
            parts_j[0] += power.motion_w * step.dt_s;
            parts_j[1] += power.standby_w * step.dt_s;
            parts_j[2] += power.baseline_w * step.dt_s;
            let (v, w) = (step.twist.forward_m_s, step.twist.yaw_rate_rad_s);
            if spec.rotation.rotating_in_place(v, w) {
                rotation_time_s += step.dt_s;
                energy_rotate += p_w * step.dt_s;
            }
            let position = step.world_from_robot.translation.vector;
            executed_m += (position - last_position).norm();
            last_position = position;
            if (position - executed_points[executed_points.len() - 1].coords).norm() >= 0.01 {
                executed_points.push(Point2::from(position));
            }
            trajectory.push(TrajectorySample {
                time_s: step.time_s,
                x_m: position.x,
                y_m: position.y,
                yaw_rad: step.yaw_rad(),
                linear_mps: v,
                angular_radps: w,
                power_w: p_w,
            });
            measured = VelocityCommand {
                linear_mps: v,
                angular_radps: w,
            };
            observer.on_step(&step, &power);
            if !step.contacts.is_empty() {
                contacts += 1;
                hit = Some(step.contacts[0]);
                break;
            }
        }
        stages.simulation_s += ts.elapsed().as_secs_f64();
        if let Some(c) = hit {
            min_clearance_m = 0.0;
            outcome_kind = Outcome::Collision;
            detail = format!(
                "contact with obstacle {} at ({:.3}, {:.3}) m, t = {:.2} s",
                c.obstacle_index,
                c.point_world_m.x,
                c.point_world_m.y,
                sim.time_s()
            );
            break;
        }
    }
    let sim_wall_time_s = drive_t0.elapsed().as_secs_f64();
    if (Point2::from(last_position) - executed_points[executed_points.len() - 1]).norm() > 0.0 {
        executed_points.push(Point2::from(last_position));
    }
    let executed_world: Vec<[f64; 2]> = executed_points.iter().map(|p| [p.x, p.y]).collect();
    let executed_quality = postprocess::polyline_quality(
        &executed_world,
        &field,
        &raw,
        postprocess::DEFAULT_TURN_THRESHOLD_RAD,
    );
    let travel_time_s = sim.time_s();
    let n = cross.len().max(1) as f64;
    let executed_safety = polyline_safety(&executed_points, &raw, &field, &safety)?;
    let r_measured = metrics::objective(
        &spec.weights,
        executed_m,
        executed_safety,
        energy,
        travel_time_s,
    )?;
    let result = RunResult {
        outcome: outcome_kind,
        reached_goal: outcome_kind == Outcome::Reached,
        contacts,
        planned_length_m: Some(planned_length_m),
        executed_length_m: executed_m,
        cross_track_mean_m: Some(cross.iter().sum::<f64>() / n),
        cross_track_rms_m: Some((cross.iter().map(|d| d * d).sum::<f64>() / n).sqrt()),
        cross_track_max_m: Some(cross.iter().copied().fold(0.0, f64::max)),
        travel_time_s,
        rotation_time_s,
        turns_planned: Some(planned_quality.turns),
        turns_executed: executed_quality.turns,
        min_clearance_m,
        energy_j: energy,
        energy_translate_j: energy - energy_rotate,
        energy_rotate_j: energy_rotate,
        energy_motion_j: parts_j[0],
        energy_standby_j: parts_j[1],
        energy_baseline_j: parts_j[2],
        e_analytic_j: Some(analytic.energy_j),
        r_analytic: Some(r_analytic),
        r_measured: Some(r_measured),
        planning_time_s: stages.planning_s,
        sim_wall_time_s,
    };
    observer.on_result(&result);
    Ok(RunOutput {
        result,
        detail,
        start,
        planned_world_m,
        processed: Some(processed),
        trajectory,
        calibration,
        limits,
        inflation_radius_m: inflation_m,
        alignment_rad: align_rad,
        approach_extra_s: approach_s,
        stages,
    })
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
pub fn analytic_energy_on(output: &RunOutput, basis: EnergyBasis) -> Option<f64> {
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
struct Prediction {
    /// J.
    energy_j: f64,
    /// `t_L + t_θ` plus the approach's extra time, s.
    time_s: f64,
}

/// Eq. 24-28 with the calibrated constants over a path of `length_m` with `heading_change_rad`
/// turned in `turns` turns, plus one stop-and-go `μ2` for starting from rest and stopping, plus
/// `approach_s` of the tracker's approach regulation charged at the power at rest.
fn predicted_energy(
    calibration: &EnergyCalibration,
    basis: EnergyBasis,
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
