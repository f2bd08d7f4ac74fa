//! Motor constants (from the sidecar file) and the DC gear-motor model built from them.
//!
//! The model is the permanent-magnet DC motor with the inductance neglected (its electrical time
//! constant is far below the physics step), referred to the gearbox output, with the gear
//! train's friction:
//!
//! - winding current `i = (V − k_e·ω) / R`,
//! - output torque `τ = k_t·i − τ_c·sgn(ω) − b_v·ω` (Coulomb `τ_c` and viscous `b_v` gear
//!   friction; at standstill the Coulomb part holds up to `τ_c` against the motor),
//! - supply current `I = I_standby + max(0, V·i) / U`, electrical power `P = U·I`.
//!
//! Its constants are fitted so the three published figures at the supply voltage `U` hold
//! exactly (stall torque `τ_s`, stall current `I_s`, no-load speed `ω_0`; standby current `I_0`)
//! for the assumed friction `τ_c`, `b_v`:
//!
//! - `R = U / (I_s − I_0)` (at stall the winding sees the whole supply),
//! - `k_t = (τ_s + τ_c) / (I_s − I_0)` (at stall the motor also overcomes the gear's Coulomb
//!   friction),
//! - `i_nl = (τ_c + b_v·ω_0) / k_t`, the no-load winding current (at 57 rpm the motor turns
//!   the friction only),
//! - `k_e = (U − R·i_nl) / ω_0`.
//!
//! For the XL430-W250-T at 11.1 V with `τ_c = 0.05 N·m`, `b_v = 0.007 N·m·s/rad` (assumed, see
//! below): `R = 8.894 Ω`, `k_t = 1.1619 N·m/A`, `i_nl = 0.0790 A` (6.3 % of the stall winding
//! current), `k_e = 1.7419 V·s/rad`. The ratio `k_t / k_e = 0.667` lumps the load-dependent
//! losses (gear mesh, brushes): the electrical power `V·i = R·i² + k_e·ω·i` splits into copper
//! loss, the load-dependent loss `(k_e − k_t)·ω·i` and the mechanical power `k_t·i·ω` at the
//! gear input, of which the gear friction takes `(τ_c + b_v·|ω|)·|ω|`.
//!
//! # Sources and sensitivity
//!
//! Published (ROBOTIS e-manual, XL430-W250-T): `U` 11.1 V, `τ_s` 1.4 N·m, `I_s` 1.3 A, 57 rpm,
//! `I_0` 52 mA, gear 258.5:1. Assumed (no published figure): the gear friction split `τ_c`,
//! `b_v` (chosen for a no-load current of a few percent of stall, as small gear motors draw),
//! the rotor inertia, the tyre rolling resistance and caster coefficients (in `SimConfig`), and
//! the profile acceleration.
//!
//! Sensitivity of the motion energy (servo draw above standby) of the standard stop-go-spin
//! script (`antnav_sim`'s `tests/energy.rs`: 0.2 m/s for 3 s, stop 1 s, spin 2.0 rad/s for 2 s,
//! stop 1 s, 0.1 m/s for 3 s, at 200 Hz) to each assumed constant at 0.5× and 1.5×, the others
//! at their defaults:
//!
//! | assumed constant (default) | 0.5× | 1.5× |
//! |---|---|---|
//! | `gear_coulomb_friction_n_m` (0.05 N·m) | 8.686 J (−25.0 %) | 14.462 J (+24.8 %) |
//! | `gear_viscous_friction_n_m_s_per_rad` (0.007) | 9.599 J (−17.2 %) | 13.579 J (+17.2 %) |
//! | `rotor_inertia_kg_m2` (1e-7) | 10.901 J (−5.9 %) | 12.320 J (+6.3 %) |
//! | `velocity_ki_v_per_rad` (46.4, ours) | 11.281 J (−2.7 %) | 11.643 J (+0.5 %) |
//! | `profile_acceleration_rad_s2` (75) | 11.344 J (−2.1 %) | 11.689 J (+0.9 %) |
//! | `caster_resistance_coeff` (0.05, `SimConfig`) | 11.419 J (−1.5 %) | 11.759 J (+1.5 %) |
//! | `tyre_rolling_resistance_coeff` (0.01, `SimConfig`) | 11.521 J (−0.6 %) | 11.657 J (+0.6 %) |
//! | `velocity_kp_v_per_rad_s` (1.43, ours) | 11.527 J (−0.5 %) | 11.585 J (−0.0 %) |
//! | `servo_period_s` (1 ms, `SimConfig`) | 11.573 J (−0.1 %) | 11.597 J (+0.1 %) |
//! | `tyre_friction_mu` (0.8, `SimConfig`) | 11.589 J (±0.0 %) | 11.589 J (±0.0 %) |
//!
//! Default: 11.589 J of motion energy beside 12.698 J of servo standby (1.1544 W × 11 s).
//! Reproduce with `cargo run --release -p antnav-sim --example energy_report`.
//!
//! What to measure first on a real Burger: the gear friction, by far the largest sensitivity
//! (±25 % and ±17 % of the motion energy for ±50 %). With the robot on blocks, log `Present Current` and
//! `Present Velocity` at three or more steady wheel speeds: the no-load current against speed is
//! a line `i = (τ_c + b_v·ω)/k_t` whose intercept gives `τ_c` and slope `b_v`. Next the rotor
//! inertia, from a spin-up at a known voltage or a coast-down (the time constant is
//! `J / (b + b_v)`), then the caster's resistance (the current while pushing the robot
//! straight at constant speed, less the no-load current). The XL430's true loop period and the
//! tyre's rolling resistance matter least.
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
    /// Rotor inertia at the motor shaft, kg·m² (assumed).
    pub rotor_inertia_kg_m2: f64,
    /// Coulomb friction of the gear train at the output shaft, N·m (assumed).
    pub gear_coulomb_friction_n_m: f64,
    /// Viscous friction of the gear train at the output shaft, N·m·s/rad (assumed).
    pub gear_viscous_friction_n_m_s_per_rad: f64,
    /// Velocity-mode PI: proportional gain, V per rad/s of wheel-speed error.
    pub velocity_kp_v_per_rad_s: f64,
    /// Velocity-mode PI: integral gain, V per rad of integrated wheel-speed error.
    pub velocity_ki_v_per_rad: f64,
    /// The velocity profile's acceleration: the servo's set point moves towards the goal speed
    /// at most this fast, rad/s² at the output shaft (the XL430's Profile Acceleration).
    pub profile_acceleration_rad_s2: f64,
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
            gear_coulomb_friction_n_m: 0.05,
            gear_viscous_friction_n_m_s_per_rad: 0.007,
            velocity_kp_v_per_rad_s: 1.43,
            velocity_ki_v_per_rad: 46.4,
            profile_acceleration_rad_s2: 75.0,
        }
    }

    /// The XM430-W210-T of the TurtleBot3 Waffle and Waffle Pi at 11.1 V: the same numbers as
    /// `robots/turtlebot3_waffle_pi.motors.toml`.
    ///
    /// Published (ROBOTIS e-manual, TurtleBot3 appendix "DYNAMIXEL", XM430-W210 column): stall
    /// torque 2.7 N·m at 11.1 V and 2.1 A, no-load speed 70 rpm at 11.1 V, gear ratio 212.6:1,
    /// standby current 40 mA. Assumed as for the XL430 (no published figure): the gear
    /// friction, scaled with the stall torque (τ_c = 0.1 N·m, b_v = 0.011 N·m·s/rad: a no-load
    /// winding current of 0.133 A, 6.5 % of stall); the rotor inertia, 1e-7 kg·m² (its coreless
    /// rotor is lighter than the XL430's cored one, not heavier); the profile acceleration. The PI
    /// gains follow the XL430's design rule (zero on the back-EMF pole, ~25 rad/s bandwidth) for
    /// a Waffle Pi wheel: R = 5.388 Ω, k_t = 1.359 N·m/A, J ≈ 5.5e-3 kg·m² at the wheel give
    /// k_p = 25·R·J / k_t = 0.545 V·s/rad and k_i = k_p·b/J = 36.5 V/rad.
    pub fn xm430_w210_t() -> Self {
        Self {
            model: "Dynamixel XM430-W210-T".to_owned(),
            supply_voltage_v: 11.1,
            stall_torque_n_m: 2.7,
            stall_current_a: 2.1,
            // 70 rpm = 70 * 2 pi / 60 rad/s.
            no_load_speed_rad_s: 7.330,
            standby_current_a: 0.040,
            gear_ratio: 212.6,
            rotor_inertia_kg_m2: 1.0e-7,
            gear_coulomb_friction_n_m: 0.1,
            gear_viscous_friction_n_m_s_per_rad: 0.011,
            velocity_kp_v_per_rad_s: 0.545,
            velocity_ki_v_per_rad: 36.5,
            profile_acceleration_rad_s2: 75.0,
        }
    }

    /// The built-in motor presets `--motors` takes by name: `(name, constants, what uses it)`.
    pub fn presets() -> [(&'static str, Self, &'static str); 2] {
        [
            (
                "xl430-w250",
                Self::xl430_w250_t(),
                "Dynamixel XL430-W250-T at 11.1 V: the TurtleBot3 Burger's wheels",
            ),
            (
                "xm430-w210",
                Self::xm430_w210_t(),
                "Dynamixel XM430-W210-T at 11.1 V: the TurtleBot3 Waffle's and Waffle Pi's wheels",
            ),
        ]
    }

    /// The preset called `name` (see [`MotorConstants::presets`]).
    pub fn preset(name: &str) -> Option<Self> {
        Self::presets()
            .into_iter()
            .find(|(n, _, _)| *n == name)
            .map(|(_, c, _)| c)
    }

    /// These constants as a motor sidecar file's text (the `[motor]` and
    /// `[velocity_controller]` tables [`MotorConstants::from_toml_str`] reads), each field with
    /// its unit: a template to edit for another servo.
    pub fn to_sidecar_toml(&self) -> String {
        format!(
            r#"# Motor constants of the wheel servos, at the gearbox output shaft, for antnav.
[motor]
model = "{model}"
supply_voltage_v = {u}           # the supply the figures below are published at, V
stall_torque_n_m = {ts}          # N m, at that supply
stall_current_a = {is}           # A, at that supply (standby included)
no_load_speed_rad_s = {w0}       # rad/s (rpm * 2 pi / 60)
standby_current_a = {i0}         # A, idle electronics
gear_ratio = {g}
rotor_inertia_kg_m2 = {j}        # at the motor shaft (rarely published: an estimate)
gear_coulomb_friction_n_m = {tc} # rarely published: an estimate
gear_viscous_friction_n_m_s_per_rad = {bv}

[velocity_controller]
kp_v_per_rad_s = {kp}            # PI from wheel-speed error to motor voltage
ki_v_per_rad = {ki}
profile_acceleration_rad_s2 = {a} # set-point ramp at the wheel
"#,
            model = self.model,
            u = self.supply_voltage_v,
            ts = self.stall_torque_n_m,
            is = self.stall_current_a,
            w0 = self.no_load_speed_rad_s,
            i0 = self.standby_current_a,
            g = self.gear_ratio,
            j = self.rotor_inertia_kg_m2,
            tc = self.gear_coulomb_friction_n_m,
            bv = self.gear_viscous_friction_n_m_s_per_rad,
            kp = self.velocity_kp_v_per_rad_s,
            ki = self.velocity_ki_v_per_rad,
            a = self.profile_acceleration_rad_s2,
        )
    }

    /// Parses a motor sidecar file's text. `file` names it in errors.
    ///
    /// Expected fields: `[motor]` `model`, `supply_voltage_v`, `stall_torque_n_m`,
    /// `stall_current_a`, `no_load_speed_rad_s`, `standby_current_a`, `gear_ratio`,
    /// `rotor_inertia_kg_m2`, `gear_coulomb_friction_n_m`, `gear_viscous_friction_n_m_s_per_rad`;
    /// `[velocity_controller]` `kp_v_per_rad_s`, `ki_v_per_rad`, `profile_acceleration_rad_s2`.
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
            gear_coulomb_friction_n_m: sidecar
                .non_negative("motor", "gear_coulomb_friction_n_m")?,
            gear_viscous_friction_n_m_s_per_rad: sidecar
                .non_negative("motor", "gear_viscous_friction_n_m_s_per_rad")?,
            velocity_kp_v_per_rad_s: sidecar
                .non_negative("velocity_controller", "kp_v_per_rad_s")?,
            velocity_ki_v_per_rad: sidecar.non_negative("velocity_controller", "ki_v_per_rad")?,
            profile_acceleration_rad_s2: sidecar
                .positive("velocity_controller", "profile_acceleration_rad_s2")?,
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
        let friction_at_no_load_n_m = constants.gear_coulomb_friction_n_m
            + constants.gear_viscous_friction_n_m_s_per_rad * constants.no_load_speed_rad_s;
        let winding_stall_current_a = constants.stall_current_a - constants.standby_current_a;
        let resistance_ohm = constants.supply_voltage_v / winding_stall_current_a;
        let torque_constant = (constants.stall_torque_n_m + constants.gear_coulomb_friction_n_m)
            / winding_stall_current_a;
        if resistance_ohm * friction_at_no_load_n_m / torque_constant >= constants.supply_voltage_v
        {
            return Err(RobotError::InvalidField {
                file: file.to_owned(),
                field: "motor.gear_viscous_friction_n_m_s_per_rad".to_owned(),
                message: format!(
                    "with gear_coulomb_friction_n_m = {} the friction at no load ({friction_at_no_load_n_m} N m) \
                     leaves no back-EMF: the no-load winding current would reach the stall current",
                    constants.gear_coulomb_friction_n_m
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
    /// Coulomb gear friction at the output shaft, N·m.
    pub coulomb_friction_n_m: f64,
    /// Viscous gear friction at the output shaft, N·m·s/rad.
    pub viscous_friction_n_m_s_per_rad: f64,
    /// The largest winding current the drive lets flow: the published stall current less
    /// standby, A.
    pub max_winding_current_a: f64,
}

impl DcMotor {
    /// Fits the model to the published figures and the assumed gear friction.
    pub fn from_constants(constants: &MotorConstants) -> Self {
        let winding_stall_current_a = constants.stall_current_a - constants.standby_current_a;
        let resistance_ohm = constants.supply_voltage_v / winding_stall_current_a;
        let torque_constant_n_m_per_a = (constants.stall_torque_n_m
            + constants.gear_coulomb_friction_n_m)
            / winding_stall_current_a;
        let no_load_current_a = (constants.gear_coulomb_friction_n_m
            + constants.gear_viscous_friction_n_m_s_per_rad * constants.no_load_speed_rad_s)
            / torque_constant_n_m_per_a;
        Self {
            supply_voltage_v: constants.supply_voltage_v,
            resistance_ohm,
            back_emf_v_s_per_rad: (constants.supply_voltage_v - resistance_ohm * no_load_current_a)
                / constants.no_load_speed_rad_s,
            torque_constant_n_m_per_a,
            standby_current_a: constants.standby_current_a,
            coulomb_friction_n_m: constants.gear_coulomb_friction_n_m,
            viscous_friction_n_m_s_per_rad: constants.gear_viscous_friction_n_m_s_per_rad,
            max_winding_current_a: winding_stall_current_a,
        }
    }

    /// Winding current at terminal voltage `voltage_v` and output speed `speed_rad_s`, A.
    pub fn current_a(&self, voltage_v: f64, speed_rad_s: f64) -> f64 {
        (voltage_v - self.back_emf_v_s_per_rad * speed_rad_s) / self.resistance_ohm
    }

    /// The motor's torque at the output shaft before gear friction, `k_t·i`, N·m.
    pub fn motor_torque_n_m(&self, voltage_v: f64, speed_rad_s: f64) -> f64 {
        self.torque_constant_n_m_per_a * self.current_a(voltage_v, speed_rad_s)
    }

    /// The gear friction torque opposing rotation at `speed_rad_s`: `τ_c·sgn(ω) + b_v·ω`, N·m
    /// (0 at standstill, where the Coulomb part is a reaction up to `τ_c`).
    pub fn gear_friction_n_m(&self, speed_rad_s: f64) -> f64 {
        let sign = if speed_rad_s > 0.0 {
            1.0
        } else if speed_rad_s < 0.0 {
            -1.0
        } else {
            0.0
        };
        self.coulomb_friction_n_m * sign + self.viscous_friction_n_m_s_per_rad * speed_rad_s
    }

    /// Output torque at terminal voltage `voltage_v` and output speed `speed_rad_s` (turning),
    /// net of gear friction, N·m.
    pub fn torque_n_m(&self, voltage_v: f64, speed_rad_s: f64) -> f64 {
        self.motor_torque_n_m(voltage_v, speed_rad_s) - self.gear_friction_n_m(speed_rad_s)
    }

    /// The back-EMF's damping of the output shaft, `k_t·k_e / R`, N·m·s/rad.
    pub fn back_emf_damping_n_m_s_per_rad(&self) -> f64 {
        self.torque_constant_n_m_per_a * self.back_emf_v_s_per_rad / self.resistance_ohm
    }

    /// All damping linear in speed: back-EMF plus viscous gear friction, N·m·s/rad.
    pub fn damping_n_m_s_per_rad(&self) -> f64 {
        self.back_emf_damping_n_m_s_per_rad() + self.viscous_friction_n_m_s_per_rad
    }

    /// The load-dependent efficiency `k_t / k_e` (dimensionless): the share of the back-EMF
    /// power `k_e·ω·i` that reaches the gear train.
    pub fn efficiency(&self) -> f64 {
        self.torque_constant_n_m_per_a / self.back_emf_v_s_per_rad
    }

    /// The winding current at no load and full voltage: what turns the gear friction, A.
    pub fn no_load_current_a(&self) -> f64 {
        self.current_a(self.supply_voltage_v, self.full_voltage_speed_rad_s(0.0))
    }

    /// Electrical power drawn from the supply with the winding at `voltage_v` carrying
    /// `current_a`: `U·I_standby + max(0, V·i)`, W. Regenerated power (`V·i < 0`) is not returned
    /// to the supply.
    pub fn supply_power_w(&self, voltage_v: f64, current_a: f64) -> f64 {
        self.supply_voltage_v * self.standby_current_a + (voltage_v * current_a).max(0.0)
    }

    /// The steady forward speed at full supply voltage against a load torque `load_n_m` at the
    /// output (gear friction included), rad/s: where `k_t (U − k_e ω)/R = load + τ_c + b_v ω`.
    pub fn full_voltage_speed_rad_s(&self, load_n_m: f64) -> f64 {
        let drive = self.torque_constant_n_m_per_a / self.resistance_ohm;
        (drive * self.supply_voltage_v - load_n_m - self.coulomb_friction_n_m)
            / self.damping_n_m_s_per_rad()
    }

    /// The steady winding current and voltage that hold output speed `speed_rad_s > 0` against
    /// `load_n_m` (gear friction included): `i = (load + τ_c + b_v ω)/k_t`, `V = R·i + k_e·ω`.
    pub fn steady_current_and_voltage(&self, load_n_m: f64, speed_rad_s: f64) -> (f64, f64) {
        let current_a =
            (load_n_m + self.gear_friction_n_m(speed_rad_s)) / self.torque_constant_n_m_per_a;
        (
            current_a,
            self.resistance_ohm * current_a + self.back_emf_v_s_per_rad * speed_rad_s,
        )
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
    fn waffle_pi_sidecar_matches_the_built_in_xm430() {
        let text = include_str!("../../../robots/turtlebot3_waffle_pi.motors.toml");
        let parsed = MotorConstants::from_toml_str(text, "turtlebot3_waffle_pi.motors.toml");
        assert_eq!(parsed.ok(), Some(MotorConstants::xm430_w210_t()));
    }

    #[test]
    fn fitted_constants_reproduce_the_datasheet() {
        let motor = DcMotor::from_constants(&MotorConstants::xl430_w250_t());
        // By hand: winding stall current 1.3 − 0.052 = 1.248 A; k_t = (1.4 + 0.05)/1.248;
        // i_nl = (0.05 + 0.007·5.969)/k_t; k_e = (11.1 − R·i_nl)/5.969.
        let r = 11.1 / 1.248;
        let kt = 1.45 / 1.248;
        let i_nl = (0.05 + 0.007 * 5.969) / kt;
        let ke = (11.1 - r * i_nl) / 5.969;
        assert!((motor.resistance_ohm - r).abs() < 1e-12);
        assert!((motor.torque_constant_n_m_per_a - kt).abs() < 1e-12);
        assert!((motor.back_emf_v_s_per_rad - ke).abs() < 1e-12);
        assert!((i_nl - 0.07900).abs() < 1e-5 && (ke - 1.74190).abs() < 1e-5);
        // Stall: the published output torque (the motor's 1.45 N m less the gear's Coulomb
        // 0.05 N m held at standstill) and stall current (standby included).
        assert!((motor.motor_torque_n_m(11.1, 0.0) - 0.05 - 1.4).abs() < 1e-12);
        assert!((motor.current_a(11.1, 0.0) + 0.052 - 1.3).abs() < 1e-12);
        // No load: zero output torque at 57 rpm, the no-load current turning the friction.
        assert!(motor.torque_n_m(11.1, 5.969).abs() < 1e-12);
        assert!((motor.full_voltage_speed_rad_s(0.0) - 5.969).abs() < 1e-12);
        assert!((motor.no_load_current_a() - i_nl).abs() < 1e-12);
        assert!((motor.efficiency() - kt / ke).abs() < 1e-12);
        assert!((motor.damping_n_m_s_per_rad() - (kt * ke / r + 0.007)).abs() < 1e-12);
        let (i, v) = motor.steady_current_and_voltage(0.01, 3.0);
        assert!((i - (0.01 + 0.05 + 0.021) / kt).abs() < 1e-12);
        assert!((v - (r * i + ke * 3.0)).abs() < 1e-12);
    }

    #[test]
    fn presets_round_trip_through_the_sidecar_template() {
        for (name, constants, _) in MotorConstants::presets() {
            let text = constants.to_sidecar_toml();
            let parsed = MotorConstants::from_toml_str(&text, name)
                .unwrap_or_else(|e| panic!("{name}: {e}\n{text}"));
            assert_eq!(parsed, constants, "{name}");
            assert_eq!(MotorConstants::preset(name), Some(constants));
        }
        assert_eq!(MotorConstants::preset("xl430"), None);
    }

    #[test]
    fn the_xm430_preset_reproduces_its_published_figures() {
        let motor = DcMotor::from_constants(&MotorConstants::xm430_w210_t());
        assert!((motor.resistance_ohm - 11.1 / 2.06).abs() < 1e-12);
        assert!((motor.torque_constant_n_m_per_a - 2.8 / 2.06).abs() < 1e-12);
        // Stall 2.7 N m at 2.1 A, no load at 70 rpm, all at 11.1 V.
        assert!((motor.motor_torque_n_m(11.1, 0.0) - 0.1 - 2.7).abs() < 1e-12);
        assert!((motor.current_a(11.1, 0.0) + 0.040 - 2.1).abs() < 1e-12);
        assert!(motor.torque_n_m(11.1, 7.330).abs() < 1e-12);
        // The PI zero sits on the back-EMF pole of a Waffle Pi wheel (J = 5.52e-3 kg m^2).
        let c = MotorConstants::xm430_w210_t();
        let j = 1.0e-7 * 212.6f64.powi(2) + 2.07e-5 + 0.9 * 0.033f64.powi(2);
        let b = motor.damping_n_m_s_per_rad();
        let zero = c.velocity_ki_v_per_rad / c.velocity_kp_v_per_rad_s;
        assert!((zero - b / j).abs() / (b / j) < 0.01, "{zero} vs {}", b / j);
        let bandwidth = c.velocity_kp_v_per_rad_s * motor.torque_constant_n_m_per_a
            / (motor.resistance_ohm * j);
        assert!((bandwidth - 25.0).abs() < 0.5, "{bandwidth}");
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
