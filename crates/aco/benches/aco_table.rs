//! The full ACO table: every preset × map × diagonal rule, 10 seeds each (release mode).
//!
//! `cargo bench -p antnav-aco --bench aco_table [-- FILTER...]` prints, for each unit-grid map
//! of `worlds/` (start and goal from the header) and each 20×20 map of
//! `../shared/bench-data/aco-maps` (cell 1 → 400), the Dijkstra optimum under both diagonal rules
//! and one [`RunSummary`] row per preset. A FILTER word that is a preset's name (`aco`,
//! `ieaco`, ...) keeps that preset; any other word keeps the maps whose file name contains it.
//! `ACO_TABLE_SEEDS` sets the number of seeds (default 10) and `ACO_TABLE_SEED0` the first
//! (default 0): seeds `seed0..seed0 + n`. `ACO_TABLE_SET="key=value,..."` overrides
//! parameters of every preset.
//!
//! `ACO_TABLE_MAPS=DIR[:DIR...]` replaces both map sources: the bench then reads every `*.txt`
//! unit-grid map of those folders instead (0/1 rows, top row first; `# start-cell:` and
//! `# goal-cell:` header lines as in `worlds/sim1_traps_20x20.txt`, default cell 1 and cell
//! w·h); a relative folder is taken from the repository root. Use it to run the table on your
//! own maps, or on the held-out maps of `worlds/heldout` (`ACO_TABLE_MAPS=worlds/heldout`),
//! drawn after the `ieaco-asrank` preset was chosen on the default maps, or on the generated
//! trap maps (`cargo xtask trapmaps`, then `ACO_TABLE_MAPS=target/trapmaps/tuning`).
//!
//! The table ends with one tally per preset: the map × rule cases where it reached the
//! Dijkstra optimum in at least 9 of 10 seeds (scaled to the seed count), the optimum hits
//! over all runs, and a compact `hits/seeds` list, one entry per case.

#[path = "../tests/common/mod.rs"]
mod common;

use std::path::Path;
use std::time::Instant;

use antnav_aco::{AcoPlanner, PRESET_NAMES};
use antnav_grid::io::matrix::read_matrix;
use antnav_grid::numbering::coord_from_paper_number;
use antnav_grid::{DiagonalRule, GridCoord, OccupancyGrid};
use antnav_metrics::summary::RunSummary;
use antnav_plan::{Dijkstra, NoopObserver, PlanRequest, Planner};
use antnav_testdata::{bench_data, files_with, repo_file};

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

/// Reads one map; `default_cells` are the start and goal cells when the header names none
/// (`None`: cell 1 and the last cell, w·h).
fn load(path: &Path, default_cells: Option<(u64, u64)>) -> Option<MapCase> {
    let grid = read_matrix(path).ok()?;
    let text = std::fs::read_to_string(path).ok()?;
    let (w, h) = (grid.width(), grid.height());
    let (s0, g0) = default_cells.unwrap_or((1, w as u64 * h as u64));
    let s = header_number(&text, "start-cell:").unwrap_or(s0);
    let g = header_number(&text, "goal-cell:").unwrap_or(g0);
    Some(MapCase {
        name: path.file_name()?.to_string_lossy().into_owned(),
        start: coord_from_paper_number(w, h, s).ok()?,
        goal: coord_from_paper_number(w, h, g).ok()?,
        grid,
    })
}

/// Every `*.txt` map of the folders listed in `ACO_TABLE_MAPS` (colon-separated), folder by
/// folder, sorted by name within each.
fn maps_from(dirs: &str) -> Vec<MapCase> {
    let mut out = Vec::new();
    for dir in dirs.split(':').filter(|d| !d.is_empty()) {
        // `cargo bench` runs the bench in crates/plan: relative folders are the repository's.
        let dir = if Path::new(dir).is_relative() {
            repo_file(dir)
        } else {
            Path::new(dir).to_path_buf()
        };
        let files = match files_with(&dir, "txt") {
            Ok(files) => files,
            Err(e) => {
                println!(
                    "note: ACO_TABLE_MAPS folder {} unreadable: {e}",
                    dir.display()
                );
                continue;
            }
        };
        for p in &files {
            match load(p, None) {
                Some(case) => out.push(case),
                None => println!(
                    "note: {} is not a readable unit-grid map; skipped",
                    p.display()
                ),
            }
        }
    }
    out
}

fn maps() -> Vec<MapCase> {
    if let Ok(dirs) = std::env::var("ACO_TABLE_MAPS") {
        return maps_from(&dirs);
    }
    let mut out = Vec::new();
    let mut ours = files_with(&repo_file("worlds"), "txt").unwrap_or_default();
    ours.retain(|p| {
        p.file_name()
            .is_some_and(|n| n.to_string_lossy().starts_with("sim"))
    });
    out.extend(ours.iter().filter_map(|p| load(p, Some((1, 400)))));
    if let Some(shared) = bench_data("aco-maps", "the classic ACO maps") {
        let mut theirs = files_with(&shared, "txt").unwrap_or_default();
        theirs.retain(|p| p.to_string_lossy().ends_with(".01.txt"));
        out.extend(theirs.iter().filter_map(|p| load(p, Some((1, 400)))));
    }
    out
}

/// The map as text, top row first: `#` obstacle, `*` path, `.` free.
fn draw(grid: &OccupancyGrid, path: &[GridCoord]) -> String {
    let mut out = String::new();
    for y in (0..grid.height()).rev() {
        out.push_str("  ");
        for x in 0..grid.width() {
            let c = GridCoord::new(x, y);
            out.push(if path.contains(&c) {
                '*'
            } else if grid.is_free(c) {
                '.'
            } else {
                '#'
            });
        }
        out.push('\n');
    }
    out
}

fn main() {
    let filters: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| !a.starts_with('-'))
        .collect();
    let (preset_words, map_words): (Vec<&str>, Vec<&str>) = filters
        .iter()
        .map(String::as_str)
        .partition(|f| PRESET_NAMES.contains(f));
    let seeds: u64 = std::env::var("ACO_TABLE_SEEDS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(10);
    let seed0: u64 = std::env::var("ACO_TABLE_SEED0")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(0);
    let presets: Vec<&str> = if preset_words.is_empty() {
        PRESET_NAMES.to_vec()
    } else {
        PRESET_NAMES
            .iter()
            .copied()
            .filter(|p| preset_words.contains(p))
            .collect()
    };
    let overrides: Vec<(String, String)> = std::env::var("ACO_TABLE_SET")
        .unwrap_or_default()
        .split(',')
        .filter_map(|kv| {
            kv.split_once('=')
                .map(|(k, v)| (k.to_string(), v.to_string()))
        })
        .collect();
    // Per preset: (case label, hits) for the tally.
    let mut tally: Vec<(String, Vec<(String, usize)>)> = presets
        .iter()
        .map(|p| (p.to_string(), Vec::new()))
        .collect();
    for case in maps() {
        if !map_words.is_empty() && !map_words.iter().any(|w| case.name.contains(w)) {
            continue;
        }
        for rule in [DiagonalRule::NoCornerCutting, DiagonalRule::CornerCutting] {
            let request = PlanRequest::new(&case.grid, case.start, case.goal).with_diagonal(rule);
            let optimum = Dijkstra::new()
                .plan(&request, 0, &mut NoopObserver)
                .map(|o| o.length_m)
                .ok();
            println!(
                "\n{} ({}x{}, {} -> {}, row 0 at the bottom), {rule}, Dijkstra optimum {}",
                case.name,
                case.grid.width(),
                case.grid.height(),
                case.start,
                case.goal,
                optimum.map_or("none".into(), |o| format!("{o:.3}"))
            );
            println!("{}", RunSummary::header());
            for preset in &presets {
                let planner =
                    match AcoPlanner::preset_for(preset, &overrides, &common::pinned_objective()) {
                        Ok(p) => p,
                        Err(e) => {
                            println!("{preset}: {e}");
                            continue;
                        }
                    };
                let results: Vec<_> = (seed0..seed0 + seeds)
                    .map(|seed| {
                        let t = Instant::now();
                        let r = planner.plan(&request, seed, &mut NoopObserver);
                        (r, t.elapsed().as_secs_f64())
                    })
                    .collect();
                let summary = RunSummary::from_outcomes(preset, &results, optimum);
                println!("{}", summary.row());
                if let (Some(h), Some(t)) = (
                    summary.optimum_hits,
                    tally.iter_mut().find(|(p, _)| p == preset),
                ) {
                    let rule_tag = match rule {
                        DiagonalRule::NoCornerCutting => "nc",
                        DiagonalRule::CornerCutting => "cc",
                    };
                    t.1.push((format!("{} {rule_tag}", case.name), h));
                }
                if std::env::var_os("ACO_TABLE_SHOW").is_some()
                    && let Some((Ok(o), _)) = results.first()
                {
                    println!(
                        "  seed {seed0}: {:.3}, {} turns, {:.1} steps per ant",
                        o.length_m,
                        o.turns,
                        o.stats.nodes_expanded as f64 / o.stats.ants_total.max(1) as f64
                    );
                    print!("{}", draw(&case.grid, &o.path));
                }
            }
        }
    }
    // A case passes with at least 9 hits in 10 seeds (the same fraction for other counts).
    let needed = (9 * seeds).div_ceil(10) as usize;
    println!("\ntally ({seeds} seeds from {seed0}; a case passes with >= {needed} hits)");
    for (preset, cases) in &tally {
        let passed = cases.iter().filter(|(_, h)| *h >= needed).count();
        let hits: usize = cases.iter().map(|(_, h)| h).sum();
        println!(
            "{preset}: {passed} of {} cases, {hits} of {} runs hit the optimum",
            cases.len(),
            cases.len() * seeds as usize
        );
        let list: Vec<String> = cases.iter().map(|(c, h)| format!("{c} {h}")).collect();
        println!("  {}", list.join(", "));
    }
}
