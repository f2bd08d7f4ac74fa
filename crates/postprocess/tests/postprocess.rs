//! Path post-processing: line of sight against an exact oracle, the shortcut on hand-built maps,
//! the smoother's collision freedom on random maps with A*'s paths, and quality figures worked
//! out by hand.

// Test code: a failed unwrap is a failed test, with its message.
#![allow(clippy::unwrap_used)]

use antnav_plan::ParamError;
use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI, SQRT_2};

use antnav_grid::CellState::{self, Free as F, Occupied as O};
use antnav_grid::path::line_of_sight;
use antnav_grid::path::{count_turns, path_length_m, total_heading_change_rad};
use antnav_grid::{
    DiagonalRule, DistanceField, GridCoord, GridOrigin, MOVES, OccupancyGrid, distance_transform,
};
use antnav_plan::{AStar, Planner};
use antnav_plan::{NoopObserver, PlanRequest};
use antnav_postprocess::{
    DEFAULT_TURN_THRESHOLD_RAD, PostProcess, SmoothParams, polyline_quality, post_process,
    segment_is_free, shortcut, smooth,
};
use proptest::prelude::*;

const RULES: [DiagonalRule; 2] = [DiagonalRule::NoCornerCutting, DiagonalRule::CornerCutting];
const NO_CUT: DiagonalRule = DiagonalRule::NoCornerCutting;
const CUT: DiagonalRule = DiagonalRule::CornerCutting;

fn c(x: usize, y: usize) -> GridCoord {
    GridCoord::new(x, y)
}

/// A unit grid from rows, top row first, `#` occupied.
fn ascii(rows: &[&str]) -> OccupancyGrid {
    let cells = rows
        .iter()
        .flat_map(|r| r.chars())
        .map(|ch| if ch == '#' { O } else { F })
        .collect();
    OccupancyGrid::from_rows_top_first(rows[0].len(), rows.len(), 1.0, cells).unwrap()
}

fn centres(grid: &OccupancyGrid, cells: &[GridCoord]) -> Vec<[f64; 2]> {
    cells.iter().map(|&c| grid.world_from_cell(c)).collect()
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * (1.0 + a.abs().max(b.abs()))
}

fn astar(grid: &OccupancyGrid, s: GridCoord, g: GridCoord, rule: DiagonalRule) -> Vec<GridCoord> {
    let planner = AStar::new();
    let request = PlanRequest::new(grid, s, g).with_diagonal(rule);
    planner.plan(&request, 0, &mut NoopObserver).unwrap().path
}

// ---------------------------------------------------------------------------------------------
// Line of sight

/// Whether the segment between the centres of `a` and `b` meets the square of `cell`: its
/// closed square (`closed`) or its open interior. Exact: with `D = 2 max(1,|dx|) max(1,|dy|)`,
/// every bound on `T = t D` along the segment is an integer.
fn meets(a: GridCoord, b: GridCoord, cell: GridCoord, closed: bool) -> bool {
    let (a, b, cell) = (
        [a.x as i64, a.y as i64],
        [b.x as i64, b.y as i64],
        [cell.x as i64, cell.y as i64],
    );
    let delta = [b[0] - a[0], b[1] - a[1]];
    let d = 2 * delta[0].abs().max(1) * delta[1].abs().max(1);
    let (mut lo, mut hi) = (0i64, d);
    let mut open_lo = i64::MIN;
    let mut open_hi = i64::MAX;
    for k in 0..2 {
        if delta[k] == 0 {
            // The centre's coordinate 2a + 1 is odd: strictly inside its own cell only.
            if cell[k] != a[k] {
                return false;
            }
            continue;
        }
        // 2c <= 2a + 1 + 2 t delta <= 2c + 2, times D / (2 delta).
        let b1 = (2 * cell[k] - 2 * a[k] - 1) * d / (2 * delta[k]);
        let b2 = (2 * cell[k] + 1 - 2 * a[k]) * d / (2 * delta[k]);
        lo = lo.max(b1.min(b2));
        hi = hi.min(b1.max(b2));
        open_lo = open_lo.max(b1.min(b2));
        open_hi = open_hi.min(b1.max(b2));
    }
    if closed {
        lo <= hi
    } else {
        // Some T in [0, D] strictly inside both axis ranges.
        open_lo < open_hi && open_lo < d && open_hi > 0
    }
}

/// The oracle of `line_of_sight`: every cell whose closed square (no corner cutting) or open
/// interior (corner cutting) the segment meets is free.
fn oracle(grid: &OccupancyGrid, a: GridCoord, b: GridCoord, rule: DiagonalRule) -> bool {
    let closed = rule == NO_CUT;
    // A segment between centres stays inside the grid's squares.
    for y in 0..grid.height() {
        for x in 0..grid.width() {
            if meets(a, b, c(x, y), closed) && !grid.is_free(c(x, y)) {
                return false;
            }
        }
    }
    true
}

fn random_grid(width: usize, height: usize, blocked: &[bool]) -> OccupancyGrid {
    let cells: Vec<CellState> = blocked.iter().map(|&b| if b { O } else { F }).collect();
    OccupancyGrid::from_cells(width, height, 1.0, cells).unwrap()
}

#[test]
fn oracle_sees_the_hand_worked_cases() {
    // The segment (0.5, 0.5) -> (2.5, 1.5) crosses x = 1 at y = 0.75, y = 1 at x = 1.5 and
    // x = 2 at y = 1.25: cells (0,0), (1,0), (1,1), (2,1), nothing else.
    let (a, b) = (c(0, 0), c(2, 1));
    let met: Vec<_> = (0..3)
        .flat_map(|x| (0..3).map(move |y| c(x, y)))
        .filter(|&cell| meets(a, b, cell, true))
        .collect();
    assert_eq!(met, vec![c(0, 0), c(1, 0), c(1, 1), c(2, 1)]);
    // Through the corner (1, 1): closed squares of all four cells, interiors of two.
    let (a, b) = (c(0, 0), c(1, 1));
    assert!(meets(a, b, c(1, 0), true) && meets(a, b, c(0, 1), true));
    assert!(!meets(a, b, c(1, 0), false) && !meets(a, b, c(0, 1), false));
    assert!(meets(a, b, c(1, 1), false));
}

#[test]
fn corner_rule_decides_a_diagonal_between_blocked_corners() {
    // Bottom-left to top-right between two blocked corners.
    let g = ascii(&["#.", ".#"]);
    assert!(!line_of_sight(&g, c(0, 0), c(1, 1), NO_CUT));
    assert!(line_of_sight(&g, c(0, 0), c(1, 1), CUT));
    // A long diagonal through the corners (1,1), (2,2), (3,3); the corner (2,2) has its side
    // cells (2,1) and (1,2) blocked.
    let g = ascii(&["....", ".#..", "..#.", "...."]);
    assert!(!line_of_sight(&g, c(0, 0), c(3, 3), NO_CUT));
    assert!(line_of_sight(&g, c(0, 0), c(3, 3), CUT));
    // One side blocked is enough to stop it without corner cutting.
    let g = ascii(&["....", "....", "..#.", "...."]);
    assert!(!line_of_sight(&g, c(0, 0), c(3, 3), NO_CUT));
    assert!(line_of_sight(&g, c(0, 0), c(3, 3), CUT));
    // A blocked cell on the diagonal itself stops it under both rules.
    let g = ascii(&["....", "..#.", "....", "...."]);
    for rule in RULES {
        assert!(!line_of_sight(&g, c(0, 0), c(3, 3), rule));
    }
    // A blocked end cell too.
    let g = ascii(&["...#", "....", "....", "...."]);
    for rule in RULES {
        assert!(!line_of_sight(&g, c(0, 0), c(3, 3), rule));
    }
}

#[test]
fn world_segments_touching_a_blocked_square_are_not_free() {
    // Centre cell (1, 1) blocked: its closed square is [1, 2] x [1, 2].
    let g = ascii(&["...", ".#.", "..."]);
    assert!(segment_is_free(&g, [0.5, 0.5], [2.5, 0.5]));
    assert!(segment_is_free(&g, [0.5, 0.9], [2.5, 0.9]));
    // Along the edge y = 1 of the blocked square, and ending on its corner.
    assert!(!segment_is_free(&g, [0.5, 1.0], [2.5, 1.0]));
    assert!(!segment_is_free(&g, [0.5, 0.5], [1.0, 1.0]));
    assert!(segment_is_free(&g, [0.5, 0.5], [0.99, 0.99]));
    // Through the blocked square.
    assert!(!segment_is_free(&g, [0.5, 0.5], [2.5, 2.5]));
    // On the grid's border, outside it, far outside, not a number.
    assert!(!segment_is_free(&g, [0.0, 0.5], [0.5, 0.5]));
    assert!(!segment_is_free(&g, [0.5, 0.5], [-0.5, 0.5]));
    assert!(!segment_is_free(&g, [0.5, 0.5], [-1e300, 1e300]));
    assert!(!segment_is_free(&g, [0.5, 0.5], [f64::NAN, 0.5]));
    // A point is a segment too.
    assert!(segment_is_free(&g, [2.5, 2.5], [2.5, 2.5]));
    assert!(!segment_is_free(&g, [1.5, 1.5], [1.5, 1.5]));
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    #[test]
    fn line_of_sight_matches_the_exact_oracle(
        blocked in prop::collection::vec(prop::bool::weighted(0.25), 49),
        a in (0usize..7, 0usize..7),
        b in (0usize..7, 0usize..7),
    ) {
        let g = random_grid(7, 7, &blocked);
        let (a, b) = (c(a.0, a.1), c(b.0, b.1));
        for rule in RULES {
            let los = line_of_sight(&g, a, b, rule);
            prop_assert_eq!(los, oracle(&g, a, b, rule), "{:?} -> {:?} {}", a, b, rule);
            prop_assert_eq!(los, line_of_sight(&g, b, a, rule), "symmetry");
        }
        // Between centres, the world-segment test is the no-corner-cutting line of sight, on
        // a unit grid and on a rotated 5 cm grid.
        let los = line_of_sight(&g, a, b, NO_CUT);
        prop_assert_eq!(segment_is_free(&g, g.world_from_cell(a), g.world_from_cell(b)), los);
        let metric = OccupancyGrid::from_cells(7, 7, 0.05, g.cells().to_vec())
            .unwrap()
            .with_origin(GridOrigin { x_m: -1.3, y_m: 0.7, yaw_rad: 0.4 });
        prop_assert_eq!(
            segment_is_free(&metric, metric.world_from_cell(a), metric.world_from_cell(b)),
            los
        );
    }

    #[test]
    fn line_of_sight_to_a_neighbour_is_a_legal_step(
        blocked in prop::collection::vec(prop::bool::weighted(0.4), 25),
        a in (0usize..5, 0usize..5),
    ) {
        let g = random_grid(5, 5, &blocked);
        let a = c(a.0, a.1);
        for rule in RULES {
            for m in MOVES {
                let (x, y) = (a.x as i64 + m.dx, a.y as i64 + m.dy);
                if !g.contains(x, y) {
                    continue;
                }
                let b = c(x as usize, y as usize);
                let step = g.is_free(a) && g.can_step(a, m, rule);
                prop_assert_eq!(line_of_sight(&g, a, b, rule), step);
            }
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Shortcut

#[test]
fn shortcut_on_an_open_grid_is_the_straight_segment() {
    let g = OccupancyGrid::new(8, 6, 1.0).unwrap();
    let field = distance_transform(&g);
    for rule in RULES {
        let path = astar(&g, c(0, 0), c(7, 5), rule);
        assert_eq!(shortcut(&path, &g, rule), vec![c(0, 0), c(7, 5)]);
        let p = post_process(
            &path,
            &g,
            &field,
            rule,
            PostProcess::Shortcut,
            &SmoothParams::default(),
        )
        .unwrap();
        assert_eq!(p.points_world_m, vec![[0.5, 0.5], [7.5, 5.5]]);
        // A*: 5 diagonal and 2 straight steps; the segment: sqrt(7² + 5²).
        assert!(close(p.before.length_m, 5.0 * SQRT_2 + 2.0));
        assert!(close(p.after.length_m, 74f64.sqrt()));
        assert_eq!(p.after.turns, 0);
        assert_eq!(p.after.total_heading_change_rad, 0.0);
        // No obstacle anywhere.
        assert_eq!(p.after.min_clearance_m, f64::INFINITY);
    }
}

/// ```text
/// y=4  . . . . .      the path: along the bottom, up the right column, back along the top
/// y=3  . . . . .
/// y=2  # # # # .
/// y=1  . . . . .
/// y=0  . . . . .
/// ```
fn wall_and_path() -> (OccupancyGrid, Vec<GridCoord>) {
    let g = ascii(&[".....", ".....", "####.", ".....", "....."]);
    let path = vec![
        c(0, 0),
        c(1, 0),
        c(2, 0),
        c(3, 0),
        c(4, 1),
        c(4, 2),
        c(4, 3),
        c(3, 4),
        c(2, 4),
        c(1, 4),
        c(0, 4),
    ];
    (g, path)
}

#[test]
fn shortcut_around_an_l_keeps_the_corners_the_rule_allows() {
    let (g, path) = wall_and_path();
    // From (0,0) the farthest visible cell is (4,1): (0.5,0.5) -> (4.5,2.5) enters (3,2) after
    // crossing y = 2 at x = 3.5. From (4,1), (3,4) is reached through the corner (4,3) whose
    // side cell (3,2) is blocked: only with corner cutting; without, (4,3) is the farthest.
    assert_eq!(
        shortcut(&path, &g, NO_CUT),
        vec![c(0, 0), c(4, 1), c(4, 3), c(0, 4)]
    );
    assert_eq!(
        shortcut(&path, &g, CUT),
        vec![c(0, 0), c(4, 1), c(3, 4), c(0, 4)]
    );
    let field = distance_transform(&g);
    let p = post_process(
        &path,
        &g,
        &field,
        NO_CUT,
        PostProcess::Shortcut,
        &SmoothParams::default(),
    )
    .unwrap();
    // 8 straight and 2 diagonal steps before; sqrt(17) + 2 + sqrt(17) after.
    assert!(close(p.before.length_m, 8.0 + 2.0 * SQRT_2));
    assert!(close(p.after.length_m, 2.0 * 17f64.sqrt() + 2.0));
    assert_eq!(p.after.turns, 2);
    // The vertical segment x = 4.5 passes the wall's end cell (3,2) at one cell, and so does
    // the path at (4,2): clearance 1 both before and after.
    assert!(close(p.before.min_clearance_m, 1.0));
    assert!(close(p.after.min_clearance_m, 1.0));
}

#[test]
fn shortcut_keeps_short_paths_and_invalid_steps() {
    let g = ascii(&["...", "...", "..."]);
    assert!(shortcut(&[], &g, NO_CUT).is_empty());
    assert_eq!(shortcut(&[c(1, 1)], &g, NO_CUT), vec![c(1, 1)]);
    // A jump through a wall is not a valid step: kept, not smoothed over.
    let g = ascii(&["...", "###", "..."]);
    let path = [c(0, 0), c(0, 2), c(1, 2), c(2, 2)];
    assert_eq!(shortcut(&path, &g, NO_CUT), vec![c(0, 0), c(0, 2), c(2, 2)]);
}

// ---------------------------------------------------------------------------------------------
// Smoother

fn max_abs_heading_change_rad(points: &[[f64; 2]]) -> f64 {
    let headings: Vec<f64> = points
        .windows(2)
        .map(|w| (w[1][1] - w[0][1]).atan2(w[1][0] - w[0][0]))
        .collect();
    headings
        .windows(2)
        .map(|h| antnav_math::wrap_angle_rad(h[1] - h[0]).abs())
        .fold(0.0, f64::max)
}

/// Every sample along every segment (1/64 cell apart) lies in a free cell: a check of
/// collision freedom that does not use the library's segment test.
fn samples_free(grid: &OccupancyGrid, points: &[[f64; 2]]) -> bool {
    points.windows(2).all(|w| {
        (0..=64).all(|k| {
            let s = k as f64 / 64.0;
            let p = [
                w[0][0] + (w[1][0] - w[0][0]) * s,
                w[0][1] + (w[1][1] - w[0][1]) * s,
            ];
            grid.cell_from_world(p[0], p[1])
                .is_some_and(|cell| grid.is_free(cell))
        })
    })
}

#[test]
fn smoothing_rounds_a_corner_in_open_space() {
    let g = OccupancyGrid::new(10, 10, 1.0).unwrap();
    let l = [[0.5, 0.5], [5.5, 0.5], [5.5, 5.5]];
    let out = smooth(&l, &g, &SmoothParams::default());
    assert_eq!(out.first(), Some(&l[0]));
    assert_eq!(out.last(), Some(&l[2]));
    // Densified to 1 m: 5 + 5 pieces, 11 points.
    assert_eq!(out.len(), 11);
    // The 90° corner is spread over several vertices and the path cuts inside it.
    assert!(max_abs_heading_change_rad(&out) < FRAC_PI_2 - 0.1);
    let length_m: f64 = out
        .windows(2)
        .map(|w| (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1]))
        .sum();
    assert!(length_m < 10.0 && length_m > 50f64.sqrt());
    assert!(out.windows(2).all(|w| segment_is_free(&g, w[0], w[1])));
}

#[test]
fn smoothing_stays_clear_of_the_obstacle_inside_a_bend() {
    // A corridor bend whose inner corner is blocked: the corner of the polyline passes the
    // blocked cell (1,1) diagonally at half a cell.
    let g = ascii(&["......", "......", "......", ".#....", "......"]);
    let bend = centres(&g, &[c(0, 0), c(2, 0), c(2, 4)]);
    let out = smooth(&bend, &g, &SmoothParams::default());
    assert_eq!(out.first(), bend.first());
    assert_eq!(out.last(), bend.last());
    assert!(out.windows(2).all(|w| segment_is_free(&g, w[0], w[1])));
    assert!(samples_free(&g, &out));
    // Something was smoothed: the polyline is no longer the densified input.
    assert!(max_abs_heading_change_rad(&out) < FRAC_PI_2);
}

#[test]
fn smoothing_keeps_a_corner_cut_as_it_was() {
    // The diagonal (0,0) -> (3,3) passes the corner (2,2) between the blocked (1,2) and (2,1):
    // line of sight with corner cutting only.
    let g = ascii(&["....", ".#..", "..#.", "...."]);
    let field = distance_transform(&g);
    let path = astar(&g, c(0, 0), c(3, 3), CUT);
    assert_eq!(path, vec![c(0, 0), c(1, 1), c(2, 2), c(3, 3)]);
    let p = post_process(
        &path,
        &g,
        &field,
        CUT,
        PostProcess::Smooth,
        &SmoothParams::default(),
    )
    .unwrap();
    let pts = &p.points_world_m;
    // Densified into ceil(3 sqrt 2) = 5 pieces, none moved: a straight line has nothing to
    // smooth, and the pieces at the corner are not free without corner cutting.
    assert_eq!(pts.len(), 6);
    assert_eq!(pts.first(), Some(&[0.5, 0.5]));
    assert_eq!(pts.last(), Some(&[3.5, 3.5]));
    assert!(pts.iter().all(|q| on_segment(*q, [0.5, 0.5], [3.5, 3.5])));
    assert!(pts.windows(2).any(|w| !segment_is_free(&g, w[0], w[1])));
    assert!(close(p.after.length_m, 3.0 * SQRT_2));
    // Between the four centres around the corner, d(1,1) = d(2,2) = 1 and d(2,1) = d(1,2) = 0;
    // along the diagonal the interpolant is (1 − t)² + t², lowest at the corner: 0.5.
    assert!(close(p.after.min_clearance_m, 0.5));
}

#[test]
fn smoothing_degenerate_input_returns_promptly() {
    let g = OccupancyGrid::new(4, 4, 1.0).unwrap();
    let p = SmoothParams::default();
    assert!(smooth(&[], &g, &p).is_empty());
    assert_eq!(smooth(&[[0.5, 0.5]], &g, &p), vec![[0.5, 0.5]]);
    // A segment to infinity is not split; a huge one into no more pieces than the grid's
    // diagonal (sqrt(32) = 5.66 cells) needs: at most 7.
    let far = smooth(&[[0.5, 0.5], [f64::INFINITY, 0.5]], &g, &p);
    assert_eq!(far, vec![[0.5, 0.5], [f64::INFINITY, 0.5]]);
    let huge = smooth(&[[0.5, 0.5], [1e12, 0.5]], &g, &p);
    assert!(huge.len() <= 8);
    assert_eq!(huge.last(), Some(&[1e12, 0.5]));
    // Invalid parameters: the input as it is.
    let bad = SmoothParams { w_data: -1.0, ..p };
    let l = [[0.5, 0.5], [2.5, 0.5], [2.5, 2.5]];
    assert_eq!(smooth(&l, &g, &bad), l.to_vec());
}

#[test]
fn smooth_params_deserialize_with_defaults() {
    let p: SmoothParams = serde_json::from_str(r#"{"w_smooth": 0.25}"#).unwrap();
    assert_eq!(
        p,
        SmoothParams {
            w_smooth: 0.25,
            ..SmoothParams::default()
        }
    );
    assert!(serde_json::from_str::<SmoothParams>(r#"{"w_smoth": 0.25}"#).is_err());
}

#[test]
fn smoothing_is_a_pure_function_of_its_input() {
    let (g, path) = wall_and_path();
    let field = distance_transform(&g);
    let run = || {
        post_process(
            &path,
            &g,
            &field,
            NO_CUT,
            PostProcess::Smooth,
            &SmoothParams::default(),
        )
        .unwrap()
    };
    assert_eq!(run(), run());
}

/// True when `p` lies on the segment `a`–`b` (within 1e-9 m).
fn on_segment(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> bool {
    let (ux, uy) = (b[0] - a[0], b[1] - a[1]);
    let len2 = ux * ux + uy * uy;
    let s = (((p[0] - a[0]) * ux + (p[1] - a[1]) * uy) / len2).clamp(0.0, 1.0);
    let (qx, qy) = (a[0] + s * ux, a[1] + s * uy);
    (p[0] - qx).hypot(p[1] - qy) <= 1e-9
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// Random 12×12 maps, A*'s path between two random free cells, every rule and mode.
    #[test]
    fn post_processed_astar_paths_stay_clear(
        blocked in prop::collection::vec(prop::bool::weighted(0.28), 144),
        s in (0usize..12, 0usize..12),
        t in (0usize..12, 0usize..12),
    ) {
        let mut cells: Vec<CellState> = blocked.iter().map(|&b| if b { O } else { F }).collect();
        cells[s.1 * 12 + s.0] = F;
        cells[t.1 * 12 + t.0] = F;
        let g = OccupancyGrid::from_cells(12, 12, 1.0, cells).unwrap();
        let field = distance_transform(&g);
        let (start, goal) = (c(s.0, s.1), c(t.0, t.1));
        for rule in RULES {
            let planner = AStar::new();
            let request = PlanRequest::new(&g, start, goal).with_diagonal(rule);
            let Ok(outcome) = planner.plan(&request, 0, &mut NoopObserver) else {
                continue;
            };
            let path = outcome.path;
            let (first, last) = (g.world_from_cell(start), g.world_from_cell(goal));
            let params = SmoothParams::default();

            let off = post_process(&path, &g, &field, rule, PostProcess::Off, &params).unwrap();
            // Off: the path's own figures, by the metrics module's independent formulas.
            prop_assert!(close(off.after.length_m, path_length_m(&path, 1.0)));
            prop_assert_eq!(off.after.turns, count_turns(&path));
            prop_assert!(close(
                off.after.total_heading_change_rad,
                total_heading_change_rad(&path)
            ));
            prop_assert_eq!(off.before, off.after);
            let vertex_min = path.iter().map(|&p| field.distance_m(p)).fold(f64::INFINITY, f64::min);
            prop_assert!(off.after.min_clearance_m <= vertex_min);

            let cut = shortcut(&path, &g, rule);
            // A subsequence of the path with the same ends.
            let mut rest = path.iter();
            prop_assert!(cut.iter().all(|v| rest.any(|p| p == v)));
            prop_assert_eq!(cut.first(), Some(&start));
            prop_assert_eq!(cut.last(), Some(&goal));
            prop_assert!(cut.windows(2).all(|w| line_of_sight(&g, w[0], w[1], rule)));
            let sc = post_process(&path, &g, &field, rule, PostProcess::Shortcut, &params).unwrap();
            prop_assert_eq!(sc.points_world_m.first(), Some(&first));
            prop_assert_eq!(sc.points_world_m.last(), Some(&last));
            prop_assert!(sc.after.length_m <= sc.before.length_m + 1e-9);

            let sm = post_process(&path, &g, &field, rule, PostProcess::Smooth, &params).unwrap();
            let pts = &sm.points_world_m;
            prop_assert_eq!(pts.first(), Some(&first));
            prop_assert_eq!(pts.last(), Some(&last));
            let lines = centres(&g, &cut);
            for w in pts.windows(2) {
                let free = segment_is_free(&g, w[0], w[1]);
                // With corner cutting, a piece of the shortcut between two blocked corners
                // is kept as it was; it has line of sight under that rule.
                let kept = rule == CUT
                    && lines.windows(2).any(|l| on_segment(w[0], l[0], l[1]) && on_segment(w[1], l[0], l[1]));
                prop_assert!(free || kept, "segment {:?} -> {:?} ({})", w[0], w[1], rule);
            }
            if rule == NO_CUT {
                prop_assert!(samples_free(&g, pts));
                prop_assert!(samples_free(&g, &sc.points_world_m));
            }
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Quality figures

#[test]
fn quality_of_a_known_polyline() {
    let g = OccupancyGrid::new(5, 5, 1.0).unwrap();
    let field = distance_transform(&g);
    let q = polyline_quality(
        &[[0.0, 0.0], [3.0, 4.0], [3.0, 0.0]],
        &field,
        &g,
        DEFAULT_TURN_THRESHOLD_RAD,
    );
    assert!(close(q.length_m, 9.0));
    assert_eq!(q.turns, 1);
    // The angle between (3, 4) and (0, −4): acos(−16 / 20).
    assert!(close(q.total_heading_change_rad, (-0.8f64).acos()));
    assert_eq!(q.min_clearance_m, f64::INFINITY);
}

#[test]
fn turns_of_grid_paths_and_of_smooth_curves() {
    let g = OccupancyGrid::new(12, 12, 1.0).unwrap();
    let field = distance_transform(&g);
    let q = |points: &[[f64; 2]]| polyline_quality(points, &field, &g, DEFAULT_TURN_THRESHOLD_RAD);
    // An L: one 90° turn.
    let l = q(&centres(&g, &[c(0, 0), c(1, 0), c(2, 0), c(2, 1), c(2, 2)]));
    assert_eq!(l.turns, 1);
    assert!(close(l.total_heading_change_rad, FRAC_PI_2));
    // A staircase E, NE, E, NE: three 45° turns.
    let stairs = q(&centres(&g, &[c(0, 0), c(1, 0), c(2, 1), c(3, 1), c(4, 2)]));
    assert_eq!(stairs.turns, 3);
    assert!(close(stairs.total_heading_change_rad, 3.0 * FRAC_PI_4));
    // A reversal is a turn too (as count_turns has it).
    let back = q(&centres(&g, &[c(0, 0), c(2, 0), c(1, 0)]));
    assert_eq!(back.turns, 1);
    assert!(close(back.total_heading_change_rad, PI));
    // A quarter circle of radius 5 in 20 chords: 19 changes of (π/2)/20 each (below the
    // threshold) that make one bend of (π/2)(19/20).
    let arc: Vec<[f64; 2]> = (0..=20)
        .map(|k| {
            let a = FRAC_PI_2 * k as f64 / 20.0;
            [1.0 + 5.0 * a.cos(), 1.0 + 5.0 * a.sin()]
        })
        .collect();
    let bend = q(&arc);
    assert_eq!(bend.turns, 1);
    assert!(close(
        bend.total_heading_change_rad,
        FRAC_PI_2 * 19.0 / 20.0
    ));
    // Two left bends of 3 × 0.15 rad (each 0.45 > π/8) joined by a 10-cell stretch turning
    // 0.005 rad (0.29°) per cell, straight by the 1° per cell rule: two turns, not one.
    let mut heading = 0.0f64;
    let mut joined = vec![[0.0, 0.0]];
    let turns_rad = [[0.15; 3].as_slice(), &[0.005; 10], &[0.15; 3]].concat();
    for dphi in std::iter::once(0.0)
        .chain(turns_rad.iter().copied())
        .chain([0.0])
    {
        heading += dphi;
        let p = *joined.last().unwrap();
        joined.push([p[0] + heading.cos(), p[1] + heading.sin()]);
    }
    let two = q(&joined);
    assert_eq!(two.turns, 2);
    assert!(close(
        two.total_heading_change_rad,
        6.0 * 0.15 + 10.0 * 0.005
    ));
    // A small jog: +0.2 rad then −0.2 rad, each below π/8 and of opposite signs: no turn.
    let (s, co) = 0.2f64.sin_cos();
    let jog = q(&[[0.0, 0.0], [1.0, 0.0], [1.0 + co, s], [2.0 + co, s]]);
    assert_eq!(jog.turns, 0);
    assert!(close(jog.total_heading_change_rad, 0.4));
}

#[test]
fn clearance_of_segments_next_to_a_wall() {
    // The bottom row is a wall. Row 2's centres are two cells from it.
    let g = ascii(&["......", "......", "......", "######"]);
    let field = distance_transform(&g);
    let along_row = [g.world_from_cell(c(0, 2)), g.world_from_cell(c(5, 2))];
    let q = polyline_quality(&along_row, &field, &g, DEFAULT_TURN_THRESHOLD_RAD);
    assert!(close(q.min_clearance_m, 2.0));
    // The grid line y = 2 between rows 1 and 2: bilinear between 1 and 2 cells, 1.5.
    let on_line = [[0.5, 2.0], [5.5, 2.0]];
    let q = polyline_quality(&on_line, &field, &g, DEFAULT_TURN_THRESHOLD_RAD);
    assert!(close(q.min_clearance_m, 1.5));
    // At 0.5 m per cell, metres halve.
    let half = OccupancyGrid::from_cells(6, 4, 0.5, g.cells().to_vec()).unwrap();
    let field = distance_transform(&half);
    let along_row = [half.world_from_cell(c(0, 2)), half.world_from_cell(c(5, 2))];
    let q = polyline_quality(&along_row, &field, &half, DEFAULT_TURN_THRESHOLD_RAD);
    assert!(close(q.min_clearance_m, 1.0));
}

#[test]
fn clearance_is_sampled_between_the_vertices() {
    // One obstacle at (2, 0); the segment along row 2 from (0,2) to (4,2) has clearance
    // sqrt(2² + 2²) at both ends but passes 2 cells above the obstacle at (2,2).
    let g = ascii(&[".....", ".....", ".....", ".....", "..#.."]);
    let field = distance_transform(&g);
    let seg = [g.world_from_cell(c(0, 2)), g.world_from_cell(c(4, 2))];
    let q = polyline_quality(&seg, &field, &g, DEFAULT_TURN_THRESHOLD_RAD);
    assert!(close(q.min_clearance_m, 2.0));
    // A single point reads the field at its cell centre.
    let q = polyline_quality(&seg[..1], &field, &g, DEFAULT_TURN_THRESHOLD_RAD);
    assert!(close(q.min_clearance_m, 8f64.sqrt()));
}

// ---------------------------------------------------------------------------------------------
// Names, parameters, errors

#[test]
fn modes_have_their_names() {
    for (mode, name) in [
        (PostProcess::Off, "off"),
        (PostProcess::Shortcut, "shortcut"),
        (PostProcess::Smooth, "smooth"),
    ] {
        assert_eq!(mode.to_string(), name);
        assert_eq!(name.parse::<PostProcess>().unwrap(), mode);
        assert_eq!(serde_json::to_string(&mode).unwrap(), format!("\"{name}\""));
    }
    assert!(matches!(
        "spline".parse::<PostProcess>(),
        Err(ParamError {
            name: "post_process",
            ..
        })
    ));
}

#[test]
fn smooth_params_name_the_bad_parameter() {
    assert!(SmoothParams::default().validate().is_ok());
    let bad = |f: fn(&mut SmoothParams)| {
        let mut p = SmoothParams::default();
        f(&mut p);
        match p.validate() {
            Err(ParamError { name, .. }) => name,
            other => panic!("expected an invalid parameter, got {other:?}"),
        }
    };
    assert_eq!(bad(|p| p.w_data = -0.1), "w_data");
    assert_eq!(bad(|p| p.w_data = f64::NAN), "w_data");
    assert_eq!(bad(|p| p.w_smooth = f64::INFINITY), "w_smooth");
    // 0.2 + 2 × 0.9 = 2: no longer converges.
    assert_eq!(bad(|p| p.w_smooth = 0.9), "w_smooth");
    assert_eq!(
        bad(|p| {
            p.w_data = 0.0;
            p.w_smooth = 0.0
        }),
        "w_smooth"
    );
    assert_eq!(bad(|p| p.tolerance_m = -1.0), "tolerance_m");
    assert_eq!(bad(|p| p.max_iterations = 0), "max_iterations");
    assert_eq!(bad(|p| p.densify_step_cells = 0.0), "densify_step_cells");
    assert_eq!(
        bad(|p| p.densify_step_cells = f64::NAN),
        "densify_step_cells"
    );
}

#[test]
fn post_process_rejects_bad_input() {
    let g = OccupancyGrid::new(4, 4, 1.0).unwrap();
    let field: DistanceField = distance_transform(&g);
    let params = SmoothParams::default();
    let name = |r: Result<_, ParamError>| match r {
        Err(ParamError { name, .. }) => name,
        other => panic!("expected an invalid parameter, got {other:?}"),
    };
    assert_eq!(
        name(post_process(
            &[],
            &g,
            &field,
            NO_CUT,
            PostProcess::Off,
            &params
        )),
        "path"
    );
    assert_eq!(
        name(post_process(
            &[c(0, 0), c(4, 0)],
            &g,
            &field,
            NO_CUT,
            PostProcess::Off,
            &params
        )),
        "path"
    );
    let other = distance_transform(&OccupancyGrid::new(5, 4, 1.0).unwrap());
    assert_eq!(
        name(post_process(
            &[c(0, 0)],
            &g,
            &other,
            NO_CUT,
            PostProcess::Off,
            &params
        )),
        "clearance"
    );
    let bad = SmoothParams {
        max_iterations: 0,
        ..params
    };
    assert_eq!(
        name(post_process(
            &[c(0, 0)],
            &g,
            &field,
            NO_CUT,
            PostProcess::Shortcut,
            &bad
        )),
        "max_iterations"
    );
    // One cell: every mode gives its centre.
    for mode in PostProcess::ALL {
        let p = post_process(&[c(1, 2)], &g, &field, NO_CUT, mode, &params).unwrap();
        assert_eq!(p.points_world_m, vec![[1.5, 2.5]]);
        assert_eq!(p.after.length_m, 0.0);
    }
}

/// The field interpolated bilinearly between the four surrounding cell centres, clamped to the
/// outermost centres, written out independently of the library.
fn bilinear(field: &DistanceField, x_cells: f64, y_cells: f64) -> f64 {
    let axis = |v: f64, n: usize| {
        let v = (v - 0.5).clamp(0.0, (n - 1) as f64);
        let i = (v.floor() as usize).min(n - 2);
        (i, v - i as f64)
    };
    let (i, fx) = axis(x_cells, field.width());
    let (j, fy) = axis(y_cells, field.height());
    let d = |x: usize, y: usize| field.distance_m(c(x, y));
    d(i, j) * (1.0 - fx) * (1.0 - fy)
        + d(i + 1, j) * fx * (1.0 - fy)
        + d(i, j + 1) * (1.0 - fx) * fy
        + d(i + 1, j + 1) * fx * fy
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(100))]

    /// The minimum clearance is the minimum of the interpolant along the whole polyline: dense
    /// sampling (10⁻⁴ of the polyline apart) finds nothing lower, and nothing much higher
    /// (the interpolant changes by at most √2 per cell).
    #[test]
    fn min_clearance_is_the_minimum_along_the_segments(
        blocked in prop::collection::vec(prop::bool::weighted(0.2), 36),
        pts in prop::collection::vec((0.0f64..6.0, 0.0f64..6.0), 2..4),
    ) {
        let mut blocked = blocked;
        blocked[0] = true;
        let g = random_grid(6, 6, &blocked);
        let field = distance_transform(&g);
        let points: Vec<[f64; 2]> = pts.iter().map(|&(x, y)| [x, y]).collect();
        let q = polyline_quality(&points, &field, &g, DEFAULT_TURN_THRESHOLD_RAD);
        let mut sampled = f64::INFINITY;
        let mut longest = 0.0f64;
        for w in points.windows(2) {
            longest = longest.max((w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1]));
            for k in 0..=10_000 {
                let s = k as f64 / 10_000.0;
                let (x, y) = (w[0][0] + (w[1][0] - w[0][0]) * s, w[0][1] + (w[1][1] - w[0][1]) * s);
                sampled = sampled.min(bilinear(&field, x, y));
            }
        }
        prop_assert!(q.min_clearance_m <= sampled + 1e-12, "{} > {}", q.min_clearance_m, sampled);
        prop_assert!(q.min_clearance_m >= sampled - SQRT_2 * longest * 1e-4 - 1e-12);
    }
}
