//! Grid-made worlds: occupied cells merged greedily into rectangles, one obstacle each.

use antnav_grid::{CellState, GridOrigin, OccupancyGrid};
use nalgebra::{Point2, Rotation2, Vector2};

use crate::{Bounds, DEFAULT_RESOLUTION_M, Shape, World, WorldError};

/// A rectangle of grid cells: columns `x .. x + width`, rows `y .. y + height` (row 0 at the
/// bottom).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct CellRect {
    /// First column.
    pub x: usize,
    /// First row.
    pub y: usize,
    /// Columns.
    pub width: usize,
    /// Rows.
    pub height: usize,
}

/// True for the cells that become obstacles: occupied and unknown ones (planners treat unknown
/// cells as not traversable, so the world does too).
pub fn is_obstacle_cell(state: CellState) -> bool {
    state != CellState::Free
}

/// The obstacle cells of `grid` as disjoint rectangles whose union is exactly those cells.
///
/// Greedy merge: scanning rows from the bottom and columns from the left, each obstacle cell
/// not yet covered starts a rectangle that grows right as far as the run of uncovered obstacle
/// cells goes, then up while every cell of the next row's span is an uncovered obstacle cell.
/// Each rectangle is maximal in the directions it grew.
pub fn merge_obstacle_cells(grid: &OccupancyGrid) -> Vec<CellRect> {
    let (w, h) = (grid.width(), grid.height());
    let cells = grid.cells();
    let mut covered = vec![false; cells.len()];
    let free_to_take = |covered: &[bool], i: usize| is_obstacle_cell(cells[i]) && !covered[i];
    let mut rects = Vec::new();
    for y in 0..h {
        for x in 0..w {
            let i = y * w + x;
            if !free_to_take(&covered, i) {
                continue;
            }
            let mut width = 1;
            while x + width < w && free_to_take(&covered, i + width) {
                width += 1;
            }
            let mut height = 1;
            while y + height < h
                && (0..width).all(|dx| free_to_take(&covered, (y + height) * w + x + dx))
            {
                height += 1;
            }
            for yy in y..y + height {
                for xx in x..x + width {
                    covered[yy * w + xx] = true;
                }
            }
            rects.push(CellRect {
                x,
                y,
                width,
                height,
            });
        }
    }
    rects
}

/// The obstacle rectangles of `grid` as world shapes, for cells `cell_size_m` wide whose cell
/// (0, 0) has its lower-left corner at `origin` (rotated by `origin.yaw_rad` about it).
pub fn obstacles_from_grid(
    grid: &OccupancyGrid,
    cell_size_m: f64,
    origin: GridOrigin,
) -> Vec<Shape> {
    let world_from_grid = Rotation2::new(origin.yaw_rad);
    let origin_m = Point2::new(origin.x_m, origin.y_m);
    merge_obstacle_cells(grid)
        .into_iter()
        .map(|r| {
            let centre_grid_m = Vector2::new(
                (r.x as f64 + r.width as f64 / 2.0) * cell_size_m,
                (r.y as f64 + r.height as f64 / 2.0) * cell_size_m,
            );
            Shape::Rectangle {
                centre_m: origin_m + world_from_grid * centre_grid_m,
                half_extents_m: Vector2::new(
                    r.width as f64 * cell_size_m / 2.0,
                    r.height as f64 * cell_size_m / 2.0,
                ),
                yaw_rad: origin.yaw_rad,
            }
        })
        .collect()
}

/// The bounding box of a grid of `cell_size_m` cells placed at `origin`.
pub(crate) fn grid_extent(grid: &OccupancyGrid, cell_size_m: f64, origin: GridOrigin) -> Bounds {
    let world_from_grid = Rotation2::new(origin.yaw_rad);
    let origin_m = Point2::new(origin.x_m, origin.y_m);
    let (gw, gh) = (
        grid.width() as f64 * cell_size_m,
        grid.height() as f64 * cell_size_m,
    );
    let corners = [(0.0, 0.0), (gw, 0.0), (gw, gh), (0.0, gh)]
        .map(|(x, y)| origin_m + world_from_grid * Vector2::new(x, y));
    let mut b = Bounds {
        min_m: corners[0],
        max_m: corners[0],
    };
    for c in &corners[1..] {
        b = b.union(&Bounds {
            min_m: *c,
            max_m: *c,
        });
    }
    b
}

impl World {
    /// A world made from a grid: every occupied or unknown cell becomes a `cell_size_m` square
    /// (merged into rectangles by [`merge_obstacle_cells`]), placed at the grid's origin (its
    /// `x_m`, `y_m` and `yaw_rad`, in metres); the bounds are the grid's extent and the
    /// resolution is 0.05 m, or `cell_size_m` when that is finer.
    pub fn from_grid(grid: &OccupancyGrid, cell_size_m: f64) -> Result<World, WorldError> {
        if !(cell_size_m.is_finite() && cell_size_m > 0.0) {
            return Err(WorldError::BadLength {
                what: "cell size",
                value_m: cell_size_m,
            });
        }
        let origin = grid.origin();
        Ok(World {
            name: format!(
                "grid {}x{} of {cell_size_m} m cells",
                grid.width(),
                grid.height()
            ),
            bounds: grid_extent(grid, cell_size_m, origin),
            resolution_m: DEFAULT_RESOLUTION_M.min(cell_size_m),
            obstacles: obstacles_from_grid(grid, cell_size_m, origin),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// The obstacle cells a set of rectangles covers, and whether any cell is covered twice.
    fn covered_cells(width: usize, height: usize, rects: &[CellRect]) -> (Vec<bool>, bool) {
        let mut covered = vec![false; width * height];
        let mut overlap = false;
        for r in rects {
            for y in r.y..(r.y + r.height).min(height) {
                for x in r.x..(r.x + r.width).min(width) {
                    let k = y * width + x;
                    overlap |= covered[k];
                    covered[k] = true;
                }
            }
        }
        (covered, overlap)
    }

    fn grid_from_rows(rows_top_first: &[&str]) -> OccupancyGrid {
        let h = rows_top_first.len();
        let w = rows_top_first[0].len();
        let cells = rows_top_first
            .iter()
            .flat_map(|r| {
                r.chars().map(|c| {
                    if c == '1' {
                        CellState::Occupied
                    } else {
                        CellState::Free
                    }
                })
            })
            .collect();
        OccupancyGrid::from_rows_top_first(w, h, 1.0, cells).unwrap()
    }

    fn assert_exact_cover(grid: &OccupancyGrid, rects: &[CellRect]) {
        let (covered, overlap) = covered_cells(grid.width(), grid.height(), rects);
        assert!(!overlap, "rectangles overlap");
        for (i, &c) in grid.cells().iter().enumerate() {
            assert_eq!(covered[i], is_obstacle_cell(c), "cell {:?}", grid.coord(i));
        }
    }

    #[test]
    fn an_l_and_a_block_merge_into_three_rectangles() {
        let g = grid_from_rows(&["1100", "1100", "1000", "0011"]);
        let rects = merge_obstacle_cells(&g);
        assert_exact_cover(&g, &rects);
        // Bottom row first: the 2-wide run at the right, then column 0 rows 1..3, then the
        // 1x2 block at the top of column 1.
        assert_eq!(
            rects,
            vec![
                CellRect {
                    x: 2,
                    y: 0,
                    width: 2,
                    height: 1
                },
                CellRect {
                    x: 0,
                    y: 1,
                    width: 1,
                    height: 3
                },
                CellRect {
                    x: 1,
                    y: 2,
                    width: 1,
                    height: 2
                },
            ]
        );
    }

    #[test]
    fn world_from_grid_places_blocks_in_metres() {
        let g = grid_from_rows(&["10", "01"]).with_origin(GridOrigin {
            x_m: 1.0,
            y_m: -1.0,
            yaw_rad: 0.0,
        });
        let w = World::from_grid(&g, 0.5).unwrap();
        assert_eq!(w.bounds.min_m, Point2::new(1.0, -1.0));
        assert_eq!(w.bounds.max_m, Point2::new(2.0, 0.0));
        assert_eq!(w.obstacles.len(), 2);
        assert_eq!(
            w.obstacles[0],
            Shape::Rectangle {
                centre_m: Point2::new(1.75, -0.75),
                half_extents_m: Vector2::new(0.25, 0.25),
                yaw_rad: 0.0
            }
        );
        assert!(World::from_grid(&g, 0.0).is_err());
    }

    proptest! {
        #[test]
        fn merged_rectangles_cover_exactly_the_obstacle_cells(
            w in 1usize..12, h in 1usize..12, bits in proptest::collection::vec(0u8..3, 144)
        ) {
            let cells: Vec<CellState> = (0..w * h)
                .map(|i| match bits[i] {
                    0 => CellState::Free,
                    1 => CellState::Occupied,
                    _ => CellState::Unknown,
                })
                .collect();
            let g = OccupancyGrid::from_cells(w, h, 1.0, cells).unwrap();
            let rects = merge_obstacle_cells(&g);
            assert_exact_cover(&g, &rects);
        }
    }
}
