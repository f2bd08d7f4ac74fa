//! The MCAP recorder: Foxglove's well-known protobuf schemas (and antnav's own, [`crate::schemas`])
//! in zstd chunks, with a summary, statistics and chunk/message indexes so readers can seek.

use std::path::Path;

use antnav_grid::{CellState, OccupancyGrid};
use foxglove::Encode;
use foxglove::messages::{
    ArrowPrimitive, Color, FrameTransform, FrameTransforms, Grid, LinePrimitive, Odometry,
    PackedElementField, Point3, Pose, PosesInFrame, Quaternion, SceneEntity, SceneUpdate,
    SpherePrimitive, Timestamp, Vector2, Vector3, line_primitive, packed_element_field,
};
use nalgebra::{Isometry2, Point2};

use crate::geometry::{
    Decimator, WheelAngles, contacts_due, normalized_u8, positive_max, quat_about_y, quat_from_yaw,
    world_from_odom,
};
use crate::mcap_file::{ChannelSpec, Clock, McapFile, TimeBase};
use crate::schemas::{
    CmdVel, ColonyStats, Contact, Contacts, RobotPower, RunMetrics, WheelState, numeric_leaves,
};
use crate::{
    ColonyIteration, MapLayer, PathKind, PheromoneEncoding, RecordError, RecordMeta, RecordOptions,
    Recorder, RobotSample, RobotShape,
};

/// The MCAP topics, their frames, and the time base of each.
pub mod topics {
    /// The map as read (`foxglove.Grid`, frame `map`, INT8 field `occupancy`: 0 free,
    /// 100 occupied, -1 unknown), stamped at 0.
    pub const MAP: &str = "/map";
    /// The inflated map (as [`MAP`]).
    pub const MAP_INFLATED: &str = "/map/inflated";
    /// `map -> odom -> base_link` and `base_link -> wheel_left_link / wheel_right_link`
    /// (`foxglove.FrameTransforms`), decimated.
    pub const TF: &str = "/tf";
    /// The planner's path (`foxglove.PosesInFrame`, frame `map`).
    pub const PLAN_PATH: &str = "/plan/path";
    /// The smoothed path (`foxglove.PosesInFrame`).
    pub const PLAN_SMOOTHED: &str = "/plan/smoothed";
    /// The executed path (`foxglove.PosesInFrame`).
    pub const EXECUTED_PATH: &str = "/executed/path";
    /// Robot footprint (frame-locked to `base_link`), start and goal markers, path line strips
    /// (`foxglove.SceneUpdate`).
    pub const SCENE: &str = "/scene";
    /// The colony's best path per iteration (`foxglove.PosesInFrame`), planning time base.
    pub const COLONY_BEST_PATH: &str = "/colony/best_path";
    /// The pheromone field every n-th iteration (`foxglove.Grid`, field `pheromone`), planning
    /// time base.
    pub const COLONY_PHEROMONE: &str = "/colony/pheromone";
    /// The colony's lengths per iteration (`colonystats.ColonyStats`), planning time base.
    pub const COLONY_STATS: &str = "/colony/stats";
    /// Velocity commands (`cmdvel.CmdVel`).
    pub const CMD_VEL: &str = "/cmd_vel";
    /// Odometry (`foxglove.Odometry`, frame `odom`, body `base_link`), decimated.
    pub const ODOM: &str = "/odom";
    /// Left wheel motor (`wheelstate.WheelState`), decimated.
    pub const WHEEL_LEFT: &str = "/wheels/left";
    /// Right wheel motor (`wheelstate.WheelState`), decimated.
    pub const WHEEL_RIGHT: &str = "/wheels/right";
    /// Total power, energy and speeds (`robotpower.RobotPower`), decimated.
    pub const POWER: &str = "/power";
    /// Contacts (`contacts.Contacts`), decimated while in contact, plus the first step of each
    /// contact and an empty message at its end.
    pub const CONTACTS: &str = "/contacts";
    /// The run's result (`runmetrics.RunMetrics`).
    pub const METRICS: &str = "/metrics";
}

/// Frame names used on `/tf` and in every message's `frame_id`.
pub(crate) mod frames {
    pub const MAP: &str = "map";
    pub const ODOM: &str = "odom";
    pub const BASE: &str = "base_link";
    pub const WHEEL_LEFT: &str = "wheel_left_link";
    pub const WHEEL_RIGHT: &str = "wheel_right_link";
}

#[derive(Clone, Copy, Debug, PartialEq)]
struct GridGeometry {
    width: usize,
    height: usize,
    resolution_m: f64,
    origin_x_m: f64,
    origin_y_m: f64,
    origin_yaw_rad: f64,
}

/// Writes a run to an MCAP file (see the crate docs for time stamps and rates).
pub struct McapRecorder {
    file: McapFile,
    options: RecordOptions,
    clock: Clock,
    geometry: Option<GridGeometry>,
    shape: Option<RobotShape>,
    decimator: Decimator,
    wheel_angles: WheelAngles,
    contacts_open: bool,
}

/// Creates an MCAP recorder of `options.mcap_profile` writing to `path` (under a temporary name until
/// [`Recorder::finish`]). Fails at once, before any run, when `path` is a directory, its directory
/// is missing or not writable, or an option is out of range.
pub fn mcap_recorder(
    path: &Path,
    options: &RecordOptions,
) -> Result<Box<dyn Recorder>, RecordError> {
    Ok(match options.mcap_profile {
        crate::McapProfile::Foxglove => Box::new(McapRecorder::create(path, options)?),
        crate::McapProfile::Ros2 => Box::new(crate::Ros2Recorder::create(path, options)?),
    })
}

impl McapRecorder {
    /// See [`mcap_recorder`].
    pub fn create(path: &Path, options: &RecordOptions) -> Result<Self, RecordError> {
        Ok(Self {
            file: McapFile::create(path, options, "")?,
            options: options.clone(),
            clock: Clock::new(options),
            geometry: None,
            shape: None,
            decimator: Decimator::new(options.robot_rate_hz),
            wheel_angles: WheelAngles::default(),
            contacts_open: false,
        })
    }

    /// The final path of the recording.
    pub fn path(&self) -> &Path {
        self.file.path()
    }

    /// Runs `f`, marking the recorder unusable if it fails (the file is then incomplete).
    fn guarded<T>(
        &mut self,
        f: impl FnOnce(&mut Self) -> Result<T, RecordError>,
    ) -> Result<T, RecordError> {
        let r = f(self);
        if r.is_err() {
            self.file.poisoned = true;
        }
        r
    }

    fn write<M: Encode>(
        &mut self,
        topic: &'static str,
        time_base: TimeBase,
        log_time_ns: u64,
        message: &M,
    ) -> Result<(), RecordError> {
        let channel_id = match self.file.channel(topic) {
            Some(id) => id,
            None => {
                let schema = M::get_schema().ok_or_else(|| RecordError::Encode {
                    path: self.file.path().to_path_buf(),
                    topic: topic.to_string(),
                    message: "message type has no schema".to_string(),
                })?;
                let encoding = M::get_message_encoding();
                let spec = ChannelSpec {
                    schema_name: &schema.name,
                    schema_encoding: &schema.encoding,
                    schema_data: &schema.data,
                    message_encoding: &encoding,
                };
                self.file.add_channel(topic, time_base, &spec, &[])?
            }
        };
        let mut buf = Vec::with_capacity(message.encoded_len().unwrap_or(256));
        message.encode(&mut buf).map_err(|e| RecordError::Encode {
            path: self.file.path().to_path_buf(),
            topic: topic.to_string(),
            message: e.to_string(),
        })?;
        self.file.write(topic, channel_id, log_time_ns, &buf)
    }

    /// Log time of planning iteration `iteration`.
    fn iteration_ns(&mut self, iteration: usize) -> u64 {
        self.clock.iteration_ns(iteration)
    }

    /// Log time of simulated time `time_s`; fixes the drive offset on first use.
    fn drive_ns(&mut self, time_s: f64) -> u64 {
        self.clock.drive_ns(time_s)
    }

    fn grid_message(
        &self,
        g: &GridGeometry,
        log_time_ns: u64,
        field: &str,
        kind: packed_element_field::NumericType,
        cell_bytes: u32,
        data: Vec<u8>,
    ) -> Grid {
        let q = quat_from_yaw(g.origin_yaw_rad);
        Grid {
            timestamp: Some(timestamp(log_time_ns)),
            frame_id: frames::MAP.to_string(),
            pose: Some(Pose {
                position: Some(Vector3 {
                    x: g.origin_x_m,
                    y: g.origin_y_m,
                    z: 0.0,
                }),
                orientation: Some(quaternion(q)),
            }),
            column_count: g.width as u32,
            cell_size: Some(Vector2 {
                x: g.resolution_m,
                y: g.resolution_m,
            }),
            row_stride: g.width as u32 * cell_bytes,
            cell_stride: cell_bytes,
            fields: vec![PackedElementField {
                name: field.to_string(),
                offset: 0,
                r#type: kind as i32,
            }],
            data: data.into(),
        }
    }

    fn scene(
        &mut self,
        log_time_ns: u64,
        time_base: TimeBase,
        entity: SceneEntity,
    ) -> Result<(), RecordError> {
        let update = SceneUpdate {
            deletions: Vec::new(),
            entities: vec![entity],
        };
        self.write(topics::SCENE, time_base, log_time_ns, &update)
    }

    fn do_meta(&mut self, meta: &RecordMeta) -> Result<(), RecordError> {
        self.file.meta(meta)
    }

    fn do_robot(&mut self, shape: &RobotShape) -> Result<(), RecordError> {
        check_finite(
            self.file.path(),
            "RobotShape::wheel_separation_m",
            shape.wheel_separation_m,
        )?;
        check_finite(
            self.file.path(),
            "RobotShape::wheel_radius_m",
            shape.wheel_radius_m,
        )?;
        self.shape = Some(shape.clone());
        let points = shape
            .footprint_robot_m
            .iter()
            .map(|p| Point3 {
                x: p.x,
                y: p.y,
                z: 0.0,
            })
            .collect();
        let outline = LinePrimitive {
            r#type: line_primitive::Type::LineLoop as i32,
            pose: Some(identity_pose()),
            thickness: 0.01,
            scale_invariant: false,
            points,
            color: Some(color(0.1, 0.4, 1.0, 1.0)),
            colors: Vec::new(),
            indices: Vec::new(),
        };
        let heading = ArrowPrimitive {
            pose: Some(identity_pose()),
            shaft_length: 0.6 * shape.wheel_separation_m.max(0.05),
            shaft_diameter: 0.01,
            head_length: 0.03,
            head_diameter: 0.03,
            color: Some(color(0.1, 0.4, 1.0, 1.0)),
        };
        let entity = SceneEntity {
            timestamp: Some(timestamp(0)),
            frame_id: frames::BASE.to_string(),
            id: "robot".to_string(),
            frame_locked: true,
            lines: vec![outline],
            arrows: vec![heading],
            ..SceneEntity::default()
        };
        self.scene(0, TimeBase::Static, entity)
    }

    fn do_map(&mut self, layer: MapLayer, grid: &OccupancyGrid) -> Result<(), RecordError> {
        let origin = grid.origin();
        let g = GridGeometry {
            width: grid.width(),
            height: grid.height(),
            resolution_m: grid.resolution_m(),
            origin_x_m: origin.x_m,
            origin_y_m: origin.y_m,
            origin_yaw_rad: origin.yaw_rad,
        };
        // The pheromone field has the planner's geometry: the inflated map when there is one.
        if layer == MapLayer::Inflated || self.geometry.is_none() {
            self.geometry = Some(g);
        }
        let data: Vec<u8> = grid
            .cells()
            .iter()
            .map(|c| match c {
                CellState::Free => 0u8,
                CellState::Occupied => 100u8,
                CellState::Unknown => (-1i8) as u8,
            })
            .collect();
        let msg = self.grid_message(
            &g,
            0,
            "occupancy",
            packed_element_field::NumericType::Int8,
            1,
            data,
        );
        let topic = match layer {
            MapLayer::Raw => topics::MAP,
            MapLayer::Inflated => topics::MAP_INFLATED,
        };
        self.write(topic, TimeBase::Static, 0, &msg)
    }

    fn do_start_goal(
        &mut self,
        start: Isometry2<f64>,
        goal: Isometry2<f64>,
    ) -> Result<(), RecordError> {
        for (id, pose, c) in [
            ("start", start, color(0.1, 0.8, 0.2, 1.0)),
            ("goal", goal, color(0.9, 0.2, 0.1, 1.0)),
        ] {
            let p = pose_from_isometry(&pose);
            let entity = SceneEntity {
                timestamp: Some(timestamp(0)),
                frame_id: frames::MAP.to_string(),
                id: id.to_string(),
                arrows: vec![ArrowPrimitive {
                    pose: Some(p),
                    shaft_length: 0.2,
                    shaft_diameter: 0.03,
                    head_length: 0.08,
                    head_diameter: 0.08,
                    color: Some(c),
                }],
                spheres: vec![SpherePrimitive {
                    pose: Some(p),
                    size: Some(Vector3 {
                        x: 0.1,
                        y: 0.1,
                        z: 0.1,
                    }),
                    color: Some(c),
                }],
                ..SceneEntity::default()
            };
            self.scene(0, TimeBase::Static, entity)?;
        }
        Ok(())
    }

    fn do_colony(&mut self, it: &ColonyIteration<'_>) -> Result<(), RecordError> {
        let t = self.iteration_ns(it.iteration);
        let stats = ColonyStats {
            timestamp: timestamp(t),
            iteration: it.iteration as u64,
            best_length_m: it.best_length_m.unwrap_or(f64::NAN),
            iteration_best_length_m: it.iteration_best_length_m.unwrap_or(f64::NAN),
            mean_length_m: it.mean_length_m.unwrap_or(f64::NAN),
        };
        self.write(topics::COLONY_STATS, TimeBase::Planning, t, &stats)?;
        if let Some(points) = it.best_path_world_m {
            let msg = poses_in_frame(t, points);
            self.write(topics::COLONY_BEST_PATH, TimeBase::Planning, t, &msg)?;
        }
        if let Some(field) = it.pheromone_per_cell
            && self.options.wants_pheromone(it.iteration)
        {
            let g = self.geometry.ok_or_else(|| RecordError::InvalidInput {
                path: self.file.path().to_path_buf(),
                parameter: "ColonyIteration::pheromone_per_cell",
                reason: "no map was recorded before, so the field has no geometry".to_string(),
            })?;
            if field.len() != g.width * g.height {
                return Err(RecordError::InvalidInput {
                    path: self.file.path().to_path_buf(),
                    parameter: "ColonyIteration::pheromone_per_cell",
                    reason: format!(
                        "{} values for a {} x {} map",
                        field.len(),
                        g.width,
                        g.height
                    ),
                });
            }
            let msg = match self.options.pheromone_encoding {
                PheromoneEncoding::Float32 => {
                    let data = field
                        .iter()
                        .flat_map(|v| (*v as f32).to_le_bytes())
                        .collect();
                    self.grid_message(
                        &g,
                        t,
                        "pheromone",
                        packed_element_field::NumericType::Float32,
                        4,
                        data,
                    )
                }
                PheromoneEncoding::Normalized8 => {
                    let max = positive_max(field).unwrap_or(1.0);
                    let data = field.iter().map(|v| normalized_u8(*v, max)).collect();
                    self.grid_message(
                        &g,
                        t,
                        "pheromone",
                        packed_element_field::NumericType::Uint8,
                        1,
                        data,
                    )
                }
            };
            self.write(topics::COLONY_PHEROMONE, TimeBase::Planning, t, &msg)?;
        }
        Ok(())
    }

    fn do_path(
        &mut self,
        kind: PathKind,
        time_s: f64,
        points: &[Point2<f64>],
    ) -> Result<(), RecordError> {
        let t = self.drive_ns(time_s);
        let (topic, id, c) = match kind {
            PathKind::Planned => (topics::PLAN_PATH, "path/planned", color(1.0, 0.6, 0.0, 1.0)),
            PathKind::Smoothed => (
                topics::PLAN_SMOOTHED,
                "path/smoothed",
                color(0.0, 0.8, 0.8, 1.0),
            ),
            PathKind::Executed => (
                topics::EXECUTED_PATH,
                "path/executed",
                color(0.6, 0.1, 0.9, 1.0),
            ),
        };
        self.write(topic, TimeBase::Drive, t, &poses_in_frame(t, points))?;
        let line = LinePrimitive {
            r#type: line_primitive::Type::LineStrip as i32,
            pose: Some(identity_pose()),
            thickness: 0.02,
            scale_invariant: false,
            points: points
                .iter()
                .map(|p| Point3 {
                    x: p.x,
                    y: p.y,
                    z: 0.01,
                })
                .collect(),
            color: Some(c),
            colors: Vec::new(),
            indices: Vec::new(),
        };
        let entity = SceneEntity {
            timestamp: Some(timestamp(t)),
            frame_id: frames::MAP.to_string(),
            id: id.to_string(),
            lines: vec![line],
            ..SceneEntity::default()
        };
        self.scene(t, TimeBase::Drive, entity)
    }

    fn do_cmd_vel(
        &mut self,
        time_s: f64,
        linear_mps: f64,
        angular_radps: f64,
    ) -> Result<(), RecordError> {
        let t = self.drive_ns(time_s);
        let msg = CmdVel {
            timestamp: timestamp(t),
            time_s,
            linear_mps,
            angular_radps,
        };
        self.write(topics::CMD_VEL, TimeBase::Drive, t, &msg)
    }

    fn do_robot_sample(&mut self, s: &RobotSample<'_>) -> Result<(), RecordError> {
        let angles = self.wheel_angles.update(s);
        let kept = self.decimator.keep(s.time_s);
        let in_contact = !s.contacts.is_empty();
        let contacts_due = contacts_due(kept, in_contact, self.contacts_open);
        if !kept && !contacts_due {
            return Ok(());
        }
        let t = self.drive_ns(s.time_s);
        let stamp = timestamp(t);
        if kept {
            let world_odom = world_from_odom(s);
            let mut transforms = vec![
                frame_transform(stamp, frames::MAP, frames::ODOM, &world_odom),
                frame_transform(stamp, frames::ODOM, frames::BASE, &s.odom_from_robot),
            ];
            if let Some(shape) = &self.shape {
                let half = 0.5 * shape.wheel_separation_m;
                for (frame, y, angle) in [
                    (frames::WHEEL_LEFT, half, angles[0]),
                    (frames::WHEEL_RIGHT, -half, angles[1]),
                ] {
                    transforms.push(FrameTransform {
                        timestamp: Some(stamp),
                        parent_frame_id: frames::BASE.to_string(),
                        child_frame_id: frame.to_string(),
                        translation: Some(Vector3 {
                            x: 0.0,
                            y,
                            z: shape.wheel_radius_m,
                        }),
                        rotation: Some(quaternion(quat_about_y(angle))),
                    });
                }
            }
            self.write(
                topics::TF,
                TimeBase::Drive,
                t,
                &FrameTransforms { transforms },
            )?;
            let odom = Odometry {
                timestamp: Some(stamp),
                frame_id: frames::ODOM.to_string(),
                body_frame_id: frames::BASE.to_string(),
                pose: Some(pose_from_isometry(&s.odom_from_robot)),
                linear_velocity: Some(Vector3 {
                    x: s.linear_mps,
                    y: 0.0,
                    z: 0.0,
                }),
                angular_velocity: Some(Vector3 {
                    x: 0.0,
                    y: 0.0,
                    z: s.angular_radps,
                }),
                pose_covariance: Vec::new(),
                velocity_covariance: Vec::new(),
                metadata: Vec::new(),
            };
            self.write(topics::ODOM, TimeBase::Drive, t, &odom)?;
            for (topic, w) in [
                (topics::WHEEL_LEFT, &s.wheels[0]),
                (topics::WHEEL_RIGHT, &s.wheels[1]),
            ] {
                let msg = WheelState {
                    timestamp: stamp,
                    time_s: s.time_s,
                    speed_radps: w.speed_radps,
                    torque_nm: w.torque_nm,
                    current_a: w.current_a,
                    voltage_v: w.voltage_v,
                    power_w: w.power_w,
                };
                self.write(topic, TimeBase::Drive, t, &msg)?;
            }
            let power = RobotPower {
                timestamp: stamp,
                time_s: s.time_s,
                power_w: s.power_w,
                energy_j: s.energy_j,
                linear_mps: s.linear_mps,
                angular_radps: s.angular_radps,
            };
            self.write(topics::POWER, TimeBase::Drive, t, &power)?;
        }
        if contacts_due {
            let msg = Contacts {
                timestamp: stamp,
                time_s: s.time_s,
                count: s.contacts.len() as u32,
                contacts: s
                    .contacts
                    .iter()
                    .map(|c| Contact {
                        x_m: c.point_world_m.x,
                        y_m: c.point_world_m.y,
                        normal_x: c.normal_world.x,
                        normal_y: c.normal_world.y,
                        depth_m: c.depth_m,
                        obstacle: c.obstacle.clone(),
                    })
                    .collect(),
            };
            self.write(topics::CONTACTS, TimeBase::Drive, t, &msg)?;
            self.contacts_open = in_contact;
        }
        Ok(())
    }

    fn do_metrics(&mut self, time_s: f64, metrics: &serde_json::Value) -> Result<(), RecordError> {
        let t = self.drive_ns(time_s);
        let msg = RunMetrics {
            timestamp: timestamp(t),
            time_s,
            json: metrics.to_string(),
            values: numeric_leaves(metrics),
        };
        self.write(topics::METRICS, TimeBase::Drive, t, &msg)
    }

    fn do_finish(&mut self) -> Result<(), RecordError> {
        let time = self.clock.metadata(&self.options);
        self.file.finish(time)
    }
}

impl Recorder for McapRecorder {
    fn meta(&mut self, meta: &RecordMeta) -> Result<(), RecordError> {
        self.guarded(|s| s.do_meta(meta))
    }

    fn robot(&mut self, shape: &RobotShape) -> Result<(), RecordError> {
        self.guarded(|s| s.do_robot(shape))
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
        self.do_finish()
    }
}

fn check_finite(path: &Path, parameter: &'static str, value: f64) -> Result<(), RecordError> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(RecordError::InvalidInput {
            path: path.to_path_buf(),
            parameter,
            reason: format!("{value} is not a finite length >= 0"),
        })
    }
}

fn timestamp(ns: u64) -> Timestamp {
    // u32 seconds cover 136 years of simulated time; saturate beyond.
    let sec = u32::try_from(ns / 1_000_000_000).unwrap_or(u32::MAX);
    Timestamp::new(sec, (ns % 1_000_000_000) as u32)
}

fn color(r: f64, g: f64, b: f64, a: f64) -> Color {
    Color { r, g, b, a }
}

fn quaternion(q: [f64; 4]) -> Quaternion {
    Quaternion {
        x: q[0],
        y: q[1],
        z: q[2],
        w: q[3],
    }
}

fn identity_pose() -> Pose {
    Pose {
        position: Some(Vector3 {
            x: 0.0,
            y: 0.0,
            z: 0.0,
        }),
        orientation: Some(quaternion([0.0, 0.0, 0.0, 1.0])),
    }
}

fn pose_from_isometry(iso: &Isometry2<f64>) -> Pose {
    Pose {
        position: Some(Vector3 {
            x: iso.translation.x,
            y: iso.translation.y,
            z: 0.0,
        }),
        orientation: Some(quaternion(quat_from_yaw(iso.rotation.angle()))),
    }
}

fn frame_transform(
    stamp: Timestamp,
    parent: &str,
    child: &str,
    parent_from_child: &Isometry2<f64>,
) -> FrameTransform {
    FrameTransform {
        timestamp: Some(stamp),
        parent_frame_id: parent.to_string(),
        child_frame_id: child.to_string(),
        translation: Some(Vector3 {
            x: parent_from_child.translation.x,
            y: parent_from_child.translation.y,
            z: 0.0,
        }),
        rotation: Some(quaternion(quat_from_yaw(
            parent_from_child.rotation.angle(),
        ))),
    }
}

/// Poses along `points`, each facing the next point (the last one keeps the previous heading).
fn poses_in_frame(log_time_ns: u64, points: &[Point2<f64>]) -> PosesInFrame {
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
            Pose {
                position: Some(Vector3 {
                    x: p.x,
                    y: p.y,
                    z: 0.0,
                }),
                orientation: Some(quaternion(quat_from_yaw(yaw))),
            }
        })
        .collect();
    PosesInFrame {
        timestamp: Some(timestamp(log_time_ns)),
        frame_id: frames::MAP.to_string(),
        poses,
    }
}
