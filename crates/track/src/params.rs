//! Tracker parameters under Nav2's names (`nav2_regulated_pure_pursuit_controller` and the simple
//! goal checker), and the robot limits the caller fills from its robot model.

use serde::{Deserialize, Serialize};

use antnav_params::{Param, ParamError, Range, Table};

use crate::TrackError;

/// Parameters of the regulated pure pursuit tracker and its goal checker.
///
/// Field names are Nav2's YAML names. `Default` gives Nav2's defaults, including Nav2's
/// `desired_linear_vel` of 0.5 m/s, which is faster than most small robots:
/// [`TrackerParams::for_robot`] and [`crate::Tracker::new`] clamp it (and the rotation speed) to
/// the robot's [`RobotLimits`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TrackerParams {
    /// Cruise speed, m/s (Nav2: 0.5). Clamped to `RobotLimits::max_linear_vel_mps`.
    pub desired_linear_vel: f64,
    /// Fixed lookahead distance, m, when velocity scaling is off (Nav2: 0.6).
    pub lookahead_dist: f64,
    /// Lower bound of the velocity-scaled lookahead, m (Nav2: 0.3).
    pub min_lookahead_dist: f64,
    /// Upper bound of the velocity-scaled lookahead, m (Nav2: 0.9).
    pub max_lookahead_dist: f64,
    /// Time the velocity-scaled lookahead projects the measured speed, s (Nav2: 1.5).
    pub lookahead_time: f64,
    /// Lookahead = clamp(|v|·lookahead_time, min, max) instead of `lookahead_dist` (Nav2: false).
    pub use_velocity_scaled_lookahead_dist: bool,
    /// In-place rotation speed, rad/s (Nav2: 1.8). Clamped to `RobotLimits::max_angular_vel_radps`.
    pub rotate_to_heading_angular_vel: f64,
    /// Rotate in place towards the carrot when it is far off the heading, and to the goal yaw
    /// (Nav2: true).
    pub use_rotate_to_heading: bool,
    /// Angle to the carrot above which the robot rotates in place, rad (Nav2: 0.785).
    pub rotate_to_heading_min_angle: f64,
    /// Angular acceleration used for rotations and their stopping cap √(2·α·|angle|), rad/s²
    /// (Nav2: 3.2). The tracker uses the smaller of this and the robot's limit.
    pub max_angular_accel: f64,
    /// Slow down on tight curvature (Nav2: true).
    pub use_regulated_linear_velocity_scaling: bool,
    /// Turning radius below which the speed is scaled by R/R_min, m (Nav2: 0.9).
    pub regulated_linear_scaling_min_radius: f64,
    /// Floor of the curvature-regulated speed, m/s (Nav2: 0.25). [`TrackerParams::for_robot`]
    /// lowers it to half the desired speed when that is smaller, Nav2's ratio (0.25 of 0.5).
    pub regulated_linear_scaling_min_speed: f64,
    /// Remaining path length below which the approach slow-down starts, m (Nav2: 0.6).
    pub approach_velocity_scaling_dist: f64,
    /// Floor of the approach slow-down, m/s (Nav2: 0.05).
    pub min_approach_linear_velocity: f64,
    /// Check the commanded arc for collisions (Nav2: true).
    pub use_collision_detection: bool,
    /// How far ahead in time the commanded arc is checked, s (Nav2: 1.0); never past the carrot.
    pub max_allowed_time_to_collision_up_to_carrot: f64,
    /// When the arc towards the carrot collides, retry with the lookahead shortened to 3/4, 1/2
    /// and 1/4, and finally to two `collision_check_resolution` steps, before stopping with
    /// `CollisionAhead`: the chord to a far carrot cuts corners, and a robot off its path's
    /// heading beside an obstacle swings into it. Not a Nav2 parameter (Nav2 stops at once);
    /// default true.
    pub shorten_lookahead_on_collision: bool,
    /// Arc length ahead of the last progress point searched for the robot's closest path point, m.
    /// Nav2 defaults to half the local costmap's size; 1.5 is that for the 3 m local costmap of
    /// Nav2's TurtleBot3 parameters.
    pub max_robot_pose_search_dist: f64,
    /// Once the lookahead passes the path end, steer towards the last segment's direction
    /// extended beyond the end instead of the end point itself (Nav2: false).
    pub interpolate_curvature_after_goal: bool,
    /// Largest distance any footprint point moves between two collision samples, m. Not a Nav2
    /// parameter: Nav2 uses its costmap's resolution; set it to the caller's grid resolution
    /// (default 0.05, the resolution of Nav2's TurtleBot3 costmaps).
    pub collision_check_resolution: f64,
    /// Radius of the circle around the robot origin that holds the footprint, m, used to bound
    /// how far footprint points move while turning. Not a Nav2 parameter (Nav2 reads the
    /// costmap's circumscribed radius); default 0.1, the `robot_radius` of Nav2's TurtleBot3
    /// parameters.
    pub circumscribed_radius: f64,
    /// Goal position tolerance, m (Nav2 simple goal checker: 0.25).
    pub xy_goal_tolerance: f64,
    /// Goal yaw tolerance, rad (Nav2 simple goal checker: 0.25).
    pub yaw_goal_tolerance: f64,
    /// Once within `xy_goal_tolerance`, stay there for the goal check (Nav2's `stateful`: true).
    pub stateful_goal_checker: bool,
    /// Control rate, Hz (Nav2: 20). Its period is used when `compute` gets no valid `dt_s`.
    pub controller_frequency: f64,
}

impl Default for TrackerParams {
    fn default() -> Self {
        Self {
            desired_linear_vel: 0.5,
            lookahead_dist: 0.6,
            min_lookahead_dist: 0.3,
            max_lookahead_dist: 0.9,
            lookahead_time: 1.5,
            use_velocity_scaled_lookahead_dist: false,
            rotate_to_heading_angular_vel: 1.8,
            use_rotate_to_heading: true,
            rotate_to_heading_min_angle: 0.785,
            max_angular_accel: 3.2,
            use_regulated_linear_velocity_scaling: true,
            regulated_linear_scaling_min_radius: 0.9,
            regulated_linear_scaling_min_speed: 0.25,
            approach_velocity_scaling_dist: 0.6,
            min_approach_linear_velocity: 0.05,
            use_collision_detection: true,
            max_allowed_time_to_collision_up_to_carrot: 1.0,
            shorten_lookahead_on_collision: true,
            max_robot_pose_search_dist: 1.5,
            interpolate_curvature_after_goal: false,
            collision_check_resolution: 0.05,
            circumscribed_radius: 0.1,
            xy_goal_tolerance: 0.25,
            yaw_goal_tolerance: 0.25,
            stateful_goal_checker: true,
            controller_frequency: 20.0,
        }
    }
}

fn invalid(name: &'static str, reason: impl Into<String>) -> TrackError {
    ParamError::new(name, reason).into()
}

/// Rejects NaN, infinities and values at or below zero.
fn positive(name: &'static str, value: f64) -> Result<(), TrackError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(invalid(
            name,
            format!("{value} is not a finite positive number"),
        ))
    }
}

impl TrackerParams {
    /// Nav2's defaults with the speeds clamped to the robot: `desired_linear_vel` to
    /// `max_linear_vel_mps`, `rotate_to_heading_angular_vel` to `max_angular_vel_radps`, and
    /// `regulated_linear_scaling_min_speed` to half the resulting desired speed (Nav2's ratio of
    /// 0.25 to 0.5), so that curvature regulation still acts on a robot slower than Nav2's floor.
    pub fn for_robot(limits: &RobotLimits) -> Self {
        let mut params = Self::default();
        params.desired_linear_vel = params.desired_linear_vel.min(limits.max_linear_vel_mps);
        params.rotate_to_heading_angular_vel = params
            .rotate_to_heading_angular_vel
            .min(limits.max_angular_vel_radps);
        params.regulated_linear_scaling_min_speed = params
            .regulated_linear_scaling_min_speed
            .min(0.5 * params.desired_linear_vel);
        params
    }

    /// Every parameter under Nav2's name (plus `collision_check_resolution`,
    /// `circumscribed_radius` and `shorten_lookahead_on_collision`, which are ours), declared
    /// once: field, range and doc.
    pub const PARAMETERS: Table<TrackerParams> = Table {
        owner: "tracker",
        params: &[
            Param::real(
                "desired_linear_vel",
                Range::Positive,
                |p| &mut p.desired_linear_vel,
                "cruise speed, m/s (Nav2: 0.5), clamped to the robot's top speed",
            ),
            Param::real(
                "lookahead_dist",
                Range::Positive,
                |p| &mut p.lookahead_dist,
                "fixed lookahead distance, m, when velocity scaling is off (Nav2: 0.6)",
            ),
            Param::real(
                "min_lookahead_dist",
                Range::Positive,
                |p| &mut p.min_lookahead_dist,
                "lower bound of the velocity-scaled lookahead, m (Nav2: 0.3)",
            ),
            Param::real(
                "max_lookahead_dist",
                Range::Positive,
                |p| &mut p.max_lookahead_dist,
                "upper bound of the velocity-scaled lookahead, m (Nav2: 0.9)",
            ),
            Param::real(
                "lookahead_time",
                Range::Positive,
                |p| &mut p.lookahead_time,
                "time the velocity-scaled lookahead projects the speed, s (Nav2: 1.5)",
            ),
            Param::flag(
                "use_velocity_scaled_lookahead_dist",
                |p| &mut p.use_velocity_scaled_lookahead_dist,
                "lookahead = clamp(|v| lookahead_time, min, max) (Nav2: false)",
            ),
            Param::real(
                "rotate_to_heading_angular_vel",
                Range::Positive,
                |p| &mut p.rotate_to_heading_angular_vel,
                "in-place rotation speed, rad/s (Nav2: 1.8), clamped to the robot's",
            ),
            Param::flag(
                "use_rotate_to_heading",
                |p| &mut p.use_rotate_to_heading,
                "rotate in place towards a carrot far off the heading (Nav2: true)",
            ),
            Param::real(
                "rotate_to_heading_min_angle",
                Range::PositiveUpTo(std::f64::consts::PI),
                |p| &mut p.rotate_to_heading_min_angle,
                "angle to the carrot above which the robot rotates in place, rad (Nav2: 0.785)",
            ),
            Param::real(
                "max_angular_accel",
                Range::Positive,
                |p| &mut p.max_angular_accel,
                "angular acceleration of rotations, rad/s² (Nav2: 3.2)",
            ),
            Param::flag(
                "use_regulated_linear_velocity_scaling",
                |p| &mut p.use_regulated_linear_velocity_scaling,
                "slow down on tight curvature (Nav2: true)",
            ),
            Param::real(
                "regulated_linear_scaling_min_radius",
                Range::Positive,
                |p| &mut p.regulated_linear_scaling_min_radius,
                "turning radius below which the speed scales by R/R_min, m (Nav2: 0.9)",
            ),
            Param::real(
                "regulated_linear_scaling_min_speed",
                Range::NonNegative,
                |p| &mut p.regulated_linear_scaling_min_speed,
                "floor of the curvature-regulated speed, m/s (Nav2: 0.25)",
            ),
            Param::real(
                "approach_velocity_scaling_dist",
                Range::Positive,
                |p| &mut p.approach_velocity_scaling_dist,
                "remaining length below which the approach slow-down starts, m (Nav2: 0.6)",
            ),
            Param::real(
                "min_approach_linear_velocity",
                Range::NonNegative,
                |p| &mut p.min_approach_linear_velocity,
                "floor of the approach slow-down, m/s (Nav2: 0.05)",
            ),
            Param::flag(
                "use_collision_detection",
                |p| &mut p.use_collision_detection,
                "check the commanded arc for collisions (Nav2: true)",
            ),
            Param::real(
                "max_allowed_time_to_collision_up_to_carrot",
                Range::Positive,
                |p| &mut p.max_allowed_time_to_collision_up_to_carrot,
                "how far ahead in time the arc is checked, s (Nav2: 1.0)",
            ),
            Param::flag(
                "shorten_lookahead_on_collision",
                |p| &mut p.shorten_lookahead_on_collision,
                "retry shorter lookaheads before stopping for a collision (ours; true)",
            ),
            Param::real(
                "max_robot_pose_search_dist",
                Range::Positive,
                |p| &mut p.max_robot_pose_search_dist,
                "arc length searched ahead for the closest path point, m (1.5)",
            ),
            Param::flag(
                "interpolate_curvature_after_goal",
                |p| &mut p.interpolate_curvature_after_goal,
                "steer along the last segment extended past the end (Nav2: false)",
            ),
            Param::real(
                "collision_check_resolution",
                Range::Positive,
                |p| &mut p.collision_check_resolution,
                "largest footprint move between collision samples, m (ours; the grid's)",
            ),
            Param::real(
                "circumscribed_radius",
                Range::Positive,
                |p| &mut p.circumscribed_radius,
                "radius around the origin holding the footprint, m (ours; 0.1)",
            ),
            Param::real(
                "xy_goal_tolerance",
                Range::Positive,
                |p| &mut p.xy_goal_tolerance,
                "goal position tolerance, m (Nav2 simple goal checker: 0.25)",
            ),
            Param::real(
                "yaw_goal_tolerance",
                Range::Positive,
                |p| &mut p.yaw_goal_tolerance,
                "goal yaw tolerance, rad (Nav2 simple goal checker: 0.25)",
            ),
            Param::flag(
                "stateful_goal_checker",
                |p| &mut p.stateful_goal_checker,
                "once within the xy tolerance, stay there for the goal check (Nav2: true)",
            ),
            Param::real(
                "controller_frequency",
                Range::Positive,
                |p| &mut p.controller_frequency,
                "control rate, Hz (Nav2: 20)",
            ),
        ],
    };

    /// Every name [`TrackerParams::set`] accepts, in declaration order.
    pub fn names() -> Vec<&'static str> {
        Self::PARAMETERS.names()
    }

    /// Sets one parameter by its Nav2 name from its text (`0.3`, `true`). The value is parsed,
    /// not range-checked: call [`TrackerParams::validate`] (as [`crate::Tracker::new`] does).
    pub fn set(&mut self, name: &str, value: &str) -> Result<(), TrackError> {
        Ok(Self::PARAMETERS.set(self, name, value)?)
    }

    /// Checks every parameter; the error names the first one out of range.
    ///
    /// Speeds, distances, times, accelerations, tolerances and the frequency must be finite and
    /// positive; the two floor speeds finite and non-negative; `min_lookahead_dist` at most
    /// `max_lookahead_dist`; `rotate_to_heading_min_angle` at most π.
    pub fn validate(&self) -> Result<(), TrackError> {
        Self::PARAMETERS.check(self)?;
        if self.min_lookahead_dist > self.max_lookahead_dist {
            return Err(invalid(
                "min_lookahead_dist",
                format!(
                    "{} is larger than max_lookahead_dist {}",
                    self.min_lookahead_dist, self.max_lookahead_dist
                ),
            ));
        }
        Ok(())
    }
}

/// What the robot can do. The caller fills it from its robot model (what the motors reach under
/// load), not from catalogue constants.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RobotLimits {
    /// Top forward speed, m/s.
    pub max_linear_vel_mps: f64,
    /// Top yaw rate, rad/s.
    pub max_angular_vel_radps: f64,
    /// Largest increase of |v| per second, m/s².
    pub max_linear_accel_mps2: f64,
    /// Largest decrease of |v| per second, m/s².
    pub max_linear_decel_mps2: f64,
    /// Largest change of ω per second, rad/s².
    pub max_angular_accel_radps2: f64,
}

impl RobotLimits {
    /// Checks that every limit is finite and positive; the error names the first that is not.
    pub fn validate(&self) -> Result<(), TrackError> {
        positive("max_linear_vel_mps", self.max_linear_vel_mps)?;
        positive("max_angular_vel_radps", self.max_angular_vel_radps)?;
        positive("max_linear_accel_mps2", self.max_linear_accel_mps2)?;
        positive("max_linear_decel_mps2", self.max_linear_decel_mps2)?;
        positive("max_angular_accel_radps2", self.max_angular_accel_radps2)?;
        Ok(())
    }
}
