//! The rasteriser: world shapes to an occupancy grid by exact cell-square intersection tests.
//!
//! A cell is occupied when an obstacle intersects its closed square (touching counts). Each test
//! is one of parry2d's exact intersection queries (`parry2d::query::intersection_test`) between
//! the cell, a `Cuboid`, and the shape: a `Cuboid` for a rectangle, a `Ball` for a circle, and
//! for a polygon each `Triangle` of its ear-clipping triangulation (separating-axis tests, so
//! concave polygons are exact too). Not centre sampling.
//!
//! parry2d computes in `f32`. To keep that precise far from the origin, every query is posed in
//! the frame of the cell's centre (offsets are formed in `f64` first), and the cell square is
//! widened by [`TOUCH_TOLERANCE_M`] so that shapes touching a cell within rounding are counted
//! as touching it, never missed.

use antnav_grid::{CellState, GridOrigin, OccupancyGrid};
use nalgebra::Point2;
use parry2d::math::{Pose, Rotation, Vector as PVec2};
use parry2d::query::intersection_test;
use parry2d::shape::{Ball, Cuboid, Shape as ParryShape, Triangle};

use crate::{Bounds, Shape, World, WorldError};

/// How far (m) a shape may lie from a cell's square and still count as touching it. It covers
/// parry2d's `f32` rounding for shapes up to tens of metres; 10 µm is far below any grid
/// resolution in use.
pub const TOUCH_TOLERANCE_M: f64 = 1e-5;

/// Whether a shape that only touches a cell's square (meets its boundary without entering it)
/// occupies the cell.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Contact {
    /// The cell's square is closed: touching occupies the cell (up to [`TOUCH_TOLERANCE_M`]).
    /// Conservative; this is what [`rasterise`] and [`World::planning_grid`] use.
    #[default]
    Closed,
    /// The cell's square is open: a shape must enter it by more than [`TOUCH_TOLERANCE_M`].
    /// Grid-aligned shapes (block and map worlds rasterised at their own cell size or a divisor
    /// of it) then give back exactly their cells instead of one more ring.
    Open,
}

/// One convex part of an obstacle, in parry2d form, placed by `reference_m`.
pub(crate) struct Part {
    /// World position of the part's local origin.
    pub(crate) reference_m: Point2<f64>,
    /// Rotation of the local frame.
    pub(crate) yaw_rad: f64,
    /// The part in its local frame.
    pub(crate) shape: Box<dyn ParryShape>,
    /// World bounding box.
    pub(crate) aabb: Bounds,
}

/// The parts whose union is `shape`.
pub(crate) fn parts_of(shape: &Shape) -> Result<Vec<Part>, String> {
    shape.validate()?;
    Ok(match shape {
        Shape::Rectangle {
            centre_m,
            half_extents_m,
            yaw_rad,
        } => vec![Part {
            reference_m: *centre_m,
            yaw_rad: *yaw_rad,
            shape: Box::new(Cuboid::new(PVec2::new(
                half_extents_m.x as f32,
                half_extents_m.y as f32,
            ))),
            aabb: shape.aabb(),
        }],
        Shape::Circle { centre_m, radius_m } => vec![Part {
            reference_m: *centre_m,
            yaw_rad: 0.0,
            shape: Box::new(Ball::new(*radius_m as f32)),
            aabb: shape.aabb(),
        }],
        Shape::Polygon { vertices_m } => {
            let t = crate::polygon::triangulate(vertices_m)?;
            let r = t.reference_m;
            let vs = t.mesh.vertices();
            t.mesh
                .indices()
                .iter()
                .map(|&[a, b, c]| {
                    let (a, b, c) = (vs[a as usize], vs[b as usize], vs[c as usize]);
                    // parry's triangle-cuboid separating-axis test takes edge normals as
                    // outward, which holds for counter-clockwise triangles only.
                    let ccw = (b - a).perp_dot(c - a) >= 0.0;
                    let tri = if ccw {
                        Triangle::new(a, b, c)
                    } else {
                        Triangle::new(a, c, b)
                    };
                    let world = |p: PVec2| Point2::new(r.x + f64::from(p.x), r.y + f64::from(p.y));
                    let mut aabb = Bounds {
                        min_m: world(a),
                        max_m: world(a),
                    };
                    for p in [b, c] {
                        aabb = aabb.union(&Bounds {
                            min_m: world(p),
                            max_m: world(p),
                        });
                    }
                    Part {
                        reference_m: r,
                        yaw_rad: 0.0,
                        shape: Box::new(tri),
                        aabb,
                    }
                })
                .collect()
        }
    })
}

/// The number of cells along an extent: whole cells, plus one partial cell when the extent is
/// not a whole multiple of the resolution (a remainder below 1e-9 of a cell is rounding).
fn cells_along(extent_m: f64, resolution_m: f64) -> usize {
    let n = extent_m / resolution_m;
    let rounded = n.round();
    if (n - rounded).abs() <= 1e-9 * rounded.max(1.0) {
        rounded as usize
    } else {
        n.ceil() as usize
    }
}

/// Rasterises `world` at `resolution_m`: a cell is [`CellState::Occupied`] when an obstacle
/// intersects its closed square (exact parry2d tests, see the module docs), else free.
/// Same as [`rasterise_with`] and [`Contact::Closed`].
pub fn rasterise(world: &World, resolution_m: f64) -> Result<OccupancyGrid, WorldError> {
    rasterise_with(world, resolution_m, Contact::Closed)
}

/// Rasterises `world` at `resolution_m`, with `contact` saying whether touching a cell's
/// square occupies it.
///
/// The grid's cell (0, 0) has its lower-left corner at `world.bounds.min_m`; it has
/// `ceil(width / resolution)` columns and `ceil(height / resolution)` rows, so only cells that
/// overlap the bounds exist, and obstacle parts outside the bounds are clipped. Candidate cells
/// are those of each shape part's bounding box.
pub fn rasterise_with(
    world: &World,
    resolution_m: f64,
    contact: Contact,
) -> Result<OccupancyGrid, WorldError> {
    if !(resolution_m.is_finite() && resolution_m > 0.0) {
        return Err(WorldError::BadLength {
            what: "resolution",
            value_m: resolution_m,
        });
    }
    world.bounds.validate()?;
    let width = cells_along(world.bounds.width_m(), resolution_m);
    let height = cells_along(world.bounds.height_m(), resolution_m);
    let origin = GridOrigin {
        x_m: world.bounds.min_m.x,
        y_m: world.bounds.min_m.y,
        yaw_rad: 0.0,
    };
    let mut cells = vec![CellState::Free; width * height];
    let half_cell = match contact {
        Contact::Closed => resolution_m / 2.0 + TOUCH_TOLERANCE_M,
        Contact::Open => resolution_m / 2.0 - TOUCH_TOLERANCE_M,
    };
    if half_cell <= 0.0 {
        return Err(WorldError::BadLength {
            what: "resolution",
            value_m: resolution_m,
        });
    }
    let cell = Cuboid::new(PVec2::new(half_cell as f32, half_cell as f32));

    for (index, obstacle) in world.obstacles.iter().enumerate() {
        let parts =
            parts_of(obstacle).map_err(|message| WorldError::Obstacle { index, message })?;
        for part in &parts {
            let Some((x0, x1)) = cell_range(
                part.aabb.min_m.x - origin.x_m,
                part.aabb.max_m.x - origin.x_m,
                resolution_m,
                width,
            ) else {
                continue;
            };
            let Some((y0, y1)) = cell_range(
                part.aabb.min_m.y - origin.y_m,
                part.aabb.max_m.y - origin.y_m,
                resolution_m,
                height,
            ) else {
                continue;
            };
            let rotation = Rotation::new(part.yaw_rad as f32);
            for y in y0..=y1 {
                let cy_m = origin.y_m + (y as f64 + 0.5) * resolution_m;
                for x in x0..=x1 {
                    let i = y * width + x;
                    if cells[i] == CellState::Occupied {
                        continue;
                    }
                    let cx_m = origin.x_m + (x as f64 + 0.5) * resolution_m;
                    // The part's pose in the frame of the cell's centre.
                    let cell_from_part = Pose::from_parts(
                        PVec2::new(
                            (part.reference_m.x - cx_m) as f32,
                            (part.reference_m.y - cy_m) as f32,
                        ),
                        rotation,
                    );
                    let hit =
                        intersection_test(&Pose::IDENTITY, &cell, &cell_from_part, &*part.shape)
                            .map_err(|_| WorldError::Obstacle {
                                index,
                                message: "parry2d has no intersection test for this shape"
                                    .to_owned(),
                            })?;
                    if hit.intersecting {
                        cells[i] = CellState::Occupied;
                    }
                }
            }
        }
    }
    Ok(OccupancyGrid::from_cells(width, height, resolution_m, cells)?.with_origin(origin))
}

/// The inclusive range of cell indices (of `n`) whose closed intervals `[k r, (k + 1) r]` come
/// within [`TOUCH_TOLERANCE_M`] of `[lo_m, hi_m]` (grid-frame coordinates), or `None`.
fn cell_range(lo_m: f64, hi_m: f64, resolution_m: f64, n: usize) -> Option<(usize, usize)> {
    let lo = ((lo_m - 2.0 * TOUCH_TOLERANCE_M) / resolution_m).floor();
    let hi = ((hi_m + 2.0 * TOUCH_TOLERANCE_M) / resolution_m).floor();
    if !(lo.is_finite() && hi.is_finite()) || hi < 0.0 || lo > (n - 1) as f64 {
        return None;
    }
    Some((lo.max(0.0) as usize, hi.min((n - 1) as f64) as usize))
}

impl World {
    /// [`rasterise`] at the world's own `resolution_m`.
    pub fn rasterise(&self) -> Result<OccupancyGrid, WorldError> {
        rasterise(self, self.resolution_m)
    }

    /// The grid a planner for a round robot of `robot_radius_m` searches: the world rasterised
    /// at its resolution, then every cell within `robot_radius_m` of an occupied cell marked
    /// occupied (`antnav_grid::inflate::inflate`).
    pub fn planning_grid(&self, robot_radius_m: f64) -> Result<OccupancyGrid, WorldError> {
        if !(robot_radius_m.is_finite() && robot_radius_m >= 0.0) {
            return Err(WorldError::BadLength {
                what: "robot radius",
                value_m: robot_radius_m,
            });
        }
        let grid = self.rasterise()?;
        Ok(antnav_grid::inflate::inflate(&grid, robot_radius_m)?)
    }
}
