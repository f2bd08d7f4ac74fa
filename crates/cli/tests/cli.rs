//! End-to-end tests of the `antnav` binary: exit codes, JSON shape and error messages.

// Test code: a failed unwrap is a failed test, with its message.
#![allow(clippy::unwrap_used)]

use std::path::PathBuf;
use std::process::{Command, Output};

fn antnav(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_antnav"))
        .args(args)
        .output()
        .expect("the antnav binary runs")
}

/// Writes `text` to a fresh file named `name` in a per-test temporary directory.
fn fixture(test: &str, name: &str, text: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("antnav-cli-{}-{test}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// `antnav plan --map MAP` followed by `rest`.
fn plan(map: &str, rest: &[&str]) -> Output {
    let mut args = vec!["plan", "--map", map];
    args.extend_from_slice(rest);
    antnav(&args)
}

/// A 5x5 map with a wall that leaves a gap at the top; cell 21 is the bottom-left corner.
const WALLED: &str = "0 0 0 0 0\n0 0 1 0 0\n0 0 1 0 0\n0 0 1 0 0\n0 0 1 0 0\n";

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
    for key in [
        "planner",
        "length",
        "turns",
        "path",
        "metrics",
        "compute_time_s",
    ] {
        assert!(v.get(key).is_some(), "missing `{key}` in {v}");
    }
    assert_eq!(v["planner"], "astar");
    // Around the wall through the gap in the top row, without corner cutting: (0,0) -> (1,1)
    // diagonally, up to (1,4), across to (3,4), down to (3,1), diagonally to (4,0): 8 + 2·√2.
    let length = v["length"].as_f64().unwrap();
    assert!(
        (length - (8.0 + 2.0 * std::f64::consts::SQRT_2)).abs() < 1e-9,
        "{length}"
    );
    let path = v["path"].as_array().unwrap();
    assert_eq!(path.first().unwrap(), &serde_json::json!([0, 0]));
    assert_eq!(path.last().unwrap(), &serde_json::json!([4, 0]));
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
    assert!(out.contains("Dijkstra optimum"), "{out}");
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
