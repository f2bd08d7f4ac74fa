//! The drive stage: the tracker at its control rate over the simulator's fixed step, from the
//! start pose until the goal checker passes, the first contact, a stall, the time limit or the
//! caller's cancel. Each control tick reads the simulated pose and twist, computes one command
//! and holds it for `round(physics_hz / controller_frequency)` physics steps. The simulator's
//! own [`TrajectorySummary`] sums distance, contacts and the energy parts; the stage adds what
//! only a run knows: cross-track error to the path, footprint clearance, rotation in place.

use std::time::Instant;

use antnav_grid::{CellState, OccupancyGrid};
use antnav_sim::{DriveCommand, Sim, SimObserver, TrajectorySummary};
use antnav_track::{CollisionChecker, Goal, TrackPath, TrackStatus, Tracker, VelocityCommand};
use antnav_world::ClearanceQuery;
use nalgebra::{Isometry2, Point2, Vector2};

use crate::ScenarioError;
use crate::energy::PowerParts;
use crate::result::{Outcome, StageTimes};

use super::path::TrackedPath;
use super::robot::Calibrated;
use super::{RunObserver, RunSpec, TrajectorySample};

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

/// What the drive stage hands on.
#[derive(Debug, Clone)]
pub struct Driven {
    /// Why the drive ended.
    pub outcome: Outcome,
    /// The same, in words.
    pub detail: String,
    /// Every physics step.
    pub trajectory: Vec<TrajectorySample>,
    /// The simulator's sums over the drive (distance, duration, contacts, energy parts).
    pub summary: TrajectorySummary,
    /// Energy on the run's basis, J.
    pub energy_j: f64,
    /// The part of it spent turning in place, J.
    pub energy_rotate_j: f64,
    /// Time spent turning in place, s.
    pub rotation_time_s: f64,
    /// Distance from the robot to the path at each control tick, m.
    pub cross_track_m: Vec<f64>,
    /// The smallest footprint clearance seen, m (0 after a contact).
    pub min_clearance_m: f64,
    /// The executed path, one point per 0.01 m and the end.
    pub executed_points: Vec<Point2<f64>>,
    /// Wall time of the drive, s.
    pub sim_wall_time_s: f64,
    /// Wall time of the drive by part: tracking, simulation, bookkeeping (the stage's
    /// `StageTimes` fields).
    pub stages: StageTimes,
}

/// Drives `tracked` with the tracker of `calibrated` until the run ends (see the module docs).
pub fn drive(
    spec: &RunSpec,
    raw: &OccupancyGrid,
    tracked: &TrackedPath,
    calibrated: &Calibrated,
    clearance: &ClearanceQuery,
    timeout_s: f64,
    observer: &mut dyn RunObserver,
) -> Result<Driven, ScenarioError> {
    let mut stages = StageTimes::default();
    let cancelled = || {
        spec.cancel
            .as_ref()
            .is_some_and(|c| c.load(std::sync::atomic::Ordering::Relaxed))
    };
    let path_m = &tracked.path_m;
    let start = tracked.start;
    let mut tracker = Tracker::new(calibrated.params.clone(), calibrated.limits)?;
    tracker.set_path(
        TrackPath::new(path_m.clone())?,
        Goal {
            position_world_m: Point2::new(spec.goal_m[0], spec.goal_m[1]),
            yaw_rad: spec.goal_yaw_rad,
        },
    );
    let footprint = &spec.robot.footprint.vertices_base_m;
    let checker = FootprintChecker::new(raw, footprint);
    let mut sim = Sim::new(&spec.world, &spec.robot, start, spec.sim.clone())?;
    let steps_per_tick =
        ((spec.sim.physics_hz / calibrated.params.controller_frequency).round() as u64).max(1);
    let tick_dt_s = steps_per_tick as f64 * sim.dt_s();

    let drive_t0 = Instant::now();
    let mut trajectory = Vec::new();
    let mut summary = TrajectorySummary::new(start);
    let mut measured = VelocityCommand {
        linear_mps: 0.0,
        angular_radps: 0.0,
    };
    let (mut energy, mut energy_rotate) = (0.0, 0.0);
    let mut rotation_time_s = 0.0;
    let mut cross = Vec::new();
    let mut min_clearance_m = tracked.start_clearance_m;
    let mut last_position = start.translation.vector;
    let mut executed_points = vec![Point2::from(last_position)];
    let mut progress_pose = start;
    let mut progress_time_s = 0.0;
    let (outcome, detail);
    loop {
        let time_s = sim.time_s();
        let pose = sim.world_from_robot();
        let tb = Instant::now();
        cross.push(distance_to_polyline(
            Point2::from(pose.translation.vector),
            path_m,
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
            outcome = Outcome::Reached;
            detail = format!("goal reached at {time_s:.2} s");
            break;
        }
        if cancelled() {
            outcome = Outcome::Cancelled;
            detail = format!("interrupted at {time_s:.2} s");
            break;
        }
        if time_s >= timeout_s {
            outcome = Outcome::Timeout;
            detail = format!("time limit {timeout_s:.1} s passed");
            break;
        }
        let moved_m = (pose.translation.vector - progress_pose.translation.vector).norm();
        let turned_rad = progress_pose.rotation.angle_to(&pose.rotation).abs();
        if moved_m >= 0.02 || turned_rad >= 0.05 {
            progress_pose = pose;
            progress_time_s = time_s;
        } else if time_s - progress_time_s >= spec.stall_time_s {
            outcome = Outcome::Stalled;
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
            summary.on_step(&step);
            let power = PowerParts::of(&step);
            let p_w = power.on(spec.energy_basis);
            energy += p_w * step.dt_s;
            let (v, w) = (step.twist.forward_m_s, step.twist.yaw_rate_rad_s);
            if spec.rotation.rotating_in_place(v, w) {
                rotation_time_s += step.dt_s;
                energy_rotate += p_w * step.dt_s;
            }
            let position = step.world_from_robot.translation.vector;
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
                commanded_mps: output.command.linear_mps,
                cross_track_m: cross.last().copied().unwrap_or(0.0),
            });
            measured = VelocityCommand {
                linear_mps: v,
                angular_radps: w,
            };
            observer.on_step(&step, &power);
            if !step.contacts.is_empty() {
                hit = Some(step.contacts[0]);
                break;
            }
        }
        stages.simulation_s += ts.elapsed().as_secs_f64();
        if let Some(c) = hit {
            min_clearance_m = 0.0;
            outcome = Outcome::Collision;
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
    Ok(Driven {
        outcome,
        detail,
        trajectory,
        summary,
        energy_j: energy,
        energy_rotate_j: energy_rotate,
        rotation_time_s,
        cross_track_m: cross,
        min_clearance_m,
        executed_points,
        sim_wall_time_s,
        stages,
    })
}

/// Distance from `p` to the polyline `path`, m.
pub(crate) fn distance_to_polyline(p: Point2<f64>, path: &[Point2<f64>]) -> f64 {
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
