//! Every MovingAI map and scenario file in `../shared/bench-data/movingai` parses, and every
//! scenario's start and goal are free cells of its map. Needs the folder: the tests are ignored
//! by default and fail when run without it (`cargo test -p antnav-grid --test
//! movingai_bench_data -- --include-ignored`; `.ci/run` does).

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use antnav_grid::io::movingai::{read_map, read_scen};

fn bench_dir() -> PathBuf {
    antnav_testdata::require_bench_data("movingai")
}

fn files_with(dir: &Path, ext: &str) -> Vec<PathBuf> {
    antnav_testdata::files_with(dir, ext).expect("bench folder readable")
}

#[test]
#[ignore = "needs ../shared/bench-data/movingai (run with --include-ignored)"]
fn every_map_and_scenario_parses_and_scenarios_sit_on_free_cells() {
    let dir = bench_dir();
    let mut maps = HashMap::new();
    for path in files_with(&dir, "map") {
        let grid = read_map(&path).unwrap_or_else(|e| panic!("{e}"));
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        maps.insert(name, grid);
    }
    assert!(maps.len() >= 10, "{} maps", maps.len());
    let arena = &maps["arena.map"];
    assert_eq!((arena.width(), arena.height()), (49, 49));
    let den = &maps["den011d.map"];
    assert_eq!((den.width(), den.height()), (247, 167));

    let scens = files_with(&dir, "scen");
    assert!(scens.len() >= 10, "{} scenario files", scens.len());
    let mut total = 0;
    for path in scens {
        let list = read_scen(&path).unwrap_or_else(|e| panic!("{e}"));
        assert!(!list.is_empty(), "{} is empty", path.display());
        for s in &list {
            let grid = maps
                .get(s.map_file_name())
                .unwrap_or_else(|| panic!("{}: no map {}", path.display(), s.map_name));
            assert_eq!((s.map_width, s.map_height), (grid.width(), grid.height()));
            assert!(
                grid.is_free(s.start),
                "{}: start {:?}",
                path.display(),
                s.start
            );
            assert!(
                grid.is_free(s.goal),
                "{}: goal {:?}",
                path.display(),
                s.goal
            );
            assert!(s.optimal_decimals <= 8);
        }
        total += list.len();
    }
    eprintln!("{total} scenarios");
    assert!(total > 10_000, "{total} scenarios");
}

#[test]
#[ignore = "needs ../shared/bench-data/movingai (run with --include-ignored)"]
fn decimals_of_the_two_scenario_styles() {
    let dir = bench_dir();
    let ar = read_scen(&dir.join("AR0011SR.map.scen")).unwrap();
    assert_eq!(ar[0].optimal_length, 244.95);
    assert_eq!(ar[0].optimal_decimals, 2);
    let berlin = read_scen(&dir.join("Berlin_0_256.map.scen")).unwrap();
    assert_eq!(berlin[0].optimal_decimals, 8);
    assert_eq!(berlin[0].map_name, "Berlin_0_256.map");
}
