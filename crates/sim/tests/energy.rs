//! The energy model of the simulated Burger: an energy balance worked out from the telemetry's
//! kinematics, convergence of the motion energy with the physics rate, low physics rates,
//! current and acceleration limits. Expectations are derived in each test, not read off the
//! simulator.

use antnav_robot::DiffDriveModel;
use antnav_sim::{
    DriveCommand, PEAK_POWER_WINDOW_S, Sim, SimConfig, SimObserver, SimStep, TrajectorySummary,
};
use antnav_world::Shape;
use nalgebra::{Isometry2, Point2, Vector2};

mod common;
use common::{burger, world};

fn at(physics_hz: f64) -> SimConfig {
    SimConfig {
        physics_hz,
        ..SimConfig::default()
    }
}

fn unicycle(v_m_s: f64, omega_rad_s: f64) -> DriveCommand {
    DriveCommand::Unicycle { v_m_s, omega_rad_s }
}

/// The standard stop-go-spin script: 0.2 m/s for 3 s, stop 1 s, spin 2.0 rad/s for 2 s,
/// stop 1 s, 0.1 m/s for 3 s, stop 1 s (11 s).
fn stop_go_spin(t: f64) -> DriveCommand {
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
    obstacles: Vec<Shape>,
    config: SimConfig,
    duration_s: f64,
    command: impl FnMut(f64) -> DriveCommand,
) -> (TrajectorySummary, Vec<SimStep>) {
    run_model(&burger(), obstacles, config, duration_s, command)
}

fn run_model(
    model: &DiffDriveModel,
    obstacles: Vec<Shape>,
    config: SimConfig,
    duration_s: f64,
    command: impl FnMut(f64) -> DriveCommand,
) -> (TrajectorySummary, Vec<SimStep>) {
    let mut sim = Sim::new(&world(obstacles), model, Isometry2::identity(), config)
        .unwrap_or_else(|e| panic!("{e}"));
    let mut summary = TrajectorySummary::new(Isometry2::identity());
    let mut steps = Vec::new();
    sim.run(duration_s, command, &mut |s: &SimStep| {
        summary.on_step(s);
        steps.push(s.clone());
    });
    (summary, steps)
}

/// Energy balance of a start, a cruise and a turn onto an arc, at 1000 Hz (one servo period
/// per step, so each step's telemetry is one period). The electrical power the windings take,
/// `V·i`, must equal, summed over the steps, the copper loss `i²R`, the motor's
/// load-dependent loss `(k_e − k_t)·ω·i`, the gear friction `(τ_c + b_v|ω|)|ω|`, the tyre
/// rolling resistance `c_rr·N·r·|ω|`, the caster's sliding loss `c·N·|v_caster|` and the
/// kinetic energy gained (body translation and yaw, both wheels' spin with the reflected
/// rotor). The constants are the datasheet's and the sidecar's, fitted here by hand.
///
/// Over the start and cruise (no braking) the reported motion energy equals that sum within
/// 0.2 % (the discrete integration's own dissipation: 0.09 % measured). Turning onto the arc
/// brakes the inner wheel, whose regenerated power the supply does not take back: there the
/// motion energy exceeds the signed winding energy `Σ V·i·dt`, and the signed balance still
/// holds within 0.2 %.
#[test]
fn motion_energy_balances_losses_and_kinetic_energy() {
    let model = burger();
    let config = at(1000.0);
    let (_, steps) = run(vec![], config.clone(), 4.0, |t| {
        if t < 2.0 {
            unicycle(0.15, 0.0)
        } else {
            unicycle(0.12, 0.6)
        }
    });
    let (u, standby_a) = (11.1, 0.052);
    let r_ohm = u / (1.3 - standby_a);
    let kt = (1.4 + 0.05) / (1.3 - standby_a);
    let ke = (u - r_ohm * (0.05 + 0.007 * 5.969) / kt) / 5.969;
    let normal_n = model.mass_kg * config.gravity_m_s2 / 3.0;
    let r = model.wheel_radius_m;
    let wheel_inertia = model.left_wheel.spin_inertia_kg_m2 + 1.0e-7 * 258.5 * 258.5;
    let caster_from_base = model.casters_base_m[0].coords;
    let com = model.com_base_m.coords;
    let kinetic_j = |s: &SimStep| {
        let t = s.twist;
        // Centre-of-mass velocity from the base origin's.
        let v_com = Vector2::new(
            t.forward_m_s - t.yaw_rate_rad_s * com.y,
            t.lateral_m_s + t.yaw_rate_rad_s * com.x,
        );
        0.5 * model.mass_kg * v_com.norm_squared()
            + 0.5 * model.yaw_inertia_about_com_kg_m2 * t.yaw_rate_rad_s.powi(2)
            + s.wheels
                .iter()
                .map(|w| 0.5 * wheel_inertia * w.speed_rad_s.powi(2))
                .sum::<f64>()
    };

    // (reported motion energy, signed winding energy, losses) per phase.
    let mut phases = [[0.0; 3]; 2];
    for s in &steps {
        let phase = &mut phases[usize::from(s.time_s > 2.0 + 1e-9)];
        phase[0] += s.power_motion_w * s.dt_s;
        for w in &s.wheels {
            // The step's mean speed, from its mean current: V − R·i = k_e·ω.
            let omega = (w.voltage_v - w.current_a * r_ohm) / ke;
            let i = w.current_a;
            phase[1] += s.dt_s * w.voltage_v * i;
            phase[2] += s.dt_s
                * (i * i * r_ohm
                    + (ke - kt) * omega * i
                    + (0.05 + 0.007 * omega.abs()) * omega.abs()
                    + config.tyre_rolling_resistance_coeff * normal_n * r * omega.abs());
        }
        // The caster slides whenever the robot moves: its point's speed in the plane.
        let t = s.twist;
        let caster_v = Vector2::new(
            t.forward_m_s - t.yaw_rate_rad_s * caster_from_base.y,
            t.lateral_m_s + t.yaw_rate_rad_s * caster_from_base.x,
        );
        phase[2] += s.dt_s * config.caster_resistance_coeff * normal_n * caster_v.norm();
    }
    let at_2s = &steps[1999];
    let kinetic_gain_j = [
        kinetic_j(at_2s),
        kinetic_j(&steps[steps.len() - 1]) - kinetic_j(at_2s),
    ];
    let [straight, arc] = phases;
    // Start and cruise: no braking, the reported motion energy is the whole balance.
    let accounted_j = straight[2] + kinetic_gain_j[0];
    assert!(straight[0] > 2.0, "{straight:?}");
    assert!(
        ((straight[0] - accounted_j) / straight[0]).abs() < 0.002,
        "motion {} J vs losses {} J + kinetic {} J",
        straight[0],
        straight[2],
        kinetic_gain_j[0]
    );
    // The arc: the inner wheel brakes (kinetic energy falls), the signed balance holds, and the
    // reported energy is at least the losses.
    assert!(kinetic_gain_j[1] < 0.0, "{kinetic_gain_j:?}");
    let signed_accounted_j = arc[2] + kinetic_gain_j[1];
    assert!(
        ((arc[1] - signed_accounted_j) / arc[1]).abs() < 0.002,
        "signed {} J vs losses {} J + kinetic {} J",
        arc[1],
        arc[2],
        kinetic_gain_j[1]
    );
    // Dropping the regenerated power only adds: the reported motion energy exceeds the signed.
    assert!(arc[0] > arc[1], "{arc:?}");
}

/// The stop-go-spin script's motion energy at 20, 50, 100, 200 and 400 Hz is within 0.2 % of
/// its 1000 Hz value (the servo loop runs its own 1 ms period at every rate; the acceptance
/// bound is 2 %), and the standby energy is the same 2 × 11.1 V × 0.052 A × 11 s at every rate.
#[test]
fn motion_energy_converges_with_the_physics_rate() {
    let (reference, _) = run(vec![], at(1000.0), 11.0, stop_go_spin);
    assert!(reference.energy_motion_j > 5.0);
    for hz in [20.0, 50.0, 100.0, 200.0, 400.0] {
        let (s, _) = run(vec![], at(hz), 11.0, stop_go_spin);
        let relative = s.energy_motion_j / reference.energy_motion_j - 1.0;
        assert!(
            relative.abs() < 0.002,
            "{hz} Hz: {} J vs {} J at 1000 Hz",
            s.energy_motion_j,
            reference.energy_motion_j
        );
        assert!((s.energy_standby_j - 2.0 * 11.1 * 0.052 * 11.0).abs() < 1e-9);
    }
    // Far below any rate worth using, the model still works: 1 and 5 Hz within 1 % (-0.6 % and
    // -0.4 % measured).
    for hz in [1.0, 5.0] {
        let (s, _) = run(vec![], at(hz), 11.0, stop_go_spin);
        let relative = s.energy_motion_j / reference.energy_motion_j - 1.0;
        assert!(relative.abs() < 0.01, "{hz} Hz: {} J", s.energy_motion_j);
    }
}

/// At 20 Hz physics the commanded 0.2 m/s settles at the same motor-limited speed as at
/// 200 Hz (0.19644 m/s, 1.8 % under the command, which the motor cannot reach) to 1e-6
/// relative, and a 2.0 rad/s spin reaches 2.0 rad/s to 1e-6.
#[test]
fn twenty_hertz_reaches_the_same_speeds() {
    let settled = |hz: f64, command: DriveCommand, yaw: bool| {
        let (_, steps) = run(vec![], at(hz), 4.0, |_| command);
        let s = &steps[steps.len() - 1];
        if yaw {
            s.twist.yaw_rate_rad_s
        } else {
            s.speed_m_s()
        }
    };
    let fine = settled(200.0, unicycle(0.2, 0.0), false);
    let coarse = settled(20.0, unicycle(0.2, 0.0), false);
    assert!((coarse - fine).abs() < 1e-6 * fine, "{coarse} vs {fine}");
    assert!(coarse > 0.2 * 0.98, "{coarse}");
    let spin = settled(20.0, unicycle(0.0, 2.0), true);
    assert!((spin - 2.0).abs() < 1e-6 * 2.0, "{spin}");
}

/// Full forward to full reverse, and pushing into a wall: no step draws more than the stall
/// current per motor (1.3 A less the 0.052 A standby in the winding). With the profile
/// practically off (1e6 rad/s²) the reversal would put `−U` against the back-EMF
/// (`(−11.1 − 10.3) V / 8.9 Ω` ≈ 2.4 A); the drive's current limit holds it at the stall
/// current, which it then reaches.
#[test]
fn no_step_draws_more_than_stall_current() {
    let stall_winding_a = 1.3 - 0.052;
    let (reverse, _) = run(vec![], at(200.0), 4.0, |t| {
        unicycle(if t < 2.0 { 0.22 } else { -0.22 }, 0.0)
    });
    assert!(
        reverse.peak_winding_current_a <= stall_winding_a * (1.0 + 1e-12),
        "{}",
        reverse.peak_winding_current_a
    );
    assert!(reverse.peak_winding_current_a > 0.3);
    let wall = Shape::Rectangle {
        centre_m: Point2::new(0.31, 0.0),
        half_extents_m: Vector2::new(0.01, 1.0),
        yaw_rad: 0.0,
    };
    let (pushing, steps) = run(vec![wall], at(200.0), 6.0, |_| unicycle(0.2, 0.0));
    assert!(!steps[steps.len() - 1].contacts.is_empty());
    assert!(
        pushing.peak_winding_current_a <= stall_winding_a * (1.0 + 1e-12),
        "{}",
        pushing.peak_winding_current_a
    );
    let mut unprofiled = burger();
    unprofiled.motor.profile_acceleration_rad_s2 = 1e6;
    let (hard, _) = run_model(&unprofiled, vec![], at(200.0), 4.0, |t| {
        unicycle(if t < 2.0 { 0.22 } else { -0.22 }, 0.0)
    });
    assert!(
        hard.peak_winding_current_a <= stall_winding_a * (1.0 + 1e-12),
        "{}",
        hard.peak_winding_current_a
    );
    assert!(
        hard.peak_winding_current_a > 0.95 * stall_winding_a,
        "{}",
        hard.peak_winding_current_a
    );
}

/// The peak power is stated over its window: 10 ms (two steps) at 200 Hz, one step at 20 Hz;
/// at 200 Hz the windowed peak is at most the one-step peak.
#[test]
fn peak_power_is_stated_with_its_window() {
    let (fine, _) = run(vec![], at(200.0), 2.0, |_| unicycle(0.2, 0.0));
    assert!((fine.peak_power_window_s - PEAK_POWER_WINDOW_S).abs() < 1e-15);
    assert!(fine.peak_power_w <= fine.max_power_w && fine.peak_power_w > 2.0 * 11.1 * 0.052);
    let (coarse, _) = run(vec![], at(20.0), 2.0, |_| unicycle(0.2, 0.0));
    assert!((coarse.peak_power_window_s - 0.05).abs() < 1e-15);
    assert_eq!(coarse.peak_power_w, coarse.max_power_w);
}

/// The drivetrain's acceleration limit is the servos' profile, 75 rad/s² at the 0.033 m wheel:
/// 2.475 m/s² forward and 2·2.475/0.16 = 30.9 rad/s² in yaw. A start from rest never exceeds
/// it (step to step), and reaching 99 % of 0.15 m/s takes at least 0.1485/2.475 s.
#[test]
fn accelerations_stay_within_the_profile() {
    let model = burger();
    assert!((model.max_linear_accel_mps2() - 75.0 * 0.033).abs() < 1e-12);
    assert!((model.max_angular_accel_radps2() - 2.0 * 75.0 * 0.033 / 0.16).abs() < 1e-12);
    let (_, steps) = run(vec![], at(200.0), 1.0, |_| unicycle(0.15, 0.0));
    let mut previous = 0.0;
    for s in &steps {
        let accel = (s.speed_m_s() - previous) / s.dt_s;
        assert!(
            accel <= model.max_linear_accel_mps2() * (1.0 + 1e-9),
            "{accel} m/s² at {} s",
            s.time_s
        );
        previous = s.speed_m_s();
    }
    let reached = steps
        .iter()
        .find(|s| s.speed_m_s() >= 0.99 * 0.15)
        .map_or(f64::INFINITY, |s| s.time_s);
    assert!(
        reached >= 0.99 * 0.15 / model.max_linear_accel_mps2(),
        "{reached}"
    );
    assert!(reached < 0.5, "{reached}");
}

/// A spin in place at 1.5 rad/s: the wheels roll at ±1.5·0.08/0.033 rad/s about the axle
/// midpoint, the caster slides on a 0.081 m circle and its resistance `c·N` is balanced by
/// equal and opposite wheel forces `F = c·N·0.081/0.16`. Each servo's motion power is then
/// `V·i` with `i = (r·F + c_rr·N·r + τ_c + b_v·ω)/k_t`, `V = R·i + k_e·ω` (worked out here
/// from the datasheet and the sidecar); the simulator's steady power matches it to 1e-6 and
/// holds within a 1e-9 W band.
#[test]
fn spin_power_is_steady_and_follows_the_motor_equations() {
    let model = burger();
    let config = SimConfig::default();
    let (u, standby_a) = (11.1, 0.052);
    let r_ohm = u / (1.3 - standby_a);
    let kt = (1.4 + 0.05) / (1.3 - standby_a);
    let ke = (u - r_ohm * (0.05 + 0.007 * 5.969) / kt) / 5.969;
    let normal_n = model.mass_kg * config.gravity_m_s2 / 3.0;
    let r = model.wheel_radius_m;
    let yaw_rate = 1.5;
    let omega = yaw_rate * 0.08 / r;
    let wheel_force_n = config.caster_resistance_coeff * normal_n * 0.081 / 0.16;
    let current_a = (r * wheel_force_n
        + config.tyre_rolling_resistance_coeff * normal_n * r
        + 0.05
        + 0.007 * omega)
        / kt;
    let voltage_v = r_ohm * current_a + ke * omega;
    let expected_w = 2.0 * voltage_v * current_a;
    let (_, steps) = run(vec![], config, 4.0, |_| unicycle(0.0, yaw_rate));
    let tail = &steps[400..];
    let (lo, hi) = tail
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), s| {
            (lo.min(s.power_motion_w), hi.max(s.power_motion_w))
        });
    assert!(hi - lo < 1e-9, "band {lo}..{hi} W");
    assert!(
        (lo - expected_w).abs() < 1e-6 * expected_w,
        "{lo} W vs {expected_w} W"
    );
    let last = &steps[steps.len() - 1];
    assert!((last.twist.yaw_rate_rad_s - yaw_rate).abs() < 1e-6 * yaw_rate);
}
