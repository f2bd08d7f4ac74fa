//! Recording a run: a [`RunObserver`] that feeds an `antnav-record` [`Recorder`] (MCAP, Rerun or
//! both) with the grids, the colony's iterations, the paths, every command and physics step, and
//! the result. Recording only observes: a recorded run's result is the run's result. The
//! recorded `/metrics` leave out the wall-clock fields (and say so in `wall_clock_left_out`),
//! so the same run and seed give a byte-identical MCAP file.

use antnav_grid::OccupancyGrid;
use antnav_planners::IterationSnapshot;
use antnav_record::{
    ColonyIteration, ContactSample, MapLayer, PathKind, RecordError, Recorder, RobotSample,
    RobotShape, WheelSample,
};
use antnav_robot::DiffDriveModel;
use antnav_sim::SimStep;
use antnav_track::TrackOutput;
use nalgebra::{Isometry2, Point2};

use crate::energy::PowerParts;
use crate::result::RunResult;
use crate::run::RunObserver;

/// Feeds a run to `recorder`. The first error stops further writes and is returned by
/// [`RecordingObserver::finish`].
pub struct RecordingObserver {
    recorder: Box<dyn Recorder>,
    error: Option<RecordError>,
    start: Isometry2<f64>,
    executed_world_m: Vec<Point2<f64>>,
    last_time_s: f64,
    wants_pheromone: bool,
}

impl std::fmt::Debug for RecordingObserver {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("RecordingObserver")
            .field("error", &self.error)
            .field("samples", &self.executed_world_m.len())
            .finish_non_exhaustive()
    }
}

impl RecordingObserver {
    /// Records into `recorder`, which has had its meta data; `robot`'s footprint and wheels are
    /// recorded first. `wants_pheromone`: whether the colony should build its pheromone field
    /// for the recorder (every iteration; the recorder keeps every n-th).
    pub fn new(
        mut recorder: Box<dyn Recorder>,
        robot: &DiffDriveModel,
        wants_pheromone: bool,
    ) -> Self {
        let error = recorder
            .robot(&RobotShape {
                footprint_robot_m: robot.footprint.vertices_base_m.clone(),
                wheel_separation_m: robot.wheel_separation_m,
                wheel_radius_m: robot.wheel_radius_m,
            })
            .err();
        Self {
            recorder,
            error,
            start: Isometry2::identity(),
            executed_world_m: Vec::new(),
            last_time_s: 0.0,
            wants_pheromone,
        }
    }

    fn keep(&mut self, r: Result<(), RecordError>) {
        if self.error.is_none()
            && let Err(e) = r
        {
            self.error = Some(e);
        }
    }

    /// Finishes the recording (summary, index, rename to the final name); the first error of the
    /// run if there was one.
    pub fn finish(self) -> Result<(), RecordError> {
        match self.error {
            Some(e) => {
                // The recorder removes its temporary file when dropped unfinished.
                drop(self.recorder);
                Err(e)
            }
            None => self.recorder.finish(),
        }
    }
}

impl RunObserver for RecordingObserver {
    fn on_grids(&mut self, raw: &OccupancyGrid, inflated: &OccupancyGrid) {
        if self.error.is_some() {
            return;
        }
        let r = self.recorder.map(MapLayer::Raw, raw);
        self.keep(r);
        let r = self.recorder.map(MapLayer::Inflated, inflated);
        self.keep(r);
    }

    fn on_plan_iteration(&mut self, snapshot: &IterationSnapshot<'_>, grid: &OccupancyGrid) {
        if self.error.is_some() {
            return;
        }
        let s = snapshot.stats;
        let best: Option<Vec<Point2<f64>>> = snapshot.best_path.map(|p| {
            p.iter()
                .map(|&c| {
                    let [x, y] = grid.world_from_cell(c);
                    Point2::new(x, y)
                })
                .collect()
        });
        let iteration = s.iteration.saturating_sub(1);
        let pheromone = snapshot
            .pheromone_per_cell
            .filter(|_| self.recorder.wants_pheromone(iteration));
        let r = self.recorder.colony_iteration(&ColonyIteration {
            iteration,
            best_length_m: s.best_so_far_length_m,
            iteration_best_length_m: s.best_length_m,
            mean_length_m: s.mean_length_m,
            best_path_world_m: best.as_deref(),
            pheromone_per_cell: pheromone,
        });
        self.keep(r);
    }

    fn wants_pheromone(&self, iteration: usize) -> bool {
        // The recorder numbers iterations from 0.
        self.wants_pheromone && self.recorder.wants_pheromone(iteration.saturating_sub(1))
    }

    fn on_paths(
        &mut self,
        planned_world_m: &[Point2<f64>],
        processed_world_m: &[Point2<f64>],
        start: &Isometry2<f64>,
        goal: &Isometry2<f64>,
    ) {
        self.start = *start;
        self.executed_world_m
            .push(Point2::from(start.translation.vector));
        if self.error.is_some() {
            return;
        }
        let r = self.recorder.start_goal(*start, *goal);
        self.keep(r);
        let r = self.recorder.path(PathKind::Planned, 0.0, planned_world_m);
        self.keep(r);
        let r = self
            .recorder
            .path(PathKind::Smoothed, 0.0, processed_world_m);
        self.keep(r);
    }

    fn on_control(&mut self, time_s: f64, output: &TrackOutput) {
        if self.error.is_some() {
            return;
        }
        let r = self.recorder.cmd_vel(
            time_s,
            output.command.linear_mps,
            output.command.angular_radps,
        );
        self.keep(r);
    }

    fn on_step(&mut self, step: &SimStep, power: &PowerParts) {
        let position = Point2::from(step.world_from_robot.translation.vector);
        if self
            .executed_world_m
            .last()
            .is_none_or(|p| (position - p).norm() >= 0.01)
        {
            self.executed_world_m.push(position);
        }
        self.last_time_s = step.time_s;
        if self.error.is_some() {
            return;
        }
        let contacts: Vec<ContactSample> = step
            .contacts
            .iter()
            .map(|c| ContactSample {
                point_world_m: c.point_world_m,
                normal_world: c.normal_world,
                depth_m: c.depth_m,
                obstacle: format!("obstacle {}", c.obstacle_index),
            })
            .collect();
        let wheel = |w: &antnav_sim::WheelTelemetry| WheelSample {
            speed_radps: w.speed_rad_s,
            torque_nm: w.torque_n_m,
            current_a: w.current_a,
            voltage_v: w.voltage_v,
            power_w: w.power_w,
        };
        let r = self.recorder.robot_sample(&RobotSample {
            time_s: step.time_s,
            world_from_robot: step.world_from_robot,
            // The simulator's odometry is exact: the odometry frame is the start pose.
            odom_from_robot: self.start.inverse() * step.world_from_robot,
            linear_mps: step.twist.forward_m_s,
            angular_radps: step.twist.yaw_rate_rad_s,
            wheels: [wheel(&step.wheels[0]), wheel(&step.wheels[1])],
            power_w: power.motion_w + power.standby_w + power.baseline_w,
            energy_j: step.energy_motion_j + step.energy_standby_j + step.energy_baseline_j,
            contacts: &contacts,
        });
        self.keep(r);
    }

    fn on_result(&mut self, result: &RunResult) {
        if self.error.is_some() {
            return;
        }
        let t = self.last_time_s;
        let executed = std::mem::take(&mut self.executed_world_m);
        let r = self.recorder.path(PathKind::Executed, t, &executed);
        self.keep(r);
        let json = match serde_json::to_value(result) {
            Ok(v) => metrics_json(v),
            Err(e) => serde_json::json!({ "error": e.to_string() }),
        };
        let r = self.recorder.metrics(t, &json);
        self.keep(r);
    }
}

/// The wall-clock fields of a [`RunResult`]: they differ between two runs of the same input.
pub const WALL_CLOCK_FIELDS: [&str; 2] = ["planning_time_s", "sim_wall_time_s"];

/// The `/metrics` message of a result's JSON: without [`WALL_CLOCK_FIELDS`] (so the same run
/// gives a byte-identical recording), with a note that names them and where they are.
fn metrics_json(mut v: serde_json::Value) -> serde_json::Value {
    if let Some(map) = v.as_object_mut() {
        for key in WALL_CLOCK_FIELDS {
            map.remove(key);
        }
        map.insert(
            "wall_clock_left_out".into(),
            serde_json::json!(format!(
                "{} are wall-clock times, left out so a recording of the same run is byte-identical; `antnav run --format json` prints them",
                WALL_CLOCK_FIELDS.join(" and ")
            )),
        );
    }
    v
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn recorded_metrics_leave_out_the_wall_clock_and_say_so() {
        let v = metrics_json(serde_json::json!({
            "outcome": "reached",
            "planning_time_s": 0.25,
            "sim_wall_time_s": 1.5,
        }));
        assert_eq!(v["outcome"], "reached");
        assert!(v.get("planning_time_s").is_none() && v.get("sim_wall_time_s").is_none());
        let note = v["wall_clock_left_out"].as_str().unwrap_or_default();
        assert!(
            note.contains("planning_time_s") && note.contains("byte-identical"),
            "{note}"
        );
    }
}
