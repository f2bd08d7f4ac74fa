//! Benchmarks of the colony engine (`cargo bench -p antnav-aco --bench aco`).
//!
//! 1. Criterion: one full run (M = 50, K = 100, default parameters) of the presets `ieaco`,
//!    `ieaco-asrank`, `ieaco-ls` and `ieaco-nav` (the recommended one: on these maps `ieaco-ls`
//!    plus its fewest-turns pass) on the 20×20 trap map (`worlds/sim1_traps_20x20.txt`, cell
//!    1 → 400) and
//!    on the 30×30 map (`worlds/sim3_30x30.txt`, cell 1 → 900), no corner cutting, inside a
//!    1-thread rayon pool (the targets: ≤ 5 ms and ≤ 15 ms median) and a 2-thread one; also
//!    `ieaco-nav` with `stall-iterations = 40` (`ieaco-nav-stall40`), a speed option.
//!    `cargo bench -p antnav-aco --bench aco -- 1thread` runs only the single-threaded ones.
//! 2. A report on three 512×512 MovingAI maps of `../shared/bench-data/movingai`
//!    (random512-10-0, 8room_000, maze512-32-9): ten scenarios each from the longest buckets
//!    (the last ten lines of the `.scen`), IEACO with M = 50, K = 100 and a step cap of
//!    `max-steps = 4 × the scenario's optimal length` (a wandering ant on a 262 144-cell map
//!    would otherwise walk up to twice the free cells), two threads. It prints the median gap to
//!    the optimal length and the median time per plan (targets: ≤ 5 % at ≤ 2 s per plan).
//!    Skipped with a note when the folder is absent. `ACO_BENCH_SKIP_MOVINGAI=1` skips it;
//!    `ACO_BENCH_PRESET=NAME` runs another preset than `ieaco`.
//! 3. `ACO_BENCH_PROFILE=PRESET,MAP[,RUNS[,KEY=VALUE...]]` (MAP `sim1_traps_20x20` or
//!    `sim3_30x30`) runs only RUNS plans (default 1, seeds 1..=RUNS) of that preset with those
//!    overrides in a 1-thread pool and prints the ant steps: a driver for `perf` or
//!    `valgrind --tool=callgrind`, whose instruction count divided by the steps is the cost
//!    per ant step.

// A benchmark fails loudly on missing fixtures.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::path::Path;
use std::time::{Duration, Instant};

use antnav_aco::AcoPlanner;
use antnav_grid::io::matrix::read_matrix;
use antnav_grid::io::movingai::{read_map, read_scen};
use antnav_grid::numbering::coord_from_paper_number;
use antnav_grid::{DiagonalRule, OccupancyGrid};
use antnav_plan::{NoopObserver, PlanRequest, Planner};
use criterion::Criterion;

fn unit_map(name: &str) -> OccupancyGrid {
    read_matrix(&antnav_testdata::repo_file("worlds").join(name)).expect("map in worlds/")
}

/// A criterion group: name, preset, overrides.
type Colony = (
    &'static str,
    &'static str,
    &'static [(&'static str, &'static str)],
);

/// The criterion groups.
const COLONIES: [Colony; 5] = [
    ("ieaco", "ieaco", &[]),
    ("ieaco-asrank", "ieaco-asrank", &[]),
    ("ieaco-ls", "ieaco-ls", &[]),
    ("ieaco-nav", "ieaco-nav", &[]),
    // The speed option: the run ends after 40 iterations without a better path.
    (
        "ieaco-nav-stall40",
        "ieaco-nav",
        &[("stall-iterations", "40")],
    ),
];

fn colonies(c: &mut Criterion) {
    for threads in [1, 2] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        for (name, preset, overrides) in COLONIES {
            let overrides: Vec<(String, String)> = overrides
                .iter()
                .map(|(k, v)| (k.to_string(), v.to_string()))
                .collect();
            let planner = AcoPlanner::preset(preset, &overrides).unwrap();
            let mut group = c.benchmark_group(format!("{name}_m50_k100_{threads}thread"));
            group.sample_size(20);
            group.measurement_time(Duration::from_secs(4));
            for (name, size) in [("sim1_traps_20x20.txt", 20), ("sim3_30x30.txt", 30)] {
                let grid = unit_map(name);
                let start = coord_from_paper_number(size, size, 1).unwrap();
                let goal = coord_from_paper_number(size, size, (size * size) as u64).unwrap();
                let request = PlanRequest::new(&grid, start, goal);
                let mut seed = 0u64;
                group.bench_function(name.trim_end_matches(".txt"), |b| {
                    b.iter(|| {
                        seed += 1;
                        pool.install(|| planner.plan(&request, seed, &mut NoopObserver).unwrap())
                    })
                });
            }
            group.finish();
        }
    }
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

fn movingai(folder: &Path) {
    let preset = std::env::var("ACO_BENCH_PRESET").unwrap_or_else(|_| "ieaco".into());
    println!(
        "\n{preset} on 512x512 MovingAI maps (M = 50, K = 100, max-steps = 4 x optimum, 2 threads)"
    );
    println!(
        "{:<20} {:>8} {:>10} {:>12} {:>8} {:>9}",
        "map", "bucket", "optimum", preset, "gap %", "time s"
    );
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .unwrap();
    let (mut all_gaps, mut all_times) = (Vec::new(), Vec::new());
    for map in ["random512-10-0.map", "8room_000.map", "maze512-32-9.map"] {
        let grid = read_map(&folder.join(map)).unwrap();
        let scen = read_scen(&folder.join(format!("{map}.scen"))).unwrap();
        let (mut gaps, mut times) = (Vec::new(), Vec::new());
        for s in scen.iter().rev().take(10) {
            let cap = (4.0 * s.optimal_length).ceil() as usize;
            let planner =
                AcoPlanner::preset(&preset, &[("max-steps".into(), cap.to_string())]).unwrap();
            let request = PlanRequest::new(&grid, s.start, s.goal)
                .with_diagonal(DiagonalRule::NoCornerCutting);
            let t = Instant::now();
            let result = pool.install(|| planner.plan(&request, 1, &mut NoopObserver));
            let secs = t.elapsed().as_secs_f64();
            let (shown, gap) = match &result {
                Ok(o) => (
                    format!("{:.2}", o.length_m),
                    100.0 * (o.length_m - s.optimal_length) / s.optimal_length,
                ),
                Err(e) => (format!("fail: {e}"), f64::INFINITY),
            };
            println!(
                "{:<20} {:>8} {:>10.2} {:>12} {:>8.2} {:>9.3}",
                map, s.bucket, s.optimal_length, shown, gap, secs
            );
            gaps.push(gap);
            times.push(secs);
        }
        all_gaps.extend_from_slice(&gaps);
        all_times.extend_from_slice(&times);
        println!(
            "{:<20} median gap {:.2} %, median time {:.3} s per plan",
            map,
            median(&mut gaps),
            median(&mut times)
        );
    }
    println!(
        "all three maps: median gap {:.2} %, median time {:.3} s per plan",
        median(&mut all_gaps),
        median(&mut all_times)
    );
}

/// The driver of item 3 of the module docs.
fn profile(spec: &str) {
    let mut parts = spec.split(',');
    let preset = parts.next().unwrap();
    let map = parts
        .next()
        .expect("ACO_BENCH_PROFILE=PRESET,MAP[,RUNS[,KEY=VALUE...]]");
    let runs: u64 = parts.next().map_or(1, |r| r.parse().unwrap());
    let overrides: Vec<(String, String)> = parts
        .map(|kv| {
            let (k, v) = kv.split_once('=').unwrap();
            (k.to_string(), v.to_string())
        })
        .collect();
    let size = if map.contains("20x20") { 20 } else { 30 };
    let grid = unit_map(&format!("{map}.txt"));
    let start = coord_from_paper_number(size, size, 1).unwrap();
    let goal = coord_from_paper_number(size, size, (size * size) as u64).unwrap();
    let request = PlanRequest::new(&grid, start, goal);
    let planner = AcoPlanner::preset(preset, &overrides).unwrap();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let (mut steps, mut length_m) = (0u64, 0.0);
    for seed in 1..=runs {
        let o = pool.install(|| planner.plan(&request, seed, &mut NoopObserver).unwrap());
        steps += o.stats.nodes_expanded;
        length_m += o.length_m;
    }
    println!(
        "{preset} {map} {overrides:?}: {runs} runs, {steps} ant steps, mean length {:.4} m",
        length_m / runs as f64
    );
}

fn main() {
    if let Ok(spec) = std::env::var("ACO_BENCH_PROFILE") {
        return profile(&spec);
    }
    let mut c = Criterion::default().configure_from_args();
    colonies(&mut c);
    c.final_summary();
    if std::env::var_os("ACO_BENCH_SKIP_MOVINGAI").is_some() {
        return;
    }
    if let Some(folder) = antnav_testdata::bench_data("movingai", "MovingAI report") {
        movingai(&folder);
    }
}
