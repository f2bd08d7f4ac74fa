//! Exact best-first searches on the 8-connected grid: A* with the octile heuristic and Dijkstra.
//!
//! Both share one core ([`GridSearch`]): flat per-cell arrays indexed by the row-major cell
//! index (`u32`), f64 costs, a binary heap of `(f, g, index)` entries with lazy deletion, and a
//! generation stamp so that the per-cell arrays are reused across queries without being cleared.
//! Dijkstra is the same search with a zero heuristic.
//!
//! **Optimality.** Step costs are 1 (straight) and √2 (diagonal) cells (Eq. 18–19). The octile
//! distance `max(dx, dy) + (√2 − 1)·min(dx, dy)` is the exact length of an obstacle-free
//! 8-connected path, so it never overestimates (admissible) and changes by at most one step's
//! cost along a step (consistent) under both diagonal rules. Each cell is therefore expanded at
//! most once and the first time the goal is taken from the heap its cost is optimal.
//!
//! **Tie-breaking (deterministic).** The heap pops the entry with the lowest `f = g + h`; among
//! equal `f`, the one with the highest `g` (deepest, which makes A* run straight at the goal on
//! open ground); among equal `f` and `g`, the lowest row-major cell index. A cell keeps the
//! parent that first offered it its lowest `g`; neighbours are generated in the order of
//! [`MOVES`]. The order is total, so the same request always gives the same path, whatever the
//! heap's internal layout. For Dijkstra `h = 0`, so the rule reads: lowest `g`, then lowest
//! index.
//!
//! **Errors.** The classification is that of [`crate::validate_request`]: bounds and occupancy
//! are checked first; a goal that cannot be reached is [`PlanError::NoPath`]. The reachability
//! part of the validation is done lazily, so a query does not pay for a flood fill of the whole
//! map: a search that empties its open list has proved there is no path; a search stopped by
//! the budget ([`PlanError::BudgetExhausted`]) or by the cancel flag ([`PlanError::Cancelled`])
//! first runs the reachability check and reports `NoPath` when the goal is unreachable, exactly
//! as validating first would have.

use std::cmp::Ordering;
use std::collections::BinaryHeap;
use std::f64::consts::SQRT_2;
use std::sync::Mutex;

use antnav_grid::{CellState, DiagonalRule, GridCoord, MOVES, OccupancyGrid, reach};

use crate::metrics::{count_turns, path_length_m};
use crate::{PlanError, PlanObserver, PlanOutcome, PlanRequest, PlanStats, Planner};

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

/// A heap entry. Costs are non-negative f64, stored as their IEEE bits, whose integer order is
/// the numeric order for non-negative values.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct Entry {
    f_bits: u64,
    g_bits: u64,
    index: u32,
}

impl Ord for Entry {
    /// "Greater" pops first from the max-heap: lower f, then higher g, then lower index.
    fn cmp(&self, other: &Self) -> Ordering {
        other
            .f_bits
            .cmp(&self.f_bits)
            .then(self.g_bits.cmp(&other.g_bits))
            .then(other.index.cmp(&self.index))
    }
}

impl PartialOrd for Entry {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

/// Per-cell search state. `mark` is `generation << 1 | closed`; a cell whose generation is not
/// the current one has not been seen in this query.
#[derive(Debug, Clone, Copy, Default)]
struct Node {
    g: f64,
    parent: u32,
    mark: u32,
}

/// Reusable buffers of one search: per-cell state and the heap. Reusing a `GridSearch` over
/// many queries (on grids of any size) avoids allocating and clearing per query.
#[derive(Debug, Default)]
pub struct GridSearch {
    nodes: Vec<Node>,
    generation: u32,
    heap: BinaryHeap<Entry>,
}

/// The largest generation before the marks are cleared (the low bit of `mark` is the closed
/// flag).
const MAX_GENERATION: u32 = (u32::MAX >> 1) - 1;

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
        if self.nodes.len() < len {
            self.nodes.resize(len, Node::default());
        }
        if self.generation >= MAX_GENERATION {
            self.nodes.iter_mut().for_each(|n| n.mark = 0);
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
            return Err(PlanError::InvalidParameter {
                name: "grid",
                reason: format!(
                    "{} cells exceed the exact searches' limit of {} cells",
                    grid.len(),
                    u32::MAX
                ),
            });
        }
        match self.search(request, heuristic) {
            Ok(outcome) => Ok(outcome),
            Err(e @ (PlanError::BudgetExhausted { .. } | PlanError::Cancelled)) => {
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
    fn search(
        &mut self,
        request: &PlanRequest<'_>,
        heuristic: Heuristic,
    ) -> Result<PlanOutcome, PlanError> {
        let grid = request.grid;
        let width = grid.width();
        let height = grid.height();
        let cells = grid.cells();
        let generation = self.begin(cells.len());
        let open_mark = generation << 1;
        let closed_mark = open_mark | 1;
        let corner_cutting = request.diagonal == DiagonalRule::CornerCutting;
        let (goal_x, goal_y) = (request.goal.x, request.goal.y);
        let goal_index = (goal_y * width + goal_x) as u32;
        let h = |x: usize, y: usize| -> f64 {
            match heuristic {
                Heuristic::Zero => 0.0,
                Heuristic::Octile => {
                    let dx = x.abs_diff(goal_x) as f64;
                    let dy = y.abs_diff(goal_y) as f64;
                    let (lo, hi) = if dx < dy { (dx, dy) } else { (dy, dx) };
                    hi + (SQRT_2 - 1.0) * lo
                }
            }
        };
        // Index offsets and step costs in the order of MOVES.
        let w = width as isize;
        let offsets: [isize; 8] =
            std::array::from_fn(|k| MOVES[k].dy as isize * w + MOVES[k].dx as isize);
        let costs: [f64; 8] = std::array::from_fn(|k| MOVES[k].length_cells);
        // Without corner cutting a diagonal needs both straight moves beside it free: the
        // bits of those moves, per move (0 for straight moves and under corner cutting).
        let needs: [u8; 8] = std::array::from_fn(|k| {
            let m = MOVES[k];
            if corner_cutting || m.dx == 0 || m.dy == 0 {
                return 0;
            }
            MOVES.iter().enumerate().fold(0u8, |acc, (j, s)| {
                let beside = (s.dx == m.dx && s.dy == 0) || (s.dx == 0 && s.dy == m.dy);
                if beside { acc | 1 << j } else { acc }
            })
        });

        let start_index = (request.start.y * width + request.start.x) as u32;
        self.nodes[start_index as usize] = Node {
            g: 0.0,
            parent: start_index,
            mark: open_mark,
        };
        let h0 = h(request.start.x, request.start.y);
        self.heap.push(Entry {
            f_bits: h0.to_bits(),
            g_bits: 0.0f64.to_bits(),
            index: start_index,
        });
        let max_expansions = request.budget.max_expansions.unwrap_or(u64::MAX);
        if request.budget.is_cancelled() {
            return Err(PlanError::Cancelled);
        }
        let mut expanded: u64 = 0;

        while let Some(entry) = self.heap.pop() {
            let current = entry.index as usize;
            let node = self.nodes[current];
            if node.mark == closed_mark || entry.g_bits != node.g.to_bits() {
                continue; // stale entry
            }
            if expanded >= max_expansions {
                return Err(PlanError::BudgetExhausted { expanded });
            }
            expanded += 1;
            if expanded.is_multiple_of(CANCEL_CHECK_INTERVAL) && request.budget.is_cancelled() {
                return Err(PlanError::Cancelled);
            }
            self.nodes[current].mark = closed_mark;
            if entry.index == goal_index {
                return Ok(self.outcome(grid, start_index, goal_index, expanded));
            }
            let g = node.g;
            let x = current % width;
            let y = current / width;
            // Free neighbours as a bit mask in the order of MOVES.
            let (east, west) = (x + 1 < width, x > 0);
            let (north, south) = (y + 1 < height, y > 0);
            let mut free = 0u8;
            for (k, m) in MOVES.iter().enumerate() {
                let inside = (m.dx <= 0 || east)
                    && (m.dx >= 0 || west)
                    && (m.dy <= 0 || north)
                    && (m.dy >= 0 || south);
                if inside && cells[(current as isize + offsets[k]) as usize] == CellState::Free {
                    free |= 1 << k;
                }
            }
            for k in 0..8 {
                if free & (1 << k) == 0 || free & needs[k] != needs[k] {
                    continue;
                }
                let n = (current as isize + offsets[k]) as usize;
                let next = self.nodes[n];
                if next.mark == closed_mark {
                    continue;
                }
                let g_new = g + costs[k];
                if next.mark == open_mark && next.g <= g_new {
                    continue;
                }
                self.nodes[n] = Node {
                    g: g_new,
                    parent: current as u32,
                    mark: open_mark,
                };
                let f = g_new + h(n % width, n / width);
                self.heap.push(Entry {
                    f_bits: f.to_bits(),
                    g_bits: g_new.to_bits(),
                    index: n as u32,
                });
            }
        }
        Err(no_path(request))
    }

    /// Walks the parents back from the goal and builds the outcome.
    fn outcome(
        &self,
        grid: &OccupancyGrid,
        start_index: u32,
        goal_index: u32,
        expanded: u64,
    ) -> PlanOutcome {
        let mut path = Vec::new();
        let mut i = goal_index;
        loop {
            path.push(grid.coord(i as usize));
            if i == start_index {
                break;
            }
            i = self.nodes[i as usize].parent;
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

/// The bounds and occupancy part of [`crate::validate_request`].
fn check_endpoints(request: &PlanRequest<'_>) -> Result<(), PlanError> {
    let g = request.grid;
    let (width, height) = (g.width(), g.height());
    if !g.contains_coord(request.start) {
        return Err(PlanError::StartOutOfBounds {
            cell: request.start,
            width,
            height,
        });
    }
    if !g.contains_coord(request.goal) {
        return Err(PlanError::GoalOutOfBounds {
            cell: request.goal,
            width,
            height,
        });
    }
    if !g.is_free(request.start) {
        return Err(PlanError::StartOccupied {
            cell: request.start,
        });
    }
    if !g.is_free(request.goal) {
        return Err(PlanError::GoalOccupied { cell: request.goal });
    }
    Ok(())
}

fn no_path(request: &PlanRequest<'_>) -> PlanError {
    PlanError::NoPath {
        start: request.start,
        goal: request.goal,
        rule: request.diagonal,
    }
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
