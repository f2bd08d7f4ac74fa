//! Analytic geometry in f64, written independently of the rasteriser, to check it against.

#![allow(dead_code)] // each test file uses a part

use antnav_grid::{GridCoord, OccupancyGrid};
use antnav_world::Shape;
use nalgebra::{Point2, Vector2};

/// A cell's closed square: centre and half side.
#[derive(Debug, Clone, Copy)]
pub struct Square {
    pub centre: Point2<f64>,
    pub half: f64,
}

impl Square {
    pub fn of(grid: &OccupancyGrid, c: GridCoord) -> Square {
        let [x, y] = grid.world_from_cell(c);
        Square {
            centre: Point2::new(x, y),
            half: grid.resolution_m() / 2.0,
        }
    }

    pub fn corners(&self) -> [Point2<f64>; 4] {
        let (c, h) = (self.centre, self.half);
        [
            Point2::new(c.x - h, c.y - h),
            Point2::new(c.x + h, c.y - h),
            Point2::new(c.x + h, c.y + h),
            Point2::new(c.x - h, c.y + h),
        ]
    }

    pub fn contains(&self, p: Point2<f64>) -> bool {
        (p.x - self.centre.x).abs() <= self.half && (p.y - self.centre.y).abs() <= self.half
    }

    /// Euclidean distance from `p` to the square (0 inside).
    pub fn distance_to(&self, p: Point2<f64>) -> f64 {
        let dx = ((p.x - self.centre.x).abs() - self.half).max(0.0);
        let dy = ((p.y - self.centre.y).abs() - self.half).max(0.0);
        dx.hypot(dy)
    }
}

/// The rectangle's corners, counter-clockwise.
pub fn rectangle_corners(
    centre: Point2<f64>,
    half: Vector2<f64>,
    yaw_rad: f64,
) -> Vec<Point2<f64>> {
    let (s, c) = yaw_rad.sin_cos();
    [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)]
        .iter()
        .map(|&(sx, sy)| {
            let (lx, ly) = (sx * half.x, sy * half.y);
            Point2::new(centre.x + c * lx - s * ly, centre.y + s * lx + c * ly)
        })
        .collect()
}

/// Separating-axis test between a square and a rotated rectangle: the largest gap between the
/// two projections over the four candidate axes (the square's x and y, the rectangle's two
/// axes). Positive: separated along that axis; <= 0: the closed shapes overlap.
pub fn sat_gap_square_rectangle(
    sq: &Square,
    centre: Point2<f64>,
    half: Vector2<f64>,
    yaw_rad: f64,
) -> f64 {
    let rect = rectangle_corners(centre, half, yaw_rad);
    let square = sq.corners();
    let (s, c) = yaw_rad.sin_cos();
    let axes = [
        Vector2::new(1.0, 0.0),
        Vector2::new(0.0, 1.0),
        Vector2::new(c, s),
        Vector2::new(-s, c),
    ];
    axes.iter()
        .map(|a| {
            let proj = |pts: &[Point2<f64>]| {
                let vals: Vec<f64> = pts.iter().map(|p| p.coords.dot(a)).collect();
                let lo = vals.iter().cloned().fold(f64::INFINITY, f64::min);
                let hi = vals.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
                (lo, hi)
            };
            let (a0, a1) = proj(&square);
            let (b0, b1) = proj(&rect);
            (b0 - a1).max(a0 - b1)
        })
        .fold(f64::NEG_INFINITY, f64::max)
}

fn cross(o: Point2<f64>, a: Point2<f64>, b: Point2<f64>) -> f64 {
    (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x)
}

/// Distance from `p` to segment `a b`.
pub fn point_segment_distance(p: Point2<f64>, a: Point2<f64>, b: Point2<f64>) -> f64 {
    let ab = b - a;
    let t = ((p - a).dot(&ab) / ab.norm_squared()).clamp(0.0, 1.0);
    (p - (a + ab * t)).norm()
}

/// True when the closed segments meet.
pub fn segments_meet(p1: Point2<f64>, p2: Point2<f64>, q1: Point2<f64>, q2: Point2<f64>) -> bool {
    let d1 = cross(q1, q2, p1);
    let d2 = cross(q1, q2, p2);
    let d3 = cross(p1, p2, q1);
    let d4 = cross(p1, p2, q2);
    if d1 * d2 < 0.0 && d3 * d4 < 0.0 {
        return true;
    }
    let on = |a: Point2<f64>, b: Point2<f64>, p: Point2<f64>| {
        cross(a, b, p) == 0.0
            && p.x >= a.x.min(b.x)
            && p.x <= a.x.max(b.x)
            && p.y >= a.y.min(b.y)
            && p.y <= a.y.max(b.y)
    };
    on(q1, q2, p1) || on(q1, q2, p2) || on(p1, p2, q1) || on(p1, p2, q2)
}

/// Even-odd point-in-polygon test (interior; boundary points may go either way).
pub fn point_in_polygon(p: Point2<f64>, poly: &[Point2<f64>]) -> bool {
    let n = poly.len();
    let mut inside = false;
    let mut j = n - 1;
    for i in 0..n {
        let (a, b) = (poly[i], poly[j]);
        if (a.y > p.y) != (b.y > p.y) && p.x < (b.x - a.x) * (p.y - a.y) / (b.y - a.y) + a.x {
            inside = !inside;
        }
        j = i;
    }
    inside
}

/// Distance from `p` to a simple polygon's closed region (0 inside).
pub fn point_polygon_distance(p: Point2<f64>, poly: &[Point2<f64>]) -> f64 {
    if point_in_polygon(p, poly) {
        return 0.0;
    }
    let n = poly.len();
    (0..n)
        .map(|i| point_segment_distance(p, poly[i], poly[(i + 1) % n]))
        .fold(f64::INFINITY, f64::min)
}

/// Distance between a square and a simple polygon's closed region: 0 when they intersect
/// (an edge of one meets an edge of the other, or one lies inside the other), else the least
/// distance between their boundaries.
pub fn square_polygon_gap(sq: &Square, poly: &[Point2<f64>]) -> f64 {
    let sc = sq.corners();
    let n = poly.len();
    for i in 0..n {
        let (a, b) = (poly[i], poly[(i + 1) % n]);
        for k in 0..4 {
            if segments_meet(a, b, sc[k], sc[(k + 1) % 4]) {
                return 0.0;
            }
        }
    }
    if sq.contains(poly[0]) || point_in_polygon(sq.centre, poly) {
        return 0.0;
    }
    let mut d = f64::INFINITY;
    for i in 0..n {
        let (a, b) = (poly[i], poly[(i + 1) % n]);
        for k in 0..4 {
            let (c, e) = (sc[k], sc[(k + 1) % 4]);
            d = d
                .min(point_segment_distance(a, c, e))
                .min(point_segment_distance(b, c, e))
                .min(point_segment_distance(c, a, b))
                .min(point_segment_distance(e, a, b));
        }
    }
    d
}

/// Distance between a cell's square and a shape's closed region (0 when they intersect). When
/// the square is clear of the shape's bounding box, the distance to that box is returned
/// instead: a lower bound, which is all the checks need and is much quicker.
pub fn square_shape_gap(sq: &Square, shape: &Shape) -> f64 {
    let (lo, hi) = match shape {
        Shape::Circle { centre_m, radius_m } => (
            Point2::new(centre_m.x - radius_m, centre_m.y - radius_m),
            Point2::new(centre_m.x + radius_m, centre_m.y + radius_m),
        ),
        Shape::Rectangle {
            centre_m,
            half_extents_m,
            yaw_rad,
        } => bbox(&rectangle_corners(*centre_m, *half_extents_m, *yaw_rad)),
        Shape::Polygon { vertices_m } => bbox(vertices_m),
    };
    let dx = (lo.x - (sq.centre.x + sq.half)).max(sq.centre.x - sq.half - hi.x);
    let dy = (lo.y - (sq.centre.y + sq.half)).max(sq.centre.y - sq.half - hi.y);
    if dx > 0.0 || dy > 0.0 {
        return dx.max(0.0).hypot(dy.max(0.0));
    }
    match shape {
        Shape::Circle { centre_m, radius_m } => (sq.distance_to(*centre_m) - radius_m).max(0.0),
        Shape::Rectangle {
            centre_m,
            half_extents_m,
            yaw_rad,
        } => {
            if sat_gap_square_rectangle(sq, *centre_m, *half_extents_m, *yaw_rad) <= 0.0 {
                0.0
            } else {
                square_polygon_gap(sq, &rectangle_corners(*centre_m, *half_extents_m, *yaw_rad))
            }
        }
        Shape::Polygon { vertices_m } => square_polygon_gap(sq, vertices_m),
    }
}

/// Distance from a point to a shape's closed region (0 inside).
pub fn point_shape_distance(p: Point2<f64>, shape: &Shape) -> f64 {
    match shape {
        Shape::Circle { centre_m, radius_m } => ((p - centre_m).norm() - radius_m).max(0.0),
        Shape::Rectangle {
            centre_m,
            half_extents_m,
            yaw_rad,
        } => {
            let (s, c) = yaw_rad.sin_cos();
            let d = p - centre_m;
            let (lx, ly) = (c * d.x + s * d.y, -s * d.x + c * d.y);
            let dx = (lx.abs() - half_extents_m.x).max(0.0);
            let dy = (ly.abs() - half_extents_m.y).max(0.0);
            dx.hypot(dy)
        }
        Shape::Polygon { vertices_m } => point_polygon_distance(p, vertices_m),
    }
}

fn bbox(points: &[Point2<f64>]) -> (Point2<f64>, Point2<f64>) {
    let mut lo = points[0];
    let mut hi = points[0];
    for p in points {
        lo = Point2::new(lo.x.min(p.x), lo.y.min(p.y));
        hi = Point2::new(hi.x.max(p.x), hi.y.max(p.y));
    }
    (lo, hi)
}
