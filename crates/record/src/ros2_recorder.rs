//! The `ros2` MCAP profile: the run as ROS 2 messages (CDR, `ros2msg` schemas), the way rosbag2
//! stores a bag, so `ros2 bag info` and `ros2 bag play` read it and RViz, Foxglove and any ROS 2
//! node see the topics a Nav2 stack would publish. Frames follow REP 105: `map` (the world),
//! `odom`, `base_link`.
//!
//! | topic | type | what |
//! |---|---|---|
//! | `/map`, `/map/inflated` | `nav_msgs/msg/OccupancyGrid` | the map and the planner's inflated map (0 free, 100 occupied, -1 unknown), stamped 0 |
//! | `/goal_pose`, `/start_pose` | `geometry_msgs/msg/PoseStamped` | the goal and start poses |
//! | `/colony/best_path` | `nav_msgs/msg/Path` | the colony's best path after each iteration (planning time base) |
//! | `/colony/pheromone` | `nav_msgs/msg/OccupancyGrid` | the pheromone field, every n-th iteration, scaled to 0..100 of its maximum |
//! | `/colony/best_length` | `std_msgs/msg/Float64` | the best length so far per iteration, m |
//! | `/plan`, `/plan/smoothed`, `/executed/path` | `nav_msgs/msg/Path` | the planned, post-processed and driven paths |
//! | `/cmd_vel` | `geometry_msgs/msg/Twist` | every command of the tracker |
//! | `/tf` | `tf2_msgs/msg/TFMessage` | `map -> odom`, `odom -> base_link`, decimated |
//! | `/odom` | `nav_msgs/msg/Odometry` | frame `odom`, child `base_link`, decimated |
//! | `/joint_states` | `sensor_msgs/msg/JointState` | `wheel_left_joint`, `wheel_right_joint`: angle, speed, torque; decimated |
//! | `/power` | `std_msgs/msg/Float64` | electrical power, W, decimated |
//! | `/metrics` | `std_msgs/msg/String` | the run's result as JSON |
//!
//! Time stamps (log times and headers) are those of the crate docs: simulated time, no wall
//! clock, so the same run gives a byte-identical file.

use std::path::Path;

use antnav_grid::{CellState, OccupancyGrid};
use nalgebra::{Isometry2, Point2};

use crate::geometry::{Decimator, WheelAngles, positive_max, quat_from_yaw, world_from_odom};
use crate::mcap_file::{ChannelSpec, Clock, McapFile, TimeBase};
use crate::ros2_msgs::{
    self as msg, Float64, Header, JointState, MapMetaData, Odometry, Ros2Message, StringMsg,
    TfMessage, Time, Transform, TransformStamped, Twist,
};
use crate::{
    ColonyIteration, MapLayer, PathKind, RecordError, RecordMeta, RecordOptions, Recorder,
    RobotSample, RobotShape,
};

/// The topics of the `ros2` profile.
pub mod ros2_topics {
    /// The map (`nav_msgs/msg/OccupancyGrid`).
    pub const MAP: &str = "/map";
    /// The inflated map (`nav_msgs/msg/OccupancyGrid`).
    pub const MAP_INFLATED: &str = "/map/inflated";
    /// The start pose (`geometry_msgs/msg/PoseStamped`).
    pub const START_POSE: &str = "/start_pose";
    /// The goal pose, Nav2's topic (`geometry_msgs/msg/PoseStamped`).
    pub const GOAL_POSE: &str = "/goal_pose";
    /// The colony's best path (`nav_msgs/msg/Path`).
    pub const COLONY_BEST_PATH: &str = "/colony/best_path";
    /// The pheromone field (`nav_msgs/msg/OccupancyGrid`).
    pub const COLONY_PHEROMONE: &str = "/colony/pheromone";
    /// The best length so far (`std_msgs/msg/Float64`).
    pub const COLONY_BEST_LENGTH: &str = "/colony/best_length";
    /// The planner's path, Nav2's topic (`nav_msgs/msg/Path`).
    pub const PLAN: &str = "/plan";
    /// The post-processed path (`nav_msgs/msg/Path`).
    pub const PLAN_SMOOTHED: &str = "/plan/smoothed";
    /// The driven path (`nav_msgs/msg/Path`).
    pub const EXECUTED_PATH: &str = "/executed/path";
    /// Velocity commands (`geometry_msgs/msg/Twist`).
    pub const CMD_VEL: &str = "/cmd_vel";
    /// Transforms (`tf2_msgs/msg/TFMessage`).
    pub const TF: &str = "/tf";
    /// Odometry (`nav_msgs/msg/Odometry`).
    pub const ODOM: &str = "/odom";
    /// Wheel joints (`sensor_msgs/msg/JointState`).
    pub const JOINT_STATES: &str = "/joint_states";
    /// Electrical power, W (`std_msgs/msg/Float64`).
    pub const POWER: &str = "/power";
    /// The result as JSON (`std_msgs/msg/String`).
    pub const METRICS: &str = "/metrics";
}

use ros2_topics as topics;

/// REP 105 frame names.
mod frames {
    pub const MAP: &str = "map";
    pub const ODOM: &str = "odom";
    pub const BASE: &str = "base_link";
}

/// The wheel joints' names in `/joint_states` (those of TurtleBot3 and of our URDFs).
pub const WHEEL_JOINTS: [&str; 2] = ["wheel_left_joint", "wheel_right_joint"];

/// Writes a run as ROS 2 messages to an MCAP file (see the module docs).
pub struct Ros2Recorder {
    file: McapFile,
    options: RecordOptions,
    clock: Clock,
    /// The metadata of the planner's grid (the inflated map when there is one), for the
    /// pheromone field.
    info: Option<MapMetaData>,
    decimator: Decimator,
    wheel_angles: WheelAngles,
}

impl Ros2Recorder {
    /// Creates the recorder writing to `path` (under a temporary name until
    /// [`Recorder::finish`]); fails at once on a bad path or option.
    pub fn create(path: &Path, options: &RecordOptions) -> Result<Self, RecordError> {
        Ok(Self {
            file: McapFile::create(path, options, "ros2")?,
            options: options.clone(),
            clock: Clock::new(options),
            info: None,
            decimator: Decimator::new(options.robot_rate_hz),
            wheel_angles: WheelAngles::default(),
        })
    }

    fn guarded(
        &mut self,
        f: impl FnOnce(&mut Self) -> Result<(), RecordError>,
    ) -> Result<(), RecordError> {
        let r = f(self);
        if r.is_err() {
            self.file.poisoned = true;
        }
        r
    }

    fn write<M: Ros2Message>(
        &mut self,
        topic: &'static str,
        time_base: TimeBase,
        log_time_ns: u64,
        message: &M,
    ) -> Result<(), RecordError> {
        let channel_id = match self.file.channel(topic) {
            Some(id) => id,
            None => {
                let name = M::schema_name();
                let text = msg::schema_text(M::TYPE);
                let spec = ChannelSpec {
                    schema_name: &name,
                    schema_encoding: "ros2msg",
                    schema_data: text.as_bytes(),
                    message_encoding: "cdr",
                };
                self.file.add_channel(topic, time_base, &spec, &[])?
            }
        };
        let data = msg::to_cdr(message).map_err(|message| RecordError::Encode {
            path: self.file.path().to_path_buf(),
            topic: topic.to_string(),
            message,
        })?;
        self.file.write(topic, channel_id, log_time_ns, &data)
    }

    fn do_map(&mut self, layer: MapLayer, grid: &OccupancyGrid) -> Result<(), RecordError> {
        let info = map_info(grid);
        if layer == MapLayer::Inflated || self.info.is_none() {
            self.info = Some(info);
        }
        let data = grid
            .cells()
            .iter()
            .map(|c| match c {
                CellState::Free => 0i8,
                CellState::Occupied => 100,
                CellState::Unknown => -1,
            })
            .collect();
        let m = msg::OccupancyGrid {
            header: header(0, frames::MAP),
            info,
            data,
        };
        let topic = match layer {
            MapLayer::Raw => topics::MAP,
            MapLayer::Inflated => topics::MAP_INFLATED,
        };
        self.write(topic, TimeBase::Static, 0, &m)
    }

    fn do_start_goal(
        &mut self,
        start: Isometry2<f64>,
        goal: Isometry2<f64>,
    ) -> Result<(), RecordError> {
        for (topic, pose) in [(topics::START_POSE, start), (topics::GOAL_POSE, goal)] {
            let m = msg::PoseStamped {
                header: header(0, frames::MAP),
                pose: pose_of(&pose),
            };
            self.write(topic, TimeBase::Static, 0, &m)?;
        }
        Ok(())
    }

    fn do_colony(&mut self, it: &ColonyIteration<'_>) -> Result<(), RecordError> {
        let t = self.clock.iteration_ns(it.iteration);
        if let Some(l) = it.best_length_m {
            self.write(
                topics::COLONY_BEST_LENGTH,
                TimeBase::Planning,
                t,
                &Float64 { data: l },
            )?;
        }
        if let Some(points) = it.best_path_world_m {
            self.write(
                topics::COLONY_BEST_PATH,
                TimeBase::Planning,
                t,
                &path_msg(t, points),
            )?;
        }
        if let Some(field) = it.pheromone_per_cell
            && self.options.wants_pheromone(it.iteration)
        {
            let info = self.info.ok_or_else(|| RecordError::InvalidInput {
                path: self.file.path().to_path_buf(),
                parameter: "ColonyIteration::pheromone_per_cell",
                reason: "no map was recorded before, so the field has no geometry".to_string(),
            })?;
            if field.len() != (info.width * info.height) as usize {
                return Err(RecordError::InvalidInput {
                    path: self.file.path().to_path_buf(),
                    parameter: "ColonyIteration::pheromone_per_cell",
                    reason: format!(
                        "{} values for a {} x {} map",
                        field.len(),
                        info.width,
                        info.height
                    ),
                });
            }
            let max = positive_max(field).unwrap_or(1.0);
            let data = field
                .iter()
                .map(|v| {
                    if v.is_finite() && *v > 0.0 {
                        (v / max * 100.0).round().clamp(0.0, 100.0) as i8
                    } else {
                        0
                    }
                })
                .collect();
            let m = msg::OccupancyGrid {
                header: header(t, frames::MAP),
                info,
                data,
            };
            self.write(topics::COLONY_PHEROMONE, TimeBase::Planning, t, &m)?;
        }
        Ok(())
    }

    fn do_path(
        &mut self,
        kind: PathKind,
        time_s: f64,
        points: &[Point2<f64>],
    ) -> Result<(), RecordError> {
        let t = self.clock.drive_ns(time_s);
        let topic = match kind {
            PathKind::Planned => topics::PLAN,
            PathKind::Smoothed => topics::PLAN_SMOOTHED,
            PathKind::Executed => topics::EXECUTED_PATH,
        };
        self.write(topic, TimeBase::Drive, t, &path_msg(t, points))
    }

    fn do_cmd_vel(
        &mut self,
        time_s: f64,
        linear_mps: f64,
        angular_radps: f64,
    ) -> Result<(), RecordError> {
        let t = self.clock.drive_ns(time_s);
        let m = Twist {
            linear: msg::Vector3 {
                x: linear_mps,
                y: 0.0,
                z: 0.0,
            },
            angular: msg::Vector3 {
                x: 0.0,
                y: 0.0,
                z: angular_radps,
            },
        };
        self.write(topics::CMD_VEL, TimeBase::Drive, t, &m)
    }

    fn do_robot_sample(&mut self, s: &RobotSample<'_>) -> Result<(), RecordError> {
        let angles = self.wheel_angles.update(s);
        if !self.decimator.keep(s.time_s) {
            return Ok(());
        }
        let t = self.clock.drive_ns(s.time_s);
        let tf = TfMessage {
            transforms: vec![
                transform(t, frames::MAP, frames::ODOM, &world_from_odom(s)),
                transform(t, frames::ODOM, frames::BASE, &s.odom_from_robot),
            ],
        };
        self.write(topics::TF, TimeBase::Drive, t, &tf)?;
        let zero = msg::Covariance([0.0; 36]);
        let odom = Odometry {
            header: header(t, frames::ODOM),
            child_frame_id: frames::BASE.to_string(),
            pose: msg::PoseWithCovariance {
                pose: pose_of(&s.odom_from_robot),
                covariance: zero,
            },
            twist: msg::TwistWithCovariance {
                twist: Twist {
                    linear: msg::Vector3 {
                        x: s.linear_mps,
                        y: 0.0,
                        z: 0.0,
                    },
                    angular: msg::Vector3 {
                        x: 0.0,
                        y: 0.0,
                        z: s.angular_radps,
                    },
                },
                covariance: zero,
            },
        };
        self.write(topics::ODOM, TimeBase::Drive, t, &odom)?;
        let joints = JointState {
            header: header(t, frames::BASE),
            name: WHEEL_JOINTS.iter().map(|n| n.to_string()).collect(),
            position: angles.to_vec(),
            velocity: s.wheels.iter().map(|w| w.speed_radps).collect(),
            effort: s.wheels.iter().map(|w| w.torque_nm).collect(),
        };
        self.write(topics::JOINT_STATES, TimeBase::Drive, t, &joints)?;
        self.write(
            topics::POWER,
            TimeBase::Drive,
            t,
            &Float64 { data: s.power_w },
        )
    }

    fn do_metrics(&mut self, time_s: f64, metrics: &serde_json::Value) -> Result<(), RecordError> {
        let t = self.clock.drive_ns(time_s);
        let m = StringMsg {
            data: metrics.to_string(),
        };
        self.write(topics::METRICS, TimeBase::Drive, t, &m)
    }
}

impl Recorder for Ros2Recorder {
    fn meta(&mut self, meta: &RecordMeta) -> Result<(), RecordError> {
        self.guarded(|s| s.file.meta(meta))
    }

    fn robot(&mut self, _shape: &RobotShape) -> Result<(), RecordError> {
        // The robot's description travels as the URDF attachment (and robot_state_publisher's
        // job in ROS); the wheel joints are on /joint_states.
        Ok(())
    }

    fn map(&mut self, layer: MapLayer, grid: &OccupancyGrid) -> Result<(), RecordError> {
        self.guarded(|s| s.do_map(layer, grid))
    }

    fn start_goal(
        &mut self,
        start: Isometry2<f64>,
        goal: Isometry2<f64>,
    ) -> Result<(), RecordError> {
        self.guarded(|s| s.do_start_goal(start, goal))
    }

    fn colony_iteration(&mut self, it: &ColonyIteration<'_>) -> Result<(), RecordError> {
        self.guarded(|s| s.do_colony(it))
    }

    fn wants_pheromone(&self, iteration: usize) -> bool {
        self.options.wants_pheromone(iteration)
    }

    fn path(
        &mut self,
        kind: PathKind,
        time_s: f64,
        points_world_m: &[Point2<f64>],
    ) -> Result<(), RecordError> {
        self.guarded(|s| s.do_path(kind, time_s, points_world_m))
    }

    fn cmd_vel(
        &mut self,
        time_s: f64,
        linear_mps: f64,
        angular_radps: f64,
    ) -> Result<(), RecordError> {
        self.guarded(|s| s.do_cmd_vel(time_s, linear_mps, angular_radps))
    }

    fn robot_sample(&mut self, s: &RobotSample<'_>) -> Result<(), RecordError> {
        self.guarded(|r| r.do_robot_sample(s))
    }

    fn metrics(&mut self, time_s: f64, metrics: &serde_json::Value) -> Result<(), RecordError> {
        self.guarded(|s| s.do_metrics(time_s, metrics))
    }

    fn finish(mut self: Box<Self>) -> Result<(), RecordError> {
        let time = self.clock.metadata(&self.options);
        self.file.finish(time)
    }
}

fn header(log_time_ns: u64, frame: &str) -> Header {
    Header {
        stamp: Time::from_ns(log_time_ns),
        frame_id: frame.to_string(),
    }
}

fn pose_of(iso: &Isometry2<f64>) -> msg::Pose {
    msg::Pose {
        position: msg::Vector3 {
            x: iso.translation.x,
            y: iso.translation.y,
            z: 0.0,
        },
        orientation: msg::Quaternion::from_xyzw(quat_from_yaw(iso.rotation.angle())),
    }
}

fn transform(
    log_time_ns: u64,
    parent: &str,
    child: &str,
    parent_from_child: &Isometry2<f64>,
) -> TransformStamped {
    let p = pose_of(parent_from_child);
    TransformStamped {
        header: header(log_time_ns, parent),
        child_frame_id: child.to_string(),
        transform: Transform {
            translation: p.position,
            rotation: p.orientation,
        },
    }
}

fn map_info(grid: &OccupancyGrid) -> MapMetaData {
    let origin = grid.origin();
    MapMetaData {
        map_load_time: Time::default(),
        resolution: grid.resolution_m() as f32,
        width: grid.width() as u32,
        height: grid.height() as u32,
        origin: pose_of(&Isometry2::new(
            nalgebra::Vector2::new(origin.x_m, origin.y_m),
            origin.yaw_rad,
        )),
    }
}

/// A path along `points`, each pose facing the next point (the last keeps the previous
/// heading), in `map`.
fn path_msg(log_time_ns: u64, points: &[Point2<f64>]) -> msg::Path {
    let mut yaw = 0.0;
    let poses = points
        .iter()
        .enumerate()
        .map(|(i, p)| {
            if let Some(next) = points.get(i + 1) {
                let d = next - p;
                if d.norm() > 0.0 {
                    yaw = d.y.atan2(d.x);
                }
            }
            msg::PoseStamped {
                header: header(log_time_ns, frames::MAP),
                pose: pose_of(&Isometry2::new(p.coords, yaw)),
            }
        })
        .collect();
    msg::Path {
        header: header(log_time_ns, frames::MAP),
        poses,
    }
}
