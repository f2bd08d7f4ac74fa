//! The 0/1 matrix text of the grid-ACO literature.
//!
//! Rows are given top row first (MATLAB's `G(1,:)` is the top of the map); `0` is a free cell,
//! `1` an occupied one; one cell is 1.0 m. Accepted forms:
//! - one row per line, values separated by spaces, tabs or commas, or not separated at all
//!   (`0010`); a `;` also ends a row;
//! - a MATLAB literal `G=[ ... ];` (any name, or none), rows separated by newlines and/or `;`,
//!   possibly spread over many lines;
//! - comment lines starting with `#` or `%`; a `#` or `%` also starts a comment at the end of a
//!   line.
//!
//! [`write_matrix`] writes the space-separated form, optionally under `#` header lines.

use std::path::Path;

use super::{MapError, Src, last_line, numbered_lines, read_text, shown};
use crate::{CellState, GridCoord, OccupancyGrid};

/// Cell side of matrix maps, m.
pub const MATRIX_RESOLUTION_M: f64 = 1.0;

#[derive(Debug, Clone, Copy, PartialEq)]
enum Mode {
    /// No `[` seen: every line is a row.
    Plain,
    /// Inside `[ ... ]`, opened on this line.
    Inside(usize),
    /// After the closing `]`: only comments and blank lines may follow.
    After,
}

/// Parses matrix text; `source` names it in errors.
pub fn parse_matrix(text: &str, source: &str) -> Result<OccupancyGrid, MapError> {
    let src = Src::new(source);
    let mut mode = Mode::Plain;
    let mut width = None;
    let mut rows = 0usize;
    let mut cells = Vec::new();
    for (line, raw) in numbered_lines(text) {
        let content = match raw.find(['#', '%']) {
            Some(i) => &raw[..i],
            None => raw,
        };
        let body = match mode {
            Mode::Plain => match content.find('[') {
                Some(open) => {
                    let name = content[..open].trim();
                    let name = name.strip_suffix('=').map(str::trim);
                    let valid_name = |n: &str| {
                        n.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
                            && !n.starts_with(|c: char| c.is_ascii_digit())
                    };
                    let prefix_ok = match name {
                        Some(n) => !n.is_empty() && valid_name(n),
                        None => content[..open].trim().is_empty(),
                    };
                    if !prefix_ok {
                        return Err(src.syntax(
                            line,
                            format!(
                                "expected `NAME=[` before the matrix, found {}",
                                shown(content[..open].trim())
                            ),
                        ));
                    }
                    if rows > 0 {
                        return Err(src.syntax(line, "`[` after matrix rows"));
                    }
                    mode = Mode::Inside(line);
                    &content[open + 1..]
                }
                None => content,
            },
            Mode::Inside(_) => content,
            Mode::After => {
                if !content.trim().is_empty() {
                    return Err(src.syntax(
                        line,
                        format!("text after the closing `]`: {}", shown(content.trim())),
                    ));
                }
                continue;
            }
        };
        let body = match (mode, body.find(']')) {
            (Mode::Inside(_), Some(close)) => {
                let tail = body[close + 1..].trim();
                if !(tail.is_empty() || tail == ";") {
                    return Err(
                        src.syntax(line, format!("text after the closing `]`: {}", shown(tail)))
                    );
                }
                mode = Mode::After;
                &body[..close]
            }
            (Mode::Plain, Some(_)) => {
                return Err(src.syntax(line, "`]` without an opening `[`"));
            }
            _ => body,
        };
        for segment in body.split(';') {
            let mut count = 0usize;
            for token in segment
                .split(|c: char| c.is_whitespace() || c == ',')
                .filter(|t| !t.is_empty())
            {
                for ch in token.chars() {
                    cells.push(match ch {
                        '0' => CellState::Free,
                        '1' => CellState::Occupied,
                        _ => {
                            return Err(src
                                .syntax(line, format!("expected 0 or 1, found {}", shown(token))));
                        }
                    });
                    count += 1;
                }
            }
            if count == 0 {
                continue;
            }
            rows += 1;
            match width {
                None => width = Some(count),
                Some(w) if w != count => {
                    return Err(src.syntax(
                        line,
                        format!("ragged rows: row {rows} has {count} values, row 1 has {w}"),
                    ));
                }
                Some(_) => {}
            }
        }
    }
    if let Mode::Inside(open) = mode {
        return Err(src.syntax(
            last_line(text),
            format!("`[` opened on line {open} is never closed"),
        ));
    }
    let Some(width) = width else {
        return Err(src.syntax(last_line(text), "no matrix rows"));
    };
    OccupancyGrid::from_rows_top_first(width, rows, MATRIX_RESOLUTION_M, cells)
        .map_err(|e| src.grid(e))
}

/// Reads a matrix file (see [`parse_matrix`]).
pub fn read_matrix(path: &Path) -> Result<OccupancyGrid, MapError> {
    parse_matrix(&read_text(path)?, &path.display().to_string())
}

/// The grid as space-separated 0/1 rows, top row first. Unknown cells are written as `1`: the
/// format has no unknown, and planners treat unknown as not traversable. Resolution and origin are
/// not stored.
pub fn write_matrix(grid: &OccupancyGrid) -> String {
    write_matrix_with_header(grid, &[])
}

/// Like [`write_matrix`], under `# ` comment lines (one per line of each header entry).
pub fn write_matrix_with_header(grid: &OccupancyGrid, header_lines: &[&str]) -> String {
    let mut out = String::with_capacity(grid.len() * 2 + 64);
    for entry in header_lines {
        for l in entry.lines() {
            out.push_str("# ");
            out.push_str(l);
            out.push('\n');
        }
    }
    for y in (0..grid.height()).rev() {
        for x in 0..grid.width() {
            if x > 0 {
                out.push(' ');
            }
            out.push(if grid.is_free(GridCoord::new(x, y)) {
                '0'
            } else {
                '1'
            });
        }
        out.push('\n');
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Parses `input` and compares the rows (top first, `0`/`1`, no separators) or the error
    /// message with `expected`.
    fn check(input: &str, expected: &str) {
        let got = match parse_matrix(input, "t.txt") {
            Ok(g) => write_matrix(&g).replace(' ', ""),
            Err(e) => format!("error: {e}"),
        };
        assert_eq!(got.trim_end(), expected.trim_end(), "input:\n{input}");
    }

    #[test]
    fn separators_of_every_kind() {
        check("0 0 1\n1 0 0\n", "001\n100");
        check("0,0,1\n1, 0 ,0\n", "001\n100");
        check("001\n100\n", "001\n100");
        check("0\t01\n1 00\r\n", "001\n100");
        check("0 0 1; 1 0 0\n", "001\n100");
    }

    #[test]
    fn first_row_is_the_top() {
        let g = parse_matrix("1 0\n0 0\n", "t.txt").unwrap();
        assert_eq!((g.width(), g.height()), (2, 2));
        assert_eq!(g.get(GridCoord::new(0, 1)), CellState::Occupied);
        assert_eq!(g.get(GridCoord::new(0, 0)), CellState::Free);
        assert_eq!(g.resolution_m(), 1.0);
    }

    #[test]
    fn comments_and_matlab_bodies() {
        check(
            "# our map\n% a matlab comment\n\n0 1\n1 0 # trailing\n",
            "01\n10",
        );
        check("G=[0 0 1;\n   1 0 0;];\n", "001\n100");
        check("G = [0 0 1; 1 0 0];", "001\n100");
        check("[001\n100]", "001\n100");
        check(
            "% header\nG=[0 0 1 % first row\n 1 0 0\r\n 0 1 0;\n];\n\n",
            "001\n100\n010",
        );
        check("map_2=[0 1;1 0;];", "01\n10");
    }

    #[test]
    fn malformed_matrices_are_rejected_with_file_and_line() {
        check(
            "0 0 1\n1 0\n",
            "error: t.txt:2: ragged rows: row 2 has 2 values, row 1 has 3",
        );
        check(
            "0 0 1\n1 2 0\n",
            "error: t.txt:2: expected 0 or 1, found \"2\"",
        );
        check(
            "0 0 1\n1 0 x0\n",
            "error: t.txt:2: expected 0 or 1, found \"x0\"",
        );
        check("# only a header\n\n", "error: t.txt:2: no matrix rows");
        check("", "error: t.txt:1: no matrix rows");
        check(
            "G=[0 1;\n1 0;\n",
            "error: t.txt:2: `[` opened on line 1 is never closed",
        );
        check(
            "G=[0 1;1 0];\n0 1\n",
            "error: t.txt:2: text after the closing `]`: \"0 1\"",
        );
        check(
            "G=[0 1;1 0] x\n",
            "error: t.txt:1: text after the closing `]`: \"x\"",
        );
        check("0 1\n1 0]\n", "error: t.txt:2: `]` without an opening `[`");
        check("0 1\nG=[1 0]\n", "error: t.txt:2: `[` after matrix rows");
        check(
            "G = zeros(2); [0 1]\n",
            "error: t.txt:1: expected `NAME=[` before the matrix, found \"G = zeros(2);\"",
        );
    }

    #[test]
    fn writer_round_trips_and_writes_header_lines() {
        let text = "0 1 0\n1 1 0\n";
        let g = parse_matrix(text, "t.txt").unwrap();
        assert_eq!(write_matrix(&g), text);
        let with = write_matrix_with_header(&g, &["20x20 trap", "cells: 1 free\nsecond"]);
        assert_eq!(
            with,
            "# 20x20 trap\n# cells: 1 free\n# second\n0 1 0\n1 1 0\n"
        );
        assert_eq!(parse_matrix(&with, "t.txt").unwrap(), g);
    }

    #[test]
    fn unknown_cells_are_written_as_occupied() {
        let mut g = OccupancyGrid::new(2, 1, 1.0).unwrap();
        g.set(GridCoord::new(1, 0), CellState::Unknown).unwrap();
        assert_eq!(write_matrix(&g), "0 1\n");
    }
}
