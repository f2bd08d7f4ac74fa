//! A* on the first 1000 scenarios of 512×512 MovingAI maps (`maze512-4-0`, `random512-10-0`
//! in `../shared/bench-data/movingai`), ours beside the `pathfinding` crate's
//! `directed::astar::astar` on the same queries: octile heuristic, no corner cutting, f64 costs.
//!
//! Two measurements per map:
//! 1. a pre-pass that times every query alone (best of a few runs each) and prints the median
//!    per query of both and their ratio; it also checks that both find the same lengths;
//! 2. criterion groups over the whole batch of 1000 queries (throughput in queries), whose
//!    per-iteration time divided by 1000 is the mean per query.
//!
//! Prints a note and does nothing when the data folder is absent.

use std::hint::black_box;
use std::ops::Add;
use std::path::Path;
use std::time::{Duration, Instant};

use antnav_grid::io::movingai::{MovingAiScenario, read_map, read_scen};
use antnav_grid::{DiagonalRule, GridCoord, OccupancyGrid};
use antnav_plan::search::octile_distance_cells;
use antnav_plan::{AStar, NoopObserver, PlanRequest, Planner};
use criterion::{Criterion, Throughput};
use pathfinding::num_traits::Zero;

/// Maps benchmarked, in this order.
const MAPS: [&str; 2] = ["maze512-4-0.map", "random512-10-0.map"];
/// Queries per map.
const QUERIES: usize = 1000;
/// Runs per query in the per-query pre-pass (the best is kept).
const REPEATS: usize = 3;

/// An f64 path cost with a total order, as `pathfinding` needs `Ord + Zero` costs.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Cost(f64);

impl Eq for Cost {}

impl PartialOrd for Cost {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for Cost {
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        self.0.total_cmp(&other.0)
    }
}

impl Add for Cost {
    type Output = Cost;
    fn add(self, rhs: Cost) -> Cost {
        Cost(self.0 + rhs.0)
    }
}

impl Zero for Cost {
    fn zero() -> Self {
        Cost(0.0)
    }
    fn is_zero(&self) -> bool {
        self.0 == 0.0
    }
}

/// The same query through `pathfinding`: successors from the grid's own neighbourhood (no
/// corner cutting), octile heuristic. Returns the length in cells.
fn pathfinding_astar(grid: &OccupancyGrid, start: GridCoord, goal: GridCoord) -> Option<f64> {
    pathfinding::directed::astar::astar(
        &start,
        |&c| {
            grid.neighbours(c, DiagonalRule::NoCornerCutting)
                .map(|(n, len)| (n, Cost(len)))
        },
        |&c| Cost(octile_distance_cells(c, goal)),
        |&c| c == goal,
    )
    .map(|(_, cost)| cost.0)
}

fn ours(planner: &AStar, grid: &OccupancyGrid, start: GridCoord, goal: GridCoord) -> Option<f64> {
    let request = PlanRequest::new(grid, start, goal);
    planner
        .plan(&request, 0, &mut NoopObserver)
        .ok()
        .map(|o| o.length_m)
}

fn load(dir: &Path, map: &str) -> Option<(OccupancyGrid, Vec<MovingAiScenario>)> {
    let grid = read_map(&dir.join(map))
        .map_err(|e| eprintln!("note: {e}"))
        .ok()?;
    let mut scen = read_scen(&dir.join(format!("{map}.scen")))
        .map_err(|e| eprintln!("note: {e}"))
        .ok()?;
    scen.truncate(QUERIES);
    Some((grid, scen))
}

fn median(mut v: Vec<Duration>) -> Duration {
    v.sort();
    v[v.len() / 2]
}

/// Times each query alone (best of `REPEATS`), checks both agree, prints medians and ratio.
fn per_query_medians(map: &str, grid: &OccupancyGrid, scen: &[MovingAiScenario]) {
    let planner = AStar::new();
    let (mut t_ours, mut t_theirs) = (Vec::new(), Vec::new());
    for s in scen {
        let mut best = (Duration::MAX, Duration::MAX);
        let (mut a, mut b) = (None, None);
        for _ in 0..REPEATS {
            let t0 = Instant::now();
            a = black_box(ours(&planner, grid, s.start, s.goal));
            let t1 = Instant::now();
            b = black_box(pathfinding_astar(grid, s.start, s.goal));
            let t2 = Instant::now();
            best = (best.0.min(t1 - t0), best.1.min(t2 - t1));
        }
        match (a, b) {
            (Some(a), Some(b)) => assert!(
                (a - b).abs() < 1e-6 && (a - s.optimal_length).abs() <= 1e-4f64.max(1e-5 * a),
                "{map}: {:?} -> {:?}: ours {a}, pathfinding {b}, optimal {}",
                s.start,
                s.goal,
                s.optimal_length
            ),
            other => panic!("{map}: {:?} -> {:?}: {other:?}", s.start, s.goal),
        }
        t_ours.push(best.0);
        t_theirs.push(best.1);
    }
    let (m_ours, m_theirs) = (median(t_ours), median(t_theirs));
    println!(
        "{map}: {} queries, median per query: antnav A* {:.2} µs, pathfinding astar {:.2} µs, \
         ratio {:.2}x",
        scen.len(),
        m_ours.as_secs_f64() * 1e6,
        m_theirs.as_secs_f64() * 1e6,
        m_theirs.as_secs_f64() / m_ours.as_secs_f64()
    );
}

fn astar_movingai(c: &mut Criterion) {
    let Some(dir) = antnav_testdata::bench_data("movingai", "astar_movingai benchmark") else {
        return;
    };
    for map in MAPS {
        let Some((grid, scen)) = load(&dir, map) else {
            eprintln!("note: {map} or its .scen missing; skipped");
            continue;
        };
        per_query_medians(map, &grid, &scen);
        let mut group = c.benchmark_group(format!("astar_movingai/{map}"));
        group.throughput(Throughput::Elements(scen.len() as u64));
        let planner = AStar::new();
        group.bench_function("antnav_astar", |b| {
            b.iter(|| {
                for s in &scen {
                    black_box(ours(&planner, &grid, s.start, s.goal));
                }
            })
        });
        group.bench_function("pathfinding_astar", |b| {
            b.iter(|| {
                for s in &scen {
                    black_box(pathfinding_astar(&grid, s.start, s.goal));
                }
            })
        });
        group.finish();
    }
}

/// Runs the benchmark with a short configuration (the whole bench takes well under 2 min).
fn main() {
    let mut c = Criterion::default()
        .sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(4))
        .configure_from_args();
    astar_movingai(&mut c);
    c.final_summary();
}
