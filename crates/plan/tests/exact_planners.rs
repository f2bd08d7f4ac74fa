//! A* and Dijkstra: corner rules, optimality against brute force, tie-breaking, every error.

use antnav_plan::{NoPath, RequestError, Stopped};
use std::sync::atomic::AtomicBool;

use antnav_grid::CellState::{self, Free as F, Occupied as O, Unknown as U};
use antnav_grid::path::{count_turns, path_length_m};
use antnav_grid::{DiagonalRule, GridCoord, OccupancyGrid};
use antnav_plan::search::{GridSearch, octile_distance_cells};
use antnav_plan::{
    AStar, Budget, Dijkstra, NoopObserver, PlanError, PlanOutcome, PlanRequest, Planner,
    validate_request,
};
use proptest::prelude::*;

const RULES: [DiagonalRule; 2] = [DiagonalRule::NoCornerCutting, DiagonalRule::CornerCutting];

fn c(x: usize, y: usize) -> GridCoord {
    GridCoord::new(x, y)
}

fn plan(
    planner: &dyn Planner,
    grid: &OccupancyGrid,
    start: GridCoord,
    goal: GridCoord,
    rule: DiagonalRule,
) -> Result<PlanOutcome, PlanError> {
    let request = PlanRequest::new(grid, start, goal).with_diagonal(rule);
    planner.plan(&request, 0, &mut NoopObserver)
}

/// The eight moves and their lengths (cells), written here again rather than taken from the
/// grid crate, so the oracle below shares no move rule with the planners it checks.
const ORACLE_MOVES: [(i64, i64, f64); 8] = [
    (1, 0, 1.0),
    (1, 1, std::f64::consts::SQRT_2),
    (0, 1, 1.0),
    (-1, 1, std::f64::consts::SQRT_2),
    (-1, 0, 1.0),
    (-1, -1, std::f64::consts::SQRT_2),
    (0, -1, 1.0),
    (1, -1, std::f64::consts::SQRT_2),
];

/// Whether (x, y) is inside `grid` and free, from the cell states alone.
fn free_at(grid: &OccupancyGrid, x: i64, y: i64) -> bool {
    x >= 0
        && y >= 0
        && (x as usize) < grid.width()
        && (y as usize) < grid.height()
        && grid.get(c(x as usize, y as usize)) == CellState::Free
}

/// The move rule, written again from its definition: a step needs a free target; a diagonal
/// without corner cutting also needs both orthogonal cells beside it free.
fn oracle_step(
    grid: &OccupancyGrid,
    from: GridCoord,
    dx: i64,
    dy: i64,
    rule: DiagonalRule,
) -> bool {
    let (x, y) = (from.x as i64, from.y as i64);
    let target = free_at(grid, x + dx, y + dy);
    let diagonal = dx != 0 && dy != 0;
    match rule {
        DiagonalRule::NoCornerCutting if diagonal => {
            target && free_at(grid, x + dx, y) && free_at(grid, x, y + dy)
        }
        _ => target,
    }
}

#[test]
fn the_oracle_move_rule_is_the_documented_one() {
    // Top-left first: (0,1) free, (1,1) occupied, (0,0) free, (1,0) free.
    let g = grid_from(2, &[F, O, F, F]);
    // (0,0) -> (1,1): target occupied.
    assert!(!oracle_step(&g, c(0, 0), 1, 1, DiagonalRule::CornerCutting));
    // (1,0) -> (0,1): corner (0,0) free, corner (1,1) occupied.
    assert!(oracle_step(&g, c(1, 0), -1, 1, DiagonalRule::CornerCutting));
    assert!(!oracle_step(
        &g,
        c(1, 0),
        -1,
        1,
        DiagonalRule::NoCornerCutting
    ));
    // Off the grid.
    assert!(!oracle_step(
        &g,
        c(0, 0),
        -1,
        0,
        DiagonalRule::CornerCutting
    ));
    assert!(oracle_step(
        &g,
        c(0, 0),
        0,
        1,
        DiagonalRule::NoCornerCutting
    ));
}

/// Shortest distances (cells) from `start` to every cell by Bellman–Ford over [`oracle_step`]:
/// relax every edge until nothing changes. `INFINITY` when unreachable.
fn bellman_ford(grid: &OccupancyGrid, start: GridCoord, rule: DiagonalRule) -> Vec<f64> {
    let mut dist = vec![f64::INFINITY; grid.len()];
    dist[start.y * grid.width() + start.x] = 0.0;
    loop {
        let mut changed = false;
        for y in 0..grid.height() {
            for x in 0..grid.width() {
                let i = y * grid.width() + x;
                if !free_at(grid, x as i64, y as i64) || dist[i].is_infinite() {
                    continue;
                }
                for (dx, dy, len) in ORACLE_MOVES {
                    if oracle_step(grid, c(x, y), dx, dy, rule) {
                        let j = (y as i64 + dy) as usize * grid.width() + (x as i64 + dx) as usize;
                        if dist[i] + len < dist[j] - 1e-12 {
                            dist[j] = dist[i] + len;
                            changed = true;
                        }
                    }
                }
            }
        }
        if !changed {
            return dist;
        }
    }
}

/// Checks that `outcome` is a valid path from `start` to `goal` under `rule` whose reported
/// length and turns match the path.
fn assert_valid(
    grid: &OccupancyGrid,
    outcome: &PlanOutcome,
    start: GridCoord,
    goal: GridCoord,
    rule: DiagonalRule,
) {
    let path = &outcome.path;
    assert_eq!(path.first(), Some(&start));
    assert_eq!(path.last(), Some(&goal));
    for pair in path.windows(2) {
        let dx = pair[1].x as i64 - pair[0].x as i64;
        let dy = pair[1].y as i64 - pair[0].y as i64;
        assert!(
            dx.abs() <= 1 && dy.abs() <= 1 && (dx, dy) != (0, 0),
            "{:?} -> {:?} is not a move",
            pair[0],
            pair[1]
        );
        assert!(
            oracle_step(grid, pair[0], dx, dy, rule),
            "illegal step {pair:?}"
        );
    }
    assert_eq!(outcome.length_m, path_length_m(path, grid.resolution_m()));
    assert_eq!(outcome.turns, count_turns(path));
}

fn grid_from(width: usize, rows_top_first: &[CellState]) -> OccupancyGrid {
    OccupancyGrid::from_rows_top_first(
        width,
        rows_top_first.len() / width,
        1.0,
        rows_top_first.to_vec(),
    )
    .expect("a valid size")
}

#[test]
fn a_diagonal_between_two_blocked_corners_needs_corner_cutting() {
    // # .
    // . #     start (0,0) bottom-left, goal (1,1) top-right
    let g = grid_from(2, &[O, F, F, O]);
    for planner in [&AStar::new() as &dyn Planner, &Dijkstra::new()] {
        assert_eq!(
            plan(planner, &g, c(0, 0), c(1, 1), DiagonalRule::NoCornerCutting),
            Err(NoPath {
                start: c(0, 0),
                goal: c(1, 1),
                rule: DiagonalRule::NoCornerCutting
            }
            .into())
        );
        let out = plan(planner, &g, c(0, 0), c(1, 1), DiagonalRule::CornerCutting).unwrap();
        assert_eq!(out.path, vec![c(0, 0), c(1, 1)]);
        assert_eq!(out.length_m, std::f64::consts::SQRT_2);
    }
}

#[test]
fn one_blocked_corner_forbids_the_diagonal_only_without_corner_cutting() {
    // . . .
    // . . .
    // . # .    (1,0) blocked; from (0,0) to (2,1)
    let g = grid_from(3, &[F, F, F, F, F, F, F, O, F]);
    for planner in [&AStar::new() as &dyn Planner, &Dijkstra::new()] {
        let out = plan(planner, &g, c(0, 0), c(2, 1), DiagonalRule::NoCornerCutting).unwrap();
        // (0,0) -> (1,0) is blocked and (0,0) -> (1,1) would cut the corner of (1,0), so the
        // first move is north; then (0,1) -> (1,1) -> (2,1): 3 straight steps, the optimum.
        assert_eq!(out.length_m, 3.0);
        assert_eq!(out.path[1], c(0, 1));
        assert_valid(&g, &out, c(0, 0), c(2, 1), DiagonalRule::NoCornerCutting);
        let out = plan(planner, &g, c(0, 0), c(2, 1), DiagonalRule::CornerCutting).unwrap();
        // (0,0) -> (1,1) cuts past the blocked (1,0); then one step east: 1 + √2.
        assert_eq!(out.path, vec![c(0, 0), c(1, 1), c(2, 1)]);
        assert_eq!(out.length_m, 1.0 + std::f64::consts::SQRT_2);
        assert_eq!(out.turns, 1);
    }
}

#[test]
fn unknown_cells_are_not_traversable() {
    // . U .
    let g = grid_from(3, &[F, U, F]);
    for rule in RULES {
        assert!(matches!(
            plan(&AStar::new(), &g, c(0, 0), c(2, 0), rule),
            Err(PlanError::NoPath(_))
        ));
    }
}

#[test]
fn start_equal_to_goal_is_a_one_point_path() {
    let g = OccupancyGrid::new(3, 3, 0.05).unwrap();
    for planner in [&AStar::new() as &dyn Planner, &Dijkstra::new()] {
        let out = plan(planner, &g, c(1, 1), c(1, 1), DiagonalRule::NoCornerCutting).unwrap();
        assert_eq!(out.path, vec![c(1, 1)]);
        assert_eq!(out.length_m, 0.0);
        assert_eq!(out.turns, 0);
        assert_eq!(out.stats.nodes_expanded, 1);
    }
}

#[test]
fn lengths_are_scaled_by_the_resolution() {
    let g = OccupancyGrid::new(10, 10, 0.05).unwrap();
    let out = plan(
        &AStar::new(),
        &g,
        c(0, 0),
        c(9, 3),
        DiagonalRule::NoCornerCutting,
    )
    .unwrap();
    // 3 diagonal + 6 straight steps.
    assert!((out.length_m - 0.05 * (6.0 + 3.0 * std::f64::consts::SQRT_2)).abs() < 1e-15);
}

#[test]
fn astar_runs_straight_at_the_goal_on_open_ground() {
    // With ties broken towards higher g, A* expands only the straight line: k + 1 cells.
    let g = OccupancyGrid::new(40, 40, 1.0).unwrap();
    let out = plan(
        &AStar::new(),
        &g,
        c(3, 7),
        c(33, 7),
        DiagonalRule::NoCornerCutting,
    )
    .unwrap();
    assert_eq!(out.stats.nodes_expanded, 31);
    assert_eq!(out.path.len(), 31);
    assert_eq!(out.turns, 0);
    let dijkstra = plan(
        &Dijkstra::new(),
        &g,
        c(3, 7),
        c(33, 7),
        DiagonalRule::NoCornerCutting,
    )
    .unwrap();
    assert_eq!(dijkstra.length_m, 30.0);
    assert!(dijkstra.stats.nodes_expanded > 31 * 20);
}

#[test]
fn ties_are_broken_by_the_documented_rule() {
    // Open 5x3 grid, (0,0) -> (4,2): every optimal path has 2 diagonal and 2 straight steps.
    // A* pops equal f by higher g, then lower cell index. From (0,0) both (1,0) [index 1] and
    // (1,1) [index 6] lie on optimal paths; (1,1) has the higher g (√2 > 1) and is expanded
    // first, and so on: the diagonals come first, then the straight run east.
    let g = OccupancyGrid::new(5, 3, 1.0).unwrap();
    let out = plan(
        &AStar::new(),
        &g,
        c(0, 0),
        c(4, 2),
        DiagonalRule::NoCornerCutting,
    )
    .unwrap();
    assert_eq!(out.path, vec![c(0, 0), c(1, 1), c(2, 2), c(3, 2), c(4, 2)]);
    // Dijkstra pops by lowest g, then lowest index, and a cell keeps the parent that first
    // offered its lowest g. By hand (g of (x, y) is (x - y) + y√2 here): the goal's optimal
    // predecessors are (3,1) (g 2 + √2 = 3.41, by a diagonal) and (3,2) (g 1 + 2√2 = 3.83, by a
    // step east); (3,1) is expanded first and keeps the goal. (3,1)'s are (2,0) (g 2, diagonal)
    // and (2,1) (g 1 + √2, east): (2,0) first. (2,0)'s only one is (1,0), whose is (0,0). So
    // Dijkstra runs east first, then the diagonals: the mirror of A*'s path.
    let d1 = plan(
        &Dijkstra::new(),
        &g,
        c(0, 0),
        c(4, 2),
        DiagonalRule::NoCornerCutting,
    )
    .unwrap();
    assert_eq!(d1.length_m, out.length_m);
    assert_eq!(d1.path, vec![c(0, 0), c(1, 0), c(2, 0), c(3, 1), c(4, 2)]);
    for _ in 0..3 {
        let d = plan(
            &Dijkstra::new(),
            &g,
            c(0, 0),
            c(4, 2),
            DiagonalRule::NoCornerCutting,
        )
        .unwrap();
        assert_eq!(d, d1);
    }
}

#[test]
fn reused_buffers_and_threads_give_identical_outcomes() {
    let mut cells = vec![F; 30 * 30];
    for (i, cell) in cells.iter_mut().enumerate() {
        if (i * 7919) % 11 < 3 {
            *cell = O;
        }
    }
    let g = OccupancyGrid::from_cells(30, 30, 1.0, cells).unwrap();
    let (s, t) = (c(0, 0), c(29, 29));
    let mut gs = g.clone();
    gs.set(s, F).unwrap();
    gs.set(t, F).unwrap();
    let astar = AStar::new();
    let fresh = plan(&AStar::new(), &gs, s, t, DiagonalRule::NoCornerCutting);
    // A different query in between leaves stale marks in the reused buffers.
    let _ = plan(&astar, &gs, t, c(5, 5), DiagonalRule::CornerCutting);
    let reused = plan(&astar, &gs, s, t, DiagonalRule::NoCornerCutting);
    assert_eq!(fresh, reused);
    let from_threads: Vec<_> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..3)
            .map(|_| scope.spawn(|| plan(&astar, &gs, s, t, DiagonalRule::NoCornerCutting)))
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    for r in from_threads {
        assert_eq!(r, fresh);
    }
    // A GridSearch used on a bigger grid, then a smaller one, still answers right.
    let mut search = GridSearch::new();
    let big = OccupancyGrid::new(50, 50, 1.0).unwrap();
    search
        .astar(&PlanRequest::new(&big, c(0, 0), c(49, 49)))
        .unwrap();
    assert_eq!(search.astar(&PlanRequest::new(&gs, s, t)), fresh);
}

#[test]
fn every_error_is_reported() {
    // . # .
    // . # .
    // . . .   a wall with a gap at the bottom; (2,2) reachable, nothing is blocked off
    let g = grid_from(3, &[F, O, F, F, O, F, F, F, F]);
    // . # .  walled off: (2,0) unreachable from (0,0)
    let walled = grid_from(3, &[F, O, F]);
    for planner in [&AStar::new() as &dyn Planner, &Dijkstra::new()] {
        let rule = DiagonalRule::NoCornerCutting;
        assert_eq!(
            plan(planner, &g, c(3, 0), c(0, 0), rule),
            Err(RequestError::StartOutOfBounds {
                cell: c(3, 0),
                width: 3,
                height: 3
            }
            .into())
        );
        assert_eq!(
            plan(planner, &g, c(0, 0), c(0, 9), rule),
            Err(RequestError::GoalOutOfBounds {
                cell: c(0, 9),
                width: 3,
                height: 3
            }
            .into())
        );
        assert_eq!(
            plan(planner, &g, c(1, 2), c(0, 0), rule),
            Err(RequestError::StartOccupied { cell: c(1, 2) }.into())
        );
        assert_eq!(
            plan(planner, &g, c(0, 0), c(1, 1), rule),
            Err(RequestError::GoalOccupied { cell: c(1, 1) }.into())
        );
        let no_path = Err(NoPath {
            start: c(0, 0),
            goal: c(2, 0),
            rule,
        }
        .into());
        assert_eq!(plan(planner, &walled, c(0, 0), c(2, 0), rule), no_path);

        // The budget: the path (0,2) -> (0,1) -> (1,0) ... needs several expansions.
        let budget = |max| PlanRequest {
            budget: Budget {
                max_expansions: Some(max),
                cancel: None,
            },
            ..PlanRequest::new(&g, c(0, 2), c(2, 2))
        };
        assert_eq!(
            planner.plan(&budget(2), 0, &mut NoopObserver),
            Err(Stopped::BudgetExhausted { expanded: 2 }.into())
        );
        assert_eq!(
            planner.plan(&budget(0), 0, &mut NoopObserver),
            Err(Stopped::BudgetExhausted { expanded: 0 }.into())
        );
        let full = planner
            .plan(&budget(u64::MAX), 0, &mut NoopObserver)
            .unwrap();
        let exact = planner
            .plan(&budget(full.stats.nodes_expanded), 0, &mut NoopObserver)
            .unwrap();
        assert_eq!(exact, full);
        assert_eq!(
            planner.plan(&budget(full.stats.nodes_expanded - 1), 0, &mut NoopObserver),
            Err(Stopped::BudgetExhausted {
                expanded: full.stats.nodes_expanded - 1
            }
            .into())
        );

        // Cancellation, checked before the first expansion.
        let stop = AtomicBool::new(true);
        let cancelled = PlanRequest {
            budget: Budget {
                max_expansions: None,
                cancel: Some(&stop),
            },
            ..PlanRequest::new(&g, c(0, 2), c(2, 2))
        };
        assert_eq!(
            planner.plan(&cancelled, 0, &mut NoopObserver),
            Err(Stopped::Cancelled.into())
        );
        let go_on = AtomicBool::new(false);
        let running = PlanRequest {
            budget: Budget {
                max_expansions: None,
                cancel: Some(&go_on),
            },
            ..cancelled
        };
        assert!(planner.plan(&running, 0, &mut NoopObserver).is_ok());

        // Unreachable goals are NoPath whatever the budget, as if validated first.
        let tight = PlanRequest {
            budget: Budget {
                max_expansions: Some(0),
                cancel: Some(&stop),
            },
            ..PlanRequest::new(&walled, c(0, 0), c(2, 0))
        };
        assert_eq!(planner.plan(&tight, 0, &mut NoopObserver), no_path);
        let cancelled_unreachable = PlanRequest {
            budget: Budget {
                max_expansions: None,
                cancel: Some(&stop),
            },
            ..tight
        };
        assert_eq!(
            planner.plan(&cancelled_unreachable, 0, &mut NoopObserver),
            no_path
        );
    }
}

#[test]
fn octile_distance_is_the_free_space_length() {
    assert_eq!(octile_distance_cells(c(0, 0), c(0, 0)), 0.0);
    assert_eq!(octile_distance_cells(c(0, 0), c(5, 0)), 5.0);
    assert_eq!(
        octile_distance_cells(c(5, 5), c(2, 1)),
        1.0 + 3.0 * std::f64::consts::SQRT_2
    );
}

/// A random grid of up to 9x9 cells, about `percent`% occupied, with start and goal anywhere
/// (possibly outside or on obstacles).
fn random_case() -> impl Strategy<Value = (OccupancyGrid, GridCoord, GridCoord)> {
    (1usize..10, 1usize..10, 0u32..45).prop_flat_map(|(w, h, percent)| {
        (
            proptest::collection::vec(0u32..100, w * h),
            0..w + 1,
            0..h + 1,
            0..w + 1,
            0..h + 1,
        )
            .prop_map(move |(rolls, sx, sy, gx, gy)| {
                let cells = rolls
                    .iter()
                    .map(|&r| if r < percent { O } else { F })
                    .collect();
                (
                    OccupancyGrid::from_cells(w, h, 1.0, cells).expect("a valid size"),
                    c(sx, sy),
                    c(gx, gy),
                )
            })
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    #[test]
    fn astar_and_dijkstra_equal_bellman_ford((grid, start, goal) in random_case()) {
        for rule in RULES {
            let request = PlanRequest::new(&grid, start, goal).with_diagonal(rule);
            let expected = validate_request(&request);
            let a = AStar::new().plan(&request, 0, &mut NoopObserver);
            let d = Dijkstra::new().plan(&request, 0, &mut NoopObserver);
            match expected {
                Err(e) => {
                    prop_assert_eq!(a, Err(e.clone()));
                    prop_assert_eq!(d, Err(e));
                }
                Ok(()) => {
                    let a = a.unwrap();
                    let d = d.unwrap();
                    let truth = bellman_ford(&grid, start, rule)[grid.index(goal)];
                    prop_assert!((a.length_m - truth).abs() < 1e-9, "A* {} vs {}", a.length_m, truth);
                    prop_assert!((d.length_m - truth).abs() < 1e-9, "Dijkstra {} vs {}", d.length_m, truth);
                    assert_valid(&grid, &a, start, goal, rule);
                    assert_valid(&grid, &d, start, goal, rule);
                    prop_assert!(a.stats.nodes_expanded <= d.stats.nodes_expanded);
                }
            }
        }
    }
}
