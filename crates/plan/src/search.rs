//! Exact best-first searches on the 8-connected grid: A* with the octile heuristic and Dijkstra.
//!
//! Both share one core ([`GridSearch`]): flat per-cell arrays indexed by the row-major cell
//! index (a `u32` mark holding a generation stamp, the closed flag and the direction of the
//! parent, and an f64 cost `g`), a binary min-heap of 16-byte `u128` keys with lazy deletion, a
//! precomputed table of the moves each neighbourhood allows, and index offsets per move. The
//! generation stamp lets the arrays be reused across queries without being cleared. Dijkstra is
//! the same search with a zero heuristic.
//!
//! **Optimality.** Step costs are 1 (straight) and √2 (diagonal) cells (Eq. 18–19). The octile
//! distance `max(dx, dy) + (√2 − 1)·min(dx, dy)` is the exact length of an obstacle-free
//! 8-connected path, so it never overestimates (admissible) and changes by at most one step's
//! cost along a step (consistent) under both diagonal rules. Each cell is therefore expanded at
//! most once and the first time the goal is taken from the heap its cost is optimal. A diagonal
//! step is not recorded when an open straight neighbour beside it already offers the target a
//! cheaper route (the entry could only ever be stale); this leaves the expansion order, costs
//! and parents unchanged and only keeps the heap small.
//!
//! **Tie-breaking (deterministic).** The open list yields the entry with the lowest
//! `f = g + h`; among equal `f`, the one with the highest `g` (deepest, which makes A* run
//! straight at the goal on open ground), `g` being compared rounded to f32 (distinct costs
//! `a + b√2` stay distinct in f32 for costs up to about a thousand cells; beyond, two nearly
//! equal ones may tie and fall through to the next rule); then the lowest row-major cell index. A cell keeps the parent that first offered it its lowest `g`; neighbours are
//! generated in the order of [`MOVES`]. The order is total and keys are unique, so the same
//! request always gives the same path. For Dijkstra `h = 0`, so the rule reads: lowest `g`,
//! then lowest index.
//!
//! **Errors.** The classification is that of [`crate::validate_request`]: bounds and occupancy
//! are checked first; a goal that cannot be reached is [`PlanError::NoPath`]. The reachability
//! part of the validation is done lazily, so a query does not pay for a flood fill of the whole
//! map: a search that empties its open list has proved there is no path; a search stopped by
//! the budget ([`Stopped::BudgetExhausted`]) or by the cancel flag ([`Stopped::Cancelled`])
//! first runs the reachability check and reports `NoPath` when the goal is unreachable, exactly
//! as validating first would have.

use crate::{NoPath, ParamError, Stopped};
use std::f64::consts::SQRT_2;
use std::sync::Mutex;

use antnav_grid::{CellState, DiagonalRule, GridCoord, MOVES, OccupancyGrid, reach};

use crate::{
    PlanError, PlanObserver, PlanOutcome, PlanRequest, PlanStats, Planner, check_endpoints,
};
use antnav_grid::path::{count_turns, path_length_m};

/// How often (in expansions) the cancel flag is read.
const CANCEL_CHECK_INTERVAL: u64 = 256;

/// The octile distance between two cells, in cells: the length of the shortest obstacle-free
/// 8-connected path with steps of 1 and √2 (the A* heuristic).
pub fn octile_distance_cells(a: GridCoord, b: GridCoord) -> f64 {
    let dx = a.x.abs_diff(b.x) as f64;
    let dy = a.y.abs_diff(b.y) as f64;
    let (lo, hi) = if dx < dy { (dx, dy) } else { (dy, dx) };
    hi + (SQRT_2 - 1.0) * lo
}

/// Which heuristic the shared core uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Heuristic {
    /// A*: the octile distance to the goal.
    Octile,
    /// Dijkstra: zero.
    Zero,
}

/// The heap key of an open entry, smallest first: `f` (as its IEEE bits, whose integer order
/// is the numeric order of non-negative floats) in the top 64 bits, then the bitwise complement
/// of `g` rounded to f32 (so a higher `g` sorts first), then the cell index. One `u128`
/// comparison orders two entries, and an entry is 16 bytes.
fn heap_key(f: f64, g: f64, index: u32) -> u128 {
    let g_rank = !(g as f32).to_bits();
    (u128::from(f.to_bits()) << 64) | (u128::from(g_rank) << 32) | u128::from(index)
}

/// The cell index in the low 32 bits of a heap key.
fn key_index(key: u128) -> usize {
    (key as u32) as usize
}

/// The moves allowed from a cell whose free neighbours are the bit mask `free` (bit `k` for
/// `MOVES[k]`): every free straight neighbour, and every free diagonal whose two straight
/// neighbours beside it are free too (without corner cutting) or every free diagonal (with).
const fn allowed_moves(corner_cutting: bool) -> [u8; 256] {
    let mut table = [0u8; 256];
    let mut free = 0;
    while free < 256 {
        let mut allowed = 0u8;
        let mut k = 0;
        while k < 8 {
            let m = MOVES[k];
            let mut ok = free & (1 << k) != 0;
            if ok && !corner_cutting && m.dx != 0 && m.dy != 0 {
                let mut j = 0;
                while j < 8 {
                    let s = MOVES[j];
                    let beside = (s.dx == m.dx && s.dy == 0) || (s.dx == 0 && s.dy == m.dy);
                    if beside && free & (1 << j) == 0 {
                        ok = false;
                    }
                    j += 1;
                }
            }
            if ok {
                allowed |= 1 << k;
            }
            k += 1;
        }
        table[free] = allowed;
        free += 1;
    }
    table
}

// The order of `MOVES` that the interior neighbour test of `GridSearch::search` relies on:
// counter-clockwise from east (a compile-time check).
const _: () = {
    let expected: [(i64, i64); 8] = [
        (1, 0),
        (1, 1),
        (0, 1),
        (-1, 1),
        (-1, 0),
        (-1, -1),
        (0, -1),
        (1, -1),
    ];
    let mut k = 0;
    while k < 8 {
        assert!(MOVES[k].dx == expected[k].0 && MOVES[k].dy == expected[k].1);
        k += 1;
    }
};

/// [`allowed_moves`] without corner cutting.
const ALLOWED_NO_CORNER_CUTTING: [u8; 256] = allowed_moves(false);
/// [`allowed_moves`] with corner cutting.
const ALLOWED_CORNER_CUTTING: [u8; 256] = allowed_moves(true);

/// `mark` of a cell: `generation << 4 | CLOSED | direction`, where `direction` is the index in
/// [`MOVES`] of the step that reached the cell from its parent. A cell whose generation is not
/// the current one has not been seen in this query.
const CLOSED: u32 = 1 << 3;
/// The direction bits of a mark.
const DIRECTION: u32 = 0b111;

/// Reusable buffers of one search: per-cell marks and costs, and the heap. Reusing a
/// `GridSearch` over many queries (on grids of any size) avoids allocating and clearing per
/// query: a new generation number invalidates every mark at once.
#[derive(Debug, Default)]
pub struct GridSearch {
    marks: Vec<u32>,
    g: Vec<f64>,
    generation: u32,
    heap: MinHeap,
}

/// A binary min-heap of `u128` keys in a flat vector (root at 0, children of `i` at `2i + 1`
/// and `2i + 2`). Keys are unique, so the order of pops is fully determined by the keys.
/// `pop` moves the hole to the bottom choosing the smaller child without a data-dependent
/// branch, then sifts the last key up (fewer comparisons than a classic sift-down).
#[derive(Debug, Default)]
struct MinHeap(Vec<u128>);

impl MinHeap {
    fn clear(&mut self) {
        self.0.clear();
    }

    #[inline]
    fn push(&mut self, key: u128) {
        let v = &mut self.0;
        let mut hole = v.len();
        v.push(key);
        while hole > 0 {
            let parent = (hole - 1) / 2;
            let p = v[parent];
            if p <= key {
                break;
            }
            v[hole] = p;
            hole = parent;
        }
        v[hole] = key;
    }

    /// The smallest key, if any.
    #[inline]
    fn peek(&self) -> Option<u128> {
        self.0.first().copied()
    }

    /// Removes and returns the smallest key.
    #[inline]
    fn pop(&mut self) -> Option<u128> {
        let last = self.0.pop()?;
        let v = &mut self.0[..];
        let Some(&top) = v.first() else {
            return Some(last);
        };
        let n = v.len();
        let mut hole = 0;
        let mut child = 1;
        while child + 1 < n {
            let c = child + usize::from(v[child + 1] < v[child]);
            v[hole] = v[c];
            hole = c;
            child = 2 * hole + 1;
        }
        if child < n {
            v[hole] = v[child];
            hole = child;
        }
        while hole > 0 {
            let parent = (hole - 1) / 2;
            let p = v[parent];
            if p <= last {
                break;
            }
            v[hole] = p;
            hole = parent;
        }
        v[hole] = last;
        Some(top)
    }

    /// Replaces the smallest key by `key` and returns the old smallest, with one sift-down
    /// (the same heap as a push then a pop). The heap must not be empty.
    #[inline]
    fn replace_top(&mut self, key: u128) -> u128 {
        let v = &mut self.0[..];
        let n = v.len();
        let top = v[0];
        let mut hole = 0;
        let mut child = 1;
        while child < n {
            let c = if child + 1 < n {
                child + usize::from(v[child + 1] < v[child])
            } else {
                child
            };
            let cv = v[c];
            if key <= cv {
                break;
            }
            v[hole] = cv;
            hole = c;
            child = 2 * hole + 1;
        }
        v[hole] = key;
        top
    }
}

/// The largest generation before the marks are cleared (the low 4 bits of a mark are taken).
const MAX_GENERATION: u32 = (u32::MAX >> 4) - 1;

impl GridSearch {
    /// Empty buffers; they grow to the grid's size on first use.
    pub fn new() -> Self {
        Self::default()
    }

    /// A* (octile heuristic) on `request`; see the module docs for the tie-breaking rule and
    /// the errors.
    pub fn astar(&mut self, request: &PlanRequest<'_>) -> Result<PlanOutcome, PlanError> {
        self.run(request, Heuristic::Octile)
    }

    /// Dijkstra (zero heuristic) on `request`; see the module docs.
    pub fn dijkstra(&mut self, request: &PlanRequest<'_>) -> Result<PlanOutcome, PlanError> {
        self.run(request, Heuristic::Zero)
    }

    /// Starts a new query on a grid of `len` cells and returns its generation.
    fn begin(&mut self, len: usize) -> u32 {
        if self.marks.len() < len {
            self.marks.resize(len, 0);
            self.g.resize(len, 0.0);
        }
        if self.generation >= MAX_GENERATION {
            self.marks.iter_mut().for_each(|m| *m = 0);
            self.generation = 0;
        }
        self.generation += 1;
        self.heap.clear();
        self.generation
    }

    fn run(
        &mut self,
        request: &PlanRequest<'_>,
        heuristic: Heuristic,
    ) -> Result<PlanOutcome, PlanError> {
        check_endpoints(request)?;
        let grid = request.grid;
        if grid.len() > u32::MAX as usize {
            return Err(ParamError {
                name: "grid",
                reason: format!(
                    "{} cells exceed the exact searches' limit of {} cells",
                    grid.len(),
                    u32::MAX
                ),
            }
            .into());
        }
        let result = match heuristic {
            Heuristic::Octile => self.search::<true>(request),
            Heuristic::Zero => self.search::<false>(request),
        };
        match result {
            Ok(outcome) => Ok(outcome),
            Err(
                e @ (PlanError::Stopped(Stopped::BudgetExhausted { .. })
                | PlanError::Stopped(Stopped::Cancelled)),
            ) => {
                if reach::is_reachable(grid, request.start, request.goal, request.diagonal) {
                    Err(e)
                } else {
                    Err(no_path(request))
                }
            }
            Err(e) => Err(e),
        }
    }

    /// The search proper. Start and goal are in the grid and free.
    ///
    /// A cell is closed when it is first taken from the heap; later (stale) entries of it are
    /// skipped. With a consistent heuristic its cost is final by then. The expansion reads the
    /// cell's cost from `g`, not from the entry.
    /// `OCTILE` selects the heuristic at compile time (octile distance, or zero for Dijkstra).
    fn search<const OCTILE: bool>(
        &mut self,
        request: &PlanRequest<'_>,
    ) -> Result<PlanOutcome, PlanError> {
        let grid = request.grid;
        let width = grid.width();
        let height = grid.height();
        let cells = grid.cells();
        let generation = self.begin(cells.len());
        let seen = generation << 4;
        let corner_cutting = request.diagonal == DiagonalRule::CornerCutting;
        let (goal_x, goal_y) = (request.goal.x, request.goal.y);
        let goal_index = goal_y * width + goal_x;
        let h = |x: usize, y: usize| -> f64 {
            if !OCTILE {
                return 0.0;
            }
            // Through u32 (the grid has at most u32::MAX cells, so a side fits): one
            // conversion instruction instead of the unsigned 64-bit sequence.
            let dx = f64::from(x.abs_diff(goal_x) as u32);
            let dy = f64::from(y.abs_diff(goal_y) as u32);
            let (lo, hi) = if dx < dy { (dx, dy) } else { (dy, dx) };
            hi + (SQRT_2 - 1.0) * lo
        };
        // Index offsets and step costs in the order of MOVES.
        let w = width as isize;
        let offsets: [isize; 8] =
            std::array::from_fn(|k| MOVES[k].dy as isize * w + MOVES[k].dx as isize);
        let costs: [f64; 8] = std::array::from_fn(|k| MOVES[k].length_cells);
        let allowed: &[u8; 256] = if corner_cutting {
            &ALLOWED_CORNER_CUTTING
        } else {
            &ALLOWED_NO_CORNER_CUTTING
        };

        let start_index = request.start.y * width + request.start.x;
        self.marks[start_index] = seen;
        self.g[start_index] = 0.0;
        let h0 = h(request.start.x, request.start.y);
        // The entry to expand next when it is known to be the smallest (see below), so that it
        // need not go through the heap.
        let mut pending = Some(heap_key(h0, 0.0, start_index as u32));
        let max_expansions = request.budget.max_expansions.unwrap_or(u64::MAX);
        if request.budget.is_cancelled() {
            return Err(Stopped::Cancelled.into());
        }
        let mut expanded: u64 = 0;

        loop {
            let key = match pending.take() {
                Some(key) => key,
                None => match self.heap.pop() {
                    Some(key) => key,
                    None => break,
                },
            };
            let current = key_index(key);
            let mark = self.marks[current];
            if mark & CLOSED != 0 {
                continue; // stale entry
            }
            if expanded >= max_expansions {
                return Err(Stopped::BudgetExhausted { expanded }.into());
            }
            expanded += 1;
            if expanded.is_multiple_of(CANCEL_CHECK_INTERVAL) && request.budget.is_cancelled() {
                return Err(Stopped::Cancelled.into());
            }
            self.marks[current] = mark | CLOSED;
            if current == goal_index {
                return Ok(self.outcome(grid, &offsets, start_index, goal_index, expanded));
            }
            let g = self.g[current];
            let x = current % width;
            let y = current / width;
            // Free neighbours as a bit mask in the order of MOVES.
            let (east, west) = (x + 1 < width, x > 0);
            let (north, south) = (y + 1 < height, y > 0);
            let mut free = 0u8;
            let mut best_child: Option<u128> = None;
            if east && west && north && south {
                // Interior cell: every neighbour is in the grid; the three rows are read as
                // slices (one bounds check each), bits in the order of MOVES (E, NE, N, NW, W,
                // SW, S, SE; checked at compile time next to the allowed-move tables).
                let below = &cells[current - width - 1..current - width + 2];
                let row = &cells[current - 1..current + 2];
                let above = &cells[current + width - 1..current + width + 2];
                let bit = |c: CellState, k: u8| u8::from(c == CellState::Free) << k;
                free = bit(row[2], 0)
                    | bit(above[2], 1)
                    | bit(above[1], 2)
                    | bit(above[0], 3)
                    | bit(row[0], 4)
                    | bit(below[0], 5)
                    | bit(below[1], 6)
                    | bit(below[2], 7);
            } else {
                for (k, m) in MOVES.iter().enumerate() {
                    let inside = (m.dx <= 0 || east)
                        && (m.dx >= 0 || west)
                        && (m.dy <= 0 || north)
                        && (m.dy >= 0 || south);
                    if inside && cells[(current as isize + offsets[k]) as usize] == CellState::Free
                    {
                        free |= 1 << k;
                    }
                }
            }
            let mut moves = allowed[free as usize];
            while moves != 0 {
                let k = moves.trailing_zeros() as usize;
                moves &= moves - 1;
                let n = (current as isize + offsets[k]) as usize;
                let next_mark = self.marks[n];
                let g_new = g + costs[k];
                if next_mark >> 4 == generation && (next_mark & CLOSED != 0 || self.g[n] <= g_new) {
                    continue; // closed, or already open at no higher cost
                }
                if k & 1 == 1 {
                    // A diagonal step whose cell is reached more cheaply through an open
                    // straight neighbour `s` beside it (`g(s) + 1 < g_new`) is not recorded:
                    // `s` sorts before this entry (lower f), and its expansion offers the cell a
                    // lower cost, so the entry would only ever be stale. The expansion order,
                    // costs and parents are those of the search without this test. The margin
                    // keeps the f order strict despite rounding.
                    let dominated = |s: usize| {
                        let m = self.marks[s];
                        m >> 4 == generation && m & CLOSED == 0 && self.g[s] + (1.0 + 1e-6) < g_new
                    };
                    let s1 = (current as isize + offsets[k - 1]) as usize;
                    let s2 = (current as isize + offsets[(k + 1) & 7]) as usize;
                    if dominated(s1) || dominated(s2) {
                        continue;
                    }
                }
                self.marks[n] = seen | k as u32;
                self.g[n] = g_new;
                let nx = (x as i64 + MOVES[k].dx) as usize;
                let ny = (y as i64 + MOVES[k].dy) as usize;
                let f = g_new + h(nx, ny);
                let child = heap_key(f, g_new, n as u32);
                match best_child {
                    Some(best) if best < child => self.heap.push(child),
                    Some(best) => {
                        self.heap.push(best);
                        best_child = Some(child);
                    }
                    None => best_child = Some(child),
                }
            }
            // Pushing every child and popping the smallest entry is the same as taking the
            // smallest child directly when it is smaller than the heap's top, or else swapping
            // it with the top (one sift instead of a push and a pop): keys are unique, so the
            // order is exactly that of push-then-pop, and a straight run skips the heap.
            if let Some(best) = best_child {
                match self.heap.peek() {
                    Some(top) if top < best => pending = Some(self.heap.replace_top(best)),
                    _ => pending = Some(best),
                }
            }
        }
        Err(no_path(request))
    }

    /// Walks the parents back from the goal and builds the outcome.
    fn outcome(
        &self,
        grid: &OccupancyGrid,
        offsets: &[isize; 8],
        start_index: usize,
        goal_index: usize,
        expanded: u64,
    ) -> PlanOutcome {
        let mut path = Vec::new();
        let mut i = goal_index;
        loop {
            path.push(grid.coord(i));
            if i == start_index {
                break;
            }
            let direction = (self.marks[i] & DIRECTION) as usize;
            i = (i as isize - offsets[direction]) as usize;
        }
        path.reverse();
        PlanOutcome {
            length_m: path_length_m(&path, grid.resolution_m()),
            turns: count_turns(&path),
            path,
            stats: PlanStats {
                nodes_expanded: expanded,
                ..PlanStats::default()
            },
        }
    }
}

fn no_path(request: &PlanRequest<'_>) -> PlanError {
    NoPath {
        start: request.start,
        goal: request.goal,
        rule: request.diagonal,
    }
    .into()
}

/// A pool of reusable search buffers, so a planner shared between threads (`&self`) can still
/// reuse its buffers. Each call takes one set out (or makes a new one) and puts it back.
#[derive(Debug, Default)]
struct SearchPool(Mutex<Vec<GridSearch>>);

impl SearchPool {
    fn with<R>(&self, f: impl FnOnce(&mut GridSearch) -> R) -> R {
        let mut search = self
            .0
            .lock()
            .ok()
            .and_then(|mut pool| pool.pop())
            .unwrap_or_default();
        let result = f(&mut search);
        if let Ok(mut pool) = self.0.lock() {
            pool.push(search);
        }
        result
    }
}

/// A* with the octile heuristic (registry name `astar`). Optimal under both diagonal rules;
/// deterministic (see the module docs for the tie-breaking rule). Holds reusable buffers.
#[derive(Debug, Default)]
pub struct AStar {
    pool: SearchPool,
}

impl AStar {
    /// A new planner.
    pub fn new() -> Self {
        Self::default()
    }
}

impl Planner for AStar {
    fn name(&self) -> &str {
        "astar"
    }

    /// Ignores `seed` (the search is deterministic) and the observer (there are no iterations).
    fn plan(
        &self,
        request: &PlanRequest<'_>,
        _seed: u64,
        _observer: &mut dyn PlanObserver,
    ) -> Result<PlanOutcome, PlanError> {
        self.pool.with(|s| s.astar(request))
    }
}

/// Dijkstra's algorithm (registry name `dijkstra`): the same core as [`AStar`] with a zero
/// heuristic. Optimal under both diagonal rules; deterministic (lowest cost, then lowest cell
/// index).
#[derive(Debug, Default)]
pub struct Dijkstra {
    pool: SearchPool,
}

impl Dijkstra {
    /// A new planner.
    pub fn new() -> Self {
        Self::default()
    }
}

impl Planner for Dijkstra {
    fn name(&self) -> &str {
        "dijkstra"
    }

    /// Ignores `seed` (the search is deterministic) and the observer (there are no iterations).
    fn plan(
        &self,
        request: &PlanRequest<'_>,
        _seed: u64,
        _observer: &mut dyn PlanObserver,
    ) -> Result<PlanOutcome, PlanError> {
        self.pool.with(|s| s.dijkstra(request))
    }
}
