//! Population planners over grid paths, the paper's non-colony comparators of Tables 9 and 11:
//! a genetic algorithm ([`ga`], registry name `ga`) and particle swarm optimisation ([`pso`],
//! `pso`). The paper gives neither's parameters; both follow the standard grid formulations of
//! `docs/comparators.md`, with the ACO runs' population and iteration counts (50 x 100),
//! and every detail the description leaves open is named in the doc comment where it is chosen.
//!
//! Shared here: the RNG streams, the randomised feasible walk, loop removal and the
//! per-iteration statistics, which are the colony's ([`antnav_plan::stats`]): iteration k's best, mean
//! and worst length over its feasible individuals, the best so far, the fraction feasible, and
//! the two convergence iterations; the observer receives each iteration's best path and the
//! best so far.
//!
//! **Randomness.** The plan's seed gives one ChaCha8 key (`seed_from_u64`); individual `i` of
//! iteration `k` draws from that key with stream number `k << 32 | i` (iteration 0 is the
//! initial population), as the colony's ants do, so every draw is fixed by (seed, k, i) and
//! the outcome does not depend on the rayon thread count.
//!
//! **Paths.** Every individual's path is a grid path (8-adjacent cells) from start to goal with
//! no cell twice (loops are cut). The planners report only feasible paths (every step legal
//! under the request's diagonal rule, [`antnav_grid::OccupancyGrid::can_step`]).

pub mod ga;
pub mod pso;

pub use ga::{GaConfig, GaPlanner};
pub use pso::{PsoConfig, PsoPlanner};

use antnav_grid::{DiagonalRule, GridCoord, OccupancyGrid};
use antnav_plan::{ParamError, Stopped};
use rand::rngs::ChaCha8Rng;
use rand::{RngExt, SeedableRng};

use antnav_grid::path::{count_turns, path_length_m};
use antnav_plan::stats::{convergence, iteration_stats};
use antnav_plan::{IterationSnapshot, PlanError, PlanObserver, PlanOutcome, PlanStats};

/// The RNG of individual `i` in iteration `k` (see the module docs).
pub(crate) fn stream_rng(key: [u8; 32], k: usize, i: usize) -> ChaCha8Rng {
    let mut rng = ChaCha8Rng::from_seed(key);
    rng.set_stream(((k as u64) << 32) | i as u64);
    rng
}

/// The ChaCha8 key of `seed`.
pub(crate) fn key_of(seed: u64) -> [u8; 32] {
    ChaCha8Rng::seed_from_u64(seed).get_seed()
}

/// Goal bias of the randomised walk: a free neighbour is drawn with weight
/// `(1 + d)^-WALK_GOAL_BIAS`, `d` its octile distance to the target in cells (guessed: strong
/// enough that walks on open ground head for the goal, weak enough that a population is
/// diverse).
const WALK_GOAL_BIAS: i32 = 4;

/// Whether the step from `a` to `b` is one legal move under `rule` (8-adjacent, onto a free
/// cell, and without corner cutting both side cells free).
pub(crate) fn step_is_legal(
    grid: &OccupancyGrid,
    a: GridCoord,
    b: GridCoord,
    rule: DiagonalRule,
) -> bool {
    let (dx, dy) = (b.x as i64 - a.x as i64, b.y as i64 - a.y as i64);
    if dx.abs() > 1 || dy.abs() > 1 || (dx == 0 && dy == 0) {
        return false;
    }
    antnav_grid::MOVES
        .iter()
        .find(|m| m.dx == dx && m.dy == dy)
        .is_some_and(|&m| grid.can_step(a, m, rule))
}

/// A randomised depth-first walk from `from` to `to` under `rule`: from the current cell a
/// not yet visited legal neighbour is drawn (weights of [`WALK_GOAL_BIAS`]); at a dead end the
/// walk backs up one cell. The stack is the path, so no cell repeats. `None` when `to` cannot
/// be reached. Cost: at most every reachable cell once.
pub(crate) fn random_walk(
    grid: &OccupancyGrid,
    rule: DiagonalRule,
    from: GridCoord,
    to: GridCoord,
    rng: &mut ChaCha8Rng,
) -> Option<Vec<GridCoord>> {
    let mut visited = vec![false; grid.len()];
    let mut path = vec![from];
    visited[grid.index(from)] = true;
    let mut options: Vec<(GridCoord, f64)> = Vec::with_capacity(8);
    while let Some(&cur) = path.last() {
        if cur == to {
            return Some(path);
        }
        options.clear();
        for (nb, _) in grid.neighbours(cur, rule) {
            if !visited[grid.index(nb)] {
                let d = antnav_plan::search::octile_distance_cells(nb, to);
                options.push((nb, (1.0 + d).powi(-WALK_GOAL_BIAS)));
            }
        }
        if options.is_empty() {
            path.pop();
            continue;
        }
        let total: f64 = options.iter().map(|o| o.1).sum();
        let mut r = rng.random::<f64>() * total;
        let mut pick = options[options.len() - 1].0;
        for &(nb, w) in &options {
            if r < w {
                pick = nb;
                break;
            }
            r -= w;
        }
        visited[grid.index(pick)] = true;
        path.push(pick);
    }
    None
}

/// Length of a path in cells (Eq. 18–19 at resolution 1).
pub(crate) fn length_cells(path: &[GridCoord]) -> f64 {
    path_length_m(path, 1.0)
}

/// The iteration statistics, the best path so far and the observer calls of a population
/// planner.
pub(crate) struct Progress {
    resolution_m: f64,
    best: Option<(Vec<GridCoord>, f64)>,
    iterations: Vec<antnav_plan::IterationStats>,
    iteration_best: Vec<Option<f64>>,
    best_so_far: Vec<Option<f64>>,
    evaluated: u64,
    infeasible: u64,
    cells_generated: u64,
}

impl Progress {
    pub(crate) fn new(resolution_m: f64, iterations: usize) -> Self {
        Self {
            resolution_m,
            best: None,
            iterations: Vec::with_capacity(iterations),
            iteration_best: Vec::with_capacity(iterations),
            best_so_far: Vec::with_capacity(iterations),
            evaluated: 0,
            infeasible: 0,
            cells_generated: 0,
        }
    }

    /// Records iteration `k` (from 1) of a population: each individual's path and its length
    /// in cells when feasible (`None`: infeasible). The iteration's best is its shortest
    /// feasible path (ties: the lowest index); it replaces the best so far when strictly
    /// shorter.
    pub(crate) fn record(
        &mut self,
        k: usize,
        population: &[(&[GridCoord], Option<f64>)],
        observer: &mut dyn PlanObserver,
    ) {
        let mut lengths = Vec::with_capacity(population.len());
        let mut it_best: Option<(usize, f64)> = None;
        for (i, (path, length)) in population.iter().enumerate() {
            self.evaluated += 1;
            self.cells_generated += path.len() as u64;
            match length {
                Some(l) => {
                    lengths.push(*l);
                    if it_best.is_none_or(|(_, b)| *l < b) {
                        it_best = Some((i, *l));
                    }
                }
                None => self.infeasible += 1,
            }
        }
        if let Some((i, l)) = it_best
            && self.best.as_ref().is_none_or(|(_, b)| l < *b)
        {
            self.best = Some((population[i].0.to_vec(), l));
        }
        let best_so_far = self.best.as_ref().map(|(_, l)| *l);
        let stats = iteration_stats(
            k,
            &lengths,
            population.len(),
            best_so_far,
            self.resolution_m,
        );
        self.iteration_best.push(it_best.map(|(_, l)| l));
        self.best_so_far.push(best_so_far);
        observer.on_iteration(&IterationSnapshot {
            stats: &stats,
            iteration_best_path: it_best.map(|(i, _)| population[i].0),
            best_path: self.best.as_ref().map(|(p, _)| p.as_slice()),
            pheromone_per_cell: None,
        });
        self.iterations.push(stats);
    }

    /// The outcome: the best feasible path found, with the statistics.
    pub(crate) fn finish(self) -> Result<PlanOutcome, PlanError> {
        let Some((path, _)) = self.best else {
            return Err(Stopped::NoAntSucceeded {
                iterations: self.iterations.len(),
                ants_failed: self.infeasible,
            }
            .into());
        };
        Ok(PlanOutcome {
            length_m: path_length_m(&path, self.resolution_m),
            turns: count_turns(&path),
            path,
            stats: PlanStats {
                nodes_expanded: self.cells_generated,
                convergence: Some(convergence(&self.iteration_best, &self.best_so_far)),
                iterations: self.iterations,
                ants_failed: self.infeasible,
                ants_total: self.evaluated,
            },
        })
    }
}

/// An invalid-parameter error.
pub(crate) fn invalid(name: &'static str, reason: String) -> ParamError {
    ParamError { name, reason }
}

#[cfg(test)]
mod tests {
    use super::*;
    use antnav_grid::CellState::{Free as F, Occupied as O};

    fn c(x: usize, y: usize) -> GridCoord {
        GridCoord::new(x, y)
    }

    #[test]
    fn walks_are_legal_simple_and_seeded() {
        // A wall with one gap at the top (rows top first).
        let rows = vec![
            F, F, F, F, F, //
            F, F, O, F, F, //
            F, F, O, F, F, //
            F, F, O, F, F,
        ];
        let g = OccupancyGrid::from_rows_top_first(5, 4, 1.0, rows).unwrap();
        let rule = DiagonalRule::NoCornerCutting;
        let key = key_of(3);
        for i in 0..20 {
            let w = random_walk(&g, rule, c(0, 0), c(4, 0), &mut stream_rng(key, 0, i)).unwrap();
            assert_eq!((w[0], w[w.len() - 1]), (c(0, 0), c(4, 0)));
            assert!(w.windows(2).all(|s| step_is_legal(&g, s[0], s[1], rule)));
            assert_eq!(antnav_grid::path::remove_loops(&w), w);
            let again = random_walk(&g, rule, c(0, 0), c(4, 0), &mut stream_rng(key, 0, i));
            assert_eq!(again.as_ref(), Some(&w));
        }
        let closed = OccupancyGrid::from_rows_top_first(3, 1, 1.0, vec![F, O, F]).unwrap();
        assert!(random_walk(&closed, rule, c(0, 0), c(2, 0), &mut stream_rng(key, 0, 0)).is_none());
    }
}
