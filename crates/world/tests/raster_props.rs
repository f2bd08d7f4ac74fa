//! Property tests of the rasteriser on random shapes: no free cell meets an obstacle, and no
//! occupied cell lies further from one than its touch (so no occupied cell's centre is further
//! than half a cell diagonal from the shape).

mod common;

use antnav_grid::CellState;
use antnav_world::{Bounds, Shape, TOUCH_TOLERANCE_M, World, rasterise};
use common::{Square, point_shape_distance, square_shape_gap};
use nalgebra::{Point2, Vector2};
use proptest::prelude::*;

fn arb_point() -> impl Strategy<Value = Point2<f64>> {
    (0.2..2.8f64, 0.2..2.8f64).prop_map(|(x, y)| Point2::new(x, y))
}

/// Circles, rotated rectangles, and star-shaped polygons (simple, often concave): vertices at
/// increasing angles about a centre with random radii.
fn arb_shape() -> impl Strategy<Value = Shape> {
    let circle = (arb_point(), 0.01..1.2f64)
        .prop_map(|(centre_m, radius_m)| Shape::Circle { centre_m, radius_m });
    let rectangle = (arb_point(), 0.01..1.0f64, 0.01..1.0f64, -3.2..3.2f64).prop_map(
        |(centre_m, hx, hy, yaw_rad)| Shape::Rectangle {
            centre_m,
            half_extents_m: Vector2::new(hx, hy),
            yaw_rad,
        },
    );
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

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn rasterised_cells_agree_with_the_shape(
        shape in arb_shape(),
        resolution_m in 0.04..0.3f64,
    ) {
        let world = World {
            name: "prop".into(),
            bounds: Bounds::new(Point2::new(0.0, 0.0), Point2::new(3.0, 3.0)).unwrap(),
            resolution_m,
            obstacles: vec![shape.clone()],
        };
        let grid = rasterise(&world, resolution_m).unwrap();
        let half_diagonal_m = resolution_m * std::f64::consts::SQRT_2 / 2.0;
        for i in 0..grid.len() {
            let c = grid.coord(i);
            let sq = Square::of(&grid, c);
            let gap = square_shape_gap(&sq, &shape);
            match grid.cells()[i] {
                CellState::Free => prop_assert!(
                    gap > 0.0,
                    "free cell {:?} meets the shape", c
                ),
                _ => {
                    prop_assert!(
                        gap <= 2.0 * TOUCH_TOLERANCE_M,
                        "occupied cell {:?} is {} m from the shape", c, gap
                    );
                    let d = point_shape_distance(sq.centre, &shape);
                    prop_assert!(
                        d <= half_diagonal_m + 2.0 * TOUCH_TOLERANCE_M,
                        "occupied cell {:?}: centre {} m from the shape", c, d
                    );
                }
            }
        }
    }
}
