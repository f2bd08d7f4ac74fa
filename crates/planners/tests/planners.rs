//! The non-colony planners of the registry (A*, Dijkstra, Theta*, Lazy Theta*, GA, PSO) on
//! random grids with traps: every grid path is legal and visits no cell twice, GA and PSO find
//! a feasible path in every run, any-angle paths cross no occupied cell and no blocked corner
//! (checked with a segment test written here, not the planners' line of sight) and are never
//! longer than A*'s. Plus determinism across thread counts and the observer.

// Test code: a failed unwrap is a failed test, with its message.
#![allow(clippy::unwrap_used)]

use antnav_grid::CellState::{Free as F, Occupied as O};
use antnav_grid::path::count_turns;
use antnav_grid::{DiagonalRule, GridCoord, OccupancyGrid};
use antnav_planners as registry;
use antnav_planners::{
    IterationSnapshot, NoopObserver, PlanError, PlanObserver, PlanOutcome, PlanRequest,
    validate_request,
};
use proptest::prelude::*;

const RULES: [DiagonalRule; 2] = [DiagonalRule::NoCornerCutting, DiagonalRule::CornerCutting];

/// Grid planners: every step 8-adjacent.
const GRID_PLANNERS: [&str; 4] = ["astar", "dijkstra", "ga", "pso"];
/// Any-angle planners: vertices joined by segments.
const ANY_ANGLE: [&str; 2] = ["theta-star", "lazy-theta-star"];

/// Smaller populations than the default 50 x 100 keep the property test quick; the operators
/// are the same.
fn overrides(name: &str) -> Vec<(String, String)> {
    match name {
        "ga" | "pso" => vec![
            ("population".into(), "20".into()),
            ("iterations".into(), "30".into()),
        ],
        _ => vec![],
    }
}

fn plan(name: &str, request: &PlanRequest<'_>, seed: u64) -> Result<PlanOutcome, PlanError> {
    registry::make_planner(name, &overrides(name))
        .unwrap()
        .plan(request, seed, &mut NoopObserver)
}

fn free(grid: &OccupancyGrid, x: i64, y: i64) -> bool {
    x >= 0
        && y >= 0
        && (x as usize) < grid.width()
        && (y as usize) < grid.height()
        && grid.is_free(GridCoord::new(x as usize, y as usize))
}

/// A legal 8-connected step, written out: onto a free neighbour; a diagonal without corner
/// cutting needs both cells beside it free.
fn legal_step(grid: &OccupancyGrid, a: GridCoord, b: GridCoord, rule: DiagonalRule) -> bool {
    let (dx, dy) = (b.x as i64 - a.x as i64, b.y as i64 - a.y as i64);
    let (ax, ay) = (a.x as i64, a.y as i64);
    if dx.abs() > 1 || dy.abs() > 1 || (dx, dy) == (0, 0) || !free(grid, ax + dx, ay + dy) {
        return false;
    }
    if dx != 0 && dy != 0 && rule == DiagonalRule::NoCornerCutting {
        return free(grid, ax + dx, ay) && free(grid, ax, ay + dy);
    }
    true
}

/// Whether the segment between the centres of `a` and `b` meets the square of cell `(cx, cy)`:
/// the closed square when `closed`, else its interior. Exact, in doubled integer coordinates
/// (centres odd, cell edges even), by separating axes: the two box axes and the segment's
/// normal.
fn segment_meets_cell(a: GridCoord, b: GridCoord, cx: i64, cy: i64, closed: bool) -> bool {
    let (px, py) = (2 * a.x as i64 + 1, 2 * a.y as i64 + 1);
    let (qx, qy) = (2 * b.x as i64 + 1, 2 * b.y as i64 + 1);
    let (x0, x1, y0, y1) = (2 * cx, 2 * cx + 2, 2 * cy, 2 * cy + 2);
    let overlap = |lo: i64, hi: i64, b0: i64, b1: i64| {
        if closed {
            lo <= b1 && hi >= b0
        } else {
            lo < b1 && hi > b0
        }
    };
    if !overlap(px.min(qx), px.max(qx), x0, x1) || !overlap(py.min(qy), py.max(qy), y0, y1) {
        return false;
    }
    let side = |x: i64, y: i64| (qx - px) * (y - py) - (qy - py) * (x - px);
    let s = [side(x0, y0), side(x1, y0), side(x0, y1), side(x1, y1)];
    if closed {
        !(s.iter().all(|&v| v > 0) || s.iter().all(|&v| v < 0))
    } else {
        !(s.iter().all(|&v| v >= 0) || s.iter().all(|&v| v <= 0))
    }
}

/// The segment a-b is clear under `rule`: without corner cutting it touches no blocked cell
/// at all (not even a corner: a corner touched is always one where the segment passes between
/// cells, and the rule forbids a blocked cell there); with corner cutting it enters no blocked
/// cell's interior (it may pass between two blocked corners).
fn segment_clear(grid: &OccupancyGrid, a: GridCoord, b: GridCoord, rule: DiagonalRule) -> bool {
    let closed = rule == DiagonalRule::NoCornerCutting;
    (0..grid.height() as i64).all(|y| {
        (0..grid.width() as i64)
            .all(|x| free(grid, x, y) || !segment_meets_cell(a, b, x, y, closed))
    })
}

fn euclid_m(path: &[GridCoord], resolution_m: f64) -> f64 {
    path.windows(2)
        .map(|w| (w[0].x.abs_diff(w[1].x) as f64).hypot(w[0].y.abs_diff(w[1].y) as f64))
        .sum::<f64>()
        * resolution_m
}

fn no_repeats(path: &[GridCoord]) -> bool {
    let mut seen = std::collections::HashSet::new();
    path.iter().all(|c| seen.insert(*c))
}

/// A random grid of 4..13 x 4..13 cells with scattered obstacles and up to three traps (a cup
/// of three walls, open on a random side), start and goal on free cells.
fn random_trap_case() -> impl Strategy<Value = (OccupancyGrid, GridCoord, GridCoord)> {
    (4usize..13, 4usize..13, 0u32..25).prop_flat_map(|(w, h, percent)| {
        (
            proptest::collection::vec(0u32..100, w * h),
            proptest::collection::vec((0..w, 0..h, 0u8..4), 0..4),
            0..w * h,
            0..w * h,
        )
            .prop_map(move |(rolls, traps, s, t)| {
                let mut cells: Vec<_> = rolls
                    .iter()
                    .map(|&r| if r < percent { O } else { F })
                    .collect();
                for (tx, ty, open) in traps {
                    // A 3x3 cup with its corner at (tx, ty): walls on three sides.
                    for i in 0..3 {
                        for j in 0..3 {
                            let on_wall = match open {
                                0 => i == 0 || j == 0 || j == 2,
                                1 => i == 2 || j == 0 || j == 2,
                                2 => j == 0 || i == 0 || i == 2,
                                _ => j == 2 || i == 0 || i == 2,
                            };
                            let (x, y) = (tx + i, ty + j);
                            if on_wall && x < w && y < h {
                                cells[y * w + x] = O;
                            }
                        }
                    }
                }
                let frees: Vec<usize> = (0..w * h).filter(|&i| cells[i] == F).collect();
                let pick = |k: usize| {
                    let i = if frees.is_empty() {
                        k
                    } else {
                        frees[k % frees.len()]
                    };
                    GridCoord::new(i % w, i / w)
                };
                let (start, goal) = (pick(s), pick(t));
                (
                    OccupancyGrid::from_cells(w, h, 1.0, cells).expect("a valid size"),
                    start,
                    goal,
                )
            })
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(96))]

    #[test]
    fn every_run_gives_a_legal_simple_path((grid, start, goal) in random_trap_case(), seed in 0u64..1000) {
        for rule in RULES {
            let request = PlanRequest::new(&grid, start, goal).with_diagonal(rule);
            let expected = validate_request(&request);
            let astar = plan("astar", &request, seed);
            if let Err(e) = expected {
                for name in GRID_PLANNERS.iter().chain(&ANY_ANGLE) {
                    prop_assert_eq!(plan(name, &request, seed), Err(e.clone()), "{}", name);
                }
                continue;
            }
            let astar_m = astar.unwrap().length_m;
            for name in GRID_PLANNERS {
                // GA and PSO must find a feasible path in every run.
                let o = plan(name, &request, seed).unwrap_or_else(|e| panic!("{name}: {e}"));
                let p = &o.path;
                prop_assert_eq!((p[0], p[p.len() - 1]), (start, goal), "{}", name);
                prop_assert!(p.iter().all(|&c| grid.is_free(c)), "{} crosses an occupied cell", name);
                prop_assert!(
                    p.windows(2).all(|s| legal_step(&grid, s[0], s[1], rule)),
                    "{} takes an illegal step ({}): {:?}", name, rule, p
                );
                prop_assert!(no_repeats(p), "{} revisits a cell: {:?}", name, p);
                prop_assert!((o.length_m - euclid_m(p, 1.0)).abs() < 1e-9, "{}", name);
                prop_assert_eq!(o.turns, count_turns(p), "{}", name);
                prop_assert!(o.length_m >= astar_m - 1e-9, "{} beats the optimum", name);
            }
            for name in ANY_ANGLE {
                let o = plan(name, &request, seed).unwrap_or_else(|e| panic!("{name}: {e}"));
                let p = &o.path;
                prop_assert_eq!((p[0], p[p.len() - 1]), (start, goal), "{}", name);
                prop_assert!(no_repeats(p), "{} repeats a vertex: {:?}", name, p);
                for s in p.windows(2) {
                    prop_assert!(
                        segment_clear(&grid, s[0], s[1], rule),
                        "{}: segment {:?} -> {:?} is not clear ({})", name, s[0], s[1], rule
                    );
                }
                prop_assert!((o.length_m - euclid_m(p, 1.0)).abs() < 1e-9, "{}", name);
                prop_assert!(
                    o.length_m <= astar_m + 1e-9,
                    "{}: {} is longer than A*'s {}", name, o.length_m, astar_m
                );
                // The cells its segments sweep form a legal grid path.
                let traced = antnav_grid::path::traced_cells(p);
                prop_assert!(traced.windows(2).all(|s| legal_step(&grid, s[0], s[1], rule)));
            }
        }
    }
}

/// The independent segment test itself, on hand-made cases.
#[test]
fn segment_test_tells_corners_from_interiors() {
    let c = GridCoord::new;
    // (0,0) -> (2,2) passes exactly through the corners of (1,0)/(0,1) and (2,1)/(1,2).
    assert!(segment_meets_cell(c(0, 0), c(2, 2), 1, 0, true));
    assert!(!segment_meets_cell(c(0, 0), c(2, 2), 1, 0, false));
    assert!(segment_meets_cell(c(0, 0), c(2, 2), 1, 1, false));
    // (0,0) -> (2,1) enters (1,0) and (1,1) through their interiors, misses (0,1).
    assert!(segment_meets_cell(c(0, 0), c(2, 1), 1, 0, false));
    assert!(segment_meets_cell(c(0, 0), c(2, 1), 1, 1, false));
    assert!(!segment_meets_cell(c(0, 0), c(2, 1), 0, 1, true));
    // A horizontal segment along the row's centre line meets no cell of the next row.
    assert!(!segment_meets_cell(c(0, 0), c(3, 0), 1, 1, true));
}

/// The 20x20 trap map of the paper's Simulation I (`worlds/sim1_traps_20x20.txt`).
fn trap_map() -> OccupancyGrid {
    antnav_grid::io::matrix::read_matrix(&antnav_testdata::repo_file("worlds/sim1_traps_20x20.txt"))
        .unwrap()
}

/// GA and PSO give the same outcome on one thread and on two.
#[test]
fn population_planners_do_not_depend_on_the_thread_count() {
    let grid = trap_map();
    let request = PlanRequest::new(&grid, GridCoord::new(0, 19), GridCoord::new(19, 0));
    for name in ["ga", "pso"] {
        let run = |threads: usize| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap()
                .install(|| plan(name, &request, 11).unwrap())
        };
        assert_eq!(run(1), run(2), "{name}");
    }
}

#[derive(Default)]
struct Count {
    iterations: usize,
    best_lengths: Vec<f64>,
}

impl PlanObserver for Count {
    fn on_iteration(&mut self, s: &IterationSnapshot<'_>) {
        self.iterations += 1;
        assert_eq!(s.stats.iteration, self.iterations);
        let best = s.best_path.unwrap();
        assert!(s.iteration_best_path.is_some());
        self.best_lengths
            .push(antnav_grid::path::path_length_m(best, 1.0));
    }
}

/// GA and PSO at the default 50 x 100 on the trap map: a legal path in every one of five runs,
/// one observer call per iteration with a best path that never gets longer, and statistics
/// like the colony's.
#[test]
fn population_planners_report_like_the_colony() {
    let grid = trap_map();
    let (start, goal) = (GridCoord::new(0, 19), GridCoord::new(19, 0));
    for name in ["ga", "pso"] {
        let planner = registry::make_planner(name, &[]).unwrap();
        for seed in 0..5 {
            for rule in RULES {
                let request = PlanRequest::new(&grid, start, goal).with_diagonal(rule);
                let mut count = Count::default();
                let o = planner.plan(&request, seed, &mut count).unwrap();
                assert_eq!(count.iterations, 100);
                assert!(count.best_lengths.windows(2).all(|w| w[1] <= w[0]));
                assert!((count.best_lengths[99] - o.length_m).abs() < 1e-9);
                assert!(
                    o.path
                        .windows(2)
                        .all(|s| legal_step(&grid, s[0], s[1], rule))
                );
                assert!(no_repeats(&o.path));
                assert_eq!(o.stats.iterations.len(), 100);
                assert_eq!(o.stats.ants_total, 50 * 100);
                let conv = o.stats.convergence.unwrap();
                assert!(
                    conv.best_so_far_reached
                        .is_some_and(|k| (1..=100).contains(&k))
                );
                let last = o.stats.iterations.last().unwrap();
                assert_eq!(last.best_so_far_length_m, Some(o.length_m));
            }
        }
    }
}
