//! Forward collision check of a commanded (v, ω) arc against a caller-supplied checker.

use nalgebra::{Isometry2, Vector2};

use crate::VelocityCommand;

/// Implemented by the caller, e.g. against an inflated occupancy grid or the robot footprint.
pub trait CollisionChecker {
    /// Whether the robot at `world_from_robot` touches an obstacle.
    fn in_collision(&self, world_from_robot: &Isometry2<f64>) -> bool;
}

impl<F: Fn(&Isometry2<f64>) -> bool> CollisionChecker for F {
    fn in_collision(&self, world_from_robot: &Isometry2<f64>) -> bool {
        self(world_from_robot)
    }
}

/// A checker for free space: nothing is ever in collision.
#[derive(Debug, Clone, Copy, Default)]
pub struct NoObstacles;

impl CollisionChecker for NoObstacles {
    fn in_collision(&self, _world_from_robot: &Isometry2<f64>) -> bool {
        false
    }
}

/// How far and how finely an arc is checked.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ArcCheck {
    /// Project the command for at most this long, s.
    pub max_time_s: f64,
    /// Stop once the robot origin is this far (straight line) from where it started, m.
    pub max_distance_m: f64,
    /// Largest distance any footprint point moves between two samples, m.
    pub resolution_m: f64,
    /// Radius around the robot origin that holds the footprint, m.
    pub circumscribed_radius_m: f64,
}

/// Where a projected arc first collides.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ArcCollision {
    /// Time along the arc of the first sample in collision, s (0: the current pose).
    pub time_s: f64,
    /// The pose of that sample.
    pub world_from_robot: Isometry2<f64>,
}

/// The pose after driving `command` for `time_s` from `world_from_robot` (exact unicycle arc).
pub fn pose_along_arc(
    world_from_robot: &Isometry2<f64>,
    command: VelocityCommand,
    time_s: f64,
) -> Isometry2<f64> {
    let yaw_rad = world_from_robot.rotation.angle();
    let v = command.linear_mps;
    let w = command.angular_radps;
    let dyaw_rad = w * time_s;
    let (dx_m, dy_m) = if w.abs() < 1e-9 {
        (v * time_s * yaw_rad.cos(), v * time_s * yaw_rad.sin())
    } else {
        let r = v / w;
        (
            r * ((yaw_rad + dyaw_rad).sin() - yaw_rad.sin()),
            -r * ((yaw_rad + dyaw_rad).cos() - yaw_rad.cos()),
        )
    };
    Isometry2::new(
        world_from_robot.translation.vector + Vector2::new(dx_m, dy_m),
        yaw_rad + dyaw_rad,
    )
}

/// The first collision of the current pose or of the arc of `command` projected forward.
///
/// Samples lie `resolution_m / (|v| + r·|ω|)` apart in time, so no footprint point within the
/// circumscribed radius r moves more than `resolution_m` between two; they run up to and
/// include `max_time_s` and end once the robot origin is more than `max_distance_m` from the start
/// (Nav2 checks up to the carrot distance). A command that does not move checks the current
/// pose only.
pub fn first_collision_on_arc(
    world_from_robot: &Isometry2<f64>,
    command: VelocityCommand,
    check: &ArcCheck,
    checker: &dyn CollisionChecker,
) -> Option<ArcCollision> {
    if checker.in_collision(world_from_robot) {
        return Some(ArcCollision {
            time_s: 0.0,
            world_from_robot: *world_from_robot,
        });
    }
    let sweep_mps =
        command.linear_mps.abs() + check.circumscribed_radius_m * command.angular_radps.abs();
    if !(sweep_mps > 1e-9 && check.resolution_m > 0.0) {
        return None;
    }
    let step_s = check.resolution_m / sweep_mps;
    let start = world_from_robot.translation.vector;
    let mut k = 1u64;
    loop {
        // The last sample lies at the horizon itself, so a horizon shorter than one step is
        // still checked.
        let time_s = (k as f64 * step_s).min(check.max_time_s);
        let pose = pose_along_arc(world_from_robot, command, time_s);
        if (pose.translation.vector - start).norm() > check.max_distance_m {
            return None;
        }
        if checker.in_collision(&pose) {
            return Some(ArcCollision {
                time_s,
                world_from_robot: pose,
            });
        }
        if time_s >= check.max_time_s {
            return None;
        }
        k += 1;
    }
}
