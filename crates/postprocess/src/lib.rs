//! Path post-processing after any planner: line-of-sight shortcut (string pulling), a
//! collision-free smoother (Nav2's simple smoother), and the quality figures of a world polyline.
//!
//! A planner's grid path runs cell to cell on the *inflated* planning grid, where every free cell
//! is a safe position for the robot's centre. [`post_process`] turns it into a world polyline in
//! metres (the grid's world frame, [`OccupancyGrid::world_from_cell`]) for the tracker:
//!
//! - [`PostProcess::Off`]: the cell centres of the path, unchanged.
//! - [`PostProcess::Shortcut`]: [`shortcut`], the greedy farthest-visible string pulling; its
//!   vertices are a subset of the path's cells, start and goal kept exactly.
//! - [`PostProcess::Smooth`]: the shortcut, densified, then [`smooth`]ed with Nav2's simple
//!   smoother, every segment of the result checked against the grid.
//!
//! Every figure is reported before and after by [`polyline_quality`] (length, turns, total
//! heading change, minimum clearance from the raw grid's distance field). The paper (Li, Wei &
//! Wu 2025) plans on the grid only and names curve optimisation with cubic B-splines as future
//! work (Sec. 6.2). We take Nav2's simple smoother instead: it moves points of the polyline one
//! at a time, so each move can be checked against the grid and refused, while a spline leaves
//! its control polygon between the checked points. Nothing here changes a planner's result.
//!
//! Frames: world points are `[x, y]` in metres; the *grid frame* used inside is continuous cell
//! units, cell `(i, j)` being the square `[i, i + 1] × [j, j + 1]` (its centre at `i + ½, j + ½`).

use std::f64::consts::PI;

use antnav_grid::path::line_of_sight;
use antnav_grid::{DiagonalRule, DistanceField, GridCoord, OccupancyGrid};
use serde::{Deserialize, Serialize};

use antnav_math::wrap_angle_rad;
use antnav_params::ParamError;

/// What to do with a planner's grid path before the tracker follows it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum PostProcess {
    /// The path's cell centres as they are (the default).
    #[default]
    Off,
    /// Line-of-sight shortcut ([`shortcut`]).
    Shortcut,
    /// Shortcut, then densify and smooth ([`smooth`]).
    Smooth,
}

impl PostProcess {
    /// Every mode, in the order reports list them.
    pub const ALL: [PostProcess; 3] =
        [PostProcess::Off, PostProcess::Shortcut, PostProcess::Smooth];

    /// The name used on the command line, in scenario files and in reports.
    pub fn name(self) -> &'static str {
        match self {
            PostProcess::Off => "off",
            PostProcess::Shortcut => "shortcut",
            PostProcess::Smooth => "smooth",
        }
    }
}

impl std::fmt::Display for PostProcess {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for PostProcess {
    type Err = ParamError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        PostProcess::ALL
            .into_iter()
            .find(|m| m.name() == s)
            .ok_or_else(|| ParamError {
                name: "post_process",
                reason: format!("unknown mode `{s}` (expected off, shortcut or smooth)"),
            })
    }
}

/// Parameters of [`smooth`]. The defaults are Nav2's simple smoother's (docs.nav2.org,
/// "Simple Smoother": `w_data` 0.2, `w_smooth` 0.3, `tolerance` 1e-10, `max_its` 1000,
/// `do_refinement` true with `refinement_num` 2) and a densify step of one cell.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SmoothParams {
    /// Weight pulling each point back to the input (`w_data`), default 0.2.
    pub w_data: f64,
    /// Weight pulling each point to the middle of its neighbours (`w_smooth`), default 0.3.
    pub w_smooth: f64,
    /// A pass stops when the total coordinate change of one sweep, Σ (|Δx| + |Δy|) over the
    /// points, falls below this (`tolerance`), m. Default 1e-10.
    pub tolerance_m: f64,
    /// Sweeps per pass at most (`max_its`), default 1000.
    pub max_iterations: usize,
    /// Extra passes, each smoothing the previous pass's result as its new data term
    /// (`refinement_num` with `do_refinement`; 0 is `do_refinement: false`). Default 2.
    pub refinement_passes: usize,
    /// Longest segment after densifying the input, in cells of the grid (so that a corner is
    /// rounded over several points). Default 1.
    pub densify_step_cells: f64,
}

impl Default for SmoothParams {
    fn default() -> Self {
        Self {
            w_data: 0.2,
            w_smooth: 0.3,
            tolerance_m: 1e-10,
            max_iterations: 1000,
            refinement_passes: 2,
            densify_step_cells: 1.0,
        }
    }
}

/// The finest densify step [`SmoothParams::validate`] accepts, cells.
pub const MIN_DENSIFY_STEP_CELLS: f64 = 0.01;

impl SmoothParams {
    /// Checks every parameter; the error names the first bad one.
    ///
    /// The sweep is successive over-relaxation of the linear system
    /// `(w_data + 2 w_smooth) y_i − w_smooth (y_{i−1} + y_{i+1}) = w_data x_i` with relaxation
    /// factor `w_data + 2 w_smooth`, which converges for factors strictly between 0 and 2; so
    /// both weights must be finite and non-negative with `0 < w_data + 2 w_smooth < 2`.
    pub fn validate(&self) -> Result<(), ParamError> {
        for (name, value) in [("w_data", self.w_data), ("w_smooth", self.w_smooth)] {
            if !(value.is_finite() && value >= 0.0) {
                return Err(ParamError {
                    name,
                    reason: format!("{value} is not a finite non-negative weight"),
                });
            }
        }
        let relaxation = self.w_data + 2.0 * self.w_smooth;
        if !(relaxation > 0.0 && relaxation < 2.0) {
            return Err(ParamError {
                name: "w_smooth",
                reason: format!(
                    "w_data + 2 w_smooth = {relaxation} must lie strictly between 0 and 2 for \
                     the sweep to converge"
                ),
            });
        }
        if !(self.tolerance_m.is_finite() && self.tolerance_m >= 0.0) {
            return Err(ParamError {
                name: "tolerance_m",
                reason: format!("{} is not a finite non-negative length", self.tolerance_m),
            });
        }
        if self.max_iterations == 0 {
            return Err(ParamError {
                name: "max_iterations",
                reason: "must be at least 1 (to skip smoothing use the shortcut mode)".into(),
            });
        }
        if !(self.densify_step_cells.is_finite()
            && self.densify_step_cells >= MIN_DENSIFY_STEP_CELLS)
        {
            return Err(ParamError {
                name: "densify_step_cells",
                reason: format!(
                    "{} is not a finite step of at least {MIN_DENSIFY_STEP_CELLS} cells",
                    self.densify_step_cells
                ),
            });
        }
        Ok(())
    }
}

/// The turn threshold [`post_process`] reports with, rad: π/8 (22.5°), half the smallest
/// heading change a grid path can make (45°). Every heading change of a grid path exceeds it,
/// so [`polyline_quality`] counts the turns of an unsmoothed path as
/// [`antnav_grid::path::count_turns`] does; a smoothed bend counts once it turns by more than it.
pub const DEFAULT_TURN_THRESHOLD_RAD: f64 = PI / 8.0;

/// A vertex turning by at most this per cell of polyline around it (1°, rad per cell: a local
/// turning radius of more than 57 cells) counts as going straight in [`polyline_quality`], and
/// ends a run of small changes. It separates two bends that the smoother joined by a stretch
/// of slowly decaying tiny changes (a few tenths of a degree per cell on our maps), and ignores
/// rounding noise; a grid path's smallest change, 45° over at most √2 cells on either side, is
/// far above it. Per cell rather than per vertex, so that densifying a polyline more finely
/// does not turn a bend into a straight line.
pub const STRAIGHT_RAD_PER_CELL: f64 = PI / 180.0;

/// Length, turns and minimum clearance of a world polyline ([`polyline_quality`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PathQuality {
    /// Sum of the segment lengths, m (Eq. 18–19 for any polyline).
    pub length_m: f64,
    /// Turns by the rule of [`polyline_quality`] (`N_turn` of Eq. 24).
    pub turns: usize,
    /// `Σ |Δφ|` over the vertices, rad (Eq. 24's heading term).
    pub total_heading_change_rad: f64,
    /// The smallest clearance along the whole polyline, m (see [`polyline_quality`]);
    /// `f64::INFINITY` (JSON `null`) on a map without obstacles or for no points.
    pub min_clearance_m: f64,
}

/// A post-processed path and its quality before and after.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Processed {
    /// The mode that made it.
    pub mode: PostProcess,
    /// The polyline for the tracker, world frame, m; starts and ends at the centres of the
    /// path's first and last cells.
    pub points_world_m: Vec<[f64; 2]>,
    /// Quality of the input path's cell centres.
    pub before: PathQuality,
    /// Quality of `points_world_m`.
    pub after: PathQuality,
}

/// Post-processes a planner's grid path (`path`, start to goal) into a world polyline.
///
/// `grid`: the inflated planning grid the path was planned on (line-of-sight and collision
/// checks use it); `clearance`: the distance field of the raw (uninflated) grid, for
/// `min_clearance_m` (what the robot centre keeps from obstacles); it must have the grid's size
/// and resolution. `rule` is the diagonal rule the path was planned under (the shortcut's
/// line-of-sight test follows it). Turns are counted with [`DEFAULT_TURN_THRESHOLD_RAD`].
///
/// Errors: `InvalidParameter` naming `path` (empty, or a cell outside the grid), `clearance`
/// (size or resolution differs from the grid's), or the smoothing parameter at fault
/// ([`SmoothParams::validate`], checked in every mode).
pub fn post_process(
    path: &[GridCoord],
    grid: &OccupancyGrid,
    clearance: &DistanceField,
    rule: DiagonalRule,
    mode: PostProcess,
    params: &SmoothParams,
) -> Result<Processed, ParamError> {
    params.validate()?;
    if path.is_empty() {
        return Err(ParamError {
            name: "path",
            reason: "is empty".into(),
        });
    }
    if let Some(c) = path.iter().find(|c| !grid.contains_coord(**c)) {
        return Err(ParamError {
            name: "path",
            reason: format!(
                "cell ({}, {}) is outside the {}x{} grid",
                c.x,
                c.y,
                grid.width(),
                grid.height()
            ),
        });
    }
    if (clearance.width(), clearance.height()) != (grid.width(), grid.height())
        || clearance.resolution_m() != grid.resolution_m()
    {
        return Err(ParamError {
            name: "clearance",
            reason: format!(
                "distance field is {}x{} at {} m, the grid {}x{} at {} m",
                clearance.width(),
                clearance.height(),
                clearance.resolution_m(),
                grid.width(),
                grid.height(),
                grid.resolution_m()
            ),
        });
    }
    let centres = |cells: &[GridCoord]| -> Vec<[f64; 2]> {
        cells.iter().map(|&c| grid.world_from_cell(c)).collect()
    };
    let raw = centres(path);
    let points_world_m = match mode {
        PostProcess::Off => raw.clone(),
        PostProcess::Shortcut => centres(&shortcut(path, grid, rule)),
        PostProcess::Smooth => smooth(&centres(&shortcut(path, grid, rule)), grid, params),
    };
    let quality =
        |points: &[[f64; 2]]| polyline_quality(points, clearance, grid, DEFAULT_TURN_THRESHOLD_RAD);
    Ok(Processed {
        mode,
        before: quality(&raw),
        after: quality(&points_world_m),
        points_world_m,
    })
}

/// Greedy farthest-visible string pulling on a grid path (`path`, start to goal).
///
/// From each anchor (first the start) the next vertex is the farthest later cell of the path
/// that the anchor sees ([`line_of_sight`] under `rule`); that cell becomes the next anchor,
/// until the goal. The result is a subsequence of `path` that keeps its first and last cells
/// exactly; each of its segments has line of sight, so it crosses no blocked cell; by the
/// triangle inequality it is never longer than `path`. A step of `path` without line of sight
/// (not a valid path under `rule`) is kept as it is. Paths of up to two cells are returned
/// unchanged. Cost: O(n) line-of-sight tests per anchor for n cells.
pub fn shortcut(path: &[GridCoord], grid: &OccupancyGrid, rule: DiagonalRule) -> Vec<GridCoord> {
    if path.len() <= 2 {
        return path.to_vec();
    }
    let last = path.len() - 1;
    let mut out = vec![path[0]];
    let mut anchor = 0;
    while anchor < last {
        let next = (anchor + 2..=last)
            .rev()
            .find(|&j| line_of_sight(grid, path[anchor], path[j], rule))
            .unwrap_or(anchor + 1);
        out.push(path[next]);
        anchor = next;
    }
    out
}

/// Margin by which [`segment_is_free`] grows each cell's square, cells: rounding in the
/// world-to-grid conversion can then never let a segment slip through a blocked corner.
const SEGMENT_MARGIN_CELLS: f64 = 1e-9;

/// Continuous grid-frame coordinates (cell units) of a world point (the inverse of
/// [`OccupancyGrid::world_from_cell`] without the flooring of `cell_from_world`).
fn grid_from_world(grid: &OccupancyGrid, p_world_m: [f64; 2]) -> [f64; 2] {
    let o = grid.origin();
    let (dx, dy) = (p_world_m[0] - o.x_m, p_world_m[1] - o.y_m);
    let (s, c) = o.yaw_rad.sin_cos();
    let r = grid.resolution_m();
    [(c * dx + s * dy) / r, (-s * dx + c * dy) / r]
}

/// Whether the robot centre may move along the world segment from `a_world_m` to `b_world_m`
/// on `grid`: true when every cell whose closed square the segment meets is free, the squares
/// grown by 1e-9 cell against rounding (the `NoCornerCutting` reading of line of sight for any
/// two points; outside the grid counts as blocked, so a segment touching the grid's border is
/// not free). A segment through an exact cell corner needs
/// all four cells there free; one running along a cell edge needs the cells on both sides free.
/// Between two cell centres it agrees with [`line_of_sight`] under `NoCornerCutting`.
/// Non-finite points are not free. Cost: one look-up per cell met.
pub fn segment_is_free(grid: &OccupancyGrid, a_world_m: [f64; 2], b_world_m: [f64; 2]) -> bool {
    let p = grid_from_world(grid, a_world_m);
    let q = grid_from_world(grid, b_world_m);
    if !(p.iter().chain(&q).all(|v| v.is_finite())) {
        return false;
    }
    let e = SEGMENT_MARGIN_CELLS;
    let (dx, dy) = (q[0] - p[0], q[1] - p[1]);
    let (x_lo, x_hi) = (p[0].min(q[0]), p[0].max(q[0]));
    let (y_lo, y_hi) = (p[1].min(q[1]), p[1].max(q[1]));
    // A segment that meets a square outside the grid is blocked; so only segments within the
    // grid are traversed, and the loops below stay bounded by the grid's size.
    let (width, height) = (grid.width() as f64, grid.height() as f64);
    if x_lo - e <= 0.0 || y_lo - e <= 0.0 || x_hi + e >= width || y_hi + e >= height {
        return false;
    }
    // Columns c whose grown range [c − e, c + 1 + e] meets [x_lo, x_hi].
    let first_col = (x_lo - e).ceil() as i64 - 1;
    let last_col = (x_hi + e).floor() as i64;
    for col in first_col..=last_col {
        // The part of the segment inside the column's grown range, as parameters t in [0, 1].
        let (t0, t1) = if dx == 0.0 {
            (0.0, 1.0)
        } else {
            let ta = (col as f64 - e - p[0]) / dx;
            let tb = (col as f64 + 1.0 + e - p[0]) / dx;
            (ta.min(tb).max(0.0), ta.max(tb).min(1.0))
        };
        if t0 > t1 {
            continue;
        }
        let (ya, yb) = (p[1] + t0 * dy, p[1] + t1 * dy);
        let first_row = (ya.min(yb) - e).ceil() as i64 - 1;
        let last_row = (ya.max(yb) + e).floor() as i64;
        if !(first_row..=last_row).all(|row| grid.is_free_at(col, row)) {
            return false;
        }
    }
    true
}

/// `a + (b − a) s`.
fn lerp(a: [f64; 2], b: [f64; 2], s: f64) -> [f64; 2] {
    [a[0] + (b[0] - a[0]) * s, a[1] + (b[1] - a[1]) * s]
}

fn distance_m(a: [f64; 2], b: [f64; 2]) -> f64 {
    (b[0] - a[0]).hypot(b[1] - a[1])
}

/// The polyline with every segment split into equal pieces of at most `step_m` (but into no
/// more than `max_pieces`, and a segment of infinite or NaN length not at all); repeated
/// points are dropped, every input vertex is kept exactly.
fn densify(points: &[[f64; 2]], step_m: f64, max_pieces: usize) -> Vec<[f64; 2]> {
    let mut out: Vec<[f64; 2]> = points.first().copied().into_iter().collect();
    for &b in points.iter().skip(1) {
        let Some(&a) = out.last() else { break };
        let length_m = distance_m(a, b);
        if length_m == 0.0 {
            continue;
        }
        let pieces = if length_m.is_finite() {
            ((length_m / step_m).ceil() as usize).clamp(1, max_pieces.max(1))
        } else {
            1
        };
        out.extend((1..pieces).map(|k| lerp(a, b, k as f64 / pieces as f64)));
        out.push(b);
    }
    out
}

/// Smooths a world polyline (`points_world_m`, m) on `grid` with Nav2's simple smoother,
/// keeping it collision-free.
///
/// 1. The polyline is densified to segments of at most `densify_step_cells` cells, so that a
///    corner is rounded over several points (repeated points are dropped; a segment is split
///    into no more pieces than the grid's diagonal needs).
/// 2. A pass sweeps the interior points in order (Gauss–Seidel, as Nav2): with `x` the pass's
///    data and `y` the current points,
///    `y_i ← y_i + w_data (x_i − y_i) + w_smooth (y_{i+1} + y_{i−1} − 2 y_i)`,
///    until one sweep moves the points by less than `tolerance_m` in total or after
///    `max_iterations` sweeps. The first and last points never move.
/// 3. Collisions: Nav2 reverts a point that lands in collision; here a move is kept only when
///    both segments it changes, to the previous and to the next point, are free
///    ([`segment_is_free`]); otherwise the point stays where it was. So every segment of the
///    result is either free by that test or still the unsmoothed piece of the densified input:
///    where the smoothed piece would not be clear, the unsmoothed one is kept. (On a path
///    planned with `CornerCutting`, a piece passing between two blocked corners stays as it
///    was: it has line of sight under that rule only.)
/// 4. `refinement_passes` more passes follow, each with the previous result as its data `x`
///    (Nav2's refinement).
///
/// Deterministic: a fixed sweep order, no randomness. With fewer than three points after
/// densifying there is nothing to smooth. `params` must be valid ([`SmoothParams::validate`],
/// which [`post_process`] checks); with invalid parameters the input is returned unchanged.
pub fn smooth(
    points_world_m: &[[f64; 2]],
    grid: &OccupancyGrid,
    params: &SmoothParams,
) -> Vec<[f64; 2]> {
    if params.validate().is_err() {
        return points_world_m.to_vec();
    }
    // A segment longer than the grid's diagonal cannot lie inside the grid (and so will not
    // be smoothed): splitting it finer than that is wasted.
    let diagonal_cells = (grid.width() as f64).hypot(grid.height() as f64);
    let max_pieces = (diagonal_cells / params.densify_step_cells).ceil() as usize + 1;
    let mut y = densify(
        points_world_m,
        params.densify_step_cells * grid.resolution_m(),
        max_pieces,
    );
    if y.len() < 3 {
        return y;
    }
    for _ in 0..=params.refinement_passes {
        let data = y.clone();
        smooth_pass(&data, &mut y, grid, params);
    }
    y
}

/// One pass of [`smooth`] from `y == data`.
fn smooth_pass(data: &[[f64; 2]], y: &mut [[f64; 2]], grid: &OccupancyGrid, params: &SmoothParams) {
    let n = y.len();
    for _ in 0..params.max_iterations {
        let mut change_m = 0.0;
        for i in 1..n - 1 {
            let mut moved = y[i];
            for (d, m) in moved.iter_mut().enumerate() {
                *m += params.w_data * (data[i][d] - y[i][d])
                    + params.w_smooth * (y[i + 1][d] + y[i - 1][d] - 2.0 * y[i][d]);
            }
            if moved != y[i]
                && segment_is_free(grid, y[i - 1], moved)
                && segment_is_free(grid, moved, y[i + 1])
            {
                change_m += (moved[0] - y[i][0]).abs() + (moved[1] - y[i][1]).abs();
                y[i] = moved;
            }
        }
        if change_m < params.tolerance_m {
            break;
        }
    }
}

/// Length, turns, total heading change and minimum clearance of a world polyline
/// (`points_world_m`, m, in `grid`'s world frame).
///
/// - `length_m`: the sum of the segment lengths.
/// - Headings are those of the segments, skipping repeated points; `Δφ` at a vertex is the
///   change between the segments before and after it, wrapped to (−π, π];
///   `total_heading_change_rad` is `Σ |Δφ|`.
/// - Turns: a vertex whose change is at most [`STRAIGHT_RAD_PER_CELL`] times the mean length
///   (in cells) of its two segments goes straight. The other vertices form
///   runs of consecutive changes of one sign (a bend); a straight vertex or a change of sign
///   ends a run. A run counts as many turns as it has changes above `turn_threshold_rad`, and
///   as one turn when it has none but its changes add up to more than the threshold (a bend
///   the smoother spread over many small changes). On a grid path's cell centres every change
///   is a multiple of 45°, so with a threshold below π/4 (the default π/8,
///   [`DEFAULT_TURN_THRESHOLD_RAD`]) the count is that of [`antnav_grid::path::count_turns`]. A
///   threshold that is not a number counts no turn.
/// - `min_clearance_m`: the minimum along every segment (not only at the vertices) of the
///   distance field `clearance` interpolated bilinearly between the four surrounding cell
///   centres (exact at centres; beyond the outermost centres the nearest ones are used). The
///   field holds the distance from each cell centre to the nearest occupied cell centre of the
///   raw grid, so this is what the robot centre keeps from obstacle cell centres. Along a
///   segment the interpolant is quadratic between the lines through the centres, so its
///   minimum is found exactly (ends and vertex of each piece). `f64::INFINITY` on a field
///   without obstacles, and for an empty polyline. `clearance` is read with `grid`'s geometry
///   (compute it from a grid of the same size, resolution and origin).
pub fn polyline_quality(
    points_world_m: &[[f64; 2]],
    clearance: &DistanceField,
    grid: &OccupancyGrid,
    turn_threshold_rad: f64,
) -> PathQuality {
    let length_m = points_world_m
        .windows(2)
        .map(|w| distance_m(w[0], w[1]))
        .sum();
    // (heading, length in cells) of each segment of non-zero length.
    let segments: Vec<(f64, f64)> = points_world_m
        .windows(2)
        .filter(|w| w[0] != w[1])
        .map(|w| {
            (
                (w[1][1] - w[0][1]).atan2(w[1][0] - w[0][0]),
                distance_m(w[0], w[1]) / grid.resolution_m(),
            )
        })
        .collect();
    // (Δφ, the largest change that is still straight there) at each vertex between two.
    let changes: Vec<(f64, f64)> = segments
        .windows(2)
        .map(|s| {
            let around_cells = 0.5 * (s[0].1 + s[1].1);
            (
                wrap_angle_rad(s[1].0 - s[0].0),
                STRAIGHT_RAD_PER_CELL * around_cells,
            )
        })
        .collect();
    let total_heading_change_rad = changes.iter().map(|c| c.0.abs()).sum();
    let lattice: Vec<[f64; 2]> = points_world_m
        .iter()
        .map(|&p| {
            let g = grid_from_world(grid, p);
            [g[0] - 0.5, g[1] - 0.5]
        })
        .collect();
    let min_clearance_m = match lattice.as_slice() {
        [] => f64::INFINITY,
        [only] => interpolate(clearance, *only),
        _ => lattice
            .windows(2)
            .map(|w| segment_min(clearance, w[0], w[1]))
            .fold(f64::INFINITY, f64::min),
    };
    PathQuality {
        length_m,
        turns: count_bends(&changes, turn_threshold_rad),
        total_heading_change_rad,
        min_clearance_m,
    }
}

/// The turn rule of [`polyline_quality`] over `(Δφ, straight limit)` pairs, rad.
fn count_bends(changes_rad: &[(f64, f64)], threshold_rad: f64) -> usize {
    let (mut turns, mut run_sign, mut run_sum_rad, mut run_big) = (0, 0.0, 0.0, 0);
    let mut close = |run_sum_rad: &mut f64, run_big: &mut usize| {
        turns += (*run_big).max(usize::from(*run_sum_rad > threshold_rad));
        *run_sum_rad = 0.0;
        *run_big = 0;
    };
    for &(c, straight_rad) in changes_rad {
        let sign = if c.abs() <= straight_rad {
            0.0
        } else {
            c.signum()
        };
        if sign != run_sign {
            close(&mut run_sum_rad, &mut run_big);
        }
        run_sign = sign;
        if sign != 0.0 {
            run_sum_rad += c.abs();
            if c.abs() > threshold_rad {
                run_big += 1;
            }
        }
    }
    close(&mut run_sum_rad, &mut run_big);
    turns
}

/// The field interpolated bilinearly at `uv`, in units of cells with the cell centres on the
/// integers (`u = x − ½`); clamped to the outermost centres; outside a field of another size,
/// cells read 0 as [`DistanceField::distance_m`] does.
fn interpolate(field: &DistanceField, uv: [f64; 2]) -> f64 {
    let axis = |v: f64, n: usize| -> (i64, f64) {
        let top = n.saturating_sub(1) as f64;
        let v = if v.is_nan() { 0.0 } else { v.clamp(0.0, top) };
        if n < 2 {
            return (0, 0.0);
        }
        let i = (v.floor() as i64).min(n as i64 - 2);
        (i, v - i as f64)
    };
    let (i, fu) = axis(uv[0], field.width());
    let (j, fv) = axis(uv[1], field.height());
    let at = |di: i64, dj: i64| -> f64 {
        let (x, y) = (i + di, j + dj);
        if x < 0 || y < 0 {
            return 0.0;
        }
        field.distance_m(GridCoord::new(x as usize, y as usize))
    };
    let (d00, d10, d01, d11) = (at(0, 0), at(1, 0), at(0, 1), at(1, 1));
    if [d00, d10, d01, d11].iter().any(|d| d.is_infinite()) {
        return f64::INFINITY;
    }
    (1.0 - fu) * (1.0 - fv) * d00 + fu * (1.0 - fv) * d10 + (1.0 - fu) * fv * d01 + fu * fv * d11
}

/// The exact minimum of [`interpolate`] along the segment `a`–`b` (lattice coordinates).
fn segment_min(field: &DistanceField, a: [f64; 2], b: [f64; 2]) -> f64 {
    let mut ts = vec![0.0, 1.0];
    for (d, n) in [(0, field.width()), (1, field.height())] {
        let (lo, hi) = (a[d].min(b[d]), a[d].max(b[d]));
        let delta = b[d] - a[d];
        if delta == 0.0 || !lo.is_finite() || !hi.is_finite() {
            continue;
        }
        // Integer lattice lines strictly inside, limited to the field's centres.
        let first = (lo.floor() + 1.0).max(0.0) as i64;
        let last = (hi.ceil() - 1.0).min(n as f64 - 1.0) as i64;
        ts.extend((first..=last).map(|k| (k as f64 - a[d]) / delta));
    }
    ts.retain(|t| (0.0..=1.0).contains(t));
    ts.sort_by(f64::total_cmp);
    ts.dedup();
    let at = |t: f64| interpolate(field, lerp(a, b, t));
    let mut best = at(0.0);
    for w in ts.windows(2) {
        let (t0, t1) = (w[0], w[1]);
        let (f0, f1, fm) = (at(t0), at(t1), at(0.5 * (t0 + t1)));
        best = best.min(f0).min(f1).min(fm);
        // The piece is f(s) = fm + s (f1 − f0)/2 + s² (f0 + f1 − 2 fm)/2 on s in [−1, 1].
        let curvature = f0 + f1 - 2.0 * fm;
        if curvature > 0.0 {
            let s = (f0 - f1) / (2.0 * curvature);
            if s.abs() < 1.0 {
                best = best.min(at(0.5 * (t0 + t1) + 0.5 * s * (t1 - t0)));
            }
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn densify_splits_into_equal_pieces_and_keeps_vertices() {
        let d = densify(&[[0.0, 0.0], [0.0, 0.0], [2.5, 0.0], [2.5, 1.0]], 1.0, 100);
        // 2.5 m in ceil(2.5) = 3 pieces of 5/6 m, then 1 m in one piece.
        assert_eq!(d.len(), 5);
        assert_eq!(d[0], [0.0, 0.0]);
        assert!((d[1][0] - 2.5 / 3.0).abs() < 1e-12);
        assert_eq!(d[3], [2.5, 0.0]);
        assert_eq!(d[4], [2.5, 1.0]);
        // Capped pieces and an infinite segment.
        assert_eq!(densify(&[[0.0, 0.0], [10.0, 0.0]], 1.0, 4).len(), 5);
        let far = densify(&[[0.0, 0.0], [f64::INFINITY, 0.0]], 1.0, 4);
        assert_eq!(far, vec![[0.0, 0.0], [f64::INFINITY, 0.0]]);
    }

    #[test]
    fn bends_merge_small_changes_and_count_big_ones_each() {
        let t = PI / 8.0;
        let bends = |changes: &[f64]| {
            let pairs: Vec<(f64, f64)> = changes.iter().map(|&c| (c, 0.01)).collect();
            count_bends(&pairs, t)
        };
        // Four small left changes of 0.15 rad (sum 0.6 > π/8): one bend.
        assert_eq!(bends(&[0.15, 0.15, 0.15, 0.15]), 1);
        // Small changes of both signs below the threshold: no turn.
        assert_eq!(bends(&[0.2, -0.2, 0.2, -0.2]), 0);
        // Two 45° changes in a row (a grid path E -> NE -> N): two turns.
        assert_eq!(bends(&[PI / 4.0, PI / 4.0]), 2);
        // Two bends of one sign separated by a straight vertex (below the 0.01 limit): two.
        assert_eq!(bends(&[0.3, 0.3, 0.005, 0.3, 0.3]), 2);
        assert_eq!(count_bends(&[(0.3, 0.0), (0.3, 0.0)], f64::NAN), 0);
    }
}
