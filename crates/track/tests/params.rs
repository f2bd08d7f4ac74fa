//! Parameters: Nav2's defaults and names, setting by name, and rejection of bad values by name.

// Test code: a failed unwrap is a failed test, with its message.
#![allow(clippy::unwrap_used)]

use antnav_params::ParamError;
use antnav_track::{RobotLimits, TrackError, Tracker, TrackerParams};

fn rejected_name(params: &TrackerParams) -> String {
    match params.validate() {
        Err(TrackError::Parameter(ParamError { name, .. })) => name.to_string(),
        other => panic!("expected InvalidParameter, got {other:?}"),
    }
}

fn with(edit: impl FnOnce(&mut TrackerParams)) -> TrackerParams {
    let mut p = TrackerParams::default();
    edit(&mut p);
    p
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
fn defaults_are_nav2s() {
    // The values listed for nav2_regulated_pure_pursuit_controller and the simple goal checker.
    let p = TrackerParams::default();
    assert_eq!(p.desired_linear_vel, 0.5);
    assert_eq!(
        (
            p.lookahead_dist,
            p.min_lookahead_dist,
            p.max_lookahead_dist,
            p.lookahead_time
        ),
        (0.6, 0.3, 0.9, 1.5)
    );
    assert_eq!(
        (
            p.rotate_to_heading_angular_vel,
            p.rotate_to_heading_min_angle,
            p.max_angular_accel
        ),
        (1.8, 0.785, 3.2)
    );
    assert_eq!(
        (
            p.regulated_linear_scaling_min_radius,
            p.regulated_linear_scaling_min_speed
        ),
        (0.9, 0.25)
    );
    assert_eq!(
        (
            p.approach_velocity_scaling_dist,
            p.min_approach_linear_velocity
        ),
        (0.6, 0.05)
    );
    assert_eq!(p.max_allowed_time_to_collision_up_to_carrot, 1.0);
    assert_eq!((p.xy_goal_tolerance, p.yaw_goal_tolerance), (0.25, 0.25));
    assert_eq!(p.controller_frequency, 20.0);
    assert!(p.use_rotate_to_heading && p.use_regulated_linear_velocity_scaling);
    assert!(p.use_collision_detection && p.stateful_goal_checker);
    assert!(!p.use_velocity_scaled_lookahead_dist && !p.interpolate_curvature_after_goal);
    p.validate().unwrap();
}

#[test]
fn for_robot_clamps_speeds_to_the_robot() {
    let p = TrackerParams::for_robot(&burger());
    assert_eq!(p.desired_linear_vel, 0.197);
    assert_eq!(p.rotate_to_heading_angular_vel, 1.8);
    // Half of 0.197, below Nav2's 0.25.
    assert_eq!(p.regulated_linear_scaling_min_speed, 0.0985);
    // Tracker::new clamps Nav2's defaults the same way.
    let mut slow = burger();
    slow.max_angular_vel_radps = 1.0;
    let tracker = Tracker::new(TrackerParams::default(), slow).unwrap();
    assert_eq!(tracker.params().desired_linear_vel, 0.197);
    assert_eq!(tracker.params().rotate_to_heading_angular_vel, 1.0);
}

#[test]
fn set_by_nav2_name() {
    let mut p = TrackerParams::default();
    p.set("lookahead_dist", "0.45").unwrap();
    p.set("use_velocity_scaled_lookahead_dist", "true").unwrap();
    p.set("xy_goal_tolerance", " 0.1 ").unwrap();
    assert_eq!(p.lookahead_dist, 0.45);
    assert!(p.use_velocity_scaled_lookahead_dist);
    assert_eq!(p.xy_goal_tolerance, 0.1);
    // Every listed name is settable, with a number no default has, or with both flags.
    for name in TrackerParams::names() {
        let mut q = TrackerParams::default();
        if q.set(name, "0.123").is_ok() {
            assert_ne!(
                q,
                TrackerParams::default(),
                "setting {name} changed nothing"
            );
        } else {
            let mut on = TrackerParams::default();
            on.set(name, "true").unwrap();
            let mut off = TrackerParams::default();
            off.set(name, "false").unwrap();
            assert_ne!(on, off, "setting {name} changed nothing");
        }
    }
    assert_eq!(TrackerParams::names().len(), 26);
}

#[test]
fn set_rejects_unknown_names_and_unparsable_values_by_name() {
    let mut p = TrackerParams::default();
    match p.set("lookahead_distance", "0.5") {
        Err(TrackError::Parameter(ParamError { name, reason })) => {
            assert_eq!(name, "parameter");
            assert!(reason.contains("`lookahead_distance`"), "{reason}");
            assert!(reason.contains("lookahead_dist,"), "{reason}");
        }
        other => panic!("{other:?}"),
    }
    match p.set("lookahead_dist", "far") {
        Err(TrackError::Parameter(ParamError { name, .. })) => assert_eq!(name, "lookahead_dist"),
        other => panic!("{other:?}"),
    }
    match p.set("use_rotate_to_heading", "maybe") {
        Err(TrackError::Parameter(ParamError { name, .. })) => {
            assert_eq!(name, "use_rotate_to_heading")
        }
        other => panic!("{other:?}"),
    }
    assert_eq!(p, TrackerParams::default());
}

#[test]
fn bad_parameters_are_rejected_by_name() {
    let p = with(|p| p.xy_goal_tolerance = -0.1);
    assert_eq!(rejected_name(&p), "xy_goal_tolerance");

    let p = with(|p| p.yaw_goal_tolerance = -0.25);
    assert_eq!(rejected_name(&p), "yaw_goal_tolerance");

    let p = with(|p| p.controller_frequency = 0.0);
    assert_eq!(rejected_name(&p), "controller_frequency");

    let p = with(|p| p.min_lookahead_dist = 1.0); // > max 0.9
    assert_eq!(rejected_name(&p), "min_lookahead_dist");

    let mut p = TrackerParams::default();
    match p.set("lookahead_time", "NaN") {
        Err(TrackError::Parameter(ParamError { name, .. })) => assert_eq!(name, "lookahead_time"),
        other => panic!("{other:?}"),
    }
    let p = with(|p| p.lookahead_time = f64::NAN);
    assert_eq!(rejected_name(&p), "lookahead_time");

    let p = with(|p| p.desired_linear_vel = f64::INFINITY);
    assert_eq!(rejected_name(&p), "desired_linear_vel");

    let p = with(|p| p.rotate_to_heading_min_angle = 4.0);
    assert_eq!(rejected_name(&p), "rotate_to_heading_min_angle");

    let p = with(|p| p.collision_check_resolution = 0.0);
    assert_eq!(rejected_name(&p), "collision_check_resolution");

    // Tracker::new refuses them too, and bad robot limits by name.
    let p = with(|p| p.xy_goal_tolerance = -0.1);
    assert!(Tracker::new(p, burger()).is_err());
    let mut limits = burger();
    limits.max_linear_decel_mps2 = f64::NAN;
    match Tracker::new(TrackerParams::default(), limits) {
        Err(TrackError::Parameter(ParamError { name, .. })) => {
            assert_eq!(name, "max_linear_decel_mps2")
        }
        other => panic!("{other:?}"),
    }
}
