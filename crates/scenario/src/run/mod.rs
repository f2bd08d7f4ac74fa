//! The end-to-end run as a chain of stages, each in its own module with a small typed hand-off:
//!
//! ```text
//! spec (RunSpec::check) -> grids (Grids) -> robot (Calibrated) -> plan (PlanQuery -> PlanRun)
//!   -> path (TrackedPath) -> score::predict (Planned) -> drive (Driven) -> score::result
//!   (RunResult) -> the observer's on_result (recording)
//! ```
//!
//! - [`spec`]: the run's settings and their check;
//! - [`grids`]: rasterise the world, check start and goal, inflate by the robot's radius;
//! - [`robot`]: what the robot reaches, the tracker's parameters, the energy constants at the
//!   tracker's speeds (calibrated once per robot and speeds through the spec's
//!   [`Calibrations`](crate::calibrate::Calibrations));
//! - the plan stage of [`crate::query`], which `antnav plan` and the suites use too;
//! - [`path`]: post-process the plan into the polyline the tracker follows, resolve the poses;
//! - [`drive`]: the tracker at 20 Hz over the simulator's 200 Hz fixed step until the goal, a
//!   contact, a stall ([`RunSpec::stall_time_s`]) or the time limit;
//! - [`score`]: the analytic prediction before the drive, planned versus executed after it.
//!
//! A stage reads the wall clock only for the compute-time fields ([`StageTimes`]); every other
//! figure follows from the inputs and the seed.

use std::time::Instant;

use antnav_grid::OccupancyGrid;
use antnav_metrics::{MetricsConfig, SafetyParams};
use antnav_planners as registry;
use antnav_planners::{IterationSnapshot, PlanObserver};
use antnav_postprocess::Processed;
use antnav_sim::SimStep;
use antnav_track::{RobotLimits, TrackOutput};
use antnav_world::ClearanceQuery;
use nalgebra::{Isometry2, Point2, Vector2};
use serde::Serialize;

use crate::ScenarioError;
use crate::calibrate::EnergyCalibration;
use crate::energy::PowerParts;
use crate::query::PlanQuery;
use crate::result::{Outcome, RunResult, StageTimes};

pub mod drive;
pub mod grids;
pub mod path;
pub mod robot;
pub mod score;
pub mod spec;

pub use drive::FootprintChecker;
pub use robot::{Calibrated, calibrate_for_run, calibrate_robot, robot_limits, tracker_params};
pub use score::{analytic_energy_on, approach_extra_time_s, polyline_length};
pub use spec::{AccelLimits, RunSpec, default_inflation_m};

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
    /// Whether the colony snapshot of iteration `iteration` (from 1) should carry the
    /// pheromone field.
    fn wants_pheromone(&self, iteration: usize) -> bool {
        let _ = iteration;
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
    fn wants_pheromone(&self, iteration: usize) -> bool {
        self.observer.wants_pheromone(iteration)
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
    /// Forward speed the tracker commanded at the control tick this step belongs to, m/s.
    pub commanded_mps: f64,
    /// Distance of the base origin from the tracked path at that control tick, m.
    pub cross_track_m: f64,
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
    /// The polyline the tracker followed: the post-processed path from the exact start to the
    /// exact goal, world frame, m (its length is `result.planned_length_m`; empty for
    /// `no_path`).
    pub tracked_world_m: Vec<[f64; 2]>,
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

/// Runs `spec` once through the stages (see the module docs). Bad input is an error; a run that
/// does not reach the goal is a result.
pub fn run(spec: &RunSpec, observer: &mut dyn RunObserver) -> Result<RunOutput, ScenarioError> {
    let mut stages = StageTimes::default();
    spec.check()?;

    let t0 = Instant::now();
    let grids = grids::build(spec)?;
    observer.on_grids(&grids.raw, &grids.inflated);
    stages.grid_s = t0.elapsed().as_secs_f64();

    let t0 = Instant::now();
    let calibrated = calibrate_for_run(spec)?;
    let constants = calibrated.calibration.constants(spec.energy_basis);
    let safety = spec
        .safety
        .unwrap_or_else(|| SafetyParams::for_robot(grids.inflation_m, grids.raw.resolution_m()));
    safety.validate()?;
    stages.calibration_s = t0.elapsed().as_secs_f64();

    let objective = MetricsConfig {
        safety,
        energy: Some(constants),
        weights: spec.weights,
        time_term_s: 0.0,
    };
    let planner = registry::make_planner_for(&spec.planner, &spec.overrides, &objective)?;
    let query = PlanQuery {
        grid: &grids.inflated,
        start: grids.start_cell,
        goal: grids.goal_cell,
        diagonal: spec.diagonal,
        cancel: spec.cancel.as_deref(),
    };
    let planned = query.plan(
        planner.as_ref(),
        spec.seed,
        &mut PlanForward {
            observer: &mut *observer,
            grid: &grids.inflated,
        },
    );
    stages.planning_s = planned.compute_time_s;
    let outcome = match planned.result {
        Ok(o) => o,
        // No path, or a planner that stopped without one, is a result; bad input an error.
        Err(e) if !e.is_bad_input() => {
            let start_guess = Isometry2::new(
                Vector2::new(spec.start_m[0], spec.start_m[1]),
                spec.start_yaw_rad.unwrap_or(0.0),
            );
            let clearance_m = ClearanceQuery::new(&spec.world)?
                .footprint_clearance_m(&start_guess, &spec.robot.footprint.vertices_base_m)
                .unwrap_or(0.0);
            let result = score::no_path_result(
                if e.is_cancelled() {
                    Outcome::Cancelled
                } else {
                    Outcome::NoPath
                },
                clearance_m,
                stages.planning_s,
            );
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
                tracked_world_m: Vec::new(),
                trajectory: Vec::new(),
                calibration: calibrated.calibration,
                limits: calibrated.limits,
                inflation_radius_m: grids.inflation_m,
                alignment_rad: 0.0,
                approach_extra_s: 0.0,
                stages,
            });
        }
        Err(e) => return Err(e.into()),
    };

    let t0 = Instant::now();
    let clearance = ClearanceQuery::new(&spec.world)?;
    let tracked = path::build(spec, &grids, &outcome, &clearance)?;
    stages.post_processing_s = t0.elapsed().as_secs_f64();
    observer.on_paths(
        &tracked
            .planned_world_m
            .iter()
            .map(|p| Point2::new(p[0], p[1]))
            .collect::<Vec<_>>(),
        &tracked.path_m,
        &tracked.start,
        &tracked.goal,
    );

    let planned = score::predict(spec, &grids, &tracked, &calibrated, &safety)?;
    let driven = drive::drive(
        spec,
        &grids.raw,
        &tracked,
        &calibrated,
        &clearance,
        planned.timeout_s(spec),
        observer,
    )?;
    stages.tracking_s = driven.stages.tracking_s;
    stages.simulation_s = driven.stages.simulation_s;
    stages.bookkeeping_s = driven.stages.bookkeeping_s;
    let result = score::result(
        spec,
        &grids,
        &tracked,
        &planned,
        &driven,
        &safety,
        stages.planning_s,
    )?;
    observer.on_result(&result);
    Ok(RunOutput {
        result,
        detail: driven.detail,
        start: tracked.start,
        planned_world_m: tracked.planned_world_m,
        processed: Some(tracked.processed),
        tracked_world_m: tracked.path_m.iter().map(|p| [p.x, p.y]).collect(),
        trajectory: driven.trajectory,
        calibration: calibrated.calibration,
        limits: calibrated.limits,
        inflation_radius_m: grids.inflation_m,
        alignment_rad: planned.alignment_rad,
        approach_extra_s: planned.approach_extra_s,
        stages,
    })
}
