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

/// Where a robot's motor constants come from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Motors<'a> {
    /// The sidecar beside the URDF ([`motor_sidecar_path`]), with its electronics baseline.
    Sidecar,
    /// A motor file anywhere (the sidecar's format, electronics included if it has them).
    File(&'a Path),
    /// A built-in preset ([`MotorConstants::presets`]); no electronics baseline.
    Preset(&'a str),
}

impl<'a> Motors<'a> {
    /// `--motors TEXT`: a preset's name, else a file path.
    pub fn named(text: &'a str) -> Self {
        if MotorConstants::preset(text).is_some() {
            Self::Preset(text)
        } else {
            Self::File(Path::new(text))
        }
    }
}

/// Reads a URDF file and its motor sidecar ([`motor_sidecar_path`]: motor constants and the
/// electronics baseline) into a model.
pub fn load_urdf_file(urdf_path: &Path) -> Result<DiffDriveModel, RobotError> {
    load_robot(urdf_path, Motors::Sidecar)
}

/// Reads a URDF file into a model with the motor constants of `motors`. The URDF is read and
/// checked first, so a file that is no URDF is named as such before any sidecar is missed.
pub fn load_robot(urdf_path: &Path, motors: Motors<'_>) -> Result<DiffDriveModel, RobotError> {
    let text = std::fs::read_to_string(urdf_path).map_err(|error| RobotError::Io {
        path: urdf_path.to_owned(),
        error,
    })?;
    let name = urdf_path.display().to_string();
    if let Some(what) = not_xml(&text) {
        return Err(RobotError::NotUrdf {
            path: urdf_path.to_owned(),
            what,
        });
    }
    let text = expand_namespace(&text, &name)?;
    // The geometry is checked with placeholder motors, so its errors come before the motors'.
    DiffDriveModel::from_urdf_str(&text, &name, MotorConstants::xl430_w250_t())?;
    let (motor, electronics) = match motors {
        Motors::Sidecar => {
            let sidecar = motor_sidecar_path(urdf_path);
            if !sidecar.exists() {
                return Err(RobotError::NoMotors {
                    urdf: name,
                    sidecar,
                    template: MotorConstants::xl430_w250_t().to_sidecar_toml(),
                });
            }
            (load_motor_constants(&sidecar)?, load_electronics(&sidecar)?)
        }
        Motors::File(path) => {
            if !path.exists() {
                return Err(RobotError::UnknownMotors {
                    name: path.display().to_string(),
                    presets: preset_names(),
                });
            }
            (load_motor_constants(path)?, load_electronics(path)?)
        }
        Motors::Preset(preset) => (
            MotorConstants::preset(preset).ok_or_else(|| RobotError::UnknownMotors {
                name: preset.to_owned(),
                presets: preset_names(),
            })?,
            Electronics::default(),
        ),
    };
    let mut model = DiffDriveModel::from_urdf_str(&text, &name, motor)?;
    model.electronics = electronics;
    Ok(model)
}

/// The preset names, comma separated.
fn preset_names() -> String {
    MotorConstants::presets()
        .iter()
        .map(|(n, _, _)| *n)
        .collect::<Vec<_>>()
        .join(", ")
}

/// What `text` looks like when it is not XML (`None` when it starts like XML).
fn not_xml(text: &str) -> Option<String> {
    let t = text.trim_start_matches('\u{feff}').trim_start();
    if t.starts_with('<') {
        return None;
    }
    let first = t.lines().next().unwrap_or("").trim();
    Some(if first.is_empty() {
        "it is empty".to_owned()
    } else if t
        .lines()
        .any(|l| l.trim_start().starts_with("ros__parameters:"))
    {
        "it is a ROS 2 parameter YAML (Nav2's go to --tracker NAME=VALUE)".to_owned()
    } else if t.starts_with('[') || t.lines().any(|l| l.trim_start().starts_with("[motor]")) {
        "it reads as TOML (a motor sidecar goes to --motors FILE)".to_owned()
    } else if first.ends_with(':') || first.contains(": ") {
        "it reads as YAML".to_owned()
    } else {
        format!("it begins `{}`", first.chars().take(40).collect::<String>())
    })
}

/// Expands the one xacro construct ROBOTIS's plain `.urdf` files carry, a `namespace`
/// argument (`<xacro:arg name="namespace" default=""/>` with
/// `<xacro:property name="namespace" value="$(arg namespace)"/>`, link names
/// `${namespace}base_link`), to its default; any other `${…}` or `$(…)` left is refused with
/// the command that expands it.
fn expand_namespace(text: &str, urdf: &str) -> Result<String, RobotError> {
    let mut out = text.to_owned();
    for (property, arg) in xacro_arg_properties(text) {
        let default = xacro_arg_default(text, &arg).unwrap_or_default();
        out = out.replace(&format!("${{{property}}}"), &default);
    }
    // What is left, outside comments and the xacro elements themselves.
    for line in strip_comments(&out).lines() {
        let l = line.trim();
        if l.starts_with("<xacro:") {
            continue;
        }
        if let Some(i) = l.find("${").or_else(|| l.find("$(")) {
            let rest = &l[i..];
            let end = rest.find(['}', ')']).map_or(rest.len(), |e| e + 1);
            return Err(RobotError::Xacro {
                urdf: urdf.to_owned(),
                expression: rest[..end].to_owned(),
            });
        }
    }
    Ok(out)
}

/// `(property, arg)` for every `<xacro:property name="P" value="$(arg A)"/>`.
fn xacro_arg_properties(text: &str) -> Vec<(String, String)> {
    text.split("<xacro:property")
        .skip(1)
        .filter_map(|e| {
            let e = e.split("/>").next()?;
            let name = attribute(e, "name")?;
            let value = attribute(e, "value")?;
            let arg = value.strip_prefix("$(arg ")?.strip_suffix(')')?.trim();
            Some((name, arg.to_owned()))
        })
        .collect()
}

/// The default of `<xacro:arg name="arg" default="…"/>`.
fn xacro_arg_default(text: &str, arg: &str) -> Option<String> {
    text.split("<xacro:arg").skip(1).find_map(|e| {
        let e = e.split("/>").next()?;
        (attribute(e, "name")? == arg).then(|| attribute(e, "default").unwrap_or_default())
    })
}

/// The value of `name="…"` in an element's text.
fn attribute(element: &str, name: &str) -> Option<String> {
    let start = element.find(&format!("{name}=\""))? + name.len() + 2;
    let len = element[start..].find('"')?;
    Some(element[start..start + len].to_owned())
}

/// `text` without its `<!-- … -->` comments.
fn strip_comments(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut rest = text;
    while let Some(i) = rest.find("<!--") {
        out.push_str(&rest[..i]);
        rest = rest[i..].find("-->").map_or("", |j| &rest[i + j + 3..]);
    }
    out.push_str(rest);
    out
}
