//! Exact Euclidean distance transform of an occupancy grid.
//!
//! Felzenszwalb & Huttenlocher, "Distance Transforms of Sampled Functions", Theory of Computing
//! 8 (2012): the squared distance is computed by two separable passes of the 1-D lower envelope of
//! parabolas (columns, then rows), O(width · height) in total, exact (squared distances in cells
//! are integers, held exactly in `f64`).
//!
//! Distances run between cell centres, from each cell to the nearest non-free (occupied or
//! unknown) cell, scaled by the resolution to metres. Non-free cells read 0. The map border is NOT
//! an obstacle: a grid without non-free cells has distance `f64::INFINITY` everywhere. This is the
//! D_min of the paper's safety measure (Eq. 20–23) and the input of [`crate::inflate`].

use crate::{CellState, GridCoord, OccupancyGrid};

/// Distance from every cell centre to the nearest non-free cell centre, m.
#[derive(Debug, Clone, PartialEq)]
pub struct DistanceField {
    width: usize,
    height: usize,
    resolution_m: f64,
    distance_m: Vec<f64>,
}

impl DistanceField {
    /// Columns.
    pub fn width(&self) -> usize {
        self.width
    }

    /// Rows.
    pub fn height(&self) -> usize {
        self.height
    }

    /// Cell side of the grid it was computed from, m.
    pub fn resolution_m(&self) -> f64 {
        self.resolution_m
    }

    /// Distance of `c` to the nearest non-free cell, m; 0 outside the grid (as
    /// [`OccupancyGrid::get`] reads cells outside as occupied), `f64::INFINITY` when the grid has no
    /// non-free cell.
    pub fn distance_m(&self, c: GridCoord) -> f64 {
        self.get(c).unwrap_or(0.0)
    }

    /// Distance of `c`, m, or `None` outside the grid.
    pub fn get(&self, c: GridCoord) -> Option<f64> {
        (c.x < self.width && c.y < self.height).then(|| self.distance_m[c.y * self.width + c.x])
    }

    /// Row-major distances, m, row 0 at the bottom (the grid's storage order).
    pub fn as_slice(&self) -> &[f64] {
        &self.distance_m
    }
}

/// The exact Euclidean distance transform of `grid` (see the module docs).
pub fn distance_transform(grid: &OccupancyGrid) -> DistanceField {
    let (width, height) = (grid.width(), grid.height());
    let mut sq = vec![f64::INFINITY; width * height];
    for (s, &cell) in sq.iter_mut().zip(grid.cells()) {
        if cell != CellState::Free {
            *s = 0.0;
        }
    }
    let n = width.max(height);
    let mut scratch = Envelope::with_capacity(n);
    let mut f = vec![0.0; n];
    let mut d = vec![0.0; n];
    // Columns.
    for x in 0..width {
        for y in 0..height {
            f[y] = sq[y * width + x];
        }
        scratch.squared_1d(&f[..height], &mut d[..height]);
        for y in 0..height {
            sq[y * width + x] = d[y];
        }
    }
    // Rows.
    for row in sq.chunks_mut(width) {
        f[..width].copy_from_slice(row);
        scratch.squared_1d(&f[..width], &mut d[..width]);
        row.copy_from_slice(&d[..width]);
    }
    let resolution_m = grid.resolution_m();
    let distance_m = sq.into_iter().map(|s| s.sqrt() * resolution_m).collect();
    DistanceField {
        width,
        height,
        resolution_m,
        distance_m,
    }
}

/// Scratch space of the 1-D lower envelope.
struct Envelope {
    /// Positions of the parabolas in the envelope.
    v: Vec<usize>,
    /// Boundaries between them: parabola `k` is lowest on `z[k]..z[k + 1]`.
    z: Vec<f64>,
}

impl Envelope {
    fn with_capacity(n: usize) -> Self {
        Self {
            v: vec![0; n],
            z: vec![0.0; n + 1],
        }
    }

    /// `d[q] = min_p (q − p)² + f[p]` over the finite `f[p]`; infinite everywhere when none is
    /// finite. Infinite samples are left out of the envelope (they never win), which keeps every
    /// intersection finite.
    fn squared_1d(&mut self, f: &[f64], d: &mut [f64]) {
        let (v, z) = (&mut self.v, &mut self.z);
        let mut k: Option<usize> = None;
        for q in 0..f.len() {
            if !f[q].is_finite() {
                continue;
            }
            let fq = f[q] + (q * q) as f64;
            let Some(mut kk) = k else {
                v[0] = q;
                z[0] = f64::NEG_INFINITY;
                z[1] = f64::INFINITY;
                k = Some(0);
                continue;
            };
            let intersect = |p: usize| (fq - (f[p] + (p * p) as f64)) / (2 * (q - p)) as f64;
            let mut s = intersect(v[kk]);
            // z[0] = −∞, so the loop stops at kk = 0.
            while s <= z[kk] {
                kk -= 1;
                s = intersect(v[kk]);
            }
            kk += 1;
            v[kk] = q;
            z[kk] = s;
            z[kk + 1] = f64::INFINITY;
            k = Some(kk);
        }
        if k.is_none() {
            d.fill(f64::INFINITY);
            return;
        }
        let mut kk = 0;
        for (q, dq) in d.iter_mut().enumerate() {
            while z[kk + 1] < q as f64 {
                kk += 1;
            }
            let p = v[kk];
            let diff = q.abs_diff(p) as f64;
            *dq = diff * diff + f[p];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Distances of `rows` (top first, `#` occupied, `?` unknown, `.` free) at resolution 1,
    /// squared and rounded, top row first, compared with `expected`.
    fn check(rows: &[&str], expected: &[&[f64]]) {
        let height = rows.len();
        let g = crate::grid::grid_from_ascii(rows, 1.0);
        let field = distance_transform(&g);
        for (row, want) in expected.iter().enumerate() {
            for (x, &w) in want.iter().enumerate() {
                let got = field.distance_m(GridCoord::new(x, height - 1 - row));
                assert_eq!(got, w, "row {row} (from top), column {x}");
            }
        }
    }

    #[test]
    fn single_obstacle_gives_euclidean_distances() {
        let r2 = 2f64.sqrt();
        let r5 = 5f64.sqrt();
        check(
            &["#..", "...", "..."],
            &[&[0.0, 1.0, 2.0], &[1.0, r2, r5], &[2.0, r5, 8f64.sqrt()]],
        );
    }

    #[test]
    fn unknown_cells_count_as_obstacles_and_the_border_does_not() {
        check(&["...", ".?.", "..."], &[&[2f64.sqrt(), 1.0, 2f64.sqrt()]]);
        let g = OccupancyGrid::new(4, 3, 0.5).unwrap();
        let field = distance_transform(&g);
        assert!(field.as_slice().iter().all(|d| *d == f64::INFINITY));
        assert_eq!(field.distance_m(GridCoord::new(9, 9)), 0.0);
        assert_eq!(field.get(GridCoord::new(4, 0)), None);
    }

    #[test]
    fn resolution_scales_to_metres_and_storage_is_bottom_first() {
        let mut g = OccupancyGrid::new(5, 2, 0.05).unwrap();
        g.set(GridCoord::new(0, 0), CellState::Occupied).unwrap();
        let field = distance_transform(&g);
        assert_eq!(field.resolution_m(), 0.05);
        assert_eq!((field.width(), field.height()), (5, 2));
        assert_eq!(field.as_slice()[4], 4.0 * 0.05);
        assert_eq!(field.as_slice()[5], 0.05);
        assert_eq!(field.distance_m(GridCoord::new(3, 1)), 10f64.sqrt() * 0.05);
    }
}
