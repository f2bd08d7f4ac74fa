//! Every shipped world file loads and rasterises; the named ones have the layout they claim.

use std::path::{Path, PathBuf};

use antnav_grid::reach::is_reachable;
use antnav_grid::{CellState, DiagonalRule, OccupancyGrid};
use antnav_world::{Contact, Shape, World, rasterise_with};

/// Burger robot radius used by the ROBOTIS firmware, m (the ROBOTIS TurtleBot3 firmware's robot radius).
const BURGER_RADIUS_M: f64 = 0.105;

fn worlds_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../worlds")
}

fn load(name: &str) -> World {
    World::from_file(&worlds_dir().join(name)).unwrap_or_else(|e| panic!("{e}"))
}

fn reachable(grid: &OccupancyGrid, from: (f64, f64), to: (f64, f64)) -> bool {
    let a = grid
        .cell_from_world(from.0, from.1)
        .expect("start in the grid");
    let b = grid.cell_from_world(to.0, to.1).expect("goal in the grid");
    assert!(grid.is_free(a), "start {from:?} is not free");
    assert!(grid.is_free(b), "goal {to:?} is not free");
    is_reachable(grid, a, b, DiagonalRule::NoCornerCutting)
}

#[test]
fn every_world_file_loads_and_rasterises() {
    let mut n = 0;
    for entry in std::fs::read_dir(worlds_dir()).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().and_then(|e| e.to_str()) != Some("toml") {
            continue;
        }
        let w = World::from_file(&path).unwrap_or_else(|e| panic!("{e}"));
        assert!(!w.obstacles.is_empty(), "{}", path.display());
        w.validate()
            .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let g = w
            .rasterise()
            .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        assert!(g.count_free() > 0, "{}", path.display());
        n += 1;
    }
    assert!(n >= 4, "only {n} world files found");
}

#[test]
fn lab_is_a_walled_2p5m_room_crossable_by_the_burger() {
    let w = load("lab_2p5m.toml");
    assert_eq!(w.name, "lab_2p5m");
    assert_eq!((w.bounds.width_m(), w.bounds.height_m()), (2.5, 2.5));
    assert_eq!(w.obstacles.len(), 4 + 4);
    let g = w.planning_grid(BURGER_RADIUS_M).unwrap();
    assert_eq!((g.width(), g.height()), (50, 50));
    assert!(reachable(&g, (0.3, 0.3), (2.2, 2.2)));
}

#[test]
fn office_rooms_connect_through_0p8m_doors() {
    let w = load("office_10x8.toml");
    assert_eq!((w.bounds.width_m(), w.bounds.height_m()), (10.0, 8.0));
    assert_eq!(w.obstacles.len(), 4 + 10 + 14);
    assert!(
        w.obstacles
            .iter()
            .any(|o| matches!(o, Shape::Polygon { .. }))
    );
    assert!(
        w.obstacles
            .iter()
            .any(|o| matches!(o, Shape::Circle { .. }))
    );
    assert!(
        w.obstacles
            .iter()
            .any(|o| matches!(o, Shape::Rectangle { yaw_rad, .. } if *yaw_rad != 0.0))
    );
    let g = w.planning_grid(BURGER_RADIUS_M).unwrap();
    assert_eq!((g.width(), g.height()), (200, 160));
    let corridor = (0.5, 4.25);
    for room in [(2.0, 2.0), (5.25, 3.0), (8.5, 1.5), (2.5, 6.0), (6.0, 5.6)] {
        assert!(reachable(&g, corridor, room), "room at {room:?}");
    }
    // A door is 0.8 m: open for the Burger (0.21 m wide), closed for a robot 0.9 m wide.
    let wide = w.planning_grid(0.45).unwrap();
    let a = wide.cell_from_world(0.8, 4.25).unwrap();
    let b = wide.cell_from_world(2.0, 2.0).unwrap();
    assert!(wide.is_free(a) && wide.is_free(b));
    assert!(!is_reachable(&wide, a, b, DiagonalRule::NoCornerCutting));
}

#[test]
fn warehouse_aisles_connect() {
    let w = load("warehouse_20x15.toml");
    assert_eq!((w.bounds.width_m(), w.bounds.height_m()), (20.0, 15.0));
    assert_eq!(w.obstacles.len(), 4 + 10 + 3 + 6);
    let g = w.planning_grid(BURGER_RADIUS_M).unwrap();
    assert_eq!((g.width(), g.height()), (400, 300));
    let staging = (1.0, 1.0);
    for aisle in [
        (9.0, 3.25),
        (15.0, 5.75),
        (9.0, 10.75),
        (12.25, 4.5),
        (19.0, 13.5),
    ] {
        assert!(reachable(&g, staging, aisle), "aisle at {aisle:?}");
    }
    // Rack cells are occupied.
    assert!(!g.is_free(g.cell_from_world(8.0, 7.0).unwrap()));
}

#[test]
fn ros_map_world_gives_back_its_pixels() {
    let w = load("lab_scan_map.toml");
    assert_eq!(w.bounds.min_m, nalgebra::Point2::new(-0.5, -0.25));
    assert_eq!((w.bounds.width_m(), w.bounds.height_m()), (2.5, 2.0));
    let map =
        antnav_grid::io::ros::read_map_yaml(&worlds_dir().join("maps/lab_scan.yaml")).unwrap();
    // With open contact, rasterising at the map's own resolution reproduces its obstacle
    // cells (occupied or unknown) exactly.
    let g = rasterise_with(&w, map.resolution_m(), Contact::Open).unwrap();
    assert_eq!((g.width(), g.height()), (map.width(), map.height()));
    for i in 0..map.len() {
        let expected = if map.cells()[i] == CellState::Free {
            CellState::Free
        } else {
            CellState::Occupied
        };
        assert_eq!(g.cells()[i], expected, "cell {:?}", map.coord(i));
    }
}

/// The `# start-cell: N` / `# goal-cell: N` header values of a unit-grid map (paper Eq. 1
/// numbers).
fn header_cell(text: &str, key: &str) -> u64 {
    text.lines()
        .find_map(|l| l.strip_prefix(&format!("# {key}:")))
        .and_then(|v| v.trim().parse().ok())
        .unwrap_or_else(|| panic!("no `# {key}:` header"))
}

#[test]
fn block_worlds_are_their_unit_grids_in_0p5m_blocks() {
    use antnav_grid::numbering::coord_from_paper_number;
    for (toml, txt) in [
        ("sim1_traps_blocks.toml", "sim1_traps_20x20.txt"),
        ("sim2_simple_blocks.toml", "sim2_simple_20x20.txt"),
        ("sim2_complex_blocks.toml", "sim2_complex_20x20.txt"),
        ("sim3_blocks.toml", "sim3_30x30.txt"),
        ("sim4_blocks.toml", "sim4_20x20.txt"),
    ] {
        let w = load(toml);
        let txt_path = worlds_dir().join(txt);
        let matrix = antnav_grid::io::matrix::read_matrix(&txt_path).unwrap();
        let n = matrix.width();
        assert_eq!(
            w.obstacles.len(),
            4 + antnav_world::merge_obstacle_cells(&matrix).len(),
            "{toml}"
        );
        // Open contact at 0.05 m: 10 x 10 cells per block, 2 cells of wall around.
        let g = rasterise_with(&w, 0.05, Contact::Open).unwrap();
        assert_eq!((g.width(), g.height()), (10 * n + 4, 10 * n + 4), "{toml}");
        for i in 0..g.len() {
            let c = g.coord(i);
            let inside = (2..10 * n + 2).contains(&c.x) && (2..10 * n + 2).contains(&c.y);
            let expected = if inside {
                matrix.get(antnav_grid::GridCoord::new((c.x - 2) / 10, (c.y - 2) / 10))
            } else {
                CellState::Occupied
            };
            assert_eq!(g.cells()[i], expected, "{toml}: cell {c:?}");
        }
        // The Burger gets from the start block to the goal block on the planning grid.
        let text = std::fs::read_to_string(&txt_path).unwrap();
        let planning = w.planning_grid(BURGER_RADIUS_M).unwrap();
        let centre = |number: u64| {
            let c = coord_from_paper_number(n, n, number).unwrap();
            (c.x as f64 * 0.5 + 0.25, c.y as f64 * 0.5 + 0.25)
        };
        let (s, t) = (
            centre(header_cell(&text, "start-cell")),
            centre(header_cell(&text, "goal-cell")),
        );
        assert!(reachable(&planning, s, t), "{toml}: {s:?} -> {t:?}");
    }
}
