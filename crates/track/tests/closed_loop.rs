//! Closed-loop tests against a kinematic unicycle (200 Hz integration, tracker at 20 Hz), each
//! named after the user complaint about Nav2's tracker that it pins.

// Test code: a failed unwrap is a failed test, with its message.
#![allow(clippy::unwrap_used)]

mod common;

use std::f64::consts::{FRAC_PI_2, PI};

use antnav_track::{Point2, TrackStatus};
use common::{
    DiscWorld, ROBOT_RADIUS_M, Rect, Robot, angle_diff_rad, burger_params, drive, sign_changes,
};

fn free_space() -> DiscWorld {
    DiscWorld {
        rects: Vec::new(),
        radius_m: ROBOT_RADIUS_M,
    }
}

/// Once `GoalReached` first appears, no other status follows.
fn reached_once_and_stays(run: &common::Run) -> usize {
    let first = run
        .first(TrackStatus::GoalReached)
        .expect("the goal is never reached");
    assert!(
        run.ticks[first..]
            .iter()
            .all(|t| t.status == TrackStatus::GoalReached),
        "the status leaves GoalReached after tick {first}"
    );
    first
}

#[test]
fn straight_path_reaches_goal_within_5cm_and_0p1rad() {
    let mut params = burger_params();
    params.xy_goal_tolerance = 0.05;
    params.yaw_goal_tolerance = 0.1;
    let mut robot = Robot::at(0.0, 0.1, 0.2);
    let run = drive(
        params,
        &[(0.0, 0.0), (3.0, 0.0)],
        Some(0.0),
        &mut robot,
        &free_space(),
        40.0,
    );
    let first = reached_once_and_stays(&run);
    let error_m = (run.final_position - Point2::new(3.0, 0.0)).norm();
    println!(
        "reached at {:.2} s, final error {:.4} m, yaw {:.4} rad",
        run.ticks[first].time_s, error_m, run.final_yaw_rad
    );
    assert!(error_m < 0.05, "final position error {error_m} m");
    assert!(
        run.final_yaw_rad.abs() < 0.1,
        "final yaw {}",
        run.final_yaw_rad
    );
    // 3 m at 0.197 m/s is 15.2 s; the approach slow-down may double that, not more.
    assert!(run.ticks[first].time_s < 30.0);
}

/// Nav2 #3081, #4937: oscillation and ping-pong at the goal.
#[test]
fn no_oscillation_or_ping_pong_at_the_goal() {
    let params = burger_params();
    // Ends with a bend and a goal yaw at right angles to the last segment.
    let points = [(0.0, 0.0), (1.5, 0.0), (2.5, 0.4)];
    let mut robot = Robot::at(0.0, -0.15, 0.0);
    let run = drive(
        params,
        &points,
        Some(FRAC_PI_2),
        &mut robot,
        &free_space(),
        40.0,
    );
    let first = reached_once_and_stays(&run);
    let goal = Point2::new(2.5, 0.4);
    let near: Vec<_> = run
        .ticks
        .iter()
        .filter(|t| (t.position - goal).norm() < 0.5)
        .collect();
    let w_changes = sign_changes(near.iter().map(|t| t.command.angular_radps), 1e-3);
    // Stop-and-go: v falls to zero and picks up again.
    let v_restarts = near
        .windows(2)
        .filter(|w| w[0].command.linear_mps <= 1e-6 && w[1].command.linear_mps > 1e-6)
        .count();
    let reached_at = run.ticks[first].position;
    let drift_m = (run.final_position - reached_at).norm();
    println!(
        "near goal: {} ticks, {w_changes} ω sign changes, {v_restarts} v restarts, drift after reaching {drift_m:.4} m",
        near.len()
    );
    // One change is the last steering correction before the goal rotation; more is oscillation.
    assert!(
        w_changes <= 1,
        "ω changes sign {w_changes} times near the goal"
    );
    assert_eq!(
        v_restarts, 0,
        "the robot stops and starts again near the goal"
    );
    assert!(
        near.iter().all(|t| t.command.linear_mps >= 0.0),
        "the robot backs up near the goal"
    );
    // After reaching, it decelerates within its limits: from at most 0.197 m/s at 2.5 m/s² that
    // is 0.197²/(2·2.5) = 7.8 mm.
    assert!(
        drift_m < 0.0078 + 1e-3,
        "moves {drift_m} m after reaching the goal"
    );
}

/// Nav2 #3788: overshoot when rotating to the goal heading at a fixed speed.
#[test]
fn no_overshoot_on_the_final_rotation() {
    for late in [false, true] {
        let params = burger_params();
        let yaw_tol = params.yaw_goal_tolerance;
        let mut robot = Robot::at(0.0, 0.0, 0.0);
        robot.one_tick_late = late;
        let goal_yaw = 2.8;
        let run = drive(
            params,
            &[(0.0, 0.0), (1.5, 0.0)],
            Some(goal_yaw),
            &mut robot,
            &free_space(),
            40.0,
        );
        reached_once_and_stays(&run);
        let start = run
            .first(TrackStatus::RotatingToGoal)
            .expect("no goal rotation");
        let e0 = angle_diff_rad(goal_yaw, run.ticks[start].yaw_rad);
        let worst_overshoot_rad = run.ticks[start..]
            .iter()
            .map(|t| angle_diff_rad(goal_yaw, t.yaw_rad))
            .chain([angle_diff_rad(goal_yaw, run.final_yaw_rad)])
            .filter(|e| e * e0 < 0.0)
            .map(f64::abs)
            .fold(0.0, f64::max);
        let final_error = angle_diff_rad(goal_yaw, run.final_yaw_rad);
        println!(
            "one tick late {late}: rotation from {e0:.3} rad, worst overshoot {worst_overshoot_rad:.4} rad, final error {final_error:.4} rad"
        );
        assert!(
            worst_overshoot_rad <= yaw_tol,
            "the yaw error changes sign by {worst_overshoot_rad} rad (late: {late})"
        );
        assert!(
            final_error.abs() <= yaw_tol,
            "final yaw error {final_error} (late: {late})"
        );
    }
}

/// Nav2 #2766: corner cutting towards the carrot. An obstacle block fills the inside of a 90°
/// corner, leaving the footprint radius plus 0.1 m of clearance to both legs of the path.
#[test]
fn no_corner_cutting_into_an_obstacle_inside_the_corner() {
    let gap_m = ROBOT_RADIUS_M + 0.1;
    let block = Rect::new(0.8, gap_m, 2.0 - gap_m, 1.2);
    let world = DiscWorld {
        rects: vec![block],
        radius_m: ROBOT_RADIUS_M,
    };
    for scaled in [false, true] {
        let mut params = burger_params();
        params.use_velocity_scaled_lookahead_dist = scaled;
        let mut robot = Robot::at(0.0, 0.0, 0.0);
        let run = drive(
            params,
            &[(0.0, 0.0), (2.0, 0.0), (2.0, 2.0)],
            None,
            &mut robot,
            &world,
            40.0,
        );
        // How far inside the corner the robot got: beyond both legs' lines (y > 0, x < 2).
        let cut_m = run
            .ticks
            .iter()
            .map(|t| t.position.y.min(2.0 - t.position.x))
            .fold(0.0, f64::max);
        println!(
            "velocity-scaled lookahead {scaled}: cut {cut_m:.4} m into the corner, min clearance {:.4} m",
            run.min_clearance_m
        );
        assert!(
            run.min_clearance_m > 0.0,
            "the footprint enters the block (scaled: {scaled})"
        );
        assert!(
            !run.any(TrackStatus::CollisionAhead),
            "collision stop (scaled: {scaled})"
        );
        reached_once_and_stays(&run);
    }
}

/// A 90° corner in a 1 m wide corridor.
#[test]
fn turns_a_right_angle_in_a_one_metre_corridor() {
    let world = DiscWorld {
        rects: vec![
            Rect::new(-1.0, -0.6, 2.6, -0.5), // outer wall of the first leg
            Rect::new(2.5, -0.6, 2.6, 3.0),   // outer wall of the second leg
            Rect::new(-1.0, 0.5, 1.5, 3.0),   // the inside of the corner
        ],
        radius_m: ROBOT_RADIUS_M,
    };
    for late in [false, true] {
        let mut robot = Robot::at(-0.5, 0.0, 0.0);
        robot.one_tick_late = late;
        let run = drive(
            burger_params(),
            &[(-0.5, 0.0), (2.0, 0.0), (2.0, 2.5)],
            None,
            &mut robot,
            &world,
            40.0,
        );
        println!(
            "corridor (late {late}): min clearance {:.4} m",
            run.min_clearance_m
        );
        assert!(run.min_clearance_m > 0.0, "the footprint touches a wall");
        assert!(
            !run.any(TrackStatus::CollisionAhead),
            "false collision stop in the corridor"
        );
        reached_once_and_stays(&run);
    }
}

/// Nav2 #4266, #5166: false "collision ahead" stops in doorways. A 0.8 m door in a 0.1 m wall,
/// approached at an angle with a bend 0.6 m before it.
#[test]
fn passes_a_0p8m_doorway_without_a_false_collision_stop() {
    let world = DiscWorld {
        rects: vec![
            Rect::new(2.0, -3.0, 2.1, -0.4),
            Rect::new(2.0, 0.4, 2.1, 3.0),
        ],
        radius_m: ROBOT_RADIUS_M,
    };
    for late in [false, true] {
        let mut robot = Robot::at(0.0, 0.8, -0.5);
        robot.one_tick_late = late;
        let run = drive(
            burger_params(),
            &[(0.0, 0.8), (1.4, 0.0), (3.5, 0.0)],
            None,
            &mut robot,
            &world,
            40.0,
        );
        println!(
            "doorway (late {late}): min clearance {:.4} m",
            run.min_clearance_m
        );
        assert!(
            run.min_clearance_m > 0.0,
            "the footprint touches the door frame"
        );
        assert!(
            !run.any(TrackStatus::CollisionAhead),
            "false collision stop in the doorway"
        );
        reached_once_and_stays(&run);
    }
}

/// The path leaves backwards: the robot turns round in place first, then drives to the goal.
#[test]
fn path_behind_the_robot_turns_round_and_reaches_the_goal() {
    for late in [false, true] {
        let mut robot = Robot::at(0.0, 0.0, 0.0);
        robot.one_tick_late = late;
        let run = drive(
            burger_params(),
            &[(0.0, 0.0), (-2.0, 0.0)],
            Some(PI),
            &mut robot,
            &free_space(),
            40.0,
        );
        assert_eq!(run.ticks[0].status, TrackStatus::RotatingToHeading);
        let following = run.first(TrackStatus::Following).expect("never drives");
        // It starts driving only once the carrot is within rotate_to_heading_min_angle ahead.
        let heading_error = angle_diff_rad(PI, run.ticks[following].yaw_rad);
        assert!(
            heading_error.abs() <= 0.785 + 1e-9,
            "drives off {heading_error} rad from the path"
        );
        assert!(
            run.ticks[..following]
                .iter()
                .all(|t| t.command.linear_mps == 0.0)
        );
        reached_once_and_stays(&run);
        let error_m = (run.final_position - Point2::new(-2.0, 0.0)).norm();
        assert!(error_m < 0.25, "ends {error_m} m from the goal");
    }
}

/// An obstacle on the path: `CollisionAhead`, and the robot stops before contact and stays.
#[test]
fn obstacle_on_the_path_gives_collision_ahead_and_a_stop_before_contact() {
    let world = DiscWorld {
        rects: vec![Rect::new(1.5, -0.5, 1.7, 0.5)],
        radius_m: ROBOT_RADIUS_M,
    };
    let mut robot = Robot::at(0.0, 0.0, 0.0);
    let run = drive(
        burger_params(),
        &[(0.0, 0.0), (3.0, 0.0)],
        None,
        &mut robot,
        &world,
        30.0,
    );
    let first = run
        .first(TrackStatus::CollisionAhead)
        .expect("no CollisionAhead");
    println!(
        "collision ahead at {:.2} s, x = {:.4} m; stopped at x = {:.4} m, clearance {:.4} m",
        run.ticks[first].time_s,
        run.ticks[first].position.x,
        run.final_position.x,
        run.min_clearance_m
    );
    assert!(
        run.min_clearance_m > 0.0,
        "the footprint touches the obstacle"
    );
    let last = run.ticks.last().unwrap();
    assert_eq!(last.status, TrackStatus::CollisionAhead);
    assert_eq!(last.command.linear_mps, 0.0);
    assert_eq!(last.measured.linear_mps, 0.0);
    assert!(!run.any(TrackStatus::GoalReached));
    // It stays stopped: the last 5 s move it by nothing.
    let five_s_ago = run.ticks[run.ticks.len() - 100].position;
    assert!((run.final_position - five_s_ago).norm() < 1e-9);
}

/// Progress along a path that crosses itself follows the loop instead of jumping to the
/// crossing's second pass.
#[test]
fn progress_follows_a_loop_instead_of_skipping_it() {
    // Out along x, round a 1 m square loop, back through (1, 0) and on to (3, 0)... the second
    // pass crosses the first at (1, 0) heading down.
    let points = [
        (0.0, 0.0),
        (2.0, 0.0),
        (2.0, 1.0),
        (1.0, 1.0),
        (1.0, -1.0),
        (1.0, -2.0),
    ];
    let mut params = burger_params();
    params.max_robot_pose_search_dist = 5.0;
    let mut robot = Robot::at(0.0, 0.0, 0.0);
    let run = drive(params, &points, None, &mut robot, &free_space(), 60.0);
    // Arc length of the crossing on the second pass: 2 + 1 + 1 + 1 = 5 m.
    let first_pass = run
        .ticks
        .iter()
        .find(|t| (t.position - Point2::new(1.0, 0.0)).norm() < 0.05)
        .expect("never passes (1, 0)");
    assert!(
        first_pass.progress_m < 1.5,
        "progress jumps to {} m at the first pass",
        first_pass.progress_m
    );
    assert!(
        run.ticks
            .windows(2)
            .all(|w| w[1].progress_m >= w[0].progress_m)
    );
    reached_once_and_stays(&run);
    let error_m = (run.final_position - Point2::new(1.0, -2.0)).norm();
    assert!(error_m < 0.25, "ends {error_m} m from the goal");
}

/// The same corner against a checker inflated to 0.15 m, less than the path's 0.205 m clearance
/// but more than it leaves for Nav2's 0.6 m chord: pulling the carrot in when the arc collides
/// gets the robot round; without it the robot stops (safely) at the corner.
#[test]
fn corner_with_an_inflated_checker_is_turned_by_pulling_the_carrot_in() {
    let gap_m = ROBOT_RADIUS_M + 0.1;
    let world = DiscWorld {
        rects: vec![Rect::new(0.8, gap_m, 2.0 - gap_m, 1.2)],
        radius_m: 0.15,
    };
    for shorten in [true, false] {
        let mut params = burger_params();
        params.shorten_lookahead_on_collision = shorten;
        let mut robot = Robot::at(0.0, 0.0, 0.0);
        let run = drive(
            params,
            &[(0.0, 0.0), (2.0, 0.0), (2.0, 2.0)],
            None,
            &mut robot,
            &world,
            60.0,
        );
        println!(
            "inflated corner, shorten {shorten}: min clearance {:.4} m, reached {}",
            run.min_clearance_m,
            run.any(TrackStatus::GoalReached)
        );
        assert!(run.min_clearance_m > 0.0, "contact (shorten: {shorten})");
        if shorten {
            reached_once_and_stays(&run);
        } else {
            assert_eq!(
                run.ticks.last().unwrap().status,
                TrackStatus::CollisionAhead
            );
        }
    }
}

/// A grid planner's path: cell centres 0.05 m apart, 4-connected steps in a staircase between
/// straight runs. The lookahead smooths the stairs: the robot does not stop to turn on them.
#[test]
fn follows_a_dense_staircase_grid_path() {
    let cell_m = 0.05;
    let mut points = Vec::new();
    let (mut i, mut j) = (0i32, 0i32);
    points.push((0.0, 0.0));
    let mut step = |di: i32, dj: i32, points: &mut Vec<(f64, f64)>| {
        i += di;
        j += dj;
        points.push((f64::from(i) * cell_m, f64::from(j) * cell_m));
    };
    for _ in 0..20 {
        step(1, 0, &mut points);
    }
    for _ in 0..20 {
        step(1, 0, &mut points);
        step(0, 1, &mut points);
    }
    for _ in 0..20 {
        step(0, 1, &mut points);
    }
    let goal = *points.last().unwrap();
    let length_m = (points.len() - 1) as f64 * cell_m;
    let mut robot = Robot::at(0.0, 0.0, 0.0);
    let run = drive(
        burger_params(),
        &points,
        None,
        &mut robot,
        &free_space(),
        60.0,
    );
    let first = reached_once_and_stays(&run);
    let rotations = run
        .ticks
        .iter()
        .filter(|t| t.status == TrackStatus::RotatingToHeading)
        .count();
    println!(
        "staircase {length_m:.2} m: reached at {:.2} s, {rotations} ticks rotating in place",
        run.ticks[first].time_s
    );
    assert_eq!(rotations, 0, "stops to turn on the stairs");
    // At most twice the time at top speed over the stepped length.
    assert!(run.ticks[first].time_s < 2.0 * length_m / 0.197);
    let error_m = (run.final_position - Point2::new(goal.0, goal.1)).norm();
    assert!(error_m < 0.25, "ends {error_m} m from the goal");
}

/// A robot that starts 40° off its path (below the 45° rotate-to-heading threshold) right
/// beside an obstacle: the arcs towards the usual carrots swing it into the obstacle. Pulling
/// the carrot in to two check steps gets it onto the path; without shortening (Nav2's
/// behaviour) it stops for good, safely. The checker keeps a 1 cm margin (as a grid checker's
/// raster does): the robot, which lags its commands, follows a free arc only approximately.
#[test]
fn a_start_beside_an_obstacle_off_the_path_heading_gets_onto_the_path() {
    let margin_m = 0.01;
    let world = DiscWorld {
        rects: vec![Rect::new(0.05, ROBOT_RADIUS_M + 0.06, 1.0, 0.6)],
        radius_m: ROBOT_RADIUS_M + margin_m,
    };
    for shorten in [true, false] {
        let mut params = burger_params();
        params.shorten_lookahead_on_collision = shorten;
        let mut robot = Robot::at(0.0, 0.0, 40f64.to_radians());
        let run = drive(
            params,
            &[(0.0, 0.0), (2.0, 0.0)],
            None,
            &mut robot,
            &world,
            40.0,
        );
        // Clearance is measured with the checker's disc: the robot's own disc is `margin_m` smaller.
        assert!(
            run.min_clearance_m + margin_m > 0.0,
            "contact (shorten: {shorten}): {}",
            run.min_clearance_m
        );
        if shorten {
            reached_once_and_stays(&run);
        } else {
            assert_eq!(
                run.ticks.last().unwrap().status,
                TrackStatus::CollisionAhead
            );
        }
    }
}
