//! The ACO matrices in `../shared/bench-data/aco-maps` parse in both their forms (MATLAB
//! `G=[...]` and derived 0/1 rows) to the same 20x20 grids with the obstacle counts of
//! SOURCES.md. Needs the folder: the test is ignored by default and fails when run without it
//! (`cargo test -p antnav-grid --test aco_maps_bench_data -- --include-ignored`; `.ci/run` does).

use antnav_grid::io::matrix::{read_matrix, write_matrix};
use antnav_grid::{CellState, GridCoord};

#[test]
#[ignore = "needs ../shared/bench-data/aco-maps (run with --include-ignored)"]
fn both_forms_parse_to_the_same_grids_with_the_documented_obstacle_counts() {
    let dir = antnav_testdata::require_bench_data("aco-maps");
    // Obstacle counts from SOURCES.md.
    let cases = [
        ("aco20_xuedidi_yiqun2_G", 118),
        ("aco20_winsleo_improved_ant_G", 112),
        ("aco20_winsleo_traditional_ant_G", 51),
    ];
    for (stem, obstacles) in cases {
        let m = read_matrix(&dir.join(format!("{stem}.m.txt"))).unwrap_or_else(|e| panic!("{e}"));
        let rows =
            read_matrix(&dir.join(format!("{stem}.01.txt"))).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(m, rows, "{stem}");
        assert_eq!((m.width(), m.height()), (20, 20), "{stem}");
        assert_eq!(m.len() - m.count_free(), obstacles, "{stem}");
        // The programs' start G(1,1) and goal G(20,20) are free.
        assert_eq!(m.get(GridCoord::new(0, 19)), CellState::Free, "{stem}");
        assert_eq!(m.get(GridCoord::new(19, 0)), CellState::Free, "{stem}");
        // The derived file is exactly what the writer produces.
        let text = std::fs::read_to_string(dir.join(format!("{stem}.01.txt"))).unwrap();
        assert_eq!(
            write_matrix(&m).lines().collect::<Vec<_>>(),
            text.lines().map(str::trim_end).collect::<Vec<_>>(),
            "{stem}"
        );
    }
    // First row of the classic map: columns 7..9 (1-based) blocked.
    let g = read_matrix(&dir.join("aco20_xuedidi_yiqun2_G.m.txt")).unwrap();
    let top: Vec<bool> = (0..20).map(|x| g.is_free(GridCoord::new(x, 19))).collect();
    assert_eq!(
        top.iter()
            .map(|f| if *f { '0' } else { '1' })
            .collect::<String>(),
        "00000011100000000000"
    );
}
