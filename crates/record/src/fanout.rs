//! The no-op recorder and [`Fanout`], which feeds several recorders at once.

use antnav_grid::OccupancyGrid;
use nalgebra::{Isometry2, Point2};

use crate::{
    ColonyIteration, MapLayer, PathKind, RecordError, RecordMeta, Recorder, RobotSample, RobotShape,
};

/// A recorder that records nothing and wants no pheromone field.
#[derive(Debug, Clone, Copy, Default)]
pub struct NoopRecorder;

/// A recorder that records nothing.
pub fn noop_recorder() -> Box<dyn Recorder> {
    Box::new(NoopRecorder)
}

impl Recorder for NoopRecorder {
    fn meta(&mut self, _: &RecordMeta) -> Result<(), RecordError> {
        Ok(())
    }
    fn robot(&mut self, _: &RobotShape) -> Result<(), RecordError> {
        Ok(())
    }
    fn map(&mut self, _: MapLayer, _: &OccupancyGrid) -> Result<(), RecordError> {
        Ok(())
    }
    fn start_goal(&mut self, _: Isometry2<f64>, _: Isometry2<f64>) -> Result<(), RecordError> {
        Ok(())
    }
    fn colony_iteration(&mut self, _: &ColonyIteration<'_>) -> Result<(), RecordError> {
        Ok(())
    }
    fn wants_pheromone(&self, _: usize) -> bool {
        false
    }
    fn path(&mut self, _: PathKind, _: f64, _: &[Point2<f64>]) -> Result<(), RecordError> {
        Ok(())
    }
    fn cmd_vel(&mut self, _: f64, _: f64, _: f64) -> Result<(), RecordError> {
        Ok(())
    }
    fn robot_sample(&mut self, _: &RobotSample<'_>) -> Result<(), RecordError> {
        Ok(())
    }
    fn metrics(&mut self, _: f64, _: &serde_json::Value) -> Result<(), RecordError> {
        Ok(())
    }
    fn finish(self: Box<Self>) -> Result<(), RecordError> {
        Ok(())
    }
}

/// Several recorders fed together, in order. Every call goes to every recorder even when one
/// fails; the errors are returned together ([`RecordError::Several`], or the single error).
/// It wants the pheromone field when any of its recorders does; each recorder still applies
/// its own `pheromone_every`.
pub struct Fanout(pub Vec<Box<dyn Recorder>>);

impl Fanout {
    fn each(
        &mut self,
        mut f: impl FnMut(&mut dyn Recorder) -> Result<(), RecordError>,
    ) -> Result<(), RecordError> {
        let errors: Vec<RecordError> = self
            .0
            .iter_mut()
            .filter_map(|r| f(r.as_mut()).err())
            .collect();
        collect(errors)
    }
}

fn collect(mut errors: Vec<RecordError>) -> Result<(), RecordError> {
    match errors.len() {
        0 => Ok(()),
        1 => Err(errors.remove(0)),
        _ => Err(RecordError::Several(errors)),
    }
}

impl Recorder for Fanout {
    fn meta(&mut self, meta: &RecordMeta) -> Result<(), RecordError> {
        self.each(|r| r.meta(meta))
    }
    fn robot(&mut self, shape: &RobotShape) -> Result<(), RecordError> {
        self.each(|r| r.robot(shape))
    }
    fn map(&mut self, layer: MapLayer, grid: &OccupancyGrid) -> Result<(), RecordError> {
        self.each(|r| r.map(layer, grid))
    }
    fn start_goal(
        &mut self,
        start: Isometry2<f64>,
        goal: Isometry2<f64>,
    ) -> Result<(), RecordError> {
        self.each(|r| r.start_goal(start, goal))
    }
    fn colony_iteration(&mut self, it: &ColonyIteration<'_>) -> Result<(), RecordError> {
        self.each(|r| {
            if it.pheromone_per_cell.is_some() && !r.wants_pheromone(it.iteration) {
                r.colony_iteration(&ColonyIteration {
                    pheromone_per_cell: None,
                    ..*it
                })
            } else {
                r.colony_iteration(it)
            }
        })
    }
    fn wants_pheromone(&self, iteration: usize) -> bool {
        self.0.iter().any(|r| r.wants_pheromone(iteration))
    }
    fn path(
        &mut self,
        kind: PathKind,
        time_s: f64,
        points_world_m: &[Point2<f64>],
    ) -> Result<(), RecordError> {
        self.each(|r| r.path(kind, time_s, points_world_m))
    }
    fn cmd_vel(
        &mut self,
        time_s: f64,
        linear_mps: f64,
        angular_radps: f64,
    ) -> Result<(), RecordError> {
        self.each(|r| r.cmd_vel(time_s, linear_mps, angular_radps))
    }
    fn robot_sample(&mut self, s: &RobotSample<'_>) -> Result<(), RecordError> {
        self.each(|r| r.robot_sample(s))
    }
    fn metrics(&mut self, time_s: f64, metrics: &serde_json::Value) -> Result<(), RecordError> {
        self.each(|r| r.metrics(time_s, metrics))
    }
    fn finish(self: Box<Self>) -> Result<(), RecordError> {
        let errors: Vec<RecordError> = self
            .0
            .into_iter()
            .filter_map(|r| r.finish().err())
            .collect();
        collect(errors)
    }
}
