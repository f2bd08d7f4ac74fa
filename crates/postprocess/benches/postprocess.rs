//! Path post-processing on A*'s paths (`cargo bench -p antnav-postprocess --bench postprocess`).
//!
//! 1. A report, one row per map and mode (off, shortcut, smooth with the default Nav2
//!    parameters), no corner cutting: length, turns, total heading change and minimum clearance
//!    after post-processing, and the median time of one `post_process` call (of 5). Maps:
//!    every unit grid of `worlds/` and `worlds/heldout/` from the paper's cell 1 to its last cell;
//!    the ROS map `worlds/maps/lab_scan.yaml` inflated by the Burger's 0.105 m radius from its
//!    first to its last free cell (row-major, row 0 at the bottom); when
//!    `../shared/bench-data` is present (or `ANTNAV_BENCH_DATA` names that folder), the
//!    `ros-maps/turtlebot3_world` map the same way and the last (longest) scenario of three
//!    MovingAI maps.
//! 2. Criterion: `post_process` in the shortcut and smooth modes on `sim3_30x30` and
//!    `lab_scan`.

// A benchmark fails loudly on missing fixtures.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use antnav_grid::io::matrix::read_matrix;
use antnav_grid::io::movingai::{read_map, read_scen};
use antnav_grid::io::ros::read_map_yaml;
use antnav_grid::numbering::coord_from_paper_number;
use antnav_grid::{DiagonalRule, DistanceField, GridCoord, OccupancyGrid, distance_transform};
use antnav_plan::{AStar, NoopObserver, PlanRequest, Planner};
use antnav_postprocess::{PostProcess, SmoothParams, post_process};
use criterion::Criterion;

/// TurtleBot3 Burger radius used by its firmware, m (the ROBOTIS TurtleBot3 firmware's robot radius).
const ROBOT_RADIUS_M: f64 = 0.105;
const RULE: DiagonalRule = DiagonalRule::NoCornerCutting;

/// A planning case: the planning grid, the raw grid's distance field, A*'s path.
struct Case {
    name: String,
    grid: OccupancyGrid,
    clearance: DistanceField,
    path: Vec<GridCoord>,
}

fn astar_case(
    name: String,
    raw: &OccupancyGrid,
    grid: OccupancyGrid,
    start: GridCoord,
    goal: GridCoord,
) -> Option<Case> {
    let request = PlanRequest::new(&grid, start, goal).with_diagonal(RULE);
    match AStar::new().plan(&request, 0, &mut NoopObserver) {
        Ok(outcome) => Some(Case {
            name,
            clearance: distance_transform(raw),
            path: outcome.path,
            grid,
        }),
        Err(e) => {
            eprintln!("note: {name}: {e}; skipped");
            None
        }
    }
}

fn unit_grid_case(path: &Path) -> Option<Case> {
    let grid = read_matrix(path).expect("a unit-grid map");
    let (w, h) = (grid.width(), grid.height());
    let start = coord_from_paper_number(w, h, 1).unwrap();
    let goal = coord_from_paper_number(w, h, (w * h) as u64).unwrap();
    let name = path.file_stem().unwrap().to_string_lossy().into_owned();
    astar_case(name, &grid.clone(), grid, start, goal)
}

/// A ROS map inflated by the robot radius, from its first to its last free cell.
fn ros_case(name: &str, yaml: &Path) -> Option<Case> {
    let raw = read_map_yaml(yaml).expect("a ROS map");
    let grid = antnav_grid::inflate::inflate(&raw, ROBOT_RADIUS_M).unwrap();
    let free: Vec<usize> = (0..grid.len())
        .filter(|&i| grid.is_free(grid.coord(i)))
        .collect();
    let (first, last) = (*free.first()?, *free.last()?);
    astar_case(
        name.to_string(),
        &raw,
        grid.clone(),
        grid.coord(first),
        grid.coord(last),
    )
}

fn bench_data_dir() -> Option<PathBuf> {
    match std::env::var_os("ANTNAV_BENCH_DATA") {
        Some(dir) => Some(PathBuf::from(dir)),
        None => antnav_testdata::bench_data(".", "the bench-data rows of the report"),
    }
}

fn cases() -> Vec<Case> {
    let mut out = Vec::new();
    for dir in ["worlds", "worlds/heldout"] {
        let files = antnav_testdata::files_with(&antnav_testdata::repo_file(dir), "txt").unwrap();
        out.extend(files.iter().filter_map(|f| unit_grid_case(f)));
    }
    out.extend(ros_case(
        "lab_scan",
        &antnav_testdata::repo_file("worlds/maps/lab_scan.yaml"),
    ));
    if let Some(data) = bench_data_dir() {
        let tb3 = data.join("ros-maps/turtlebot3_world/map.yaml");
        if tb3.is_file() {
            out.extend(ros_case("turtlebot3_world", &tb3));
        }
        for map in ["arena.map", "8room_000.map", "random512-10-0.map"] {
            let map_path = data.join("movingai").join(map);
            let scen_path = data.join("movingai").join(format!("{map}.scen"));
            if !(map_path.is_file() && scen_path.is_file()) {
                continue;
            }
            let grid = read_map(&map_path).unwrap();
            let scen = read_scen(&scen_path).unwrap();
            let Some(last) = scen.last() else { continue };
            out.extend(astar_case(
                map.trim_end_matches(".map").to_string(),
                &grid.clone(),
                grid,
                last.start,
                last.goal,
            ));
        }
    }
    out
}

fn report(cases: &[Case]) {
    println!(
        "post-processing of A*'s paths ({RULE}), default SmoothParams; time: median of 5 calls"
    );
    println!(
        "| map | cells | mode | length_m | turns | heading change rad | min clearance m | time |"
    );
    println!("|---|---|---|---|---|---|---|---|");
    let params = SmoothParams::default();
    for case in cases {
        for mode in PostProcess::ALL {
            let mut times: Vec<Duration> = Vec::new();
            let mut result = None;
            for _ in 0..5 {
                let t0 = Instant::now();
                let p = post_process(&case.path, &case.grid, &case.clearance, RULE, mode, &params)
                    .unwrap();
                times.push(t0.elapsed());
                result = Some(p);
            }
            times.sort();
            let p = result.unwrap();
            let q = p.after;
            println!(
                "| {} | {} | {} | {:.3} | {} | {:.3} | {:.3} | {:.3?} |",
                case.name,
                case.path.len(),
                mode,
                q.length_m,
                q.turns,
                q.total_heading_change_rad,
                q.min_clearance_m,
                times[2]
            );
        }
    }
}

fn main() {
    let cases = cases();
    report(&cases);
    let mut c = Criterion::default().configure_from_args();
    let mut group = c.benchmark_group("post_process");
    group.sample_size(20);
    group.measurement_time(Duration::from_secs(3));
    let params = SmoothParams::default();
    for case in cases
        .iter()
        .filter(|c| c.name == "sim3_30x30" || c.name == "lab_scan")
    {
        for mode in [PostProcess::Shortcut, PostProcess::Smooth] {
            group.bench_function(format!("{}/{mode}", case.name), |b| {
                b.iter(|| {
                    post_process(&case.path, &case.grid, &case.clearance, RULE, mode, &params)
                        .unwrap()
                })
            });
        }
    }
    group.finish();
    c.final_summary();
}
