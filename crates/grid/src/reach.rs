//! Reachability: which free cells a start can reach under a diagonal rule.

use crate::{DiagonalRule, GridCoord, OccupancyGrid};

/// Cells reachable from `start` (breadth-first), as a row-major mask. A start that is not free
/// reaches nothing.
pub fn reachable_mask(grid: &OccupancyGrid, start: GridCoord, rule: DiagonalRule) -> Vec<bool> {
    let mut seen = vec![false; grid.len()];
    if !grid.is_free(start) {
        return seen;
    }
    let mut queue = std::collections::VecDeque::new();
    seen[grid.index(start)] = true;
    queue.push_back(start);
    while let Some(c) = queue.pop_front() {
        for (n, _) in grid.neighbours(c, rule) {
            let i = grid.index(n);
            if !seen[i] {
                seen[i] = true;
                queue.push_back(n);
            }
        }
    }
    seen
}

/// True when `goal` can be reached from `start` under `rule`.
pub fn is_reachable(
    grid: &OccupancyGrid,
    start: GridCoord,
    goal: GridCoord,
    rule: DiagonalRule,
) -> bool {
    grid.contains_coord(goal) && reachable_mask(grid, start, rule)[grid.index(goal)]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::CellState::{Free as F, Occupied as O};

    #[test]
    fn a_wall_separates_and_the_corner_rule_matters() {
        // # .
        // . #
        let g = OccupancyGrid::from_rows_top_first(2, 2, 1.0, vec![O, F, F, O]).unwrap();
        let (a, b) = (GridCoord::new(0, 0), GridCoord::new(1, 1));
        assert!(!is_reachable(&g, a, b, DiagonalRule::NoCornerCutting));
        assert!(is_reachable(&g, a, b, DiagonalRule::CornerCutting));
        assert!(!is_reachable(
            &g,
            GridCoord::new(1, 0),
            b,
            DiagonalRule::CornerCutting
        ));
    }
}
