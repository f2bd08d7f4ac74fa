//! The colony engine through the `Planner` interface: reproducibility across thread counts,
//! statistics, observers, failures before and during the run.

// Test helpers fail the test on bad fixtures.
#![allow(clippy::unwrap_used)]

mod common;

use antnav_plan::{ParamError, RequestError, Stopped};
use std::path::PathBuf;

use antnav_aco::{AcoConfig, AcoPlanner, PRESET_NAMES};
use antnav_grid::CellState::{Free as F, Occupied as O};
use antnav_grid::io::matrix::read_matrix;
use antnav_grid::numbering::coord_from_paper_number;
use antnav_grid::path::{count_turns, path_length_m};
use antnav_grid::{DiagonalRule, GridCoord, OccupancyGrid};
use antnav_plan::{
    Dijkstra, IterationSnapshot, NoopObserver, PlanError, PlanObserver, PlanOutcome, PlanRequest,
    Planner,
};

fn sim1() -> OccupancyGrid {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../worlds/sim1_traps_20x20.txt");
    read_matrix(&path).expect("worlds/sim1_traps_20x20.txt")
}

fn corners(g: &OccupancyGrid) -> (GridCoord, GridCoord) {
    let n = (g.width() * g.height()) as u64;
    (
        coord_from_paper_number(g.width(), g.height(), 1).unwrap(),
        coord_from_paper_number(g.width(), g.height(), n).unwrap(),
    )
}

fn small(preset: &str, extra: &[(&str, &str)]) -> AcoPlanner {
    let mut o = vec![
        ("ants".to_string(), "16".to_string()),
        ("iterations".to_string(), "12".to_string()),
    ];
    o.extend(extra.iter().map(|(k, v)| (k.to_string(), v.to_string())));
    AcoPlanner::preset_for(preset, &o, &common::pinned_objective()).unwrap()
}

fn in_pool(threads: usize, f: impl FnOnce() -> PlanOutcome + Send) -> PlanOutcome {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
        .install(f)
}

#[test]
fn one_two_and_three_threads_give_identical_outcomes() {
    let g = sim1();
    let (s, t) = corners(&g);
    for rule in [DiagonalRule::NoCornerCutting, DiagonalRule::CornerCutting] {
        let request = PlanRequest::new(&g, s, t).with_diagonal(rule);
        for preset in ["aco", "ieaco", "ieaco-r"] {
            let planner = small(preset, &[]);
            let run = || planner.plan(&request, 7, &mut NoopObserver).unwrap();
            let one = in_pool(1, run);
            let two = in_pool(2, run);
            // Three threads split 16 ants unevenly, unlike one and two.
            let three = in_pool(3, run);
            assert_eq!(one, two, "{preset} {rule}");
            assert_eq!(one, three, "{preset} {rule}");
            assert_eq!(one.stats.iterations.len(), 12);
        }
    }
}

#[test]
fn table_and_on_demand_weights_are_bit_identical() {
    let g = sim1();
    let (s, t) = corners(&g);
    let request = PlanRequest::new(&g, s, t);
    for preset in ["aco-1", "aco-4", "ieaco"] {
        let a = small(preset, &[("weight-cache", "table")]);
        let b = small(preset, &[("weight-cache", "on-demand")]);
        let oa = a.plan(&request, 3, &mut NoopObserver).unwrap();
        let ob = b.plan(&request, 3, &mut NoopObserver).unwrap();
        assert_eq!(oa, ob, "{preset}");
    }
}

#[test]
fn outcomes_are_valid_paths_with_consistent_statistics() {
    let g = sim1();
    let (s, t) = corners(&g);
    for rule in [DiagonalRule::NoCornerCutting, DiagonalRule::CornerCutting] {
        let request = PlanRequest::new(&g, s, t).with_diagonal(rule);
        for preset in PRESET_NAMES {
            let planner = small(preset, &[]);
            assert_eq!(planner.name(), *preset);
            let o = planner.plan(&request, 11, &mut NoopObserver).unwrap();
            assert_eq!(o.path.first(), Some(&s));
            assert_eq!(o.path.last(), Some(&t));
            for pair in o.path.windows(2) {
                let (a, b) = (pair[0], pair[1]);
                let m = antnav_grid::MOVES
                    .iter()
                    .find(|m| a.x as i64 + m.dx == b.x as i64 && a.y as i64 + m.dy == b.y as i64)
                    .expect("consecutive cells are neighbours");
                assert!(
                    g.can_step(a, *m, rule),
                    "{preset}: illegal step {a:?}->{b:?}"
                );
            }
            assert!((o.length_m - path_length_m(&o.path, 1.0)).abs() < 1e-9);
            assert_eq!(o.turns, count_turns(&o.path));
            let st = &o.stats;
            assert_eq!(st.ants_total, 16 * 12);
            // With the automatic step cap every ant backs out of every dead end and arrives.
            assert_eq!(st.ants_failed, 0);
            let mut previous = f64::INFINITY;
            for (k, it) in st.iterations.iter().enumerate() {
                assert_eq!(it.iteration, k + 1);
                assert_eq!(it.success_rate, 1.0);
                let (b, m, w) = (
                    it.best_length_m.unwrap(),
                    it.mean_length_m.unwrap(),
                    it.worst_length_m.unwrap(),
                );
                assert!(b <= m + 1e-9 && m <= w + 1e-9);
                let bsf = it.best_so_far_length_m.unwrap();
                if preset != &"ieaco-r" {
                    assert!(bsf <= previous && bsf <= b);
                }
                previous = bsf;
            }
            let c = st.convergence.unwrap();
            let first = c.best_so_far_reached.unwrap();
            assert!((1..=12).contains(&first));
            if let Some(settled) = c.iteration_best_settled {
                assert!((1..=12).contains(&settled));
            }
            assert_eq!(previous, o.length_m);
        }
    }
}

#[derive(Default)]
struct Recorder {
    snapshots: usize,
    pheromone_len: Option<usize>,
    best: Vec<f64>,
}

impl PlanObserver for Recorder {
    fn on_iteration(&mut self, s: &IterationSnapshot<'_>) {
        self.snapshots += 1;
        self.pheromone_len = s.pheromone_per_cell.map(<[f64]>::len);
        assert!(s.iteration_best_path.is_some() && s.best_path.is_some());
        if let Some(p) = s.pheromone_per_cell {
            assert!(p.iter().all(|x| x.is_finite() && *x >= 0.0));
        }
        self.best.push(s.stats.best_so_far_length_m.unwrap());
    }
}

#[test]
fn the_observer_sees_every_iteration_with_the_pheromone_field() {
    let g = sim1();
    let (s, t) = corners(&g);
    let mut rec = Recorder::default();
    let o = small("ieaco", &[])
        .plan(&PlanRequest::new(&g, s, t), 1, &mut rec)
        .unwrap();
    assert_eq!(rec.snapshots, 12);
    assert_eq!(rec.pheromone_len, Some(400));
    assert_eq!(rec.best.last().copied(), Some(o.length_m));
}

struct Counting(usize);

impl PlanObserver for Counting {
    fn on_iteration(&mut self, _: &IterationSnapshot<'_>) {
        self.0 += 1;
    }
}

#[test]
fn an_unreachable_goal_is_no_path_before_any_ant_is_released() {
    // S | T with a full wall between.
    #[rustfmt::skip]
    let g = OccupancyGrid::from_rows_top_first(3, 2, 1.0, vec![
        F, O, F,
        F, O, F,
    ])
    .unwrap();
    let mut counting = Counting(0);
    let err = AcoPlanner::preset("ieaco", &[])
        .unwrap()
        .plan(
            &PlanRequest::new(&g, GridCoord::new(0, 0), GridCoord::new(2, 1)),
            0,
            &mut counting,
        )
        .unwrap_err();
    assert!(matches!(err, PlanError::NoPath(_)), "{err}");
    assert_eq!(counting.0, 0);
    // Only a corner-cutting diagonal joins these two cells.
    #[rustfmt::skip]
    let corner = OccupancyGrid::from_rows_top_first(2, 2, 1.0, vec![
        O, F,
        F, O,
    ])
    .unwrap();
    let req = PlanRequest::new(&corner, GridCoord::new(0, 0), GridCoord::new(1, 1));
    let planner = AcoPlanner::preset("aco", &[]).unwrap();
    assert!(matches!(
        planner.plan(&req, 0, &mut NoopObserver),
        Err(PlanError::NoPath(_))
    ));
    let o = planner
        .plan(
            &req.with_diagonal(DiagonalRule::CornerCutting),
            0,
            &mut NoopObserver,
        )
        .unwrap();
    assert_eq!(o.path.len(), 2);
}

#[test]
fn ants_stopped_by_the_step_cap_fail_and_are_counted() {
    let g = sim1();
    let (s, t) = corners(&g);
    // The goal is at least 19 moves away: a cap of 10 stops every ant.
    let err = small("ieaco", &[("max-steps", "10")])
        .plan(&PlanRequest::new(&g, s, t), 0, &mut NoopObserver)
        .unwrap_err();
    assert_eq!(
        err,
        PlanError::Stopped(Stopped::NoAntSucceeded {
            iterations: 12,
            ants_failed: 16 * 12
        })
    );
    // A tighter cap than the dead ends of the traps need lets some ants through and fails
    // others.
    let o = small("aco", &[("max-steps", "60")])
        .plan(&PlanRequest::new(&g, s, t), 0, &mut NoopObserver)
        .unwrap();
    assert!(o.stats.ants_failed > 0 && o.stats.ants_failed < o.stats.ants_total);
    let it = &o.stats.iterations;
    assert!(it.iter().any(|i| i.success_rate < 1.0));
}

#[test]
fn invalid_configurations_are_rejected_before_planning() {
    let g = sim1();
    let (s, t) = corners(&g);
    let request = PlanRequest::new(&g, s, t);
    // The same settings, valid, plan and the observer sees every iteration: the counting below
    // can see a run.
    let mut counting = Counting(0);
    small("ieaco", &[])
        .plan(&request, 0, &mut counting)
        .unwrap();
    assert_eq!(counting.0, 12);
    // Every way to a colony with an invalid setting fails before a planner exists, so no
    // iteration can run: the engine's constructor, the presets with overrides, and the
    // registry that the CLI and the suites build planners with (before any job runs).
    let mut c = AcoConfig::ieaco();
    c.ants = 0;
    assert!(matches!(
        AcoPlanner::new("ieaco", c.clone()),
        Err(PlanError::Parameter(ParamError { name: "ants", .. }))
    ));
    for (key, value) in [
        ("ants", "0"),
        ("iterations", "0"),
        ("rho", "1.5"),
        ("rho", "nan"),
    ] {
        let o = [(key.to_string(), value.to_string())];
        let err = AcoPlanner::preset("ieaco", &o).unwrap_err();
        assert!(err.to_string().contains(key), "{key}={value}: {err}");
    }
    let err = AcoPlanner::preset("ieac0", &[]).unwrap_err();
    assert!(err.to_string().contains("ieaco-r"), "{err}");
    // A valid colony asked to plan an invalid request stops before its first iteration.
    let planner = small("ieaco", &[]);
    for bad in [
        PlanRequest::new(&g, GridCoord::new(20, 0), t),
        PlanRequest::new(&g, s, GridCoord::new(0, 25)),
    ] {
        let mut counting = Counting(0);
        let err = planner.plan(&bad, 0, &mut counting).unwrap_err();
        assert!(
            matches!(
                err,
                PlanError::Request(RequestError::StartOutOfBounds { .. })
                    | PlanError::Request(RequestError::GoalOutOfBounds { .. })
            ),
            "{err}"
        );
        assert_eq!(counting.0, 0, "{err}");
    }
}

#[test]
fn seeds_change_the_walks_and_repeat_exactly() {
    let g = sim1();
    let (s, t) = corners(&g);
    let req = PlanRequest::new(&g, s, t);
    let p = small("aco", &[]);
    let a = p.plan(&req, 1, &mut NoopObserver).unwrap();
    let b = p.plan(&req, 1, &mut NoopObserver).unwrap();
    let c = p.plan(&req, 2, &mut NoopObserver).unwrap();
    assert_eq!(a, b);
    assert_ne!(a.stats, c.stats);
}

/// The literature's pheromone-update rules (AS_rank, elitist AS, the MMAS schedule, the p-best
/// τ_min, reinitialisation, start at τ_max) each change the outcome of `ieaco`, give a path from
/// S to T no shorter than the optimum, and do not depend on the number of threads.
#[test]
fn the_optional_update_rules_are_wired_and_thread_independent() {
    let g = sim1();
    let (s, t) = corners(&g);
    let request = PlanRequest::new(&g, s, t);
    let optimum = Dijkstra::new()
        .plan(&request, 0, &mut NoopObserver)
        .unwrap()
        .length_m;
    let base = small("ieaco", &[])
        .plan(&request, 4, &mut NoopObserver)
        .unwrap();
    let variants: [&[(&str, &str)]; 7] = [
        &[("deposit", "rank")],
        &[("deposit", "rank"), ("rank-width", "1")],
        &[("deposit", "elitist")],
        &[("deposit", "mmas-schedule")],
        &[("tau-min-rule", "p-best")],
        &[("deposit", "iteration-best"), ("mmas-restart", "branching")],
        &[("mmas-init-max", "true")],
    ];
    for extra in variants {
        let planner = small("ieaco", extra);
        let run = || planner.plan(&request, 4, &mut NoopObserver).unwrap();
        let one = in_pool(1, run);
        assert_eq!(one, in_pool(2, run), "{extra:?}");
        assert_ne!(one, base, "{extra:?} changed nothing");
        assert_eq!(one.path.first(), Some(&s));
        assert_eq!(one.path.last(), Some(&t));
        assert!(one.length_m >= optimum - 1e-9, "{extra:?}");
    }
}

/// The local search of `local-search-window` applied to the returned path only
/// (`local-search-scope = final`) never lengthens it, shortens the `aco` colony's path in most
/// seeds, and gives a simple path of neighbouring cells; with it on every ant (`ieaco-ls`) the
/// outcome is the same with one and two threads.
#[test]
fn local_search_shortens_paths_and_stays_deterministic() {
    let g = sim1();
    let (s, t) = corners(&g);
    let request = PlanRequest::new(&g, s, t);
    let plain = small("aco", &[]);
    let final_only = small(
        "aco",
        &[
            ("local-search-window", "8"),
            ("local-search-scope", "final"),
        ],
    );
    let mut shorter = 0;
    for seed in 0..6 {
        let a = plain.plan(&request, seed, &mut NoopObserver).unwrap();
        let b = final_only.plan(&request, seed, &mut NoopObserver).unwrap();
        assert!(b.length_m <= a.length_m + 1e-9, "seed {seed}");
        assert!((path_length_m(&b.path, 1.0) - b.length_m).abs() < 1e-9);
        let mut cells = b.path.clone();
        cells.sort_by_key(|c| (c.x, c.y));
        cells.dedup();
        assert_eq!(cells.len(), b.path.len(), "seed {seed}: a cell repeats");
        for p in b.path.windows(2) {
            let (dx, dy) = (p[0].x.abs_diff(p[1].x), p[0].y.abs_diff(p[1].y));
            assert!(dx <= 1 && dy <= 1 && dx + dy > 0, "seed {seed}: {p:?}");
        }
        shorter += usize::from(b.length_m < a.length_m - 1e-9);
    }
    assert!(shorter >= 3, "shorter in {shorter} of 6 seeds");
    let ls = small("ieaco-ls", &[]);
    let one = in_pool(1, || ls.plan(&request, 3, &mut NoopObserver).unwrap());
    let two = in_pool(2, || ls.plan(&request, 3, &mut NoopObserver).unwrap());
    assert_eq!(format!("{one:?}"), format!("{two:?}"));
}

/// `turn-smoothing` on the returned path: never longer than without it, and as long only with
/// no more turns; a simple path of neighbouring cells; the same with one and two threads; off,
/// the outcome is the preset's.
#[test]
fn turn_smoothing_never_lengthens_and_never_adds_turns_at_equal_length() {
    let g = sim1();
    let (s, t) = corners(&g);
    let request = PlanRequest::new(&g, s, t);
    let plain = small("ieaco-ls", &[]);
    let off = small("ieaco-ls", &[("turn-smoothing", "off")]);
    let on = small("ieaco-ls", &[("turn-smoothing", "on")]);
    for seed in 0..4 {
        let a = plain.plan(&request, seed, &mut NoopObserver).unwrap();
        assert_eq!(a, off.plan(&request, seed, &mut NoopObserver).unwrap());
        let b = in_pool(1, || on.plan(&request, seed, &mut NoopObserver).unwrap());
        assert_eq!(
            b,
            in_pool(2, || on.plan(&request, seed, &mut NoopObserver).unwrap())
        );
        assert!(b.length_m <= a.length_m + 1e-9, "seed {seed}");
        if b.length_m > a.length_m - 1e-9 {
            assert!(b.turns <= a.turns, "seed {seed}: {} > {}", b.turns, a.turns);
        }
        assert!((path_length_m(&b.path, 1.0) - b.length_m).abs() < 1e-9);
        assert_eq!((b.path.first(), b.path.last()), (Some(&s), Some(&t)));
        for p in b.path.windows(2) {
            let (dx, dy) = (p[0].x.abs_diff(p[1].x), p[0].y.abs_diff(p[1].y));
            assert!(dx <= 1 && dy <= 1 && dx + dy > 0, "seed {seed}: {p:?}");
            assert!(g.is_free(p[1]));
        }
    }
}

/// `stall-iterations = S` ends the run S iterations after the last one that improved the best
/// path, and changes nothing before: its iterations are the first ones of the run without the
/// stop, whose best path does not improve during those S iterations, and it returns that
/// run's best so far at the iteration where it stopped. Iterations before any ant has reached
/// T do not count.
#[test]
fn stall_iterations_end_the_run_after_s_iterations_without_improvement() {
    let g = sim1();
    let (s, t) = corners(&g);
    let request = PlanRequest::new(&g, s, t);
    let stall = 4;
    let full = small("aco", &[("iterations", "60")]);
    let stopping = small(
        "aco",
        &[
            ("iterations", "60"),
            ("stall-iterations", &stall.to_string()),
        ],
    );
    let mut stopped_early = 0;
    for seed in 0..6 {
        let a = full.plan(&request, seed, &mut NoopObserver).unwrap();
        let b = stopping.plan(&request, seed, &mut NoopObserver).unwrap();
        let n = b.stats.iterations.len();
        assert_eq!(
            b.stats.iterations[..],
            a.stats.iterations[..n],
            "seed {seed}"
        );
        let reached = b.stats.convergence.unwrap().best_so_far_reached.unwrap();
        let best_at = |k: usize| a.stats.iterations[k - 1].best_so_far_length_m;
        if n < 60 {
            stopped_early += 1;
            assert_eq!(n, reached + stall, "seed {seed}");
            assert!(
                (reached + 1..=n).all(|k| best_at(k) == best_at(reached)),
                "seed {seed}"
            );
        }
        assert_eq!(Some(b.length_m), best_at(n), "seed {seed}");
        assert_eq!(b.stats.ants_total, 16 * n as u64);
    }
    assert!(
        stopped_early >= 3,
        "stopped early in {stopped_early} of 6 seeds"
    );
    // A colony in which no ant reaches T (a step cap of 10: the goal is 19 moves away) runs
    // every iteration.
    let planner = small(
        "aco",
        &[
            ("iterations", "9"),
            ("stall-iterations", "2"),
            ("max-steps", "10"),
        ],
    );
    match planner.plan(&request, 1, &mut NoopObserver) {
        Err(PlanError::Stopped(Stopped::NoAntSucceeded { iterations, .. })) => {
            assert_eq!(iterations, 9)
        }
        other => panic!("{other:?}"),
    }
}
