//! Obstacle shapes and the world that holds them.

use nalgebra::{Point2, Vector2};

/// A static obstacle shape in the world frame, m.
#[derive(Debug, Clone, PartialEq)]
pub enum Shape {
    /// A rectangle rotated by `yaw_rad` about its centre.
    Rectangle {
        /// Centre, world frame.
        centre_m: Point2<f64>,
        /// Half extents along the rectangle's own axes.
        half_extents_m: Vector2<f64>,
        /// Rotation, counter-clockwise.
        yaw_rad: f64,
    },
    /// A disc.
    Circle {
        /// Centre, world frame.
        centre_m: Point2<f64>,
        /// Radius.
        radius_m: f64,
    },
    /// A simple polygon, vertices counter-clockwise or clockwise.
    Polygon {
        /// Vertices, world frame.
        vertices_m: Vec<Point2<f64>>,
    },
}

/// The axis-aligned extent of a world, m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bounds {
    /// Lower-left corner.
    pub min_m: Point2<f64>,
    /// Upper-right corner.
    pub max_m: Point2<f64>,
}

/// A world: its extent, the resolution it is rasterised at, and every static obstacle (walls
/// included).
#[derive(Debug, Clone, PartialEq)]
pub struct World {
    /// Name, for reports.
    pub name: String,
    /// Extent.
    pub bounds: Bounds,
    /// Rasterisation resolution, m (default 0.05).
    pub resolution_m: f64,
    /// Static obstacles, walls included.
    pub obstacles: Vec<Shape>,
}
