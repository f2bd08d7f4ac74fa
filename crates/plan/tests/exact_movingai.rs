//! A* and Dijkstra match the published optimal lengths of MovingAI scenarios (no corner
//! cutting): the first 30 scenarios and the last (among the longest) of every `.scen` in
//! `../shared/bench-data/movingai`, within [`tolerance`]. Skips (passes with a note) when the
//! folder is absent. The full check of every scenario is `antnav movingai` in release mode.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use antnav_grid::io::movingai::{read_map, read_scen};
use antnav_grid::{DiagonalRule, OccupancyGrid};
use antnav_plan::{AStar, Dijkstra, NoopObserver, PlanRequest, Planner};

const FIRST: usize = 30;
const LAST: usize = 1;

fn bench_dir() -> Option<PathBuf> {
    antnav_testdata::bench_data("movingai", "MovingAI optimality checks")
}

fn files_with(dir: &Path, ext: &str) -> Vec<PathBuf> {
    antnav_testdata::files_with(dir, ext).expect("bench folder readable")
}

/// How far a found length may be from the printed optimum: 1e-4, or 0.005 where the file
/// prints two decimals, and never less than one unit in the sixth significant digit. Many
/// `.scen` files print lengths with C's `%g` (six significant digits), so a length above 100 is
/// known only to the 0.001 digit: `8room_000.map.scen` line 1940 prints 776.784 for
/// 460 + 224·√2 = 776.78384, 1.6e-4 away; and their generator sometimes truncates the sixth
/// digit rather than rounding it (294.764 for 294.76450), hence a whole unit, not a half.
fn tolerance(optimal: f64, decimals: usize) -> f64 {
    let sixth_digit = if optimal > 0.0 {
        10f64.powi(optimal.log10().floor() as i32 - 5)
    } else {
        0.0
    };
    let printed = if decimals == 2 { 0.005 } else { 0.0 };
    1e-4f64.max(sixth_digit).max(printed) * (1.0 + 1e-9)
}

#[test]
fn tolerance_follows_the_printed_precision() {
    assert_eq!(tolerance(5.65685, 5), 1e-4 * (1.0 + 1e-9));
    assert_eq!(tolerance(31.3137085, 8), 1e-4 * (1.0 + 1e-9));
    assert_eq!(tolerance(12.34, 2), 0.005 * (1.0 + 1e-9));
    assert!((tolerance(776.784, 3) - 1e-3).abs() < 1e-12);
    assert!((294.76450199f64 - 294.764).abs() <= tolerance(294.764, 3));
}

#[test]
fn astar_and_dijkstra_match_movingai_optimal_lengths() {
    let Some(dir) = bench_dir() else { return };
    let mut maps: HashMap<String, OccupancyGrid> = HashMap::new();
    let (astar, dijkstra) = (AStar::new(), Dijkstra::new());
    let mut checked = 0;
    for scen_path in files_with(&dir, "scen") {
        let scenarios = read_scen(&scen_path).unwrap_or_else(|e| panic!("{e}"));
        let n = scenarios.len();
        let picked = scenarios
            .iter()
            .enumerate()
            .filter(|(i, _)| *i < FIRST || *i + LAST >= n);
        for (i, s) in picked {
            let name = s.map_file_name().to_string();
            if !maps.contains_key(&name) {
                let grid = read_map(&dir.join(&name)).unwrap_or_else(|e| panic!("{e}"));
                maps.insert(name.clone(), grid);
            }
            let grid = &maps[&name];
            let request = PlanRequest::new(grid, s.start, s.goal)
                .with_diagonal(DiagonalRule::NoCornerCutting);
            let tolerance = tolerance(s.optimal_length, s.optimal_decimals);
            for planner in [&astar as &dyn Planner, &dijkstra] {
                let out = planner
                    .plan(&request, 0, &mut NoopObserver)
                    .unwrap_or_else(|e| {
                        panic!("{} #{i} {}: {e}", scen_path.display(), planner.name())
                    });
                // MovingAI maps are unit grids: length in m = length in cells.
                assert!(
                    (out.length_m - s.optimal_length).abs() <= tolerance,
                    "{} #{i} {}: {} vs optimal {}",
                    scen_path.display(),
                    planner.name(),
                    out.length_m,
                    s.optimal_length
                );
                checked += 1;
            }
        }
    }
    assert!(checked >= 2 * 10 * FIRST, "only {checked} searches checked");
    eprintln!("{checked} MovingAI searches matched their optimal length");
}
