//! `antnav plan` on metric maps as a user calls it: antnav world files (`.toml`) and ROS
//! map_server maps (`.yaml`), the robot's inflation by default, the warning without it, errors
//! that blame inflation, and `--svg` pictures whose drawn paths are the JSON's paths.
//!
//! The TurtleBot3 world map test needs `../shared/bench-data/ros-maps` and says so when it is
//! absent (it fails instead when `ANTNAV_REQUIRE_BENCH_DATA=1`).

// Test code: a failed unwrap is a failed test, with its message.
#![allow(clippy::unwrap_used)]

use std::path::{Path, PathBuf};
use std::process::Output;

mod common;
use common::{antnav, repo, stderr};

use antnav_scenario::plots::{planner_colour, svg_polylines};
use serde_json::Value;

fn json(o: &Output) -> Value {
    assert_eq!(o.status.code(), Some(0), "{}", stderr(o));
    serde_json::from_slice(&o.stdout).unwrap()
}

fn out_dir(test: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("antnav-plan-maps-{}-{test}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The Burger's circumscribed radius, m (`robots/turtlebot3_burger.urdf`).
const BURGER_RADIUS_M: f64 = 0.124;

#[test]
fn a_world_file_is_planned_inflated_by_the_robot_and_clear_of_obstacles() {
    let office = repo("worlds/office_10x8.toml");
    let o = antnav(&[
        "plan", "--map", &office, "--start", "1.5,1.5", "--goal", "8.5,6.5", "--format", "json",
    ]);
    assert!(!stderr(&o).contains("warning"), "{}", stderr(&o));
    let v = json(&o);
    let q = &v["query"];
    assert_eq!(q["resolution_m"], 0.05);
    assert_eq!(q["map_kind"], "antnav world");
    // Circumscribed radius + half a cell diagonal, as antnav run.
    let inflation = q["inflation_m"].as_f64().unwrap();
    let want = BURGER_RADIUS_M + 0.05 * std::f64::consts::FRAC_1_SQRT_2;
    assert!((inflation - want).abs() < 2e-3, "{inflation}");
    let clearance = v["runs"][0]["min_clearance_m"].as_f64().unwrap();
    assert!(clearance >= BURGER_RADIUS_M, "{clearance}");
    // The start cell's centre is within half a cell of the typed point.
    let c = q["start"]["world_m"].as_array().unwrap();
    assert!((c[0].as_f64().unwrap() - 1.5).abs() <= 0.025 + 1e-12);
    assert!((c[1].as_f64().unwrap() - 1.5).abs() <= 0.025 + 1e-12);
}

#[test]
fn a_metric_plan_without_inflation_warns() {
    let office = repo("worlds/office_10x8.toml");
    let o = antnav(&[
        "plan",
        "--map",
        &office,
        "--start",
        "1.5,1.5",
        "--goal",
        "8.5,6.5",
        "--inflate-m",
        "0",
        "--format",
        "json",
    ]);
    let err = stderr(&o);
    assert!(
        err.contains("warning:")
            && err.contains("inflated by 0.000 m")
            && err.contains("radius 0.124 m"),
        "{err}"
    );
    // And the path does come closer than the robot's radius: the warning is not idle.
    let v = json(&o);
    assert!(v["runs"][0]["min_clearance_m"].as_f64().unwrap() < BURGER_RADIUS_M);
    // A negative radius is a clear error, not a flag.
    let o = antnav(&[
        "plan",
        "--map",
        &office,
        "--start",
        "1.5,1.5",
        "--goal",
        "8.5,6.5",
        "--inflate-m",
        "-0.1",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("--inflate-m -0.1: the inflation radius"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn failures_caused_by_inflation_say_so_with_the_radius() {
    let office = repo("worlds/office_10x8.toml");
    // The doors are 0.8 m wide: inflated by 0.4 m they close.
    let o = antnav(&[
        "plan",
        "--map",
        &office,
        "--start",
        "0.6,2.8",
        "--goal",
        "8.8,7.3",
        "--inflate-m",
        "0.4",
    ]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let err = stderr(&o);
    assert!(
        err.contains("without inflation connects start and goal") && err.contains("0.400 m"),
        "{err}"
    );
    // (1.5, 1.5) is 0.45 m or less from a wall: free, but covered by a 0.5 m inflation.
    let o = antnav(&[
        "plan",
        "--map",
        &office,
        "--start",
        "1.5,1.5",
        "--goal",
        "8.5,6.5",
        "--inflate-m",
        "0.5",
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let err = stderr(&o);
    assert!(
        err.contains("free on the map but closer than the inflation radius 0.500 m"),
        "{err}"
    );
}

#[test]
fn a_ros_map_yaml_is_planned_and_an_image_alone_is_refused() {
    let lab = repo("worlds/maps/lab_scan.yaml");
    let v = json(&antnav(&[
        "plan",
        "--map",
        &lab,
        "--start",
        "-0.1,0.9",
        "--goal",
        "1.5,0.2",
        "--planner",
        "astar,ieaco",
        "--set",
        "ants=6",
        "--set",
        "iterations=4",
        "--format",
        "json",
    ]));
    assert_eq!(v["query"]["map_kind"], "ROS map_server map");
    assert_eq!(v["query"]["resolution_m"], 0.05);
    assert_eq!(v["query"]["origin"]["x_m"], -0.5);
    let runs = v["runs"].as_array().unwrap();
    assert_eq!(runs.len(), 2);
    for r in runs {
        assert_eq!(r["ok"], true, "{r}");
        assert!(
            r["min_clearance_m"].as_f64().unwrap() >= BURGER_RADIUS_M,
            "{r}"
        );
    }
    let pgm = repo("worlds/maps/lab_scan.pgm");
    let o = antnav(&["plan", "--map", &pgm, "--start", "0,0", "--goal", "1,1"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("pass that .yaml"), "{}", stderr(&o));
}

/// Least-squares `px = a·m + b` over pairs; returns `(a, b, worst residual px)`.
fn fit(pairs: &[(f64, f64)]) -> (f64, f64, f64) {
    let n = pairs.len() as f64;
    let (sx, sy) = pairs
        .iter()
        .fold((0.0, 0.0), |(a, b), (x, y)| (a + x, b + y));
    let (mx, my) = (sx / n, sy / n);
    let sxx: f64 = pairs.iter().map(|(x, _)| (x - mx) * (x - mx)).sum();
    let sxy: f64 = pairs.iter().map(|(x, y)| (x - mx) * (y - my)).sum();
    let a = sxy / sxx;
    let b = my - a * mx;
    let worst = pairs
        .iter()
        .map(|(x, y)| (a * x + b - y).abs())
        .fold(0.0, f64::max);
    (a, b, worst)
}

/// Plans with `planners` on `map` with `--svg` and JSON, then checks that each planner's drawn
/// polyline (its colour, in order) has the JSON path's points, up to the plot's scale: one
/// affine map per axis, x to the right and y up, the same scale on both, within 1 px.
fn svg_matches_json(test: &str, map: &Path, start: &str, goal: &str, planners: &str) {
    let svg = out_dir(test).join("plan.svg");
    let v = json(&antnav(&[
        "plan",
        "--map",
        map.to_str().unwrap(),
        "--start",
        start,
        "--goal",
        goal,
        "--planner",
        planners,
        "--set",
        "ants=10",
        "--set",
        "iterations=10",
        "--svg",
        svg.to_str().unwrap(),
        "--format",
        "json",
    ]));
    let text = std::fs::read_to_string(&svg).unwrap();
    for planner in planners.split(',') {
        let run = v["runs"]
            .as_array()
            .unwrap()
            .iter()
            .find(|r| r["planner"] == planner)
            .unwrap();
        let path: Vec<(f64, f64)> = run["path_world_m"]
            .as_array()
            .unwrap()
            .iter()
            .map(|p| (p[0].as_f64().unwrap(), p[1].as_f64().unwrap()))
            .collect();
        let drawn = svg_polylines(&text, planner_colour(planner));
        // The path, then the two-point legend sample.
        assert_eq!(drawn.len(), 2, "{planner}: {} polylines", drawn.len());
        let line = &drawn[0];
        assert_eq!(line.len(), path.len(), "{planner}");
        let xs: Vec<(f64, f64)> = path.iter().zip(line).map(|(m, px)| (m.0, px.0)).collect();
        let ys: Vec<(f64, f64)> = path.iter().zip(line).map(|(m, px)| (m.1, px.1)).collect();
        let (ax, _, wx) = fit(&xs);
        let (ay, _, wy) = fit(&ys);
        assert!(
            ax > 0.0 && ay < 0.0,
            "{planner}: x right, y up ({ax}, {ay})"
        );
        assert!(wx <= 1.0 && wy <= 1.0, "{planner}: off by {wx} px, {wy} px");
        assert!(
            (ax + ay).abs() <= 0.02 * ax,
            "{planner}: scales {ax} and {ay} px/m differ"
        );
    }
    assert!(text.contains("inflated") && text.contains("start") && text.contains("goal"));
}

#[test]
fn the_office_svg_draws_the_json_paths() {
    svg_matches_json(
        "office",
        Path::new(&repo("worlds/office_10x8.toml")),
        "0.6,2.8",
        "8.8,7.3",
        "astar,ieaco-asrank",
    );
}

#[test]
fn the_turtlebot3_world_svg_draws_the_json_paths() {
    let Some(dir) = antnav_testdata::bench_data("ros-maps", "the TurtleBot3 world map picture")
    else {
        assert!(
            std::env::var("ANTNAV_REQUIRE_BENCH_DATA").as_deref() != Ok("1"),
            "ANTNAV_REQUIRE_BENCH_DATA=1 but ../shared/bench-data/ros-maps is absent"
        );
        return;
    };
    svg_matches_json(
        "tb3",
        &dir.join("turtlebot3_world/map.yaml"),
        "-1.8,-0.5",
        "1.8,0.5",
        "astar,ieaco",
    );
}
