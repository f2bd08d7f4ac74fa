//! The colony variants the paper compares with (IAACO, IACO, MAACO, HGA-ACO) through the
//! `Planner` interface: valid paths on random grids with traps, identical outcomes with one and
//! two threads, each distinctive rule visible in the outcome, and pinned outcomes so that a
//! refactor cannot silently turn one variant into another.

// Test helpers fail the test on bad fixtures.
#![allow(clippy::unwrap_used)]

mod common;

use std::path::PathBuf;

use antnav_aco::transition::{direction_order, limit_candidates};
use antnav_aco::{AcoConfig, AcoPlanner, VARIANT_NAMES};
use antnav_grid::io::matrix::read_matrix;
use antnav_grid::numbering::coord_from_paper_number;
use antnav_grid::path::{count_turns, path_length_m};
use antnav_grid::{CellState, DiagonalRule, GridCoord, MOVES, OccupancyGrid};
use antnav_plan::{NoopObserver, PlanOutcome, PlanRequest, Planner};
use rand::rngs::ChaCha8Rng;
use rand::{Rng, SeedableRng};

fn map(name: &str) -> OccupancyGrid {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../worlds")
        .join(name);
    read_matrix(&path).unwrap()
}

fn corners(g: &OccupancyGrid) -> (GridCoord, GridCoord) {
    let n = (g.width() * g.height()) as u64;
    (
        coord_from_paper_number(g.width(), g.height(), 1).unwrap(),
        coord_from_paper_number(g.width(), g.height(), n).unwrap(),
    )
}

fn small(preset: &str, extra: &[(&str, &str)]) -> AcoPlanner {
    let mut o = vec![
        ("ants".to_string(), "12".to_string()),
        ("iterations".to_string(), "15".to_string()),
    ];
    o.extend(extra.iter().map(|(k, v)| (k.to_string(), v.to_string())));
    AcoPlanner::preset_for(preset, &o, &common::pinned_objective()).unwrap()
}

/// FNV-1a, 64 bit (as `aco_regression.rs`).
fn fnv1a(text: &str) -> u64 {
    text.bytes().fold(0xcbf2_9ce4_8422_2325, |h, b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

/// Every step an allowed move under `rule`, no cell twice, the ends right, length and turns
/// as the metrics compute them.
fn assert_valid(
    g: &OccupancyGrid,
    o: &PlanOutcome,
    s: GridCoord,
    t: GridCoord,
    rule: DiagonalRule,
    what: &str,
) {
    assert_eq!(o.path.first(), Some(&s), "{what}");
    assert_eq!(o.path.last(), Some(&t), "{what}");
    let mut seen = std::collections::HashSet::new();
    for c in &o.path {
        assert!(g.is_free(*c), "{what}: occupied cell {c:?}");
        assert!(seen.insert(*c), "{what}: {c:?} visited twice");
    }
    for pair in o.path.windows(2) {
        let (a, b) = (pair[0], pair[1]);
        let m = MOVES
            .iter()
            .find(|m| a.x as i64 + m.dx == b.x as i64 && a.y as i64 + m.dy == b.y as i64)
            .unwrap_or_else(|| panic!("{what}: {a:?} -> {b:?} are not neighbours"));
        assert!(
            g.can_step(a, *m, rule),
            "{what}: illegal step {a:?} -> {b:?}"
        );
    }
    assert!(
        (o.length_m - path_length_m(&o.path, 1.0)).abs() < 1e-9,
        "{what}"
    );
    assert_eq!(o.turns, count_turns(&o.path), "{what}");
}

/// A random `w × h` grid with about 25 % blocks and a few U-shaped traps opening towards the
/// start, corners kept free.
fn random_grid(rng: &mut ChaCha8Rng, w: usize, h: usize) -> OccupancyGrid {
    let mut g = OccupancyGrid::new(w, h, 1.0).unwrap();
    for y in 0..h {
        for x in 0..w {
            if rng.next_u32().is_multiple_of(4) {
                g.set(GridCoord::new(x, y), CellState::Occupied).unwrap();
            }
        }
    }
    for _ in 0..3 {
        let (cx, cy) = (
            2 + rng.next_u32() as usize % (w - 4),
            2 + rng.next_u32() as usize % (h - 4),
        );
        // A U: walls east, north and south of (cx, cy), open to the west.
        for (dx, dy) in [
            (1i64, -1i64),
            (1, 0),
            (1, 1),
            (0, 1),
            (-1, 1),
            (0, -1),
            (-1, -1),
        ] {
            let c = GridCoord::new((cx as i64 + dx) as usize, (cy as i64 + dy) as usize);
            g.set(c, CellState::Occupied).unwrap();
        }
    }
    for c in [GridCoord::new(0, 0), GridCoord::new(w - 1, h - 1)] {
        g.set(c, CellState::Free).unwrap();
    }
    g
}

#[test]
fn every_variant_finds_valid_paths_on_random_grids_with_traps() {
    let mut rng = ChaCha8Rng::seed_from_u64(12);
    let mut planned = 0;
    for trial in 0..12 {
        let g = random_grid(&mut rng, 14, 12);
        let (s, t) = (GridCoord::new(0, 0), GridCoord::new(13, 11));
        for rule in [DiagonalRule::NoCornerCutting, DiagonalRule::CornerCutting] {
            let request = PlanRequest::new(&g, s, t).with_diagonal(rule);
            if antnav_plan::Dijkstra::new()
                .plan(&request, 0, &mut NoopObserver)
                .is_err()
            {
                continue;
            }
            for name in VARIANT_NAMES {
                let o = small(name, &[("ants", "8"), ("iterations", "6")])
                    .plan(&request, trial, &mut NoopObserver)
                    .unwrap_or_else(|e| panic!("{name} trial {trial} {rule}: {e}"));
                assert_valid(&g, &o, s, t, rule, &format!("{name} trial {trial} {rule}"));
                planned += 1;
            }
        }
    }
    assert!(
        planned >= 40,
        "only {planned} plans: too few reachable grids"
    );
}

fn in_pool(threads: usize, f: impl FnOnce() -> PlanOutcome + Send) -> PlanOutcome {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
        .install(f)
}

#[test]
fn one_and_two_threads_give_identical_outcomes() {
    let g = map("sim1_traps_20x20.txt");
    let (s, t) = corners(&g);
    for rule in [DiagonalRule::NoCornerCutting, DiagonalRule::CornerCutting] {
        let request = PlanRequest::new(&g, s, t).with_diagonal(rule);
        for name in VARIANT_NAMES {
            let planner = small(name, &[]);
            let run = || planner.plan(&request, 7, &mut NoopObserver).unwrap();
            assert_eq!(in_pool(1, run), in_pool(2, run), "{name} {rule}");
        }
    }
}

/// The outcome's hash of `preset` with `extra` on the trap map, seed 5.
fn outcome_hash(preset: &str, extra: &[(&str, &str)], rule: DiagonalRule) -> u64 {
    let g = map("sim1_traps_20x20.txt");
    let (s, t) = corners(&g);
    let request = PlanRequest::new(&g, s, t).with_diagonal(rule);
    let o = small(preset, extra)
        .plan(&request, 5, &mut NoopObserver)
        .unwrap();
    fnv1a(&format!("{o:?}"))
}

#[test]
fn every_distinctive_rule_changes_the_outcome() {
    let rule = DiagonalRule::NoCornerCutting;
    let cases: &[(&str, &[(&str, &str)])] = &[
        ("iaaco", &[("heuristic-decay", "false")]),
        ("iaaco", &[("angle-guidance", "false")]),
        ("iaaco", &[("q0-rule", "fixed")]),
        ("iaaco", &[("rho-rule", "fixed")]),
        ("iaaco", &[("best-worst", "false")]),
        ("iaaco", &[("path-index", "false")]),
        ("iaaco", &[("tau-floor", "0")]),
        ("maaco", &[("line-pheromone", "false")]),
        ("maaco", &[("candidate-limit", "0")]),
        ("maaco", &[("maaco-heuristic", "false")]),
        ("maaco", &[("q0-rule", "off")]),
        ("hga-aco", &[("genetic", "false")]),
    ];
    for (preset, off) in cases {
        assert_ne!(
            outcome_hash(preset, &[], rule),
            outcome_hash(preset, off, rule),
            "{preset} with {off:?} gave the same outcome"
        );
    }
    // IACO is IAACO with its three adaptive switches off, nothing else.
    assert_eq!(
        outcome_hash("iaco", &[], rule),
        outcome_hash(
            "iaaco",
            &[
                ("heuristic-decay", "false"),
                ("q0-rule", "fixed"),
                ("rho-rule", "fixed")
            ],
            rule
        )
    );
    // HGA-ACO without its genetic step is the `aco` colony, bit for bit.
    assert_eq!(
        outcome_hash("hga-aco", &[("genetic", "false")], rule),
        outcome_hash("aco", &[], rule)
    );
}

#[test]
fn outcomes_of_the_variants_are_pinned() {
    let mut got = Vec::new();
    for name in VARIANT_NAMES {
        for rule in [DiagonalRule::NoCornerCutting, DiagonalRule::CornerCutting] {
            got.push(outcome_hash(name, &[], rule));
        }
    }
    println!("variants {got:#x?}");
    let want: [u64; 8] = [
        0x3eec5e5043640ce5,
        0x7ec1aa209dbf7c3c,
        0xd548803e8c4fc4d4,
        0xf7401848da4ce866,
        0x44e3c7a4ccdcdf12,
        0xa5be02b018368ba4,
        0x8df1cb7c9dbdae60,
        0x4501381098988395,
    ];
    assert_eq!(got, want);
}

#[test]
fn maaco_moves_only_to_one_of_the_three_cells_closest_to_the_goal_direction() {
    // An open 12×9 grid: no move towards the goal is ever blocked or on the tabu list, so every
    // move of every path must be one of the three closest to the goal direction. β = 0 makes
    // the choice among the candidates a fair draw, so only the candidate set keeps the ants
    // there; one ant, one iteration: the path is that ant's walk.
    let g = OccupancyGrid::new(12, 9, 1.0).unwrap();
    let (s, t) = (GridCoord::new(0, 2), GridCoord::new(11, 8));
    for rule in [DiagonalRule::NoCornerCutting, DiagonalRule::CornerCutting] {
        let request = PlanRequest::new(&g, s, t).with_diagonal(rule);
        for seed in 0..20 {
            let o = small("maaco", &[])
                .plan(&request, seed, &mut NoopObserver)
                .unwrap();
            for pair in o.path.windows(2) {
                let (a, b) = (pair[0], pair[1]);
                let dir = MOVES
                    .iter()
                    .position(|m| {
                        a.x as i64 + m.dx == b.x as i64 && a.y as i64 + m.dy == b.y as i64
                    })
                    .unwrap();
                let to_goal = [t.x as f64 - a.x as f64, t.y as f64 - a.y as f64];
                let allowed = (0..8)
                    .filter(|&d| g.can_step(a, MOVES[d], rule))
                    .fold(0u8, |m, d| m | 1 << d);
                let kept = limit_candidates(allowed, &direction_order(to_goal), 3);
                assert!(
                    kept & (1 << dir) != 0,
                    "{a:?} -> {b:?} is not among the three"
                );
            }
        }
    }
    // Without the limit, some ant strays from the three (the rule is what keeps them there).
    let all = small(
        "maaco",
        &[
            ("candidate-limit", "0"),
            ("beta", "0"),
            ("ants", "1"),
            ("iterations", "1"),
        ],
    );
    let request = PlanRequest::new(&g, s, t);
    let strays = (0..20).any(|seed| {
        let o = all.plan(&request, seed, &mut NoopObserver).unwrap();
        o.path.windows(2).any(|p| {
            let (a, b) = (p[0], p[1]);
            let dir = MOVES
                .iter()
                .position(|m| a.x as i64 + m.dx == b.x as i64 && a.y as i64 + m.dy == b.y as i64)
                .unwrap();
            let to_goal = [t.x as f64 - a.x as f64, t.y as f64 - a.y as f64];
            limit_candidates(0xff, &direction_order(to_goal), 3) & (1 << dir) == 0
        })
    });
    assert!(
        strays,
        "without the limit no path left the three closest moves"
    );
}

#[test]
fn variant_presets_carry_their_tables_parameters() {
    let c = AcoConfig::preset("iaaco").unwrap();
    assert_eq!(
        (c.ants, c.iterations, c.alpha, c.beta, c.q),
        (50, 100, 1.0, 7.0, 2.5)
    );
    let v = &c.variant;
    assert_eq!(
        (v.guidance_exponent, v.exclusion_radius_m, v.q0, v.rho_kappa),
        (7.0, 0.5, 0.15, 0.9)
    );
    assert_eq!(
        (v.k_length, v.k_smooth, v.k_energy, v.tau_floor),
        (0.7, 0.1, 0.2, 0.1)
    );
    assert_eq!((c.delta1, c.delta2, c.angle_weight), (0.1, 0.9, 0.0));
    let m = AcoConfig::preset("maaco").unwrap();
    assert_eq!((m.alpha, m.beta, m.q, m.rho), (1.0, 7.0, 1.0, 0.3));
    let mv = &m.variant;
    assert_eq!(
        (
            mv.w_hmax,
            mv.w_hmin,
            mv.turn_cost_weight,
            mv.q0,
            mv.candidate_limit
        ),
        (0.9, 0.2, 1.0, 0.5, 3)
    );
    let h = AcoConfig::preset("hga-aco").unwrap();
    let hv = &h.variant;
    assert_eq!(
        (
            hv.crossover_rate,
            hv.mutation_rate,
            hv.fitness_a,
            hv.fitness_b,
            hv.fitness_big_a,
            hv.fitness_big_b
        ),
        (0.8, 0.2, 1.0, 70.0, 100.0, 100.0)
    );
    assert_eq!((h.alpha, h.beta, h.q, h.rho), (1.0, 7.0, 1.0, 0.3));
    let mut plain = h.clone();
    plain.variant.genetic = false;
    assert_eq!(plain, AcoConfig::preset("aco").unwrap());
}
