//! Tracker parameters under Nav2's names (`nav2_regulated_pure_pursuit_controller` and the simple
//! goal checker), and the robot limits the caller fills from its robot model.

use serde::{Deserialize, Serialize};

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

/// Every parameter name [`TrackerParams::set`] accepts, in declaration order.
const NAMES: [&str; 26] = [
    "desired_linear_vel",
    "lookahead_dist",
    "min_lookahead_dist",
    "max_lookahead_dist",
    "lookahead_time",
    "use_velocity_scaled_lookahead_dist",
    "rotate_to_heading_angular_vel",
    "use_rotate_to_heading",
    "rotate_to_heading_min_angle",
    "max_angular_accel",
    "use_regulated_linear_velocity_scaling",
    "regulated_linear_scaling_min_radius",
    "regulated_linear_scaling_min_speed",
    "approach_velocity_scaling_dist",
    "min_approach_linear_velocity",
    "use_collision_detection",
    "max_allowed_time_to_collision_up_to_carrot",
    "shorten_lookahead_on_collision",
    "max_robot_pose_search_dist",
    "interpolate_curvature_after_goal",
    "collision_check_resolution",
    "circumscribed_radius",
    "xy_goal_tolerance",
    "yaw_goal_tolerance",
    "stateful_goal_checker",
    "controller_frequency",
];

fn invalid(name: &str, reason: impl Into<String>) -> TrackError {
    TrackError::InvalidParameter {
        name: name.to_string(),
        reason: reason.into(),
    }
}

fn parse_number(name: &str, value: &str) -> Result<f64, TrackError> {
    value
        .trim()
        .parse::<f64>()
        .map_err(|_| invalid(name, format!("`{value}` is not a number")))
}

fn parse_flag(name: &str, value: &str) -> Result<bool, TrackError> {
    match value.trim() {
        "true" => Ok(true),
        "false" => Ok(false),
        _ => Err(invalid(name, format!("`{value}` is not `true` or `false`"))),
    }
}

/// Rejects NaN, infinities and values at or below zero.
fn positive(name: &str, value: f64) -> Result<(), TrackError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(invalid(
            name,
            format!("{value} is not a finite positive number"),
        ))
    }
}

/// Rejects NaN, infinities and negative values.
fn non_negative(name: &str, value: f64) -> Result<(), TrackError> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(invalid(
            name,
            format!("{value} is not a finite non-negative number"),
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

    /// Every name [`TrackerParams::set`] accepts (Nav2's names, plus `collision_check_resolution`,
    /// `circumscribed_radius` and `shorten_lookahead_on_collision`).
    pub fn names() -> &'static [&'static str] {
        &NAMES
    }

    /// Sets one parameter by its Nav2 name from its text (`0.3`, `true`). The value is parsed,
    /// not range-checked: call [`TrackerParams::validate`] (as [`crate::Tracker::new`] does).
    pub fn set(&mut self, name: &str, value: &str) -> Result<(), TrackError> {
        let number = || parse_number(name, value);
        let flag = || parse_flag(name, value);
        match name {
            "desired_linear_vel" => self.desired_linear_vel = number()?,
            "lookahead_dist" => self.lookahead_dist = number()?,
            "min_lookahead_dist" => self.min_lookahead_dist = number()?,
            "max_lookahead_dist" => self.max_lookahead_dist = number()?,
            "lookahead_time" => self.lookahead_time = number()?,
            "use_velocity_scaled_lookahead_dist" => {
                self.use_velocity_scaled_lookahead_dist = flag()?;
            }
            "rotate_to_heading_angular_vel" => self.rotate_to_heading_angular_vel = number()?,
            "use_rotate_to_heading" => self.use_rotate_to_heading = flag()?,
            "rotate_to_heading_min_angle" => self.rotate_to_heading_min_angle = number()?,
            "max_angular_accel" => self.max_angular_accel = number()?,
            "use_regulated_linear_velocity_scaling" => {
                self.use_regulated_linear_velocity_scaling = flag()?;
            }
            "regulated_linear_scaling_min_radius" => {
                self.regulated_linear_scaling_min_radius = number()?;
            }
            "regulated_linear_scaling_min_speed" => {
                self.regulated_linear_scaling_min_speed = number()?;
            }
            "approach_velocity_scaling_dist" => self.approach_velocity_scaling_dist = number()?,
            "min_approach_linear_velocity" => self.min_approach_linear_velocity = number()?,
            "use_collision_detection" => self.use_collision_detection = flag()?,
            "max_allowed_time_to_collision_up_to_carrot" => {
                self.max_allowed_time_to_collision_up_to_carrot = number()?;
            }
            "shorten_lookahead_on_collision" => self.shorten_lookahead_on_collision = flag()?,
            "max_robot_pose_search_dist" => self.max_robot_pose_search_dist = number()?,
            "interpolate_curvature_after_goal" => self.interpolate_curvature_after_goal = flag()?,
            "collision_check_resolution" => self.collision_check_resolution = number()?,
            "circumscribed_radius" => self.circumscribed_radius = number()?,
            "xy_goal_tolerance" => self.xy_goal_tolerance = number()?,
            "yaw_goal_tolerance" => self.yaw_goal_tolerance = number()?,
            "stateful_goal_checker" => self.stateful_goal_checker = flag()?,
            "controller_frequency" => self.controller_frequency = number()?,
            _ => {
                return Err(TrackError::UnknownParameter {
                    name: name.to_string(),
                    known: NAMES.join(", "),
                });
            }
        }
        Ok(())
    }

    /// Checks every parameter; the error names the first one out of range.
    ///
    /// Speeds, distances, times, accelerations, tolerances and the frequency must be finite and
    /// positive; the two floor speeds finite and non-negative; `min_lookahead_dist` at most
    /// `max_lookahead_dist`; `rotate_to_heading_min_angle` at most π.
    pub fn validate(&self) -> Result<(), TrackError> {
        positive("desired_linear_vel", self.desired_linear_vel)?;
        positive("lookahead_dist", self.lookahead_dist)?;
        positive("min_lookahead_dist", self.min_lookahead_dist)?;
        positive("max_lookahead_dist", self.max_lookahead_dist)?;
        if self.min_lookahead_dist > self.max_lookahead_dist {
            return Err(invalid(
                "min_lookahead_dist",
                format!(
                    "{} is larger than max_lookahead_dist {}",
                    self.min_lookahead_dist, self.max_lookahead_dist
                ),
            ));
        }
        positive("lookahead_time", self.lookahead_time)?;
        positive(
            "rotate_to_heading_angular_vel",
            self.rotate_to_heading_angular_vel,
        )?;
        positive(
            "rotate_to_heading_min_angle",
            self.rotate_to_heading_min_angle,
        )?;
        if self.rotate_to_heading_min_angle > std::f64::consts::PI {
            return Err(invalid(
                "rotate_to_heading_min_angle",
                format!("{} rad is larger than π", self.rotate_to_heading_min_angle),
            ));
        }
        positive("max_angular_accel", self.max_angular_accel)?;
        positive(
            "regulated_linear_scaling_min_radius",
            self.regulated_linear_scaling_min_radius,
        )?;
        non_negative(
            "regulated_linear_scaling_min_speed",
            self.regulated_linear_scaling_min_speed,
        )?;
        positive(
            "approach_velocity_scaling_dist",
            self.approach_velocity_scaling_dist,
        )?;
        non_negative(
            "min_approach_linear_velocity",
            self.min_approach_linear_velocity,
        )?;
        positive(
            "max_allowed_time_to_collision_up_to_carrot",
            self.max_allowed_time_to_collision_up_to_carrot,
        )?;
        positive(
            "max_robot_pose_search_dist",
            self.max_robot_pose_search_dist,
        )?;
        positive(
            "collision_check_resolution",
            self.collision_check_resolution,
        )?;
        positive("circumscribed_radius", self.circumscribed_radius)?;
        positive("xy_goal_tolerance", self.xy_goal_tolerance)?;
        positive("yaw_goal_tolerance", self.yaw_goal_tolerance)?;
        positive("controller_frequency", self.controller_frequency)?;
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
