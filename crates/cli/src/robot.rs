//! The robot a command uses: a URDF file with its motor sidecar, or the TurtleBot3 Burger of
//! `robots/` built into the binary, so commands work from any folder.

use std::path::Path;

use antnav_robot::{DiffDriveModel, Electronics, MotorConstants};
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

/// The robot at `path` (its motors from `<stem>.motors.toml` beside it), or the built-in Burger.
pub fn load_robot(path: Option<&Path>) -> Result<DiffDriveModel> {
    match path {
        Some(p) => Ok(antnav_robot::load_urdf_file(p)?),
        None => {
            let motor = MotorConstants::from_toml_str(
                BURGER_MOTORS,
                "robots/turtlebot3_burger.motors.toml (built in)",
            )?;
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
