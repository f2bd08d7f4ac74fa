//! The distance transform and inflation against brute force on random grids.

use antnav_grid::inflate::inflate;
use antnav_grid::{CellState, GridCoord, OccupancyGrid, distance_transform};
use proptest::prelude::*;

/// Random grids up to 14x14, each cell free, occupied or unknown with weights set by `density`.
fn grids() -> impl Strategy<Value = OccupancyGrid> {
    (
        1usize..=14,
        1usize..=14,
        0u32..=100,
        prop::sample::select(vec![1.0, 0.05, 0.25]),
    )
        .prop_flat_map(|(w, h, density, res)| {
            prop::collection::vec(0u32..100, w * h).prop_map(move |r| {
                let cells = r
                    .into_iter()
                    .map(|v| {
                        if v < density / 5 {
                            CellState::Unknown
                        } else if v < density / 3 {
                            CellState::Occupied
                        } else {
                            CellState::Free
                        }
                    })
                    .collect();
                OccupancyGrid::from_cells(w, h, res, cells).expect("valid random grid")
            })
        })
}

/// Distance of `c` to the nearest non-free cell by trying them all, m.
fn brute_distance_m(g: &OccupancyGrid, c: GridCoord) -> f64 {
    let mut best = f64::INFINITY;
    for i in 0..g.len() {
        if g.cells()[i] != CellState::Free {
            let o = g.coord(i);
            let (dx, dy) = (c.x.abs_diff(o.x) as f64, c.y.abs_diff(o.y) as f64);
            best = best.min((dx * dx + dy * dy).sqrt() * g.resolution_m());
        }
    }
    best
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    #[test]
    fn distance_transform_equals_brute_force(g in grids()) {
        let field = distance_transform(&g);
        prop_assert_eq!(field.as_slice().len(), g.len());
        for i in 0..g.len() {
            let c = g.coord(i);
            // Both compute sqrt(integer) * resolution, so they agree exactly.
            prop_assert_eq!(field.distance_m(c), brute_distance_m(&g, c), "cell {:?}", c);
        }
    }

    #[test]
    fn inflation_equals_brute_force(g in grids(), radius_cells in 0.0f64..6.0) {
        let radius_m = radius_cells * g.resolution_m();
        let inflated = inflate(&g, radius_m).unwrap();
        prop_assert_eq!((inflated.width(), inflated.height()), (g.width(), g.height()));
        prop_assert_eq!(inflated.resolution_m(), g.resolution_m());
        for i in 0..g.len() {
            let c = g.coord(i);
            let d = brute_distance_m(&g, c);
            let want = match g.cells()[i] {
                CellState::Free if d.is_finite() && d <= radius_m * (1.0 + 1e-9) => {
                    CellState::Occupied
                }
                s => s,
            };
            prop_assert_eq!(inflated.cells()[i], want, "cell {:?}", c);
        }
    }
}
