//! The regulation rules pinned by numbers worked out by hand, as Nav2's unit tests pin theirs.

use antnav_track::collision::{ArcCheck, first_collision_on_arc, pose_along_arc};
use antnav_track::regulate::{
    approach_velocity_constraint_mps, approach_velocity_scaling, curvature_constraint_mps,
    curvature_per_m, limit_acceleration, limit_along_arc, max_stopping_angular_vel_radps,
    regulated_linear_vel_mps, rotate_to_heading_angular_vel_radps, velocity_scaled_lookahead_m,
};
use antnav_track::{Isometry2, NoObstacles, Point2, VelocityCommand};
use nalgebra::Vector2;

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() < 1e-12
}

#[test]
fn velocity_scaled_lookahead_is_speed_times_time_within_bounds() {
    // 0.35 m/s · 1.5 s = 0.525 m (Nav2's test value), inside [0.3, 0.9].
    assert!(close(
        velocity_scaled_lookahead_m(0.35, 1.5, 0.3, 0.9),
        0.525
    ));
    // Reversing counts by magnitude.
    assert!(close(
        velocity_scaled_lookahead_m(-0.35, 1.5, 0.3, 0.9),
        0.525
    ));
    // 0.1 · 1.5 = 0.15 < 0.3; 1.0 · 1.5 = 1.5 > 0.9.
    assert!(close(velocity_scaled_lookahead_m(0.1, 1.5, 0.3, 0.9), 0.3));
    assert!(close(velocity_scaled_lookahead_m(1.0, 1.5, 0.3, 0.9), 0.9));
}

#[test]
fn curvature_of_known_carrot_points() {
    // Straight ahead: a line.
    assert!(close(curvature_per_m(&Point2::new(1.0, 0.0)), 0.0));
    // (1, 1): the circle through the origin tangent to x and through (1, 1) has radius 1.
    assert!(close(curvature_per_m(&Point2::new(1.0, 1.0)), 1.0));
    // (0, 1): a half circle of diameter 1, radius 0.5, to the left.
    assert!(close(curvature_per_m(&Point2::new(0.0, 1.0)), 2.0));
    // (0.3, −0.4): 2·(−0.4)/0.25 = −3.2, to the right.
    assert!(close(curvature_per_m(&Point2::new(0.3, -0.4)), -3.2));
    // Closer than √0.001 m: no curvature.
    assert!(close(curvature_per_m(&Point2::new(0.01, 0.02)), 0.0));
}

#[test]
fn curvature_regulation_scales_by_radius_and_floors_at_the_minimum_speed() {
    // R = 0.5 < 0.9: 0.5 · 0.5/0.9.
    assert!(close(
        curvature_constraint_mps(0.5, 2.0, 0.9),
        0.5 * 0.5 / 0.9
    ));
    // R = 1 ≥ 0.9 and a straight line: unchanged.
    assert!(close(curvature_constraint_mps(0.5, 1.0, 0.9), 0.5));
    assert!(close(curvature_constraint_mps(0.5, 0.0, 0.9), 0.5));
    // R = 0.1: 0.5 · 0.1/0.9 = 0.0556 < 0.25, so the floor 0.25 holds (no approach slow-down).
    assert!(close(
        regulated_linear_vel_mps(0.5, 10.0, true, 0.9, 0.25, 1.0, 0.05),
        0.25
    ));
    // R = 0.5: 0.2778 is above the floor and stays.
    assert!(close(
        regulated_linear_vel_mps(0.5, 2.0, true, 0.9, 0.25, 1.0, 0.05),
        0.5 * 0.5 / 0.9
    ));
    // Regulation off: the desired speed.
    assert!(close(
        regulated_linear_vel_mps(0.5, 10.0, false, 0.9, 0.25, 1.0, 0.05),
        0.5
    ));
}

#[test]
fn approach_regulation_scales_by_distance_and_floors() {
    // 1 m of path left ≥ 0.6 m: no scaling.
    assert!(close(approach_velocity_scaling(1.0, 1.0, 0.6), 1.0));
    // 0.4 m left, 0.3 m straight-line: 0.3/0.6 = 0.5.
    assert!(close(approach_velocity_scaling(0.4, 0.3, 0.6), 0.5));
    assert!(close(
        approach_velocity_constraint_mps(0.5, 0.5, 0.05),
        0.25
    ));
    // 0.03 m away: 0.5 · 0.05 = 0.025 < 0.05, floored at 0.05.
    let scale = approach_velocity_scaling(0.03, 0.03, 0.6);
    assert!(close(
        approach_velocity_constraint_mps(0.5, scale, 0.05),
        0.05
    ));
    // The floor never raises a speed already below it.
    assert!(close(
        approach_velocity_constraint_mps(0.02, scale, 0.05),
        0.02
    ));
    // Through the whole chain: desired 0.5, straight, 0.4 m left, 0.3 m away: 0.25.
    assert!(close(
        regulated_linear_vel_mps(0.5, 0.0, true, 0.9, 0.25, 0.5, 0.05),
        0.25
    ));
}

#[test]
fn rotate_in_place_speed_is_capped_so_it_can_stop() {
    // min(1.8, √(2·3.2·0.4)) = min(1.8, 1.6) = 1.6 for a 0.4 rad error, already turning at 1.8.
    assert!(close(max_stopping_angular_vel_radps(0.4, 3.2), 1.6));
    assert!(close(
        rotate_to_heading_angular_vel_radps(0.4, 1.8, 1.8, 3.2, 0.05),
        1.6
    ));
    assert!(close(
        rotate_to_heading_angular_vel_radps(-0.4, 1.8, -1.8, 3.2, 0.05),
        -1.6
    ));
    // A large error: 1.8 (cap √(2·3.2·2) = 3.58).
    assert!(close(
        rotate_to_heading_angular_vel_radps(2.0, 1.8, 1.8, 3.2, 0.05),
        1.8
    ));
    // From standing still: one step of 3.2 · 0.05 = 0.16 rad/s.
    assert!(close(
        rotate_to_heading_angular_vel_radps(2.0, 1.8, 0.0, 3.2, 0.05),
        0.16
    ));
}

#[test]
fn acceleration_limiting_numbers() {
    // Speeding up from 0.1 towards 0.2 at 0.5 m/s² for 0.05 s: +0.025.
    assert!(close(limit_acceleration(0.2, 0.1, 0.5, 2.5, 0.05), 0.125));
    // Slowing from 0.2 to 0 at 2.5 m/s²: −0.125.
    assert!(close(limit_acceleration(0.0, 0.2, 0.5, 2.5, 0.05), 0.075));
    // A reachable target is reached exactly.
    assert!(close(limit_acceleration(0.11, 0.1, 0.5, 2.5, 0.05), 0.11));
    // Reversal counts as slowing down: from 0.1 towards −0.2 by at most 0.125.
    assert!(close(limit_acceleration(-0.2, 0.1, 0.5, 2.5, 0.05), -0.025));
    // Negative speeds speed up in magnitude with the acceleration limit.
    assert!(close(
        limit_acceleration(-0.2, -0.1, 0.5, 2.5, 0.05),
        -0.125
    ));
}

#[test]
fn acceleration_limits_keep_the_arc_when_they_can() {
    let last = VelocityCommand {
        linear_mps: 0.2,
        angular_radps: 0.0,
    };
    // κ = 2: ω wanted 0.4, limited to 3.2·0.05 = 0.16; on the arc v = 0.08, reachable from 0.2
    // by a deceleration of 0.12 ≤ 2.5·0.05 = 0.125.
    let cmd = limit_along_arc(0.2, 2.0, last, 0.5, 2.5, 3.2, 0.05);
    assert!(
        close(cmd.angular_radps, 0.16) && close(cmd.linear_mps, 0.08),
        "{cmd:?}"
    );
    // With a deceleration of 0.5 m/s² (0.025 per tick) v = 0.08 is not reachable: v stays 0.2.
    let cmd = limit_along_arc(0.2, 2.0, last, 0.5, 0.5, 3.2, 0.05);
    assert!(
        close(cmd.angular_radps, 0.16) && close(cmd.linear_mps, 0.2),
        "{cmd:?}"
    );
    // Nothing to limit: v and v·κ.
    let cmd = limit_along_arc(0.2, 0.5, last, 0.5, 2.5, 3.2, 0.05);
    assert!(
        close(cmd.angular_radps, 0.1) && close(cmd.linear_mps, 0.2),
        "{cmd:?}"
    );
}

#[test]
fn arc_poses_are_exact() {
    let start = Isometry2::new(Vector2::new(1.0, 2.0), 0.0);
    // v = 0.2, ω = 0.5: radius 0.4; after half a turn (t = π/0.5) the robot is 0.8 m to the
    // left, facing back.
    let cmd = VelocityCommand {
        linear_mps: 0.2,
        angular_radps: 0.5,
    };
    let pose = pose_along_arc(&start, cmd, std::f64::consts::PI / 0.5);
    assert!((pose.translation.vector - Vector2::new(1.0, 2.8)).norm() < 1e-12);
    assert!((pose.rotation.angle().abs() - std::f64::consts::PI).abs() < 1e-12);
}

#[test]
fn arc_check_stops_at_the_time_and_the_carrot_distance() {
    let start = Isometry2::new(Vector2::new(0.0, 0.0), 0.0);
    let ahead = VelocityCommand {
        linear_mps: 0.2,
        angular_radps: 0.0,
    };
    // A wall at x = 0.5 against a 0.1 m disc: the centre collides from x = 0.4 on.
    let wall = |pose: &Isometry2<f64>| pose.translation.vector.x + 0.1 >= 0.5;
    let check = |max_time_s, max_distance_m| ArcCheck {
        max_time_s,
        max_distance_m,
        resolution_m: 0.05,
        circumscribed_radius_m: 0.1,
    };
    // Samples every 0.05/0.2 = 0.25 s, 0.05 m apart: x = 0.4 at the 8th, t = 2 s.
    let hit = first_collision_on_arc(&start, ahead, &check(3.0, 10.0), &wall).unwrap();
    assert!(close(hit.time_s, 2.0), "{hit:?}");
    // One second reaches x = 0.2 only.
    assert!(first_collision_on_arc(&start, ahead, &check(1.0, 10.0), &wall).is_none());
    // A carrot 0.3 m away ends the check before x = 0.4.
    assert!(first_collision_on_arc(&start, ahead, &check(3.0, 0.3), &wall).is_none());
    // A horizon shorter than one step (0.1 s < 0.25 s) is checked at its end, x = 0.02.
    let near_wall = |pose: &Isometry2<f64>| pose.translation.vector.x >= 0.015;
    let hit = first_collision_on_arc(&start, ahead, &check(0.1, 10.0), &near_wall).unwrap();
    assert!(close(hit.time_s, 0.1), "{hit:?}");
    // The current pose counts.
    let inside = Isometry2::new(Vector2::new(0.45, 0.0), 0.0);
    let hit = first_collision_on_arc(&inside, ahead, &check(1.0, 1.0), &wall).unwrap();
    assert_eq!(hit.time_s, 0.0);
    assert!(first_collision_on_arc(&inside, ahead, &check(1.0, 1.0), &NoObstacles).is_none());
}

#[test]
fn arc_check_of_a_rotation_in_place_samples_by_the_footprint_radius() {
    let start = Isometry2::new(Vector2::new(0.0, 0.0), 0.0);
    let spin = VelocityCommand {
        linear_mps: 0.0,
        angular_radps: 1.0,
    };
    // The footprint's edge moves at r·ω = 0.1 m/s: samples every 0.5 s, yaw 0.5 rad apart.
    // A checker that flags yaw beyond 1.2 rad first sees the sample at yaw 1.5 (t = 1.5 s).
    let turned = |pose: &Isometry2<f64>| pose.rotation.angle() > 1.2;
    let check = ArcCheck {
        max_time_s: 2.0,
        max_distance_m: 0.3,
        resolution_m: 0.05,
        circumscribed_radius_m: 0.1,
    };
    let hit = first_collision_on_arc(&start, spin, &check, &turned).unwrap();
    assert!(close(hit.time_s, 1.5), "{hit:?}");
}
