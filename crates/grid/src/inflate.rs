//! Inflation of obstacles by a radius (the robot's footprint), built on the distance transform.

use crate::distance::distance_transform;
use crate::{CellState, GridError, OccupancyGrid};

/// Relative tolerance on the radius, so that a radius of exactly k cells (say 0.15 m at 0.05 m,
/// where `3.0 * 0.05 > 0.15` in floating point) still takes the cells k cells away.
pub const RADIUS_REL_TOLERANCE: f64 = 1e-9;

/// `grid` with every free cell whose centre lies within `radius_m` (≤, up to
/// [`RADIUS_REL_TOLERANCE`]) of the centre of a non-free cell made [`CellState::Occupied`].
/// Occupied and unknown cells keep their state; size, resolution and origin are kept. The map
/// border is not an obstacle (as in [`distance_transform`]). A radius of 0 changes nothing;
/// a negative or NaN radius is an error.
pub fn inflate(grid: &OccupancyGrid, radius_m: f64) -> Result<OccupancyGrid, GridError> {
    if radius_m.is_nan() || radius_m < 0.0 {
        return Err(GridError::BadRadius { radius_m });
    }
    let limit_m = radius_m * (1.0 + RADIUS_REL_TOLERANCE);
    let field = distance_transform(grid);
    let cells = grid
        .cells()
        .iter()
        .zip(field.as_slice())
        .map(|(&cell, &d_m)| match cell {
            CellState::Free if d_m.is_finite() && d_m <= limit_m => CellState::Occupied,
            other => other,
        })
        .collect();
    Ok(
        OccupancyGrid::from_cells(grid.width(), grid.height(), grid.resolution_m(), cells)?
            .with_origin(grid.origin()),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{GridCoord, GridOrigin};

    /// Inflates `rows` (top first; `#` occupied, `?` unknown, `.` free) at `resolution_m` by
    /// `radius_m` and compares with `expected` (same alphabet).
    fn check(rows: &[&str], resolution_m: f64, radius_m: f64, expected: &[&str]) {
        let parse = |rows: &[&str]| crate::grid::grid_from_ascii(rows, resolution_m);
        let got = inflate(&parse(rows), radius_m).unwrap();
        assert_eq!(got, parse(expected), "radius {radius_m} m");
    }

    #[test]
    fn radius_of_one_cell_takes_the_four_neighbours() {
        check(
            &[".....", ".....", "..#..", ".....", "....."],
            1.0,
            1.0,
            &[".....", "..#..", ".###.", "..#..", "....."],
        );
    }

    #[test]
    fn radius_of_root_two_takes_the_diagonals_and_unknown_stays_unknown() {
        check(
            &[".....", ".....", "..?..", ".....", "....."],
            1.0,
            2f64.sqrt(),
            &[".....", ".###.", ".#?#.", ".###.", "....."],
        );
    }

    #[test]
    fn a_radius_of_exactly_three_cells_at_5_cm_takes_the_third_cell() {
        check(&["#...."], 0.05, 0.15, &["####."]);
        check(&["#...."], 0.05, 0.149, &["###.."]);
    }

    #[test]
    fn zero_radius_and_obstacle_free_grids_change_nothing() {
        check(&["#..", "..."], 1.0, 0.0, &["#..", "..."]);
        check(&["...", "..."], 1.0, f64::INFINITY, &["...", "..."]);
        check(&["#..", "..."], 1.0, f64::INFINITY, &["###", "###"]);
    }

    #[test]
    fn origin_is_kept() {
        let origin = GridOrigin {
            x_m: -2.0,
            y_m: 1.5,
            yaw_rad: 0.25,
        };
        let mut g = OccupancyGrid::new(3, 3, 0.5).unwrap().with_origin(origin);
        g.set(GridCoord::new(1, 1), CellState::Occupied).unwrap();
        let out = inflate(&g, 0.5).unwrap();
        assert_eq!(out.origin(), origin);
        assert_eq!(out.count_free(), 4);
    }

    #[test]
    fn negative_and_nan_radii_are_errors() {
        let g = OccupancyGrid::new(2, 2, 1.0).unwrap();
        assert!(matches!(
            inflate(&g, -0.1),
            Err(GridError::BadRadius { radius_m }) if radius_m == -0.1
        ));
        assert!(matches!(
            inflate(&g, f64::NAN),
            Err(GridError::BadRadius { .. })
        ));
    }
}
