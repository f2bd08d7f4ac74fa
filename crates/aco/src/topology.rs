//! The map as the colony sees it: flat per-cell arrays built once per plan.
//!
//! Cells are row-major indices (`u32`, row 0 at the bottom); a directed edge is
//! `cell * 8 + dir` with `dir` the index into [`MOVES`] (E, NE, N, NW, W, SW, S, SE). Which of
//! the eight moves are allowed from a cell under the request's diagonal rule is precomputed as
//! a bit mask, so an ant's step tests one bit per direction.

use antnav_grid::{DiagonalRule, GridCoord, MOVES, OccupancyGrid};

use super::schedule::start_target_turn_angle;

/// True for the diagonal directions (odd indices of [`MOVES`]).
pub(crate) fn is_diagonal(dir: usize) -> bool {
    dir & 1 == 1
}

/// The heading change between two directions in steps of π/4 (0..=4).
pub(crate) fn turn_class(previous: usize, next: usize) -> usize {
    let d = (next + 8 - previous) & 7;
    d.min(8 - d)
}

/// The precomputed map of one plan.
#[derive(Debug, Clone)]
pub(crate) struct Topology {
    /// Columns.
    pub width: usize,
    /// Number of cells.
    pub cells: usize,
    /// Index offset of each direction.
    pub offsets: [isize; 8],
    /// Allowed directions out of each cell (bit `dir`), under the diagonal rule.
    pub allowed: Vec<u8>,
    /// The allowed direction from each cell onto the goal, 8 where there is none.
    pub goal_dir: Vec<u8>,
    /// The neighbour of each cell in each direction (`cell * 8 + dir`), `cells` (a sentinel
    /// index one past the last cell) where the move is not allowed.
    pub neighbours: Vec<u32>,
    /// Start cell.
    pub start: u32,
    /// Goal cell.
    pub goal: u32,
    /// Euclidean distance from each cell centre to the goal's, cells (`d_jT`).
    pub d_goal: Vec<f64>,
    /// `d_ST`, cells.
    pub d_st: f64,
    /// Free cells among the 8 neighbours of each cell (`n` of Eq. 6).
    pub free_neighbours: Vec<u8>,
    /// Number of free cells of the map (`N` of Eq. 17).
    pub free_cells: usize,
    /// θ_j of Eq. 12 in the `s-j-t` reading, per cell (rad).
    pub theta_sjt: Vec<f64>,
    /// On maps at most [`ROW_TABU_MAX_WIDTH`] wide, each cell's place in a tabu list kept as
    /// one `u64` per row with a free row and column around the map: `(y + 1) << 8 | (x + 1)`
    /// (empty on wider maps).
    pub row_slot: Vec<u32>,
}

/// The widest map whose tabu list fits one `u64` per row (with a free column either side).
pub(crate) const ROW_TABU_MAX_WIDTH: usize = 62;

/// The position of the neighbour in direction `dir` in a 3×3 pattern of bits, `3 (dy + 1) +
/// (dx + 1)`.
const fn pattern_bit(dir: usize) -> u32 {
    let m = MOVES[dir];
    (3 * (m.dy + 1) + (m.dx + 1)) as u32
}

/// For every 3×3 pattern of marked cells around a cell (bit `3 (dy + 1) + (dx + 1)`), the
/// directions (bit `dir` of [`MOVES`]) onto marked cells.
pub(crate) const PATTERN_DIRS: [u8; 512] = {
    let mut t = [0u8; 512];
    let mut p = 0;
    while p < 512 {
        let mut d = 0;
        while d < 8 {
            if p >> pattern_bit(d) & 1 == 1 {
                t[p] |= 1 << d;
            }
            d += 1;
        }
        p += 1;
    }
    t
};

impl Topology {
    /// Builds the arrays for `grid`, `start`, `goal` under `rule`. Start and goal must be free
    /// cells of the grid (checked by `validate_request` before).
    pub fn new(
        grid: &OccupancyGrid,
        start: GridCoord,
        goal: GridCoord,
        rule: DiagonalRule,
    ) -> Self {
        let (w, h) = (grid.width(), grid.height());
        let cells = w * h;
        let mut offsets = [0isize; 8];
        for (o, m) in offsets.iter_mut().zip(MOVES.iter()) {
            *o = m.dx as isize + m.dy as isize * w as isize;
        }
        let mut allowed = vec![0u8; cells];
        let mut free_neighbours = vec![0u8; cells];
        let mut free_cells = 0;
        for y in 0..h {
            for x in 0..w {
                let c = GridCoord::new(x, y);
                let i = y * w + x;
                if !grid.is_free(c) {
                    continue;
                }
                free_cells += 1;
                let mut mask = 0u8;
                for (d, m) in MOVES.iter().enumerate() {
                    if grid.can_step(c, *m, rule) {
                        mask |= 1 << d;
                    }
                }
                allowed[i] = mask;
                free_neighbours[i] = grid.free_neighbour_count(c) as u8;
            }
        }
        let goal_cell = goal.y * w + goal.x;
        let mut goal_dir = vec![8u8; cells];
        for (i, gd) in goal_dir.iter_mut().enumerate() {
            if let Some(d) = (0..8).find(|&d| {
                allowed[i] & (1 << d) != 0 && i as isize + offsets[d] == goal_cell as isize
            }) {
                *gd = d as u8;
            }
        }
        let mut neighbours = vec![cells as u32; cells * 8];
        for (i, nb) in neighbours.chunks_exact_mut(8).enumerate() {
            for (d, n) in nb.iter_mut().enumerate() {
                if allowed[i] & (1 << d) != 0 {
                    *n = (i as isize + offsets[d]) as u32;
                }
            }
        }
        let row_slot = if w <= ROW_TABU_MAX_WIDTH {
            (0..cells)
                .map(|i| (((i / w + 1) << 8) | (i % w + 1)) as u32)
                .collect()
        } else {
            Vec::new()
        };
        let centre = |c: GridCoord| [c.x as f64 + 0.5, c.y as f64 + 0.5];
        let (s, t) = (centre(start), centre(goal));
        let mut d_goal = vec![0.0; cells];
        let mut theta_sjt = vec![0.0; cells];
        for (i, (dg, th)) in d_goal.iter_mut().zip(theta_sjt.iter_mut()).enumerate() {
            let j = centre(GridCoord::new(i % w, i / w));
            *dg = (j[0] - t[0]).hypot(j[1] - t[1]);
            *th = start_target_turn_angle(s, j, t);
        }
        Self {
            width: w,
            cells,
            offsets,
            allowed,
            goal_dir,
            neighbours,
            start: (start.y * w + start.x) as u32,
            goal: (goal.y * w + goal.x) as u32,
            d_goal,
            d_st: (s[0] - t[0]).hypot(s[1] - t[1]),
            free_neighbours,
            free_cells,
            theta_sjt,
            row_slot,
        }
    }

    /// Rows of the map.
    pub fn height(&self) -> usize {
        self.cells / self.width.max(1)
    }

    /// The mean number of allowed moves out of a free cell (0 on a map without moves).
    pub fn mean_allowed_moves(&self) -> f64 {
        let (n, total) = self
            .allowed
            .iter()
            .filter(|&&m| m != 0)
            .fold((0usize, 0u32), |(n, t), &m| (n + 1, t + m.count_ones()));
        if n == 0 {
            0.0
        } else {
            f64::from(total) / n as f64
        }
    }

    /// The eight entries of [`Topology::neighbours`] of `cell` (`None` past the last cell).
    #[inline]
    pub fn neighbours_of(&self, cell: usize) -> Option<&[u32; 8]> {
        self.neighbours.get(cell * 8..cell * 8 + 8)?.try_into().ok()
    }

    /// The neighbour of `cell` in direction `dir` (the move must be allowed).
    #[inline]
    pub fn step(&self, cell: u32, dir: usize) -> u32 {
        (cell as isize + self.offsets[dir]) as u32
    }

    /// The grid coordinate of `cell`.
    pub fn coord(&self, cell: u32) -> GridCoord {
        let i = cell as usize;
        GridCoord::new(i % self.width, i / self.width)
    }

    /// The direction of the move `from → to` between neighbours.
    #[cfg(test)]
    pub fn direction(&self, from: u32, to: u32) -> Option<usize> {
        let delta = to as isize - from as isize;
        (0..8).find(|&d| self.offsets[d] == delta && self.allowed[from as usize] & (1 << d) != 0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use antnav_grid::CellState::{Free as F, Occupied as O};

    #[test]
    fn masks_follow_the_diagonal_rule_and_turn_classes_are_symmetric() {
        // . #
        // . .
        let g = OccupancyGrid::from_rows_top_first(2, 2, 1.0, vec![F, O, F, F]).unwrap();
        let (s, t) = (GridCoord::new(0, 0), GridCoord::new(1, 0));
        let no_cut = Topology::new(&g, s, t, DiagonalRule::NoCornerCutting);
        // From (0,0): E and N only (NE is the occupied cell).
        assert_eq!(no_cut.allowed[0], 0b0000_0101);
        // From (1,0): N is occupied; NW passes the blocked corner (1,1): only without cutting.
        assert_eq!(no_cut.allowed[1], 0b0001_0000);
        let cut = Topology::new(&g, s, t, DiagonalRule::CornerCutting);
        assert_eq!(cut.allowed[1], 0b0001_1000);
        assert_eq!(no_cut.free_cells, 3);
        // Allowed moves: (0,0) E and N, (1,0) W, (0,1) S: 4 over 3 free cells.
        assert_eq!(no_cut.mean_allowed_moves(), 4.0 / 3.0);
        assert_eq!(no_cut.free_neighbours[0], 2);
        assert_eq!(no_cut.direction(0, 1), Some(0));
        assert_eq!(no_cut.step(1, 4), 0);
        assert_eq!(turn_class(0, 4), 4);
        assert_eq!(turn_class(7, 1), 2);
        assert_eq!(turn_class(1, 7), 2);
        assert_eq!(turn_class(3, 3), 0);
    }

    #[test]
    fn the_pattern_table_names_the_direction_of_each_marked_neighbour() {
        // Bits of the 3×3 pattern: row dy = -1 is bits 0-2, dy = 0 bits 3-5, dy = +1 bits 6-8.
        assert_eq!(PATTERN_DIRS[1 << 5], 1 << 0); // (1, 0): E
        assert_eq!(PATTERN_DIRS[1 << 8], 1 << 1); // (1, 1): NE
        assert_eq!(PATTERN_DIRS[1 << 7], 1 << 2); // (0, 1): N
        assert_eq!(PATTERN_DIRS[1 << 6], 1 << 3); // (-1, 1): NW
        assert_eq!(PATTERN_DIRS[1 << 3], 1 << 4); // (-1, 0): W
        assert_eq!(PATTERN_DIRS[1 << 0], 1 << 5); // (-1, -1): SW
        assert_eq!(PATTERN_DIRS[1 << 1], 1 << 6); // (0, -1): S
        assert_eq!(PATTERN_DIRS[1 << 2], 1 << 7); // (1, -1): SE
        // The centre is no direction; all nine bits give all eight directions.
        assert_eq!(PATTERN_DIRS[1 << 4], 0);
        assert_eq!(PATTERN_DIRS[511], 0xFF);
        let g = OccupancyGrid::new(3, 2, 1.0).unwrap();
        let t = Topology::new(
            &g,
            GridCoord::new(0, 0),
            GridCoord::new(2, 1),
            DiagonalRule::CornerCutting,
        );
        // Cell 5 = (2, 1): row slot 2, column slot 3.
        assert_eq!(t.row_slot[5], (2 << 8) | 3);
        assert_eq!(t.height(), 2);
    }
}
