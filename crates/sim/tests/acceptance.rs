//! Acceptance tests of the simulated TurtleBot3 Burger: step responses, walls, power and energy,
//! determinism. Figures the tests pin are stated in each test's comment.

use antnav_robot::{DiffDriveModel, WheelSpeeds};
use antnav_sim::{DriveCommand, Sim, SimConfig, SimError, SimStep};
use antnav_world::Shape;
use nalgebra::{Isometry2, Point2, Vector2};

mod common;
use common::{burger, world};

fn sim_at(obstacles: Vec<Shape>, config: SimConfig, start: Isometry2<f64>) -> Sim {
    Sim::new(&world(obstacles), &burger(), start, config).unwrap_or_else(|e| panic!("{e}"))
}

fn sim(obstacles: Vec<Shape>, config: SimConfig) -> Sim {
    sim_at(obstacles, config, Isometry2::identity())
}

fn forward(v_m_s: f64) -> DriveCommand {
    DriveCommand::Unicycle {
        v_m_s,
        omega_rad_s: 0.0,
    }
}

fn record(
    sim: &mut Sim,
    duration_s: f64,
    command: impl FnMut(f64) -> DriveCommand,
) -> Vec<SimStep> {
    let mut steps = Vec::new();
    sim.run(duration_s, command, &mut |s: &SimStep| {
        steps.push(s.clone())
    });
    steps
}

fn mean(values: impl Iterator<Item = f64>) -> f64 {
    let (sum, n) = values.fold((0.0, 0usize), |(s, n), v| (s + v, n + 1));
    sum / n as f64
}

/// The motor worked out by hand from the published XL430 figures and the sidecar's assumed
/// gear friction (the fit of `antnav_robot::DcMotor`, redone here): `R = U/(I_s − I_0)`,
/// `k_t = (τ_s + τ_c)/(I_s − I_0)`, `k_e = (U − R (τ_c + b_v ω_0)/k_t)/ω_0`.
struct HandMotor {
    r_ohm: f64,
    kt: f64,
    ke: f64,
    coulomb_n_m: f64,
    viscous: f64,
}

fn hand_motor() -> HandMotor {
    let (u, stall_n_m, stall_a, standby_a, no_load_rad_s) = (11.1, 1.4, 1.3, 0.052, 5.969);
    let (coulomb_n_m, viscous) = (0.05, 0.007);
    let r_ohm = u / (stall_a - standby_a);
    let kt = (stall_n_m + coulomb_n_m) / (stall_a - standby_a);
    let ke = (u - r_ohm * (coulomb_n_m + viscous * no_load_rad_s) / kt) / no_load_rad_s;
    HandMotor {
        r_ohm,
        kt,
        ke,
        coulomb_n_m,
        viscous,
    }
}

/// The load torque on each wheel driving straight: half the caster's sliding resistance
/// `c·N` plus the tyre's rolling resistance `c_rr·N`, at the wheel radius, with the weight
/// shared in thirds.
fn straight_load_n_m(model: &DiffDriveModel, config: &SimConfig) -> f64 {
    let normal_n = model.mass_kg * config.gravity_m_s2 / 3.0;
    model.wheel_radius_m
        * (config.caster_resistance_coeff * normal_n / 2.0
            + config.tyre_rolling_resistance_coeff * normal_n)
}

/// The steady straight speed at full supply voltage: where `k_t (U − k_e ω)/R` meets the load,
/// the gear's Coulomb friction and its viscous friction `b_v ω`; the wheels roll, `v = r·ω`.
fn motor_limited_speed_m_s(model: &DiffDriveModel, config: &SimConfig) -> f64 {
    let m = hand_motor();
    let load = straight_load_n_m(model, config);
    let omega =
        (m.kt * 11.1 / m.r_ohm - load - m.coulomb_n_m) / (m.kt * m.ke / m.r_ohm + m.viscous);
    model.wheel_radius_m * omega
}

/// 0.2 m/s commanded for 5 s. 0.2 m/s needs 6.06 rad/s at the wheel, above the 5.969 rad/s
/// limit (57 rpm), so the servo runs at full voltage and settles where the motor's
/// torque-speed line meets the friction and load (0.19644 m/s). The model reaches the hand
/// computation to 1e-6 relative; driving straight the heading stays at zero (to 1e-9 rad).
#[test]
fn straight_at_0p2_settles_at_the_motor_limited_speed() {
    let config = SimConfig::default();
    let model = burger();
    let expected = motor_limited_speed_m_s(&model, &config);
    let mut sim = sim(vec![], config);
    let steps = record(&mut sim, 5.0, |_| forward(0.2));
    assert_eq!(steps.len(), 1000);
    let settled = mean(steps[800..].iter().map(|s| s.speed_m_s()));
    assert!(
        (settled - expected).abs() < 1e-6 * expected,
        "settled {settled} vs {expected}"
    );
    // The loop holds the motor at the full supply voltage.
    let voltage_v = steps[999].wheels[0].voltage_v;
    assert!((voltage_v - 11.1).abs() < 1e-9, "{voltage_v}");
    for s in &steps {
        assert!(
            s.yaw_rad().abs() < 1e-9,
            "heading drift {} at {}",
            s.yaw_rad(),
            s.time_s
        );
        assert!(s.contacts.is_empty());
    }
    let end = steps[999].world_from_robot.translation.vector;
    assert!(end.y.abs() < 1e-9 && end.x > 0.9 && end.x < 1.0, "{end}");
}

/// A pure spin at 2.0 rad/s needs ±4.848 rad/s at the wheels, inside the 5.969 rad/s limit, so
/// the command itself is reachable: the spin settles at 2.0 rad/s to 1e-6 relative and the
/// robot stays in place (0.1 mm).
#[test]
fn pure_spin_reaches_the_commanded_rate() {
    let model = burger();
    let wheels = model.wheel_speeds_from_unicycle(0.0, 2.0);
    assert!(wheels.right_rad_s < model.wheel_limits.max_speed_rad_s);
    assert!((wheels.right_rad_s - 2.0 * 0.08 / 0.033).abs() < 1e-12);
    let mut sim = sim(vec![], SimConfig::default());
    let steps = record(&mut sim, 5.0, |_| DriveCommand::Unicycle {
        v_m_s: 0.0,
        omega_rad_s: 2.0,
    });
    let settled = mean(steps[800..].iter().map(|s| s.twist.yaw_rate_rad_s));
    assert!((settled - 2.0).abs() < 1e-6 * 2.0, "{settled}");
    // The rolling wheels pin the spin's centre to the axle midpoint, the base origin; the
    // contacts' regularising compliance lets it creep 7e-5 m during the spin-up.
    let drift = steps[999].world_from_robot.translation.vector.norm();
    assert!(drift < 1e-4, "the spin drifted {drift} m");
}

/// From full speed (0.22 m/s commanded, clamped to the wheel limit; 0.1964 m/s reached) the
/// robot stops — |v| < 5 mm/s for good — 0.185 s after the stop command (0.5 s allowed). It
/// cannot stop sooner than the servo profile's deceleration allows:
/// (0.1964 − 0.005) m/s / 2.475 m/s² = 0.077 s.
#[test]
fn stops_from_full_speed_within_half_a_second() {
    let mut sim = sim(vec![], SimConfig::default());
    let steps = record(&mut sim, 4.0, |t| {
        if t < 2.0 {
            forward(0.22)
        } else {
            DriveCommand::STOP
        }
    });
    assert!(steps[399].speed_m_s() > 0.19);
    let last_moving = steps
        .iter()
        .rposition(|s| s.speed_m_s().abs() >= 0.005)
        .unwrap_or(0);
    let stop_time_s = steps[last_moving].time_s - 2.0;
    assert!(stop_time_s < 0.5, "stopping took {stop_time_s} s");
    let profile_limited_s = (0.1964 - 0.005) / burger().max_linear_accel_mps2();
    assert!(
        stop_time_s > profile_limited_s,
        "a stop faster than the profile allows: {stop_time_s} s"
    );
    assert!(steps[799].speed_m_s().abs() < 1e-4 && steps[799].twist.yaw_rate_rad_s.abs() < 1e-4);
}

/// A 2 cm wall across the path at x = 1.0. The robot's front (0.038 m ahead of the axle) must
/// stop at the wall — axle at 0.962 m, within rapier's contact tolerance of a millimetre — and
/// a contact with the wall (obstacle 1; obstacle 0 is an unrelated box) is reported, at 200 Hz
/// and at 50 Hz physics. It never passes the wall.
fn drives_into_a_wall(physics_hz: f64) {
    let config = SimConfig {
        physics_hz,
        ..SimConfig::default()
    };
    let obstacles = vec![
        Shape::Rectangle {
            centre_m: Point2::new(-3.0, 3.0),
            half_extents_m: Vector2::new(0.2, 0.2),
            yaw_rad: 0.0,
        },
        Shape::Rectangle {
            centre_m: Point2::new(1.01, 0.0),
            half_extents_m: Vector2::new(0.01, 1.0),
            yaw_rad: 0.0,
        },
    ];
    let mut sim = sim(obstacles, config);
    let steps = record(&mut sim, 8.0, |_| forward(0.2));
    let wall_face_m = 1.0;
    let front_m = 0.038;
    for s in &steps {
        let x = s.world_from_robot.translation.x;
        assert!(
            x + front_m < wall_face_m + 0.002,
            "at {} s the front is at {} m, past the wall",
            s.time_s,
            x + front_m
        );
    }
    let last = &steps[steps.len() - 1];
    let x = last.world_from_robot.translation.x;
    assert!(
        (x + front_m - wall_face_m).abs() < 0.002,
        "stopped at {x} m"
    );
    assert!(last.speed_m_s().abs() < 1e-3);
    assert_eq!(last.contacts.len(), 1, "{:?}", last.contacts);
    let contact = last.contacts[0];
    assert_eq!(contact.obstacle_index, 1);
    assert!(
        (contact.normal_world - Vector2::new(-1.0, 0.0)).norm() < 1e-3,
        "{contact:?}"
    );
    assert!(
        (contact.point_world_m.x - wall_face_m).abs() < 0.002,
        "{contact:?}"
    );
    assert!(contact.impulse_n_s > 0.0);
    let first_contact = steps
        .iter()
        .position(|s| !s.contacts.is_empty())
        .unwrap_or(usize::MAX);
    assert!(first_contact < steps.len());
    // Pushing against the wall: the wheels slip and the motors draw more than when cruising.
    assert!(last.power_w > 2.0, "{}", last.power_w);
}

#[test]
fn wall_stops_the_robot_at_200_hz() {
    drives_into_a_wall(200.0);
}

#[test]
fn wall_stops_the_robot_at_50_hz() {
    drives_into_a_wall(50.0);
}

/// Standing still, each servo draws only its standby current: 2 × 11.1 V × 0.052 A = 1.1544 W,
/// exactly, every step.
#[test]
fn standing_still_draws_the_standby_power_only() {
    let mut sim = sim(vec![], SimConfig::default());
    let steps = record(&mut sim, 2.0, |_| DriveCommand::STOP);
    for s in &steps {
        assert_eq!(s.power_w, 2.0 * 11.1 * 0.052);
        assert_eq!(s.power_standby_w, 2.0 * 11.1 * 0.052);
        assert_eq!(s.power_motion_w, 0.0);
        // The sidecar's other electronics: 2.0 + 1.2 + 0.5 W.
        assert!((s.power_baseline_w - 3.7).abs() < 1e-12);
        assert_eq!(s.wheels[0].current_a, 0.0);
        assert_eq!(s.speed_m_s(), 0.0);
    }
    let last = &steps[steps.len() - 1];
    assert_eq!(last.energy_motion_j, 0.0);
    assert!((last.energy_standby_j - 2.0 * 2.0 * 11.1 * 0.052).abs() < 1e-9);
    assert!((last.energy_baseline_j - 2.0 * 3.7).abs() < 1e-9);
}

/// Steady straight driving at 0.05, 0.1 and 0.15 m/s: each servo's motion power is `V·i`
/// with `i = (load + τ_c + b_v ω)/k_t` and `V = R·i + k_e·ω`, the motor equations worked out
/// by hand ([`hand_motor`]). The simulator matches to 1e-6 relative, and the power is steady
/// (a band under 1e-9 W over the last two seconds).
#[test]
fn steady_power_at_three_speeds_follows_the_motor_equations() {
    let model = burger();
    let config = SimConfig::default();
    let m = hand_motor();
    let load = straight_load_n_m(&model, &config);
    for v_m_s in [0.05, 0.1, 0.15] {
        let mut sim = sim(vec![], config.clone());
        let steps = record(&mut sim, 4.0, |_| forward(v_m_s));
        let omega = v_m_s / model.wheel_radius_m;
        let current_a = (load + m.coulomb_n_m + m.viscous * omega) / m.kt;
        let voltage_v = m.r_ohm * current_a + m.ke * omega;
        let expected_w = 2.0 * voltage_v * current_a;
        let tail = &steps[400..];
        let (lo, hi) = tail
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), s| {
                (lo.min(s.power_motion_w), hi.max(s.power_motion_w))
            });
        assert!(hi - lo < 1e-9, "{v_m_s} m/s: band {lo}..{hi} W");
        assert!(
            (lo - expected_w).abs() < 1e-6 * expected_w,
            "{v_m_s} m/s: {lo} W vs {expected_w} W"
        );
        let last = &steps[steps.len() - 1];
        assert!((last.wheels[0].current_a - current_a).abs() < 1e-6 * current_a);
        assert!((last.speed_m_s() - v_m_s).abs() < 1e-9);
        // The servos' total is motion plus the standby 2 × 11.1 V × 0.052 A.
        assert!((last.power_w - last.power_motion_w - 2.0 * 11.1 * 0.052).abs() < 1e-12);
    }
}

fn mixed_script(t: f64) -> DriveCommand {
    match t {
        t if t < 2.0 => forward(0.2),
        t if t < 4.0 => DriveCommand::Unicycle {
            v_m_s: 0.1,
            omega_rad_s: 0.8,
        },
        t if t < 5.0 => DriveCommand::Unicycle {
            v_m_s: 0.0,
            omega_rad_s: -2.5,
        },
        t if t < 6.0 => DriveCommand::STOP,
        t if t < 8.0 => DriveCommand::Wheels(WheelSpeeds {
            left_rad_s: 3.0,
            right_rad_s: 5.0,
        }),
        _ => forward(0.2),
    }
}

/// Same inputs, same trajectory, bit for bit.
#[test]
fn runs_are_deterministic() {
    let obstacles = vec![Shape::Circle {
        centre_m: Point2::new(0.9, 0.3),
        radius_m: 0.2,
    }];
    let a = record(
        &mut sim(obstacles.clone(), SimConfig::default()),
        12.0,
        mixed_script,
    );
    let b = record(
        &mut sim(obstacles, SimConfig::default()),
        12.0,
        mixed_script,
    );
    assert_eq!(a, b);
    assert!(
        a.iter().any(|s| !s.contacts.is_empty()),
        "the script should touch the obstacle"
    );
}

/// In open space the simulator integrates the free body itself; stepping rapier every step
/// instead gives the same trajectory to f32 precision.
#[test]
fn open_space_integration_matches_rapier() {
    let ours = record(&mut sim(vec![], SimConfig::default()), 10.0, mixed_script);
    let config = SimConfig {
        always_step_rapier: true,
        ..SimConfig::default()
    };
    let rapier = record(&mut sim(vec![], config), 10.0, mixed_script);
    for (a, b) in ours.iter().zip(&rapier) {
        let d =
            (a.world_from_robot.translation.vector - b.world_from_robot.translation.vector).norm();
        let dyaw = a
            .world_from_robot
            .rotation
            .angle_to(&b.world_from_robot.rotation)
            .abs();
        assert!(
            d < 2e-4 && dyaw < 2e-4,
            "at {} s: {d} m, {dyaw} rad",
            a.time_s
        );
        assert!(
            (a.speed_m_s() - b.speed_m_s()).abs() < 1e-4,
            "at {} s",
            a.time_s
        );
    }
}

/// A concave (L-shaped) obstacle is solid: driving into its inner corner stops at its faces.
#[test]
fn concave_polygon_is_solid() {
    let l_shape = Shape::Polygon {
        vertices_m: vec![
            Point2::new(0.5, -1.0),
            Point2::new(1.5, -1.0),
            Point2::new(1.5, 1.0),
            Point2::new(0.5, 1.0),
            Point2::new(0.5, 0.6),
            Point2::new(1.0, 0.6),
            Point2::new(1.0, -0.6),
            Point2::new(0.5, -0.6),
        ],
    };
    let mut sim = sim(vec![l_shape], SimConfig::default());
    let steps = record(&mut sim, 8.0, |_| forward(0.2));
    let last = &steps[steps.len() - 1];
    let x = last.world_from_robot.translation.x;
    assert!((x + 0.038 - 1.0).abs() < 0.002, "stopped at {x}");
    assert_eq!(last.contacts.first().map(|c| c.obstacle_index), Some(0));
}

/// A wheel-speed command turns on the arc its speeds define: 3 and 5 rad/s give
/// v = 0.033·(3 + 5)/2 = 0.132 m/s, ω = 0.033·(5 − 3)/0.16 = 0.4125 rad/s: the wheels reach
/// their speeds to 1e-6, the twist to 1e-5 (the base origin creeps sideways at 0.27 mm/s on
/// the arc, 1 mm/s allowed).
#[test]
fn wheel_speed_commands_drive_the_arc() {
    let mut sim = sim(vec![], SimConfig::default());
    let steps = record(&mut sim, 3.0, |_| {
        DriveCommand::Wheels(WheelSpeeds {
            left_rad_s: 3.0,
            right_rad_s: 5.0,
        })
    });
    let last = &steps[steps.len() - 1];
    assert!(
        (last.speed_m_s() - 0.132).abs() < 1e-5,
        "{}",
        last.speed_m_s()
    );
    assert!(
        (last.twist.yaw_rate_rad_s - 0.4125).abs() < 1e-5,
        "{}",
        last.twist.yaw_rate_rad_s
    );
    assert!(
        last.twist.lateral_m_s.abs() < 1e-3,
        "{}",
        last.twist.lateral_m_s
    );
    assert!(
        (last.wheels[0].speed_rad_s - 3.0).abs() < 1e-6
            && (last.wheels[1].speed_rad_s - 5.0).abs() < 1e-6
    );
}

#[test]
fn bad_set_ups_are_rejected() {
    let model = burger();
    let box_at_origin = Shape::Rectangle {
        centre_m: Point2::new(0.0, 0.0),
        half_extents_m: Vector2::new(0.3, 0.3),
        yaw_rad: 0.0,
    };
    let err = Sim::new(
        &world(vec![box_at_origin]),
        &model,
        Isometry2::identity(),
        SimConfig::default(),
    )
    .err();
    assert!(
        matches!(err, Some(SimError::StartInCollision { index: 0 })),
        "{err:?}"
    );
    let config = SimConfig {
        physics_hz: 0.0,
        ..SimConfig::default()
    };
    let err = Sim::new(&world(vec![]), &model, Isometry2::identity(), config)
        .err()
        .map(|e| e.to_string());
    assert_eq!(
        err.as_deref(),
        Some("simulation setting `physics_hz` = 0 is out of range")
    );
    let flat = Shape::Circle {
        centre_m: Point2::new(3.0, 0.0),
        radius_m: -1.0,
    };
    let err = Sim::new(
        &world(vec![flat]),
        &model,
        Isometry2::identity(),
        SimConfig::default(),
    )
    .err();
    assert!(
        matches!(err, Some(SimError::BadObstacle { index: 0, .. })),
        "{err:?}"
    );
    let start = Isometry2::new(Vector2::new(f64::NAN, 0.0), 0.0);
    let err = Sim::new(&world(vec![]), &model, start, SimConfig::default()).err();
    assert!(matches!(err, Some(SimError::BadStart { .. })), "{err:?}");
}
