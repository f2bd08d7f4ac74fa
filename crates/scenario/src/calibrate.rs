//! Energy constants measured, not typed: drive the simulated robot and read off the constants
//! of the paper's analytic energy (Eq. 24–28).
//!
//! [`calibrate`] runs three short scripts on an empty floor, each from rest:
//! - cruise: the commanded forward speed for [`CalibrationScript::settle_s`] +
//!   [`CalibrationScript::measure_s`]; the mean power and speed over the measuring window are
//!   `U·I` of Eq. 25 and `v` of `t_L = L / v`;
//! - spin: the commanded yaw rate in place, likewise: `P` of Eq. 28 and `ω` of `t_θ = θ / ω`;
//! - stop-and-go: cruise, stop, cruise again. The energy of the stop-and-go beyond what the
//!   same distance at cruise and the rest of the time at standstill would cost is `μ2` of
//!   Eq. 24 (the price of one stop to turn in place).
//!
//! `μ1` (per radian of heading change) stays 0: `E_θ = P·θ/ω` already charges every radian
//! turned in place, and a non-zero `μ1` would count rotation twice.

use std::sync::{Arc, Mutex};

use antnav_metrics::RobotEnergyConstants;
use antnav_robot::DiffDriveModel;
use antnav_sim::{DriveCommand, EnergyScope, Sim, SimConfig};
use antnav_world::{Bounds, World};
use nalgebra::{Isometry2, Point2};
use serde::Serialize;

use crate::ScenarioError;
use crate::energy::PowerParts;

/// Durations of the calibration scripts, s.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CalibrationScript {
    /// Time from rest before the measuring window opens. Default 2 s (the Burger reaches its
    /// cruise speed in about 0.1 s; the window opens long after).
    pub settle_s: f64,
    /// Length of the measuring window. Default 3 s.
    pub measure_s: f64,
    /// Length of the stop in the stop-and-go script. Default 1 s.
    pub stop_s: f64,
}

impl Default for CalibrationScript {
    fn default() -> Self {
        Self {
            settle_s: 2.0,
            measure_s: 3.0,
            stop_s: 1.0,
        }
    }
}

/// Mean power of each part over a window, W.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct MeanPower {
    /// Above the servos' standby.
    pub motion_w: f64,
    /// Servo standby.
    pub standby_w: f64,
    /// Other electronics.
    pub baseline_w: f64,
}

impl MeanPower {
    /// The mean power counted on `basis`.
    pub fn on(&self, basis: EnergyScope) -> f64 {
        PowerParts {
            motion_w: self.motion_w,
            standby_w: self.standby_w,
            baseline_w: self.baseline_w,
        }
        .on(basis)
    }
}

/// What [`calibrate`] measured.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct EnergyCalibration {
    /// Supply voltage of the motors, V (`U` of Eq. 25).
    pub supply_voltage_v: f64,
    /// Commanded forward speed of the cruise script, m/s.
    pub commanded_speed_mps: f64,
    /// Measured steady forward speed (`v` of `t_L = L / v`), m/s.
    pub cruise_speed_mps: f64,
    /// Mean power while cruising.
    pub cruise_power: MeanPower,
    /// Commanded yaw rate of the spin script, rad/s.
    pub commanded_rate_radps: f64,
    /// Measured steady yaw rate in place (`ω` of `t_θ = θ / ω`), rad/s.
    pub spin_rate_radps: f64,
    /// Mean power while spinning in place.
    pub spin_power: MeanPower,
    /// Mean power standing still.
    pub rest_power: MeanPower,
    /// Extra energy of one stop-and-go on each basis, J: motion, servos, all (`μ2`).
    pub stop_go_extra_j: [f64; 3],
    /// The scripts' durations.
    pub script: CalibrationScript,
}

impl EnergyCalibration {
    /// The constants of Eq. 24–28 on `basis`: `U` the supply voltage, `I` the cruise power
    /// over `U`, `v` and `ω` as measured, `P` the spin power, `μ1 = 0`, `μ2` the stop-and-go
    /// extra energy (never below 0).
    pub fn constants(&self, basis: EnergyScope) -> RobotEnergyConstants {
        let index = EnergyScope::ALL
            .iter()
            .position(|&b| b == basis)
            .unwrap_or(1);
        RobotEnergyConstants {
            voltage_v: self.supply_voltage_v,
            translate_current_a: self.cruise_power.on(basis) / self.supply_voltage_v,
            speed_m_per_s: self.cruise_speed_mps,
            rotate_power_w: self.spin_power.on(basis),
            rotate_speed_rad_per_s: self.spin_rate_radps,
            mu1_j_per_rad: 0.0,
            mu2_j_per_turn: self.stop_go_extra_j[index].max(0.0),
        }
    }
}

/// Calibrations already measured, shared by the runs of a process so that a robot is driven
/// through the scripts once for each pair of speeds, however many runs use it.
///
/// An entry is keyed by everything a calibration depends on: the robot model (every field, as
/// read from its URDF and sidecar, so two robots from the same files share an entry), the
/// simulator settings, the commanded speed and rate, and the script. A calibration is a
/// deterministic function of those, so an entry is what [`calibrate`] would compute again.
/// Cloning shares the cache; [`Default`] starts an empty one.
#[derive(Debug, Clone, Default)]
pub struct Calibrations {
    entries: Arc<Mutex<Vec<(CalibrationKey, EnergyCalibration)>>>,
}

/// What a calibration depends on.
#[derive(Debug, Clone, PartialEq)]
struct CalibrationKey {
    model: DiffDriveModel,
    sim: SimConfig,
    speed_mps: f64,
    rate_radps: f64,
    script: CalibrationScript,
}

impl Calibrations {
    /// [`calibrate`], measured once per key and then read from the cache.
    pub fn calibrate(
        &self,
        model: &DiffDriveModel,
        sim_config: &SimConfig,
        commanded_speed_mps: f64,
        commanded_rate_radps: f64,
        script: CalibrationScript,
    ) -> Result<EnergyCalibration, ScenarioError> {
        let key = CalibrationKey {
            model: model.clone(),
            sim: sim_config.clone(),
            speed_mps: commanded_speed_mps,
            rate_radps: commanded_rate_radps,
            script,
        };
        if let Some(found) = self.find(&key) {
            return Ok(found);
        }
        // Measured outside the lock: parallel runs of other robots go on meanwhile, and two
        // runs that race on one key compute the same value.
        let measured = calibrate(
            model,
            sim_config,
            commanded_speed_mps,
            commanded_rate_radps,
            script,
        )?;
        if let Ok(mut entries) = self.entries.lock()
            && !entries.iter().any(|(k, _)| *k == key)
        {
            entries.push((key, measured));
        }
        Ok(measured)
    }

    /// How many calibrations were measured.
    pub fn len(&self) -> usize {
        self.entries.lock().map_or(0, |e| e.len())
    }

    /// Whether none was measured yet.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    fn find(&self, key: &CalibrationKey) -> Option<EnergyCalibration> {
        let entries = self.entries.lock().ok()?;
        entries.iter().find(|(k, _)| k == key).map(|(_, c)| *c)
    }
}

/// An obstacle-free floor far larger than any script drives.
fn empty_floor() -> World {
    World {
        name: "calibration floor".into(),
        bounds: Bounds {
            min_m: Point2::new(-50.0, -50.0),
            max_m: Point2::new(50.0, 50.0),
        },
        resolution_m: antnav_world::DEFAULT_RESOLUTION_M,
        obstacles: Vec::new(),
    }
}

/// Running sums over a window of steps.
#[derive(Debug, Default)]
struct Window {
    time_s: f64,
    energy: [f64; 3],
    forward_m: f64,
    turned_rad: f64,
}

impl Window {
    fn add(&mut self, step: &antnav_sim::SimStep) {
        let p = PowerParts::of(step);
        self.time_s += step.dt_s;
        self.energy[0] += p.motion_w * step.dt_s;
        self.energy[1] += p.standby_w * step.dt_s;
        self.energy[2] += p.baseline_w * step.dt_s;
        self.forward_m += step.twist.forward_m_s * step.dt_s;
        self.turned_rad += step.twist.yaw_rate_rad_s * step.dt_s;
    }

    fn mean_power(&self) -> MeanPower {
        MeanPower {
            motion_w: self.energy[0] / self.time_s,
            standby_w: self.energy[1] / self.time_s,
            baseline_w: self.energy[2] / self.time_s,
        }
    }

    fn on(&self, scope: EnergyScope) -> f64 {
        scope.power_w(self.energy[0], self.energy[1], self.energy[2])
    }
}

/// Runs `command` from rest for `skip_s`, then returns the sums over the next `window_s`.
fn measure(
    sim: &mut Sim,
    command: DriveCommand,
    skip_s: f64,
    window_s: f64,
) -> Result<Window, ScenarioError> {
    let dt = sim.dt_s();
    let skip = (skip_s / dt).round() as u64;
    let take = ((window_s / dt).round() as u64).max(1);
    for _ in 0..skip {
        sim.step(command);
    }
    let mut w = Window::default();
    for _ in 0..take {
        let s = sim.step(command);
        if !s.contacts.is_empty() {
            return Err(ScenarioError::bad_input(
                "calibration",
                "the robot touched an obstacle on the empty calibration floor",
            ));
        }
        w.add(&s);
    }
    Ok(w)
}

/// Drives `model` on an empty floor with `sim_config` and measures the constants of Eq. 24–28
/// at the commanded cruise speed and spin rate (those the tracker will command).
pub fn calibrate(
    model: &DiffDriveModel,
    sim_config: &SimConfig,
    commanded_speed_mps: f64,
    commanded_rate_radps: f64,
    script: CalibrationScript,
) -> Result<EnergyCalibration, ScenarioError> {
    for (name, v) in [
        ("calibration speed", commanded_speed_mps),
        ("calibration yaw rate", commanded_rate_radps),
        ("calibration settle_s", script.settle_s),
        ("calibration measure_s", script.measure_s),
        ("calibration stop_s", script.stop_s),
    ] {
        if !(v.is_finite() && v > 0.0) {
            return Err(ScenarioError::bad_input(
                name,
                format!("{v} must be a finite positive number"),
            ));
        }
    }
    let world = empty_floor();
    let new_sim = || Sim::new(&world, model, Isometry2::identity(), sim_config.clone());
    let cruise = DriveCommand::Unicycle {
        v_m_s: commanded_speed_mps,
        omega_rad_s: 0.0,
    };
    let spin = DriveCommand::Unicycle {
        v_m_s: 0.0,
        omega_rad_s: commanded_rate_radps,
    };

    let mut sim = new_sim()?;
    let rest = measure(
        &mut sim,
        DriveCommand::STOP,
        script.settle_s,
        script.measure_s,
    )?;
    let mut sim = new_sim()?;
    let cruising = measure(&mut sim, cruise, script.settle_s, script.measure_s)?;
    let mut sim = new_sim()?;
    let spinning = measure(&mut sim, spin, script.settle_s, script.measure_s)?;

    // Stop-and-go: settle at cruise, then stop for stop_s and cruise again until the same
    // time as the stop has passed once more (so the robot is back at cruise speed).
    let mut sim = new_sim()?;
    measure(&mut sim, cruise, script.settle_s, script.measure_s)?;
    let stopping = measure(&mut sim, DriveCommand::STOP, 0.0, script.stop_s)?;
    let going = measure(&mut sim, cruise, 0.0, script.settle_s)?;
    let cruise_speed_mps = cruising.forward_m / cruising.time_s;
    let distance_m = stopping.forward_m + going.forward_m;
    let time_s = stopping.time_s + going.time_s;
    let cruise_time_s = distance_m / cruise_speed_mps;
    let mut stop_go_extra_j = [0.0; 3];
    for (i, basis) in EnergyScope::ALL.into_iter().enumerate() {
        let spent = stopping.on(basis) + going.on(basis);
        let at_cruise = cruising.on(basis) / cruising.time_s * cruise_time_s;
        let standing = rest.on(basis) / rest.time_s * (time_s - cruise_time_s);
        stop_go_extra_j[i] = spent - at_cruise - standing;
    }
    Ok(EnergyCalibration {
        supply_voltage_v: model.motor.supply_voltage_v,
        commanded_speed_mps,
        cruise_speed_mps,
        cruise_power: cruising.mean_power(),
        commanded_rate_radps,
        spin_rate_radps: spinning.turned_rad / spinning.time_s,
        spin_power: spinning.mean_power(),
        rest_power: rest.mean_power(),
        stop_go_extra_j,
        script,
    })
}
