//! Exact clearance between a robot footprint and a world's obstacles (true shapes, not cells).
//!
//! [`ClearanceQuery`] splits every obstacle into the same convex parts the rasteriser uses and
//! measures the Euclidean distance from a convex footprint (placed by `world_from_robot`) to the
//! nearest part with parry2d's exact distance query. Each query is posed in the frame of the
//! footprint's position, so parry's `f32` keeps sub-micrometre precision far from the origin.
//! Parts whose bounding box is farther than the best distance found so far are skipped.

use nalgebra::{Isometry2, Point2};
use parry2d::math::{Pose, Rotation, Vector as PVec2};
use parry2d::query::distance;
use parry2d::shape::ConvexPolygon;

use crate::raster::{Part, parts_of};
use crate::{World, WorldError};

/// Distance queries from a footprint to a world's obstacles.
pub struct ClearanceQuery {
    parts: Vec<Part>,
}

impl std::fmt::Debug for ClearanceQuery {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ClearanceQuery")
            .field("parts", &self.parts.len())
            .finish()
    }
}

impl ClearanceQuery {
    /// Prepares the convex parts of every obstacle of `world`.
    pub fn new(world: &World) -> Result<Self, WorldError> {
        let mut parts = Vec::new();
        for (index, obstacle) in world.obstacles.iter().enumerate() {
            parts.extend(
                parts_of(obstacle).map_err(|message| WorldError::Obstacle { index, message })?,
            );
        }
        Ok(Self { parts })
    }

    /// The distance, m, from the convex hull of `footprint_robot_m` (robot frame) placed at
    /// `world_from_robot` to the nearest obstacle: 0 when they touch or overlap, infinite
    /// when the world has no obstacle. A footprint with fewer than three non-collinear
    /// vertices is measured as its points' hull would be by parry (a degenerate hull gives
    /// `None`).
    pub fn footprint_clearance_m(
        &self,
        world_from_robot: &Isometry2<f64>,
        footprint_robot_m: &[Point2<f64>],
    ) -> Option<f64> {
        // The footprint in a frame at the robot's position with the world's axes.
        let rotation = world_from_robot.rotation;
        let local: Vec<PVec2> = footprint_robot_m
            .iter()
            .map(|p| {
                let v = rotation * p.coords;
                PVec2::new(v.x as f32, v.y as f32)
            })
            .collect();
        let hull = ConvexPolygon::from_convex_hull(&local)?;
        let radius_m = footprint_robot_m
            .iter()
            .map(|p| p.coords.norm())
            .fold(0.0f64, f64::max);
        let centre = world_from_robot.translation.vector;
        let mut best_m = f64::INFINITY;
        for part in &self.parts {
            // Distance from the footprint's bounding circle to the part's box: a lower bound.
            let dx = (part.aabb.min_m.x - centre.x)
                .max(centre.x - part.aabb.max_m.x)
                .max(0.0);
            let dy = (part.aabb.min_m.y - centre.y)
                .max(centre.y - part.aabb.max_m.y)
                .max(0.0);
            if dx.hypot(dy) - radius_m >= best_m {
                continue;
            }
            let robot_from_part = Pose::from_parts(
                PVec2::new(
                    (part.reference_m.x - centre.x) as f32,
                    (part.reference_m.y - centre.y) as f32,
                ),
                Rotation::new(part.yaw_rad as f32),
            );
            if let Ok(d) = distance(&Pose::IDENTITY, &hull, &robot_from_part, &*part.shape) {
                best_m = best_m.min(f64::from(d.distance));
            }
        }
        Some(best_m)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Bounds, Shape};
    use nalgebra::Vector2;

    fn square_footprint(half_m: f64) -> Vec<Point2<f64>> {
        vec![
            Point2::new(-half_m, -half_m),
            Point2::new(half_m, -half_m),
            Point2::new(half_m, half_m),
            Point2::new(-half_m, half_m),
        ]
    }

    fn world(obstacles: Vec<Shape>) -> World {
        World {
            name: "t".into(),
            bounds: Bounds {
                min_m: Point2::new(-100.0, -100.0),
                max_m: Point2::new(100.0, 100.0),
            },
            resolution_m: 0.05,
            obstacles,
        }
    }

    #[test]
    fn distance_to_a_box_and_a_disc_is_the_gap_between_them() {
        let w = world(vec![
            Shape::axis_aligned_box(Point2::new(1.0, -1.0), Point2::new(2.0, 1.0)),
            Shape::Circle {
                centre_m: Point2::new(0.0, -3.0),
                radius_m: 0.5,
            },
        ]);
        let q = ClearanceQuery::new(&w).unwrap();
        let fp = square_footprint(0.1);
        // Square edge at x = 0.1, box face at x = 1.0: 0.9 m; the disc is 3 − 0.5 − 0.1 = 2.4 m.
        let d = q
            .footprint_clearance_m(&Isometry2::identity(), &fp)
            .unwrap();
        assert!((d - 0.9).abs() < 1e-5, "{d}");
        // Turned 45°: the corner at 0.1·√2 faces the box.
        let turned = Isometry2::new(Vector2::zeros(), std::f64::consts::FRAC_PI_4);
        let d = q.footprint_clearance_m(&turned, &fp).unwrap();
        assert!((d - (1.0 - 0.1 * 2f64.sqrt())).abs() < 1e-5, "{d}");
        // Moved down next to the disc: centre (0, −2.2), bottom edge y = −2.3, disc top −2.5.
        let near_disc = Isometry2::new(Vector2::new(0.0, -2.2), 0.0);
        let d = q.footprint_clearance_m(&near_disc, &fp).unwrap();
        assert!((d - 0.2).abs() < 1e-5, "{d}");
    }

    #[test]
    fn overlap_is_zero_far_from_the_origin_too_and_empty_worlds_are_infinite() {
        let w = world(vec![Shape::axis_aligned_box(
            Point2::new(50.0, 50.0),
            Point2::new(51.0, 51.0),
        )]);
        let q = ClearanceQuery::new(&w).unwrap();
        let fp = square_footprint(0.1);
        let inside = Isometry2::new(Vector2::new(50.5, 50.5), 0.3);
        assert_eq!(q.footprint_clearance_m(&inside, &fp), Some(0.0));
        let beside = Isometry2::new(Vector2::new(49.8, 50.5), 0.0);
        let d = q.footprint_clearance_m(&beside, &fp).unwrap();
        assert!((d - 0.1).abs() < 1e-5, "{d}");
        let empty = ClearanceQuery::new(&world(vec![])).unwrap();
        assert_eq!(
            empty.footprint_clearance_m(&inside, &fp),
            Some(f64::INFINITY)
        );
    }
}
