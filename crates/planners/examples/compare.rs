//! The comparison table of every planner: `cargo run --release -p antnav-planners --example compare`.
//!
//! Runs every name of [`registry::planner_names`] (exact searches, the colony presets, the
//! variants the paper compares with and whatever planner the registry gains later) with
//! `COMPARE_SEEDS` seeds (default 10, seeds 0..n) under both diagonal rules on every unit-grid
//! map `worlds/*.txt` (start and goal from the `# start-cell:` / `# goal-cell:` header, else
//! cell 1 and the last cell) and on the 20x20 maps of `../shared/bench-data/aco-maps`
//! (`*.01.txt`, cell 1 -> 400; `COMPARE_BENCH_DATA=DIR` names another bench-data folder;
//! skipped with a note when the folder is absent). Run it from the repository root. It prints
//! markdown: per map and rule the Dijkstra optimum and one row per planner (best / mean / std
//! length, hits of the optimum, turns of the best path, best / mean convergence iteration,
//! median compute time), a "not available" row for the paper's S-IACO (no public
//! description), then the paper's published figures (Tables 6, 7, 9, 11) beside ours on the
//! maps that play those roles.
//!
//! Arguments: planner names keep those planners; other words keep maps whose file name
//! contains them. `COMPARE_SET="planner:key=value,..."` overrides one planner's parameters
//! (for ablations, e.g. `hga-aco:mutation-rate=0`). Colony presets run with their defaults (M = 50, K = 100); `ieaco-r` is scored
//! with the pinned energy constants of the tests.

#[path = "../../aco/tests/common/mod.rs"]
mod common;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::Instant;

use antnav_grid::io::matrix::read_matrix;
use antnav_grid::numbering::coord_from_paper_number;
use antnav_grid::{DiagonalRule, GridCoord, OccupancyGrid};
use antnav_metrics::summary::RunSummary;
use antnav_planners::{NoopObserver, PlanRequest, Planner};
use antnav_planners::{make_planner_for, planner_names};
use antnav_testdata::{files_with, repo_file};

struct MapCase {
    name: String,
    grid: OccupancyGrid,
    start: GridCoord,
    goal: GridCoord,
}

fn header_number(text: &str, key: &str) -> Option<u64> {
    text.lines()
        .filter_map(|l| l.strip_prefix('#'))
        .find_map(|l| l.trim().strip_prefix(key)?.trim().parse().ok())
}

fn load(path: &Path) -> Result<MapCase, String> {
    let grid = read_matrix(path).map_err(|e| e.to_string())?;
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let (w, h) = (grid.width(), grid.height());
    let s = header_number(&text, "start-cell:").unwrap_or(1);
    let g = header_number(&text, "goal-cell:").unwrap_or(w as u64 * h as u64);
    let cell = |n| coord_from_paper_number(w, h, n).map_err(|e| format!("{}: {e}", path.display()));
    Ok(MapCase {
        name: path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default(),
        start: cell(s)?,
        goal: cell(g)?,
        grid,
    })
}

/// The repository root: the current folder when it holds `worlds/`, else the one this
/// example was built in.
fn root() -> PathBuf {
    match std::env::current_dir() {
        Ok(d) if d.join("worlds").is_dir() && d.join("Cargo.toml").is_file() => d,
        _ => repo_file(""),
    }
}

fn maps() -> Vec<MapCase> {
    let root = root();
    let mut paths = files_with(&root.join("worlds"), "txt").unwrap_or_default();
    paths.sort();
    let shared = std::env::var_os("COMPARE_BENCH_DATA")
        .map_or_else(|| root.join("../shared/bench-data"), PathBuf::from)
        .join("aco-maps");
    if shared.is_dir() {
        let mut theirs = files_with(&shared, "txt").unwrap_or_default();
        theirs.retain(|p| p.to_string_lossy().ends_with(".01.txt"));
        theirs.sort();
        paths.extend(theirs);
    } else {
        eprintln!(
            "note: {} absent; the classic 20x20 ACO maps skipped (COMPARE_BENCH_DATA names \
             another bench-data folder)",
            shared.display()
        );
    }
    paths
        .iter()
        .filter_map(|p| match load(p) {
            Ok(case) => Some(case),
            Err(e) => {
                eprintln!("note: skipped {}: {e}", p.display());
                None
            }
        })
        .collect()
}

/// One published row: the paper's table, the map of ours that plays its map's role, and the
/// figures (`None`: "–" or not printed).
struct Published {
    table: &'static str,
    map: &'static str,
    planner: &'static str,
    best: f64,
    mean: Option<f64>,
    std: Option<f64>,
    conv_best: Option<f64>,
    conv_mean: Option<f64>,
    turns: Option<usize>,
}

/// The paper's Tables 6, 7, 9 and 11 (Li, Wei & Wu, Sensors 2025, 25(5), 1326), as printed.
const PUBLISHED: &[Published] = &[
    // Table 6: simple map (Simulation II).
    pubrow(
        "6",
        "sim2_simple_20x20.txt",
        "aco",
        33.56,
        Some(36.609),
        Some(3.4189),
        Some(14.0),
        Some(23.1),
        Some(12),
    ),
    pubrow(
        "6",
        "sim2_simple_20x20.txt",
        "iaco",
        32.00,
        Some(33.22),
        Some(0.9938),
        Some(6.0),
        Some(9.8),
        Some(4),
    ),
    pubrow(
        "6",
        "sim2_simple_20x20.txt",
        "iaaco",
        29.80,
        Some(30.122),
        Some(0.3953),
        Some(5.0),
        Some(6.4),
        Some(8),
    ),
    pubrow(
        "6",
        "sim2_simple_20x20.txt",
        "ieaco",
        29.78,
        Some(29.78),
        Some(0.0),
        Some(5.0),
        Some(6.5),
        Some(6),
    ),
    // Table 7: complex map (Simulation II).
    pubrow(
        "7",
        "sim2_complex_20x20.txt",
        "aco",
        31.80,
        Some(33.764),
        Some(2.9262),
        Some(17.0),
        Some(27.4),
        Some(17),
    ),
    pubrow(
        "7",
        "sim2_complex_20x20.txt",
        "iaco",
        32.00,
        Some(33.26),
        Some(0.8294),
        Some(6.0),
        Some(9.3),
        Some(9),
    ),
    pubrow(
        "7",
        "sim2_complex_20x20.txt",
        "iaaco",
        28.63,
        Some(29.505),
        Some(0.7497),
        Some(3.0),
        Some(4.0),
        Some(7),
    ),
    pubrow(
        "7",
        "sim2_complex_20x20.txt",
        "ieaco",
        28.63,
        Some(28.63),
        Some(0.0),
        Some(3.0),
        Some(4.5),
        Some(7),
    ),
    // Table 9: 30x30 map (Simulation III); every run gave the same figures.
    pubrow(
        "9",
        "sim3_30x30.txt",
        "pso",
        53.29,
        Some(53.29),
        Some(0.0),
        None,
        Some(46.0),
        None,
    ),
    pubrow(
        "9",
        "sim3_30x30.txt",
        "ga",
        54.63,
        Some(54.63),
        Some(0.0),
        None,
        Some(50.0),
        None,
    ),
    pubrow(
        "9",
        "sim3_30x30.txt",
        "s-iaco",
        44.52,
        Some(44.52),
        Some(0.0),
        None,
        Some(40.0),
        None,
    ),
    pubrow(
        "9",
        "sim3_30x30.txt",
        "ieaco",
        44.52,
        Some(44.52),
        Some(0.0),
        None,
        Some(20.0),
        None,
    ),
    // Table 11: Simulation IV.
    pubrow(
        "11",
        "sim4_20x20.txt",
        "ga",
        30.63,
        None,
        None,
        Some(36.0),
        None,
        Some(16),
    ),
    pubrow(
        "11",
        "sim4_20x20.txt",
        "hga-aco",
        28.63,
        None,
        None,
        Some(10.0),
        None,
        Some(8),
    ),
    pubrow(
        "11",
        "sim4_20x20.txt",
        "aco",
        29.46,
        Some(29.46),
        Some(0.0),
        Some(65.0),
        None,
        Some(11),
    ),
    pubrow(
        "11",
        "sim4_20x20.txt",
        "astar",
        28.63,
        Some(28.63),
        Some(0.0),
        None,
        None,
        Some(7),
    ),
    pubrow(
        "11",
        "sim4_20x20.txt",
        "dijkstra",
        28.63,
        Some(28.63),
        Some(0.0),
        None,
        None,
        Some(9),
    ),
    pubrow(
        "11",
        "sim4_20x20.txt",
        "maaco",
        28.63,
        Some(28.63),
        Some(0.0),
        Some(7.0),
        Some(8.5),
        Some(7),
    ),
    pubrow(
        "11",
        "sim4_20x20.txt",
        "ieaco",
        28.63,
        Some(28.63),
        Some(0.0),
        Some(6.0),
        Some(6.6),
        Some(7),
    ),
];

#[allow(clippy::too_many_arguments)]
const fn pubrow(
    table: &'static str,
    map: &'static str,
    planner: &'static str,
    best: f64,
    mean: Option<f64>,
    std: Option<f64>,
    conv_best: Option<f64>,
    conv_mean: Option<f64>,
    turns: Option<usize>,
) -> Published {
    Published {
        table,
        map,
        planner,
        best,
        mean,
        std,
        conv_best,
        conv_mean,
        turns,
    }
}

/// Planners the paper compares with that cannot be built here.
const NOT_AVAILABLE: &[(&str, &str)] = &[(
    "s-iaco",
    "no public description (paper Tables 8-9); not invented",
)];

fn f3(x: Option<f64>) -> String {
    x.map_or("–".into(), |v| format!("{v:.3}"))
}

fn f1(x: Option<f64>) -> String {
    x.map_or("–".into(), |v| format!("{v:.1}"))
}

fn row(s: &RunSummary) -> String {
    let l = s.length_m.as_ref();
    let c = s.convergence_best_so_far.as_ref();
    format!(
        "| {} | {}/{} | {} | {} | {} | {} | {} | {} / {} | {} |",
        s.planner,
        s.successes,
        s.runs,
        f3(l.map(|x| x.best)),
        f3(l.map(|x| x.mean)),
        f3(l.map(|x| x.std)),
        s.optimum_hits
            .map_or("–".into(), |h| format!("{h}/{}", s.runs)),
        s.best_path_turns.map_or("–".into(), |t| t.to_string()),
        f1(c.map(|x| x.best)),
        f1(c.map(|x| x.mean)),
        s.median_compute_time_s
            .map_or("–".into(), |t| format!("{:.2}", t * 1e3)),
    )
}

fn main() {
    let args: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| !a.starts_with('-'))
        .collect();
    let all = planner_names();
    let (planner_words, map_words): (Vec<&str>, Vec<&str>) = args
        .iter()
        .map(String::as_str)
        .partition(|a| all.contains(a));
    let planners: Vec<&str> = all
        .iter()
        .copied()
        .filter(|p| planner_words.is_empty() || planner_words.contains(p))
        .collect();
    let seeds: u64 = std::env::var("COMPARE_SEEDS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(10);
    let objective = common::pinned_objective();
    // `COMPARE_SET="planner:key=value,..."`: overrides for one planner each.
    let set = std::env::var("COMPARE_SET").unwrap_or_default();
    let overrides_of = |name: &str| -> Vec<(String, String)> {
        set.split(',')
            .filter_map(|item| {
                let (planner, kv) = item.trim().split_once(':')?;
                let (k, v) = kv.split_once('=')?;
                (planner == name).then(|| (k.to_string(), v.to_string()))
            })
            .collect()
    };
    let built: Vec<(&str, Box<dyn Planner>)> = planners
        .iter()
        .filter_map(
            |&name| match make_planner_for(name, &overrides_of(name), &objective) {
                Ok(p) => Some((name, p)),
                Err(e) => {
                    eprintln!("note: planner {name} not built: {e}");
                    None
                }
            },
        )
        .collect();

    println!("# Planner comparison ({seeds} seeds: 0..{seeds})\n");
    println!(
        "Lengths in m (one cell = 1 m); hits: runs at the Dijkstra optimum; turns of the best \
         path; convergence: first iteration whose best-so-far equals the final value; time: \
         median compute time per plan, ms (release, one process, noisy machine).\n"
    );
    // (map, rule, planner) -> summary, for the published figures.
    let mut ours: BTreeMap<(String, String, String), RunSummary> = BTreeMap::new();
    for case in maps() {
        if !map_words.is_empty() && !map_words.iter().any(|w| case.name.contains(w)) {
            continue;
        }
        for rule in [DiagonalRule::NoCornerCutting, DiagonalRule::CornerCutting] {
            let request = PlanRequest::new(&case.grid, case.start, case.goal).with_diagonal(rule);
            let optimum = antnav_planners::optimum_m(&request);
            println!(
                "## {} ({}x{}, {} -> {}, row 0 at the bottom), {rule}: Dijkstra optimum {}\n",
                case.name,
                case.grid.width(),
                case.grid.height(),
                case.start,
                case.goal,
                f3(optimum)
            );
            println!(
                "| planner | found | best | mean | std | hits | turns | conv best / mean | time ms |"
            );
            println!("|---|---:|---:|---:|---:|---:|---:|---:|---:|");
            for (name, planner) in &built {
                let results: Vec<_> = (0..seeds)
                    .map(|seed| {
                        let t = Instant::now();
                        let r = planner.plan(&request, seed, &mut NoopObserver);
                        (r, t.elapsed().as_secs_f64())
                    })
                    .collect();
                let s = RunSummary::from_outcomes(name, &results, optimum);
                println!("{}", row(&s));
                for (e, n) in &s.errors {
                    eprintln!("note: {name} on {} ({rule}): {n} x {e}", case.name);
                }
                ours.insert((case.name.clone(), rule.to_string(), name.to_string()), s);
            }
            for (name, why) in NOT_AVAILABLE {
                println!("| {name} | not available ({why}) | | | | | | | |");
            }
            println!();
        }
    }

    println!("# The paper's published figures beside ours\n");
    println!(
        "Paper: Li, Wei & Wu, Sensors 2025, 25(5), 1326, Tables 6, 7, 9 and 11 (their maps, \
         their runs); ours: the map of `worlds/` that plays that map's role, {seeds} seeds, \
         both diagonal rules (nc = no corner cutting, cc = corner cutting).\n"
    );
    println!(
        "| table | map | planner | best (paper / ours nc / ours cc) | mean | std | conv best | conv mean | turns |"
    );
    println!("|---|---|---|---|---|---|---|---|---|");
    for p in PUBLISHED {
        let get = |rule: DiagonalRule| {
            ours.get(&(p.map.to_string(), rule.to_string(), p.planner.to_string()))
        };
        let (nc, cc) = (
            get(DiagonalRule::NoCornerCutting),
            get(DiagonalRule::CornerCutting),
        );
        if nc.is_none() && cc.is_none() {
            let why = if NOT_AVAILABLE.iter().any(|(n, _)| *n == p.planner) {
                "not available"
            } else if !all.contains(&p.planner) {
                "not in the registry"
            } else {
                // The map or the planner was filtered out.
                continue;
            };
            println!(
                "| {} | {} | {} | {:.2} / {why} | | | | | |",
                p.table, p.map, p.planner, p.best
            );
            continue;
        }
        let three = |paper: Option<f64>,
                     f: &dyn Fn(&RunSummary) -> Option<f64>,
                     fmt: fn(Option<f64>) -> String| {
            format!(
                "{} / {} / {}",
                fmt(paper),
                fmt(nc.and_then(f)),
                fmt(cc.and_then(f))
            )
        };
        let turns = |s: Option<&RunSummary>| {
            s.and_then(|s| s.best_path_turns)
                .map_or("–".into(), |t| t.to_string())
        };
        println!(
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} / {} / {} |",
            p.table,
            p.map,
            p.planner,
            three(Some(p.best), &|s| s.length_m.map(|l| l.best), f3),
            three(p.mean, &|s| s.length_m.map(|l| l.mean), f3),
            three(p.std, &|s| s.length_m.map(|l| l.std), f3),
            three(
                p.conv_best,
                &|s| s.convergence_best_so_far.map(|c| c.best),
                f1
            ),
            three(
                p.conv_mean,
                &|s| s.convergence_best_so_far.map(|c| c.mean),
                f1
            ),
            p.turns.map_or("–".into(), |t| t.to_string()),
            turns(nc),
            turns(cc),
        );
    }
}
