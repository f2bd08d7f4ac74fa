//! End-to-end tests of the `antnav` binary: exit codes, JSON shape and error messages.

// Test code: a failed unwrap is a failed test, with its message.
#![allow(clippy::unwrap_used)]

use std::path::PathBuf;
use std::process::Output;

mod common;
use common::{antnav, stderr};

/// Writes `text` to a fresh file named `name` in a per-test temporary directory.
fn fixture(test: &str, name: &str, text: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("antnav-cli-{}-{test}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

/// `antnav plan --map MAP` followed by `rest`.
fn plan(map: &str, rest: &[&str]) -> Output {
    let mut args = vec!["plan", "--map", map];
    args.extend_from_slice(rest);
    antnav(&args)
}

/// A 5x5 map with a wall that leaves a gap at the top; cell 21 is the bottom-left corner.
const WALLED: &str = "0 0 0 0 0\n0 0 1 0 0\n0 0 1 0 0\n0 0 1 0 0\n0 0 1 0 0\n";

/// The path of the first run of the JSON `v`, in cells.
fn cells(v: &serde_json::Value, run: usize) -> Vec<serde_json::Value> {
    v["runs"][run]["path_cells"]
        .as_array()
        .cloned()
        .unwrap_or_default()
}

#[test]
fn plan_json_has_the_stable_fields_and_exit_0() {
    let map = fixture("json", "walled.txt", WALLED);
    let o = plan(
        map.to_str().unwrap(),
        &[
            "--start-cell",
            "21",
            "--goal-cell",
            "25",
            "--planner",
            "astar",
            "--format",
            "json",
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let mut top: Vec<&str> = v.as_object().unwrap().keys().map(String::as_str).collect();
    top.sort_unstable();
    assert_eq!(top, ["query", "runs", "summaries"]);
    let q = &v["query"];
    for key in [
        "map",
        "width_cells",
        "height_cells",
        "resolution_m",
        "origin",
        "diagonal",
        "inflation_m",
        "start",
        "goal",
        "optimum_m",
        "units",
    ] {
        assert!(q.get(key).is_some(), "missing `query.{key}` in {q}");
    }
    assert_eq!(q["resolution_m"], 1.0);
    assert_eq!(q["diagonal"], "no-corner-cutting");
    // Cell 21 of the 5x5 map is the bottom-left corner: grid (0, 0), centre (0.5, 0.5) m.
    assert_eq!(q["start"]["cell"], serde_json::json!([0, 0]));
    assert_eq!(q["start"]["eq1_cell"], 21);
    assert_eq!(q["start"]["movingai_xy"], serde_json::json!([0, 4]));
    assert_eq!(q["start"]["world_m"], serde_json::json!([0.5, 0.5]));
    assert_eq!(q["start"]["given"], "--start-cell 21");
    let run = &v["runs"][0];
    for key in [
        "planner",
        "length_m",
        "turns",
        "path_world_m",
        "path_cells",
        "min_clearance_m",
        "metrics",
        "compute_time_s",
    ] {
        assert!(run.get(key).is_some(), "missing `{key}` in {run}");
    }
    assert_eq!(run["planner"], "astar");
    // A* is deterministic: no seed.
    assert!(run.get("seed").is_none(), "{run}");
    // Around the wall through the gap in the top row, without corner cutting: (0,0) -> (1,1)
    // diagonally, up to (1,4), across to (3,4), down to (3,1), diagonally to (4,0): 8 + 2·√2.
    let length = run["length_m"].as_f64().unwrap();
    assert!(
        (length - (8.0 + 2.0 * std::f64::consts::SQRT_2)).abs() < 1e-9,
        "{length}"
    );
    let path = cells(&v, 0);
    assert_eq!(path.first().unwrap(), &serde_json::json!([0, 0]));
    assert_eq!(path.last().unwrap(), &serde_json::json!([4, 0]));
    let world = run["path_world_m"].as_array().unwrap();
    assert_eq!(world.len(), path.len());
    assert_eq!(world.last().unwrap(), &serde_json::json!([4.5, 0.5]));
    assert_eq!(v["summaries"].as_array().map(Vec::len), Some(1));
}

#[test]
fn the_json_shape_is_the_same_for_one_and_many_runs() {
    let map = fixture("shape", "walled.txt", WALLED);
    let m = map.to_str().unwrap();
    let shape = |v: &serde_json::Value| {
        let mut keys: Vec<String> = v.as_object().unwrap().keys().cloned().collect();
        keys.sort_unstable();
        let mut run_keys: Vec<String> = v["runs"][0].as_object().unwrap().keys().cloned().collect();
        run_keys.retain(|k| k != "seed");
        run_keys.sort_unstable();
        let mut q: Vec<String> = v["query"].as_object().unwrap().keys().cloned().collect();
        q.sort_unstable();
        (keys, run_keys, q)
    };
    let one = plan(
        m,
        &[
            "--start-cell",
            "21",
            "--goal-cell",
            "25",
            "--planner",
            "ieaco",
            "--set",
            "ants=4",
            "--set",
            "iterations=3",
            "--format",
            "json",
        ],
    );
    assert_eq!(one.status.code(), Some(0), "{}", stderr(&one));
    let many = plan(
        m,
        &[
            "--start-cell",
            "21",
            "--goal-cell",
            "25",
            "--planner",
            "ieaco,astar",
            "--set",
            "ants=4",
            "--set",
            "iterations=3",
            "--runs",
            "2",
            "--format",
            "json",
        ],
    );
    assert_eq!(many.status.code(), Some(0), "{}", stderr(&many));
    let one: serde_json::Value = serde_json::from_slice(&one.stdout).unwrap();
    let many: serde_json::Value = serde_json::from_slice(&many.stdout).unwrap();
    assert_eq!(shape(&one), shape(&many));
    // The colony runs: seeded from --seed, with iterations and ants in their stats.
    let runs = many["runs"].as_array().unwrap();
    assert_eq!(runs.len(), 4);
    assert_eq!(runs[0]["planner"], "ieaco");
    assert_eq!(runs[0]["seed"], 1);
    assert_eq!(runs[1]["seed"], 2);
    assert_eq!(runs[0]["stats"]["iterations"], 3);
    assert_eq!(runs[0]["stats"]["ants_total"], 12);
    assert!(runs[2].get("seed").is_none());
    let summaries = many["summaries"].as_array().unwrap();
    assert_eq!(summaries[0]["planner"], "ieaco");
    assert_eq!(summaries[0]["runs"], 2);
    let optimum = many["query"]["optimum_m"].as_f64().unwrap();
    assert_eq!(summaries[1]["optimum_hits"], 2);
    assert!((summaries[1]["length_m"]["best"].as_f64().unwrap() - optimum).abs() < 1e-12);
    // Each path in the JSON is a connected chain of cells from start to goal.
    for r in runs {
        let path = r["path_cells"].as_array().unwrap();
        assert_eq!(path[0], serde_json::json!([0, 0]));
        assert_eq!(path[path.len() - 1], serde_json::json!([4, 0]));
        for w in path.windows(2) {
            let d = |i: usize| (w[0][i].as_i64().unwrap() - w[1][i].as_i64().unwrap()).abs();
            assert!(d(0) <= 1 && d(1) <= 1 && d(0) + d(1) > 0, "{r}");
        }
    }
}

#[test]
fn a_set_for_a_planner_not_listed_or_a_missing_key_is_an_error() {
    let map = fixture("strict-set", "walled.txt", WALLED);
    let m = map.to_str().unwrap();
    let q = ["--start-cell", "21", "--goal-cell", "25"];
    let with = |rest: &[&str]| {
        let mut a = q.to_vec();
        a.extend_from_slice(rest);
        plan(m, &a)
    };
    for (typo, planner) in [("iaeco", "iaeco"), ("aco", "aco"), ("astar", "astar")] {
        let set = format!("{typo}:ants=3");
        let o = with(&["--planner", "ieaco", "--set", &set]);
        assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
        assert!(
            stderr(&o).contains(&format!(
                "--set {set}: no planner `{planner}` in --planner ieaco"
            )),
            "{}",
            stderr(&o)
        );
    }
    let o = with(&["--planner", "ieaco", "--set", "ieaco:antz=3"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("has no parameter `antz`"),
        "{}",
        stderr(&o)
    );
    // A global --set reaches the planners that have the key and names the ones it skipped.
    let o = with(&[
        "--planner",
        "ieaco,astar",
        "--set",
        "ants=4",
        "--set",
        "iterations=2",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("--set ants=4 applies to ieaco; skipped astar (no parameter `ants`)"),
        "{}",
        stderr(&o)
    );
    assert!(!stderr(&o).contains("override"), "{}", stderr(&o));
}

#[test]
fn echoed_positions_name_their_frame_and_show_metres() {
    let map = fixture("frames", "walled.txt", WALLED);
    let m = map.to_str().unwrap();
    let o = plan(m, &["--start", "0.3,0.7", "--goal-cell", "25"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(
        out.contains("start (0.300, 0.700) m, in cell grid (0, 0) = (0.500, 0.500) m (centre)"),
        "{out}"
    );
    assert!(
        out.contains("goal cell 25 (Eq. 1) = grid (4, 0) = (4.500, 0.500) m"),
        "{out}"
    );
    assert!(out.contains("length         10.8284 m"), "{out}");
    // MovingAI x, y count rows from the top: (0, 4) is the bottom-left cell.
    let o = plan(
        m,
        &[
            "--start-movingai",
            "0,4",
            "--goal-movingai",
            "4,4",
            "--format",
            "json",
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["query"]["start"]["cell"], serde_json::json!([0, 0]));
    assert_eq!(v["query"]["goal"]["cell"], serde_json::json!([4, 0]));
    // On a MovingAI map a world point gets a note pointing at the MovingAI form.
    let mai = fixture(
        "frames",
        "tiny.map",
        "type octile\nheight 3\nwidth 3\nmap\n...\n.@.\n...\n",
    );
    let o = plan(
        mai.to_str().unwrap(),
        &["--start", "0.5,2.5", "--goal-movingai", "2,2"],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("note: --start 0.5,2.5 is a world point")
            && stderr(&o).contains("--start-movingai"),
        "{}",
        stderr(&o)
    );
    assert!(
        !stderr(&o).contains("--goal-movingai 2,2 is a world point"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn no_path_exits_1() {
    let map = fixture("nopath", "split.txt", "0 1 0\n0 1 0\n0 1 0\n");
    let o = plan(
        map.to_str().unwrap(),
        &["--start-cell", "7", "--goal-cell", "9"],
    );
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("no path"), "{}", stderr(&o));
}

#[test]
fn start_on_an_obstacle_or_outside_the_map_exits_2() {
    let map = fixture("bad-start", "walled.txt", WALLED);
    let m = map.to_str().unwrap();
    let o = plan(m, &["--start-cell", "23", "--goal-cell", "25"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("start"), "{}", stderr(&o));
    let o = plan(m, &["--start", "7.5,0.5", "--goal-cell", "25"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("outside the map"), "{}", stderr(&o));
    let o = plan(m, &["--start-cell", "26", "--goal-cell", "25"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
}

#[test]
fn malformed_maps_exit_2_naming_file_and_line() {
    let map = fixture("ragged", "ragged.txt", "0 0 0\n0 0\n0 0 0\n");
    let o = plan(
        map.to_str().unwrap(),
        &["--start-cell", "1", "--goal-cell", "9"],
    );
    assert_eq!(o.status.code(), Some(2));
    let err = stderr(&o);
    assert!(err.contains("ragged.txt") && err.contains(":2"), "{err}");

    let map = fixture(
        "badheader",
        "bad.map",
        "type octile\nheight x\nwidth 2\nmap\n..\n",
    );
    let o = plan(
        map.to_str().unwrap(),
        &["--start-cell", "1", "--goal-cell", "2"],
    );
    assert_eq!(o.status.code(), Some(2));
    let err = stderr(&o);
    assert!(
        err.contains("bad.map") && err.contains(":2") && err.contains("height"),
        "{err}"
    );
}

#[test]
fn unknown_planner_and_flags_exit_2() {
    let map = fixture("flags", "walled.txt", WALLED);
    let m = map.to_str().unwrap();
    let o = plan(
        m,
        &[
            "--start-cell",
            "21",
            "--goal-cell",
            "25",
            "--planner",
            "bogus",
        ],
    );
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("bogus"), "{}", stderr(&o));
    let o = plan(
        m,
        &[
            "--start-cell",
            "21",
            "--goal-cell",
            "25",
            "--diagonal",
            "sideways",
        ],
    );
    assert_eq!(o.status.code(), Some(2));
    let o = plan(m, &["--goal-cell", "25"]);
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn several_planners_print_one_table_with_the_optimum() {
    let map = fixture("table", "walled.txt", WALLED);
    let o = plan(
        map.to_str().unwrap(),
        &[
            "--start-cell",
            "21",
            "--goal-cell",
            "25",
            "--planner",
            "astar,dijkstra",
            "--runs",
            "3",
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(
        out.contains("optimum 10.828 m (Dijkstra, same rule and inflation)"),
        "{out}"
    );
    assert!(out.contains("best_m") && out.contains("gap_%"), "{out}");
    assert!(!out.contains("1 runs"), "{out}");
    let rows: Vec<&str> = out
        .lines()
        .filter(|l| l.starts_with("astar") || l.starts_with("dijkstra"))
        .collect();
    assert_eq!(rows.len(), 2, "{out}");
    assert!(rows.iter().all(|r| r.contains("3/3")), "{out}");
}

#[test]
fn movingai_checks_a_small_scenario_file() {
    let map = fixture(
        "mai",
        "tiny.map",
        "type octile\nheight 3\nwidth 3\nmap\n...\n.@.\n...\n",
    );
    let scen_ok = fixture(
        "mai",
        "tiny.map.scen",
        "version 1\n0\ttiny.map\t3\t3\t0\t0\t2\t2\t4.00000000\n",
    );
    let o = antnav(&[
        "movingai",
        "--map",
        map.to_str().unwrap(),
        "--scen",
        scen_ok.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(String::from_utf8_lossy(&o.stdout).contains("1/1 matched"));
    // A wrong optimum must be reported and fail.
    let scen_bad = fixture(
        "mai",
        "wrong.scen",
        "version 1\n0\ttiny.map\t3\t3\t0\t0\t2\t2\t4.82842712\n",
    );
    let o = antnav(&[
        "movingai",
        "--map",
        map.to_str().unwrap(),
        "--scen",
        scen_bad.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&o.stdout).contains("0/1 matched"));
}

/// `antnav … | head -1`: when the reader has gone, the command ends quietly with exit 0, not
/// with a panic ("failed printing to stdout: Broken pipe", exit 101).
#[test]
fn a_closed_stdout_ends_the_command_quietly() {
    use std::process::{Command, Stdio};
    let map = fixture("pipe", "walled.txt", WALLED);
    for args in [
        vec![
            "plan",
            "--map",
            map.to_str().unwrap(),
            "--start",
            "0,0",
            "--goal",
            "4,0",
        ],
        vec!["planners"],
    ] {
        let mut child = Command::new(env!("CARGO_BIN_EXE_antnav"))
            .args(&args)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        // Close the reading end before the command has written anything.
        drop(child.stdout.take());
        let o = child.wait_with_output().unwrap();
        let e = stderr(&o);
        assert!(
            !e.contains("panicked") && !e.contains("Broken pipe"),
            "{args:?}: {e}"
        );
        assert_eq!(o.status.code(), Some(0), "{args:?}: {e}");
    }
}

/// A run count nobody means (`--runs 100000000` grew memory until the kernel killed it) is
/// refused at once with the range.
#[test]
fn absurd_run_counts_are_refused_before_planning() {
    let map = fixture("runs", "walled.txt", WALLED);
    let o = plan(
        map.to_str().unwrap(),
        &["--start", "0,0", "--goal", "4,0", "--runs", "100000000"],
    );
    assert_eq!(o.status.code(), Some(2));
    let e = stderr(&o);
    assert!(
        e.contains("--runs 100000000") && e.contains("1 to 100000"),
        "{e}"
    );
}

/// Ctrl-C stops `plan` between runs (and a colony between iterations): the runs that finished
/// are reported and the exit code is 130.
#[test]
fn ctrl_c_stops_plan_and_reports_the_runs_done() {
    use std::process::{Command, Stdio};
    let map = common::repo("worlds/sim4_20x20.txt");
    let child = Command::new(env!("CARGO_BIN_EXE_antnav"))
        .args([
            "plan",
            "--map",
            &map,
            "--start",
            "0.5,19.5",
            "--goal",
            "19.5,0.5",
            "--planner",
            "ieaco",
            "--runs",
            "100000",
        ])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let o = common::interrupt_after(child, 1500);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(130), "{e}");
    assert!(
        e.contains("interrupted") && e.contains("of 100000 runs"),
        "{e}"
    );
    let table = common::text(&o.stdout);
    assert!(table.contains("ieaco"), "{table}");
}

/// A recording of a ROS map carries the map's YAML as YAML and its PGM image (it attached the
/// YAML as application/toml and left the image out); a world file with a `[ros_map]` carries
/// both too.
#[test]
fn recordings_attach_a_ros_maps_yaml_and_image() {
    let dir = std::env::temp_dir().join(format!("antnav-cli-{}-attach", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for (map, start, goal) in [
        ("worlds/maps/lab_scan.yaml", "0.3,0.9", "1.5,0.9"),
        ("worlds/lab_scan_map.toml", "0.3,0.9", "1.5,0.9"),
    ] {
        let out = dir.join("plan.mcap");
        let o = plan(
            &common::repo(map),
            &[
                "--start",
                start,
                "--goal",
                goal,
                "--planner",
                "astar",
                "--record",
                out.to_str().unwrap(),
                "--inflate-m",
                "0",
            ],
        );
        assert!(o.status.success(), "{map}: {}", stderr(&o));
        let bytes = std::fs::read(&out).unwrap();
        let has = |s: &str| bytes.windows(s.len()).any(|w| w == s.as_bytes());
        assert!(has("application/yaml") && has("lab_scan.yaml"), "{map}");
        assert!(
            has("image/x-portable-graymap") && has("lab_scan.pgm"),
            "{map}"
        );
        assert!(!has("lab_scan.yaml\u{0}application/toml"), "{map}");
        // Its Foxglove layout beside it, the camera on the map's centre (lab_scan: origin
        // (-0.5, -0.25), 2.5 m x 2.0 m).
        let layout: serde_json::Value = serde_json::from_str(
            &std::fs::read_to_string(dir.join("plan.foxglove-layout.json")).unwrap(),
        )
        .unwrap();
        let c = &layout["configById"]["3D!antnav-world"]["cameraState"]["targetOffset"];
        assert!((c[0].as_f64().unwrap() - 0.75).abs() < 0.03, "{map}: {c}");
        assert!((c[1].as_f64().unwrap() - 0.75).abs() < 0.03, "{map}: {c}");
    }
    // The ROS 2 profile: ros2msg schemas, CDR messages, REP 105 names.
    let out = dir.join("ros2.mcap");
    let o = plan(
        &common::repo("worlds/maps/lab_scan.yaml"),
        &[
            "--start",
            "0.3,0.9",
            "--goal",
            "1.5,0.9",
            "--planner",
            "ieaco",
            "--set",
            "iterations=5",
            "--record",
            out.to_str().unwrap(),
            "--mcap-profile",
            "ros2",
            "--inflate-m",
            "0",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let bytes = std::fs::read(&out).unwrap();
    let has = |s: &str| bytes.windows(s.len()).any(|w| w == s.as_bytes());
    assert!(has("ros2msg") && has("nav_msgs/msg/OccupancyGrid") && has("nav_msgs/msg/Path"));
    assert!(!has("foxglove.Grid"));
}
