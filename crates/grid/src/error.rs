//! Errors of grid construction and cell addressing.

/// An error building or addressing a grid.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GridError {
    /// A grid must have at least one cell.
    #[error("grid size {width}x{height} is empty")]
    EmptyGrid {
        /// Columns.
        width: usize,
        /// Rows.
        height: usize,
    },
    /// The resolution must be finite and positive.
    #[error("resolution {resolution_m} m is not a finite positive number")]
    BadResolution {
        /// The rejected resolution.
        resolution_m: f64,
    },
    /// The cell vector does not have `width * height` entries.
    #[error("{got} cells given for a {width}x{height} grid ({expected} expected)")]
    SizeMismatch {
        /// Columns.
        width: usize,
        /// Rows.
        height: usize,
        /// `width * height`.
        expected: usize,
        /// Cells given.
        got: usize,
    },
    /// A cell number of the paper's Eq. 1 outside `1..=width*height`.
    #[error("cell number {number} is outside 1..={max} of a {width}x{height} grid")]
    CellNumberOutOfRange {
        /// The rejected number.
        number: u64,
        /// `width * height`.
        max: u64,
        /// Columns.
        width: usize,
        /// Rows.
        height: usize,
    },
    /// An inflation radius must be zero or positive (infinity allowed), not NaN.
    #[error("inflation radius {radius_m} m is not a non-negative number")]
    BadRadius {
        /// The rejected radius.
        radius_m: f64,
    },
    /// A coordinate outside the grid.
    #[error("cell ({x}, {y}) is outside the {width}x{height} grid")]
    OutOfBounds {
        /// Column.
        x: i64,
        /// Row (from the bottom, or from the top for top-left conversions).
        y: i64,
        /// Columns.
        width: usize,
        /// Rows.
        height: usize,
    },
}
