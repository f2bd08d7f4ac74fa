//! Coarse-to-fine colony (hierarchical ACO), the `coarse` option: off by default, and with
//! `coarse = auto` it acts only on maps of more than `coarse-max-cells` cells.
//!
//! This is not the paper's algorithm. The paper's colony (Eq. 2–17) runs unchanged, but on a
//! coarse graph of the map; the fine path is then found by an **exact search restricted to a
//! corridor** around the colony's route. The colony chooses the route (which rooms, corridors
//! and gaps it goes through); the exact search only places it on the fine cells inside that
//! corridor, so the result is as good as the route the ants found, and no better than the
//! corridor allows.
//!
//! 1. **Blocks.** The map is cut into `f × f` blocks, `f` the smallest factor ≥ 2 whose lattice
//!    (below) has at most `coarse-max-cells` cells when the blocks start at column and row 0.
//!    The block grid is then shifted so that the column (row) residue mod `f` with the most
//!    blocked cells is every block's first column (row): thin walls on a regular pitch, as in
//!    room maps, lie on block borders instead of cutting blocks in two (the shift can add one
//!    block per axis).
//! 2. **The block's component.** Each block keeps one 8-connected component (under the
//!    request's diagonal rule, inside the block) of its free cells: the largest (ties: the one
//!    met first in row-major order), or the one holding S (T) in S's (T's) block. A block
//!    without free cells is blocked.
//! 3. **Lattice.** The colony's grid has `(2 bw − 1) × (2 bh − 1)` cells: block (i, j) is the
//!    node cell (2i, 2j); the cell between two side-by-side blocks is free iff a legal fine
//!    step joins their components across the border; the cell between four blocks is free
//!    iff the four blocks and their four borders are. Every lattice path is so backed by fine
//!    paths through the kept components (no connection is invented), while a connection is
//!    lost only where it runs through cells outside the kept components. Its resolution is
//!    `f / 2` fine cells, so lengths in the colony's iteration statistics are roughly metres.
//! 4. **Colony.** The configuration (without `coarse`) plans from S's node to T's node on the
//!    lattice, with the same seed and budget.
//! 5. **Refinement.** The corridor is every fine cell of the blocks the best lattice route
//!    touches and of the blocks within Chebyshev distance r of them (r = 1). An exact search
//!    over (cell, heading) states inside the corridor returns the shortest path (Eq. 18–19,
//!    octile A*) and, among equally short ones, the one with the fewest turns (a heading change
//!    at a point, as [`antnav_grid::path::count_turns`] counts). When the corridor does not
//!    connect S and T, r doubles up to [`MAX_CORRIDOR_RADIUS_BLOCKS`]. With `turn-smoothing`
//!    the search runs once more in the corridor plus the band of `turn-band-cells` around the
//!    path found (never longer; fewer turns where the band holds a straighter shortest path).
//! 6. **Finer levels.** When a level gives no fine path (its lattice does not connect S's and
//!    T's nodes, which a breadth-first search checks before any ant walks, or no ant reaches
//!    T's node, or no corridor connects S and T), the blocks shrink by one cell (`f − 1`,
//!    aligned as in step 1) and the level is tried again, while the lattice has at most a
//!    quarter of the map's cells and `f > 2`. Kept components lose connections where a block
//!    holds pieces of several corridors (a maze whose corridors are narrower than the blocks);
//!    a block side equal to the maze's pitch puts its walls on block borders. After the last
//!    level the colony runs on the fine map as without the option.
//!
//! A `max_expansions` budget holds for the whole plan: each level gets what the levels before
//! it left, and within a level the corridor searches count against it with the colony's
//! steps. It is checked between searches, as the colony checks it between iterations: once it
//! is spent, a path already found is returned without the wider search of `turn-smoothing`,
//! and a level without one ends with [`PlanError::BudgetExhausted`] instead of a wider
//! corridor.
//!
//! The outcome's statistics are those of the lattice colony of the level that gave the path
//! (iterations, failed ants); its `nodes_expanded` adds to that colony's steps the steps of
//! the colonies of the levels that gave none and the refinement's expansions of every level
//! tried. Observers get the lattice colony's iterations on the
//! fine map: its paths through the fine cells its lattice cells stand for (a block's centre
//! for a node, the next block's first column or row for a border: a polyline to draw, not a
//! path of neighbouring cells) and the pheromone of each block's node on every cell of the
//! block; the iteration statistics' lengths are the lattice's (`f / 2` fine cells per cell).
//! Everything is deterministic: the blocks, the lattice and the search depend on the map and
//! the request only, the colony on the seed as usual.

use antnav_plan::{ParamError, Stopped};
use std::cmp::Ordering;
use std::collections::{BinaryHeap, VecDeque};

use antnav_grid::reach::is_reachable;
use antnav_grid::{CellState, DiagonalRule, GridCoord, MOVES, OccupancyGrid};

use super::config::AcoConfig;
use super::turns::Cost;
use antnav_grid::path::count_turns;
use antnav_plan::{
    IterationSnapshot, PlanError, PlanObserver, PlanOutcome, PlanRequest, PlanStats,
    validate_request,
};

/// The corridor radius (blocks) beyond which the refinement gives up and the fine colony runs.
pub const MAX_CORRIDOR_RADIUS_BLOCKS: usize = 4;

/// The block partition of a fine map.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) struct Blocks {
    /// Block side, fine cells.
    pub factor: usize,
    /// Fine column x lies in block `(x + shift_x) / factor`.
    pub shift_x: usize,
    /// Fine row y lies in block row `(y + shift_y) / factor`.
    pub shift_y: usize,
    /// Block columns.
    pub bw: usize,
    /// Block rows.
    pub bh: usize,
    width: usize,
    height: usize,
}

impl Blocks {
    /// The partition of `grid` for a lattice of at most about `max_cells` cells (module docs,
    /// step 1).
    pub fn choose(grid: &OccupancyGrid, max_cells: usize) -> Self {
        let (w, h) = (grid.width(), grid.height());
        let lattice = |f: usize| (2 * w.div_ceil(f) - 1) * (2 * h.div_ceil(f) - 1);
        let mut factor = 2;
        while lattice(factor) > max_cells && factor < w.max(h) {
            factor += 1;
        }
        Self::aligned(grid, factor)
    }

    /// Blocks of side `factor`, shifted so that the column (row) residue with the most blocked
    /// cells is every block's first column (row) (module docs, step 1).
    pub fn aligned(grid: &OccupancyGrid, factor: usize) -> Self {
        let (w, h) = (grid.width(), grid.height());
        // Blocked cells per column and row residue.
        let (mut by_x, mut by_y) = (vec![0usize; factor], vec![0usize; factor]);
        for (i, s) in grid.cells().iter().enumerate() {
            if *s != CellState::Free {
                by_x[(i % w) % factor] += 1;
                by_y[(i / w) % factor] += 1;
            }
        }
        let best = |counts: &[usize]| {
            let mut r = 0;
            for (i, &c) in counts.iter().enumerate() {
                if c > counts[r] {
                    r = i;
                }
            }
            r
        };
        Self::with_shift(w, h, factor, best(&by_x), best(&by_y))
    }

    /// Blocks of side `factor` whose first column (row) is the fine residue `first_x`
    /// (`first_y`) mod `factor`.
    pub fn with_shift(w: usize, h: usize, factor: usize, first_x: usize, first_y: usize) -> Self {
        let shift_x = (factor - first_x % factor) % factor;
        let shift_y = (factor - first_y % factor) % factor;
        Self {
            factor,
            shift_x,
            shift_y,
            bw: (w - 1 + shift_x) / factor + 1,
            bh: (h - 1 + shift_y) / factor + 1,
            width: w,
            height: h,
        }
    }

    /// The block of a fine cell.
    pub fn of(&self, c: GridCoord) -> (usize, usize) {
        (
            (c.x + self.shift_x) / self.factor,
            (c.y + self.shift_y) / self.factor,
        )
    }

    /// The fine columns of block column `bx` (half-open).
    fn xs(&self, bx: usize) -> (usize, usize) {
        span(bx, self.factor, self.shift_x, self.width)
    }

    /// The fine rows of block row `by` (half-open).
    fn ys(&self, by: usize) -> (usize, usize) {
        span(by, self.factor, self.shift_y, self.height)
    }
}

fn span(b: usize, f: usize, shift: usize, n: usize) -> (usize, usize) {
    ((b * f).saturating_sub(shift), ((b + 1) * f - shift).min(n))
}

/// No component.
const NONE: u32 = u32::MAX;

/// The lattice of module docs step 3 and what it was built from.
#[derive(Debug, Clone)]
pub(crate) struct Lattice {
    pub blocks: Blocks,
    /// The colony's grid.
    pub grid: OccupancyGrid,
    /// The lattice cells of S's and T's blocks.
    pub start: GridCoord,
    pub goal: GridCoord,
}

impl Lattice {
    #[cfg(test)]
    /// Builds the lattice of `request` (module docs, steps 1–3).
    pub fn build(request: &PlanRequest<'_>, max_cells: usize) -> Result<Self, PlanError> {
        Self::build_on(request, Blocks::choose(request.grid, max_cells))
    }

    /// The lattice of `request` on the partition `blocks` (module docs, steps 2–3).
    pub fn build_on(request: &PlanRequest<'_>, blocks: Blocks) -> Result<Self, PlanError> {
        let grid = request.grid;
        let rule = request.diagonal;
        let (w, (bw, bh)) = (grid.width(), (blocks.bw, blocks.bh));
        // Component labels per fine cell (within its block), and each block's kept one.
        let mut label = vec![NONE; grid.len()];
        let mut kept = vec![NONE; bw * bh];
        let mut next = 0u32;
        let mut queue = VecDeque::new();
        let (bs, bt) = (blocks.of(request.start), blocks.of(request.goal));
        for by in 0..bh {
            for bx in 0..bw {
                let ((x0, x1), (y0, y1)) = (blocks.xs(bx), blocks.ys(by));
                let mut largest = (0usize, NONE);
                for y in y0..y1 {
                    for x in x0..x1 {
                        let i = y * w + x;
                        if label[i] != NONE || grid.cells()[i] != CellState::Free {
                            continue;
                        }
                        let id = next;
                        next += 1;
                        label[i] = id;
                        queue.push_back(GridCoord::new(x, y));
                        let mut size = 0usize;
                        while let Some(c) = queue.pop_front() {
                            size += 1;
                            for m in MOVES {
                                if !grid.can_step(c, m, rule) {
                                    continue;
                                }
                                let (nx, ny) =
                                    ((c.x as i64 + m.dx) as usize, (c.y as i64 + m.dy) as usize);
                                if nx < x0 || nx >= x1 || ny < y0 || ny >= y1 {
                                    continue;
                                }
                                let j = ny * w + nx;
                                if label[j] == NONE {
                                    label[j] = id;
                                    queue.push_back(GridCoord::new(nx, ny));
                                }
                            }
                        }
                        if size > largest.0 {
                            largest = (size, id);
                        }
                    }
                }
                kept[by * bw + bx] = largest.1;
            }
        }
        // S's and T's blocks keep the component of S and T (S first when they share one).
        kept[bt.1 * bw + bt.0] = label[grid.index(request.goal)];
        kept[bs.1 * bw + bs.0] = label[grid.index(request.start)];

        let (lw, lh) = (2 * bw - 1, 2 * bh - 1);
        let mut cells = vec![CellState::Occupied; lw * lh];
        for by in 0..bh {
            for bx in 0..bw {
                if kept[by * bw + bx] != NONE {
                    cells[2 * by * lw + 2 * bx] = CellState::Free;
                }
            }
        }
        let is_kept = |x: usize, y: usize, k: u32| k != NONE && label[y * w + x] == k;
        // Borders between side-by-side blocks.
        for by in 0..bh {
            for bx in 0..bw {
                let ka = kept[by * bw + bx];
                if ka == NONE {
                    continue;
                }
                let ((x0, x1), (y0, y1)) = (blocks.xs(bx), blocks.ys(by));
                if bx + 1 < bw {
                    let kb = kept[by * bw + bx + 1];
                    let x = x1 - 1;
                    let joined = (y0..y1).any(|y| {
                        is_kept(x, y, ka)
                            && MOVES.iter().any(|m| {
                                m.dx == 1
                                    && grid.can_step(GridCoord::new(x, y), *m, rule)
                                    && is_kept(x + 1, (y as i64 + m.dy) as usize, kb)
                            })
                    });
                    if joined {
                        cells[2 * by * lw + 2 * bx + 1] = CellState::Free;
                    }
                }
                if by + 1 < bh {
                    let kb = kept[(by + 1) * bw + bx];
                    let y = y1 - 1;
                    let joined = (x0..x1).any(|x| {
                        is_kept(x, y, ka)
                            && MOVES.iter().any(|m| {
                                m.dy == 1
                                    && grid.can_step(GridCoord::new(x, y), *m, rule)
                                    && is_kept((x as i64 + m.dx) as usize, y + 1, kb)
                            })
                    });
                    if joined {
                        cells[(2 * by + 1) * lw + 2 * bx] = CellState::Free;
                    }
                }
            }
        }
        // Cells between four blocks.
        for ly in (1..lh).step_by(2) {
            for lx in (1..lw).step_by(2) {
                let free = |x: usize, y: usize| cells[y * lw + x] == CellState::Free;
                if free(lx - 1, ly - 1)
                    && free(lx + 1, ly - 1)
                    && free(lx - 1, ly + 1)
                    && free(lx + 1, ly + 1)
                    && free(lx, ly - 1)
                    && free(lx, ly + 1)
                    && free(lx - 1, ly)
                    && free(lx + 1, ly)
                {
                    cells[ly * lw + lx] = CellState::Free;
                }
            }
        }
        let resolution_m = grid.resolution_m() * blocks.factor as f64 / 2.0;
        let lattice =
            OccupancyGrid::from_cells(lw, lh, resolution_m, cells).map_err(|e| ParamError {
                name: "coarse-max-cells",
                reason: format!("the coarse lattice cannot be built: {e}"),
            })?;
        Ok(Self {
            grid: lattice,
            start: GridCoord::new(2 * bs.0, 2 * bs.1),
            goal: GridCoord::new(2 * bt.0, 2 * bt.1),
            blocks,
        })
    }

    /// The blocks a lattice route touches (a node cell its block, a border cell the two or
    /// four blocks around it), widened by `radius_blocks` (Chebyshev), as a block mask.
    pub fn corridor_blocks(&self, route: &[GridCoord], radius_blocks: usize) -> Vec<bool> {
        let (bw, bh) = (self.blocks.bw, self.blocks.bh);
        let mut mask = vec![false; bw * bh];
        let r = radius_blocks;
        for c in route {
            let (bx0, bx1) = (c.x / 2, c.x.div_ceil(2));
            let (by0, by1) = (c.y / 2, c.y.div_ceil(2));
            for by in by0.saturating_sub(r)..=(by1 + r).min(bh - 1) {
                for bx in bx0.saturating_sub(r)..=(bx1 + r).min(bw - 1) {
                    mask[by * bw + bx] = true;
                }
            }
        }
        mask
    }

    /// Whether the fine cell `c` lies in a block of `mask`.
    fn in_mask(&self, mask: &[bool], c: GridCoord) -> bool {
        let (bx, by) = self.blocks.of(c);
        mask[by * self.blocks.bw + bx]
    }
}

/// The fine cells within Chebyshev distance `band_cells` of a cell of `path`, row-major.
fn band_mask(grid: &OccupancyGrid, path: &[GridCoord], band_cells: usize) -> Vec<bool> {
    let (w, h) = (grid.width(), grid.height());
    let mut band = vec![false; grid.len()];
    for c in path {
        let (x0, x1) = (
            c.x.saturating_sub(band_cells),
            (c.x + band_cells).min(w - 1),
        );
        let (y0, y1) = (
            c.y.saturating_sub(band_cells),
            (c.y + band_cells).min(h - 1),
        );
        for y in y0..=y1 {
            band[y * w + x0..=y * w + x1].fill(true);
        }
    }
    band
}

/// One open entry of the corridor search: f = g + h as exact move counts, then turns (the
/// order of [`Cost`]), then the state.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct Open {
    f: Cost,
    state: u32,
}

impl Ord for Open {
    fn cmp(&self, other: &Self) -> Ordering {
        // Reversed: BinaryHeap is a max-heap.
        other.f.cmp(&self.f).then(other.state.cmp(&self.state))
    }
}

impl PartialOrd for Open {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

/// The shortest path (Eq. 18–19) from `start` to `goal` through free cells `allowed` accepts,
/// and among the shortest the one with the fewest turns: A* with the octile heuristic over
/// (cell, heading of the move into it) states, comparing (length, turns) in that order.
/// Lengths, and the keys of the open list, are kept as counts of straight and diagonal moves
/// and compared exactly ([`Cost`]), so equal lengths compare equal and no rounding reorders
/// the open list.
/// Returns the path and the number of states expanded; `None` when `allowed` does not connect
/// them.
pub(crate) fn shortest_fewest_turns(
    grid: &OccupancyGrid,
    rule: DiagonalRule,
    start: GridCoord,
    goal: GridCoord,
    allowed: impl Fn(GridCoord) -> bool,
) -> (Option<Vec<GridCoord>>, u64) {
    // Compact numbering of the allowed free cells (found from S by flood fill).
    let w = grid.width();
    let mut local = vec![NONE; grid.len()];
    let mut cells: Vec<GridCoord> = Vec::new();
    if !(grid.is_free(start) && allowed(start) && grid.is_free(goal) && allowed(goal)) {
        return (None, 0);
    }
    local[grid.index(start)] = 0;
    cells.push(start);
    let mut head = 0;
    while head < cells.len() {
        let c = cells[head];
        head += 1;
        for m in MOVES {
            if grid.can_step(c, m, rule) {
                let n = GridCoord::new((c.x as i64 + m.dx) as usize, (c.y as i64 + m.dy) as usize);
                let i = n.y * w + n.x;
                if local[i] == NONE && allowed(n) {
                    local[i] = cells.len() as u32;
                    cells.push(n);
                }
            }
        }
    }
    if local[grid.index(goal)] == NONE {
        return (None, 0);
    }
    // State s = cell * 9 + heading (0..8 the index of the move into the cell, 8 at S).
    let n_states = cells.len() * 9;
    let mut straight = vec![u32::MAX; n_states];
    let mut diagonal = vec![u32::MAX; n_states];
    let mut turns = vec![u32::MAX; n_states];
    let mut parent = vec![NONE; n_states];
    let mut closed = vec![false; n_states];
    // The octile distance to T as move counts: |dx - dy| straight, min(dx, dy) diagonal.
    let h = |c: GridCoord| {
        let (dx, dy) = (c.x.abs_diff(goal.x) as u32, c.y.abs_diff(goal.y) as u32);
        (dx.abs_diff(dy), dx.min(dy))
    };
    let f = |st: u32, di: u32, turns: u32, c: GridCoord| {
        let (hs, hd) = h(c);
        Cost {
            straight: st + hs,
            diagonal: di + hd,
            turns,
        }
    };
    let mut open = BinaryHeap::new();
    let s0 = 8u32;
    straight[s0 as usize] = 0;
    diagonal[s0 as usize] = 0;
    turns[s0 as usize] = 0;
    open.push(Open {
        f: f(0, 0, 0, start),
        state: s0,
    });
    let mut expanded = 0u64;
    while let Some(Open { state, .. }) = open.pop() {
        let s = state as usize;
        if closed[s] {
            continue;
        }
        closed[s] = true;
        expanded += 1;
        let (ci, heading) = (s / 9, s % 9);
        let c = cells[ci];
        if c == goal {
            let mut path = Vec::new();
            let mut at = state;
            while at != NONE {
                path.push(cells[at as usize / 9]);
                at = parent[at as usize];
            }
            path.reverse();
            return (Some(path), expanded);
        }
        for (k, m) in MOVES.iter().enumerate() {
            if !grid.can_step(c, *m, rule) {
                continue;
            }
            let n = GridCoord::new((c.x as i64 + m.dx) as usize, (c.y as i64 + m.dy) as usize);
            let ni = local[n.y * w + n.x];
            if ni == NONE {
                continue;
            }
            let t = ns(ni, k);
            if closed[t] {
                continue;
            }
            let is_diagonal = m.dx != 0 && m.dy != 0;
            let (st, di) = (
                straight[s] + u32::from(!is_diagonal),
                diagonal[s] + u32::from(is_diagonal),
            );
            let tu = turns[s] + u32::from(heading != 8 && heading != k);
            let g = Cost {
                straight: st,
                diagonal: di,
                turns: tu,
            };
            let better = straight[t] == u32::MAX || {
                let old = Cost {
                    straight: straight[t],
                    diagonal: diagonal[t],
                    turns: turns[t],
                };
                g < old
            };
            if better {
                straight[t] = st;
                diagonal[t] = di;
                turns[t] = tu;
                parent[t] = state;
                open.push(Open {
                    f: f(st, di, tu, n),
                    state: t as u32,
                });
            }
        }
    }
    (None, expanded)
}

fn ns(cell: u32, heading: usize) -> usize {
    cell as usize * 9 + heading
}

/// Forwards the lattice colony's iterations to the caller's observer in fine-map terms
/// (module docs): paths through the fine cells that stand for their lattice cells, and the
/// pheromone of each block's node cell on every fine cell of the block.
struct OnFineMap<'a> {
    observer: &'a mut dyn PlanObserver,
    lattice: &'a Lattice,
    fine: &'a OccupancyGrid,
}

impl OnFineMap<'_> {
    /// The fine cell a lattice cell stands for: a node its block's centre, a border cell the
    /// first fine column (row) of the next block, along each axis.
    fn fine_cell(&self, c: GridCoord) -> GridCoord {
        let b = &self.lattice.blocks;
        let along = |l: usize, span: (usize, usize), n: usize| {
            if l.is_multiple_of(2) {
                (span.0 + span.1 - 1) / 2
            } else {
                span.1.min(n - 1)
            }
        };
        GridCoord::new(
            along(c.x, b.xs(c.x / 2), self.fine.width()),
            along(c.y, b.ys(c.y / 2), self.fine.height()),
        )
    }

    fn fine_path(&self, path: Option<&[GridCoord]>) -> Option<Vec<GridCoord>> {
        path.map(|p| p.iter().map(|&c| self.fine_cell(c)).collect())
    }
}

impl PlanObserver for OnFineMap<'_> {
    fn on_iteration(&mut self, snapshot: &IterationSnapshot<'_>) {
        let iteration_best = self.fine_path(snapshot.iteration_best_path);
        let best = self.fine_path(snapshot.best_path);
        let pheromone = snapshot.pheromone_per_cell.map(|lattice_values| {
            let lw = self.lattice.grid.width();
            (0..self.fine.len())
                .map(|i| {
                    let (bx, by) = self.lattice.blocks.of(self.fine.coord(i));
                    lattice_values[2 * by * lw + 2 * bx]
                })
                .collect::<Vec<f64>>()
        });
        self.observer.on_iteration(&IterationSnapshot {
            stats: snapshot.stats,
            iteration_best_path: iteration_best.as_deref(),
            best_path: best.as_deref(),
            pheromone_per_cell: pheromone.as_deref(),
        });
    }

    fn wants_pheromone(&self, iteration: usize) -> bool {
        self.observer.wants_pheromone(iteration)
    }
}

/// Plans `request` coarse-to-fine (module docs). `config.coarse` must act on the map.
pub(crate) fn run(
    config: &AcoConfig,
    request: &PlanRequest<'_>,
    seed: u64,
    observer: &mut dyn PlanObserver,
) -> Result<PlanOutcome, PlanError> {
    validate_request(request)?;
    let mut inner = config.clone();
    inner.coarse.enabled = false;
    let fine_cells = request.grid.len();
    let mut stats = PlanStats::default();
    let mut blocks = Blocks::choose(request.grid, config.coarse.max_cells);
    loop {
        let lattice = Lattice::build_on(request, blocks)?;
        // A lattice of more than a quarter of the map's cells saves the colony little.
        if lattice.grid.len() > fine_cells / 4 {
            break;
        }
        let level = with_budget_left(request, &stats)?;
        match plan_on_lattice(&inner, &level, &lattice, seed, observer, &mut stats) {
            Ok(Some(mut outcome)) => {
                outcome.stats.nodes_expanded += stats.nodes_expanded;
                return Ok(outcome);
            }
            Ok(None) => {}
            Err(e) => return Err(spent_before(e, &stats)),
        }
        // The next level: blocks one cell narrower (module docs, step 6).
        let factor = lattice.blocks.factor;
        if factor <= 2 {
            break;
        }
        blocks = Blocks::aligned(request.grid, factor - 1);
    }
    let fine = with_budget_left(request, &stats)?;
    let mut outcome =
        super::engine::run(&inner, &fine, seed, observer).map_err(|e| spent_before(e, &stats))?;
    outcome.stats.nodes_expanded += stats.nodes_expanded;
    Ok(outcome)
}

/// `request` with what is left of its `max_expansions` after the levels tried so far
/// (`spent`): the budget holds for the whole plan, not for each level.
fn with_budget_left<'a>(
    request: &PlanRequest<'a>,
    spent: &PlanStats,
) -> Result<PlanRequest<'a>, PlanError> {
    let mut level = *request;
    if let Some(cap) = request.budget.max_expansions {
        let left = cap.saturating_sub(spent.nodes_expanded);
        if left == 0 {
            return Err(Stopped::BudgetExhausted {
                expanded: spent.nodes_expanded,
            }
            .into());
        }
        level.budget.max_expansions = Some(left);
    }
    Ok(level)
}

/// A level's error with the expansions of the levels before it added to its count.
fn spent_before(e: PlanError, spent: &PlanStats) -> PlanError {
    match e {
        PlanError::Stopped(Stopped::BudgetExhausted { expanded }) => Stopped::BudgetExhausted {
            expanded: expanded + spent.nodes_expanded,
        }
        .into(),
        e => e,
    }
}

/// Steps 4–5 on one lattice: `Ok(None)` when this level gives no fine path (the lattice does
/// not connect S's and T's nodes, no ant reaches T's, or no corridor up to
/// [`MAX_CORRIDOR_RADIUS_BLOCKS`] connects S and T). The ant steps and the refinement's
/// expansions of a level that gives nothing are added to `spent`.
fn plan_on_lattice(
    inner: &AcoConfig,
    request: &PlanRequest<'_>,
    lattice: &Lattice,
    seed: u64,
    observer: &mut dyn PlanObserver,
    spent: &mut PlanStats,
) -> Result<Option<PlanOutcome>, PlanError> {
    let (route, mut stats) = if lattice.start == lattice.goal {
        (vec![lattice.start], PlanStats::default())
    } else {
        if !is_reachable(
            &lattice.grid,
            lattice.start,
            lattice.goal,
            DiagonalRule::NoCornerCutting,
        ) {
            return Ok(None);
        }
        let coarse_request = PlanRequest {
            grid: &lattice.grid,
            start: lattice.start,
            goal: lattice.goal,
            diagonal: DiagonalRule::NoCornerCutting,
            budget: request.budget,
        };
        let mut on_fine = OnFineMap {
            observer,
            lattice,
            fine: request.grid,
        };
        let mut steps = 0;
        match super::engine::run_counting(inner, &coarse_request, seed, &mut on_fine, &mut steps) {
            Ok(o) => (o.path, o.stats),
            Err(PlanError::NoPath(_) | PlanError::Stopped(Stopped::NoAntSucceeded { .. })) => {
                spent.nodes_expanded += steps;
                return Ok(None);
            }
            Err(e) => return Err(e),
        }
    };
    let mut radius = 1;
    while radius <= MAX_CORRIDOR_RADIUS_BLOCKS {
        if request.budget.is_cancelled() {
            return Err(Stopped::Cancelled.into());
        }
        let mask = lattice.corridor_blocks(&route, radius);
        let (path, expanded) = shortest_fewest_turns(
            request.grid,
            request.diagonal,
            request.start,
            request.goal,
            |c| lattice.in_mask(&mask, c),
        );
        stats.nodes_expanded += expanded;
        // The budget is checked between searches, as the colony checks it between iterations:
        // a found path is kept, but nothing more is searched.
        let budget_spent = request.budget.is_spent(stats.nodes_expanded);
        if let Some(mut path) = path {
            if inner.turn_smoothing && !budget_spent {
                // `turn-smoothing` (step 5): the same search again in the corridor and the
                // band of `turn-band-cells` around the path, a superset: never longer, and
                // as long only with no more turns.
                let band = band_mask(request.grid, &path, inner.turn_band_cells);
                let w = request.grid.width();
                let (wider, expanded) = shortest_fewest_turns(
                    request.grid,
                    request.diagonal,
                    request.start,
                    request.goal,
                    |c| band[c.y * w + c.x] || lattice.in_mask(&mask, c),
                );
                stats.nodes_expanded += expanded;
                if let Some(wider) = wider {
                    path = wider;
                }
            }
            return Ok(Some(PlanOutcome {
                turns: count_turns(&path),
                length_m: antnav_grid::path::path_length_m(&path, request.grid.resolution_m()),
                path,
                stats,
            }));
        }
        if budget_spent {
            return Err(Stopped::BudgetExhausted {
                expanded: stats.nodes_expanded,
            }
            .into());
        }
        radius *= 2;
    }
    spent.nodes_expanded += stats.nodes_expanded;
    Ok(None)
}

#[cfg(test)]
mod tests {
    use super::*;
    use antnav_grid::CellState::{Free as F, Occupied as O};

    /// A grid from rows written top first ('#' blocked).
    fn grid(rows: &[&str]) -> OccupancyGrid {
        let w = rows[0].len();
        let cells = rows
            .iter()
            .flat_map(|r| r.chars().map(|ch| if ch == '#' { O } else { F }))
            .collect();
        OccupancyGrid::from_rows_top_first(w, rows.len(), 1.0, cells).unwrap()
    }

    fn lattice_rows(l: &Lattice) -> Vec<String> {
        let g = &l.grid;
        (0..g.height())
            .rev()
            .map(|y| {
                (0..g.width())
                    .map(|x| {
                        if g.is_free(GridCoord::new(x, y)) {
                            '.'
                        } else {
                            '#'
                        }
                    })
                    .collect()
            })
            .collect()
    }

    #[test]
    fn the_factor_fits_the_lattice_and_walls_land_on_block_borders() {
        // 512 x 512: 8 x 8 blocks give a 127 x 127 lattice.
        let open = OccupancyGrid::new(512, 512, 1.0).unwrap();
        let b = Blocks::choose(&open, crate::config::CoarseConfig::DEFAULT_MAX_CELLS);
        assert_eq!(
            (b.factor, b.shift_x, b.shift_y, b.bw, b.bh),
            (8, 0, 0, 64, 64)
        );
        // Walls on columns and rows 3 mod 4 (a room map): they become every block's first
        // column and row, shift 1.
        let mut rooms = OccupancyGrid::new(16, 16, 1.0).unwrap();
        for i in 0..16 {
            for j in [3, 7, 11, 15] {
                rooms.set(GridCoord::new(j, i), O).unwrap();
                rooms.set(GridCoord::new(i, j), O).unwrap();
            }
        }
        // 16 cells at most: factor 4 gives a 7 x 7 lattice (49) > 16, 6 gives 5 x 5, 8 gives 3 x 3.
        let b = Blocks::choose(&rooms, 49);
        assert_eq!(b.factor, 4);
        assert_eq!((b.shift_x, b.shift_y), (1, 1));
        assert_eq!((b.bw, b.bh), (5, 5));
        assert_eq!(b.of(GridCoord::new(3, 3)), (1, 1));
        assert_eq!(b.of(GridCoord::new(2, 2)), (0, 0));
        assert_eq!(b.xs(0), (0, 3));
        assert_eq!(b.xs(4), (15, 16));
    }

    #[test]
    fn a_wall_on_a_border_cuts_the_lattice_and_a_door_joins_it() {
        // Two 4 x 4 blocks side by side; the right block's first column is a wall.
        let wall = grid(&["....#...", "....#...", "....#...", "....#..."]);
        let request = PlanRequest::new(&wall, GridCoord::new(0, 0), GridCoord::new(7, 0));
        let l = Lattice::build(&request, 3).unwrap();
        assert_eq!(l.blocks.factor, 4);
        assert_eq!((l.blocks.shift_x, l.blocks.shift_y), (0, 0));
        assert_eq!(lattice_rows(&l), vec![".#."]);
        // A door in the wall joins the blocks.
        let door = grid(&["....#...", "........", "....#...", "....#..."]);
        let request = PlanRequest::new(&door, GridCoord::new(0, 0), GridCoord::new(7, 0));
        let l = Lattice::build(&request, 3).unwrap();
        assert_eq!(lattice_rows(&l), vec!["..."]);
        assert_eq!(
            (l.start, l.goal),
            (GridCoord::new(0, 0), GridCoord::new(2, 0))
        );
    }

    #[test]
    fn a_split_block_keeps_one_part_and_no_connection_is_invented() {
        // 3 x 3 blocks without shift; a wall (y = 4) cuts the top-left block into its top row
        // (y = 5) and its bottom row (y = 3).
        let g = grid(&[
            "......", //
            "###...", //
            "......", //
            "......", //
            "......", //
            "......",
        ]);
        let b = Blocks::with_shift(6, 6, 3, 0, 0);
        assert_eq!((b.bw, b.bh), (2, 2));
        let request = PlanRequest::new(&g, GridCoord::new(0, 0), GridCoord::new(0, 5));
        let l = Lattice::build_on(&request, b).unwrap();
        // T's block keeps T's part, the top row; it meets the bottom-left block only through
        // the wall, so that border is closed (and the cell between the four blocks with it),
        // while the top row runs on into the right block.
        assert_eq!(lattice_rows(&l), vec!["...", "##.", "..."]);
        // Without T there the block keeps the first of its two equal parts, the bottom row,
        // which joins the bottom-left block as well as the right one.
        let request = PlanRequest::new(&g, GridCoord::new(0, 0), GridCoord::new(5, 5));
        let l = Lattice::build_on(&request, Blocks::with_shift(6, 6, 3, 0, 0)).unwrap();
        assert_eq!(lattice_rows(&l), vec!["...", "...", "..."]);
        // The alignment rule itself would move the wall row onto a block border instead.
        assert_eq!(Blocks::choose(&g, 9).shift_y, 2);
    }

    #[test]
    fn the_corridor_holds_the_touched_blocks_and_their_neighbours() {
        let g = OccupancyGrid::new(12, 12, 1.0).unwrap();
        let request = PlanRequest::new(&g, GridCoord::new(0, 0), GridCoord::new(11, 0));
        let l = Lattice::build_on(&request, Blocks::with_shift(12, 12, 4, 0, 0)).unwrap();
        assert_eq!(
            (l.start, l.goal),
            (GridCoord::new(0, 0), GridCoord::new(4, 0))
        );
        // Node (0, 0), the border (1, 0) between blocks 0 and 1, node (2, 0).
        let route = [(0, 0), (1, 0), (2, 0)].map(|(x, y)| GridCoord::new(x, y));
        let touched = l.corridor_blocks(&route, 0);
        let want =
            |rows: [[u8; 3]; 3]| -> Vec<bool> { rows.iter().flatten().map(|&b| b == 1).collect() };
        assert_eq!(touched, want([[1, 1, 0], [0, 0, 0], [0, 0, 0]]));
        assert_eq!(
            l.corridor_blocks(&route, 1),
            want([[1, 1, 1], [1, 1, 1], [0, 0, 0]])
        );
        // The border cell between four blocks touches all four.
        let corner = l.corridor_blocks(&[GridCoord::new(3, 3)], 0);
        assert_eq!(corner, want([[0, 0, 0], [0, 1, 1], [0, 1, 1]]));
        assert!(l.in_mask(&touched, GridCoord::new(7, 3)));
        assert!(!l.in_mask(&touched, GridCoord::new(8, 0)));
    }

    #[test]
    fn the_corridor_search_is_shortest_then_fewest_turns() {
        let g = OccupancyGrid::new(5, 3, 1.0).unwrap();
        let (s, t) = (GridCoord::new(0, 0), GridCoord::new(4, 2));
        let (path, _) = shortest_fewest_turns(&g, DiagonalRule::NoCornerCutting, s, t, |_| true);
        let path = path.unwrap();
        let len = antnav_grid::path::path_length_m(&path, 1.0);
        assert!((len - (2.0 + 2.0 * std::f64::consts::SQRT_2)).abs() < 1e-12);
        // Shortest paths mix 2 straight and 2 diagonal moves; the fewest turns is 1.
        assert_eq!(count_turns(&path), 1);
        // A* on the same map has the same length.
        let a = antnav_plan::search::GridSearch::new()
            .astar(&PlanRequest::new(&g, s, t))
            .unwrap();
        assert!((a.length_m - len).abs() < 1e-12);
        assert!(count_turns(&path) <= a.turns);
        // Restricted to the bottom row and the right column, it cuts the corner with one
        // diagonal (the corner rule reads the map, whose (3, 1) and (4, 0) are free) ...
        let (path, _) = shortest_fewest_turns(&g, DiagonalRule::NoCornerCutting, s, t, |c| {
            c.y == 0 || c.x == 4
        });
        assert_eq!(
            path.unwrap(),
            [(0, 0), (1, 0), (2, 0), (3, 0), (4, 1), (4, 2)].map(|(x, y)| GridCoord::new(x, y))
        );
        // ... and without the right column there is none.
        let (path, _) =
            shortest_fewest_turns(&g, DiagonalRule::NoCornerCutting, s, t, |c| c.y == 0);
        assert!(path.is_none());
    }

    /// On seeded random maps, the unrestricted search is as short as A* and has exactly the
    /// fewest turns that the `turns` module's Dijkstra (no heuristic) finds over the whole map:
    /// equal lengths whose floating-point sums differ in the last bit must not reorder it.
    #[test]
    fn the_corridor_search_agrees_with_the_fewest_turns_dijkstra() {
        use rand::rngs::ChaCha8Rng;
        use rand::{RngExt, SeedableRng};
        for seed in 0..12u64 {
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            let (w, h) = (48, 40);
            let mut g = OccupancyGrid::new(w, h, 1.0).unwrap();
            for i in 0..w * h {
                if rng.random_range(0..100) < 22 {
                    g.set(g.coord(i), O).unwrap();
                }
            }
            let (s, t) = (GridCoord::new(0, 0), GridCoord::new(w - 1, h - 1));
            g.set(s, F).unwrap();
            g.set(t, F).unwrap();
            for rule in [DiagonalRule::NoCornerCutting, DiagonalRule::CornerCutting] {
                let request = PlanRequest {
                    grid: &g,
                    start: s,
                    goal: t,
                    diagonal: rule,
                    budget: Default::default(),
                };
                let Ok(a) = antnav_plan::search::GridSearch::new().astar(&request) else {
                    continue;
                };
                let (path, _) = shortest_fewest_turns(&g, rule, s, t, |_| true);
                let path = path.unwrap();
                let len = antnav_grid::path::path_length_m(&path, 1.0);
                assert!((len - a.length_m).abs() < 1e-9, "seed {seed}");
                let topo = crate::topology::Topology::new(&g, s, t, rule);
                let cells: Vec<u32> = a.path.iter().map(|&c| g.index(c) as u32).collect();
                let (fewest, _) = crate::turns::fewest_turns(&topo, &cells, w).unwrap();
                let fewest: Vec<GridCoord> = fewest.iter().map(|&c| topo.coord(c)).collect();
                assert_eq!(
                    count_turns(&path),
                    count_turns(&fewest),
                    "seed {seed} {rule:?}"
                );
                assert!(count_turns(&path) <= a.turns);
            }
        }
    }

    /// A colony in which no ant reaches T still reports its steps to the `coarse` option,
    /// which adds those of a level that gives no path to the outcome's `nodes_expanded`.
    #[test]
    fn the_steps_of_a_colony_without_a_path_are_counted() {
        let g = OccupancyGrid::new(12, 12, 1.0).unwrap();
        let request = PlanRequest::new(&g, GridCoord::new(0, 0), GridCoord::new(11, 11));
        let mut config = AcoConfig::preset("ieaco-nav").unwrap();
        (config.ants, config.iterations, config.max_steps) = (7, 3, Some(2));
        let mut steps = 5;
        let result = crate::engine::run_counting(
            &config,
            &request,
            1,
            &mut antnav_plan::NoopObserver,
            &mut steps,
        );
        assert!(matches!(
            result,
            Err(PlanError::Stopped(Stopped::NoAntSucceeded { .. }))
        ));
        // Every ant stops at the cap of 2 steps, 11 cells from T.
        assert_eq!(steps, 5 + 7 * 3 * 2);
    }

    /// A `max_expansions` budget holds for the whole coarse plan: here the lattice colony and
    /// the fine colony each stay under it, and together they exhaust it.
    #[test]
    fn the_budget_holds_across_levels() {
        let g = OccupancyGrid::new(100, 100, 1.0).unwrap();
        let mut request = PlanRequest::new(&g, GridCoord::new(0, 0), GridCoord::new(99, 99));
        let mut config = AcoConfig::preset("ieaco-nav").unwrap();
        // 7 x 3 ants of 2 steps each: 42 steps per colony, and no ant reaches T.
        (config.ants, config.iterations, config.max_steps) = (7, 3, Some(2));
        assert!(config.coarse.acts_on(&g));
        let run = |request: &PlanRequest<'_>| {
            super::run(&config, request, 1, &mut antnav_plan::NoopObserver)
        };
        assert!(matches!(
            run(&request),
            Err(PlanError::Stopped(Stopped::NoAntSucceeded { .. }))
        ));
        request.budget.max_expansions = Some(60);
        match run(&request) {
            Err(PlanError::Stopped(Stopped::BudgetExhausted { expanded })) => {
                assert!(expanded >= 60, "{expanded}")
            }
            other => panic!("expected the budget to run out, got {other:?}"),
        }
    }

    /// The corridor searches count against the budget too: once the lattice colony and the
    /// first corridor search have spent it, the plan keeps that search's path and skips the
    /// wider search of `turn-smoothing`.
    #[test]
    fn the_corridor_searches_stop_at_the_budget() {
        let g = OccupancyGrid::new(100, 100, 1.0).unwrap();
        let mut request = PlanRequest::new(&g, GridCoord::new(0, 0), GridCoord::new(99, 99));
        let mut config = AcoConfig::preset("ieaco-nav").unwrap();
        (config.ants, config.iterations) = (4, 1);
        let run = |request: &PlanRequest<'_>| {
            super::run(&config, request, 1, &mut antnav_plan::NoopObserver).unwrap()
        };
        let free = run(&request);
        // One expansion: the lattice colony's one iteration and the first search still run.
        request.budget.max_expansions = Some(1);
        let capped = run(&request);
        assert!(
            capped.stats.nodes_expanded < free.stats.nodes_expanded,
            "{} against {}",
            capped.stats.nodes_expanded,
            free.stats.nodes_expanded
        );
        assert_eq!(
            (capped.path[0], capped.path.last()),
            (request.start, Some(&request.goal))
        );
        assert!((capped.length_m - free.length_m).abs() < 1e-9);
        assert!(capped.turns >= free.turns);
    }
}
