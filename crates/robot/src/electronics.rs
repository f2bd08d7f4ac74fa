//! The robot's electronics other than the wheel servos (controller board, computer, lidar): a
//! constant baseline power, each part with the source of its figure.
//!
//! The parts are read from the motor sidecar's optional `[[electronics]]` tables
//! (`name`, `power_w`, `source`); a sidecar without them gives an empty baseline (0 W). The
//! baseline does not depend on the path driven, only on how long the robot is on.

use crate::RobotError;

/// One electronic part drawing a constant power.
#[derive(Debug, Clone, PartialEq)]
pub struct BaselineLoad {
    /// What the part is, for reports.
    pub name: String,
    /// Its power draw, W.
    pub power_w: f64,
    /// Where the figure comes from (a data sheet, or "assumed" with the reasoning).
    pub source: String,
}

/// The robot's other electronics: parts drawing constant power besides the servos.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Electronics {
    /// The parts, in the sidecar's order.
    pub parts: Vec<BaselineLoad>,
}

impl Electronics {
    /// The TurtleBot3 Burger's board, computer and lidar: the same numbers as
    /// `robots/turtlebot3_burger.motors.toml`.
    pub fn turtlebot3_burger() -> Self {
        let part = |name: &str, power_w: f64, source: &str| BaselineLoad {
            name: name.to_owned(),
            power_w,
            source: source.to_owned(),
        };
        Self {
            parts: vec![
                part(
                    "Raspberry Pi 3 Model B",
                    2.0,
                    "Raspberry Pi documentation, power supply table: typical bare-board active \
                     current 400 mA at 5 V",
                ),
                part(
                    "LDS-02 lidar",
                    1.2,
                    "ROBOTIS e-manual, LDS-02 specifications: current consumption 240 mA at 5 V \
                     (start-up 400 mA)",
                ),
                part(
                    "OpenCR 1.0 board",
                    0.5,
                    "assumed: ROBOTIS publishes no idle figure; an STM32F7 at 216 MHz with its \
                     IMU and regulators, ~0.1 A at 5 V",
                ),
            ],
        }
    }

    /// The baseline power: the sum of the parts, W.
    pub fn total_power_w(&self) -> f64 {
        self.parts.iter().map(|p| p.power_w).sum()
    }

    /// Reads the optional `[[electronics]]` tables of a sidecar's text. `file` names it in
    /// errors, which name the field as `electronics[i].field`.
    pub fn from_toml_str(text: &str, file: &str) -> Result<Self, RobotError> {
        let table: toml::Table =
            text.parse()
                .map_err(|e: toml::de::Error| RobotError::MotorToml {
                    file: file.to_owned(),
                    message: e.message().to_owned(),
                })?;
        let Some(value) = table.get("electronics") else {
            return Ok(Self::default());
        };
        let invalid = |field: String, message: String| RobotError::InvalidField {
            file: file.to_owned(),
            field,
            message,
        };
        let Some(entries) = value.as_array() else {
            return Err(invalid(
                "electronics".to_owned(),
                "expected an array of tables `[[electronics]]`".to_owned(),
            ));
        };
        let mut parts = Vec::with_capacity(entries.len());
        for (i, entry) in entries.iter().enumerate() {
            let field = |key: &str| format!("electronics[{i}].{key}");
            let get = |key: &str| {
                entry.get(key).ok_or_else(|| RobotError::MissingField {
                    file: file.to_owned(),
                    field: field(key),
                })
            };
            let string = |key: &str| match get(key)? {
                toml::Value::String(s) if !s.trim().is_empty() => Ok(s.clone()),
                toml::Value::String(_) => Err(invalid(field(key), "is empty".to_owned())),
                other => Err(invalid(
                    field(key),
                    format!("expected a string, found {}", other.type_str()),
                )),
            };
            let power_w = match get("power_w")? {
                toml::Value::Float(f) => *f,
                toml::Value::Integer(n) => *n as f64,
                other => {
                    return Err(invalid(
                        field("power_w"),
                        format!("expected a number, found {}", other.type_str()),
                    ));
                }
            };
            if !(power_w.is_finite() && power_w >= 0.0) {
                return Err(invalid(
                    field("power_w"),
                    format!("{power_w} must be finite and >= 0"),
                ));
            }
            parts.push(BaselineLoad {
                name: string("name")?,
                power_w,
                source: string("source")?,
            });
        }
        Ok(Self { parts })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SIDECAR: &str = include_str!("../../../robots/turtlebot3_burger.motors.toml");

    #[test]
    fn sidecar_matches_the_built_in_burger() {
        let parsed = Electronics::from_toml_str(SIDECAR, "turtlebot3_burger.motors.toml");
        assert_eq!(parsed.ok(), Some(Electronics::turtlebot3_burger()));
        // 2.0 + 1.2 + 0.5 W.
        assert!((Electronics::turtlebot3_burger().total_power_w() - 3.7).abs() < 1e-12);
    }

    #[test]
    fn absent_section_is_an_empty_baseline() {
        let parsed = Electronics::from_toml_str("[motor]\n", "m.toml");
        assert_eq!(parsed.ok(), Some(Electronics::default()));
        assert_eq!(Electronics::default().total_power_w(), 0.0);
    }

    #[test]
    fn bad_parts_name_the_field() {
        let err = |text: &str| {
            Electronics::from_toml_str(text, "m.toml")
                .err()
                .map(|e| e.to_string())
                .unwrap_or_default()
        };
        assert_eq!(
            err("[[electronics]]\nname = \"pi\"\npower_w = 2.0\n"),
            "m.toml: missing field `electronics[0].source`"
        );
        assert_eq!(
            err("[[electronics]]\nname = \"pi\"\npower_w = -2.0\nsource = \"x\"\n"),
            "m.toml: field `electronics[0].power_w`: -2 must be finite and >= 0"
        );
        assert_eq!(
            err("electronics = 3\n"),
            "m.toml: field `electronics`: expected an array of tables `[[electronics]]`"
        );
    }
}
