//! Median time per plan of every planner in `registry::planner_names()` (so planners added
//! later join), one thread, default parameters, no corner cutting, in two criterion groups:
//! - `planners/trap20`: the 20x20 trap map of Simulation I (`worlds/sim1_traps_20x20.txt`),
//!   cell 1 to cell 400 (top-left to bottom-right);
//! - `planners/office`: the office world (`worlds/office_10x8.toml`) rasterised at its 0.05 m
//!   and inflated as `antnav run` does (`default_inflation_m` of the Burger URDF), pair
//!   `a-to-e` of `scenarios/pairs/office.toml`.
//!
//! `cargo bench -p antnav-scenario --bench planners` (criterion's own statistics, then one
//! table of medians over every timed plan). Ten samples per planner, the fewest criterion
//! allows, so the slow population planners on the office grid finish in minutes.

use std::path::PathBuf;
use std::time::{Duration, Instant};

use antnav_grid::{GridCoord, OccupancyGrid};
use antnav_planners as registry;
use antnav_planners::{NoopObserver, PlanRequest};
use antnav_scenario::PairsFile;
use criterion::{Criterion, criterion_main};

fn repo(path: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .join(path)
}

fn trap20() -> (OccupancyGrid, GridCoord, GridCoord) {
    let grid = antnav_grid::io::matrix::read_matrix(&repo("worlds/sim1_traps_20x20.txt"))
        .expect("worlds/sim1_traps_20x20.txt");
    (grid, GridCoord::new(0, 19), GridCoord::new(19, 0))
}

fn office() -> (OccupancyGrid, GridCoord, GridCoord) {
    let pairs = PairsFile::from_file(&repo("scenarios/pairs/office.toml")).expect("pairs file");
    let pair = pairs.pairs[0].clone();
    let world = antnav_world::World::from_file(&pairs.world.expect("a world")).expect("world");
    let robot =
        antnav_robot::load_urdf_file(&repo("robots/turtlebot3_burger.urdf")).expect("robot");
    let raw = world.rasterise().expect("raster");
    let inflation_m = antnav_scenario::run::default_inflation_m(&robot, world.resolution_m);
    let grid = antnav_grid::inflate::inflate(&raw, inflation_m).expect("inflate");
    let cell = |p: [f64; 2]| grid.cell_from_world(p[0], p[1]).expect("inside the map");
    let (start, goal) = (cell(pair.start_m), cell(pair.goal_m));
    (grid, start, goal)
}

/// Median in ms; NaN when nothing was timed (a filtered-out planner).
fn median_ms(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    1e3 * if n == 0 {
        f64::NAN
    } else if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

fn bench(c: &mut Criterion) {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .expect("a thread pool");
    let mut table: Vec<(String, &str, f64, usize)> = Vec::new();
    for (group_name, (grid, start, goal)) in
        [("planners/trap20", trap20()), ("planners/office", office())]
    {
        let request = PlanRequest::new(&grid, start, goal);
        let mut group = c.benchmark_group(group_name);
        group
            .sample_size(10)
            .warm_up_time(Duration::from_millis(500))
            .measurement_time(Duration::from_secs(3));
        for name in registry::planner_names() {
            // `ieaco-r` ranks by R and needs calibrated energy constants: named and skipped.
            let planner = match registry::make_planner(name, &[]) {
                Ok(p) => p,
                Err(e) => {
                    println!("{group_name}/{name}: skipped ({e})");
                    continue;
                }
            };
            let mut times_s = Vec::new();
            let mut seed = 0u64;
            group.bench_function(name, |b| {
                b.iter_custom(|iters| {
                    let mut total = Duration::ZERO;
                    for _ in 0..iters {
                        let t0 = Instant::now();
                        let out = pool.install(|| planner.plan(&request, seed, &mut NoopObserver));
                        let dt = t0.elapsed();
                        // A failed plan is reported, not timed as a success.
                        if out.is_ok() {
                            times_s.push(dt.as_secs_f64());
                        }
                        seed += 1;
                        total += dt;
                    }
                    total
                })
            });
            table.push((
                name.to_string(),
                group_name,
                median_ms(times_s.clone()),
                times_s.len(),
            ));
        }
        group.finish();
    }
    println!("\n| planner | trap20 median ms (plans) | office median ms (plans) |");
    println!("|---|---:|---:|");
    for name in registry::planner_names() {
        let cell = |g: &str| {
            table
                .iter()
                .find(|(n, gr, _, _)| n == name && *gr == g)
                .map_or("-".to_string(), |(_, _, ms, k)| format!("{ms:.3} ({k})"))
        };
        println!(
            "| {name} | {} | {} |",
            cell("planners/trap20"),
            cell("planners/office")
        );
    }
}

fn benches() {
    let mut c = Criterion::default().configure_from_args();
    bench(&mut c);
}

criterion_main!(benches);
