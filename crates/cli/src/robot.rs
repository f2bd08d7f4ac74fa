//! The robot a command uses: a URDF file with its motor sidecar, or the TurtleBot3 Burger of
//! `robots/` built into the binary, so commands work from any folder.

use std::path::{Path, PathBuf};

use antnav_robot::{DiffDriveModel, Electronics, MotorConstants, Motors};
use antnav_scenario::{AccelLimits, Calibrations, EnergyScope, calibrate_robot};
use antnav_sim::SimConfig;
use anyhow::{Context, Result};

/// The Burger URDF of `robots/`, built in.
const BURGER_URDF: &str = include_str!("../../../robots/turtlebot3_burger.urdf");
/// Its motor sidecar, built in.
const BURGER_MOTORS: &str = include_str!("../../../robots/turtlebot3_burger.motors.toml");

/// The built-in robot's files: name, media type, text.
pub fn built_in_files() -> [(&'static str, &'static str, &'static str); 2] {
    [
        (
            "robots/turtlebot3_burger.urdf (built in)",
            "application/xml",
            BURGER_URDF,
        ),
        (
            "robots/turtlebot3_burger.motors.toml (built in)",
            "application/toml",
            BURGER_MOTORS,
        ),
    ]
}

/// The robot flags of `plan`, `run` and `drive`.
#[derive(Debug, Clone, Default, clap::Args)]
pub struct RobotArgs {
    /// Robot URDF (a differential drive; ROBOTIS's TurtleBot3 files load as they are). Its
    /// motors come from `<stem>.motors.toml` beside it unless --motors names them. Default: the
    /// TurtleBot3 Burger of robots/, built in.
    #[arg(long, value_name = "FILE.urdf")]
    pub robot: Option<PathBuf>,
    /// The wheel servos' constants: a preset (`xl430-w250`: Burger; `xm430-w210`: Waffle,
    /// Waffle Pi) or a motor file in the sidecar's format (see docs/robots.md). Default: the
    /// sidecar beside the URDF.
    #[arg(long, value_name = "PRESET|FILE")]
    pub motors: Option<String>,
}

impl RobotArgs {
    /// The robot these flags name.
    pub fn load(&self) -> Result<DiffDriveModel> {
        load_robot(self.robot.as_deref(), self.motors.as_deref())
    }

    /// The files that describe the robot, for a recording's attachments: `(name, media type,
    /// bytes)`; the built-in Burger's text when no URDF was given.
    pub fn files(&self) -> Result<Vec<(String, &'static str, Vec<u8>)>> {
        let read = |p: &Path| std::fs::read(p).with_context(|| format!("reading {}", p.display()));
        let mut out = Vec::new();
        match &self.robot {
            Some(urdf) => out.push((urdf.display().to_string(), "application/xml", read(urdf)?)),
            None => out.push((
                built_in_files()[0].0.to_string(),
                built_in_files()[0].1,
                BURGER_URDF.as_bytes().to_vec(),
            )),
        }
        match (self.motors.as_deref().map(Motors::named), &self.robot) {
            (Some(Motors::Preset(name)), _) => {
                if let Some(c) = MotorConstants::preset(name) {
                    out.push((
                        format!("motors preset {name} (built in)"),
                        "application/toml",
                        c.to_sidecar_toml().into_bytes(),
                    ));
                }
            }
            (Some(Motors::File(p)), _) => {
                out.push((p.display().to_string(), "application/toml", read(p)?));
            }
            (_, Some(urdf)) => {
                let sidecar = antnav_robot::motor_sidecar_path(urdf);
                out.push((
                    sidecar.display().to_string(),
                    "application/toml",
                    read(&sidecar)?,
                ));
            }
            (_, None) => out.push((
                built_in_files()[1].0.to_string(),
                built_in_files()[1].1,
                BURGER_MOTORS.as_bytes().to_vec(),
            )),
        }
        Ok(out)
    }
}

/// The robot at `path` (its motors from `motors`, else from `<stem>.motors.toml` beside it),
/// or the built-in Burger (with `motors` instead of its own when given).
pub fn load_robot(path: Option<&Path>, motors: Option<&str>) -> Result<DiffDriveModel> {
    match (path, motors) {
        (Some(p), None) => Ok(antnav_robot::load_robot(p, Motors::Sidecar)?),
        (Some(p), Some(m)) => Ok(antnav_robot::load_robot(p, Motors::named(m))?),
        (None, motors) => {
            let mut motor = MotorConstants::from_toml_str(
                BURGER_MOTORS,
                "robots/turtlebot3_burger.motors.toml (built in)",
            )?;
            if let Some(m) = motors {
                motor = match Motors::named(m) {
                    Motors::Preset(name) => MotorConstants::preset(name).unwrap_or(motor),
                    Motors::File(p) => antnav_robot::load_motor_constants(p)?,
                    Motors::Sidecar => motor,
                };
            }
            let mut model = DiffDriveModel::from_urdf_str(
                BURGER_URDF,
                "robots/turtlebot3_burger.urdf (built in)",
                motor,
            )?;
            model.electronics = Electronics::from_toml_str(
                BURGER_MOTORS,
                "robots/turtlebot3_burger.motors.toml (built in)",
            )?;
            Ok(model)
        }
    }
}

/// The default energy basis's constants for `robot`, calibrated at the speeds `antnav run`
/// drives it with by default.
pub fn default_energy_constants(
    robot: &DiffDriveModel,
) -> Result<antnav_metrics::RobotEnergyConstants> {
    let calibrated = calibrate_robot(
        robot,
        &SimConfig::default(),
        &AccelLimits::default(),
        &Calibrations::default(),
    )
    .with_context(|| format!("calibrating {}", robot.name))?;
    Ok(calibrated.calibration.constants(EnergyScope::default()))
}
