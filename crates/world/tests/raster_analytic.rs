//! The rasteriser against analytic answers: circles by the distance from the centre to each
//! cell's square, rotated rectangles by an independent separating-axis test, a concave polygon
//! by edge and containment tests.

mod common;

use antnav_grid::{CellState, GridCoord, OccupancyGrid};
use antnav_world::{Bounds, Contact, Shape, TOUCH_TOLERANCE_M, World, rasterise, rasterise_with};
use common::{Square, sat_gap_square_rectangle, square_polygon_gap};
use nalgebra::{Point2, Vector2};

fn world(max_x: f64, max_y: f64, obstacles: Vec<Shape>) -> World {
    World {
        name: "t".into(),
        bounds: Bounds::new(Point2::new(0.0, 0.0), Point2::new(max_x, max_y)).expect("bounds"),
        resolution_m: 0.05,
        obstacles,
    }
}

fn cells(grid: &OccupancyGrid) -> impl Iterator<Item = GridCoord> + '_ {
    (0..grid.len()).map(|i| grid.coord(i))
}

fn count_occupied(grid: &OccupancyGrid) -> usize {
    grid.cells()
        .iter()
        .filter(|&&c| c == CellState::Occupied)
        .count()
}

/// Checks a closed-contact `grid` against the analytic gap (0 = the closed square meets the
/// shape): a cell with gap 0 (or within 1 nm of it, f64 rounding of the analytic answer) must
/// be occupied, one with gap above twice the touch tolerance must be free. Returns how many
/// cells fell in between (either answer is right there).
fn check_against(grid: &OccupancyGrid, gap: impl Fn(&Square) -> f64) -> usize {
    let mut undecided = 0;
    for c in cells(grid) {
        let g = gap(&Square::of(grid, c));
        let occupied = grid.get(c) == CellState::Occupied;
        if g <= 1e-9 {
            assert!(occupied, "cell {c:?} meets the shape but is free");
        } else if g > 2.0 * TOUCH_TOLERANCE_M {
            assert!(!occupied, "cell {c:?} is {g} m from the shape but occupied");
        } else {
            undecided += 1;
        }
    }
    undecided
}

#[test]
fn circle_cells_are_those_within_the_radius_of_their_square() {
    for (centre, radius_m, res) in [
        (Point2::new(1.3, 0.9), 0.55, 0.1),
        (Point2::new(1.234, 1.111), 0.333, 0.05),
        (Point2::new(0.02, 1.98), 0.4, 0.07),
        (Point2::new(1.5, 1.0), 0.01, 0.05),
    ] {
        let w = world(
            3.0,
            2.0,
            vec![Shape::Circle {
                centre_m: centre,
                radius_m,
            }],
        );
        let g = rasterise(&w, res).unwrap();
        let undecided = check_against(&g, |sq| (sq.distance_to(centre) - radius_m).max(0.0));
        assert_eq!(undecided, 0, "no cell should lie within 20 µm of touching");
    }
}

#[test]
fn a_circle_tangent_to_cells_occupies_them_when_closed_and_not_when_open() {
    // Centre on a grid corner, radius two cells: the squares just outside the disc along the
    // axes touch it at one point, where the distance is exactly the radius.
    let w = world(
        2.0,
        2.0,
        vec![Shape::Circle {
            centre_m: Point2::new(1.0, 1.0),
            radius_m: 0.5,
        }],
    );
    let closed = rasterise(&w, 0.25).unwrap();
    let open = rasterise_with(&w, 0.25, Contact::Open).unwrap();
    for c in cells(&closed) {
        let d = Square::of(&closed, c).distance_to(Point2::new(1.0, 1.0));
        assert_eq!(
            closed.get(c) == CellState::Occupied,
            d <= 0.5,
            "{c:?} d {d}"
        );
        assert_eq!(open.get(c) == CellState::Occupied, d < 0.5, "{c:?} d {d}");
    }
    // Open: the 4 x 4 cells around the centre (the farthest point of the nearest corner cell
    // is sqrt(2) * 0.25 = 0.354 m away). Closed adds the 8 cells tangent to the circle, two on
    // each side, whose nearest point is exactly 0.5 m away.
    assert_eq!(count_occupied(&open), 16);
    assert_eq!(count_occupied(&closed), 24);
}

#[test]
fn rotated_rectangle_cells_match_the_separating_axis_test() {
    for yaw_deg in [0.0_f64, 10.0, 30.0, 45.0, 60.0, 90.0, 137.0, -20.0] {
        let centre = Point2::new(1.47, 1.03);
        let half = Vector2::new(0.61, 0.23);
        let yaw_rad = yaw_deg.to_radians();
        let w = world(
            3.0,
            2.0,
            vec![Shape::Rectangle {
                centre_m: centre,
                half_extents_m: half,
                yaw_rad,
            }],
        );
        let g = rasterise(&w, 0.05).unwrap();
        let undecided = check_against(&g, |sq| {
            sat_gap_square_rectangle(sq, centre, half, yaw_rad).max(0.0)
        });
        assert_eq!(undecided, 0, "yaw {yaw_deg}");
    }
}

#[test]
fn grid_aligned_rectangle_gains_a_ring_when_closed() {
    // Corners on grid lines: x 0.5..1.0 (2 columns of 0.25 m), y 0.5..1.5 (4 rows).
    let w = world(
        2.0,
        2.0,
        vec![Shape::axis_aligned_box(
            Point2::new(0.5, 0.5),
            Point2::new(1.0, 1.5),
        )],
    );
    assert_eq!(
        count_occupied(&rasterise_with(&w, 0.25, Contact::Open).unwrap()),
        2 * 4
    );
    assert_eq!(count_occupied(&rasterise(&w, 0.25).unwrap()), 4 * 6);
}

#[test]
fn concave_polygon_cells_match_edge_and_containment_tests() {
    // A U shape: the notch must stay free where it is wider than a cell.
    let u: Vec<Point2<f64>> = [
        [0.3, 0.3],
        [2.3, 0.3],
        [2.3, 1.7],
        [1.8, 1.7],
        [1.8, 0.8],
        [0.8, 0.8],
        [0.8, 1.7],
        [0.3, 1.7],
    ]
    .iter()
    .map(|p| Point2::new(p[0] + 0.013, p[1] + 0.007))
    .collect();
    let w = world(
        3.0,
        2.0,
        vec![Shape::Polygon {
            vertices_m: u.clone(),
        }],
    );
    let g = rasterise(&w, 0.05).unwrap();
    let undecided = check_against(&g, |sq| square_polygon_gap(sq, &u));
    assert_eq!(undecided, 0);
    // The notch centre is free, the base is occupied.
    assert!(g.is_free(g.cell_from_world(1.3, 1.4).unwrap()));
    assert!(!g.is_free(g.cell_from_world(1.3, 0.5).unwrap()));
}

#[test]
fn cells_outside_the_bounds_do_not_exist_and_shapes_are_clipped() {
    // 1.0 x 0.52 m at 0.1 m: 10 x 6 cells (the last row only partly inside).
    let w = World {
        name: "t".into(),
        bounds: Bounds::new(Point2::new(-0.5, 2.0), Point2::new(0.5, 2.52)).unwrap(),
        resolution_m: 0.1,
        obstacles: vec![Shape::Circle {
            centre_m: Point2::new(0.5, 2.0),
            radius_m: 0.25,
        }],
    };
    let g = w.rasterise().unwrap();
    assert_eq!((g.width(), g.height()), (10, 6));
    assert_eq!((g.origin().x_m, g.origin().y_m), (-0.5, 2.0));
    // Only the quarter disc inside the bounds: columns 7..9, rows 0..2.
    check_against(&g, |sq| {
        (sq.distance_to(Point2::new(0.5, 2.0)) - 0.25).max(0.0)
    });
    assert!(g.get(GridCoord::new(9, 0)) == CellState::Occupied);
    assert!(g.is_free(GridCoord::new(0, 5)));
}

#[test]
fn planning_grid_inflates_by_the_robot_radius() {
    let w = world(
        2.0,
        2.0,
        vec![Shape::axis_aligned_box(
            Point2::new(0.9, 0.9),
            Point2::new(1.1, 1.1),
        )],
    );
    let raw = w.rasterise().unwrap();
    let inflated = w.planning_grid(0.105).unwrap();
    assert!(count_occupied(&inflated) > count_occupied(&raw));
    // Every occupied raw cell stays occupied; a cell 0.1 m from the box becomes occupied, one
    // 0.3 m away stays free.
    for c in cells(&raw) {
        if raw.get(c) == CellState::Occupied {
            assert_eq!(inflated.get(c), CellState::Occupied);
        }
    }
    assert!(!inflated.is_free(inflated.cell_from_world(1.22, 1.0).unwrap()));
    assert!(inflated.is_free(inflated.cell_from_world(1.45, 1.0).unwrap()));
    assert!(w.planning_grid(-1.0).is_err());
}

#[test]
fn bad_resolutions_and_obstacles_are_errors() {
    let w = world(1.0, 1.0, vec![]);
    assert!(rasterise(&w, 0.0).is_err());
    assert!(rasterise(&w, f64::NAN).is_err());
    let bad = world(
        1.0,
        1.0,
        vec![Shape::Polygon {
            vertices_m: vec![Point2::new(0.0, 0.0), Point2::new(1.0, 1.0)],
        }],
    );
    let e = rasterise(&bad, 0.1).unwrap_err();
    assert!(e.to_string().starts_with("obstacle 0:"), "{e}");
}
