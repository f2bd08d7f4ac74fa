//! Property tests of the rasteriser on random worlds: no free cell meets an obstacle, and no
//! occupied cell lies further from the nearest one than its touch (so no occupied cell's centre
//! is further than half a cell diagonal from a shape). The worlds reach the hard cases: one to
//! four shapes, coordinates often snapped to half cells (shapes tangent to cell edges, edges on
//! grid lines, rectangles at 0 or 90 degrees), and worlds placed far from the origin.

mod common;

use antnav_grid::CellState;
use antnav_world::{Bounds, Shape, TOUCH_TOLERANCE_M, World, WorldError, rasterise};
use common::{Square, point_shape_distance, square_shape_gap};
use nalgebra::{Point2, Vector2};
use proptest::prelude::*;

/// A world's resolution: the usual ones (also 1/8 m, exact in binary) or any in 0.04..0.3 m.
fn arb_resolution() -> impl Strategy<Value = f64> {
    prop_oneof![Just(0.05), Just(0.1), Just(0.125), Just(0.25), 0.04..0.3f64,]
}

/// Where the world's lower-left corner lies: the origin, or far from it.
fn arb_offset() -> impl Strategy<Value = Vector2<f64>> {
    prop_oneof![
        Just(Vector2::new(0.0, 0.0)),
        Just(Vector2::new(1000.5, -250.25)),
        Just(Vector2::new(-12_345.0, 678.0)),
        (-5000.0..5000.0f64, -5000.0..5000.0f64).prop_map(|(x, y)| Vector2::new(x, y)),
    ]
}

/// `v` rounded to a multiple of half of `resolution_m` when `snap`.
fn snapped(v: f64, resolution_m: f64, snap: bool) -> f64 {
    if snap {
        let half = resolution_m / 2.0;
        (v / half).round() * half
    } else {
        v
    }
}

/// A shape in world-local coordinates (0..3 m), placed at `offset`, snapped to half cells of
/// `resolution_m` when `snap`.
fn place(shape: Shape, offset: Vector2<f64>, resolution_m: f64, snap: bool) -> Shape {
    let p = |q: Point2<f64>| {
        Point2::new(
            snapped(q.x, resolution_m, snap),
            snapped(q.y, resolution_m, snap),
        ) + offset
    };
    let len = |v: f64| snapped(v, resolution_m, snap).max(resolution_m / 2.0);
    match shape {
        Shape::Circle { centre_m, radius_m } => Shape::Circle {
            centre_m: p(centre_m),
            radius_m: len(radius_m),
        },
        Shape::Rectangle {
            centre_m,
            half_extents_m,
            yaw_rad,
        } => Shape::Rectangle {
            centre_m: p(centre_m),
            half_extents_m: Vector2::new(len(half_extents_m.x), len(half_extents_m.y)),
            yaw_rad,
        },
        Shape::Polygon { vertices_m } => {
            // Snapping can land neighbouring vertices on one point: keep one of them.
            let mut snapped_m: Vec<Point2<f64>> = Vec::with_capacity(vertices_m.len());
            for q in vertices_m.into_iter().map(p) {
                if snapped_m.last() != Some(&q) {
                    snapped_m.push(q);
                }
            }
            while snapped_m.len() > 1 && snapped_m.first() == snapped_m.last() {
                snapped_m.pop();
            }
            Shape::Polygon {
                vertices_m: snapped_m,
            }
        }
    }
}

fn arb_point() -> impl Strategy<Value = Point2<f64>> {
    (0.2..2.8f64, 0.2..2.8f64).prop_map(|(x, y)| Point2::new(x, y))
}

/// Circles, rotated rectangles, and star-shaped polygons (simple, often concave): vertices at
/// increasing angles about a centre with random radii.
fn arb_shape() -> impl Strategy<Value = Shape> {
    let circle = (arb_point(), 0.01..1.2f64)
        .prop_map(|(centre_m, radius_m)| Shape::Circle { centre_m, radius_m });
    let yaw = prop_oneof![Just(0.0), Just(std::f64::consts::FRAC_PI_2), -3.2..3.2f64];
    let rectangle =
        (arb_point(), 0.01..1.0f64, 0.01..1.0f64, yaw).prop_map(|(centre_m, hx, hy, yaw_rad)| {
            Shape::Rectangle {
                centre_m,
                half_extents_m: Vector2::new(hx, hy),
                yaw_rad,
            }
        });
    let polygon = (
        arb_point(),
        prop::collection::vec((0.0..0.6f64, 0.1..1.3f64), 3..10),
        0.0..6.3f64,
    )
        .prop_map(|(centre, spokes, phase)| {
            let n = spokes.len() as f64;
            let vertices_m = spokes
                .iter()
                .enumerate()
                .map(|(i, &(jitter, r))| {
                    // Angles strictly increase: sector i spans 2*pi/n, jitter keeps inside it.
                    let a = phase + (i as f64 + 0.2 + jitter) * std::f64::consts::TAU / n;
                    Point2::new(centre.x + r * a.cos(), centre.y + r * a.sin())
                })
                .collect();
            Shape::Polygon { vertices_m }
        });
    prop_oneof![circle, rectangle, polygon]
}

/// A world of one to four shapes, its resolution and whether its coordinates were snapped.
fn arb_world() -> impl Strategy<Value = (World, bool)> {
    (
        prop::collection::vec(arb_shape(), 1..5),
        arb_resolution(),
        arb_offset(),
        any::<bool>(),
    )
        .prop_map(|(shapes, resolution_m, offset, snap)| {
            let min = Point2::new(0.0, 0.0) + offset;
            let max = Point2::new(3.0, 3.0) + offset;
            let world = World {
                name: "prop".into(),
                bounds: Bounds::new(min, max).expect("a 3 m square"),
                resolution_m,
                obstacles: shapes
                    .into_iter()
                    .map(|s| place(s, offset, resolution_m, snap))
                    .collect(),
            };
            (world, snap)
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn rasterised_cells_agree_with_the_shapes((world, snapped) in arb_world()) {
        let resolution_m = world.resolution_m;
        let grid = match rasterise(&world, resolution_m) {
            Ok(grid) => grid,
            // Snapping a star-shaped polygon to half cells can fold it (fewer than three
            // vertices, collinear or crossing edges); the rasteriser refuses such a shape by
            // name, which is its contract, so the case is drawn again.
            Err(WorldError::Obstacle { .. }) if snapped => {
                prop_assume!(false);
                unreachable!()
            }
            Err(e) => panic!("an unsnapped world must rasterise: {e}"),
        };
        let half_diagonal_m = resolution_m * std::f64::consts::SQRT_2 / 2.0;
        for i in 0..grid.len() {
            let c = grid.coord(i);
            let sq = Square::of(&grid, c);
            let gap = world
                .obstacles
                .iter()
                .map(|s| square_shape_gap(&sq, s))
                .fold(f64::INFINITY, f64::min);
            match grid.cells()[i] {
                CellState::Free => prop_assert!(
                    gap > 0.0,
                    "free cell {:?} meets a shape", c
                ),
                _ => {
                    prop_assert!(
                        gap <= 2.0 * TOUCH_TOLERANCE_M,
                        "occupied cell {:?} is {} m from every shape", c, gap
                    );
                    let d = world
                        .obstacles
                        .iter()
                        .map(|s| point_shape_distance(sq.centre, s))
                        .fold(f64::INFINITY, f64::min);
                    prop_assert!(
                        d <= half_diagonal_m + 2.0 * TOUCH_TOLERANCE_M,
                        "occupied cell {:?}: centre {} m from every shape", c, d
                    );
                }
            }
        }
    }
}

/// The snapped worlds do reach the tangent case: a circle of radius one cell centred on a
/// grid corner touches four cells' edges exactly, and the closed contact occupies them.
#[test]
fn a_snapped_circle_tangent_to_cell_edges_occupies_the_cells_it_touches() {
    let offset = Vector2::new(1000.5, -250.25);
    let r = 0.25;
    let world = World {
        name: "tangent".into(),
        bounds: Bounds::new(
            Point2::new(0.0, 0.0) + offset,
            Point2::new(3.0, 3.0) + offset,
        )
        .unwrap(),
        resolution_m: r,
        obstacles: vec![place(
            Shape::Circle {
                centre_m: Point2::new(1.5, 1.5),
                radius_m: r,
            },
            offset,
            r,
            true,
        )],
    };
    let grid = rasterise(&world, r).unwrap();
    // The circle spans cells 5 and 6 in x and y, and touches the edges of cells 4 and 7 at
    // (1.25, 1.5), (1.75, 1.5), (1.5, 1.25), (1.5, 1.75): eight touching cells, four inside.
    let occupied: Vec<(usize, usize)> = (0..grid.len())
        .filter(|&i| grid.cells()[i] != CellState::Free)
        .map(|i| (grid.coord(i).x, grid.coord(i).y))
        .collect();
    for inside in [(5, 5), (5, 6), (6, 5), (6, 6)] {
        assert!(occupied.contains(&inside), "{inside:?} in {occupied:?}");
    }
    for touched in [
        (4, 5),
        (4, 6),
        (7, 5),
        (7, 6),
        (5, 4),
        (6, 4),
        (5, 7),
        (6, 7),
    ] {
        assert!(occupied.contains(&touched), "{touched:?} in {occupied:?}");
    }
    assert_eq!(occupied.len(), 12, "{occupied:?}");
}
