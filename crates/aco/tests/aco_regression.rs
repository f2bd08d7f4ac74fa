//! Pinned outcomes of the colony, as readable golden files in `tests/golden/`.
//!
//! Every preset runs on two maps (`worlds/sim1_traps_20x20.txt`, `worlds/sim3_30x30.txt`, cell 1
//! → last) under both diagonal rules with M = 12, K = 15 and seed 5, and `ieaco` runs once at the
//! paper's size (M = 50, K = 100, seed 1, no corner cutting) on both maps. Each outcome is
//! written as text, one file per case, `<preset>__<map>__<rule>__seed<k>.txt`: best length, turns,
//! both convergence iterations, ant steps, failed ants, the path's cells and every iteration's
//! statistics. Every `f64` is printed in its shortest round-trip form, so the file pins the
//! whole `PlanOutcome` bit for bit (the rendering names every field, so a new field does not
//! compile until it is printed too). A speed-up of the engine must leave every file unchanged;
//! a change of the algorithm's results must update them deliberately:
//!
//! ```sh
//! ANTNAV_BLESS=1 cargo test -p antnav-aco --test aco_regression
//! ```
//!
//! rewrites the files (and removes files no case produces); then review `git diff`. A mismatch
//! fails with a unified diff of each file that changed.

// Test helpers fail the test on bad fixtures.
#![allow(clippy::unwrap_used)]

mod common;

use std::fmt::Write as _;
use std::path::PathBuf;

use antnav_aco::{AcoPlanner, PRESET_NAMES};
use antnav_grid::io::matrix::read_matrix;
use antnav_grid::numbering::coord_from_paper_number;
use antnav_grid::{DiagonalRule, OccupancyGrid};
use antnav_plan::{
    Convergence, IterationStats, NoopObserver, PlanOutcome, PlanRequest, PlanStats, Planner,
};

fn map(name: &str) -> OccupancyGrid {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../worlds")
        .join(name);
    read_matrix(&path).unwrap()
}

fn golden_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/golden")
}

/// One pinned case.
struct Case {
    preset: &'static str,
    map: &'static str,
    rule: DiagonalRule,
    seed: u64,
    ants: usize,
    iterations: usize,
}

impl Case {
    fn file_name(&self) -> String {
        format!(
            "{}__{}__{}__seed{}.txt",
            self.preset,
            self.map.trim_end_matches(".txt"),
            self.rule,
            self.seed
        )
    }
}

/// The outcome as text (see the module docs).
fn render(case: &Case, outcome: &PlanOutcome, last_cell: usize) -> String {
    // Named in full: a new field of `PlanOutcome` or `PlanStats` must be printed here too.
    let PlanOutcome {
        path,
        length_m,
        turns,
        stats:
            PlanStats {
                nodes_expanded,
                iterations,
                convergence,
                ants_failed,
                ants_total,
            },
    } = outcome;
    let opt = |v: Option<f64>| v.map_or("-".to_string(), |x| format!("{x:?}"));
    let opt_k = |v: Option<usize>| v.map_or("-".to_string(), |x| x.to_string());
    let mut s = String::new();
    writeln!(
        s,
        "# Pinned colony outcome; regenerate with ANTNAV_BLESS=1 cargo test -p antnav-aco --test aco_regression"
    )
    .unwrap();
    writeln!(s, "preset: {}", case.preset).unwrap();
    writeln!(s, "map: {} (cell 1 -> {last_cell})", case.map).unwrap();
    writeln!(s, "rule: {}", case.rule).unwrap();
    writeln!(
        s,
        "ants: {}, iterations: {}, seed: {}",
        case.ants, case.iterations, case.seed
    )
    .unwrap();
    writeln!(s, "best length m: {length_m:?}").unwrap();
    writeln!(s, "turns: {turns}").unwrap();
    let (reached, settled) = match convergence {
        Some(Convergence {
            best_so_far_reached,
            iteration_best_settled,
        }) => (opt_k(*best_so_far_reached), opt_k(*iteration_best_settled)),
        None => ("none".to_string(), "none".to_string()),
    };
    writeln!(
        s,
        "convergence: best-so-far reached at {reached}, iteration-best settled at {settled}"
    )
    .unwrap();
    writeln!(s, "ant steps: {nodes_expanded}").unwrap();
    writeln!(s, "ants failed: {ants_failed} of {ants_total}").unwrap();
    writeln!(s, "path cells (x y, row 0 at the bottom): {}", path.len()).unwrap();
    for chunk in path.chunks(10) {
        let cells: Vec<String> = chunk.iter().map(|c| format!("{} {}", c.x, c.y)).collect();
        writeln!(s, "  {}", cells.join(", ")).unwrap();
    }
    writeln!(
        s,
        "iterations (k: best, mean, worst, best so far (m), success rate):"
    )
    .unwrap();
    for it in iterations {
        let IterationStats {
            iteration,
            best_length_m,
            mean_length_m,
            worst_length_m,
            best_so_far_length_m,
            success_rate,
        } = it;
        writeln!(
            s,
            "  {iteration}: {}, {}, {}, {}, {success_rate:?}",
            opt(*best_length_m),
            opt(*mean_length_m),
            opt(*worst_length_m),
            opt(*best_so_far_length_m)
        )
        .unwrap();
    }
    s
}

fn run(case: &Case) -> String {
    let grid = map(case.map);
    let (w, h) = (grid.width(), grid.height());
    let start = coord_from_paper_number(w, h, 1).unwrap();
    let goal = coord_from_paper_number(w, h, (w * h) as u64).unwrap();
    let overrides = [
        ("ants".to_string(), case.ants.to_string()),
        ("iterations".to_string(), case.iterations.to_string()),
    ];
    let planner =
        AcoPlanner::preset_for(case.preset, &overrides, &common::pinned_objective()).unwrap();
    let request = PlanRequest::new(&grid, start, goal).with_diagonal(case.rule);
    let outcome = planner
        .plan(&request, case.seed, &mut NoopObserver)
        .unwrap();
    render(case, &outcome, w * h)
}

/// Every preset under both rules on `map` (M = 12, K = 15, seed 5).
fn small_cases(map: &'static str) -> Vec<Case> {
    let mut out = Vec::new();
    for &preset in PRESET_NAMES {
        for rule in [DiagonalRule::NoCornerCutting, DiagonalRule::CornerCutting] {
            out.push(Case {
                preset,
                map,
                rule,
                seed: 5,
                ants: 12,
                iterations: 15,
            });
        }
    }
    out
}

/// IEACO at the paper's size (M = 50, K = 100), seed 1, no corner cutting.
fn full_cases() -> Vec<Case> {
    ["sim1_traps_20x20.txt", "sim3_30x30.txt"]
        .into_iter()
        .map(|map| Case {
            preset: "ieaco",
            map,
            rule: DiagonalRule::NoCornerCutting,
            seed: 1,
            ants: 50,
            iterations: 100,
        })
        .collect()
}

fn all_cases() -> Vec<Case> {
    let mut v = small_cases("sim1_traps_20x20.txt");
    v.extend(small_cases("sim3_30x30.txt"));
    v.extend(full_cases());
    v
}

fn blessing() -> bool {
    std::env::var_os("ANTNAV_BLESS").is_some_and(|v| v == "1")
}

/// Compares (or, under `ANTNAV_BLESS=1`, writes) the golden files of `cases`.
fn check(cases: &[Case]) {
    let dir = golden_dir();
    let mut failures = String::new();
    for case in cases {
        let got = run(case);
        let path = dir.join(case.file_name());
        if blessing() {
            std::fs::create_dir_all(&dir).unwrap();
            std::fs::write(&path, &got).unwrap();
            continue;
        }
        let want = match std::fs::read_to_string(&path) {
            Ok(text) => text,
            Err(e) => {
                writeln!(failures, "{}: cannot read ({e})", path.display()).unwrap();
                continue;
            }
        };
        if want != got {
            let diff = similar::TextDiff::from_lines(&want, &got);
            writeln!(
                failures,
                "{}",
                diff.unified_diff()
                    .context_radius(2)
                    .header(&format!("golden/{}", case.file_name()), "this build")
            )
            .unwrap();
        }
    }
    assert!(
        failures.is_empty(),
        "outcomes differ from the golden files (ANTNAV_BLESS=1 rewrites them):\n{failures}"
    );
}

#[test]
fn outcomes_on_the_trap_map_are_pinned() {
    check(&small_cases("sim1_traps_20x20.txt"));
}

#[test]
fn outcomes_on_the_30x30_map_are_pinned() {
    check(&small_cases("sim3_30x30.txt"));
}

#[test]
fn a_full_ieaco_run_is_pinned() {
    check(&full_cases());
}

/// The folder holds exactly the files of the cases above (a leftover would pin nothing).
#[test]
fn every_golden_file_belongs_to_a_case() {
    let mut want: Vec<String> = all_cases().iter().map(Case::file_name).collect();
    want.sort();
    let dir = golden_dir();
    if blessing() {
        std::fs::create_dir_all(&dir).unwrap();
        for path in antnav_testdata::files_with(&dir, "txt").unwrap() {
            let name = path.file_name().unwrap().to_string_lossy().to_string();
            if !want.contains(&name) {
                std::fs::remove_file(&path).unwrap();
            }
        }
        return;
    }
    let mut got: Vec<String> = antnav_testdata::files_with(&dir, "txt")
        .unwrap()
        .iter()
        .map(|p| p.file_name().unwrap().to_string_lossy().to_string())
        .collect();
    got.sort();
    assert_eq!(got, want);
}
