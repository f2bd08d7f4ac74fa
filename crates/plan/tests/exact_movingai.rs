//! A* and Dijkstra match the published optimal lengths of MovingAI scenarios (no corner
//! cutting): the first 30 scenarios and the last (among the longest) of every `.scen` in
//! `../shared/bench-data/movingai`, within `antnav_grid::io::movingai::length_tolerance` (the
//! definition `antnav movingai` uses). Needs the folder: the test is ignored by default and
//! fails when run without it (`cargo test -p antnav-plan --test exact_movingai --
//! --include-ignored`; `.ci/run` does). The full check of every scenario is `antnav movingai`
//! in release mode.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use antnav_grid::io::movingai::{file_decimals, length_tolerance, read_map, read_scen};
use antnav_grid::{DiagonalRule, OccupancyGrid};
use antnav_plan::{AStar, Dijkstra, NoopObserver, PlanRequest, Planner};

const FIRST: usize = 30;
const LAST: usize = 1;

fn bench_dir() -> PathBuf {
    antnav_testdata::require_bench_data("movingai")
}

fn files_with(dir: &Path, ext: &str) -> Vec<PathBuf> {
    antnav_testdata::files_with(dir, ext).expect("bench folder readable")
}

#[test]
#[ignore = "needs ../shared/bench-data/movingai (run with --include-ignored)"]
fn astar_and_dijkstra_match_movingai_optimal_lengths() {
    let dir = bench_dir();
    let mut maps: HashMap<String, OccupancyGrid> = HashMap::new();
    let (astar, dijkstra) = (AStar::new(), Dijkstra::new());
    let mut checked = 0;
    for scen_path in files_with(&dir, "scen") {
        let scenarios = read_scen(&scen_path).unwrap_or_else(|e| panic!("{e}"));
        let n = scenarios.len();
        let decimals = file_decimals(&scenarios);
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
            let tolerance = length_tolerance(decimals, s.optimal_length);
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
