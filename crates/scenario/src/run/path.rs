//! The post-processing stage: the planner's grid path turned into the world polyline the
//! tracker follows (off, shortcut or smooth), its ends moved onto the exact start and goal, and
//! the start and goal poses resolved from the path's headings where the spec gives none.

use antnav_planners::PlanOutcome;
use antnav_postprocess::{self as postprocess, Processed};
use antnav_world::ClearanceQuery;
use nalgebra::{Isometry2, Point2, Vector2};

use crate::ScenarioError;

use super::RunSpec;
use super::grids::{Grids, point_text};

/// What the post-processing stage hands on.
#[derive(Debug, Clone)]
pub struct TrackedPath {
    /// The planned path, cell centres, world frame, m.
    pub planned_world_m: Vec<[f64; 2]>,
    /// The post-processing result (before and after figures).
    pub processed: Processed,
    /// The polyline the tracker follows: the post-processed path from the exact start to the
    /// exact goal, m.
    pub path_m: Vec<Point2<f64>>,
    /// Heading of the path's first segment, rad.
    pub first_heading_rad: f64,
    /// Heading of the path's last segment, rad.
    pub last_heading_rad: f64,
    /// The start pose (the spec's yaw, or facing the path).
    pub start: Isometry2<f64>,
    /// The goal pose (the spec's yaw, or along the last segment).
    pub goal: Isometry2<f64>,
    /// Clearance of the footprint at the start pose, m.
    pub start_clearance_m: f64,
}

/// Post-processes `outcome`'s path on the planning grid and resolves the poses; a start pose
/// whose footprint overlaps an obstacle is bad input.
pub fn build(
    spec: &RunSpec,
    grids: &Grids,
    outcome: &PlanOutcome,
    clearance: &ClearanceQuery,
) -> Result<TrackedPath, ScenarioError> {
    let processed = postprocess::post_process(
        &outcome.path,
        &grids.inflated,
        &grids.field,
        spec.diagonal,
        spec.post,
        &spec.smooth,
    )?;
    let planned_world_m: Vec<[f64; 2]> = outcome
        .path
        .iter()
        .map(|&c| grids.inflated.world_from_cell(c))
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
    let goal = Isometry2::new(
        Vector2::new(spec.goal_m[0], spec.goal_m[1]),
        spec.goal_yaw_rad.unwrap_or(last_heading),
    );
    let start_clearance_m = clearance
        .footprint_clearance_m(&start, &spec.robot.footprint.vertices_base_m)
        .unwrap_or(0.0);
    if start_clearance_m <= 0.0 {
        return Err(ScenarioError::bad_input(
            "start",
            format!(
                "the robot's footprint at {} heading {:.1}° overlaps an obstacle",
                point_text(spec.start_m),
                start_yaw.to_degrees()
            ),
        ));
    }
    Ok(TrackedPath {
        planned_world_m,
        processed,
        path_m,
        first_heading_rad: first_heading,
        last_heading_rad: last_heading,
        start,
        goal,
        start_clearance_m,
    })
}
