//! Conversions between grid coordinates (row 0 at the bottom) and the top-left numberings used by
//! the paper (Eq. 1), text maps, MovingAI files and images.
//!
//! Eq. 1 of Li, Wei & Wu (2025) numbers cells n = 1..Mx·My from the top-left, left to right, then
//! top to bottom; the centre of cell n is x = ((n−1) mod Mx) + 0.5, y = My − ceil(n/Mx) + 0.5 with
//! the origin at the bottom-left (the printed `mod(n, Mx) − 0.5` is wrong for the last column; see
//! `docs/paper-notes.md`).

use crate::{GridCoord, GridError};

/// The grid coordinate of the paper's cell number `n` (Eq. 1) on a `width`×`height` grid.
pub fn coord_from_paper_number(
    width: usize,
    height: usize,
    n: u64,
) -> Result<GridCoord, GridError> {
    let max = (width as u64) * (height as u64);
    if n == 0 || n > max {
        return Err(GridError::CellNumberOutOfRange {
            number: n,
            max,
            width,
            height,
        });
    }
    let zero_based = n - 1;
    let col = (zero_based % width as u64) as usize;
    let row_from_top = (zero_based / width as u64) as usize;
    Ok(GridCoord::new(col, height - 1 - row_from_top))
}

/// The paper's cell number (Eq. 1) of `c` on a `width`×`height` grid.
pub fn paper_number_from_coord(
    width: usize,
    height: usize,
    c: GridCoord,
) -> Result<u64, GridError> {
    check(width, height, c.x as i64, c.y as i64)?;
    let row_from_top = (height - 1 - c.y) as u64;
    Ok(row_from_top * width as u64 + c.x as u64 + 1)
}

/// The centre of the paper's cell `n` in its unit frame (Eq. 1, our reading), cell side 1.
pub fn paper_centre_from_number(
    width: usize,
    height: usize,
    n: u64,
) -> Result<[f64; 2], GridError> {
    let c = coord_from_paper_number(width, height, n)?;
    Ok([c.x as f64 + 0.5, c.y as f64 + 0.5])
}

/// The grid coordinate of top-left `(row, col)` (row 0 at the top, as in images and MovingAI's
/// `(x, y)` with y = row).
pub fn coord_from_top_left(
    width: usize,
    height: usize,
    row: usize,
    col: usize,
) -> Result<GridCoord, GridError> {
    if row >= height || col >= width {
        return Err(GridError::OutOfBounds {
            x: col as i64,
            y: row as i64,
            width,
            height,
        });
    }
    Ok(GridCoord::new(col, height - 1 - row))
}

/// Top-left `(row, col)` of `c`.
pub fn top_left_from_coord(
    width: usize,
    height: usize,
    c: GridCoord,
) -> Result<(usize, usize), GridError> {
    check(width, height, c.x as i64, c.y as i64)?;
    Ok((height - 1 - c.y, c.x))
}

fn check(width: usize, height: usize, x: i64, y: i64) -> Result<(), GridError> {
    if x < 0 || y < 0 || x as u64 >= width as u64 || y as u64 >= height as u64 {
        return Err(GridError::OutOfBounds {
            x,
            y,
            width,
            height,
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_cells_1_20_381_400_on_20x20() {
        let cases = [(1, (0, 19)), (20, (19, 19)), (381, (0, 0)), (400, (19, 0))];
        for (n, (x, y)) in cases {
            let c = coord_from_paper_number(20, 20, n).unwrap();
            assert_eq!(c, GridCoord::new(x, y), "cell {n}");
            assert_eq!(paper_number_from_coord(20, 20, c).unwrap(), n);
        }
        // The paper's start (0.5, 19.5) and target (19.5, 0.5).
        assert_eq!(paper_centre_from_number(20, 20, 1).unwrap(), [0.5, 19.5]);
        assert_eq!(paper_centre_from_number(20, 20, 400).unwrap(), [19.5, 0.5]);
    }

    #[test]
    fn paper_cells_on_30x30_and_non_square() {
        assert_eq!(
            coord_from_paper_number(30, 30, 900).unwrap(),
            GridCoord::new(29, 0)
        );
        // 4 columns, 3 rows: cell 5 is the first cell of the second row from the top.
        assert_eq!(
            coord_from_paper_number(4, 3, 5).unwrap(),
            GridCoord::new(0, 1)
        );
        assert_eq!(
            coord_from_paper_number(4, 3, 4).unwrap(),
            GridCoord::new(3, 2)
        );
    }

    #[test]
    fn out_of_range_numbers_are_errors() {
        assert!(coord_from_paper_number(20, 20, 0).is_err());
        assert!(coord_from_paper_number(20, 20, 401).is_err());
        assert!(paper_number_from_coord(20, 20, GridCoord::new(20, 0)).is_err());
    }

    #[test]
    fn top_left_round_trip() {
        let c = coord_from_top_left(5, 3, 0, 4).unwrap();
        assert_eq!(c, GridCoord::new(4, 2));
        assert_eq!(top_left_from_coord(5, 3, c).unwrap(), (0, 4));
        assert!(coord_from_top_left(5, 3, 3, 0).is_err());
    }
}
