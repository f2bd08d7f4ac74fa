//! The tracker's state and its control tick: progress along the path, lookahead, regulation,
//! rotation to heading, the stateful goal checker, acceleration limits and the collision check.

use nalgebra::{Isometry2, Point2};

use crate::collision::{ArcCheck, CollisionChecker, first_collision_on_arc};
use crate::regulate::{
    approach_velocity_scaling, curvature_per_m, limit_acceleration, limit_along_arc,
    regulated_linear_vel_mps, rotate_to_heading_angular_vel_radps, velocity_scaled_lookahead_m,
};
use crate::{RobotLimits, TrackError, TrackPath, TrackerParams, VelocityCommand};

/// Where the robot should end up.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Goal {
    /// Goal position, world frame, m.
    pub position_world_m: Point2<f64>,
    /// Goal heading, rad, world frame; `None`: no final heading required.
    pub yaw_rad: Option<f64>,
}

/// What the tracker did this tick.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum TrackStatus {
    /// Driving along the path (pure pursuit with regulation).
    Following,
    /// Turning in place towards the carrot, which is more than `rotate_to_heading_min_angle` off.
    RotatingToHeading,
    /// Within the goal's xy tolerance, turning in place to the goal yaw.
    RotatingToGoal,
    /// The goal is reached; the command decelerates to zero and stays there until the next path.
    GoalReached,
    /// The commanded arc (or the current pose) is in collision; the command decelerates to zero.
    CollisionAhead,
    /// No path has been set; the command decelerates to zero.
    NoPath,
    /// The pose given was not finite; the command decelerates to zero.
    InvalidPose,
}

/// The result of one control tick, with diagnostics.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackOutput {
    /// The velocity to send to the robot.
    pub command: VelocityCommand,
    /// What the tracker is doing.
    pub status: TrackStatus,
    /// The lookahead point on the path, world frame, m (the path end once the lookahead passes it).
    pub carrot_world_m: Point2<f64>,
    /// The point steered towards, world frame, m: the carrot, or beyond the path end along its
    /// last direction when `interpolate_curvature_after_goal` is on.
    pub steering_point_world_m: Point2<f64>,
    /// The lookahead distance used, m.
    pub lookahead_m: f64,
    /// Curvature towards the steering point, 1/m, positive to the left.
    pub curvature_per_m: f64,
    /// Arc length of the robot's progress along the path, m.
    pub progress_m: f64,
    /// Path length left after the progress point, m.
    pub remaining_m: f64,
    /// Straight-line distance from the robot to the goal position, m.
    pub distance_to_goal_m: f64,
    /// Distance from the robot to its closest path point within the search window, m.
    pub cross_track_error_m: f64,
    /// Whether the goal checker holds the xy tolerance as reached.
    pub xy_goal_reached: bool,
}

/// Regulated pure pursuit with a stateful goal checker. Holds the path, the progress along it,
/// the goal checker's latch and the last command (the base of the acceleration limits).
#[derive(Debug, Clone)]
pub struct Tracker {
    params: TrackerParams,
    limits: RobotLimits,
    path: Option<(TrackPath, Goal)>,
    progress_m: f64,
    xy_latched: bool,
    goal_reached: bool,
    last_command: Option<VelocityCommand>,
}

impl Tracker {
    /// A tracker for a robot with `limits`. Both are validated; then `desired_linear_vel` is
    /// clamped to `max_linear_vel_mps` and `rotate_to_heading_angular_vel` to
    /// `max_angular_vel_radps`. Rotations use the smaller of `max_angular_accel` and
    /// `max_angular_accel_radps2`.
    pub fn new(mut params: TrackerParams, limits: RobotLimits) -> Result<Self, TrackError> {
        params.validate()?;
        limits.validate()?;
        params.desired_linear_vel = params.desired_linear_vel.min(limits.max_linear_vel_mps);
        params.rotate_to_heading_angular_vel = params
            .rotate_to_heading_angular_vel
            .min(limits.max_angular_vel_radps);
        Ok(Self {
            params,
            limits,
            path: None,
            progress_m: 0.0,
            xy_latched: false,
            goal_reached: false,
            last_command: None,
        })
    }

    /// The parameters in use (after clamping to the robot).
    pub fn params(&self) -> &TrackerParams {
        &self.params
    }

    /// The robot limits in use.
    pub fn limits(&self) -> &RobotLimits {
        &self.limits
    }

    /// The goal of the path being followed, if any.
    pub fn goal(&self) -> Option<&Goal> {
        self.path.as_ref().map(|(_, goal)| goal)
    }

    /// Arc length of the robot's progress along the path, m.
    pub fn progress_m(&self) -> f64 {
        self.progress_m
    }

    /// Whether the goal has been reached (it stays reached until the next `set_path`).
    pub fn is_goal_reached(&self) -> bool {
        self.goal_reached
    }

    /// The path being followed, if any.
    pub fn path(&self) -> Option<&TrackPath> {
        self.path.as_ref().map(|(path, _)| path)
    }

    /// Follow `path` to `goal`: progress restarts at the path's start and the goal checker is
    /// reset. The last command is kept, since the robot is still moving with it.
    ///
    /// The carrot runs to the path's end and the goal checker measures the distance to the
    /// goal's position, so a goal off the path's end (a planner's last cell centre, say) is
    /// appended to the path as its last point; a goal with a non-finite position is never
    /// reached.
    pub fn set_path(&mut self, path: TrackPath, goal: Goal) {
        let to_goal_m = (goal.position_world_m - path.end()).norm();
        let path = if to_goal_m > GOAL_ON_PATH_END_M {
            let mut points = path.points().to_vec();
            points.push(goal.position_world_m);
            TrackPath::new(points).unwrap_or(path)
        } else {
            path
        };
        self.path = Some((path, goal));
        self.progress_m = 0.0;
        self.xy_latched = false;
        self.goal_reached = false;
    }

    /// The angular acceleration rotations use: the smaller of the parameter and the robot's.
    fn angular_accel_radps2(&self) -> f64 {
        self.params
            .max_angular_accel
            .min(self.limits.max_angular_accel_radps2)
    }

    /// `last` moved towards standing still within the limits.
    fn decelerate(&self, last: VelocityCommand, dt_s: f64) -> VelocityCommand {
        let linear_mps = limit_acceleration(
            0.0,
            last.linear_mps,
            self.limits.max_linear_accel_mps2,
            self.limits.max_linear_decel_mps2,
            dt_s,
        );
        let alpha = self.angular_accel_radps2();
        let angular_radps = limit_acceleration(0.0, last.angular_radps, alpha, alpha, dt_s);
        VelocityCommand {
            linear_mps,
            angular_radps,
        }
    }

    /// A rotation in place towards `angle_rad`: v decelerates to zero, ω follows
    /// [`rotate_to_heading_angular_vel_radps`].
    fn rotate(&self, angle_rad: f64, last: VelocityCommand, dt_s: f64) -> VelocityCommand {
        let alpha = self.angular_accel_radps2();
        let angular_radps = rotate_to_heading_angular_vel_radps(
            angle_rad,
            self.params.rotate_to_heading_angular_vel,
            last.angular_radps,
            alpha,
            dt_s,
        );
        VelocityCommand {
            linear_mps: self.decelerate(last, dt_s).linear_mps,
            angular_radps,
        }
    }

    /// One control tick.
    ///
    /// `world_from_robot` is the robot's pose, `measured` its current (v, ω) from odometry (it
    /// sets the velocity-scaled lookahead, and is the base of the acceleration limits on the
    /// first tick), `collision` the caller's checker and `dt_s` the control period (a
    /// non-positive or non-finite `dt_s` reads as 1/`controller_frequency`). Acceleration limits
    /// apply relative to the previous command, so a robot that lags its command is not asked
    /// for ever larger steps.
    pub fn compute(
        &mut self,
        world_from_robot: &Isometry2<f64>,
        measured: VelocityCommand,
        collision: &dyn CollisionChecker,
        dt_s: f64,
    ) -> TrackOutput {
        let dt_s = if dt_s.is_finite() && dt_s > 0.0 {
            dt_s
        } else {
            1.0 / self.params.controller_frequency
        };
        let measured = if measured.is_finite() {
            measured
        } else {
            VelocityCommand::ZERO
        };
        let last = self.last_command.unwrap_or(measured);
        let position = Point2::from(world_from_robot.translation.vector);
        let yaw_rad = world_from_robot.rotation.angle();

        let mut output = TrackOutput {
            command: VelocityCommand::ZERO,
            status: TrackStatus::NoPath,
            carrot_world_m: position,
            steering_point_world_m: position,
            lookahead_m: 0.0,
            curvature_per_m: 0.0,
            progress_m: self.progress_m,
            remaining_m: 0.0,
            distance_to_goal_m: 0.0,
            cross_track_error_m: 0.0,
            xy_goal_reached: self.xy_latched,
        };
        let Some((path, goal)) = self.path.as_ref() else {
            output.command = self.decelerate(last, dt_s);
            self.last_command = Some(output.command);
            return output;
        };
        if !(position.x.is_finite() && position.y.is_finite() && yaw_rad.is_finite()) {
            output.status = TrackStatus::InvalidPose;
            output.command = self.decelerate(last, dt_s);
            self.last_command = Some(output.command);
            return output;
        }

        // Progress: the closest point within the search window ahead of the last progress;
        // never backwards.
        let projection = path.project(
            &position,
            self.progress_m,
            self.params.max_robot_pose_search_dist,
        );
        self.progress_m = self.progress_m.max(projection.s_m);
        let length_m = path.length_m();
        let remaining_m = (length_m - self.progress_m).max(0.0);

        let lookahead_m = if self.params.use_velocity_scaled_lookahead_dist {
            velocity_scaled_lookahead_m(
                measured.linear_mps,
                self.params.lookahead_time,
                self.params.min_lookahead_dist,
                self.params.max_lookahead_dist,
            )
        } else {
            self.params.lookahead_dist
        };
        let distance_to_goal_m = (goal.position_world_m - position).norm();

        // Stateful goal checker: xy counts only once the carrot has reached the path end, so a
        // path that passes near its goal earlier does not end there.
        let within_xy =
            remaining_m <= lookahead_m && distance_to_goal_m < self.params.xy_goal_tolerance;
        let xy_reached = if self.params.stateful_goal_checker {
            self.xy_latched |= within_xy;
            self.xy_latched
        } else {
            within_xy
        };
        let yaw_error_rad = goal
            .yaw_rad
            .map(|g| antnav_math::wrap_angle_rad(g - yaw_rad));
        if xy_reached && yaw_error_rad.is_none_or(|e| e.abs() <= self.params.yaw_goal_tolerance) {
            self.goal_reached = true;
        }

        let nominal = self.steer(path, world_from_robot, lookahead_m, remaining_m, last, dt_s);
        let check = |step: &Steer| ArcCheck {
            max_time_s: self.params.max_allowed_time_to_collision_up_to_carrot,
            max_distance_m: (step.carrot_world_m - position).norm(),
            resolution_m: self.params.collision_check_resolution,
            circumscribed_radius_m: self.params.circumscribed_radius,
        };
        // Forward collision check of the commanded arc and, while following, of the arc the
        // robot is accelerating towards: checking only the acceleration-limited command lets a
        // robot that has just stopped creep on, since its short first arc misses the obstacle.
        let blocked = |step: &Steer, command: VelocityCommand, intended: VelocityCommand| {
            let check = check(step);
            first_collision_on_arc(world_from_robot, command, &check, collision).is_some()
                || (intended != command
                    && first_collision_on_arc(world_from_robot, intended, &check, collision)
                        .is_some())
        };

        let (status, command, used) = if self.goal_reached {
            (
                TrackStatus::GoalReached,
                self.decelerate(last, dt_s),
                nominal,
            )
        } else if let (true, Some(error_rad)) = (xy_reached, yaw_error_rad) {
            let turn = self.rotate(error_rad, last, dt_s);
            if self.params.use_collision_detection && blocked(&nominal, turn, in_place(turn)) {
                (
                    TrackStatus::CollisionAhead,
                    self.decelerate(last, dt_s),
                    nominal,
                )
            } else {
                (TrackStatus::RotatingToGoal, turn, nominal)
            }
        } else if !self.params.use_collision_detection
            || !blocked(&nominal, nominal.command, nominal.intended)
        {
            (nominal.status, nominal.command, nominal)
        } else {
            // The arc towards the carrot collides. Pure pursuit cuts corners by the chord to the
            // carrot, so pull the carrot in and take the first arc that is free; otherwise stop.
            // The last try is two check steps ahead: an arc that short hugs the path, so a robot
            // beside an obstacle and off the path's heading turns onto the path instead of
            // swinging into the obstacle. (The check still covers its whole arc, which is longer
            // than the robot's braking distance at the top speed.)
            let floor_m = 2.0 * self.params.collision_check_resolution;
            let mut outcome = (
                TrackStatus::CollisionAhead,
                self.decelerate(last, dt_s),
                nominal,
            );
            if self.params.shorten_lookahead_on_collision {
                let mut tried_m = lookahead_m;
                for fraction in SHORTENED_LOOKAHEAD_FRACTIONS {
                    let shorter_m = (fraction * lookahead_m).max(floor_m);
                    if shorter_m >= tried_m {
                        continue;
                    }
                    tried_m = shorter_m;
                    let step =
                        self.steer(path, world_from_robot, shorter_m, remaining_m, last, dt_s);
                    if !blocked(&step, step.command, step.intended) {
                        outcome = (step.status, step.command, step);
                        break;
                    }
                }
            }
            outcome
        };

        self.last_command = Some(command);
        TrackOutput {
            command,
            status,
            carrot_world_m: used.carrot_world_m,
            steering_point_world_m: used.steering_point_world_m,
            lookahead_m: used.lookahead_m,
            curvature_per_m: used.curvature_per_m,
            progress_m: self.progress_m,
            remaining_m,
            distance_to_goal_m,
            cross_track_error_m: projection.distance_m,
            xy_goal_reached: xy_reached,
        }
    }

    /// Pure pursuit towards the carrot `lookahead_m` ahead of the progress point: a rotation in
    /// place when the carrot is too far off the heading, else the regulated arc.
    fn steer(
        &self,
        path: &TrackPath,
        world_from_robot: &Isometry2<f64>,
        lookahead_m: f64,
        remaining_m: f64,
        last: VelocityCommand,
        dt_s: f64,
    ) -> Steer {
        let length_m = path.length_m();
        let carrot_s_m = self.progress_m + lookahead_m;
        let carrot_world_m = path.point_at(carrot_s_m);
        let steering_point_world_m = match path.direction_at(length_m) {
            Some(direction)
                if self.params.interpolate_curvature_after_goal && carrot_s_m > length_m =>
            {
                path.end() + direction * (carrot_s_m - length_m)
            }
            _ => carrot_world_m,
        };
        let steering_robot_m = world_from_robot.inverse_transform_point(&steering_point_world_m);
        let curvature = curvature_per_m(&steering_robot_m);
        let angle_to_steering_rad = steering_robot_m.y.atan2(steering_robot_m.x);
        let (status, command, intended) = if self.params.use_rotate_to_heading
            && angle_to_steering_rad.abs() > self.params.rotate_to_heading_min_angle
        {
            let turn = self.rotate(angle_to_steering_rad, last, dt_s);
            (TrackStatus::RotatingToHeading, turn, in_place(turn))
        } else {
            let position = Point2::from(world_from_robot.translation.vector);
            let approach_scale = approach_velocity_scaling(
                remaining_m,
                (path.end() - position).norm(),
                self.params.approach_velocity_scaling_dist,
            );
            let mut linear_mps = regulated_linear_vel_mps(
                self.params.desired_linear_vel,
                curvature,
                self.params.use_regulated_linear_velocity_scaling,
                self.params.regulated_linear_scaling_min_radius,
                self.params.regulated_linear_scaling_min_speed,
                approach_scale,
                self.params.min_approach_linear_velocity,
            );
            // Keep the arc within the robot's top yaw rate by slowing down.
            if (linear_mps * curvature).abs() > self.limits.max_angular_vel_radps {
                linear_mps = self.limits.max_angular_vel_radps / curvature.abs();
            }
            let command = limit_along_arc(
                linear_mps,
                curvature,
                last,
                self.limits.max_linear_accel_mps2,
                self.limits.max_linear_decel_mps2,
                self.angular_accel_radps2(),
                dt_s,
            );
            let intended = VelocityCommand {
                linear_mps,
                angular_radps: linear_mps * curvature,
            };
            (TrackStatus::Following, command, intended)
        };
        Steer {
            status,
            command: self.within_top_speeds(command),
            intended,
            carrot_world_m,
            steering_point_world_m,
            lookahead_m,
            curvature_per_m: curvature,
        }
    }

    /// `command` clamped to the robot's top speeds.
    fn within_top_speeds(&self, command: VelocityCommand) -> VelocityCommand {
        VelocityCommand {
            linear_mps: command.linear_mps.clamp(
                -self.limits.max_linear_vel_mps,
                self.limits.max_linear_vel_mps,
            ),
            angular_radps: command.angular_radps.clamp(
                -self.limits.max_angular_vel_radps,
                self.limits.max_angular_vel_radps,
            ),
        }
    }
}

/// Distance from the path's end beyond which [`Tracker::set_path`] appends the goal to the path, m.
pub const GOAL_ON_PATH_END_M: f64 = 1e-6;

/// The rotation in place a braking rotation command ends in.
fn in_place(turn: VelocityCommand) -> VelocityCommand {
    VelocityCommand {
        linear_mps: 0.0,
        angular_radps: turn.angular_radps,
    }
}

/// Fractions of the lookahead tried, in order, when the arc towards the carrot collides
/// (`shorten_lookahead_on_collision`).
pub const SHORTENED_LOOKAHEAD_FRACTIONS: [f64; 4] = [0.75, 0.5, 0.25, 0.0];

/// One candidate of the tick: the carrot for one lookahead and what the tracker would command.
#[derive(Debug, Clone, Copy)]
struct Steer {
    status: TrackStatus,
    command: VelocityCommand,
    /// The command without acceleration limits.
    intended: VelocityCommand,
    carrot_world_m: Point2<f64>,
    steering_point_world_m: Point2<f64>,
    lookahead_m: f64,
    curvature_per_m: f64,
}
