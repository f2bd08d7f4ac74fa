//! File loading: a URDF and its motor sidecar (`<stem>.motors.toml` next to it).

use std::path::{Path, PathBuf};

use crate::{DiffDriveModel, Electronics, MotorConstants, RobotError};

/// The motor sidecar that belongs to a URDF: `robots/x.urdf` → `robots/x.motors.toml`.
pub fn motor_sidecar_path(urdf_path: &Path) -> PathBuf {
    let stem = urdf_path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    urdf_path.with_file_name(format!("{stem}.motors.toml"))
}

/// Reads a motor sidecar file.
pub fn load_motor_constants(path: &Path) -> Result<MotorConstants, RobotError> {
    let text = std::fs::read_to_string(path).map_err(|error| RobotError::Io {
        path: path.to_owned(),
        error,
    })?;
    MotorConstants::from_toml_str(&text, &path.display().to_string())
}

/// Reads the `[[electronics]]` baseline of a sidecar file (empty when it has none).
pub fn load_electronics(path: &Path) -> Result<Electronics, RobotError> {
    let text = std::fs::read_to_string(path).map_err(|error| RobotError::Io {
        path: path.to_owned(),
        error,
    })?;
    Electronics::from_toml_str(&text, &path.display().to_string())
}

/// Reads a URDF file and its motor sidecar ([`motor_sidecar_path`]: motor constants and the
/// electronics baseline) into a model.
pub fn load_urdf_file(urdf_path: &Path) -> Result<DiffDriveModel, RobotError> {
    let text = std::fs::read_to_string(urdf_path).map_err(|error| RobotError::Io {
        path: urdf_path.to_owned(),
        error,
    })?;
    let sidecar = motor_sidecar_path(urdf_path);
    let motor = load_motor_constants(&sidecar)?;
    let electronics = load_electronics(&sidecar)?;
    let mut model = DiffDriveModel::from_urdf_str(&text, &urdf_path.display().to_string(), motor)?;
    model.electronics = electronics;
    Ok(model)
}
