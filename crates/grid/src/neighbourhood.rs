//! The 8-neighbourhood and the rule for diagonal moves.

use crate::{GridCoord, OccupancyGrid};

/// Whether a diagonal step may pass between two blocked corners.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum DiagonalRule {
    /// A diagonal needs both orthogonal neighbours free (robotics, MovingAI). The default.
    #[default]
    NoCornerCutting,
    /// A diagonal needs only both end cells free (the classic grid-ACO code).
    CornerCutting,
}

impl DiagonalRule {
    /// The name used on the command line and in reports.
    pub fn name(self) -> &'static str {
        match self {
            DiagonalRule::NoCornerCutting => "no-corner-cutting",
            DiagonalRule::CornerCutting => "corner-cutting",
        }
    }
}

impl std::fmt::Display for DiagonalRule {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for DiagonalRule {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "no-corner-cutting" => Ok(DiagonalRule::NoCornerCutting),
            "corner-cutting" => Ok(DiagonalRule::CornerCutting),
            other => Err(format!(
                "unknown diagonal rule `{other}` (expected no-corner-cutting or corner-cutting)"
            )),
        }
    }
}

/// One of the eight moves.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Move {
    /// Column change.
    pub dx: i64,
    /// Row change (up is positive).
    pub dy: i64,
    /// Step length in cells: 1 or √2 (Eq. 18–19).
    pub length_cells: f64,
}

/// The eight moves in a fixed order (counter-clockwise from east), which fixes every search's
/// tie-breaking.
pub const MOVES: [Move; 8] = [
    Move {
        dx: 1,
        dy: 0,
        length_cells: 1.0,
    },
    Move {
        dx: 1,
        dy: 1,
        length_cells: std::f64::consts::SQRT_2,
    },
    Move {
        dx: 0,
        dy: 1,
        length_cells: 1.0,
    },
    Move {
        dx: -1,
        dy: 1,
        length_cells: std::f64::consts::SQRT_2,
    },
    Move {
        dx: -1,
        dy: 0,
        length_cells: 1.0,
    },
    Move {
        dx: -1,
        dy: -1,
        length_cells: std::f64::consts::SQRT_2,
    },
    Move {
        dx: 0,
        dy: -1,
        length_cells: 1.0,
    },
    Move {
        dx: 1,
        dy: -1,
        length_cells: std::f64::consts::SQRT_2,
    },
];

impl OccupancyGrid {
    /// True when the step `m` from `from` lands on a free cell and obeys `rule`.
    pub fn can_step(&self, from: GridCoord, m: Move, rule: DiagonalRule) -> bool {
        let (x, y) = (from.x as i64, from.y as i64);
        if !self.is_free_at(x + m.dx, y + m.dy) {
            return false;
        }
        if m.dx != 0 && m.dy != 0 && rule == DiagonalRule::NoCornerCutting {
            return self.is_free_at(x + m.dx, y) && self.is_free_at(x, y + m.dy);
        }
        true
    }

    /// The free neighbours of `c` reachable in one step under `rule`, with step lengths in cells,
    /// in the order of [`MOVES`].
    pub fn neighbours(
        &self,
        c: GridCoord,
        rule: DiagonalRule,
    ) -> impl Iterator<Item = (GridCoord, f64)> + '_ {
        MOVES
            .iter()
            .filter(move |&&m| self.can_step(c, m, rule))
            .map(move |&m| {
                (
                    GridCoord::new((c.x as i64 + m.dx) as usize, (c.y as i64 + m.dy) as usize),
                    m.length_cells,
                )
            })
    }

    /// Number of free cells among the 8 neighbours of `c` (ignoring the diagonal rule), as used
    /// by the non-uniform initial pheromone of Eq. 6–7.
    pub fn free_neighbour_count(&self, c: GridCoord) -> usize {
        MOVES
            .iter()
            .filter(|m| self.is_free_at(c.x as i64 + m.dx, c.y as i64 + m.dy))
            .count()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::CellState::{Free as F, Occupied as O};

    /// ```text
    /// # .
    /// . #
    /// ```
    /// From the bottom-left, the diagonal to the top-right passes between two blocked corners.
    #[test]
    fn corner_case_differs_between_the_rules() {
        let g = OccupancyGrid::from_rows_top_first(2, 2, 1.0, vec![O, F, F, O]).unwrap();
        let from = GridCoord::new(0, 0);
        let no_cut: Vec<_> = g.neighbours(from, DiagonalRule::NoCornerCutting).collect();
        let cut: Vec<_> = g.neighbours(from, DiagonalRule::CornerCutting).collect();
        assert!(no_cut.is_empty());
        assert_eq!(cut, vec![(GridCoord::new(1, 1), std::f64::consts::SQRT_2)]);
    }

    #[test]
    fn one_blocked_corner_also_blocks_the_diagonal_without_cutting() {
        let g = OccupancyGrid::from_rows_top_first(2, 2, 1.0, vec![F, F, O, F]).unwrap();
        // bottom-left is O; from bottom-right (1,0) to top-left (0,1) passes the O corner.
        let from = GridCoord::new(1, 0);
        let no_cut: Vec<_> = g
            .neighbours(from, DiagonalRule::NoCornerCutting)
            .map(|n| n.0)
            .collect();
        assert_eq!(no_cut, vec![GridCoord::new(1, 1)]);
        let cut: Vec<_> = g
            .neighbours(from, DiagonalRule::CornerCutting)
            .map(|n| n.0)
            .collect();
        assert_eq!(cut, vec![GridCoord::new(1, 1), GridCoord::new(0, 1)]);
    }

    #[test]
    fn rule_names_parse_back() {
        for r in [DiagonalRule::NoCornerCutting, DiagonalRule::CornerCutting] {
            assert_eq!(r.name().parse::<DiagonalRule>().unwrap(), r);
        }
        assert!("diagonal".parse::<DiagonalRule>().is_err());
    }
}
