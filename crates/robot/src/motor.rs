//! Motor constants (from the sidecar file) and the DC gear-motor model built from them.
//!
//! The model is the textbook permanent-magnet DC motor with the inductance neglected (its
//! electrical time constant is far below the 5 ms physics step), referred to the gearbox output:
//!
//! - current `i = (V − k_e·ω) / R`,
//! - output torque `τ = k_t·i`,
//! - supply current `I = I_standby + max(0, V·i) / U`, electrical power `P = U·I`.
//!
//! Its three constants are fitted to the three published figures at the supply voltage `U`
//! (stall torque `τ_s`, stall current `I_s`, no-load speed `ω_0`; standby current `I_0`):
//!
//! - `R = U / (I_s − I_0)` (at stall the winding sees the whole supply),
//! - `k_e = U / ω_0` (at no load the back-EMF balances the supply),
//! - `k_t = τ_s / (I_s − I_0)`.
//!
//! For the XL430-W250-T at 11.1 V: `R = 8.894 Ω`, `k_e = 1.8596 V·s/rad`, `k_t = 1.1218 N·m/A`.
//! `k_t < k_e`: the ratio `η = k_t / k_e = 0.603` lumps the gearbox and motor losses. The
//! resulting torque-speed line is `τ = τ_s·(1 − ω/ω_0)` at full voltage, the published one.

use crate::RobotError;

/// The published constants of one wheel servo, all at the gearbox output shaft.
#[derive(Debug, Clone, PartialEq)]
pub struct MotorConstants {
    /// Servo model name, for reports.
    pub model: String,
    /// Supply voltage the other figures are given at, V.
    pub supply_voltage_v: f64,
    /// Stall torque at the supply voltage, N·m.
    pub stall_torque_n_m: f64,
    /// Stall current at the supply voltage (standby included), A.
    pub stall_current_a: f64,
    /// No-load speed at the supply voltage, rad/s.
    pub no_load_speed_rad_s: f64,
    /// Current drawn by the servo's electronics when idle, A.
    pub standby_current_a: f64,
    /// Gear ratio (motor turns per output turn).
    pub gear_ratio: f64,
    /// Rotor inertia at the motor shaft, kg·m².
    pub rotor_inertia_kg_m2: f64,
    /// Velocity-mode PI: proportional gain, V per rad/s of wheel-speed error.
    pub velocity_kp_v_per_rad_s: f64,
    /// Velocity-mode PI: integral gain, V per rad of integrated wheel-speed error.
    pub velocity_ki_v_per_rad: f64,
}

impl MotorConstants {
    /// The XL430-W250-T at 11.1 V with this project's PI gains: the same numbers as
    /// `robots/turtlebot3_burger.motors.toml`, for tests and for models built in code.
    pub fn xl430_w250_t() -> Self {
        Self {
            model: "Dynamixel XL430-W250-T".to_owned(),
            supply_voltage_v: 11.1,
            stall_torque_n_m: 1.4,
            stall_current_a: 1.3,
            no_load_speed_rad_s: 5.969,
            standby_current_a: 0.052,
            gear_ratio: 258.5,
            rotor_inertia_kg_m2: 1.0e-7,
            velocity_kp_v_per_rad_s: 1.43,
            velocity_ki_v_per_rad: 46.4,
        }
    }

    /// Parses a motor sidecar file's text. `file` names it in errors.
    ///
    /// Expected fields: `[motor]` `model`, `supply_voltage_v`, `stall_torque_n_m`,
    /// `stall_current_a`, `no_load_speed_rad_s`, `standby_current_a`, `gear_ratio`,
    /// `rotor_inertia_kg_m2`; `[velocity_controller]` `kp_v_per_rad_s`, `ki_v_per_rad`.
    pub fn from_toml_str(text: &str, file: &str) -> Result<Self, RobotError> {
        let table: toml::Table =
            text.parse()
                .map_err(|e: toml::de::Error| RobotError::MotorToml {
                    file: file.to_owned(),
                    message: e.message().to_owned(),
                })?;
        let sidecar = Sidecar {
            table: &table,
            file,
        };
        let constants = Self {
            model: sidecar.string("motor", "model")?,
            supply_voltage_v: sidecar.positive("motor", "supply_voltage_v")?,
            stall_torque_n_m: sidecar.positive("motor", "stall_torque_n_m")?,
            stall_current_a: sidecar.positive("motor", "stall_current_a")?,
            no_load_speed_rad_s: sidecar.positive("motor", "no_load_speed_rad_s")?,
            standby_current_a: sidecar.non_negative("motor", "standby_current_a")?,
            gear_ratio: sidecar.positive("motor", "gear_ratio")?,
            rotor_inertia_kg_m2: sidecar.non_negative("motor", "rotor_inertia_kg_m2")?,
            velocity_kp_v_per_rad_s: sidecar
                .non_negative("velocity_controller", "kp_v_per_rad_s")?,
            velocity_ki_v_per_rad: sidecar.non_negative("velocity_controller", "ki_v_per_rad")?,
        };
        if constants.stall_current_a <= constants.standby_current_a {
            return Err(RobotError::InvalidField {
                file: file.to_owned(),
                field: "motor.stall_current_a".to_owned(),
                message: format!(
                    "{} A is not above the standby current {} A",
                    constants.stall_current_a, constants.standby_current_a
                ),
            });
        }
        Ok(constants)
    }

    /// The rotor inertia seen at the wheel: `J_rotor · N²`, kg·m².
    pub fn reflected_rotor_inertia_kg_m2(&self) -> f64 {
        self.rotor_inertia_kg_m2 * self.gear_ratio * self.gear_ratio
    }
}

/// Typed access to the sidecar table with file + field errors.
struct Sidecar<'a> {
    table: &'a toml::Table,
    file: &'a str,
}

impl Sidecar<'_> {
    fn value(&self, section: &str, key: &str) -> Result<&toml::Value, RobotError> {
        self.table
            .get(section)
            .and_then(|s| s.as_table())
            .and_then(|s| s.get(key))
            .ok_or_else(|| RobotError::MissingField {
                file: self.file.to_owned(),
                field: format!("{section}.{key}"),
            })
    }

    fn invalid(&self, section: &str, key: &str, message: String) -> RobotError {
        RobotError::InvalidField {
            file: self.file.to_owned(),
            field: format!("{section}.{key}"),
            message,
        }
    }

    fn string(&self, section: &str, key: &str) -> Result<String, RobotError> {
        match self.value(section, key)? {
            toml::Value::String(s) => Ok(s.clone()),
            other => Err(self.invalid(
                section,
                key,
                format!("expected a string, found {}", other.type_str()),
            )),
        }
    }

    fn number(&self, section: &str, key: &str) -> Result<f64, RobotError> {
        let value = match self.value(section, key)? {
            toml::Value::Float(f) => *f,
            toml::Value::Integer(i) => *i as f64,
            other => {
                return Err(self.invalid(
                    section,
                    key,
                    format!("expected a number, found {}", other.type_str()),
                ));
            }
        };
        if value.is_finite() {
            Ok(value)
        } else {
            Err(self.invalid(section, key, format!("{value} is not finite")))
        }
    }

    fn positive(&self, section: &str, key: &str) -> Result<f64, RobotError> {
        let value = self.number(section, key)?;
        if value > 0.0 {
            Ok(value)
        } else {
            Err(self.invalid(section, key, format!("{value} must be > 0")))
        }
    }

    fn non_negative(&self, section: &str, key: &str) -> Result<f64, RobotError> {
        let value = self.number(section, key)?;
        if value >= 0.0 {
            Ok(value)
        } else {
            Err(self.invalid(section, key, format!("{value} must be >= 0")))
        }
    }
}

/// The DC gear-motor model fitted to [`MotorConstants`] (see the module docs for the fit).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DcMotor {
    /// Supply voltage, V; the controller's output is clamped to ±this.
    pub supply_voltage_v: f64,
    /// Winding resistance, Ω.
    pub resistance_ohm: f64,
    /// Back-EMF constant at the output shaft, V·s/rad.
    pub back_emf_v_s_per_rad: f64,
    /// Torque constant at the output shaft, N·m/A.
    pub torque_constant_n_m_per_a: f64,
    /// Standby current of the electronics, A.
    pub standby_current_a: f64,
}

impl DcMotor {
    /// Fits the model to the published figures.
    pub fn from_constants(constants: &MotorConstants) -> Self {
        let winding_stall_current_a = constants.stall_current_a - constants.standby_current_a;
        Self {
            supply_voltage_v: constants.supply_voltage_v,
            resistance_ohm: constants.supply_voltage_v / winding_stall_current_a,
            back_emf_v_s_per_rad: constants.supply_voltage_v / constants.no_load_speed_rad_s,
            torque_constant_n_m_per_a: constants.stall_torque_n_m / winding_stall_current_a,
            standby_current_a: constants.standby_current_a,
        }
    }

    /// Winding current at terminal voltage `voltage_v` and output speed `speed_rad_s`, A.
    pub fn current_a(&self, voltage_v: f64, speed_rad_s: f64) -> f64 {
        (voltage_v - self.back_emf_v_s_per_rad * speed_rad_s) / self.resistance_ohm
    }

    /// Output torque at terminal voltage `voltage_v` and output speed `speed_rad_s`, N·m.
    pub fn torque_n_m(&self, voltage_v: f64, speed_rad_s: f64) -> f64 {
        self.torque_constant_n_m_per_a * self.current_a(voltage_v, speed_rad_s)
    }

    /// The back-EMF's damping of the output shaft, `k_t·k_e / R`, N·m·s/rad.
    pub fn back_emf_damping_n_m_s_per_rad(&self) -> f64 {
        self.torque_constant_n_m_per_a * self.back_emf_v_s_per_rad / self.resistance_ohm
    }

    /// The lumped gearbox and motor efficiency `k_t / k_e` (dimensionless).
    pub fn efficiency(&self) -> f64 {
        self.torque_constant_n_m_per_a / self.back_emf_v_s_per_rad
    }

    /// Electrical power drawn from the supply with the winding at `voltage_v` carrying
    /// `current_a`: `U·I_standby + max(0, V·i)`, W. Regenerated power (`V·i < 0`) is not returned
    /// to the supply.
    pub fn supply_power_w(&self, voltage_v: f64, current_a: f64) -> f64 {
        self.supply_voltage_v * self.standby_current_a + (voltage_v * current_a).max(0.0)
    }

    /// The steady speed at full supply voltage against a load torque, rad/s: where the
    /// torque-speed line `τ(ω) = k_t (U − k_e ω)/R` meets `load_n_m`.
    pub fn full_voltage_speed_rad_s(&self, load_n_m: f64) -> f64 {
        (self.supply_voltage_v - load_n_m * self.resistance_ohm / self.torque_constant_n_m_per_a)
            / self.back_emf_v_s_per_rad
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SIDECAR: &str = include_str!("../../../robots/turtlebot3_burger.motors.toml");

    #[test]
    fn sidecar_matches_the_built_in_xl430() {
        let parsed = MotorConstants::from_toml_str(SIDECAR, "turtlebot3_burger.motors.toml");
        assert_eq!(parsed.ok(), Some(MotorConstants::xl430_w250_t()));
    }

    #[test]
    fn fitted_constants_reproduce_the_datasheet() {
        let motor = DcMotor::from_constants(&MotorConstants::xl430_w250_t());
        assert!((motor.resistance_ohm - 11.1 / 1.248).abs() < 1e-12);
        assert!((motor.back_emf_v_s_per_rad - 11.1 / 5.969).abs() < 1e-12);
        assert!((motor.torque_constant_n_m_per_a - 1.4 / 1.248).abs() < 1e-12);
        // Stall: full torque and the published stall current (standby included).
        assert!((motor.torque_n_m(11.1, 0.0) - 1.4).abs() < 1e-12);
        assert!((motor.current_a(11.1, 0.0) + 0.052 - 1.3).abs() < 1e-12);
        // No load: zero torque at 57 rpm.
        assert!(motor.torque_n_m(11.1, 5.969).abs() < 1e-12);
        // The published torque-speed line τ = 1.4 (1 − ω/5.97) at half speed.
        assert!((motor.torque_n_m(11.1, 5.969 / 2.0) - 0.7).abs() < 1e-12);
        assert!((motor.efficiency() - 0.6032).abs() < 1e-4);
        assert!((motor.back_emf_damping_n_m_s_per_rad() - 0.23455).abs() < 1e-4);
    }

    #[test]
    fn supply_power_is_standby_when_idle_and_never_below() {
        let motor = DcMotor::from_constants(&MotorConstants::xl430_w250_t());
        assert!((motor.supply_power_w(0.0, 0.0) - 11.1 * 0.052).abs() < 1e-15);
        assert!((motor.supply_power_w(-5.0, 0.3) - 11.1 * 0.052).abs() < 1e-15);
        assert!((motor.supply_power_w(5.0, 0.3) - (11.1 * 0.052 + 1.5)).abs() < 1e-12);
    }

    #[test]
    fn missing_field_names_file_and_field() {
        let text = SIDECAR.replace("stall_current_a = 1.3", "");
        let err = MotorConstants::from_toml_str(&text, "x.motors.toml")
            .err()
            .map(|e| e.to_string());
        assert_eq!(
            err.as_deref(),
            Some("x.motors.toml: missing field `motor.stall_current_a`")
        );
        let err = MotorConstants::from_toml_str("[motor]\n", "y.toml")
            .err()
            .map(|e| e.to_string());
        assert_eq!(err.as_deref(), Some("y.toml: missing field `motor.model`"));
    }

    #[test]
    fn bad_values_are_rejected() {
        let text = SIDECAR.replace("gear_ratio = 258.5", "gear_ratio = \"high\"");
        let err = MotorConstants::from_toml_str(&text, "m.toml")
            .err()
            .map(|e| e.to_string());
        assert_eq!(
            err.as_deref(),
            Some("m.toml: field `motor.gear_ratio`: expected a number, found string")
        );
        let text = SIDECAR.replace("stall_torque_n_m = 1.4", "stall_torque_n_m = -1.4");
        let err = MotorConstants::from_toml_str(&text, "m.toml")
            .err()
            .map(|e| e.to_string());
        assert_eq!(
            err.as_deref(),
            Some("m.toml: field `motor.stall_torque_n_m`: -1.4 must be > 0")
        );
        let err = MotorConstants::from_toml_str("[motor", "m.toml").err();
        assert!(matches!(err, Some(RobotError::MotorToml { .. })), "{err:?}");
    }
}
