//! The geometry of grid paths, below every planner: length (the paper's Eq. 18–19), turns,
//! headings and heading changes (Eq. 24, 26–27), line of sight between cells under a diagonal
//! rule, and the cells a polyline of cell centres passes through.
//!
//! A path is a sequence of cells joined by straight segments between cell centres: every cell
//! (8-adjacent) for a grid planner, only the vertices for an any-angle one.

use antnav_math::wrap_angle_rad;

use crate::{DiagonalRule, GridCoord, OccupancyGrid};

/// Path length (Eq. 18–19), m: the sum of the Euclidean distances between consecutive points,
/// times `resolution_m`. Straight and diagonal grid steps (1 and √2 cells) are counted and
/// multiplied at the end, so the sum carries no accumulated rounding however long the path;
/// any other step (a smoothed or any-angle path) adds its Euclidean length.
pub fn path_length_m(path: &[GridCoord], resolution_m: f64) -> f64 {
    let (mut straight, mut diagonal, mut other_cells) = (0u64, 0u64, 0.0f64);
    for pair in path.windows(2) {
        let dx = pair[0].x.abs_diff(pair[1].x);
        let dy = pair[0].y.abs_diff(pair[1].y);
        match (dx, dy) {
            (0, 0) => {}
            (1, 0) | (0, 1) => straight += 1,
            (1, 1) => diagonal += 1,
            _ => other_cells += (dx as f64).hypot(dy as f64),
        }
    }
    (straight as f64 + diagonal as f64 * std::f64::consts::SQRT_2 + other_cells) * resolution_m
}

/// The moves of a path as `(dx, dy)` in cells, skipping repeated points.
fn moves(path: &[GridCoord]) -> impl Iterator<Item = (i64, i64)> + '_ {
    path.windows(2)
        .map(|p| (p[1].x as i64 - p[0].x as i64, p[1].y as i64 - p[0].y as i64))
        .filter(|&m| m != (0, 0))
}

/// Number of turns, `N_turn` of Eq. 24: the number of heading changes between consecutive
/// moves (a move that keeps the previous direction is not a turn; a reversal is). Repeated
/// points are skipped. Computed on integers, so it is exact.
pub fn count_turns(path: &[GridCoord]) -> usize {
    let mut turns = 0;
    let mut previous: Option<(i64, i64)> = None;
    for m in moves(path) {
        if let Some(p) = previous {
            let cross = p.0 * m.1 - p.1 * m.0;
            let dot = p.0 * m.0 + p.1 * m.1;
            if cross != 0 || dot <= 0 {
                turns += 1;
            }
        }
        previous = Some(m);
    }
    turns
}

/// The heading φ of each move (Eq. 26–27), rad, `atan2(dy, dx)` in the grid frame (x right,
/// y up), in (−π, π].
pub fn headings_rad(path: &[GridCoord]) -> Vec<f64> {
    moves(path)
        .map(|(dx, dy)| (dy as f64).atan2(dx as f64))
        .collect()
}

/// The heading changes `φ_{i+1} − φ_i` between consecutive moves (Eq. 24, 26–27), rad, each
/// wrapped to (−π, π] (positive: counter-clockwise).
pub fn heading_changes_rad(path: &[GridCoord]) -> Vec<f64> {
    headings_rad(path)
        .windows(2)
        .map(|h| wrap_angle_rad(h[1] - h[0]))
        .collect()
}

/// The total absolute heading change `Σ |φ_{i+1} − φ_i|` (Eq. 24), rad; also the rotation
/// angle θ of `t_θ = θ / ω` (Eq. 28).
pub fn total_heading_change_rad(path: &[GridCoord]) -> f64 {
    heading_changes_rad(path).iter().map(|d| d.abs()).sum()
}

/// Whether cell `b` is visible from cell `a` on `grid` under `rule`.
///
/// True when every cell the segment between the two cell centres passes through is free: a
/// supercover traversal, exact in integers (the crossings of the segment with the vertical and
/// horizontal grid lines are ordered by cross-multiplication). Where the segment passes exactly
/// through a cell corner, `NoCornerCutting` needs both side cells at that corner free and
/// `CornerCutting` does not look at them (the segment may pass between two blocked corners), as
/// [`OccupancyGrid::can_step`] does for one diagonal step; so for neighbouring cells the two
/// agree. Both end cells must be free; `a == b` is visible when the cell is free. Cost: one
/// look-up per cell crossed.
pub fn line_of_sight(grid: &OccupancyGrid, a: GridCoord, b: GridCoord, rule: DiagonalRule) -> bool {
    if !grid.is_free(a) || !grid.is_free(b) {
        return false;
    }
    supercover(a, b, |x, y, corner| {
        if let Some((sx, sy)) = corner
            && rule == DiagonalRule::NoCornerCutting
            && !(grid.is_free_at(x - sx, y) && grid.is_free_at(x, y - sy))
        {
            return false;
        }
        grid.is_free_at(x, y)
    })
}

/// The cells the segment between the centres of `a` and `b` passes through, after `a`, in order
/// (the traversal of [`line_of_sight`], exact in integers): each call of `visit(x, y, corner)`
/// is one step to cell `(x, y)`, straight, or diagonal through an exact cell corner, where
/// `corner` is the step's `(sx, sy)`. Stops and returns false as soon as `visit` does.
fn supercover(
    a: GridCoord,
    b: GridCoord,
    mut visit: impl FnMut(i64, i64, Option<(i64, i64)>) -> bool,
) -> bool {
    use std::cmp::Ordering;
    let (mut x, mut y) = (a.x as i64, a.y as i64);
    let (dx, dy) = (b.x as i64 - x, b.y as i64 - y);
    let (nx, ny, sx, sy) = (dx.abs(), dy.abs(), dx.signum(), dy.signum());
    // ix vertical and iy horizontal grid lines crossed so far. From the centre, the next
    // vertical line is crossed at t = (2 ix + 1) / (2 nx), the next horizontal one at
    // t = (2 iy + 1) / (2 ny).
    let (mut ix, mut iy) = (0i64, 0i64);
    while ix < nx || iy < ny {
        let order = if ix == nx {
            Ordering::Greater
        } else if iy == ny {
            Ordering::Less
        } else {
            ((2 * ix + 1) * ny).cmp(&((2 * iy + 1) * nx))
        };
        let corner = match order {
            Ordering::Less => {
                x += sx;
                ix += 1;
                None
            }
            Ordering::Greater => {
                y += sy;
                iy += 1;
                None
            }
            Ordering::Equal => {
                x += sx;
                y += sy;
                ix += 1;
                iy += 1;
                Some((sx, sy))
            }
        };
        if !visit(x, y, corner) {
            return false;
        }
    }
    true
}

/// The cells a path of vertices joined by straight segments between cell centres passes
/// through, start to goal (the traversal of [`line_of_sight`] per segment, the shared vertex
/// once): a sequence of 8-adjacent cells, stepping diagonally where a segment passes exactly
/// through a cell corner. For a grid path (consecutive cells 8-adjacent) it is the path
/// itself; for an any-angle path (any-angle planners) it is the grid path the robot's centre
/// sweeps. Repeated consecutive points are skipped.
pub fn traced_cells(path: &[GridCoord]) -> Vec<GridCoord> {
    let mut out: Vec<GridCoord> = path.first().copied().into_iter().collect();
    for w in path.windows(2) {
        supercover(w[0], w[1], |x, y, _| {
            // Coordinates stay between two valid cells, so they are non-negative.
            out.push(GridCoord::new(x as usize, y as usize));
            true
        });
    }
    out
}

/// `path` with every loop cut out: when a cell comes again, everything after its first visit
/// up to the repeat is dropped. The result keeps both ends and has no cell twice; each of its
/// steps is a step of `path`. Works on any cell type (grid coordinates, cell indices).
pub fn remove_loops<C: Copy + Eq + std::hash::Hash>(path: &[C]) -> Vec<C> {
    let mut out: Vec<C> = Vec::with_capacity(path.len());
    let mut at: std::collections::HashMap<C, usize> = std::collections::HashMap::new();
    for &c in path {
        if let Some(&i) = at.get(&c) {
            for dropped in out.drain(i + 1..) {
                at.remove(&dropped);
            }
        } else {
            at.insert(c, out.len());
            out.push(c);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn c(x: usize, y: usize) -> GridCoord {
        GridCoord::new(x, y)
    }

    #[test]
    fn loops_are_cut_at_the_first_visit() {
        let p = [c(0, 0), c(1, 0), c(1, 1), c(0, 1), c(1, 0), c(2, 0)];
        assert_eq!(remove_loops(&p), vec![c(0, 0), c(1, 0), c(2, 0)]);
        let q = [c(0, 0), c(1, 0), c(0, 0), c(0, 1)];
        assert_eq!(remove_loops(&q), vec![c(0, 0), c(0, 1)]);
        assert_eq!(remove_loops(&[1u32, 2, 3, 2, 4, 1, 5]), vec![1, 5]);
        assert_eq!(remove_loops::<u32>(&[]), Vec::<u32>::new());
    }
}
