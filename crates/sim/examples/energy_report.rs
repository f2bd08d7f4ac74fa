//! Prints the energy model's acceptance figures: the stop-go-spin script's motion energy at
//! several physics rates, the 20 Hz behaviour, energy per metre measured against the model's
//! steady-state equations, peak currents, and the sensitivity of the script's motion energy to
//! each assumed constant at 0.5× and 1.5×.
//!
//! `cargo run --release -p antnav-sim --example energy_report`

use std::path::PathBuf;

use antnav_robot::{DiffDriveModel, load_urdf_file};
use antnav_sim::{DriveCommand, Sim, SimConfig, SimStep, TrajectorySummary};
use antnav_world::{Bounds, World};
use nalgebra::{Isometry2, Point2};

fn burger() -> Result<DiffDriveModel, Box<dyn std::error::Error>> {
    let path =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../robots/turtlebot3_burger.urdf");
    Ok(load_urdf_file(&path)?)
}

fn open_world() -> World {
    World {
        name: "open".to_owned(),
        bounds: Bounds {
            min_m: Point2::new(-10.0, -10.0),
            max_m: Point2::new(10.0, 10.0),
        },
        resolution_m: 0.05,
        obstacles: vec![],
    }
}

/// The standard stop-go-spin script: 0.2 m/s for 3 s, stop 1 s, spin 2.0 rad/s for 2 s,
/// stop 1 s, 0.1 m/s for 3 s, stop 1 s (11 s).
fn script(t: f64) -> DriveCommand {
    let unicycle = |v_m_s, omega_rad_s| DriveCommand::Unicycle { v_m_s, omega_rad_s };
    match t {
        t if t < 3.0 => unicycle(0.2, 0.0),
        t if t < 4.0 => DriveCommand::STOP,
        t if t < 6.0 => unicycle(0.0, 2.0),
        t if t < 7.0 => DriveCommand::STOP,
        t if t < 10.0 => unicycle(0.1, 0.0),
        _ => DriveCommand::STOP,
    }
}

fn run(
    model: &DiffDriveModel,
    config: SimConfig,
    duration_s: f64,
    command: impl FnMut(f64) -> DriveCommand,
) -> Result<(TrajectorySummary, Vec<SimStep>), Box<dyn std::error::Error>> {
    let mut sim = Sim::new(&open_world(), model, Isometry2::identity(), config)?;
    let mut summary = TrajectorySummary::new(Isometry2::identity());
    let mut steps = Vec::new();
    sim.run(duration_s, command, &mut |s: &SimStep| {
        use antnav_sim::SimObserver;
        summary.on_step(s);
        steps.push(s.clone());
    });
    Ok((summary, steps))
}

fn at(hz: f64) -> SimConfig {
    SimConfig {
        physics_hz: hz,
        ..SimConfig::default()
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let model = burger()?;
    let motor = model.dc_motor();
    println!(
        "motor: R {:.4} ohm, k_t {:.5} N m/A, k_e {:.5} V s/rad, no-load current {:.4} A",
        motor.resistance_ohm,
        motor.torque_constant_n_m_per_a,
        motor.back_emf_v_s_per_rad,
        motor.no_load_current_a()
    );

    println!("\n## Script motion energy by physics rate");
    let (reference, _) = run(&model, at(1000.0), 11.0, script)?;
    for hz in [
        1.0, 2.0, 5.0, 10.0, 20.0, 25.0, 50.0, 100.0, 200.0, 400.0, 1000.0,
    ] {
        let (s, _) = run(&model, at(hz), 11.0, script)?;
        println!(
            "{hz:>6} Hz: motion {:.4} J ({:+.2} % of 1000 Hz), standby {:.4} J, peak {:.3} W over {:.0} ms, one-step max {:.3} W, peak |i| {:.3} A",
            s.energy_motion_j,
            100.0 * (s.energy_motion_j / reference.energy_motion_j - 1.0),
            s.energy_standby_j,
            s.peak_power_w,
            1000.0 * s.peak_power_window_s,
            s.max_power_w,
            s.peak_winding_current_a
        );
    }

    println!("\n## 20 Hz against 200 Hz: 0.2 m/s and a 3.0 rad/s spin, mean over 3-5 s");
    for hz in [20.0, 200.0] {
        let (_, steps) = run(&model, at(hz), 5.0, |_| DriveCommand::Unicycle {
            v_m_s: 0.2,
            omega_rad_s: 0.0,
        })?;
        let tail: Vec<_> = steps.iter().filter(|s| s.time_s > 3.0).collect();
        let v = tail.iter().map(|s| s.speed_m_s()).sum::<f64>() / tail.len() as f64;
        let (_, spin) = run(&model, at(hz), 5.0, |_| DriveCommand::Unicycle {
            v_m_s: 0.0,
            omega_rad_s: 3.0,
        })?;
        let tail: Vec<_> = spin.iter().filter(|s| s.time_s > 3.0).collect();
        let w = tail.iter().map(|s| s.twist.yaw_rate_rad_s).sum::<f64>() / tail.len() as f64;
        println!("{hz:>6} Hz: forward {v:.5} m/s, spin {w:.4} rad/s");
    }

    println!("\n## Energy per metre of motion, steady straight driving (mean over 4-8 s)");
    let config = SimConfig::default();
    let normal_n = model.mass_kg * config.gravity_m_s2 / 3.0;
    let r = model.wheel_radius_m;
    for v_cmd in [0.05, 0.1, 0.15, 0.2] {
        let (_, steps) = run(&model, SimConfig::default(), 8.0, |_| {
            DriveCommand::Unicycle {
                v_m_s: v_cmd,
                omega_rad_s: 0.0,
            }
        })?;
        let tail: Vec<_> = steps.iter().filter(|s| s.time_s > 4.0).collect();
        let v = tail.iter().map(|s| s.speed_m_s()).sum::<f64>() / tail.len() as f64;
        let p = tail.iter().map(|s| s.power_motion_w).sum::<f64>() / tail.len() as f64;
        // Per wheel: half the caster's sliding resistance, the tyre's rolling resistance, at r.
        let load_n_m = r
            * (config.caster_resistance_coeff * normal_n / 2.0
                + config.tyre_rolling_resistance_coeff * normal_n);
        let omega = v / r;
        let (i, u) = motor.steady_current_and_voltage(load_n_m, omega);
        let analytic_w = 2.0 * u * i;
        let copper = 2.0 * i * i * motor.resistance_ohm;
        let gear = 2.0 * motor.gear_friction_n_m(omega) * omega;
        let lumped =
            2.0 * (motor.back_emf_v_s_per_rad - motor.torque_constant_n_m_per_a) * omega * i;
        let ground = 2.0 * load_n_m * omega;
        println!(
            "cmd {v_cmd:.2} m/s: v {v:.5} m/s, measured {:.3} J/m ({p:.4} W), analytic {:.3} J/m ({analytic_w:.4} W), {:+.3} %; parts J/m: copper {:.3}, k_e-k_t {:.3}, gear friction {:.3}, caster+tyre {:.3}; standby {:.3} J/m",
            p / v,
            analytic_w / v,
            100.0 * (p / analytic_w - 1.0),
            copper / v,
            lumped / v,
            gear / v,
            ground / v,
            2.0 * motor.supply_voltage_v * motor.standby_current_a / v,
        );
    }

    println!("\n## Peak current: full forward to full reverse (200 Hz and 1000 Hz)");
    for hz in [200.0, 1000.0] {
        let (s, _) = run(&model, at(hz), 4.0, |t| DriveCommand::Unicycle {
            v_m_s: if t < 2.0 { 0.22 } else { -0.22 },
            omega_rad_s: 0.0,
        })?;
        println!(
            "{hz:>6} Hz: peak |i| {:.4} A (+{:.3} A standby; stall {:.3} A), peak power {:.3} W over {:.0} ms, one-step max {:.3} W",
            s.peak_winding_current_a,
            model.motor.standby_current_a,
            model.motor.stall_current_a,
            s.peak_power_w,
            1000.0 * s.peak_power_window_s,
            s.max_power_w
        );
    }
    let (_, steps) = run(&model, at(200.0), 2.0, |_| DriveCommand::Unicycle {
        v_m_s: 0.2,
        omega_rad_s: 0.0,
    })?;
    let t90 = steps
        .iter()
        .find(|s| s.speed_m_s() > 0.9 * 0.1965)
        .map_or(f64::NAN, |s| s.time_s);
    let peak_accel = steps
        .windows(2)
        .map(|w| (w[1].speed_m_s() - w[0].speed_m_s()) / w[1].dt_s)
        .fold(0.0_f64, f64::max);
    println!("start to 90 % of 0.1965 m/s: {t90:.3} s; peak acceleration {peak_accel:.3} m/s^2");
    let (_, steps) = run(&model, at(200.0), 3.0, |t| DriveCommand::Unicycle {
        v_m_s: if t < 2.0 { 0.2 } else { 0.0 },
        omega_rad_s: 0.0,
    })?;
    let x_at_stop = steps[399].world_from_robot.translation.x;
    let x_end = steps[steps.len() - 1].world_from_robot.translation.x;
    let peak_decel = steps
        .windows(2)
        .map(|w| (w[0].speed_m_s() - w[1].speed_m_s()) / w[1].dt_s)
        .fold(0.0_f64, f64::max);
    println!(
        "stop from 0.1964 m/s: {:.2} mm travelled after the command; peak deceleration {peak_decel:.3} m/s^2",
        1000.0 * (x_end - x_at_stop)
    );

    println!("\n## Sensitivity of the script's motion energy (200 Hz) to assumed constants");
    let (base, _) = run(&model, at(200.0), 11.0, script)?;
    println!("baseline {:.4} J", base.energy_motion_j);
    type Tweak = fn(&mut DiffDriveModel, &mut SimConfig, f64);
    let tweaks: [(&str, Tweak); 10] = [
        ("servo_period_s", |_, c, f| c.servo_period_s *= f),
        ("velocity_kp_v_per_rad_s", |m, _, f| {
            m.motor.velocity_kp_v_per_rad_s *= f
        }),
        ("velocity_ki_v_per_rad", |m, _, f| {
            m.motor.velocity_ki_v_per_rad *= f
        }),
        ("rotor_inertia_kg_m2", |m, _, f| {
            m.motor.rotor_inertia_kg_m2 *= f
        }),
        ("gear_coulomb_friction_n_m", |m, _, f| {
            m.motor.gear_coulomb_friction_n_m *= f
        }),
        ("gear_viscous_friction_n_m_s_per_rad", |m, _, f| {
            m.motor.gear_viscous_friction_n_m_s_per_rad *= f
        }),
        ("profile_acceleration_rad_s2", |m, _, f| {
            m.motor.profile_acceleration_rad_s2 *= f
        }),
        ("tyre_rolling_resistance_coeff", |_, c, f| {
            c.tyre_rolling_resistance_coeff *= f
        }),
        ("caster_resistance_coeff", |_, c, f| {
            c.caster_resistance_coeff *= f
        }),
        ("tyre_friction_mu", |_, c, f| c.tyre_friction_mu *= f),
    ];
    for (name, tweak) in tweaks {
        let mut row = Vec::new();
        for factor in [0.5, 1.5] {
            let mut m = model.clone();
            let mut c = at(200.0);
            tweak(&mut m, &mut c, factor);
            let (s, _) = run(&m, c, 11.0, script)?;
            row.push((
                s.energy_motion_j,
                100.0 * (s.energy_motion_j / base.energy_motion_j - 1.0),
            ));
        }
        println!(
            "| `{name}` | {:.3} J ({:+.1} %) | {:.3} J ({:+.1} %) |",
            row[0].0, row[0].1, row[1].0, row[1].1
        );
    }
    Ok(())
}
