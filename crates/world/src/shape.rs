//! Obstacle shapes and the world that holds them.

use nalgebra::{Point2, Vector2};

use crate::WorldError;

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

/// The default rasterisation resolution of a world, m.
pub const DEFAULT_RESOLUTION_M: f64 = 0.05;

impl Shape {
    /// An axis-aligned rectangle from its lower-left and upper-right corners.
    pub fn axis_aligned_box(min_m: Point2<f64>, max_m: Point2<f64>) -> Self {
        Shape::Rectangle {
            centre_m: nalgebra::center(&min_m, &max_m),
            half_extents_m: (max_m - min_m) / 2.0,
            yaw_rad: 0.0,
        }
    }

    /// The axis-aligned bounding box of the shape.
    pub fn aabb(&self) -> Bounds {
        match self {
            Shape::Rectangle {
                centre_m,
                half_extents_m,
                yaw_rad,
            } => {
                let (s, c) = yaw_rad.sin_cos();
                let ex = (c * half_extents_m.x).abs() + (s * half_extents_m.y).abs();
                let ey = (s * half_extents_m.x).abs() + (c * half_extents_m.y).abs();
                let e = Vector2::new(ex, ey);
                Bounds {
                    min_m: centre_m - e,
                    max_m: centre_m + e,
                }
            }
            Shape::Circle { centre_m, radius_m } => {
                let e = Vector2::new(*radius_m, *radius_m);
                Bounds {
                    min_m: centre_m - e,
                    max_m: centre_m + e,
                }
            }
            Shape::Polygon { vertices_m } => {
                let mut min_m = Point2::new(f64::INFINITY, f64::INFINITY);
                let mut max_m = Point2::new(f64::NEG_INFINITY, f64::NEG_INFINITY);
                for v in vertices_m {
                    min_m = Point2::new(min_m.x.min(v.x), min_m.y.min(v.y));
                    max_m = Point2::new(max_m.x.max(v.x), max_m.y.max(v.y));
                }
                Bounds { min_m, max_m }
            }
        }
    }

    /// Checks the shape: finite numbers, positive sizes and radii, and polygons simple
    /// (at least 3 vertices, non-zero area, no self-touching or crossing edges).
    pub fn validate(&self) -> Result<(), String> {
        let finite = |p: &Point2<f64>| p.x.is_finite() && p.y.is_finite();
        match self {
            Shape::Rectangle {
                centre_m,
                half_extents_m,
                yaw_rad,
            } => {
                if !finite(centre_m) {
                    return Err("rectangle centre is not finite".to_owned());
                }
                if !(half_extents_m.x.is_finite()
                    && half_extents_m.y.is_finite()
                    && half_extents_m.x > 0.0
                    && half_extents_m.y > 0.0)
                {
                    return Err(format!(
                        "rectangle half extents must be positive, found [{}, {}]",
                        half_extents_m.x, half_extents_m.y
                    ));
                }
                if !yaw_rad.is_finite() {
                    return Err("rectangle yaw is not finite".to_owned());
                }
                Ok(())
            }
            Shape::Circle { centre_m, radius_m } => {
                if !finite(centre_m) {
                    return Err("circle centre is not finite".to_owned());
                }
                if !(radius_m.is_finite() && *radius_m > 0.0) {
                    return Err(format!("circle radius must be positive, found {radius_m}"));
                }
                Ok(())
            }
            Shape::Polygon { vertices_m } => crate::polygon::check_simple(vertices_m),
        }
    }

    /// Convex pieces whose union is the shape, each a counter-clockwise vertex list in the
    /// world frame: the rectangle's four corners, or a concave polygon split into convex parts
    /// (ear-clipping triangulation merged by Hertel–Mehlhorn). `None` for a circle, which is
    /// convex but not a polygon. Simulators can make one convex collider per piece.
    pub fn convex_pieces(&self) -> Option<Result<Vec<Vec<Point2<f64>>>, String>> {
        match self {
            Shape::Rectangle {
                centre_m,
                half_extents_m,
                yaw_rad,
            } => {
                let rotation = nalgebra::Rotation2::new(*yaw_rad);
                let corners = [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)]
                    .map(|(sx, sy)| {
                        centre_m
                            + rotation * Vector2::new(sx * half_extents_m.x, sy * half_extents_m.y)
                    })
                    .to_vec();
                Some(Ok(vec![corners]))
            }
            Shape::Circle { .. } => None,
            Shape::Polygon { vertices_m } => Some(crate::polygon::convex_pieces(vertices_m)),
        }
    }
}

impl Bounds {
    /// Bounds from two corners; `min_m` must be below and left of `max_m`.
    pub fn new(min_m: Point2<f64>, max_m: Point2<f64>) -> Result<Self, WorldError> {
        let b = Bounds { min_m, max_m };
        b.validate()?;
        Ok(b)
    }

    /// Width along x, m.
    pub fn width_m(&self) -> f64 {
        self.max_m.x - self.min_m.x
    }

    /// Height along y, m.
    pub fn height_m(&self) -> f64 {
        self.max_m.y - self.min_m.y
    }

    /// The smallest bounds holding both.
    pub fn union(&self, other: &Bounds) -> Bounds {
        Bounds {
            min_m: Point2::new(
                self.min_m.x.min(other.min_m.x),
                self.min_m.y.min(other.min_m.y),
            ),
            max_m: Point2::new(
                self.max_m.x.max(other.max_m.x),
                self.max_m.y.max(other.max_m.y),
            ),
        }
    }

    /// True when the closed box holds `p`.
    pub fn contains(&self, p: Point2<f64>) -> bool {
        p.x >= self.min_m.x && p.x <= self.max_m.x && p.y >= self.min_m.y && p.y <= self.max_m.y
    }

    /// Checks that the corners are finite and `min_m < max_m` on both axes.
    pub fn validate(&self) -> Result<(), WorldError> {
        let all_finite = [self.min_m.x, self.min_m.y, self.max_m.x, self.max_m.y]
            .iter()
            .all(|v| v.is_finite());
        if !all_finite {
            return Err(WorldError::Bounds {
                message: "corners must be finite".to_owned(),
            });
        }
        if !(self.min_m.x < self.max_m.x && self.min_m.y < self.max_m.y) {
            return Err(WorldError::Bounds {
                message: format!(
                    "min_m [{}, {}] must be below and left of max_m [{}, {}]",
                    self.min_m.x, self.min_m.y, self.max_m.x, self.max_m.y
                ),
            });
        }
        Ok(())
    }
}

impl World {
    /// Checks bounds, resolution and every obstacle (see [`Shape::validate`]).
    pub fn validate(&self) -> Result<(), WorldError> {
        self.bounds.validate()?;
        if !(self.resolution_m.is_finite() && self.resolution_m > 0.0) {
            return Err(WorldError::BadLength {
                what: "resolution",
                value_m: self.resolution_m,
            });
        }
        for (index, shape) in self.obstacles.iter().enumerate() {
            shape
                .validate()
                .map_err(|message| WorldError::Obstacle { index, message })?;
        }
        Ok(())
    }

    /// The four walls that enclose `bounds` from the inside, each `thickness_m` thick: bottom
    /// and top across the full width, left and right between them (the pieces do not
    /// overlap).
    pub fn boundary_walls(bounds: &Bounds, thickness_m: f64) -> [Shape; 4] {
        let (lo, hi, t) = (bounds.min_m, bounds.max_m, thickness_m);
        [
            Shape::axis_aligned_box(lo, Point2::new(hi.x, lo.y + t)),
            Shape::axis_aligned_box(Point2::new(lo.x, hi.y - t), hi),
            Shape::axis_aligned_box(Point2::new(lo.x, lo.y + t), Point2::new(lo.x + t, hi.y - t)),
            Shape::axis_aligned_box(Point2::new(hi.x - t, lo.y + t), Point2::new(hi.x, hi.y - t)),
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rotated_rectangle_aabb_is_exact() {
        let r = Shape::Rectangle {
            centre_m: Point2::new(1.0, 2.0),
            half_extents_m: Vector2::new(2.0, 1.0),
            yaw_rad: std::f64::consts::FRAC_PI_2,
        };
        let b = r.aabb();
        assert!((b.min_m - Point2::new(0.0, 0.0)).norm() < 1e-12);
        assert!((b.max_m - Point2::new(2.0, 4.0)).norm() < 1e-12);
    }

    #[test]
    fn boundary_walls_tile_the_frame() {
        let b = Bounds::new(Point2::new(0.0, 0.0), Point2::new(4.0, 3.0)).unwrap();
        let walls = World::boundary_walls(&b, 0.1);
        let area: f64 = walls
            .iter()
            .map(|w| {
                let a = w.aabb();
                a.width_m() * a.height_m()
            })
            .sum();
        // 4 x 3 minus the 3.8 x 2.8 interior.
        assert!((area - (12.0 - 3.8 * 2.8)).abs() < 1e-12, "{area}");
    }

    #[test]
    fn inverted_bounds_are_rejected() {
        assert!(Bounds::new(Point2::new(1.0, 0.0), Point2::new(0.0, 1.0)).is_err());
        assert!(Bounds::new(Point2::new(0.0, 0.0), Point2::new(f64::NAN, 1.0)).is_err());
    }

    #[test]
    fn bad_shapes_are_rejected() {
        let c = Shape::Circle {
            centre_m: Point2::origin(),
            radius_m: -1.0,
        };
        assert!(c.validate().unwrap_err().contains("positive"));
        let r = Shape::Rectangle {
            centre_m: Point2::origin(),
            half_extents_m: Vector2::new(0.0, 1.0),
            yaw_rad: 0.0,
        };
        assert!(r.validate().is_err());
    }
}
