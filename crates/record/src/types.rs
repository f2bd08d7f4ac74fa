//! The recorder interface and its plain input types.

use antnav_grid::OccupancyGrid;
use nalgebra::{Isometry2, Point2, Vector2};

use crate::RecordError;

/// What a recording says about how it was made: written as MCAP metadata and attachments, and as
/// a Rerun text document.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RecordMeta {
    /// The command line that made the run, as one string.
    pub command_line: String,
    /// The antnav version that made the run.
    pub antnav_version: String,
    /// The run's seed, when it has one.
    pub seed: Option<u64>,
    /// Files the run was made from: the world file, the robot URDF, ...
    pub attachments: Vec<Attachment>,
}

/// A file carried inside a recording.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Attachment {
    /// File name, for example `office.toml`.
    pub name: String,
    /// Media type, for example `application/toml` or `application/xml`.
    pub media_type: String,
    /// The file's bytes.
    pub data: Vec<u8>,
}

/// The robot's shape as the viewers draw it.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RobotShape {
    /// Footprint polygon in the robot frame (`base_link`), m, counter-clockwise.
    pub footprint_robot_m: Vec<Point2<f64>>,
    /// Distance between the wheel contact points, m.
    pub wheel_separation_m: f64,
    /// Wheel radius, m.
    pub wheel_radius_m: f64,
}

/// Which map layer a grid is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum MapLayer {
    /// The map as read or rasterised (`/map`).
    Raw,
    /// The map inflated by the robot radius, as the planner sees it (`/map/inflated`).
    Inflated,
}

/// Which path a point list is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum PathKind {
    /// The planner's path (`/plan/path`).
    Planned,
    /// The smoothed path handed to the tracker (`/plan/smoothed`).
    Smoothed,
    /// The path the robot drove (`/executed/path`).
    Executed,
}

/// One planning iteration of the colony, as its observer reports it.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ColonyIteration<'a> {
    /// Iteration number, 0-based (a colony that counts from 1 is shifted by its observer).
    pub iteration: usize,
    /// Length of the best path found so far, m.
    pub best_length_m: Option<f64>,
    /// Length of this iteration's best path, m.
    pub iteration_best_length_m: Option<f64>,
    /// Mean length of this iteration's successful ants, m.
    pub mean_length_m: Option<f64>,
    /// The best path so far in the world frame, m.
    pub best_path_world_m: Option<&'a [Point2<f64>]>,
    /// The pheromone field: one value per cell, row-major, row 0 at the bottom, the same geometry
    /// as the map last recorded. Only needed when [`Recorder::wants_pheromone`] says so.
    pub pheromone_per_cell: Option<&'a [f64]>,
}

/// One wheel's state at one instant.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct WheelSample {
    /// Wheel angular speed, rad/s (positive drives the robot forward).
    pub speed_radps: f64,
    /// Motor torque at the wheel, N m.
    pub torque_nm: f64,
    /// Motor current, A.
    pub current_a: f64,
    /// Motor voltage, V.
    pub voltage_v: f64,
    /// Electrical power drawn by the motor, W.
    pub power_w: f64,
}

/// One contact between the robot and an obstacle.
#[derive(Debug, Clone, PartialEq)]
pub struct ContactSample {
    /// Contact point in the world frame, m.
    pub point_world_m: Point2<f64>,
    /// Contact normal in the world frame (unit length), pointing from the obstacle to the robot.
    pub normal_world: Vector2<f64>,
    /// Penetration depth, m.
    pub depth_m: f64,
    /// The obstacle's name.
    pub obstacle: String,
}

/// The simulated robot at one physics step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RobotSample<'a> {
    /// Simulated time, s (from 0 at the start of driving).
    pub time_s: f64,
    /// True pose of the robot in the world.
    pub world_from_robot: Isometry2<f64>,
    /// The robot's odometry estimate.
    pub odom_from_robot: Isometry2<f64>,
    /// Forward speed in the robot frame, m/s.
    pub linear_mps: f64,
    /// Yaw rate, rad/s.
    pub angular_radps: f64,
    /// Left and right wheel, in this order.
    pub wheels: [WheelSample; 2],
    /// Total electrical power, W.
    pub power_w: f64,
    /// Electrical energy used since the start, J.
    pub energy_j: f64,
    /// Contacts at this step.
    pub contacts: &'a [ContactSample],
}

/// How the pheromone field is stored in MCAP's `/colony/pheromone` grids.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum PheromoneEncoding {
    /// One `FLOAT32` per cell, the value itself (4 bytes per cell before compression).
    #[default]
    Float32,
    /// One `UINT8` per cell: the value divided by the field's maximum, times 255, rounded (1 byte
    /// per cell; the scale is lost, the shape is kept).
    Normalized8,
}

/// The kind of MCAP file: which schemas and encodings its messages use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum McapProfile {
    /// Foxglove's well-known protobuf schemas (and antnav's own): the richest view in
    /// Foxglove (scene entities, the pheromone as a float grid, wheel telemetry).
    #[default]
    Foxglove,
    /// ROS 2 messages in CDR with `ros2msg` schemas, as rosbag2 writes them: for `ros2 bag
    /// play`, RViz and ROS tools (see `Ros2Recorder`).
    Ros2,
}

impl McapProfile {
    /// The name flags use: `foxglove`, `ros2`.
    pub fn name(self) -> &'static str {
        match self {
            Self::Foxglove => "foxglove",
            Self::Ros2 => "ros2",
        }
    }
}

/// Options shared by the recorders.
#[derive(Debug, Clone, PartialEq)]
pub struct RecordOptions {
    /// Record the pheromone field at every n-th iteration (0, n, 2n, ...); 0 never records it.
    pub pheromone_every: usize,
    /// Rate at which robot samples (`/tf`, `/odom`, `/wheels/*`, `/power`, `/contacts`) are kept,
    /// Hz of simulated time. Samples arrive at the physics rate; this decimates them.
    pub robot_rate_hz: f64,
    /// Simulated-time spacing of planning iterations in MCAP, s (iteration k at `k * step`).
    pub iteration_step_s: f64,
    /// How MCAP stores the pheromone field.
    pub pheromone_encoding: PheromoneEncoding,
    /// zstd level for MCAP chunks (1..=19).
    pub zstd_level: u32,
    /// Which messages an MCAP file holds.
    pub mcap_profile: McapProfile,
}

impl Default for RecordOptions {
    fn default() -> Self {
        Self {
            pheromone_every: 5,
            robot_rate_hz: 50.0,
            iteration_step_s: 1e-3,
            pheromone_encoding: PheromoneEncoding::Float32,
            zstd_level: 3,
            mcap_profile: McapProfile::Foxglove,
        }
    }
}

impl RecordOptions {
    /// Checks every option, naming the first one out of range.
    pub fn validate(&self) -> Result<(), RecordError> {
        if !(self.robot_rate_hz.is_finite() && self.robot_rate_hz > 0.0) {
            return Err(RecordError::InvalidOption {
                parameter: "robot_rate_hz",
                value: self.robot_rate_hz.to_string(),
                reason: "must be finite and > 0",
            });
        }
        if !(self.iteration_step_s.is_finite() && self.iteration_step_s >= 1e-9) {
            return Err(RecordError::InvalidOption {
                parameter: "iteration_step_s",
                value: self.iteration_step_s.to_string(),
                reason: "must be finite and >= 1 ns",
            });
        }
        if !(1..=19).contains(&self.zstd_level) {
            return Err(RecordError::InvalidOption {
                parameter: "zstd_level",
                value: self.zstd_level.to_string(),
                reason: "must be in 1..=19",
            });
        }
        Ok(())
    }

    /// Whether iteration `iteration` should carry its pheromone field.
    pub fn wants_pheromone(&self, iteration: usize) -> bool {
        self.pheromone_every != 0 && iteration.is_multiple_of(self.pheromone_every)
    }
}

/// Receives everything a run produces, in the order it happens.
///
/// A run calls `meta`, `robot`, `map` (once per layer) and `start_goal` first, then
/// `colony_iteration` for each planning iteration, then `path`, `cmd_vel` and `robot_sample`
/// while driving, then `metrics` and `finish`. Methods may be skipped (a plan-only recording
/// has no robot samples). Implementations never change their inputs. Recorders are `Send`, so a
/// run (or a Ctrl-C handler that finishes the file) may hold one on another thread.
pub trait Recorder: Send {
    /// The command line, version, seed and attached files.
    fn meta(&mut self, meta: &RecordMeta) -> Result<(), RecordError>;
    /// The robot's shape (footprint, wheels).
    fn robot(&mut self, shape: &RobotShape) -> Result<(), RecordError>;
    /// A map layer.
    fn map(&mut self, layer: MapLayer, grid: &OccupancyGrid) -> Result<(), RecordError>;
    /// The start and goal poses in the world frame.
    fn start_goal(
        &mut self,
        start: Isometry2<f64>,
        goal: Isometry2<f64>,
    ) -> Result<(), RecordError>;
    /// One planning iteration of the colony.
    fn colony_iteration(&mut self, it: &ColonyIteration<'_>) -> Result<(), RecordError>;
    /// Whether [`Recorder::colony_iteration`] wants the pheromone field at `iteration`
    /// (every n-th, [`RecordOptions::pheromone_every`]). Copying the field is the caller's cost,
    /// so it asks first.
    fn wants_pheromone(&self, iteration: usize) -> bool;
    /// A path in the world frame at simulated time `time_s`.
    fn path(
        &mut self,
        kind: PathKind,
        time_s: f64,
        points_world_m: &[Point2<f64>],
    ) -> Result<(), RecordError>;
    /// A velocity command at simulated time `time_s`.
    fn cmd_vel(
        &mut self,
        time_s: f64,
        linear_mps: f64,
        angular_radps: f64,
    ) -> Result<(), RecordError>;
    /// One physics step's robot state (decimated to [`RecordOptions::robot_rate_hz`]).
    fn robot_sample(&mut self, s: &RobotSample<'_>) -> Result<(), RecordError>;
    /// The run's result (any JSON) at simulated time `time_s`.
    fn metrics(&mut self, time_s: f64, metrics: &serde_json::Value) -> Result<(), RecordError>;
    /// Writes the summary and index and renames the temporary file to its final name. Dropping a
    /// recorder without finishing it removes the temporary file.
    fn finish(self: Box<Self>) -> Result<(), RecordError>;
}
