//! A small kinematic unicycle for closed-loop tests: 200 Hz integration, the tracker at 20 Hz,
//! a robot that reaches its command only within its own acceleration limits (and, optionally,
//! one control period late), and disc-versus-rectangle collision checks.

#![allow(dead_code)]

use antnav_track::{
    CollisionChecker, Goal, Isometry2, Point2, RobotLimits, TrackPath, TrackStatus, Tracker,
    TrackerParams, VelocityCommand,
};

/// Physics rate, Hz.
pub const PHYSICS_HZ: f64 = 200.0;
/// Control rate, Hz.
pub const CONTROL_HZ: f64 = 20.0;
/// Footprint radius of the test robot, m (ROBOTIS firmware's radius for the Burger).
pub const ROBOT_RADIUS_M: f64 = 0.105;

/// The test robot: the Burger's motor-limited top speed 0.197 m/s (57 rpm at the 0.033 m wheel),
/// 0.197/0.080 rad/s top yaw rate, 2.5 m/s² wheel acceleration (2·2.5/0.16 rad/s² in yaw).
pub fn burger_limits() -> RobotLimits {
    RobotLimits {
        max_linear_vel_mps: 0.197,
        max_angular_vel_radps: 0.197 / 0.080,
        max_linear_accel_mps2: 2.5,
        max_linear_decel_mps2: 2.5,
        max_angular_accel_radps2: 2.0 * 2.5 / 0.16,
    }
}

/// Nav2's defaults for the test robot, with its footprint radius for the collision sweep.
pub fn burger_params() -> TrackerParams {
    let mut params = TrackerParams::for_robot(&burger_limits());
    params.circumscribed_radius = ROBOT_RADIUS_M;
    params
}

/// An axis-aligned rectangle, m.
#[derive(Debug, Clone, Copy)]
pub struct Rect {
    pub min_x: f64,
    pub min_y: f64,
    pub max_x: f64,
    pub max_y: f64,
}

impl Rect {
    pub fn new(min_x: f64, min_y: f64, max_x: f64, max_y: f64) -> Self {
        Self {
            min_x,
            min_y,
            max_x,
            max_y,
        }
    }

    /// Distance from a point to the rectangle (0 inside).
    pub fn distance_m(&self, p: &Point2<f64>) -> f64 {
        let dx = (self.min_x - p.x).max(0.0).max(p.x - self.max_x);
        let dy = (self.min_y - p.y).max(0.0).max(p.y - self.max_y);
        (dx * dx + dy * dy).sqrt()
    }
}

/// The robot's disc against rectangles.
pub struct DiscWorld {
    pub rects: Vec<Rect>,
    pub radius_m: f64,
}

impl DiscWorld {
    pub fn clearance_m(&self, p: &Point2<f64>) -> f64 {
        self.rects
            .iter()
            .map(|r| r.distance_m(p))
            .fold(f64::INFINITY, f64::min)
            - self.radius_m
    }
}

impl CollisionChecker for DiscWorld {
    fn in_collision(&self, world_from_robot: &Isometry2<f64>) -> bool {
        self.clearance_m(&Point2::from(world_from_robot.translation.vector)) <= 0.0
    }
}

/// One control tick as recorded.
#[derive(Debug, Clone, Copy)]
pub struct Tick {
    pub time_s: f64,
    pub position: Point2<f64>,
    pub yaw_rad: f64,
    pub measured: VelocityCommand,
    pub command: VelocityCommand,
    pub status: TrackStatus,
    pub progress_m: f64,
}

/// A closed-loop run: every control tick, and the smallest clearance seen at any physics step.
pub struct Run {
    pub ticks: Vec<Tick>,
    pub min_clearance_m: f64,
    pub final_position: Point2<f64>,
    pub final_yaw_rad: f64,
}

impl Run {
    pub fn first(&self, status: TrackStatus) -> Option<usize> {
        self.ticks.iter().position(|t| t.status == status)
    }

    pub fn any(&self, status: TrackStatus) -> bool {
        self.first(status).is_some()
    }
}

/// The test robot: a unicycle whose (v, ω) move towards the command within its acceleration
/// limits and saturate at its top speeds.
pub struct Robot {
    pub x_m: f64,
    pub y_m: f64,
    pub yaw_rad: f64,
    pub v_mps: f64,
    pub w_radps: f64,
    pub limits: RobotLimits,
    /// Apply each command one control period after it was computed.
    pub one_tick_late: bool,
}

impl Robot {
    pub fn at(x_m: f64, y_m: f64, yaw_rad: f64) -> Self {
        Self {
            x_m,
            y_m,
            yaw_rad,
            v_mps: 0.0,
            w_radps: 0.0,
            limits: burger_limits(),
            one_tick_late: false,
        }
    }

    fn step(&mut self, command: VelocityCommand, dt_s: f64) {
        let toward = |now: f64, target: f64, rate: f64, max: f64| {
            (now + (target - now).clamp(-rate * dt_s, rate * dt_s)).clamp(-max, max)
        };
        self.v_mps = toward(
            self.v_mps,
            command.linear_mps,
            self.limits.max_linear_accel_mps2,
            self.limits.max_linear_vel_mps,
        );
        self.w_radps = toward(
            self.w_radps,
            command.angular_radps,
            self.limits.max_angular_accel_radps2,
            self.limits.max_angular_vel_radps,
        );
        // Midpoint rule: heading halfway through the step.
        let mid_yaw = self.yaw_rad + 0.5 * self.w_radps * dt_s;
        self.x_m += self.v_mps * mid_yaw.cos() * dt_s;
        self.y_m += self.v_mps * mid_yaw.sin() * dt_s;
        self.yaw_rad += self.w_radps * dt_s;
    }

    pub fn pose(&self) -> Isometry2<f64> {
        Isometry2::new(nalgebra::Vector2::new(self.x_m, self.y_m), self.yaw_rad)
    }
}

/// Drive `robot` along `points` to `goal` for `duration_s`.
pub fn drive(
    params: TrackerParams,
    points: &[(f64, f64)],
    goal_yaw_rad: Option<f64>,
    robot: &mut Robot,
    world: &DiscWorld,
    duration_s: f64,
) -> Run {
    let path = TrackPath::new(points.iter().map(|&(x, y)| Point2::new(x, y)).collect()).unwrap();
    let goal = Goal {
        position_world_m: path.end(),
        yaw_rad: goal_yaw_rad,
    };
    let mut tracker = Tracker::new(params, burger_limits()).unwrap();
    tracker.set_path(path, goal);
    let steps_per_tick = (PHYSICS_HZ / CONTROL_HZ).round() as usize;
    let dt_s = 1.0 / PHYSICS_HZ;
    let ticks_total = (duration_s * CONTROL_HZ).round() as usize;
    let mut ticks = Vec::with_capacity(ticks_total);
    let mut applied = VelocityCommand::ZERO;
    let mut min_clearance_m = world.clearance_m(&Point2::new(robot.x_m, robot.y_m));
    for k in 0..ticks_total {
        let pose = robot.pose();
        let measured = VelocityCommand {
            linear_mps: robot.v_mps,
            angular_radps: robot.w_radps,
        };
        let out = tracker.compute(&pose, measured, world, 1.0 / CONTROL_HZ);
        ticks.push(Tick {
            time_s: k as f64 / CONTROL_HZ,
            position: Point2::new(robot.x_m, robot.y_m),
            yaw_rad: robot.yaw_rad,
            measured,
            command: out.command,
            status: out.status,
            progress_m: out.progress_m,
        });
        let this_tick = if robot.one_tick_late {
            applied
        } else {
            out.command
        };
        applied = out.command;
        for _ in 0..steps_per_tick {
            robot.step(this_tick, dt_s);
            min_clearance_m =
                min_clearance_m.min(world.clearance_m(&Point2::new(robot.x_m, robot.y_m)));
        }
    }
    Run {
        ticks,
        min_clearance_m,
        final_position: Point2::new(robot.x_m, robot.y_m),
        final_yaw_rad: robot.yaw_rad,
    }
}

/// `a − b` wrapped to (−π, π].
pub fn angle_diff_rad(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(std::f64::consts::TAU);
    if d > std::f64::consts::PI {
        d - std::f64::consts::TAU
    } else {
        d
    }
}

/// Sign changes in a sequence, ignoring values with magnitude at most `dead_band`.
pub fn sign_changes(values: impl IntoIterator<Item = f64>, dead_band: f64) -> usize {
    let mut last_sign = 0.0;
    let mut changes = 0;
    for v in values {
        if v.abs() <= dead_band {
            continue;
        }
        let s = v.signum();
        if last_sign != 0.0 && s != last_sign {
            changes += 1;
        }
        last_sign = s;
    }
    changes
}
