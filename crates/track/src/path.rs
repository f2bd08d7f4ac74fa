//! The path to follow: a polyline in the world frame with its cumulative arc length, and the
//! windowed closest-point search that tracks the robot's progress along it.

use nalgebra::{Point2, Vector2};

use crate::TrackError;

/// Extra distance, m, beyond twice the best distance found so far, at which the closest-point
/// search stops walking along the path: where the path has turned away from the robot by this
/// much, a later return (a loop) is not taken as progress.
pub const LOOP_MARGIN_M: f64 = 0.1;

/// A polyline in the world frame, m, with the arc length at each vertex.
#[derive(Debug, Clone, PartialEq)]
pub struct TrackPath {
    points_world_m: Vec<Point2<f64>>,
    cumulative_m: Vec<f64>,
}

/// The closest point of a path to a position, found by [`TrackPath::project`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathProjection {
    /// Arc length of the closest point from the path start, m.
    pub s_m: f64,
    /// The closest point, world frame, m.
    pub point_world_m: Point2<f64>,
    /// Its distance from the position, m.
    pub distance_m: f64,
}

impl TrackPath {
    /// A path through `points_world_m`. Consecutive repeated points are dropped; a single point
    /// is a path of length zero.
    pub fn new(points_world_m: Vec<Point2<f64>>) -> Result<Self, TrackError> {
        if points_world_m.is_empty() {
            return Err(TrackError::EmptyPath);
        }
        if let Some(index) = points_world_m
            .iter()
            .position(|p| !(p.x.is_finite() && p.y.is_finite()))
        {
            return Err(TrackError::NonFinitePoint { index });
        }
        let mut points: Vec<Point2<f64>> = Vec::with_capacity(points_world_m.len());
        let mut cumulative_m = Vec::with_capacity(points_world_m.len());
        for p in points_world_m {
            match points.last() {
                None => cumulative_m.push(0.0),
                Some(last) => {
                    let step_m = (p - last).norm();
                    if step_m == 0.0 {
                        continue;
                    }
                    let s_m = cumulative_m.last().copied().unwrap_or(0.0) + step_m;
                    cumulative_m.push(s_m);
                }
            }
            points.push(p);
        }
        Ok(Self {
            points_world_m: points,
            cumulative_m,
        })
    }

    /// The vertices, world frame, m (repeated consecutive points removed).
    pub fn points(&self) -> &[Point2<f64>] {
        &self.points_world_m
    }

    /// Arc length from the start to each vertex, m.
    pub fn cumulative_m(&self) -> &[f64] {
        &self.cumulative_m
    }

    /// Total length, m.
    pub fn length_m(&self) -> f64 {
        self.cumulative_m.last().copied().unwrap_or(0.0)
    }

    /// The last vertex.
    pub fn end(&self) -> Point2<f64> {
        self.points_world_m[self.points_world_m.len() - 1]
    }

    /// Index `i` of the segment `points[i]..points[i + 1]` that holds arc length `s_m`
    /// (clamped to the path; 0 for a single-point path).
    fn segment_at(&self, s_m: f64) -> usize {
        let segments = self.points_world_m.len().saturating_sub(1);
        if segments == 0 {
            return 0;
        }
        // First vertex with cumulative > s, minus one.
        let upper = self.cumulative_m.partition_point(|&c| c <= s_m);
        upper.saturating_sub(1).min(segments - 1)
    }

    /// The point at arc length `s_m`, interpolated on its segment; `s_m` is clamped to
    /// `[0, length_m]` (NaN reads as 0).
    pub fn point_at(&self, s_m: f64) -> Point2<f64> {
        let s_m = if s_m.is_nan() {
            0.0
        } else {
            s_m.clamp(0.0, self.length_m())
        };
        if self.points_world_m.len() == 1 {
            return self.points_world_m[0];
        }
        let i = self.segment_at(s_m);
        let a = self.points_world_m[i];
        let b = self.points_world_m[i + 1];
        let span_m = self.cumulative_m[i + 1] - self.cumulative_m[i];
        let t = ((s_m - self.cumulative_m[i]) / span_m).clamp(0.0, 1.0);
        a + (b - a) * t
    }

    /// Unit direction of the segment holding arc length `s_m`; `None` for a single-point path.
    pub fn direction_at(&self, s_m: f64) -> Option<Vector2<f64>> {
        if self.points_world_m.len() < 2 {
            return None;
        }
        let i = self.segment_at(s_m.clamp(0.0, self.length_m()));
        (self.points_world_m[i + 1] - self.points_world_m[i]).try_normalize(0.0)
    }

    /// The closest point to `position_world_m` with arc length in
    /// `[from_s_m, from_s_m + window_m]`.
    ///
    /// The search walks forward from `from_s_m` and ends early once a segment is farther from
    /// the position than `2·best + LOOP_MARGIN_M`: a path that loops back near the robot
    /// later on is not mistaken for progress. Ties go to the earlier point.
    pub fn project(
        &self,
        position_world_m: &Point2<f64>,
        from_s_m: f64,
        window_m: f64,
    ) -> PathProjection {
        let length_m = self.length_m();
        let from_s_m = if from_s_m.is_nan() {
            0.0
        } else {
            from_s_m.clamp(0.0, length_m)
        };
        let to_s_m = (from_s_m + window_m.max(0.0)).min(length_m);
        let start = self.point_at(from_s_m);
        let mut best = PathProjection {
            s_m: from_s_m,
            point_world_m: start,
            distance_m: (position_world_m - start).norm(),
        };
        if self.points_world_m.len() < 2 {
            return best;
        }
        let mut i = self.segment_at(from_s_m);
        while i + 1 < self.points_world_m.len() && self.cumulative_m[i] <= to_s_m {
            let a = self.points_world_m[i];
            let s_a = self.cumulative_m[i];
            let span_m = self.cumulative_m[i + 1] - s_a;
            let u = (self.points_world_m[i + 1] - a) / span_m;
            let t_lo = (from_s_m - s_a).max(0.0);
            let t_hi = (to_s_m - s_a).min(span_m);
            let t = (position_world_m - a).dot(&u).clamp(t_lo, t_hi.max(t_lo));
            let point = a + u * t;
            let distance_m = (position_world_m - point).norm();
            if distance_m < best.distance_m {
                best = PathProjection {
                    s_m: s_a + t,
                    point_world_m: point,
                    distance_m,
                };
            } else if distance_m > 2.0 * best.distance_m + LOOP_MARGIN_M {
                break;
            }
            i += 1;
        }
        best
    }
}
