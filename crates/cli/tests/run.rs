//! `antnav run` as a user calls it: the JSON keys of a run, exit codes, and errors that name the
//! input at fault.

// Test code: a failed unwrap is a failed test, with its message.
#![allow(clippy::unwrap_used)]

use std::process::{Command, Output};

mod common;
use common::{repo, stderr};

fn run(rest: &[&str]) -> Output {
    let lab = repo("worlds/lab_2p5m.toml");
    let mut args = vec!["run", "--world", lab.as_str()];
    args.extend_from_slice(rest);
    Command::new(env!("CARGO_BIN_EXE_antnav"))
        .args(&args)
        .output()
        .expect("the antnav binary runs")
}

/// The keys of `RunResult`, which `antnav run --format json` prints and scripts rely on.
const KEYS: [&str; 24] = [
    "outcome",
    "reached_goal",
    "contacts",
    "planned_length_m",
    "executed_length_m",
    "cross_track_mean_m",
    "cross_track_rms_m",
    "cross_track_max_m",
    "travel_time_s",
    "rotation_time_s",
    "turns_planned",
    "turns_executed",
    "min_clearance_m",
    "energy_j",
    "energy_translate_j",
    "energy_rotate_j",
    "energy_motion_j",
    "energy_standby_j",
    "energy_baseline_j",
    "e_analytic_j",
    "r_analytic",
    "r_measured",
    "planning_time_s",
    "sim_wall_time_s",
];

#[test]
fn a_run_prints_the_result_keys_the_query_and_the_paths_and_exits_0() {
    let o = run(&[
        "--start",
        "0.3,0.3,0deg",
        "--goal",
        "2.2,2.2,1.5708rad",
        "--format",
        "json",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let keys: Vec<&str> = v.as_object().unwrap().keys().map(String::as_str).collect();
    let mut want = KEYS.to_vec();
    want.extend(["query", "paths"]);
    want.sort_unstable();
    let mut got = keys.clone();
    got.sort_unstable();
    assert_eq!(got, want);
    assert_eq!(v["outcome"], "reached");
    assert_eq!(v["contacts"], 0);
    // The query: what was asked, with the yaw the run resolved.
    let q = &v["query"];
    assert_eq!(q["planner"], "astar");
    assert!(q["world"].as_str().unwrap().ends_with("lab_2p5m.toml"));
    assert_eq!(q["robot"], "turtlebot3_burger");
    assert_eq!(q["start"]["x_m"], 0.3);
    let goal_yaw = q["goal"]["yaw_rad"].as_f64().unwrap();
    let given_rad: f64 = "1.5708".parse().unwrap();
    assert!(
        (goal_yaw - given_rad).abs() < 1e-12,
        "the yaw as given: {goal_yaw}"
    );
    // The paths: the tracked polyline runs from the exact start to the exact goal and its
    // length is planned_length_m; the executed samples start at the start.
    let p = &v["paths"];
    let tracked: Vec<[f64; 2]> = serde_json::from_value(p["tracked_world_m"].clone()).unwrap();
    assert_eq!(tracked[0], [0.3, 0.3]);
    assert_eq!(tracked[tracked.len() - 1], [2.2, 2.2]);
    let length: f64 = tracked
        .windows(2)
        .map(|w| ((w[1][0] - w[0][0]).powi(2) + (w[1][1] - w[0][1]).powi(2)).sqrt())
        .sum();
    assert!((length - v["planned_length_m"].as_f64().unwrap()).abs() < 1e-9);
    assert!(!p["planned_cells_world_m"].as_array().unwrap().is_empty());
    let executed = p["executed_t_x_y_yaw"].as_array().unwrap();
    assert!(executed.len() > 10);
    assert!((executed[0][1].as_f64().unwrap() - 0.3).abs() < 1e-3);
}

/// `--planner a,b` runs each on the same pair: one table in text, one object per planner in
/// JSON (it was refused as "unknown planner `astar,theta-star`").
#[test]
fn several_planners_run_one_after_another_into_one_table() {
    let args = [
        "--start",
        "0.3,0.3,0deg",
        "--goal",
        "2.2,2.2",
        "--planner",
        "astar,theta-star",
    ];
    let text = run(&args);
    assert_eq!(text.status.code(), Some(0), "{}", stderr(&text));
    let t = common::text(&text.stdout);
    let rows: Vec<&str> = t
        .lines()
        .filter(|l| l.starts_with("astar ") || l.starts_with("theta-star "))
        .collect();
    assert_eq!(rows.len(), 2, "{t}");
    assert!(rows.iter().all(|r| r.contains("reached")), "{t}");
    assert!(
        t.contains("plan_s") && t.contains("raw_m") && t.contains("planned_m"),
        "{t}"
    );
    let mut with_json = args.to_vec();
    with_json.extend(["--format", "json"]);
    let o = run(&with_json);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let runs = v.as_array().unwrap();
    assert_eq!(runs.len(), 2);
    assert_eq!(runs[0]["query"]["planner"], "astar");
    assert_eq!(runs[1]["query"]["planner"], "theta-star");
    // The table's planned lengths are the JSON's.
    for (row, run) in rows.iter().zip(runs) {
        let planned = format!("{:.3}", run["planned_length_m"].as_f64().unwrap());
        assert!(row.contains(&planned), "{row} vs {planned}");
    }
}

#[test]
fn bad_input_exits_2_naming_the_input() {
    let cases: [(&[&str], &str); 6] = [
        (&["--start", "0.3,0.3", "--goal", "0.9,0.7"], "goal"),
        (
            &["--start", "0.3,0.3", "--goal", "3.0,1.0"],
            "outside the world",
        ),
        (&["--start", "0.07,1.2", "--goal", "2.2,2.2"], "start"),
        (
            &[
                "--start",
                "0.3,0.3",
                "--goal",
                "2.2,2.2",
                "--tracker",
                "xy_goal_tolerance=-0.1",
            ],
            "xy_goal_tolerance",
        ),
        (
            &[
                "--start",
                "0.3,0.3",
                "--goal",
                "2.2,2.2",
                "--physics-hz",
                "-5",
            ],
            "physics_hz",
        ),
        (&["--start", "0.3,0.3,90grad", "--goal", "2.2,2.2"], "yaw"),
    ];
    for (args, needle) in cases {
        let o = run(args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).contains(needle), "{args:?}: {}", stderr(&o));
    }
}

#[test]
fn a_robot_that_is_not_differential_drive_is_refused() {
    let dir = std::env::temp_dir().join(format!("antnav-run-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let urdf = dir.join("one_wheel.urdf");
    std::fs::write(
        &urdf,
        r#"<robot name="one_wheel">
  <link name="base_link"><inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
    <collision><geometry><box size="0.2 0.2 0.1"/></geometry></collision></link>
  <link name="wheel"><collision><geometry><cylinder radius="0.03" length="0.02"/></geometry></collision></link>
  <joint name="wheel_joint" type="continuous"><parent link="base_link"/><child link="wheel"/><axis xyz="0 1 0"/></joint>
</robot>"#,
    )
    .unwrap();
    std::fs::copy(
        repo("robots/turtlebot3_burger.motors.toml"),
        dir.join("one_wheel.motors.toml"),
    )
    .unwrap();
    let o = run(&[
        "--start",
        "0.3,0.3",
        "--goal",
        "2.2,2.2",
        "--robot",
        urdf.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("one_wheel.urdf"), "{}", stderr(&o));
}

#[test]
fn an_unreachable_goal_is_a_result_with_exit_1() {
    // A goal sealed in a box of four walls.
    let dir = std::env::temp_dir().join(format!("antnav-run-sealed-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let world = dir.join("sealed.toml");
    std::fs::write(
        &world,
        "name = \"sealed\"\n[bounds]\nmin_m = [0.0, 0.0]\nmax_m = [4.0, 4.0]\n\
         [[obstacle]]\nkind = \"rectangle\"\nmin_m = [2.5, 2.5]\nmax_m = [3.5, 2.6]\n\
         [[obstacle]]\nkind = \"rectangle\"\nmin_m = [2.5, 3.4]\nmax_m = [3.5, 3.5]\n\
         [[obstacle]]\nkind = \"rectangle\"\nmin_m = [2.5, 2.6]\nmax_m = [2.6, 3.4]\n\
         [[obstacle]]\nkind = \"rectangle\"\nmin_m = [3.4, 2.6]\nmax_m = [3.5, 3.4]\n",
    )
    .unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_antnav"))
        .args([
            "run",
            "--world",
            world.to_str().unwrap(),
            "--start",
            "0.6,0.6",
            "--goal",
            "3.0,3.0",
            "--format",
            "json",
        ])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["outcome"], "no_path");
    assert_eq!(v["planned_length_m"], serde_json::Value::Null);
}

#[test]
fn a_recording_to_a_directory_fails_before_the_run_and_leaves_nothing() {
    let dir = std::env::temp_dir().join(format!("antnav-run-recdir-{}", std::process::id()));
    std::fs::create_dir_all(dir.join("out.mcap")).unwrap();
    let o = run(&[
        "--start",
        "0.3,0.3",
        "--goal",
        "2.2,2.2",
        "--record",
        dir.join("out.mcap").to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("--record"), "{}", stderr(&o));
    let left: Vec<_> = std::fs::read_dir(&dir).unwrap().collect();
    assert_eq!(left.len(), 1, "only the directory that was there: {left:?}");
}

#[test]
fn ctrl_c_ends_a_recorded_run_with_a_finished_file_and_exit_130() {
    let dir = std::env::temp_dir().join(format!("antnav-run-ctrlc-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("run.mcap");
    let warehouse = repo("worlds/warehouse_20x15.toml");
    let child = Command::new(env!("CARGO_BIN_EXE_antnav"))
        .args([
            "run",
            "--world",
            &warehouse,
            "--start",
            "1,1,0deg",
            "--goal",
            "19,13.5",
            "--record",
            out.to_str().unwrap(),
            "--format",
            "json",
        ])
        .stdout(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    // A 125 s drive: interrupt it well before the end.
    let o = common::interrupt_after(child, 1500);
    assert_eq!(o.status.code(), Some(130), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["outcome"], "cancelled");
    // The recording is complete under its final name (MCAP ends with its magic) and no
    // temporary file is left.
    let bytes = std::fs::read(&out).unwrap();
    assert!(bytes.ends_with(b"\x89MCAP0\r\n"), "unfinished MCAP");
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    // The recording and its Foxglove layout.
    assert_eq!(names, vec!["run.foxglove-layout.json", "run.mcap"]);
}

/// The number after "planned" in the text (the first figure of its line).
fn planned_in_text(text: &str) -> f64 {
    let line = text
        .lines()
        .find(|l| l.starts_with("planned"))
        .unwrap_or_else(|| panic!("no planned line in {text}"));
    line.split_whitespace()
        .nth(1)
        .and_then(|n| n.parse().ok())
        .unwrap_or_else(|| panic!("{line}"))
}

/// One run has one planned length: the text's is the JSON's (the path the tracker follows,
/// from the exact start to the exact goal), not the cell-centre path's.
#[test]
fn text_and_json_give_the_same_planned_length() {
    let args = [
        "--start",
        "0.3,0.3,0deg",
        "--goal",
        "2.2,2.2",
        "--planner",
        "astar",
    ];
    let text = run(&args);
    assert_eq!(text.status.code(), Some(0), "{}", stderr(&text));
    let mut with_json = args.to_vec();
    with_json.extend(["--format", "json"]);
    let json = run(&with_json);
    let v: serde_json::Value = serde_json::from_slice(&json.stdout).unwrap();
    let planned_m = v["planned_length_m"].as_f64().unwrap();
    let shown = planned_in_text(&common::text(&text.stdout));
    assert!(
        (shown - planned_m).abs() < 0.0005,
        "text says {shown} m, JSON {planned_m} m"
    );
}

/// `--inflate-m` below the robot's radius warns before the run, and a run that then stalls
/// says why.
#[test]
fn thin_inflation_warns_and_the_stall_it_causes_is_explained() {
    let office = repo("worlds/office_10x8.toml");
    let o = Command::new(env!("CARGO_BIN_EXE_antnav"))
        .args([
            "run",
            "--world",
            &office,
            "--start",
            "0.6,2.8",
            "--goal",
            "8.8,7.25",
            "--planner",
            "astar",
            "--inflate-m",
            "0.1",
        ])
        .output()
        .unwrap();
    let e = stderr(&o);
    assert!(
        e.contains("warning:") && e.contains("inflated by 0.100 m, less than"),
        "{e}"
    );
    let text = common::text(&o.stdout);
    // On this pair the thin inflation lets the plan hug a door post: the tracker stops.
    assert!(
        text.contains("outcome          stalled") || text.contains("outcome          collision"),
        "{text}"
    );
    assert_eq!(o.status.code(), Some(1));
    assert!(
        e.contains("note: obstacles were inflated by 0.100 m"),
        "{e}"
    );
}

/// A run cancelled while planning prints that nothing was driven, not an executed clearance.
#[test]
fn a_run_cancelled_while_planning_says_nothing_was_driven() {
    let lab = repo("worlds/lab_2p5m.toml");
    let child = Command::new(env!("CARGO_BIN_EXE_antnav"))
        .args([
            "run",
            "--world",
            &lab,
            "--start",
            "0.3,0.3",
            "--goal",
            "2.2,2.2",
            "--planner",
            "ieaco",
            "--set",
            "iterations=1000000",
        ])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let o = common::interrupt_after(child, 1500);
    assert_eq!(o.status.code(), Some(130), "{}", stderr(&o));
    let text = common::text(&o.stdout);
    assert!(
        text.contains("nothing (cancelled while planning)"),
        "{text}"
    );
    assert!(!text.contains("min footprint clearance"), "{text}");
}

/// `run` builds a unit grid's world with the 1 m cells `plan` and `drive` read it with, so a
/// point names the same place in all three (it used 0.5 m cells, so this goal at x 4.5 m lay
/// outside the 2.5 m world).
#[test]
fn unit_grids_have_one_cell_size_in_every_command() {
    let dir = std::env::temp_dir().join(format!("antnav-run-unit-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let map = dir.join("walled.txt");
    std::fs::write(
        &map,
        "0 0 0 0 0\n0 0 1 0 0\n0 0 1 0 0\n0 0 1 0 0\n0 0 1 0 0\n",
    )
    .unwrap();
    let map = map.to_str().unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_antnav"))
        .args([
            "run",
            "--world",
            map,
            "--start",
            "0.5,4.5,0deg",
            "--goal",
            "4.5,4.5",
            "--format",
            "json",
        ])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["outcome"], "reached");
    let d = Command::new(env!("CARGO_BIN_EXE_antnav"))
        .args([
            "drive", "--world", map, "--start", "4.5,4.5", "--cmd", "0,0", "--for", "0.1",
            "--format", "json",
        ])
        .output()
        .unwrap();
    // The same goal point is free in drive's world.
    assert_eq!(d.status.code(), Some(0), "{}", stderr(&d));
    let v: serde_json::Value = serde_json::from_slice(&d.stdout).unwrap();
    assert!(
        (v["end"]["x_m"].as_f64().unwrap() - 4.5).abs() < 1e-3,
        "{v}"
    );
}

/// Files in the wrong flag are named for what they are: a URDF as --world, a Nav2 YAML as
/// --robot (it used to complain about a missing motors file).
#[test]
fn a_robot_as_world_and_a_nav2_yaml_as_robot_are_named_for_what_they_are() {
    let burger = repo("robots/turtlebot3_burger.urdf");
    let o = Command::new(env!("CARGO_BIN_EXE_antnav"))
        .args(["run", "--world", &burger, "--start", "1,1", "--goal", "2,2"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    let e = stderr(&o);
    assert!(
        e.contains("a robot description, not a map") && !e.contains("expected 0 or 1"),
        "{e}"
    );
    let dir = std::env::temp_dir().join(format!("antnav-run-nav2-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let nav2 = dir.join("burger.yaml");
    std::fs::write(
        &nav2,
        "controller_server:\n  ros__parameters:\n    FollowPath:\n      desired_linear_vel: 0.2\n",
    )
    .unwrap();
    let o = run(&[
        "--start",
        "0.3,0.3",
        "--goal",
        "2.2,2.2",
        "--robot",
        nav2.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    let e = stderr(&o);
    assert!(
        e.contains("not a URDF") && e.contains("parameter YAML"),
        "{e}"
    );
    assert!(!e.contains("motors.toml"), "{e}");
}

/// A URDF without its sidecar: the message says what to do in one step, and `--motors` with a
/// preset then drives it.
#[test]
fn a_urdf_without_motors_says_what_to_do_and_a_preset_drives_it() {
    let dir = std::env::temp_dir().join(format!("antnav-run-motors-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let urdf = dir.join("turtlebot3_waffle_pi.urdf");
    std::fs::copy(repo("robots/turtlebot3_waffle_pi.urdf"), &urdf).unwrap();
    let office = repo("worlds/office_10x8.toml");
    let args = [
        "run",
        "--world",
        &office,
        "--start",
        "0.6,2.8",
        "--goal",
        "8.8,7.3",
        "--robot",
        urdf.to_str().unwrap(),
    ];
    let antnav = |a: &[&str]| {
        Command::new(env!("CARGO_BIN_EXE_antnav"))
            .args(a)
            .output()
            .unwrap()
    };
    let o = antnav(&args);
    assert_eq!(o.status.code(), Some(2));
    let e = stderr(&o);
    assert!(
        e.contains("--motors xm430-w210") && e.contains("[motor]"),
        "{e}"
    );
    let mut with = args.to_vec();
    with.extend(["--motors", "xm430-w210", "--format", "json"]);
    let o = antnav(&with);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["outcome"], "reached");
}
