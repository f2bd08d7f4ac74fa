//! Our unit-grid maps in `worlds/`: each header's start and goal cells (Eq. 1 numbering) and
//! its Dijkstra optimum under both diagonal rules are re-computed, so they cannot drift; the
//! trap map catches a greedy walk; and a cheap slice of the acceptance table (the full table,
//! every preset × map × rule × 10 seeds, is `cargo bench -p antnav-aco --bench aco_table`).

// Test helpers fail the test on bad fixtures.
#![allow(clippy::unwrap_used)]

use std::path::{Path, PathBuf};

use antnav_aco::AcoPlanner;
use antnav_grid::io::matrix::read_matrix;
use antnav_grid::numbering::coord_from_paper_number;
use antnav_grid::{DiagonalRule, GridCoord, OccupancyGrid};
use antnav_plan::{Dijkstra, NoopObserver, PlanRequest, Planner};

/// Map, size, start cell, goal cell.
const MAPS: &[(&str, usize, u64, u64)] = &[
    ("sim1_traps_20x20.txt", 20, 1, 400),
    ("sim2_simple_20x20.txt", 20, 1, 400),
    ("sim2_complex_20x20.txt", 20, 1, 400),
    ("sim3_30x30.txt", 30, 1, 900),
    ("sim4_20x20.txt", 20, 381, 20),
];

fn worlds() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../worlds")
}

fn header_value(text: &str, key: &str) -> Option<String> {
    text.lines()
        .filter_map(|l| l.strip_prefix('#'))
        .find_map(|l| Some(l.trim().strip_prefix(key)?.trim().to_string()))
}

struct Map {
    grid: OccupancyGrid,
    start: GridCoord,
    goal: GridCoord,
    optimum_no_cut: f64,
    optimum_cut: f64,
}

fn load(path: &Path) -> Map {
    let text = std::fs::read_to_string(path).unwrap();
    let grid = read_matrix(path).unwrap();
    let num = |k: &str| -> u64 {
        header_value(&text, k)
            .and_then(|v| v.parse().ok())
            .unwrap_or_else(|| panic!("{}: header `{k}`", path.display()))
    };
    let real = |k: &str| -> f64 {
        header_value(&text, k)
            .and_then(|v| v.parse().ok())
            .unwrap_or_else(|| panic!("{}: header `{k}`", path.display()))
    };
    let (w, h) = (grid.width(), grid.height());
    Map {
        start: coord_from_paper_number(w, h, num("start-cell:")).unwrap(),
        goal: coord_from_paper_number(w, h, num("goal-cell:")).unwrap(),
        optimum_no_cut: real("optimum no-corner-cutting:"),
        optimum_cut: real("optimum corner-cutting:"),
        grid,
    }
}

fn dijkstra(m: &Map, rule: DiagonalRule) -> f64 {
    Dijkstra::new()
        .plan(
            &PlanRequest::new(&m.grid, m.start, m.goal).with_diagonal(rule),
            0,
            &mut NoopObserver,
        )
        .unwrap()
        .length_m
}

#[test]
fn headers_match_the_map_and_our_dijkstra() {
    for &(name, size, start, goal) in MAPS {
        let path = worlds().join(name);
        let text = std::fs::read_to_string(&path).unwrap();
        assert!(
            text.starts_with("# antnav unit-grid map (ours): Simulation "),
            "{name}"
        );
        let m = load(&path);
        assert_eq!((m.grid.width(), m.grid.height()), (size, size), "{name}");
        assert_eq!(
            m.start,
            coord_from_paper_number(size, size, start).unwrap(),
            "{name}"
        );
        assert_eq!(
            m.goal,
            coord_from_paper_number(size, size, goal).unwrap(),
            "{name}"
        );
        let no_cut = dijkstra(&m, DiagonalRule::NoCornerCutting);
        let cut = dijkstra(&m, DiagonalRule::CornerCutting);
        // Headers print six decimals.
        assert!((no_cut - m.optimum_no_cut).abs() < 5e-7, "{name}: {no_cut}");
        assert!((cut - m.optimum_cut).abs() < 5e-7, "{name}: {cut}");
        // The traps make every map longer than its open-grid diagonal.
        let open = (size - 1) as f64 * std::f64::consts::SQRT_2;
        assert!(cut > open + 1.0, "{name}: {cut} vs {open}");
    }
}

/// The held-out maps of `worlds/heldout/` (start and goal from their headers): their headers'
/// optima are our Dijkstra's too, and start and goal are connected under both rules.
#[test]
fn held_out_headers_match_our_dijkstra() {
    let dir = worlds().join("heldout");
    let files = antnav_testdata::files_with(&dir, "txt").unwrap();
    assert_eq!(files.len(), 5, "{files:?}");
    for path in files {
        let text = std::fs::read_to_string(&path).unwrap();
        assert!(
            text.starts_with("# antnav unit-grid map (ours): held-out map"),
            "{}",
            path.display()
        );
        let m = load(&path);
        let no_cut = dijkstra(&m, DiagonalRule::NoCornerCutting);
        let cut = dijkstra(&m, DiagonalRule::CornerCutting);
        assert!(
            (no_cut - m.optimum_no_cut).abs() < 5e-7,
            "{}: {no_cut}",
            path.display()
        );
        assert!(
            (cut - m.optimum_cut).abs() < 5e-7,
            "{}: {cut}",
            path.display()
        );
        assert!(cut < no_cut, "{}", path.display());
    }
}

/// A walk that always steps to the free, unvisited neighbour nearest the goal (no backtracking)
/// must get stuck on the trap map: that is what the traps are for.
#[test]
fn a_greedy_walk_is_caught_in_the_trap_map() {
    let m = load(&worlds().join("sim1_traps_20x20.txt"));
    for rule in [DiagonalRule::NoCornerCutting, DiagonalRule::CornerCutting] {
        let mut cur = m.start;
        let mut seen = vec![cur];
        let d = |c: GridCoord| (c.x as f64 - m.goal.x as f64).hypot(c.y as f64 - m.goal.y as f64);
        let stuck = loop {
            if cur == m.goal {
                break false;
            }
            let next = m
                .grid
                .neighbours(cur, rule)
                .map(|(n, _)| n)
                .filter(|n| !seen.contains(n))
                .min_by(|a, b| d(*a).total_cmp(&d(*b)));
            match next {
                Some(n) if d(n) < d(cur) => {
                    seen.push(n);
                    cur = n;
                }
                _ => break true,
            }
        };
        assert!(stuck, "{rule}: the greedy walk reached the goal");
    }
}

/// How many of `seeds` give a best length for which `hit` holds, and the lengths.
fn hits(
    preset: &str,
    req: &PlanRequest<'_>,
    seeds: std::ops::Range<u64>,
    hit: impl Fn(f64) -> bool,
) -> (usize, Vec<f64>) {
    let planner = AcoPlanner::preset(preset, &[]).unwrap();
    let lengths: Vec<f64> = seeds
        .map(|seed| planner.plan(req, seed, &mut NoopObserver).unwrap().length_m)
        .collect();
    (lengths.iter().filter(|&&l| hit(l)).count(), lengths)
}

/// A cheap slice of the acceptance table (the full one is `cargo bench --bench aco_table`):
/// with the paper's M = 50 and K = 100, classic ACO reaches the optimum of the simple map under
/// both rules in most seeds, while the greedy transition of Eq. 8 alone (`aco-2`) is caught by
/// the traps of the trap map and ends far above the optimum in most seeds. Measured with
/// seeds 0–9: `aco` at the optimum in 10/10 under either rule; `aco-2` more than 5 above it in
/// 10/10 (43.2 to 66.8 against 32.142). The assertions ask for at least 8 of 10.
#[test]
fn the_trap_map_separates_greedy_from_roulette_transitions() {
    let simple = load(&worlds().join("sim2_simple_20x20.txt"));
    for (rule, optimum) in [
        (DiagonalRule::NoCornerCutting, simple.optimum_no_cut),
        (DiagonalRule::CornerCutting, simple.optimum_cut),
    ] {
        let req = PlanRequest::new(&simple.grid, simple.start, simple.goal).with_diagonal(rule);
        let (n, lengths) = hits("aco", &req, 0..10, |l| (l - optimum).abs() < 5e-7);
        println!("aco on sim2_simple, {rule}: {n}/10 at the optimum {optimum}: {lengths:?}");
        assert!(n >= 8, "{rule}: {n}/10 at the optimum: {lengths:?}");
    }
    let traps = load(&worlds().join("sim1_traps_20x20.txt"));
    let req = PlanRequest::new(&traps.grid, traps.start, traps.goal);
    let optimum = traps.optimum_no_cut;
    let (n, lengths) = hits("aco-2", &req, 0..10, |l| l > optimum + 5.0);
    println!("aco-2 on sim1: {n}/10 above {optimum} + 5: {lengths:?}");
    assert!(n >= 8, "{n}/10 trapped: {lengths:?}");
}

/// Another slice of that table: on the trap map, the paper's IEACO (all-ant deposit, Eq. 4–5)
/// settles above the optimum, and `ieaco-asrank` (rank deposit, MMAS restart, Table 5's δ)
/// reaches it, with the paper's M = 50 and K = 100. Measured with seeds 0–9: `ieaco` more
/// than 1 above the optimum in 10/10 (38.7 to 42.1 against 32.142), `ieaco-asrank` at it in
/// 10/10 (the bench `aco_table` agrees). The assertions ask for at least 8 of 10.
#[test]
fn on_the_trap_map_the_rank_deposit_reaches_the_optimum_and_the_paper_s_does_not() {
    let traps = load(&worlds().join("sim1_traps_20x20.txt"));
    let req = PlanRequest::new(&traps.grid, traps.start, traps.goal);
    let optimum = traps.optimum_no_cut;
    let (above, lengths) = hits("ieaco", &req, 0..10, |l| l > optimum + 1.0);
    println!("ieaco on sim1: {above}/10 above {optimum} + 1: {lengths:?}");
    assert!(above >= 8, "{above}/10 above the optimum: {lengths:?}");
    let (at, lengths) = hits("ieaco-asrank", &req, 0..10, |l| (l - optimum).abs() < 5e-7);
    println!("ieaco-asrank on sim1: {at}/10 at {optimum}: {lengths:?}");
    assert!(at >= 8, "{at}/10 at the optimum: {lengths:?}");
}
