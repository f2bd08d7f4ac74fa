//! `antnav drive` as a user calls it: the trajectory in JSON and CSV, poses with an optional
//! yaw in explicit units, warnings for commands beyond the motors, ROS maps as worlds, contact
//! reports that name the obstacle, and refusal of absurd durations.

// Test code: a failed unwrap is a failed test, with its message.
#![allow(clippy::unwrap_used)]

use std::path::PathBuf;
use std::process::{Command, Output};

mod common;
use common::{repo, stderr};

fn drive(rest: &[&str]) -> Output {
    let robot = repo("robots/turtlebot3_burger.urdf");
    let mut args = vec!["drive", "--robot", robot.as_str()];
    args.extend_from_slice(rest);
    Command::new(env!("CARGO_BIN_EXE_antnav"))
        .args(&args)
        .output()
        .expect("the antnav binary runs")
}

fn out_dir(test: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("antnav-drive-{}-{test}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn the_tour_command_drives_clear_and_writes_the_trajectory() {
    let lab = repo("worlds/lab_2p5m.toml");
    let dir = out_dir("tour");
    let (csv, svg) = (dir.join("t.csv"), dir.join("t.svg"));
    let o = drive(&[
        "--world",
        &lab,
        "--start",
        "0.3,0.3,0deg",
        "--cmd",
        "0.15,0",
        "--for",
        "8",
        "--csv",
        csv.to_str().unwrap(),
        "--svg",
        svg.to_str().unwrap(),
        "--format",
        "json",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(!stderr(&o).contains("warning"), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["contact_steps"], 0);
    let trajectory = v["trajectory"].as_array().unwrap();
    // 10 Hz over 8 s.
    assert_eq!(trajectory.len(), 80);
    let last = &trajectory[79];
    assert!((last["t_s"].as_f64().unwrap() - 8.0).abs() < 1e-9, "{last}");
    assert_eq!(last["x_m"], v["end"]["x_m"]);
    // Straight along +x at the commanded 0.15 m/s (less the start-up): 1.1-1.2 m.
    let x = last["x_m"].as_f64().unwrap();
    assert!(x > 0.3 + 1.1 && x < 0.3 + 1.2, "{x}");
    assert!((last["y_m"].as_f64().unwrap() - 0.3).abs() < 1e-3, "{last}");
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next(),
        Some("t_s,x_m,y_m,yaw_rad,v_m_s,omega_rad_s,power_w,energy_j,contact")
    );
    let rows: Vec<&str> = lines.collect();
    assert_eq!(rows.len(), 80);
    let x_csv: f64 = rows[79].split(',').nth(1).unwrap().parse().unwrap();
    assert_eq!(x_csv, x);
    assert!(
        std::fs::read_to_string(&svg)
            .unwrap()
            .contains("trajectory")
    );
}

#[test]
fn a_start_without_yaw_heads_along_x_and_a_bare_yaw_is_refused() {
    let lab = repo("worlds/lab_2p5m.toml");
    let o = drive(&[
        "--world", &lab, "--start", "0.3,0.3", "--cmd", "0.1,0", "--for", "1", "--format", "json",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["start"]["yaw_rad"], 0.0);
    let o = drive(&[
        "--world",
        &lab,
        "--start",
        "0.3,0.3,90",
        "--cmd",
        "0.1,0",
        "--for",
        "1",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("`90deg` or `90rad`"), "{}", stderr(&o));
    let o = drive(&[
        "--world",
        &lab,
        "--start",
        "0.3,0.3,90deg",
        "--cmd",
        "0.1,0",
        "--for",
        "1",
        "--format",
        "json",
    ]);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let yaw = v["start"]["yaw_rad"].as_f64().unwrap();
    assert!((yaw - std::f64::consts::FRAC_PI_2).abs() < 1e-12, "{yaw}");
}

#[test]
fn absurd_durations_are_refused_before_simulating() {
    let lab = repo("worlds/lab_2p5m.toml");
    let o = drive(&[
        "--world", &lab, "--start", "0.3,0.3", "--cmd", "0.1,0", "--for", "1e12",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("--for `1e12`") && stderr(&o).contains("one simulated day"),
        "{}",
        stderr(&o)
    );
    assert!(o.stdout.is_empty());
}

#[test]
fn commands_beyond_the_motors_warn() {
    let lab = repo("worlds/lab_2p5m.toml");
    let o = drive(&[
        "--world", &lab, "--start", "0.3,0.3", "--cmd", "1.0,0", "--for", "1", "--format", "json",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("warning: --cmd 1.0,0")
            && stderr(&o).contains("more than the motors reach"),
        "{}",
        stderr(&o)
    );
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(v["max_speed_m_s"].as_f64().unwrap() < 0.2);
}

#[test]
fn scripts_take_commas_like_cmd_and_ros_maps_are_worlds() {
    let dir = out_dir("script");
    let script = dir.join("s.txt");
    std::fs::write(&script, "0,0.1,0\n1.0, 0, 0.5\n").unwrap();
    let lab_map = repo("worlds/maps/lab_scan.yaml");
    let o = drive(&[
        "--world",
        &lab_map,
        "--start",
        "0.3,0.9",
        "--script",
        script.to_str().unwrap(),
        "--for",
        "2",
        "--format",
        "json",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["contact_steps"], 0);
    // Forward in the first second, turning in the second.
    let end_yaw = v["end"]["yaw_rad"].as_f64().unwrap();
    assert!(end_yaw > 0.2, "{end_yaw}");
}

#[test]
fn contacts_name_the_obstacle_by_shape_and_place() {
    let lab = repo("worlds/lab_2p5m.toml");
    // From the room's centre straight into the turned box.
    let o = drive(&["--world", &lab, "--cmd", "0.15,0", "--for", "3"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(
        out.contains("rectangle 0.30 x 0.50 m at (1.55, 1.45) m turned 20°"),
        "{out}"
    );
}

/// From a folder that is not the repository and without `--robot`, `drive` drives the
/// built-in Burger, as `plan` and `run` do.
#[test]
fn drive_works_outside_the_repository_with_the_built_in_burger() {
    let dir = out_dir("elsewhere");
    let o = Command::new(env!("CARGO_BIN_EXE_antnav"))
        .current_dir(&dir)
        .args([
            "drive",
            "--world",
            &repo("worlds/office_10x8.toml"),
            "--start",
            "1.0,4.25",
            "--cmd",
            "0.1,0",
            "--for",
            "1",
            "--format",
            "json",
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(v["robot"].as_str().unwrap().contains("built in"), "{v}");
    assert!(v["distance_m"].as_f64().unwrap() > 0.05, "{v}");
}

/// Outputs into a missing folder are refused before anything runs, naming the folder; nothing
/// is written.
#[test]
fn outputs_into_a_missing_folder_are_refused_at_once() {
    let dir = out_dir("missing");
    let csv = dir.join("trajectory.csv");
    let svg = dir.join("no-such-folder").join("drive.svg");
    let o = drive(&[
        "--world",
        &repo("worlds/office_10x8.toml"),
        "--cmd",
        "0.1,0",
        "--for",
        "1",
        "--csv",
        csv.to_str().unwrap(),
        "--svg",
        svg.to_str().unwrap(),
    ]);
    assert!(!o.status.success());
    let e = stderr(&o);
    assert!(e.contains("--svg") && e.contains("does not exist"), "{e}");
    assert!(!e.contains("BackendError"), "{e}");
    assert!(!csv.exists(), "the CSV was written before the SVG failed");
}
