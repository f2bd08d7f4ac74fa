//! The end-to-end run on the project's own worlds and on small worlds built here: reaching the
//! goal, the result's bookkeeping, determinism across thread counts, and bad input.

// Test helpers fail the test on bad fixtures.
#![allow(clippy::unwrap_used)]

use std::path::PathBuf;

use antnav_robot::DiffDriveModel;
use antnav_scenario::{
    EnergyScope, NoopRunObserver, Outcome, RunOutput, RunSpec, ScenarioError, run,
};
use antnav_world::{Bounds, Shape, World};
use nalgebra::Point2;

fn repo(path: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .join(path)
}

fn burger() -> DiffDriveModel {
    antnav_robot::load_urdf_file(&repo("robots/turtlebot3_burger.urdf")).unwrap()
}

fn world_file(name: &str) -> World {
    World::from_file(&repo(&format!("worlds/{name}"))).unwrap()
}

/// A walled world of `w` x `h` m with `obstacles`.
fn walled(w: f64, h: f64, mut obstacles: Vec<Shape>) -> World {
    let bounds = Bounds {
        min_m: Point2::new(0.0, 0.0),
        max_m: Point2::new(w, h),
    };
    obstacles.extend(World::boundary_walls(&bounds, 0.1));
    World {
        name: "test".into(),
        bounds,
        resolution_m: 0.05,
        obstacles,
    }
}

fn boxed(x0: f64, y0: f64, x1: f64, y1: f64) -> Shape {
    Shape::axis_aligned_box(Point2::new(x0, y0), Point2::new(x1, y1))
}

fn drive(spec: &RunSpec) -> RunOutput {
    run(spec, &mut NoopRunObserver).unwrap_or_else(|e| panic!("{e}"))
}

/// The final pose of the trajectory is within `xy` m and (when a goal yaw is set) `yaw` rad.
fn assert_at_goal(spec: &RunSpec, out: &RunOutput, xy: f64, yaw: f64) {
    assert_eq!(out.result.outcome, Outcome::Reached, "{}", out.detail);
    assert_eq!(out.result.contacts, 0);
    let last = out.trajectory.last().unwrap();
    let d = (last.x_m - spec.goal_m[0]).hypot(last.y_m - spec.goal_m[1]);
    assert!(d <= xy, "ended {d} m from the goal");
    if let Some(g) = spec.goal_yaw_rad {
        let e = antnav_math::wrap_angle_rad(last.yaw_rad - g).abs();
        assert!(e <= yaw, "ended {e} rad off the goal heading");
    }
}

#[test]
fn the_lab_run_reaches_its_goal_and_accounts_every_joule() {
    let mut spec = RunSpec::new(
        world_file("lab_2p5m.toml"),
        burger(),
        [0.3, 0.3],
        [2.2, 2.2],
        "astar",
    );
    spec.goal_yaw_rad = Some(std::f64::consts::FRAC_PI_2);
    let out = drive(&spec);
    assert_at_goal(&spec, &out, 0.1, 0.25);
    let r = &out.result;
    // The default basis is the motion part; translate + rotate splits the same total.
    assert_eq!(r.energy_j, r.energy_motion_j);
    assert!(r.energy_baseline_j > 0.0 && r.energy_motion_j > 0.0);
    assert!((r.energy_translate_j + r.energy_rotate_j - r.energy_j).abs() < 1e-9);
    // Standby is both servos' U·I_standby for the whole run.
    let standby_w = 2.0 * 11.1 * 0.052;
    let expected = standby_w * r.travel_time_s;
    assert!(
        (r.energy_standby_j - expected).abs() < 1e-6 * expected,
        "{r:?}"
    );
    assert!(r.rotation_time_s <= r.travel_time_s);
    // The robot drove the path: executed length close to planned, small cross-track error.
    let planned = r.planned_length_m.unwrap();
    assert!(
        (r.executed_length_m - planned).abs() < 0.15 * planned,
        "{r:?}"
    );
    assert!(r.cross_track_max_m.unwrap() < 0.1, "{r:?}");
    assert!(r.min_clearance_m > 0.0);
    // The trajectory ends where the result says the time ends.
    assert_eq!(out.trajectory.last().unwrap().time_s, r.travel_time_s);
}

#[test]
fn a_90_degree_corner_in_a_1m_corridor_is_driven_without_contact() {
    // An L-shaped corridor 1 m wide: east along y 0.1..1.1, then north along x 3.9..4.9.
    let world = walled(5.0, 5.0, vec![boxed(0.1, 1.1, 3.9, 4.9)]);
    let mut spec = RunSpec::new(world, burger(), [0.6, 0.6], [4.4, 4.4], "astar");
    spec.start_yaw_rad = Some(0.0);
    for post in ["off", "shortcut", "smooth"] {
        spec.post = post.parse().unwrap();
        let out = drive(&spec);
        assert_at_goal(&spec, &out, 0.1, 0.25);
        assert!(
            out.result.min_clearance_m > 0.05,
            "{post}: {:?}",
            out.result
        );
    }
}

#[test]
fn a_0_8m_doorway_is_passed_without_a_false_collision_stop() {
    // A wall across the room at x 2.0..2.1 with a 0.8 m door at y 1.6..2.4.
    let world = walled(
        4.0,
        4.0,
        vec![boxed(2.0, 0.1, 2.1, 1.6), boxed(2.0, 2.4, 2.1, 3.9)],
    );
    let spec = RunSpec::new(world, burger(), [0.6, 0.6], [3.4, 3.4], "astar");
    let out = drive(&spec);
    assert_at_goal(&spec, &out, 0.1, 0.25);
}

#[test]
fn a_goal_behind_the_robot_is_reached_by_turning_round() {
    let world = walled(4.0, 2.0, vec![]);
    let mut spec = RunSpec::new(world, burger(), [3.0, 1.0], [1.0, 1.0], "astar");
    spec.start_yaw_rad = Some(0.0);
    spec.goal_yaw_rad = Some(0.0);
    let out = drive(&spec);
    assert_at_goal(&spec, &out, 0.1, 0.25);
    // It turned about π in place at the start and about π again at the goal.
    assert!(
        out.result.rotation_time_s > 2.0 * std::f64::consts::PI / 1.8,
        "{:?}",
        out.result
    );
}

#[test]
fn a_straight_run_costs_what_the_calibrated_analytic_energy_predicts() {
    let world = walled(6.0, 2.0, vec![]);
    let mut spec = RunSpec::new(world, burger(), [0.5, 1.0], [5.5, 1.0], "astar");
    spec.start_yaw_rad = Some(0.0);
    for basis in EnergyScope::ALL {
        spec.energy_basis = basis;
        let out = drive(&spec);
        assert_eq!(out.result.outcome, Outcome::Reached, "{}", out.detail);
        let measured = out.result.energy_j;
        let analytic = out.result.e_analytic_j.unwrap();
        let error = (analytic - measured).abs() / measured;
        assert!(
            error < 0.05,
            "{basis}: analytic {analytic} J vs measured {measured} J"
        );
    }
}

#[test]
fn the_same_run_is_bit_identical_with_one_or_two_threads() {
    let mut spec = RunSpec::new(
        world_file("lab_2p5m.toml"),
        burger(),
        [0.3, 0.3],
        [2.2, 2.2],
        "ieaco-asrank",
    );
    spec.overrides = vec![
        ("ants".into(), "10".into()),
        ("iterations".into(), "10".into()),
    ];
    let in_pool = |threads| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| drive(&spec))
    };
    let one = in_pool(1);
    let two = in_pool(2);
    assert_eq!(one.result.without_timing(), two.result.without_timing());
    assert_eq!(one.trajectory, two.trajectory);
    assert_eq!(one.result.outcome, Outcome::Reached, "{}", one.detail);
}

#[test]
fn a_run_that_cannot_finish_is_a_result_with_its_reason() {
    // The goal is sealed in a box: no path.
    let world = walled(
        4.0,
        4.0,
        vec![
            boxed(2.5, 2.5, 3.5, 2.6),
            boxed(2.5, 3.4, 3.5, 3.5),
            boxed(2.5, 2.5, 2.6, 3.5),
            boxed(3.4, 2.5, 3.5, 3.5),
        ],
    );
    let spec = RunSpec::new(world.clone(), burger(), [0.6, 0.6], [3.0, 3.0], "astar");
    let out = drive(&spec);
    assert_eq!(out.result.outcome, Outcome::NoPath);
    assert!(!out.result.reached_goal && out.result.planned_length_m.is_none());
    // A time limit shorter than the drive.
    let mut spec = RunSpec::new(world, burger(), [0.6, 0.6], [3.4, 0.6], "astar");
    spec.timeout_s = Some(2.0);
    let out = drive(&spec);
    assert_eq!(out.result.outcome, Outcome::Timeout, "{}", out.detail);
    assert!(out.result.travel_time_s >= 2.0 && out.result.travel_time_s < 2.2);
}

#[test]
fn bad_input_is_an_error_naming_the_input() {
    let lab = || world_file("lab_2p5m.toml");
    let input_of = |spec: &RunSpec| match run(spec, &mut NoopRunObserver) {
        Err(ScenarioError::BadInput { input, message }) => (input, message),
        other => panic!("expected bad input, got {other:?}"),
    };
    // Goal inside the box centred at (0.9, 0.7).
    let (input, message) = input_of(&RunSpec::new(
        lab(),
        burger(),
        [0.3, 0.3],
        [0.9, 0.7],
        "astar",
    ));
    assert_eq!(input, "goal");
    assert!(message.contains("inside an obstacle"), "{message}");
    // Goal outside the world.
    let (input, message) = input_of(&RunSpec::new(
        lab(),
        burger(),
        [0.3, 0.3],
        [3.0, 1.0],
        "astar",
    ));
    assert_eq!(input, "goal");
    assert!(message.contains("outside the world"), "{message}");
    // Start next to a wall: inside the inflation radius.
    let (input, message) = input_of(&RunSpec::new(
        lab(),
        burger(),
        [0.12, 1.2],
        [2.0, 2.0],
        "astar",
    ));
    assert_eq!(input, "start");
    assert!(message.contains("inflation radius"), "{message}");
    // Without inflation the centre is free but the footprint overlaps the wall.
    let mut spec = RunSpec::new(lab(), burger(), [0.12, 1.2], [2.0, 2.0], "astar");
    spec.inflation_radius_m = Some(0.0);
    spec.start_yaw_rad = Some(0.0);
    let (input, message) = input_of(&spec);
    assert_eq!(input, "start");
    assert!(message.contains("footprint"), "{message}");
    // Negative and non-finite settings.
    let mut spec = RunSpec::new(lab(), burger(), [0.3, 0.3], [2.2, 2.2], "astar");
    spec.stall_time_s = -1.0;
    assert_eq!(input_of(&spec).0, "stall_time_s");
    let mut spec = RunSpec::new(lab(), burger(), [0.3, 0.3], [2.2, 2.2], "astar");
    spec.sim.physics_hz = -5.0;
    assert!(matches!(
        run(&spec, &mut NoopRunObserver),
        Err(ScenarioError::Sim(_))
    ));
    let mut spec = RunSpec::new(lab(), burger(), [0.3, 0.3], [2.2, 2.2], "astar");
    spec.tracker_overrides = vec![("xy_goal_tolerance".into(), "-0.1".into())];
    assert!(matches!(
        run(&spec, &mut NoopRunObserver),
        Err(ScenarioError::Track(_))
    ));
    let mut spec = RunSpec::new(lab(), burger(), [0.3, 0.3], [2.2, 2.2], "no-such-planner");
    spec.seed = 3;
    assert!(matches!(
        run(&spec, &mut NoopRunObserver),
        Err(ScenarioError::Plan(_))
    ));
}

#[test]
fn the_approach_time_follows_nav2s_rule_in_closed_form() {
    let mut p = antnav_track::TrackerParams {
        approach_velocity_scaling_dist: 0.6,
        min_approach_linear_velocity: 0.05,
        xy_goal_tolerance: 0.05,
        ..Default::default()
    };
    // cruise 0.2: v = 0.2 s / 0.6 down to the 0.05 floor at s = 0.15; the goal checker stops at
    // s = 0.05. Time 3 ln 4 + 0.1 / 0.05 against 0.55 / 0.2 at cruise.
    let want = 3.0 * 4f64.ln() + 2.0 - 2.75;
    let got = antnav_scenario::approach_extra_time_s(10.0, &p, 0.2);
    assert!((got - want).abs() < 1e-12, "{got} vs {want}");
    // A path shorter than the approach distance starts inside it: from s = 0.3.
    let want = 3.0 * 2f64.ln() + 2.0 - 0.25 / 0.2;
    let got = antnav_scenario::approach_extra_time_s(0.3, &p, 0.2);
    assert!((got - want).abs() < 1e-12, "{got} vs {want}");
    // Switched off.
    p.approach_velocity_scaling_dist = 0.0;
    assert_eq!(antnav_scenario::approach_extra_time_s(10.0, &p, 0.2), 0.0);
}

#[test]
fn a_recorded_run_gives_a_byte_identical_mcap_file_and_the_same_result() {
    let dir = std::env::temp_dir().join(format!("antnav-scenario-rec-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut spec = RunSpec::new(
        world_file("lab_2p5m.toml"),
        burger(),
        [0.3, 0.3],
        [2.2, 2.2],
        "ieaco-asrank",
    );
    spec.overrides = vec![
        ("ants".into(), "8".into()),
        ("iterations".into(), "6".into()),
    ];
    let record = |name: &str| {
        let path = dir.join(name);
        let mut recorder =
            antnav_record::mcap_recorder(&path, &antnav_record::RecordOptions::default()).unwrap();
        recorder
            .meta(&antnav_record::RecordMeta {
                command_line: "test".into(),
                antnav_version: "test".into(),
                seed: Some(spec.seed),
                attachments: Vec::new(),
            })
            .unwrap();
        let mut observer = antnav_scenario::RecordingObserver::new(recorder, &spec.robot, true);
        let out = run(&spec, &mut observer).unwrap();
        observer.finish().unwrap();
        (out, std::fs::read(&path).unwrap())
    };
    let (a, bytes_a) = record("a.mcap");
    let (b, bytes_b) = record("b.mcap");
    assert!(bytes_a.len() > 10_000, "{} bytes", bytes_a.len());
    assert!(bytes_a == bytes_b, "the two recordings differ");
    // Recording only observes: the result equals an unrecorded run's.
    let plain = drive(&spec);
    assert_eq!(a.result.without_timing(), plain.result.without_timing());
    assert_eq!(b.trajectory, plain.trajectory);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_cancelled_run_is_a_result_that_stops_where_it_was() {
    use std::sync::Arc;
    use std::sync::atomic::{AtomicBool, Ordering};
    let lab = || world_file("lab_2p5m.toml");
    // Cancelled before planning: nothing is driven.
    let mut spec = RunSpec::new(lab(), burger(), [0.3, 0.3], [2.2, 2.2], "astar");
    spec.cancel = Some(Arc::new(AtomicBool::new(true)));
    let out = drive(&spec);
    assert_eq!(out.result.outcome, Outcome::Cancelled, "{}", out.detail);
    assert!(out.trajectory.is_empty());
    // Cancelled while driving, by an observer 2 s in (as Ctrl-C would): the run ends at the
    // next control tick with what it drove so far.
    struct StopAt(Arc<AtomicBool>);
    impl antnav_scenario::RunObserver for StopAt {
        fn on_control(&mut self, time_s: f64, _: &antnav_track::TrackOutput) {
            if time_s >= 2.0 {
                self.0.store(true, Ordering::Relaxed);
            }
        }
    }
    let flag = Arc::new(AtomicBool::new(false));
    let mut spec = RunSpec::new(lab(), burger(), [0.3, 0.3], [2.2, 2.2], "astar");
    spec.cancel = Some(flag.clone());
    let out = run(&spec, &mut StopAt(flag)).unwrap();
    assert_eq!(out.result.outcome, Outcome::Cancelled, "{}", out.detail);
    assert!(!out.result.reached_goal);
    let t = out.result.travel_time_s;
    assert!((2.0..2.2).contains(&t), "stopped at {t} s");
    assert!(out.result.executed_length_m > 0.1);
}
