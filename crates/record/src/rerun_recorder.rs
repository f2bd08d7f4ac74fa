//! The Rerun recorder: the same content as the MCAP file as Rerun entities and scalar series, on
//! a `sim_time` timeline (simulated seconds) and an `iteration` timeline (planning iterations),
//! with a blueprint embedded in the file so the viewer opens on a useful layout.
//!
//! Entities: `world/map`, `world/map_inflated` (grid maps), `world/start`, `world/goal`,
//! `world/robot` (transform) with `world/robot/footprint`, `world/plan/{planned,smoothed}`,
//! `world/executed`, `world/contacts`, `world/colony/{best_path,pheromone}` (iteration timeline),
//! `plots/...` scalar series, `colony/...` lengths per iteration, `run/meta` and `run/metrics`.
//!
//! Rerun stamps every row and chunk with an id that includes the wall clock, and gives each
//! recording a random id, so `.rrd` files of the same run are not byte-identical (the MCAP files
//! are). No timeline or property carries the wall clock: the `log_time` timeline is switched off
//! and the recording's start time is the epoch.

use std::path::{Path, PathBuf};

use antnav_grid::{CellState, OccupancyGrid};
use nalgebra::{Isometry2, Point2};
use rerun::blueprint::{
    Blueprint, Horizontal, Spatial3DView, TextDocumentView, TimeSeriesView, Vertical,
};

use crate::geometry::{Decimator, contacts_due, normalized_u8, positive_max};
use crate::output::TempOutput;
use crate::{
    ColonyIteration, MapLayer, PathKind, RecordError, RecordMeta, RecordOptions, Recorder,
    RobotSample, RobotShape,
};

const SIM_TIME: &str = "sim_time";
const ITERATION: &str = "iteration";

/// Writes a run to a Rerun `.rrd` file (under a temporary name until [`Recorder::finish`]).
pub struct RerunRecorder {
    rec: Option<rerun::RecordingStream>,
    output: Option<TempOutput>,
    path: PathBuf,
    options: RecordOptions,
    geometry: Option<(usize, usize, f64, [f64; 3])>,
    decimator: Decimator,
    contacts_open: bool,
    poisoned: bool,
}

/// Creates a Rerun recorder writing to `path`. Fails at once, before any run, when `path` is a
/// directory, its directory is missing or not writable, or an option is out of range.
pub fn rerun_recorder(
    path: &Path,
    options: &RecordOptions,
) -> Result<Box<dyn Recorder>, RecordError> {
    Ok(Box::new(RerunRecorder::create(path, options)?))
}

/// The layout the viewer opens with: the world in 3D beside the plots and the colony's lengths.
pub fn blueprint() -> Blueprint {
    Blueprint::new(Horizontal::new([
        Spatial3DView::new("World").with_origin("world").into(),
        Vertical::new([
            TimeSeriesView::new("Speed and yaw rate")
                .with_contents(["plots/speed_mps", "plots/yaw_rate_radps", "plots/cmd/**"])
                .into(),
            TimeSeriesView::new("Wheel power and energy")
                .with_contents(["plots/wheel_power_w/**", "plots/power_w", "plots/energy_j"])
                .into(),
            TimeSeriesView::new("Colony lengths per iteration")
                .with_origin("colony")
                .into(),
            TextDocumentView::new("Run").with_origin("run").into(),
        ])
        .into(),
    ]))
}

impl RerunRecorder {
    /// See [`rerun_recorder`].
    pub fn create(path: &Path, options: &RecordOptions) -> Result<Self, RecordError> {
        options.validate()?;
        let (output, file) = TempOutput::create(path)?;
        drop(file);
        let name = path.file_stem().map_or_else(
            || "antnav".to_string(),
            |s| s.to_string_lossy().into_owned(),
        );
        // Recording properties carry simulated time only: the start is the epoch, not now.
        let rec = rerun::RecordingStreamBuilder::new("antnav")
            .recording_name(name)
            .recording_started(rerun::datatypes::TimeInt(0))
            .with_blueprint(blueprint())
            .save(output.temp_path())
            .map_err(|e| RecordError::Rerun {
                path: path.to_path_buf(),
                message: e.to_string(),
            })?;
        rec.set_log_time_enabled(false);
        Ok(Self {
            rec: Some(rec),
            output: Some(output),
            path: path.to_path_buf(),
            options: options.clone(),
            geometry: None,
            decimator: Decimator::new(options.robot_rate_hz),
            contacts_open: false,
            poisoned: false,
        })
    }

    fn err(&self, e: impl std::fmt::Display) -> RecordError {
        RecordError::Rerun {
            path: self.path.clone(),
            message: e.to_string(),
        }
    }

    fn rec(&self) -> Result<&rerun::RecordingStream, RecordError> {
        match (&self.rec, self.poisoned) {
            (Some(rec), false) => Ok(rec),
            _ => Err(RecordError::Poisoned {
                path: self.path.clone(),
            }),
        }
    }

    fn guarded(
        &mut self,
        f: impl FnOnce(&mut Self) -> Result<(), RecordError>,
    ) -> Result<(), RecordError> {
        let r = f(self);
        if r.is_err() {
            self.poisoned = true;
        }
        r
    }

    fn log(&self, entity: &str, what: &impl rerun::AsComponents) -> Result<(), RecordError> {
        self.rec()?.log(entity, what).map_err(|e| self.err(e))
    }

    fn log_static(&self, entity: &str, what: &impl rerun::AsComponents) -> Result<(), RecordError> {
        self.rec()?
            .log_static(entity, what)
            .map_err(|e| self.err(e))
    }

    fn at_sim_time(&self, time_s: f64) -> Result<(), RecordError> {
        let rec = self.rec()?;
        rec.reset_time();
        rec.set_duration_secs(SIM_TIME, time_s);
        Ok(())
    }

    fn at_iteration(&self, iteration: usize) -> Result<(), RecordError> {
        let rec = self.rec()?;
        rec.reset_time();
        rec.set_time_sequence(ITERATION, i64::try_from(iteration).unwrap_or(i64::MAX));
        Ok(())
    }

    fn scalar(&self, entity: &str, value: f64) -> Result<(), RecordError> {
        self.log(entity, &rerun::Scalars::single(value))
    }

    fn strip(points: &[Point2<f64>], z: f64) -> Vec<[f32; 3]> {
        points
            .iter()
            .map(|p| [p.x as f32, p.y as f32, z as f32])
            .collect()
    }

    fn grid_map(
        &self,
        data: Vec<u8>,
        width: usize,
        height: usize,
        resolution_m: f64,
        origin: [f64; 3],
    ) -> rerun::GridMap {
        let format = rerun::components::ImageFormat::from_color_model(
            [width as u32, height as u32],
            rerun::ColorModel::L,
            rerun::ChannelDatatype::U8,
        );
        rerun::GridMap::new(data, format, resolution_m as f32)
            .with_translation([origin[0] as f32, origin[1] as f32, 0.0])
            .with_rotation_axis_angle(rerun::RotationAxisAngle::new(
                [0.0, 0.0, 1.0],
                rerun::Angle::from_radians(origin[2] as f32),
            ))
    }

    fn do_meta(&mut self, meta: &RecordMeta) -> Result<(), RecordError> {
        let mut text = String::from("# antnav run\n\n");
        text.push_str(&format!("- antnav {}\n", meta.antnav_version));
        text.push_str(&format!("- command line: `{}`\n", meta.command_line));
        match meta.seed {
            Some(s) => text.push_str(&format!("- seed: {s}\n")),
            None => text.push_str("- seed: none\n"),
        }
        for a in &meta.attachments {
            text.push_str(&format!(
                "- attached: {} ({}, {} bytes)\n",
                a.name,
                a.media_type,
                a.data.len()
            ));
        }
        self.log_static("run/meta", &rerun::TextDocument::from_markdown(text))?;
        for a in &meta.attachments {
            if a.media_type.starts_with("text/")
                || a.media_type.ends_with("xml")
                || a.media_type.ends_with("toml")
            {
                let body = String::from_utf8_lossy(&a.data).into_owned();
                let entity = format!("run/files/{}", sanitize(&a.name));
                self.log_static(&entity, &rerun::TextDocument::new(body))?;
            }
        }
        Ok(())
    }

    fn do_robot(&mut self, shape: &RobotShape) -> Result<(), RecordError> {
        let mut outline = Self::strip(&shape.footprint_robot_m, 0.02);
        if let Some(first) = outline.first().copied() {
            outline.push(first);
        }
        self.log_static(
            "world/robot/footprint",
            &rerun::LineStrips3D::new([outline])
                .with_colors([rerun::Color::from_rgb(25, 100, 255)]),
        )?;
        let len = (0.6 * shape.wheel_separation_m).max(0.05) as f32;
        self.log_static(
            "world/robot/heading",
            &rerun::Arrows3D::from_vectors([[len, 0.0, 0.0]])
                .with_colors([rerun::Color::from_rgb(25, 100, 255)]),
        )
    }

    fn do_map(&mut self, layer: MapLayer, grid: &OccupancyGrid) -> Result<(), RecordError> {
        let o = grid.origin();
        let origin = [o.x_m, o.y_m, o.yaw_rad];
        if layer == MapLayer::Inflated || self.geometry.is_none() {
            self.geometry = Some((grid.width(), grid.height(), grid.resolution_m(), origin));
        }
        let data = grid
            .cells()
            .iter()
            .map(|c| match c {
                CellState::Free => 0u8,
                CellState::Occupied => 100u8,
                CellState::Unknown => 255u8,
            })
            .collect();
        let (entity, opacity, order) = match layer {
            MapLayer::Raw => ("world/map", 1.0, 0.0),
            MapLayer::Inflated => ("world/map_inflated", 0.4, 1.0),
        };
        let map = self
            .grid_map(
                data,
                grid.width(),
                grid.height(),
                grid.resolution_m(),
                origin,
            )
            .with_colormap(rerun::components::Colormap::RvizMap)
            .with_opacity(opacity)
            .with_draw_order(order);
        self.log_static(entity, &map)
    }

    fn do_start_goal(
        &mut self,
        start: Isometry2<f64>,
        goal: Isometry2<f64>,
    ) -> Result<(), RecordError> {
        for (entity, pose, c) in [
            ("world/start", start, rerun::Color::from_rgb(25, 200, 50)),
            ("world/goal", goal, rerun::Color::from_rgb(230, 50, 25)),
        ] {
            let p = [pose.translation.x as f32, pose.translation.y as f32, 0.05];
            let yaw = pose.rotation.angle();
            self.log_static(
                entity,
                &rerun::Points3D::new([p])
                    .with_radii([0.05])
                    .with_colors([c]),
            )?;
            self.log_static(
                &format!("{entity}/heading"),
                &rerun::Arrows3D::from_vectors([[
                    0.25 * yaw.cos() as f32,
                    0.25 * yaw.sin() as f32,
                    0.0,
                ]])
                .with_origins([p])
                .with_colors([c]),
            )?;
        }
        Ok(())
    }

    fn do_colony(&mut self, it: &ColonyIteration<'_>) -> Result<(), RecordError> {
        self.at_iteration(it.iteration)?;
        for (entity, v) in [
            ("colony/best_length_m", it.best_length_m),
            ("colony/iteration_best_length_m", it.iteration_best_length_m),
            ("colony/mean_length_m", it.mean_length_m),
        ] {
            if let Some(v) = v {
                self.scalar(entity, v)?;
            }
        }
        if let Some(points) = it.best_path_world_m {
            self.log(
                "world/colony/best_path",
                &rerun::LineStrips3D::new([Self::strip(points, 0.03)])
                    .with_colors([rerun::Color::from_rgb(255, 220, 0)]),
            )?;
        }
        if let Some(field) = it.pheromone_per_cell
            && self.options.wants_pheromone(it.iteration)
        {
            let (w, h, res, origin) = self.geometry.ok_or_else(|| RecordError::InvalidInput {
                path: self.path.clone(),
                parameter: "ColonyIteration::pheromone_per_cell",
                reason: "no map was recorded before, so the field has no geometry".to_string(),
            })?;
            if field.len() != w * h {
                return Err(RecordError::InvalidInput {
                    path: self.path.clone(),
                    parameter: "ColonyIteration::pheromone_per_cell",
                    reason: format!("{} values for a {w} x {h} map", field.len()),
                });
            }
            let max = positive_max(field).unwrap_or(1.0);
            let data = field.iter().map(|v| normalized_u8(*v, max)).collect();
            let map = self
                .grid_map(data, w, h, res, origin)
                .with_colormap(rerun::components::Colormap::Viridis)
                .with_opacity(0.7)
                .with_draw_order(2.0);
            self.log("world/colony/pheromone", &map)?;
            self.scalar("colony/pheromone_max", max)?;
        }
        Ok(())
    }

    fn do_path(
        &mut self,
        kind: PathKind,
        time_s: f64,
        points: &[Point2<f64>],
    ) -> Result<(), RecordError> {
        self.at_sim_time(time_s)?;
        let (entity, c) = match kind {
            PathKind::Planned => ("world/plan/planned", rerun::Color::from_rgb(255, 150, 0)),
            PathKind::Smoothed => ("world/plan/smoothed", rerun::Color::from_rgb(0, 200, 200)),
            PathKind::Executed => ("world/executed", rerun::Color::from_rgb(150, 25, 230)),
        };
        self.log(
            entity,
            &rerun::LineStrips3D::new([Self::strip(points, 0.01)])
                .with_colors([c])
                .with_radii([0.01]),
        )
    }

    fn do_cmd_vel(
        &mut self,
        time_s: f64,
        linear_mps: f64,
        angular_radps: f64,
    ) -> Result<(), RecordError> {
        self.at_sim_time(time_s)?;
        self.scalar("plots/cmd/linear_mps", linear_mps)?;
        self.scalar("plots/cmd/angular_radps", angular_radps)
    }

    fn do_robot_sample(&mut self, s: &RobotSample<'_>) -> Result<(), RecordError> {
        let kept = self.decimator.keep(s.time_s);
        let in_contact = !s.contacts.is_empty();
        let contacts_due = contacts_due(kept, in_contact, self.contacts_open);
        if !kept && !contacts_due {
            return Ok(());
        }
        self.at_sim_time(s.time_s)?;
        if kept {
            let p = s.world_from_robot.translation;
            let yaw = s.world_from_robot.rotation.angle() as f32;
            self.log(
                "world/robot",
                &rerun::Transform3D::from_translation_rotation(
                    [p.x as f32, p.y as f32, 0.0],
                    rerun::RotationAxisAngle::new([0.0, 0.0, 1.0], rerun::Angle::from_radians(yaw)),
                ),
            )?;
            self.scalar("plots/speed_mps", s.linear_mps)?;
            self.scalar("plots/yaw_rate_radps", s.angular_radps)?;
            self.scalar("plots/wheel_power_w/left", s.wheels[0].power_w)?;
            self.scalar("plots/wheel_power_w/right", s.wheels[1].power_w)?;
            self.scalar("plots/wheel_speed_radps/left", s.wheels[0].speed_radps)?;
            self.scalar("plots/wheel_speed_radps/right", s.wheels[1].speed_radps)?;
            self.scalar("plots/power_w", s.power_w)?;
            self.scalar("plots/energy_j", s.energy_j)?;
        }
        if contacts_due {
            let points: Vec<[f32; 3]> = s
                .contacts
                .iter()
                .map(|c| [c.point_world_m.x as f32, c.point_world_m.y as f32, 0.05])
                .collect();
            self.log(
                "world/contacts",
                &rerun::Points3D::new(points)
                    .with_radii([0.03])
                    .with_colors([rerun::Color::from_rgb(255, 0, 0)]),
            )?;
            self.contacts_open = in_contact;
        }
        Ok(())
    }

    fn do_metrics(&mut self, time_s: f64, metrics: &serde_json::Value) -> Result<(), RecordError> {
        self.at_sim_time(time_s)?;
        let pretty = serde_json::to_string_pretty(metrics).map_err(|e| self.err(e))?;
        self.log(
            "run/metrics",
            &rerun::TextDocument::from_markdown(format!("# Result\n\n```json\n{pretty}\n```\n")),
        )
    }
}

/// An entity path part from a file name.
fn sanitize(name: &str) -> String {
    name.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect()
}

impl Recorder for RerunRecorder {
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
        if self.poisoned {
            return Err(RecordError::Poisoned {
                path: self.path.clone(),
            });
        }
        let rec = self.rec.take().ok_or_else(|| RecordError::Poisoned {
            path: self.path.clone(),
        })?;
        rec.flush_blocking().map_err(|e| self.err(e))?;
        // Dropping the file sink writes the footer and joins its writer thread.
        rec.disconnect();
        drop(rec);
        match self.output.take() {
            Some(out) => out.commit(),
            None => Err(RecordError::Poisoned {
                path: self.path.clone(),
            }),
        }
    }
}

impl Drop for RerunRecorder {
    fn drop(&mut self) {
        // Unfinished: close the sink before the temporary file is removed.
        if let Some(rec) = self.rec.take() {
            rec.disconnect();
        }
    }
}
