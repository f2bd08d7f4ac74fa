//! The `coarse` option (coarse-to-fine colony): valid refined paths on maps above its
//! threshold, thread independence, and no effect at or below the threshold.

// Test helpers fail the test on bad fixtures.
#![allow(clippy::unwrap_used)]

use antnav_aco::AcoPlanner;
use antnav_grid::{CellState, DiagonalRule, GridCoord, MOVES, OccupancyGrid};
use antnav_plan::{AStar, NoopObserver, PlanOutcome, PlanRequest, Planner};
use rand::rngs::ChaCha8Rng;
use rand::{RngExt, SeedableRng};

/// A `w` x `h` map with `percent` % of its cells blocked at random (seeded), and a room
/// structure: walls every `room` cells with one door per wall segment (none when `room` is 0).
fn map(w: usize, h: usize, percent: u32, room: usize, seed: u64) -> OccupancyGrid {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut g = OccupancyGrid::new(w, h, 0.05).unwrap();
    for y in 0..h {
        for x in 0..w {
            if rng.random_range(0..100) < percent {
                g.set(GridCoord::new(x, y), CellState::Occupied).unwrap();
            }
        }
    }
    if room > 0 {
        for y in 0..h {
            for x in 0..w {
                if x % room == room - 1 || y % room == room - 1 {
                    g.set(GridCoord::new(x, y), CellState::Occupied).unwrap();
                }
            }
        }
        // One door in each wall segment, at a random place.
        for by in 0..h / room {
            for bx in 0..w / room {
                let (x0, y0) = (bx * room, by * room);
                let d = rng.random_range(0..room - 1);
                let e = rng.random_range(0..room - 1);
                let vertical = GridCoord::new(x0 + room - 1, y0 + d);
                let horizontal = GridCoord::new(x0 + e, y0 + room - 1);
                for c in [vertical, horizontal] {
                    if c.x < w && c.y < h {
                        g.set(c, CellState::Free).unwrap();
                    }
                }
            }
        }
    }
    g
}

/// The first free cell and the last free cell reachable from it under `rule`.
fn free_corners(g: &OccupancyGrid, rule: DiagonalRule) -> (GridCoord, GridCoord) {
    let s = (0..g.len())
        .map(|i| g.coord(i))
        .find(|&c| g.is_free(c))
        .unwrap();
    let reach = antnav_grid::reach::reachable_mask(g, s, rule);
    let t = (0..g.len()).rev().find(|&i| reach[i]).unwrap();
    (s, g.coord(t))
}

fn planner(extra: &[(&str, &str)]) -> AcoPlanner {
    let mut o: Vec<(String, String)> = vec![
        ("ants".into(), "10".into()),
        ("iterations".into(), "10".into()),
    ];
    o.extend(extra.iter().map(|(k, v)| (k.to_string(), v.to_string())));
    AcoPlanner::preset("ieaco-ls", &o).unwrap()
}

fn in_pool(threads: usize, f: impl FnOnce() -> PlanOutcome + Send) -> PlanOutcome {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
        .install(f)
}

/// Every point free, each step one of the eight moves and legal under `rule`, S first, T last.
fn assert_valid(
    g: &OccupancyGrid,
    rule: DiagonalRule,
    s: GridCoord,
    t: GridCoord,
    o: &PlanOutcome,
) {
    assert_eq!(o.path.first(), Some(&s));
    assert_eq!(o.path.last(), Some(&t));
    for c in &o.path {
        assert!(g.is_free(*c), "{c} is not free");
    }
    for w in o.path.windows(2) {
        let (dx, dy) = (w[1].x as i64 - w[0].x as i64, w[1].y as i64 - w[0].y as i64);
        let m = MOVES
            .iter()
            .find(|m| (m.dx, m.dy) == (dx, dy))
            .unwrap_or_else(|| panic!("{} -> {} is not a move", w[0], w[1]));
        assert!(
            g.can_step(w[0], *m, rule),
            "{} -> {} breaks {rule}",
            w[0],
            w[1]
        );
    }
    let length = antnav_grid::path::path_length_m(&o.path, g.resolution_m());
    assert!((length - o.length_m).abs() < 1e-9);
    assert_eq!(antnav_grid::path::count_turns(&o.path), o.turns);
}

#[test]
fn refined_paths_are_valid_and_no_shorter_than_astar() {
    for (rule, room, seed) in [
        (DiagonalRule::NoCornerCutting, 0, 1),
        (DiagonalRule::NoCornerCutting, 9, 2),
        (DiagonalRule::CornerCutting, 9, 3),
        (DiagonalRule::CornerCutting, 0, 4),
    ] {
        let g = map(90, 70, 12, room, seed);
        let (s, t) = free_corners(&g, rule);
        let request = PlanRequest::new(&g, s, t).with_diagonal(rule);
        let astar = AStar::new().plan(&request, 0, &mut NoopObserver).unwrap();
        // 6300 cells > 400: the option acts, on a lattice of at most about 400 cells.
        let o = planner(&[("coarse", "auto"), ("coarse-max-cells", "400")])
            .plan(&request, 7, &mut NoopObserver)
            .unwrap();
        assert_valid(&g, rule, s, t, &o);
        assert!(o.length_m >= astar.length_m - 1e-9);
    }
}

#[test]
fn the_option_is_thread_independent() {
    let g = map(80, 80, 15, 8, 5);
    let (s, t) = free_corners(&g, DiagonalRule::NoCornerCutting);
    let request = PlanRequest::new(&g, s, t);
    let p = planner(&[("coarse", "auto"), ("coarse-max-cells", "300")]);
    let one = in_pool(1, || p.plan(&request, 3, &mut NoopObserver).unwrap());
    let two = in_pool(2, || p.plan(&request, 3, &mut NoopObserver).unwrap());
    assert_eq!(one, two);
}

#[test]
fn the_option_changes_nothing_at_or_below_its_threshold() {
    let g = map(64, 64, 20, 0, 6);
    let (s, t) = free_corners(&g, DiagonalRule::NoCornerCutting);
    let request = PlanRequest::new(&g, s, t);
    let off = planner(&[]).plan(&request, 9, &mut NoopObserver).unwrap();
    // The default threshold (128 x 128 cells) and one equal to the map's size.
    for extra in [
        vec![("coarse", "auto")],
        vec![("coarse", "auto"), ("coarse-max-cells", "4096")],
    ] {
        let on = planner(&extra)
            .plan(&request, 9, &mut NoopObserver)
            .unwrap();
        assert_eq!(on, off, "{extra:?}");
    }
    // Below it, a lattice of at most a quarter of the map's cells (5 x 5 blocks, 1024 cells at most)
    // and it acts (a different outcome, valid all the same); a lattice of more falls back to
    // the fine colony (module docs, step 6), the outcome without the option.
    let fine = planner(&[("coarse", "auto"), ("coarse-max-cells", "4095")])
        .plan(&request, 9, &mut NoopObserver)
        .unwrap();
    assert_eq!(fine, off);
    let acting = planner(&[("coarse", "auto"), ("coarse-max-cells", "900")])
        .plan(&request, 9, &mut NoopObserver)
        .unwrap();
    assert_ne!(acting, off);
    assert_valid(&g, DiagonalRule::NoCornerCutting, s, t, &acting);
}

/// A serpentine maze of `n` x `n` cells: one-cell walls on the columns 4 mod 5, each open only
/// in a 4-cell gap at its top or its bottom, in turn; corridors 4 cells wide, pitch 5.
fn serpentine(n: usize) -> OccupancyGrid {
    let mut g = OccupancyGrid::new(n, n, 0.05).unwrap();
    for x in (4..n).step_by(5) {
        let gap_at_top = (x / 5) % 2 == 0;
        for y in 0..n {
            let in_gap = if gap_at_top { y >= n - 4 } else { y < 4 };
            if !in_gap {
                g.set(GridCoord::new(x, y), CellState::Occupied).unwrap();
            }
        }
    }
    g
}

#[test]
fn a_maze_narrower_than_the_first_blocks_is_planned_on_a_finer_lattice() {
    // 8 x 8 blocks (a 29 x 29 lattice for 900 cells) each hold pieces of two corridors and
    // keep one, so the first lattice does not connect S and T; the levels below reach blocks
    // of 5, the maze's pitch, whose walls lie on block borders (module docs, step 6).
    let g = serpentine(120);
    let (s, t) = (GridCoord::new(0, 0), GridCoord::new(119, 0));
    let request = PlanRequest::new(&g, s, t);
    let astar = AStar::new().plan(&request, 0, &mut NoopObserver).unwrap();
    let off = planner(&[]).plan(&request, 4, &mut NoopObserver).unwrap();
    let coarse = planner(&[("coarse", "auto"), ("coarse-max-cells", "900")])
        .plan(&request, 4, &mut NoopObserver)
        .unwrap();
    assert_valid(&g, DiagonalRule::NoCornerCutting, s, t, &coarse);
    assert_ne!(coarse, off, "the coarse levels gave no path");
    // The maze has one route; the exact search inside its corridor finds the shortest path.
    assert!(
        (coarse.length_m - astar.length_m).abs() < 1e-9,
        "{} against A*'s {}",
        coarse.length_m,
        astar.length_m
    );
    assert!(coarse.turns <= astar.turns);
}

#[test]
fn turn_smoothing_after_the_corridor_search_is_never_longer_nor_more_turning() {
    for seed in 0..4 {
        let g = map(96, 80, 15, 16, seed);
        let (s, t) = free_corners(&g, DiagonalRule::NoCornerCutting);
        let request = PlanRequest::new(&g, s, t);
        let coarse = [("coarse", "auto"), ("coarse-max-cells", "900")];
        let off = planner(&coarse)
            .plan(&request, 2, &mut NoopObserver)
            .unwrap();
        let mut with = coarse.to_vec();
        with.push(("turn-smoothing", "on"));
        let on = planner(&with).plan(&request, 2, &mut NoopObserver).unwrap();
        assert_valid(&g, DiagonalRule::NoCornerCutting, s, t, &on);
        assert!(on.length_m <= off.length_m + 1e-9, "seed {seed}");
        if (on.length_m - off.length_m).abs() < 1e-9 {
            assert!(
                on.turns <= off.turns,
                "seed {seed}: {} > {}",
                on.turns,
                off.turns
            );
        }
    }
}

/// Keeps what a recorder would draw.
#[derive(Default)]
struct Seen {
    iterations: usize,
    best_paths: Vec<Vec<GridCoord>>,
    pheromone_lengths: Vec<usize>,
}

impl antnav_plan::PlanObserver for Seen {
    fn on_iteration(&mut self, snapshot: &antnav_plan::IterationSnapshot<'_>) {
        self.iterations += 1;
        if let Some(p) = snapshot.best_path {
            self.best_paths.push(p.to_vec());
        }
        if let Some(v) = snapshot.pheromone_per_cell {
            self.pheromone_lengths.push(v.len());
        }
    }
}

#[test]
fn observers_see_the_coarse_colony_on_the_fine_map() {
    let g = map(96, 80, 15, 16, 1);
    let (s, t) = free_corners(&g, DiagonalRule::NoCornerCutting);
    let request = PlanRequest::new(&g, s, t);
    let mut seen = Seen::default();
    planner(&[("coarse", "auto"), ("coarse-max-cells", "900")])
        .plan(&request, 2, &mut seen)
        .unwrap();
    // Ten iterations, each with a best path so far through fine cells from S's block to T's,
    // and a pheromone value for every fine cell.
    assert_eq!(seen.iterations, 10);
    assert_eq!(seen.best_paths.len(), 10);
    for p in &seen.best_paths {
        assert!(p.iter().all(|c| c.x < g.width() && c.y < g.height()));
        assert!(
            p[0].x.abs_diff(s.x) < 8 && p[0].y.abs_diff(s.y) < 8,
            "{:?}",
            p[0]
        );
        let last = p[p.len() - 1];
        assert!(
            last.x.abs_diff(t.x) < 8 && last.y.abs_diff(t.y) < 8,
            "{last:?}"
        );
    }
    assert_eq!(seen.pheromone_lengths, vec![g.len(); 10]);
}

/// Asks for the pheromone field of every third iteration only, and notes which iterations
/// carried one.
#[derive(Default)]
struct EveryThird {
    with_pheromone: Vec<usize>,
}

impl antnav_plan::PlanObserver for EveryThird {
    fn on_iteration(&mut self, snapshot: &antnav_plan::IterationSnapshot<'_>) {
        if snapshot.pheromone_per_cell.is_some() {
            self.with_pheromone.push(snapshot.stats.iteration);
        }
    }
    fn wants_pheromone(&self, iteration: usize) -> bool {
        iteration % 3 == 1
    }
}

/// The pheromone field (a pass over the map) is built only for the iterations an observer
/// asks for: a recorder keeping every fifth field no longer pays for all of them.
#[test]
fn the_pheromone_field_is_built_only_for_the_iterations_asked_for() {
    let g = map(96, 80, 15, 16, 1);
    let (s, t) = free_corners(&g, DiagonalRule::NoCornerCutting);
    let request = PlanRequest::new(&g, s, t);
    for settings in [
        vec![],
        vec![("coarse", "auto"), ("coarse-max-cells", "900")],
    ] {
        let mut seen = EveryThird::default();
        planner(&settings).plan(&request, 2, &mut seen).unwrap();
        assert_eq!(seen.with_pheromone, vec![1, 4, 7, 10], "{settings:?}");
    }
}
