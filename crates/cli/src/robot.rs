//! The robot a command uses: a URDF file with its motor sidecar, or the TurtleBot3 Burger of
//! `robots/` built into the binary, so commands work from any folder.

use std::path::Path;

use antnav_robot::{DiffDriveModel, Electronics, MotorConstants};
use antnav_scenario::{EnergyBasis, EnergyCalibration, RunSpec, calibrate_for_run};
use antnav_world::{Bounds, World};
use anyhow::{Context, Result};
use nalgebra::Point2;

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

/// The energy calibration of `robot` at the speeds `antnav run` drives it with by default.
pub fn default_calibration(robot: &DiffDriveModel) -> Result<EnergyCalibration> {
    let floor = World {
        name: "calibration".into(),
        bounds: Bounds {
            min_m: Point2::new(0.0, 0.0),
            max_m: Point2::new(1.0, 1.0),
        },
        resolution_m: antnav_world::DEFAULT_RESOLUTION_M,
        obstacles: Vec::new(),
    };
    let spec = RunSpec::new(floor, robot.clone(), [0.5, 0.5], [0.5, 0.5], "astar");
    let (_, _, calibration) =
        calibrate_for_run(&spec).with_context(|| format!("calibrating {}", robot.name))?;
    Ok(calibration)
}

/// The default energy basis's constants for `robot`.
pub fn default_energy_constants(
    robot: &DiffDriveModel,
) -> Result<antnav_metrics::RobotEnergyConstants> {
    Ok(default_calibration(robot)?.constants(EnergyBasis::default()))
}
