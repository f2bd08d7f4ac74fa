//! The occupancy grid type.

use crate::GridError;

/// The state of one cell.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum CellState {
    /// Known to be free.
    #[default]
    Free,
    /// Known to be occupied.
    Occupied,
    /// Not known. Planners treat it as not traversable.
    Unknown,
}

/// A cell address: column `x` from the left, row `y` from the bottom.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Default)]
pub struct GridCoord {
    /// Column, 0 at the left.
    pub x: usize,
    /// Row, 0 at the bottom.
    pub y: usize,
}

impl GridCoord {
    /// A coordinate from column and row.
    pub const fn new(x: usize, y: usize) -> Self {
        Self { x, y }
    }
}

/// `grid (x, y)`: column from the left, row from the bottom, so a printed cell names its frame.
impl std::fmt::Display for GridCoord {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "grid ({}, {})", self.x, self.y)
    }
}

/// Where the grid's lower-left corner sits in the world frame (`world_from_grid`), as in a ROS
/// map_server YAML `origin: [x, y, yaw]`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct GridOrigin {
    /// World x of the lower-left corner of cell (0, 0), m.
    pub x_m: f64,
    /// World y of the lower-left corner of cell (0, 0), m.
    pub y_m: f64,
    /// Rotation of the grid about that corner, rad (counter-clockwise).
    pub yaw_rad: f64,
}

/// A rectangular occupancy grid, row-major, row 0 at the bottom, y up.
#[derive(Debug, Clone, PartialEq)]
pub struct OccupancyGrid {
    width: usize,
    height: usize,
    resolution_m: f64,
    origin: GridOrigin,
    cells: Vec<CellState>,
}

impl OccupancyGrid {
    /// An all-free grid with its origin at the world origin.
    pub fn new(width: usize, height: usize, resolution_m: f64) -> Result<Self, GridError> {
        Self::from_cells(
            width,
            height,
            resolution_m,
            vec![CellState::Free; width * height],
        )
    }

    /// A grid from row-major cells, row 0 at the bottom.
    pub fn from_cells(
        width: usize,
        height: usize,
        resolution_m: f64,
        cells: Vec<CellState>,
    ) -> Result<Self, GridError> {
        if width == 0 || height == 0 {
            return Err(GridError::EmptyGrid { width, height });
        }
        if !(resolution_m.is_finite() && resolution_m > 0.0) {
            return Err(GridError::BadResolution { resolution_m });
        }
        let expected = width * height;
        if cells.len() != expected {
            return Err(GridError::SizeMismatch {
                width,
                height,
                expected,
                got: cells.len(),
            });
        }
        Ok(Self {
            width,
            height,
            resolution_m,
            origin: GridOrigin::default(),
            cells,
        })
    }

    /// A grid from rows given top row first (as text maps and images store them).
    pub fn from_rows_top_first(
        width: usize,
        height: usize,
        resolution_m: f64,
        rows_top_first: Vec<CellState>,
    ) -> Result<Self, GridError> {
        if rows_top_first.len() != width * height {
            return Err(GridError::SizeMismatch {
                width,
                height,
                expected: width * height,
                got: rows_top_first.len(),
            });
        }
        let mut cells = Vec::with_capacity(rows_top_first.len());
        for row in rows_top_first.chunks(width.max(1)).rev() {
            cells.extend_from_slice(row);
        }
        Self::from_cells(width, height, resolution_m, cells)
    }

    /// The same grid placed at `origin` in the world.
    pub fn with_origin(mut self, origin: GridOrigin) -> Self {
        self.origin = origin;
        self
    }

    /// Columns.
    pub fn width(&self) -> usize {
        self.width
    }

    /// Rows.
    pub fn height(&self) -> usize {
        self.height
    }

    /// Number of cells, `width * height`.
    pub fn len(&self) -> usize {
        self.cells.len()
    }

    /// Always false: a grid has at least one cell.
    pub fn is_empty(&self) -> bool {
        self.cells.is_empty()
    }

    /// Cell side, m.
    pub fn resolution_m(&self) -> f64 {
        self.resolution_m
    }

    /// `world_from_grid`: the lower-left corner of cell (0, 0) in the world.
    pub fn origin(&self) -> GridOrigin {
        self.origin
    }

    /// Row-major cells, row 0 at the bottom.
    pub fn cells(&self) -> &[CellState] {
        &self.cells
    }

    /// True when `(x, y)` (signed, so neighbours can be tested) lies in the grid.
    pub fn contains(&self, x: i64, y: i64) -> bool {
        x >= 0 && y >= 0 && (x as u64) < self.width as u64 && (y as u64) < self.height as u64
    }

    /// True when `c` lies in the grid.
    pub fn contains_coord(&self, c: GridCoord) -> bool {
        c.x < self.width && c.y < self.height
    }

    /// Row-major index of `c`. `c` must be in the grid.
    pub fn index(&self, c: GridCoord) -> usize {
        debug_assert!(self.contains_coord(c));
        c.y * self.width + c.x
    }

    /// The coordinate of row-major `index`.
    pub fn coord(&self, index: usize) -> GridCoord {
        GridCoord::new(index % self.width, index / self.width)
    }

    /// The state of `c`; cells outside the grid read as occupied.
    pub fn get(&self, c: GridCoord) -> CellState {
        if self.contains_coord(c) {
            self.cells[self.index(c)]
        } else {
            CellState::Occupied
        }
    }

    /// Sets the state of `c`.
    pub fn set(&mut self, c: GridCoord, state: CellState) -> Result<(), GridError> {
        if !self.contains_coord(c) {
            return Err(GridError::OutOfBounds {
                x: c.x as i64,
                y: c.y as i64,
                width: self.width,
                height: self.height,
            });
        }
        let i = self.index(c);
        self.cells[i] = state;
        Ok(())
    }

    /// True when `c` is in the grid and known free.
    pub fn is_free(&self, c: GridCoord) -> bool {
        self.get(c) == CellState::Free
    }

    /// True when signed `(x, y)` is in the grid and known free.
    pub fn is_free_at(&self, x: i64, y: i64) -> bool {
        self.contains(x, y) && self.cells[y as usize * self.width + x as usize] == CellState::Free
    }

    /// Number of free cells.
    pub fn count_free(&self) -> usize {
        self.cells.iter().filter(|&&c| c == CellState::Free).count()
    }

    /// The world position of the centre of `c`, m (applies `world_from_grid`).
    pub fn world_from_cell(&self, c: GridCoord) -> [f64; 2] {
        let gx_m = (c.x as f64 + 0.5) * self.resolution_m;
        let gy_m = (c.y as f64 + 0.5) * self.resolution_m;
        let (s, co) = self.origin.yaw_rad.sin_cos();
        [
            self.origin.x_m + co * gx_m - s * gy_m,
            self.origin.y_m + s * gx_m + co * gy_m,
        ]
    }

    /// The cell containing world point `(x_m, y_m)`, or `None` outside the grid.
    pub fn cell_from_world(&self, x_m: f64, y_m: f64) -> Option<GridCoord> {
        let dx = x_m - self.origin.x_m;
        let dy = y_m - self.origin.y_m;
        let (s, co) = self.origin.yaw_rad.sin_cos();
        let gx = (co * dx + s * dy) / self.resolution_m;
        let gy = (-s * dx + co * dy) / self.resolution_m;
        if !(gx.is_finite() && gy.is_finite()) || gx < 0.0 || gy < 0.0 {
            return None;
        }
        let c = GridCoord::new(gx.floor() as usize, gy.floor() as usize);
        self.contains_coord(c).then_some(c)
    }
}

/// A grid from ASCII rows, top row first (`#` occupied, `?` unknown, anything else free), for
/// the crate's unit tests.
#[cfg(test)]
pub(crate) fn grid_from_ascii(rows: &[&str], resolution_m: f64) -> OccupancyGrid {
    let cells = rows
        .iter()
        .flat_map(|r| r.chars())
        .map(|c| match c {
            '#' => CellState::Occupied,
            '?' => CellState::Unknown,
            _ => CellState::Free,
        })
        .collect();
    OccupancyGrid::from_rows_top_first(rows[0].len(), rows.len(), resolution_m, cells)
        .expect("well-formed test rows")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_printed_cell_names_its_frame() {
        assert_eq!(GridCoord::new(0, 19).to_string(), "grid (0, 19)");
    }

    #[test]
    fn rows_top_first_put_the_first_row_at_the_top() {
        use CellState::{Free as F, Occupied as O};
        let g = OccupancyGrid::from_rows_top_first(2, 2, 1.0, vec![O, F, F, F]).unwrap();
        assert_eq!(g.get(GridCoord::new(0, 1)), O);
        assert_eq!(g.get(GridCoord::new(0, 0)), F);
    }

    #[test]
    fn world_and_cell_conversions_invert_each_other() {
        let g = OccupancyGrid::new(10, 5, 0.05)
            .unwrap()
            .with_origin(GridOrigin {
                x_m: -1.0,
                y_m: 2.0,
                yaw_rad: 0.3,
            });
        for c in [
            GridCoord::new(0, 0),
            GridCoord::new(9, 4),
            GridCoord::new(3, 2),
        ] {
            let [x, y] = g.world_from_cell(c);
            assert_eq!(g.cell_from_world(x, y), Some(c));
        }
        assert_eq!(g.cell_from_world(-5.0, 0.0), None);
    }

    #[test]
    fn bad_sizes_and_resolutions_are_rejected() {
        assert!(matches!(
            OccupancyGrid::new(0, 3, 1.0),
            Err(GridError::EmptyGrid { .. })
        ));
        assert!(matches!(
            OccupancyGrid::new(3, 3, 0.0),
            Err(GridError::BadResolution { .. })
        ));
        assert!(matches!(
            OccupancyGrid::from_cells(2, 2, 1.0, vec![CellState::Free; 3]),
            Err(GridError::SizeMismatch { .. })
        ));
    }
}
