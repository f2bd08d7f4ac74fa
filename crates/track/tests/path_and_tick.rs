//! The path type, the progress search, and single control ticks worked out by hand.

// Test code: a failed unwrap is a failed test, with its message.
#![allow(clippy::unwrap_used)]

use antnav_track::{
    Goal, Isometry2, NoObstacles, Point2, RobotLimits, TrackError, TrackPath, TrackStatus, Tracker,
    TrackerParams, VelocityCommand,
};
use nalgebra::Vector2;

fn p(x: f64, y: f64) -> Point2<f64> {
    Point2::new(x, y)
}

fn burger() -> RobotLimits {
    RobotLimits {
        max_linear_vel_mps: 0.197,
        max_angular_vel_radps: 2.4625,
        max_linear_accel_mps2: 2.5,
        max_linear_decel_mps2: 2.5,
        max_angular_accel_radps2: 31.25,
    }
}

#[test]
fn path_arc_length_and_interpolation() {
    let path = TrackPath::new(vec![p(0.0, 0.0), p(3.0, 0.0), p(3.0, 0.0), p(3.0, 4.0)]).unwrap();
    assert_eq!(path.points().len(), 3, "the repeated point is dropped");
    assert_eq!(path.length_m(), 7.0);
    assert_eq!(path.cumulative_m(), &[0.0, 3.0, 7.0]);
    assert_eq!(path.point_at(1.5), p(1.5, 0.0));
    assert_eq!(path.point_at(5.0), p(3.0, 2.0));
    assert_eq!(path.point_at(-1.0), p(0.0, 0.0));
    assert_eq!(path.point_at(100.0), p(3.0, 4.0));
    assert_eq!(path.direction_at(7.0), Some(Vector2::new(0.0, 1.0)));
    let single = TrackPath::new(vec![p(1.0, 1.0)]).unwrap();
    assert_eq!(single.length_m(), 0.0);
    assert_eq!(single.point_at(0.5), p(1.0, 1.0));
    assert_eq!(single.direction_at(0.0), None);
}

#[test]
fn path_rejects_empty_and_non_finite_input() {
    assert_eq!(TrackPath::new(Vec::new()), Err(TrackError::EmptyPath));
    assert_eq!(
        TrackPath::new(vec![p(0.0, 0.0), p(f64::NAN, 1.0)]),
        Err(TrackError::NonFinitePoint { index: 1 })
    );
}

#[test]
fn projection_stays_in_its_window_and_does_not_take_a_loop_shortcut() {
    // Out to (1, 0), a loop up and back down through (0.5, 0) at arc length 2.5, then on.
    let path = TrackPath::new(vec![
        p(0.0, 0.0),
        p(1.0, 0.0),
        p(1.0, 0.5),
        p(0.5, 0.5),
        p(0.5, -0.5),
        p(0.5, -1.0),
    ])
    .unwrap();
    // At (0.5, 0.01) the second pass (0.5, 0.01) at s = 2.49 is closer than the first pass
    // (0.5, 0) at s = 0.5 (0 vs 0.01 m), but the first pass comes first and the path leaves the
    // robot by more than 2·0.01 + 0.1 m in between.
    let near = path.project(&p(0.5, 0.01), 0.0, 3.0);
    assert!((near.s_m - 0.5).abs() < 1e-12, "{near:?}");
    // From s = 1 on, the first pass is behind: the second pass.
    let later = path.project(&p(0.5, 0.01), 1.0, 3.0);
    assert!((later.s_m - 2.49).abs() < 1e-12, "{later:?}");
    // A window that ends at s = 1.2 cannot reach beyond it.
    let short = path.project(&p(1.0, 2.0), 0.0, 1.2);
    assert!((short.s_m - 1.2).abs() < 1e-12, "{short:?}");
}

#[test]
fn without_a_path_the_tracker_stops() {
    let mut tracker = Tracker::new(TrackerParams::for_robot(&burger()), burger()).unwrap();
    let moving = VelocityCommand {
        linear_mps: 0.197,
        angular_radps: 0.0,
    };
    let out = tracker.compute(&Isometry2::identity(), moving, &NoObstacles, 0.05);
    assert_eq!(out.status, TrackStatus::NoPath);
    // Decelerating from 0.197 at 2.5 m/s² for 0.05 s: 0.072.
    assert!((out.command.linear_mps - 0.072).abs() < 1e-12);
}

#[test]
fn first_tick_from_rest_is_acceleration_limited() {
    let mut tracker = Tracker::new(TrackerParams::for_robot(&burger()), burger()).unwrap();
    let path = TrackPath::new(vec![p(0.0, 0.0), p(3.0, 0.0)]).unwrap();
    tracker.set_path(
        path,
        Goal {
            position_world_m: p(3.0, 0.0),
            yaw_rad: None,
        },
    );
    let out = tracker.compute(
        &Isometry2::identity(),
        VelocityCommand::ZERO,
        &NoObstacles,
        0.05,
    );
    assert_eq!(out.status, TrackStatus::Following);
    // 2.5 m/s² · 0.05 s = 0.125 m/s, straight ahead; carrot at the fixed lookahead 0.6 m.
    assert!((out.command.linear_mps - 0.125).abs() < 1e-12);
    assert_eq!(out.command.angular_radps, 0.0);
    assert_eq!(out.carrot_world_m, p(0.6, 0.0));
    assert_eq!(out.lookahead_m, 0.6);
    // The next tick reaches the robot's top speed (0.125 + 0.125 > 0.197).
    let out = tracker.compute(
        &Isometry2::identity(),
        VelocityCommand::ZERO,
        &NoObstacles,
        0.05,
    );
    assert!((out.command.linear_mps - 0.197).abs() < 1e-12);
}

#[test]
fn carrot_off_the_heading_rotates_in_place_then_curvature_sets_omega() {
    let mut tracker = Tracker::new(TrackerParams::for_robot(&burger()), burger()).unwrap();
    let goal = Goal {
        position_world_m: p(-3.0, 0.0),
        yaw_rad: None,
    };
    tracker.set_path(
        TrackPath::new(vec![p(0.0, 0.0), p(-3.0, 0.0)]).unwrap(),
        goal,
    );
    // Carrot straight behind: angle π > 0.785, turn left by one step of 3.2·0.05 = 0.16 rad/s.
    let out = tracker.compute(
        &Isometry2::identity(),
        VelocityCommand::ZERO,
        &NoObstacles,
        0.05,
    );
    assert_eq!(out.status, TrackStatus::RotatingToHeading);
    assert_eq!(out.command.linear_mps, 0.0);
    assert!((out.command.angular_radps - 0.16).abs() < 1e-12);

    // Facing the path 0.5 rad off (below 0.785): following with ω = v·κ.
    let mut tracker = Tracker::new(TrackerParams::for_robot(&burger()), burger()).unwrap();
    let goal = Goal {
        position_world_m: p(3.0, 0.0),
        yaw_rad: None,
    };
    tracker.set_path(
        TrackPath::new(vec![p(0.0, 0.0), p(3.0, 0.0)]).unwrap(),
        goal,
    );
    let pose = Isometry2::new(Vector2::new(0.0, 0.0), 0.5);
    let out = tracker.compute(&pose, VelocityCommand::ZERO, &NoObstacles, 0.05);
    assert_eq!(out.status, TrackStatus::Following);
    // Carrot (0.6, 0) in the robot frame: (0.6 cos 0.5, −0.6 sin 0.5); κ = −2 sin(0.5)/0.6.
    let kappa = -2.0 * 0.5f64.sin() / 0.6;
    assert!((out.curvature_per_m - kappa).abs() < 1e-12);
    // R = 0.626 < 0.9 allows 0.197·0.626/0.9 = 0.137; from rest v is limited to 0.125, so
    // ω = 0.125·κ = −0.2, beyond one step of 0.16: ω = −0.16, and v = 0.16/|κ| = 0.1 is
    // reachable, so the arc is kept.
    assert!((out.command.angular_radps + 0.16).abs() < 1e-12);
    assert!((out.command.linear_mps - 0.16 / kappa.abs()).abs() < 1e-12);
}

#[test]
fn stateful_goal_checker_latches_xy_and_turns_to_the_goal_yaw() {
    let mut tracker = Tracker::new(TrackerParams::for_robot(&burger()), burger()).unwrap();
    let goal = Goal {
        position_world_m: p(1.0, 0.0),
        yaw_rad: Some(1.0),
    };
    tracker.set_path(
        TrackPath::new(vec![p(0.0, 0.0), p(1.0, 0.0)]).unwrap(),
        goal,
    );
    // 0.2 m short of the goal (< 0.25): latched, 1 rad to turn: left at 0.16 rad/s.
    let near = Isometry2::new(Vector2::new(0.8, 0.0), 0.0);
    let out = tracker.compute(&near, VelocityCommand::ZERO, &NoObstacles, 0.05);
    assert_eq!(out.status, TrackStatus::RotatingToGoal);
    assert!(out.xy_goal_reached);
    assert!((out.command.angular_radps - 0.16).abs() < 1e-12);
    // Pushed 0.3 m away again, it still counts xy as reached (stateful).
    let away = Isometry2::new(Vector2::new(0.7, 0.0), 0.5);
    let out = tracker.compute(&away, VelocityCommand::ZERO, &NoObstacles, 0.05);
    assert_eq!(out.status, TrackStatus::RotatingToGoal);
    // Within 0.25 rad of the goal yaw: reached; ω decelerates from 0.32 by 0.16.
    let turned = Isometry2::new(Vector2::new(0.7, 0.0), 0.8);
    let out = tracker.compute(&turned, VelocityCommand::ZERO, &NoObstacles, 0.05);
    assert_eq!(out.status, TrackStatus::GoalReached);
    assert!(
        (out.command.angular_radps - 0.16).abs() < 1e-12,
        "{:?}",
        out.command
    );
    // A new path resets the checker.
    tracker.set_path(
        TrackPath::new(vec![p(0.7, 0.0), p(3.0, 0.0)]).unwrap(),
        Goal {
            position_world_m: p(3.0, 0.0),
            yaw_rad: None,
        },
    );
    let out = tracker.compute(&turned, VelocityCommand::ZERO, &NoObstacles, 0.05);
    assert!(!out.xy_goal_reached);
    assert_ne!(out.status, TrackStatus::GoalReached);
}

#[test]
fn non_stateful_goal_checker_lets_go_of_xy() {
    let mut params = TrackerParams::for_robot(&burger());
    params.stateful_goal_checker = false;
    let mut tracker = Tracker::new(params, burger()).unwrap();
    let goal = Goal {
        position_world_m: p(1.0, 0.0),
        yaw_rad: Some(1.0),
    };
    tracker.set_path(
        TrackPath::new(vec![p(0.0, 0.0), p(1.0, 0.0)]).unwrap(),
        goal,
    );
    let near = Isometry2::new(Vector2::new(0.8, 0.0), 0.0);
    let out = tracker.compute(&near, VelocityCommand::ZERO, &NoObstacles, 0.05);
    assert_eq!(out.status, TrackStatus::RotatingToGoal);
    // 0.3 m away (> 0.25): no longer within xy, so it drives again (carrot 0.3 m ahead, 0.5 rad
    // to the right: below 0.785).
    let away = Isometry2::new(Vector2::new(0.7, 0.0), 0.5);
    let out = tracker.compute(&away, VelocityCommand::ZERO, &NoObstacles, 0.05);
    assert!(!out.xy_goal_reached);
    assert_eq!(out.status, TrackStatus::Following);
}

#[test]
fn interpolation_after_the_goal_steers_beyond_the_path_end() {
    let mut params = TrackerParams::for_robot(&burger());
    params.interpolate_curvature_after_goal = true;
    params.use_collision_detection = false;
    let mut tracker = Tracker::new(params, burger()).unwrap();
    let goal = Goal {
        position_world_m: p(1.0, 0.0),
        yaw_rad: None,
    };
    tracker.set_path(
        TrackPath::new(vec![p(0.0, 0.0), p(1.0, 0.0)]).unwrap(),
        goal,
    );
    // Progress 0.7, lookahead 0.6: 0.3 m past the end. Carrot at the end, steering at (1.3, 0).
    let pose = Isometry2::new(Vector2::new(0.7, 0.1), 0.0);
    let out = tracker.compute(&pose, VelocityCommand::ZERO, &NoObstacles, 0.05);
    assert_eq!(out.status, TrackStatus::Following);
    assert!((out.progress_m - 0.7).abs() < 1e-12);
    assert_eq!(out.carrot_world_m, p(1.0, 0.0));
    assert!((out.steering_point_world_m - p(1.3, 0.0)).norm() < 1e-12);
    // In the robot frame (0.6, −0.1): κ = −0.2/0.37.
    assert!((out.curvature_per_m + 0.2 / 0.37).abs() < 1e-12);
}

#[test]
fn a_goal_off_the_path_end_is_appended_to_the_path() {
    let mut tracker = Tracker::new(TrackerParams::for_robot(&burger()), burger()).unwrap();
    let path = TrackPath::new(vec![p(0.0, 0.0), p(1.0, 0.0)]).unwrap();
    let goal = Goal {
        position_world_m: p(1.0, 0.3),
        yaw_rad: None,
    };
    tracker.set_path(path.clone(), goal);
    assert_eq!(tracker.path().unwrap().end(), p(1.0, 0.3));
    assert!((tracker.path().unwrap().length_m() - 1.3).abs() < 1e-12);
    // On the end: unchanged.
    let goal = Goal {
        position_world_m: p(1.0, 0.0),
        yaw_rad: None,
    };
    tracker.set_path(path.clone(), goal);
    assert_eq!(tracker.path().unwrap(), &path);
    // Not finite: the path stays as it is.
    let goal = Goal {
        position_world_m: p(f64::NAN, 0.0),
        yaw_rad: None,
    };
    tracker.set_path(path.clone(), goal);
    assert_eq!(tracker.path().unwrap(), &path);
}
