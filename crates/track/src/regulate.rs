//! The regulation rules of regulated pure pursuit (Macenski et al. 2023, as in Nav2's
//! `nav2_regulated_pure_pursuit_controller`) as small pure functions, so each can be pinned by
//! numbers.

use nalgebra::Point2;
use serde::{Deserialize, Serialize};

/// A body-frame velocity command (or measured twist) of a differential-drive robot.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct VelocityCommand {
    /// Forward speed, m/s.
    pub linear_mps: f64,
    /// Yaw rate, rad/s, counter-clockwise positive.
    pub angular_radps: f64,
}

impl VelocityCommand {
    /// Standing still.
    pub const ZERO: Self = Self {
        linear_mps: 0.0,
        angular_radps: 0.0,
    };

    /// Both components finite.
    pub fn is_finite(&self) -> bool {
        self.linear_mps.is_finite() && self.angular_radps.is_finite()
    }
}

/// Squared carrot distance, m², below which the curvature is taken as zero (Nav2's guard).
pub const MIN_CARROT_DIST2_M2: f64 = 0.001;

/// Velocity-scaled lookahead L = clamp(|v|·lookahead_time, min, max), m.
pub fn velocity_scaled_lookahead_m(
    speed_mps: f64,
    lookahead_time_s: f64,
    min_lookahead_m: f64,
    max_lookahead_m: f64,
) -> f64 {
    (speed_mps.abs() * lookahead_time_s).clamp(min_lookahead_m, max_lookahead_m)
}

/// Curvature of the circle through the robot origin, tangent to its heading, that passes through
/// the carrot given in the robot frame: κ = 2y/(x² + y²), 1/m, positive to the left. Zero when
/// the carrot is closer than √[`MIN_CARROT_DIST2_M2`].
pub fn curvature_per_m(carrot_robot_m: &Point2<f64>) -> f64 {
    let dist2_m2 = carrot_robot_m.x * carrot_robot_m.x + carrot_robot_m.y * carrot_robot_m.y;
    if dist2_m2 > MIN_CARROT_DIST2_M2 {
        2.0 * carrot_robot_m.y / dist2_m2
    } else {
        0.0
    }
}

/// Curvature regulation: when the turning radius R = 1/|κ| is below `min_radius_m`, the speed is
/// scaled by R/min_radius; otherwise it is unchanged.
pub fn curvature_constraint_mps(linear_mps: f64, curvature_per_m: f64, min_radius_m: f64) -> f64 {
    let radius_m = 1.0 / curvature_per_m.abs();
    if radius_m < min_radius_m {
        linear_mps * radius_m / min_radius_m
    } else {
        linear_mps
    }
}

/// Approach scaling factor: 1 while the remaining path is at least `scaling_dist_m`, then the
/// straight-line distance to the path end over `scaling_dist_m` (Nav2 waits on the integrated
/// length so that winding paths are not slowed early, and scales by the Euclidean distance so the
/// slow-down is smooth).
pub fn approach_velocity_scaling(
    remaining_path_m: f64,
    distance_to_end_m: f64,
    scaling_dist_m: f64,
) -> f64 {
    if remaining_path_m < scaling_dist_m {
        distance_to_end_m / scaling_dist_m
    } else {
        1.0
    }
}

/// Approach regulation: v·scale, floored at `min_approach_mps`, never above v.
pub fn approach_velocity_constraint_mps(linear_mps: f64, scale: f64, min_approach_mps: f64) -> f64 {
    let approach_mps = (linear_mps * scale).max(min_approach_mps);
    linear_mps.min(approach_mps)
}

/// The regulated forward speed of the following mode, m/s: curvature regulation (if enabled),
/// the floor `min_speed_mps`, approach regulation, and finally clamped to `[0, desired_mps]`,
/// in Nav2's order.
pub fn regulated_linear_vel_mps(
    desired_mps: f64,
    curvature_per_m: f64,
    use_curvature_regulation: bool,
    min_radius_m: f64,
    min_speed_mps: f64,
    approach_scale: f64,
    min_approach_mps: f64,
) -> f64 {
    let mut linear_mps = desired_mps;
    if use_curvature_regulation {
        linear_mps = curvature_constraint_mps(linear_mps, curvature_per_m, min_radius_m);
    }
    linear_mps = linear_mps.max(min_speed_mps);
    linear_mps = approach_velocity_constraint_mps(linear_mps, approach_scale, min_approach_mps);
    linear_mps.abs().clamp(0.0, desired_mps)
}

/// The largest yaw rate from which a constant deceleration `max_angular_accel_radps2` still
/// stops within `angle_rad`: √(2·α·|angle|), rad/s.
pub fn max_stopping_angular_vel_radps(angle_rad: f64, max_angular_accel_radps2: f64) -> f64 {
    (2.0 * max_angular_accel_radps2 * angle_rad.abs()).sqrt()
}

/// Rotate-in-place yaw rate towards `angle_rad`: `rotate_vel_radps` in the angle's direction,
/// limited to `last_angular_radps ± α·dt`, then capped at √(2·α·|angle|) so the rotation does
/// not overshoot.
pub fn rotate_to_heading_angular_vel_radps(
    angle_rad: f64,
    rotate_vel_radps: f64,
    last_angular_radps: f64,
    max_angular_accel_radps2: f64,
    dt_s: f64,
) -> f64 {
    let sign = if angle_rad > 0.0 { 1.0 } else { -1.0 };
    let step_radps = max_angular_accel_radps2 * dt_s;
    let angular_radps = (sign * rotate_vel_radps.abs()).clamp(
        last_angular_radps - step_radps,
        last_angular_radps + step_radps,
    );
    let cap_radps = max_stopping_angular_vel_radps(angle_rad, max_angular_accel_radps2);
    if angular_radps.abs() > cap_radps {
        sign * cap_radps
    } else {
        angular_radps
    }
}

/// One velocity component moved from `last` towards `target` within one period: by at most
/// `max_accel·dt` while its magnitude grows (same sign, larger), by at most `max_decel·dt` while
/// it shrinks or changes sign.
pub fn limit_acceleration(
    target: f64,
    last: f64,
    max_accel: f64,
    max_decel: f64,
    dt_s: f64,
) -> f64 {
    let speeding_up = target * last >= 0.0 && target.abs() > last.abs();
    let step = if speeding_up { max_accel } else { max_decel } * dt_s;
    last + (target - last).clamp(-step, step)
}

/// Acceleration limits on a command that should follow the arc of curvature `curvature_per_m`:
/// v is limited first; ω = v·κ is then limited; if that cut ω, v is lowered to ω/κ when that
/// speed is itself reachable within the limits, so the robot keeps the arc; otherwise both
/// limited components are returned as they are.
pub fn limit_along_arc(
    target_linear_mps: f64,
    curvature_per_m: f64,
    last: VelocityCommand,
    max_linear_accel_mps2: f64,
    max_linear_decel_mps2: f64,
    max_angular_accel_radps2: f64,
    dt_s: f64,
) -> VelocityCommand {
    let linear_mps = limit_acceleration(
        target_linear_mps,
        last.linear_mps,
        max_linear_accel_mps2,
        max_linear_decel_mps2,
        dt_s,
    );
    let wanted_radps = linear_mps * curvature_per_m;
    let angular_radps = limit_acceleration(
        wanted_radps,
        last.angular_radps,
        max_angular_accel_radps2,
        max_angular_accel_radps2,
        dt_s,
    );
    if angular_radps != wanted_radps && curvature_per_m != 0.0 {
        let arc_linear_mps = angular_radps / curvature_per_m;
        let reachable = limit_acceleration(
            arc_linear_mps,
            last.linear_mps,
            max_linear_accel_mps2,
            max_linear_decel_mps2,
            dt_s,
        );
        if arc_linear_mps * linear_mps >= 0.0
            && arc_linear_mps.abs() < linear_mps.abs()
            && (reachable - arc_linear_mps).abs() <= 1e-12
        {
            return VelocityCommand {
                linear_mps: arc_linear_mps,
                angular_radps,
            };
        }
    }
    VelocityCommand {
        linear_mps,
        angular_radps,
    }
}
