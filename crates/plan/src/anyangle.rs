//! Any-angle searches on the grid: Theta* (Nash, Daniel, Koenig & Felner, "Theta*: Any-Angle
//! Path Planning on Grids", AAAI 2007) and Lazy Theta* (Nash, Koenig & Tovey, "Lazy Theta*:
//! Any-Angle Path Planning and Path Length Analysis in 3D", AAAI 2010).
//!
//! Both are A* over the cells of the 8-connected grid (the same moves and diagonal rule as
//! [`crate::search`]) in which a cell's parent need not be a neighbour: when the parent of the
//! expanded cell `s` sees a neighbour `s'` ([`antnav_grid::path::line_of_sight`] under the
//! request's diagonal rule), `s'` is offered the straight segment from that parent ("path 2"
//! of the papers) instead of the step from `s` ("path 1"). Costs are Euclidean lengths between
//! cell centres (Eq. 18–19 for any segment), the heuristic is the Euclidean distance to the
//! goal. Lazy Theta* offers path 2 without testing line of sight and tests it only when the
//! cell is expanded; if it fails, the cell takes the best path 1 from its closed neighbours.
//! One change to Lazy Theta* as published: a cell whose parent was repaired that way is not
//! expanded at once but goes back to the open list with its verified cost (its next pop sees
//! a legal step to its parent and expands it). Expanded at once, out of the order of its true
//! cost, it could close above the 8-connected optimum: the property test found a 4x6 grid
//! where the published rule gives 4√2 = 5.66 and A* 2 + 2√2 = 4.83.
//!
//! **Clearance.** A segment is acceptable where [`antnav_grid::path::line_of_sight`] says so:
//! every cell it passes through is free; where it passes exactly through a cell corner,
//! without corner cutting both side cells there must be free (as for one diagonal step of
//! [`antnav_grid::OccupancyGrid::can_step`]: the segment touches no blocked cell at all),
//! with corner cutting it may pass between two blocked corners. Every legal grid step has line
//! of sight, so path 1 is always acceptable.
//!
//! **The path.** [`crate::PlanOutcome::path`] holds the vertices only (start, the corners,
//! goal), joined by straight segments; consecutive vertices are in general not 8-adjacent.
//! `length_m` is the Euclidean sum of the segments and `turns` counts the vertices where the
//! direction changes ([`antnav_grid::path::count_turns`]); [`antnav_grid::path::traced_cells`]
//! gives the cells the segments sweep.
//!
//! **Tie-breaking (deterministic).** As the exact searches: lowest `f = g + h`, then highest
//! `g` (rounded to f32), then lowest row-major cell index; neighbours in the order of
//! [`antnav_grid::MOVES`]; a cell keeps the parent that first offered it its lowest `g`.
//! Closed cells are not reopened. Neither algorithm is guaranteed to find the shortest
//! any-angle path; the property tests check they are never longer than the A* path.

use crate::{NoPath, Stopped};
use std::cmp::Reverse;
use std::collections::BinaryHeap;

use antnav_grid::GridCoord;

use crate::{
    PlanError, PlanObserver, PlanOutcome, PlanRequest, PlanStats, Planner, validate_request,
};
use antnav_grid::path::line_of_sight;
use antnav_grid::path::{count_turns, path_length_m};

/// How often (in expansions) the cancel flag is read.
const CANCEL_CHECK_INTERVAL: u64 = 256;

/// The heap key of an open entry, smallest first: `f` bits, then the complement of `g` as f32
/// bits (a higher `g` first), then the cell index (the key of [`crate::search`]).
fn heap_key(f: f64, g: f64, index: usize) -> u128 {
    let g_rank = !(g as f32).to_bits();
    (u128::from(f.to_bits()) << 64) | (u128::from(g_rank) << 32) | index as u128
}

/// Euclidean distance between two cell centres, cells.
fn euclid_cells(a: GridCoord, b: GridCoord) -> f64 {
    (a.x.abs_diff(b.x) as f64).hypot(a.y.abs_diff(b.y) as f64)
}

/// Runs Theta* (`lazy == false`) or Lazy Theta* on `request` (see the module docs).
fn search(request: &PlanRequest<'_>, lazy: bool) -> Result<PlanOutcome, PlanError> {
    validate_request(request)?;
    let grid = request.grid;
    let rule = request.diagonal;
    let (start, goal) = (request.start, request.goal);
    let n = grid.len();
    let mut g = vec![f64::INFINITY; n];
    let mut parent = vec![usize::MAX; n];
    let mut closed = vec![false; n];
    let mut heap = BinaryHeap::new();
    let s = grid.index(start);
    let t = grid.index(goal);
    g[s] = 0.0;
    parent[s] = s;
    heap.push(Reverse(heap_key(euclid_cells(start, goal), 0.0, s)));
    let mut expanded = 0u64;
    let found = loop {
        let Some(Reverse(key)) = heap.pop() else {
            break false;
        };
        let i = (key as u32) as usize;
        if closed[i] {
            continue;
        }
        let ci = grid.coord(i);
        if lazy && i != s && !line_of_sight(grid, grid.coord(parent[i]), ci, rule) {
            // Lazy Theta*'s SetVertex: the best path 1 from a closed neighbour. The cell that
            // last lowered g[i] is closed and a neighbour, so one exists.
            g[i] = f64::INFINITY;
            for (nb, step) in grid.neighbours(ci, rule) {
                let j = grid.index(nb);
                if closed[j] && g[j] + step < g[i] {
                    g[i] = g[j] + step;
                    parent[i] = j;
                }
            }
            // Our one change to the published algorithm: the cell goes back to the open list
            // with its verified cost instead of being expanded now (see the module docs).
            heap.push(Reverse(heap_key(g[i] + euclid_cells(ci, goal), g[i], i)));
            continue;
        }
        closed[i] = true;
        expanded += 1;
        if i == t {
            break true;
        }
        if expanded.is_multiple_of(CANCEL_CHECK_INTERVAL) && request.budget.is_cancelled() {
            return Err(Stopped::Cancelled.into());
        }
        if request.budget.is_spent(expanded) {
            return Err(Stopped::BudgetExhausted { expanded }.into());
        }
        let p = parent[i];
        let cp = grid.coord(p);
        for (nb, step) in grid.neighbours(ci, rule) {
            let j = grid.index(nb);
            if closed[j] {
                continue;
            }
            // Path 2 from the parent when it sees the neighbour (tested now by Theta*, at
            // expansion by Lazy Theta*), else path 1 from the cell itself.
            let (cand, via) = if lazy || line_of_sight(grid, cp, nb, rule) {
                (g[p] + euclid_cells(cp, nb), p)
            } else {
                (g[i] + step, i)
            };
            if cand < g[j] {
                g[j] = cand;
                parent[j] = via;
                heap.push(Reverse(heap_key(cand + euclid_cells(nb, goal), cand, j)));
            }
        }
    };
    if !found {
        // validate_request proved the goal reachable, and every reachable cell is expanded
        // before the open list empties.
        return Err(NoPath { start, goal, rule }.into());
    }
    let mut path = vec![goal];
    let mut i = t;
    while i != s {
        i = parent[i];
        path.push(grid.coord(i));
    }
    path.reverse();
    Ok(PlanOutcome {
        length_m: path_length_m(&path, grid.resolution_m()),
        turns: count_turns(&path),
        path,
        stats: PlanStats {
            nodes_expanded: expanded,
            ..PlanStats::default()
        },
    })
}

/// Theta* (registry name `theta-star`; Nash et al. 2007): any-angle A* that tests line of sight
/// from the expanded cell's parent to each neighbour. Deterministic; no parameters.
#[derive(Debug, Default, Clone, Copy)]
pub struct ThetaStar;

impl Planner for ThetaStar {
    fn name(&self) -> &str {
        "theta-star"
    }

    /// Ignores `seed` (deterministic) and the observer (no iterations).
    fn plan(
        &self,
        request: &PlanRequest<'_>,
        _seed: u64,
        _observer: &mut dyn PlanObserver,
    ) -> Result<PlanOutcome, PlanError> {
        search(request, false)
    }
}

/// Lazy Theta* (registry name `lazy-theta-star`; Nash, Koenig & Tovey 2010): Theta* that
/// defers the line-of-sight test to the expansion of a cell, one test per expansion instead of
/// one per neighbour. Deterministic; no parameters.
#[derive(Debug, Default, Clone, Copy)]
pub struct LazyThetaStar;

impl Planner for LazyThetaStar {
    fn name(&self) -> &str {
        "lazy-theta-star"
    }

    /// Ignores `seed` (deterministic) and the observer (no iterations).
    fn plan(
        &self,
        request: &PlanRequest<'_>,
        _seed: u64,
        _observer: &mut dyn PlanObserver,
    ) -> Result<PlanOutcome, PlanError> {
        search(request, true)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::NoopObserver;
    use antnav_grid::CellState::{Free as F, Occupied as O};
    use antnav_grid::{DiagonalRule, OccupancyGrid};

    fn c(x: usize, y: usize) -> GridCoord {
        GridCoord::new(x, y)
    }

    /// An open 5x3 field: the straight line from (0,0) to (4,2) is one segment, where A* needs
    /// a diagonal staircase: Theta* rewires every cell to the start.
    #[test]
    fn open_ground_is_one_segment() {
        let g = OccupancyGrid::from_rows_top_first(5, 3, 1.0, vec![F; 15]).unwrap();
        for planner in [&ThetaStar as &dyn Planner, &LazyThetaStar] {
            let o = planner
                .plan(
                    &PlanRequest::new(&g, c(0, 0), c(4, 2)),
                    0,
                    &mut NoopObserver,
                )
                .unwrap();
            assert_eq!(o.path, vec![c(0, 0), c(4, 2)], "{}", planner.name());
            assert!((o.length_m - 20f64.sqrt()).abs() < 1e-12);
            assert_eq!(o.turns, 0);
        }
    }

    /// Parent rewiring past a wall two cells high (rows top first, S start, G goal):
    /// ```text
    /// y=2  . . . . .
    /// y=1  . . # . .
    /// y=0  S . # . G
    /// ```
    /// A* (no corner cutting) climbs over the wall in seven cells, 4 + 2√2 = 6.83. Theta*
    /// rewires: (1,2) takes the start as parent (the segment from (0.5, 0.5) to (1.5, 2.5) stays
    /// left of x = 2), (3,2) takes (1,2) (along the free top row), and the goal takes (3,2):
    /// 2√5 + 2 = 6.47. The start does not see (2,2): that segment passes exactly through the
    /// wall's top-left corner point beside the blocked (2,1), which only corner cutting
    /// allows; with it the path is (0,0) -> (2,2) -> (4,0), 4√2 = 5.66.
    #[test]
    fn rewires_parents_round_a_wall() {
        let rows = vec![
            F, F, F, F, F, //
            F, F, O, F, F, //
            F, F, O, F, F,
        ];
        let g = OccupancyGrid::from_rows_top_first(5, 3, 1.0, rows).unwrap();
        let req = PlanRequest::new(&g, c(0, 0), c(4, 0));
        let a = crate::AStar::new()
            .plan(&req, 0, &mut NoopObserver)
            .unwrap();
        assert_eq!(a.path.len(), 7);
        assert!((a.length_m - (4.0 + 2.0 * 2f64.sqrt())).abs() < 1e-12);
        for planner in [&ThetaStar as &dyn Planner, &LazyThetaStar] {
            let o = planner.plan(&req, 0, &mut NoopObserver).unwrap();
            assert_eq!(
                o.path,
                vec![c(0, 0), c(1, 2), c(3, 2), c(4, 0)],
                "{}",
                planner.name()
            );
            assert!((o.length_m - (2.0 * 5f64.sqrt() + 2.0)).abs() < 1e-12);
            assert_eq!(o.turns, 2);
            let cut = planner
                .plan(
                    &req.with_diagonal(DiagonalRule::CornerCutting),
                    0,
                    &mut NoopObserver,
                )
                .unwrap();
            assert_eq!(
                cut.path,
                vec![c(0, 0), c(2, 2), c(4, 0)],
                "{}",
                planner.name()
            );
            assert!((cut.length_m - 4.0 * 2f64.sqrt()).abs() < 1e-12);
        }
    }

    /// Lazy Theta*'s deferred test (rows top first):
    /// ```text
    /// y=1  S # G
    /// y=0  . . .
    /// ```
    /// Expanding (0,0), Lazy Theta* assumes (1,0) sees the start; without corner cutting it
    /// does not (the segment passes the blocked (1,1)'s corner), so at the expansion of (1,0)
    /// its parent is repaired to (0,0), where Theta* put it at once. Both then reach the goal
    /// by (0,0) -> (2,0) -> (2,1), length 4.
    #[test]
    fn lazy_theta_star_repairs_an_assumed_parent() {
        // y=1  . # .
        // y=0  . . .
        let g = OccupancyGrid::from_rows_top_first(3, 2, 1.0, vec![F, O, F, F, F, F]).unwrap();
        let req = PlanRequest::new(&g, c(0, 1), c(2, 1));
        for planner in [&ThetaStar as &dyn Planner, &LazyThetaStar] {
            let o = planner.plan(&req, 0, &mut NoopObserver).unwrap();
            assert_eq!(
                o.path,
                vec![c(0, 1), c(0, 0), c(2, 0), c(2, 1)],
                "{}",
                planner.name()
            );
            assert!((o.length_m - 4.0).abs() < 1e-12);
        }
    }

    #[test]
    fn errors_are_the_exact_searches_errors() {
        let g = OccupancyGrid::from_rows_top_first(3, 1, 1.0, vec![F, O, F]).unwrap();
        for planner in [&ThetaStar as &dyn Planner, &LazyThetaStar] {
            let no_path = planner.plan(
                &PlanRequest::new(&g, c(0, 0), c(2, 0)),
                0,
                &mut NoopObserver,
            );
            assert!(matches!(no_path, Err(PlanError::NoPath(_))));
            let occupied = planner.plan(
                &PlanRequest::new(&g, c(1, 0), c(2, 0)),
                0,
                &mut NoopObserver,
            );
            assert!(matches!(
                occupied,
                Err(PlanError::Request(
                    crate::RequestError::StartOccupied { .. }
                ))
            ));
            let same = planner
                .plan(
                    &PlanRequest::new(&g, c(0, 0), c(0, 0)),
                    0,
                    &mut NoopObserver,
                )
                .unwrap();
            assert_eq!(same.path, vec![c(0, 0)]);
            assert_eq!(same.length_m, 0.0);
        }
    }
}
