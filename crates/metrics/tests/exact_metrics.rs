//! The paper's path metrics on hand-computed paths (Eq. 18–31).

use antnav_params::ParamError;
use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI, SQRT_2};

use antnav_grid::path::{
    count_turns, heading_changes_rad, path_length_m, total_heading_change_rad,
};
use antnav_grid::{CellState, GridCoord, OccupancyGrid, distance_transform};
use antnav_metrics::{
    MetricsConfig, ObjectiveWeights, PathMetrics, RobotEnergyConstants, SafetyParams, energy,
    objective, safety_index,
};

fn c(x: usize, y: usize) -> GridCoord {
    GridCoord::new(x, y)
}

/// (0,0) -> (1,0) -> (2,0) -> (3,1) -> (3,2) -> (3,3): moves E, E, NE, N, N.
/// Headings 0, 0, π/4, π/2, π/2; changes 0, π/4, π/4, 0; two turns; Σ|Δφ| = π/2;
/// length 4 + √2 = 5.414213562373095.
fn hand_path() -> Vec<GridCoord> {
    vec![c(0, 0), c(1, 0), c(2, 0), c(3, 1), c(3, 2), c(3, 3)]
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * b.abs().max(1.0)
}

#[test]
fn length_turns_and_headings_of_the_hand_path() {
    let p = hand_path();
    assert_eq!(path_length_m(&p, 1.0), 4.0 + SQRT_2);
    assert_eq!(path_length_m(&p, 0.05), (4.0 + SQRT_2) * 0.05);
    assert_eq!(count_turns(&p), 2);
    assert_eq!(
        heading_changes_rad(&p),
        vec![0.0, FRAC_PI_4, FRAC_PI_4, 0.0]
    );
    assert_eq!(total_heading_change_rad(&p), FRAC_PI_2);
}

#[test]
fn turns_count_every_change_of_direction_and_only_those() {
    // Straight, including a repeated point: no turn.
    assert_eq!(count_turns(&[c(0, 0), c(1, 0), c(1, 0), c(2, 0)]), 0);
    assert_eq!(count_turns(&[c(0, 0)]), 0);
    assert_eq!(count_turns(&[]), 0);
    // Zigzag E, N, E, N: three turns of π/2 each.
    let zig = [c(0, 0), c(1, 0), c(1, 1), c(2, 1), c(2, 2)];
    assert_eq!(count_turns(&zig), 3);
    assert!(close(total_heading_change_rad(&zig), 3.0 * FRAC_PI_2));
    // A reversal E then W is a turn of π (wrapped to +π, not −π).
    let back = [c(0, 0), c(1, 0), c(0, 0)];
    assert_eq!(count_turns(&back), 1);
    assert_eq!(heading_changes_rad(&back), vec![PI]);
    // NW (3π/4) then SW (−3π/4): −3π/2 wraps to +π/2 (a left turn).
    let nw_sw = [c(2, 0), c(1, 1), c(0, 0)];
    assert!(close(heading_changes_rad(&nw_sw)[0], FRAC_PI_2));
}

#[test]
fn long_paths_keep_their_length_exact() {
    // 100 000 steps alternating straight and diagonal: 50 000 + 50 000 √2 exactly as computed
    // from the counts, not drifting by accumulated rounding.
    let mut p = vec![c(0, 0)];
    for i in 0..100_000usize {
        let last = *p.last().unwrap();
        p.push(if i % 2 == 0 {
            c(last.x + 1, last.y)
        } else {
            c(last.x + 1, last.y + 1)
        });
    }
    assert_eq!(path_length_m(&p, 1.0), 50_000.0 + 50_000.0 * SQRT_2);
    // A non-grid step adds its Euclidean length.
    assert_eq!(path_length_m(&[c(0, 0), c(3, 4)], 1.0), 5.0);
}

#[test]
fn safety_index_by_hand() {
    // Clearances 1, 2, ∞ (clamped to 10), 0.5 with R_s = 1.5, ϖ = 1e-6:
    // dangerous: 1 and 0.5 -> D_path = 2; Σ D_min = 1 + 2 + 10 + 0.5 = 13.5;
    // S = 13.5 / (2 + 1e-6) = 6.749996625001687.
    let params = SafetyParams {
        safety_radius_m: 1.5,
        varpi: 1e-6,
    };
    let s = safety_index([1.0, 2.0, f64::INFINITY, 0.5], &params, 10.0).unwrap();
    assert_eq!(s.dangerous_points, 2);
    assert_eq!(s.clearance_sum_m, 13.5);
    assert!(close(s.safety, 6.749996625001687));
    // No dangerous point: S = Σ / ϖ.
    let s = safety_index([3.0, 4.0], &params, 10.0).unwrap();
    assert_eq!(s.dangerous_points, 0);
    assert!(close(s.safety, 7.0e6));
    assert_eq!(
        SafetyParams::for_robot(0.105, 0.05).safety_radius_m,
        0.105 + 0.05
    );
}

#[test]
fn bad_safety_parameters_are_named() {
    for (params, name) in [
        (
            SafetyParams {
                safety_radius_m: -1.0,
                varpi: 1e-6,
            },
            "safety_radius_m",
        ),
        (
            SafetyParams {
                safety_radius_m: 0.5,
                varpi: 0.0,
            },
            "varpi",
        ),
    ] {
        assert!(matches!(
            safety_index([1.0], &params, 1.0),
            Err(ParamError { name: n, .. }) if n == name
        ));
    }
}

/// Round constants for hand computation.
fn hand_constants() -> RobotEnergyConstants {
    RobotEnergyConstants {
        voltage_v: 10.0,
        translate_current_a: 0.5,
        speed_m_per_s: 0.5,
        rotate_power_w: 2.0,
        rotate_speed_rad_per_s: 1.0,
        mu1_j_per_rad: 3.0,
        mu2_j_per_turn: 0.25,
    }
}

#[test]
fn energy_of_the_hand_path() {
    // L = 4 + √2 = 5.414213562373095 m, θ = π/2, N_turn = 2, with U = 10 V, I = 0.5 A,
    // v = 0.5 m/s, P = 2 W, ω = 1 rad/s, μ1 = 3 J/rad, μ2 = 0.25 J:
    // t_L = L / v = 10.82842712474619 s; E_L = U I t_L = 54.14213562373095 J;
    // μ1 θ = 4.71238898038469; μ2 N = 0.5; t_θ = θ / ω = 1.5707963267948966 s;
    // E_θ = P t_θ = 3.141592653589793 J; E = 62.496117257705436 J.
    let p = hand_path();
    let e = energy(
        path_length_m(&p, 1.0),
        total_heading_change_rad(&p),
        count_turns(&p),
        &hand_constants(),
    )
    .unwrap();
    assert!(close(e.t_translate_s, 10.82842712474619));
    assert!(close(e.e_translate_j, 54.14213562373095));
    assert!(close(e.e_heading_term, 4.71238898038469));
    assert_eq!(e.e_turn_count_term, 0.5);
    assert!(close(e.t_rotate_s, FRAC_PI_2));
    assert!(close(e.e_rotate_j, PI));
    assert!(close(e.total, 62.496117257705436));
}

#[test]
fn the_planner_crate_has_no_robot_constants_of_its_own() {
    // The default metrics carry no energy constants: E (Eq. 24-28) and R refuse them until the
    // caller passes the robot's (calibrated on the simulated robot by antnav-scenario).
    let config = MetricsConfig::default();
    assert_eq!(config.energy, None);
    let Err(ParamError { name, reason }) = config.energy_constants() else {
        panic!("absent constants must be refused");
    };
    assert_eq!(name, "energy");
    assert!(reason.contains("calibrate"), "{reason}");
    let g = OccupancyGrid::new(3, 1, 1.0).unwrap();
    let path = [c(0, 0), c(1, 0)];
    assert!(PathMetrics::evaluate_with_clearance(&path, &g, |_| 1.0, &config).is_err());
    let k = hand_constants();
    assert_eq!(
        MetricsConfig::with_energy(k).energy_constants().unwrap(),
        &k
    );
}

#[test]
fn bad_energy_constants_are_named() {
    type Spoil = fn(&mut RobotEnergyConstants);
    let cases: [(Spoil, &str); 3] = [
        (|k| k.speed_m_per_s = 0.0, "speed_m_per_s"),
        (
            |k| k.rotate_speed_rad_per_s = f64::NAN,
            "rotate_speed_rad_per_s",
        ),
        (|k| k.mu2_j_per_turn = -1.0, "mu2_j_per_turn"),
    ];
    for (spoil, name) in cases {
        let mut k = hand_constants();
        spoil(&mut k);
        assert!(matches!(
            energy(1.0, 0.0, 0, &k),
            Err(ParamError { name: n, .. }) if n == name
        ));
    }
}

#[test]
fn objective_by_hand_and_weight_validation() {
    // R = 1·L + 2·(1/S) + 0.5·E + 3·T with L = 5.414213562373095, S = 6.749996625001687,
    // E = 62.496117257705436, T = 0.25: R = 37.70856863567026.
    let w = ObjectiveWeights {
        h_length: 1.0,
        h_safety: 2.0,
        h_energy: 0.5,
        h_time: 3.0,
    };
    let r = objective(
        &w,
        4.0 + SQRT_2,
        6.749996625001687,
        62.496117257705436,
        0.25,
    )
    .unwrap();
    assert!(close(r, 37.70856863567026));
    // Length only: R = L, even when S = 0 (its zero weight drops 1/S = ∞).
    assert_eq!(
        objective(&ObjectiveWeights::length_only(), 7.5, 0.0, 99.0, 3.0).unwrap(),
        7.5
    );
    for name in ["h_length", "h_safety", "h_energy", "h_time"] {
        let mut bad = w;
        match name {
            "h_length" => bad.h_length = -0.1,
            "h_safety" => bad.h_safety = f64::NAN,
            "h_energy" => bad.h_energy = f64::INFINITY,
            _ => bad.h_time = -1.0,
        }
        let err = objective(&bad, 1.0, 1.0, 1.0, 0.0).unwrap_err();
        assert!(
            matches!(&err, ParamError { name: n, .. } if *n == name),
            "{err:?}"
        );
        assert!(err.to_string().contains(name));
    }
    assert!(matches!(
        objective(&w, 1.0, 1.0, 1.0, -2.0),
        Err(ParamError {
            name: "time_term_s",
            ..
        })
    ));
}

/// 5x3 grid with one obstacle at (2, 2); the path runs along the bottom row (0,0) -> (4,0).
/// Clearances (centre to centre, Eq. 23): √8, √5, 2, √5, √8. With R_s = 2.1 only (2,0) is
/// dangerous (D_path = 1); Σ D_min = 2√8 + 2√5 + 2 = 12.12899020449196;
/// S = Σ / (1 + 1e-6) = 12.128978075513885.
fn bottom_row_case() -> (OccupancyGrid, Vec<GridCoord>, MetricsConfig) {
    let mut g = OccupancyGrid::new(5, 3, 1.0).expect("a valid size");
    g.set(c(2, 2), CellState::Occupied)
        .expect("inside the grid");
    let path = (0..5).map(|x| c(x, 0)).collect();
    let config = MetricsConfig {
        safety: SafetyParams {
            safety_radius_m: 2.1,
            varpi: 1e-6,
        },
        energy: Some(hand_constants()),
        weights: ObjectiveWeights::length_only(),
        time_term_s: 0.0,
    };
    (g, path, config)
}

#[test]
fn evaluate_ties_the_metrics_together() {
    let (g, path, config) = bottom_row_case();
    let brute = |p: GridCoord| -> f64 {
        let (x, y) = (p.x as f64 - 2.0, p.y as f64 - 2.0);
        x.hypot(y)
    };
    let m = PathMetrics::evaluate_with_clearance(&path, &g, brute, &config).unwrap();
    assert_eq!(m.length_m, 4.0);
    assert_eq!(m.turns, 0);
    assert_eq!(m.heading_change_rad, 0.0);
    assert_eq!(m.dangerous_points, 1);
    assert!(close(m.safety, 12.128978075513885));
    // E = U I L / v = 10 · 0.5 · 4 / 0.5 = 40 J; nothing else on a straight path.
    assert!(close(m.energy.total, 40.0));
    assert_eq!(m.objective, 4.0);
    // No obstacle: infinite clearances are clamped to the diagonal √(25 + 9) = 5.830951894845301.
    let open = OccupancyGrid::new(5, 3, 1.0).unwrap();
    let m = PathMetrics::evaluate_with_clearance(&path, &open, |_| f64::INFINITY, &config).unwrap();
    assert_eq!(m.dangerous_points, 0);
    assert!(close(m.safety, 5.0 * 34f64.sqrt() / 1e-6));
}

#[test]
fn evaluate_reads_clearances_from_the_distance_transform() {
    // The same hand computation as above, with D_min from the grid's distance transform.
    let (g, path, config) = bottom_row_case();
    let field = distance_transform(&g);
    let m = PathMetrics::evaluate(&path, &g, &field, &config).unwrap();
    assert_eq!(m.dangerous_points, 1);
    assert!(close(m.safety, 12.128978075513885));
    assert!(close(m.energy.total, 40.0));
    // At 0.05 m cells every clearance and length scales by 0.05; S = Σ D_min / (D_path + ϖ)
    // with R_s scaled too keeps D_path = 1.
    let mut fine = OccupancyGrid::new(5, 3, 0.05).unwrap();
    fine.set(c(2, 2), CellState::Occupied).unwrap();
    let scaled = MetricsConfig {
        safety: SafetyParams {
            safety_radius_m: 2.1 * 0.05,
            varpi: 1e-6,
        },
        ..config
    };
    let m = PathMetrics::evaluate(&path, &fine, &distance_transform(&fine), &scaled).unwrap();
    assert_eq!(m.dangerous_points, 1);
    assert!(close(m.safety, 0.05 * 12.12899020449196 / (1.0 + 1e-6)));
    assert!(close(m.length_m, 0.2));
    // A distance field of another map is rejected.
    let other = distance_transform(&OccupancyGrid::new(4, 3, 1.0).unwrap());
    assert!(matches!(
        PathMetrics::evaluate(&path, &g, &other, &config),
        Err(ParamError {
            name: "distance",
            ..
        })
    ));
}

#[test]
fn metrics_serialise_with_their_field_names() {
    let (g, path, config) = bottom_row_case();
    let m = PathMetrics::evaluate(&path, &g, &distance_transform(&g), &config).unwrap();
    let json = serde_json::to_value(m).unwrap();
    for key in [
        "length_m",
        "turns",
        "heading_change_rad",
        "safety",
        "dangerous_points",
        "energy",
        "objective",
    ] {
        assert!(json.get(key).is_some(), "{key} missing from {json}");
    }
    assert_eq!(json["energy"]["e_translate_j"], 40.0);
    assert_eq!(json["turns"], 0);
}

#[test]
fn evaluate_rejects_empty_and_outside_paths() {
    let (g, _, config) = bottom_row_case();
    assert!(matches!(
        PathMetrics::evaluate_with_clearance(&[], &g, |_| 1.0, &config),
        Err(ParamError { name: "path", .. })
    ));
    assert!(matches!(
        PathMetrics::evaluate_with_clearance(&[c(0, 0), c(5, 0)], &g, |_| 1.0, &config),
        Err(ParamError { name: "path", .. })
    ));
}
