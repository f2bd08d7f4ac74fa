//! The planning interface: request, outcome, typed errors and the observer.

use std::sync::atomic::{AtomicBool, Ordering};

use antnav_grid::{DiagonalRule, GridCoord, OccupancyGrid, reach};
pub use antnav_params::ParamError;

/// Limits on a planner's work.
#[derive(Debug, Clone, Copy, Default)]
pub struct Budget<'a> {
    /// Maximum nodes a search may expand (`None`: unlimited).
    pub max_expansions: Option<u64>,
    /// Checked between iterations/expansions; when set, the planner stops with
    /// [`Stopped::Cancelled`].
    pub cancel: Option<&'a AtomicBool>,
}

impl Budget<'_> {
    /// True when the caller asked to stop.
    pub fn is_cancelled(&self) -> bool {
        self.cancel.is_some_and(|c| c.load(Ordering::Relaxed))
    }

    /// True when `expanded` nodes (or ant steps) use up `max_expansions`.
    pub fn is_spent(&self, expanded: u64) -> bool {
        self.max_expansions.is_some_and(|cap| expanded >= cap)
    }
}

/// What to plan: on which grid, from where to where, under which diagonal rule.
#[derive(Debug, Clone, Copy)]
pub struct PlanRequest<'a> {
    /// The grid to plan on (already inflated, if it should be). Only free cells are traversable.
    pub grid: &'a OccupancyGrid,
    /// Start cell.
    pub start: GridCoord,
    /// Goal cell.
    pub goal: GridCoord,
    /// Diagonal rule for every step.
    pub diagonal: DiagonalRule,
    /// Work limits.
    pub budget: Budget<'a>,
}

impl<'a> PlanRequest<'a> {
    /// A request with the default diagonal rule (no corner cutting) and no budget.
    pub fn new(grid: &'a OccupancyGrid, start: GridCoord, goal: GridCoord) -> Self {
        Self {
            grid,
            start,
            goal,
            diagonal: DiagonalRule::default(),
            budget: Budget::default(),
        }
    }

    /// The same request under `rule`.
    pub fn with_diagonal(mut self, rule: DiagonalRule) -> Self {
        self.diagonal = rule;
        self
    }
}

/// Why a planner returned no path. Four kinds, kept apart as Nav2's planner exceptions and
/// OMPL's statuses keep them: a request that does not fit the map ([`RequestError`]), an input
/// the planner refuses ([`ParamError`]: a parameter, or a planner name), no path between start
/// and goal ([`NoPath`]: proven), and a planner that stopped before it found one
/// ([`Stopped`]: its budget, its colony, or the caller). The first two are bad input; the last
/// two are answers.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlanError {
    /// The request does not fit the map.
    #[error(transparent)]
    Request(#[from] RequestError),
    /// The planner refuses an input: a parameter out of range, an unknown name.
    #[error(transparent)]
    Parameter(#[from] ParamError),
    /// No path connects start and goal.
    #[error(transparent)]
    NoPath(#[from] NoPath),
    /// The planner stopped without a path.
    #[error(transparent)]
    Stopped(#[from] Stopped),
}

impl PlanError {
    /// Whether the error is bad input (the request or a parameter) rather than an answer (no
    /// path, or a planner that stopped without one).
    pub fn is_bad_input(&self) -> bool {
        matches!(self, PlanError::Request(_) | PlanError::Parameter(_))
    }

    /// Whether the caller cancelled.
    pub fn is_cancelled(&self) -> bool {
        matches!(self, PlanError::Stopped(Stopped::Cancelled))
    }
}

/// A request that does not fit its map (Nav2's `StartOutsideMapBounds`, `StartOccupied`, ...).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RequestError {
    /// The start is outside the grid.
    #[error("start ({}, {}) is outside the {width}x{height} map", .cell.x, .cell.y)]
    StartOutOfBounds {
        /// The start.
        cell: GridCoord,
        /// Grid columns.
        width: usize,
        /// Grid rows.
        height: usize,
    },
    /// The goal is outside the grid.
    #[error("goal ({}, {}) is outside the {width}x{height} map", .cell.x, .cell.y)]
    GoalOutOfBounds {
        /// The goal.
        cell: GridCoord,
        /// Grid columns.
        width: usize,
        /// Grid rows.
        height: usize,
    },
    /// The start is on an occupied or unknown cell.
    #[error("start ({}, {}) is on an occupied or unknown cell", .cell.x, .cell.y)]
    StartOccupied {
        /// The start.
        cell: GridCoord,
    },
    /// The goal is on an occupied or unknown cell.
    #[error("goal ({}, {}) is on an occupied or unknown cell", .cell.x, .cell.y)]
    GoalOccupied {
        /// The goal.
        cell: GridCoord,
    },
}

impl RequestError {
    /// Whether the error is about the goal (else the start).
    pub fn is_about_goal(&self) -> bool {
        matches!(
            self,
            RequestError::GoalOutOfBounds { .. } | RequestError::GoalOccupied { .. }
        )
    }
}

/// No path connects start and goal under the diagonal rule (Nav2's
/// `NoValidPathCouldBeFound`, proven by reachability or an exhausted search).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("no path exists from ({}, {}) to ({}, {}) ({rule})", .start.x, .start.y, .goal.x, .goal.y)]
pub struct NoPath {
    /// The start.
    pub start: GridCoord,
    /// The goal.
    pub goal: GridCoord,
    /// The diagonal rule searched under.
    pub rule: DiagonalRule,
}

/// A planner that stopped before it found a path, which may exist.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Stopped {
    /// The budget ran out before a path was found (Nav2's `PlannerTimedOut`).
    #[error("budget exhausted after {expanded} expansions")]
    BudgetExhausted {
        /// Nodes expanded.
        expanded: u64,
    },
    /// No ant reached the goal in any iteration.
    #[error("no ant reached the goal in {iterations} iterations ({ants_failed} ants failed)")]
    NoAntSucceeded {
        /// Iterations run.
        iterations: usize,
        /// Ants that failed.
        ants_failed: u64,
    },
    /// The caller cancelled (Nav2's `PlannerCancelled`).
    #[error("cancelled")]
    Cancelled,
}

/// Statistics of one iteration of an iterative planner (an ACO colony).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct IterationStats {
    /// Iteration number, from 1.
    pub iteration: usize,
    /// Shortest length of this iteration's successful ants (grid units × resolution, m).
    pub best_length_m: Option<f64>,
    /// Mean length of this iteration's successful ants.
    pub mean_length_m: Option<f64>,
    /// Longest length of this iteration's successful ants.
    pub worst_length_m: Option<f64>,
    /// Best length found so far, after this iteration.
    pub best_so_far_length_m: Option<f64>,
    /// Fraction of ants that reached the goal.
    pub success_rate: f64,
}

/// The two convergence iterations of `docs/paper-notes.md` (the paper does not define the term).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Convergence {
    /// The first iteration at which the best-so-far length reaches its final value.
    pub best_so_far_reached: Option<usize>,
    /// The iteration from which the iteration-best length stays at the final value to the end
    /// (`None`, printed "–", when it never settles).
    pub iteration_best_settled: Option<usize>,
}

/// Statistics of a plan.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct PlanStats {
    /// Nodes expanded (exact searches) or ant steps taken (colonies).
    pub nodes_expanded: u64,
    /// Per-iteration statistics (empty for exact searches).
    pub iterations: Vec<IterationStats>,
    /// Convergence iterations (`None` for exact searches).
    pub convergence: Option<Convergence>,
    /// Ants that did not reach the goal, over all iterations.
    pub ants_failed: u64,
    /// Ants released, over all iterations.
    pub ants_total: u64,
}

/// A found path and how it was found.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanOutcome {
    /// The path's points from start to goal inclusive, joined by straight segments between
    /// cell centres. Grid planners (A*, Dijkstra, the colonies, GA, PSO) give every cell, each
    /// 8-adjacent to the next and legal under the request's diagonal rule; the any-angle
    /// planners (Theta*, Lazy Theta*, [`crate::anyangle`]) give only the vertices, each segment
    /// with line of sight under the rule ([`antnav_grid::path::line_of_sight`]).
    /// [`antnav_grid::path::traced_cells`] turns either into the cells the path passes through.
    pub path: Vec<GridCoord>,
    /// Path length (Eq. 18–19), m: the Euclidean sum of the segments times the resolution
    /// (grid steps of 1 and √2 cells).
    pub length_m: f64,
    /// Number of heading changes along the path (at its points; collinear points are none).
    pub turns: usize,
    /// Search statistics.
    pub stats: PlanStats,
}

/// A per-iteration view for observers (recordings, plots).
#[derive(Debug, Clone, Copy)]
pub struct IterationSnapshot<'a> {
    /// This iteration's statistics.
    pub stats: &'a IterationStats,
    /// The iteration-best path, if any ant succeeded.
    pub iteration_best_path: Option<&'a [GridCoord]>,
    /// The best path so far.
    pub best_path: Option<&'a [GridCoord]>,
    /// Pheromone per cell (row-major, row 0 at the bottom): the largest pheromone on an edge
    /// entering the cell.
    pub pheromone_per_cell: Option<&'a [f64]>,
}

/// Receives planner progress; the planner knows nothing about files or loggers.
pub trait PlanObserver {
    /// Called after each iteration of an iterative planner.
    fn on_iteration(&mut self, snapshot: &IterationSnapshot<'_>) {
        let _ = snapshot;
    }

    /// Whether the snapshot of iteration `iteration` (numbered from 1, as
    /// [`IterationStats::iteration`]) should carry the pheromone field: building it costs a
    /// pass over the map, so a recorder that keeps every N-th field asks for those only.
    /// Default: true.
    fn wants_pheromone(&self, iteration: usize) -> bool {
        let _ = iteration;
        true
    }
}

/// An observer that ignores everything.
#[derive(Debug, Clone, Copy, Default)]
pub struct NoopObserver;

impl PlanObserver for NoopObserver {
    fn wants_pheromone(&self, _iteration: usize) -> bool {
        false
    }
}

/// A global planner.
pub trait Planner: Send + Sync {
    /// The name reports use (`astar`, `dijkstra`, `ieaco`, ...).
    fn name(&self) -> &str;

    /// Plans a path. Every random choice comes from `seed`; the same request and seed give the
    /// same outcome.
    fn plan(
        &self,
        request: &PlanRequest<'_>,
        seed: u64,
        observer: &mut dyn PlanObserver,
    ) -> Result<PlanOutcome, PlanError>;
}

/// Checks bounds and occupancy of start and goal (the first part of [`validate_request`]).
pub fn check_endpoints(request: &PlanRequest<'_>) -> Result<(), PlanError> {
    let g = request.grid;
    let (width, height) = (g.width(), g.height());
    if !g.contains_coord(request.start) {
        return Err(RequestError::StartOutOfBounds {
            cell: request.start,
            width,
            height,
        }
        .into());
    }
    if !g.contains_coord(request.goal) {
        return Err(RequestError::GoalOutOfBounds {
            cell: request.goal,
            width,
            height,
        }
        .into());
    }
    if !g.is_free(request.start) {
        return Err(RequestError::StartOccupied {
            cell: request.start,
        }
        .into());
    }
    if !g.is_free(request.goal) {
        return Err(RequestError::GoalOccupied { cell: request.goal }.into());
    }
    Ok(())
}

/// Checks bounds and occupancy of start and goal, and that the goal is reachable, before a
/// planner spends its budget.
pub fn validate_request(request: &PlanRequest<'_>) -> Result<(), PlanError> {
    check_endpoints(request)?;
    let g = request.grid;
    if !reach::is_reachable(g, request.start, request.goal, request.diagonal) {
        return Err(NoPath {
            start: request.start,
            goal: request.goal,
            rule: request.diagonal,
        }
        .into());
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use antnav_grid::CellState::{Free as F, Occupied as O};

    #[test]
    fn validation_names_each_failure() {
        let g = OccupancyGrid::from_rows_top_first(3, 1, 1.0, vec![F, O, F]).unwrap();
        let at = |s: (usize, usize), t: (usize, usize)| {
            validate_request(&PlanRequest::new(
                &g,
                GridCoord::new(s.0, s.1),
                GridCoord::new(t.0, t.1),
            ))
        };
        assert!(matches!(
            at((5, 0), (0, 0)),
            Err(PlanError::Request(RequestError::StartOutOfBounds { .. }))
        ));
        assert!(matches!(
            at((0, 0), (0, 3)),
            Err(PlanError::Request(RequestError::GoalOutOfBounds { .. }))
        ));
        assert!(matches!(
            at((1, 0), (0, 0)),
            Err(PlanError::Request(RequestError::StartOccupied { .. }))
        ));
        assert!(matches!(
            at((0, 0), (1, 0)),
            Err(PlanError::Request(RequestError::GoalOccupied { .. }))
        ));
        assert!(matches!(at((0, 0), (2, 0)), Err(PlanError::NoPath(_))));
        for (s, t, bad) in [((5, 0), (0, 0), true), ((0, 0), (2, 0), false)] {
            assert_eq!(at(s, t).unwrap_err().is_bad_input(), bad);
        }
        assert!(at((0, 0), (0, 0)).is_ok());
    }
}
