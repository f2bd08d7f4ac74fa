//! Block worlds from 0/1 matrices: one rectangle per greedily merged run of blocks, and
//! rasterised, the blocks' union is exactly the matrix's cells.

use std::path::Path;

use antnav_grid::{CellState, GridCoord};
use antnav_world::{Contact, Shape, World, rasterise_with};
use nalgebra::{Point2, Vector2};

fn fixture(name: &str) -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures")
        .join(name)
}

#[test]
fn block_fixture_merges_into_three_rectangles() {
    let w = World::from_file(&fixture("blocks.toml")).unwrap_or_else(|e| panic!("{e}"));
    // Bounds from the matrix: 4 x 3 blocks of 0.5 m at (1, 2).
    assert_eq!(w.bounds.min_m, Point2::new(1.0, 2.0));
    assert_eq!(w.bounds.max_m, Point2::new(3.0, 3.5));
    // The greedy scan from the bottom row: column 3 rows 0..2, then column 1 rows 1..3, then
    // column 0 row 2 (rows counted from the bottom).
    assert_eq!(
        w.obstacles,
        vec![
            Shape::Rectangle {
                centre_m: Point2::new(2.75, 2.5),
                half_extents_m: Vector2::new(0.25, 0.5),
                yaw_rad: 0.0
            },
            Shape::Rectangle {
                centre_m: Point2::new(1.75, 3.0),
                half_extents_m: Vector2::new(0.25, 0.5),
                yaw_rad: 0.0
            },
            Shape::Rectangle {
                centre_m: Point2::new(1.25, 3.25),
                half_extents_m: Vector2::new(0.25, 0.25),
                yaw_rad: 0.0
            },
        ]
    );
}

#[test]
fn rasterised_blocks_are_exactly_the_matrix_cells() {
    let w = World::from_file(&fixture("blocks.toml")).unwrap_or_else(|e| panic!("{e}"));
    let matrix = antnav_grid::io::matrix::read_matrix(&fixture("blocks_4x3.txt")).unwrap();
    for per_block in [1usize, 2, 10] {
        let res = 0.5 / per_block as f64;
        let g = rasterise_with(&w, res, Contact::Open).unwrap();
        assert_eq!((g.width(), g.height()), (4 * per_block, 3 * per_block));
        for i in 0..g.len() {
            let c = g.coord(i);
            let block = GridCoord::new(c.x / per_block, c.y / per_block);
            assert_eq!(
                g.cells()[i],
                matrix.get(block),
                "cell {c:?} at {per_block} cells per block"
            );
        }
    }
    // Closed contact adds the ring of cells that touch a block.
    let closed = w.rasterise().unwrap();
    let open = rasterise_with(&w, 0.05, Contact::Open).unwrap();
    let occupied = |g: &antnav_grid::OccupancyGrid| {
        g.cells()
            .iter()
            .filter(|&&c| c == CellState::Occupied)
            .count()
    };
    assert_eq!(occupied(&open), 5 * 100);
    assert!(occupied(&closed) > occupied(&open));
}

#[test]
fn blocks_with_walls_and_obstacles_keep_their_order() {
    let text = format!(
        "name = \"mix\"\n[bounds]\nmin_m = [0, 0]\nmax_m = [4, 4]\n[walls]\nthickness_m = 0.1\n\
         [blocks]\nmatrix = \"{}\"\ncell_size_m = 0.5\n\
         [[obstacle]]\nkind = \"circle\"\ncentre_m = [3, 3]\nradius_m = 0.2\n",
        fixture("blocks_4x3.txt").display()
    );
    let w = World::from_toml_str(&text, "mix.toml").unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(w.obstacles.len(), 4 + 3 + 1);
    assert!(matches!(w.obstacles[7], Shape::Circle { .. }));
    // The matrix sits at bounds.min_m by default.
    assert_eq!(
        w.obstacles[4],
        Shape::Rectangle {
            centre_m: Point2::new(1.75, 0.5),
            half_extents_m: Vector2::new(0.25, 0.5),
            yaw_rad: 0.0
        }
    );
}
