//! A genetic algorithm over grid paths (registry name `ga`), the GA of the paper's Tables 9
//! and 11 in the standard grid formulation of `docs/comparators.md`. The paper prints no
//! GA parameters; the population and generation count are the ACO runs' (50 x 100).
//!
//! **Individuals** are grid paths from start to goal (8-adjacent cells, no cell twice).
//! **Iteration 1** is the initial population: one randomised feasible walk per individual
//! (`random_walk`, stream `(0, i)`). **Each later iteration** breeds a new population
//! from the last one, individual `i` from stream `(k, i)`:
//! 1. elitism: the `elite` fittest individuals are copied unchanged (ties: lower index);
//! 2. selection: two parents by tournaments of `tournament` individuals drawn uniformly with
//!    replacement (the fittest wins; ties: lower index);
//! 3. crossover with probability `crossover-rate`: a cell both parents pass through (not the
//!    start or goal) is drawn uniformly from the first parent's such cells; the child is the
//!    first parent up to that cell and the second after it. Without a shared cell the child is
//!    the first parent (guessed);
//! 4. mutation with probability `mutation-rate`: two cells `i < j` of the child at least two
//!    apart are drawn uniformly, and the part between them is re-routed through a free cell
//!    drawn uniformly from their bounding box grown by `mutation-margin` cells (at most 8
//!    draws; when none is free the child is left as it is; guessed): straight segments
//!    `child[i] -> w -> child[j]`, traced as grid cells ([`antnav_grid::path::traced_cells`]).
//!    The segments may cross occupied cells or cut corners: the child is then infeasible;
//! 5. loops are cut ([`antnav_grid::path::remove_loops`]) after crossover and mutation.
//!
//! **Fitness** (lower is better): length in cells plus a penalty of twice the map's cell count
//! per illegal step (a step onto a non-free cell or against the diagonal rule), so every
//! infeasible path ranks behind every feasible one (guessed; a loop-free feasible path is
//! shorter than √2 times the cell count). Only feasible paths count as successes in the
//! statistics and can become the best path; elitism keeps the best feasible path from the
//! first population on, so a run always returns one.

use antnav_grid::GridCoord;
use antnav_plan::{ParamError, Stopped};
use rand::RngExt;
use rand::rngs::ChaCha8Rng;
use rayon::prelude::*;

use super::{Progress, key_of, length_cells, random_walk, step_is_legal, stream_rng};
use antnav_grid::path::remove_loops;
use antnav_grid::path::traced_cells;
use antnav_params::{Param, Range, Table};
use antnav_plan::{PlanError, PlanObserver, PlanOutcome, PlanRequest, Planner, validate_request};

/// The GA's parameters, each settable by name ([`GaConfig::set`]).
#[derive(Debug, Clone, PartialEq)]
pub struct GaConfig {
    /// Individuals per generation (`population`, default 50, the ACO runs' M).
    pub population: usize,
    /// Generations, the initial one included (`iterations`, default 100, the ACO runs' K).
    pub iterations: usize,
    /// Probability of crossover per child (`crossover-rate`, default 0.8, the Pc of the
    /// paper's Table 10 for HGA-ACO; guessed for the plain GA).
    pub crossover_rate: f64,
    /// Probability of mutation per child (`mutation-rate`, default 0.2, Table 10's Pm; guessed).
    pub mutation_rate: f64,
    /// Individuals copied unchanged into the next generation (`elite`, default 2; guessed).
    pub elite: usize,
    /// Tournament size of the parent selection (`tournament`, default 2; guessed).
    pub tournament: usize,
    /// Cells by which the mutation's bounding box is grown (`mutation-margin`, default 3;
    /// guessed).
    pub mutation_margin: usize,
}

impl Default for GaConfig {
    fn default() -> Self {
        Self {
            population: 50,
            iterations: 100,
            crossover_rate: 0.8,
            mutation_rate: 0.2,
            elite: 2,
            tournament: 2,
            mutation_margin: 3,
        }
    }
}

impl GaConfig {
    /// Every parameter, declared once: name, field, range and doc.
    pub const PARAMETERS: Table<GaConfig> = Table {
        owner: "GA",
        params: &[
            Param::count(
                "population",
                2,
                |c| &mut c.population,
                "individuals per generation (the ACO runs' M)",
            ),
            Param::count(
                "iterations",
                1,
                |c| &mut c.iterations,
                "generations, the initial one included (the ACO runs' K)",
            ),
            Param::real(
                "crossover-rate",
                Range::Unit,
                |c| &mut c.crossover_rate,
                "probability of crossover per child (Table 10's Pc; guessed for the GA)",
            ),
            Param::real(
                "mutation-rate",
                Range::Unit,
                |c| &mut c.mutation_rate,
                "probability of mutation per child (Table 10's Pm; guessed)",
            ),
            Param::count(
                "elite",
                0,
                |c| &mut c.elite,
                "individuals copied unchanged into the next generation (guessed)",
            ),
            Param::count(
                "tournament",
                1,
                |c| &mut c.tournament,
                "tournament size of the parent selection (guessed)",
            ),
            Param::count(
                "mutation-margin",
                0,
                |c| &mut c.mutation_margin,
                "cells by which the mutation's bounding box grows (guessed)",
            ),
        ],
    };

    /// Sets the parameter `key` from text; an unknown key lists the known ones.
    pub fn set(&mut self, key: &str, value: &str) -> Result<(), ParamError> {
        Self::PARAMETERS.set(self, key, value)
    }

    /// This configuration with every `(key, value)` applied in order, then validated.
    pub fn with_overrides(mut self, overrides: &[(String, String)]) -> Result<Self, ParamError> {
        Self::PARAMETERS.apply(&mut self, overrides)?;
        self.validate()?;
        Ok(self)
    }

    /// Rejects values the algorithm cannot take, naming the parameter: a population below 2,
    /// no iterations, rates outside [0, 1], as many elites as individuals, a tournament of 0 or
    /// larger than the population.
    pub fn validate(&self) -> Result<(), ParamError> {
        use super::invalid;
        Self::PARAMETERS.check(self)?;
        if self.elite >= self.population {
            return Err(invalid(
                "elite",
                format!(
                    "{} elites leave no room for children in a population of {}",
                    self.elite, self.population
                ),
            ));
        }
        if self.tournament > self.population {
            return Err(invalid(
                "tournament",
                format!(
                    "{} must be between 1 and the population ({})",
                    self.tournament, self.population
                ),
            ));
        }
        Ok(())
    }
}

/// One individual: its path, its illegal steps and its length in cells.
#[derive(Debug, Clone)]
struct Individual {
    path: Vec<GridCoord>,
    illegal_steps: usize,
    length_cells: f64,
}

impl Individual {
    fn new(path: Vec<GridCoord>, request: &PlanRequest<'_>) -> Self {
        let illegal_steps = path
            .windows(2)
            .filter(|s| !step_is_legal(request.grid, s[0], s[1], request.diagonal))
            .count();
        Self {
            length_cells: length_cells(&path),
            path,
            illegal_steps,
        }
    }

    fn fitness(&self, penalty: f64) -> f64 {
        self.length_cells + penalty * self.illegal_steps as f64
    }
}

/// The GA planner: a name and a validated [`GaConfig`].
#[derive(Debug, Clone, PartialEq)]
pub struct GaPlanner {
    config: GaConfig,
}

impl GaPlanner {
    /// A planner running `config` (validated here).
    pub fn new(config: GaConfig) -> Result<Self, PlanError> {
        config.validate()?;
        Ok(Self { config })
    }

    /// Its configuration.
    pub fn config(&self) -> &GaConfig {
        &self.config
    }
}

impl Planner for GaPlanner {
    fn name(&self) -> &str {
        "ga"
    }

    fn plan(
        &self,
        request: &PlanRequest<'_>,
        seed: u64,
        observer: &mut dyn PlanObserver,
    ) -> Result<PlanOutcome, PlanError> {
        run(&self.config, request, seed, observer)
    }
}

fn run(
    config: &GaConfig,
    request: &PlanRequest<'_>,
    seed: u64,
    observer: &mut dyn PlanObserver,
) -> Result<PlanOutcome, PlanError> {
    config.validate()?;
    validate_request(request)?;
    let grid = request.grid;
    let key = key_of(seed);
    let penalty = 2.0 * grid.len() as f64;
    let mut progress = Progress::new(grid.resolution_m(), config.iterations);
    let mut population: Vec<Individual> = (0..config.population)
        .into_par_iter()
        .map(|i| {
            let mut rng = stream_rng(key, 0, i);
            // validate_request proved the goal reachable, so the walk finds it.
            let path = random_walk(
                grid,
                request.diagonal,
                request.start,
                request.goal,
                &mut rng,
            )
            .unwrap_or_else(|| vec![request.start]);
            Individual::new(path, request)
        })
        .collect();
    for k in 1..=config.iterations {
        if request.budget.is_cancelled() {
            return Err(Stopped::Cancelled.into());
        }
        if k > 1 {
            population = breed(config, request, &population, penalty, key, k);
        }
        let view: Vec<(&[GridCoord], Option<f64>)> = population
            .iter()
            .map(|ind| {
                let feasible = ind.illegal_steps == 0 && ind.path.last() == Some(&request.goal);
                (ind.path.as_slice(), feasible.then_some(ind.length_cells))
            })
            .collect();
        progress.record(k, &view, observer);
    }
    progress.finish()
}

/// Generation `k` from `parents` (see the module docs).
fn breed(
    config: &GaConfig,
    request: &PlanRequest<'_>,
    parents: &[Individual],
    penalty: f64,
    key: [u8; 32],
    k: usize,
) -> Vec<Individual> {
    let fit: Vec<f64> = parents.iter().map(|p| p.fitness(penalty)).collect();
    let mut ranked: Vec<usize> = (0..parents.len()).collect();
    // Stable: ties keep the lower index.
    ranked.sort_by(|&a, &b| fit[a].total_cmp(&fit[b]));
    (0..config.population)
        .into_par_iter()
        .map(|i| {
            if i < config.elite {
                return parents[ranked[i]].clone();
            }
            let mut rng = stream_rng(key, k, i);
            let a = tournament(&fit, config.tournament, &mut rng);
            let b = tournament(&fit, config.tournament, &mut rng);
            let mut child = parents[a].path.clone();
            if rng.random::<f64>() < config.crossover_rate {
                child = crossover(&parents[a].path, &parents[b].path, &mut rng);
            }
            if rng.random::<f64>() < config.mutation_rate {
                child = mutate(&child, request, config.mutation_margin, &mut rng);
            }
            Individual::new(child, request)
        })
        .collect()
}

/// The fittest of `size` individuals drawn uniformly with replacement (ties: lower index).
fn tournament(fitness: &[f64], size: usize, rng: &mut ChaCha8Rng) -> usize {
    let mut best = rng.random_range(0..fitness.len());
    for _ in 1..size {
        let c = rng.random_range(0..fitness.len());
        if fitness[c] < fitness[best] || (fitness[c] == fitness[best] && c < best) {
            best = c;
        }
    }
    best
}

/// One-point crossover at a cell both paths pass through (not an end): `a` up to the cell,
/// `b` after it, loops cut. `a` unchanged when they share no such cell.
pub(crate) fn crossover(a: &[GridCoord], b: &[GridCoord], rng: &mut ChaCha8Rng) -> Vec<GridCoord> {
    if a.len() < 3 || b.len() < 3 {
        return a.to_vec();
    }
    let in_b: std::collections::HashMap<GridCoord, usize> = b[1..b.len() - 1]
        .iter()
        .enumerate()
        .map(|(j, &c)| (c, j + 1))
        .collect();
    let shared: Vec<(usize, usize)> = a[1..a.len() - 1]
        .iter()
        .enumerate()
        .filter_map(|(i, c)| in_b.get(c).map(|&j| (i + 1, j)))
        .collect();
    if shared.is_empty() {
        return a.to_vec();
    }
    let (i, j) = shared[rng.random_range(0..shared.len())];
    let mut child = a[..=i].to_vec();
    child.extend_from_slice(&b[j + 1..]);
    remove_loops(&child)
}

/// Re-routes the part of `path` between two cells at least two apart through a random free
/// cell of their bounding box grown by `margin` (see the module docs).
fn mutate(
    path: &[GridCoord],
    request: &PlanRequest<'_>,
    margin: usize,
    rng: &mut ChaCha8Rng,
) -> Vec<GridCoord> {
    if path.len() < 3 {
        return path.to_vec();
    }
    let i = rng.random_range(0..path.len() - 2);
    let j = rng.random_range(i + 2..path.len());
    let (p, q) = (path[i], path[j]);
    let grid = request.grid;
    let x0 = p.x.min(q.x).saturating_sub(margin);
    let x1 = (p.x.max(q.x) + margin).min(grid.width() - 1);
    let y0 = p.y.min(q.y).saturating_sub(margin);
    let y1 = (p.y.max(q.y) + margin).min(grid.height() - 1);
    for _ in 0..8 {
        let w = GridCoord::new(rng.random_range(x0..=x1), rng.random_range(y0..=y1));
        if grid.is_free(w) {
            let mut child = path[..i].to_vec();
            child.extend(traced_cells(&[p, w, q]));
            child.extend_from_slice(&path[j + 1..]);
            return remove_loops(&child);
        }
    }
    path.to_vec()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn c(x: usize, y: usize) -> GridCoord {
        GridCoord::new(x, y)
    }

    /// Crossover joins the first parent's head to the second's tail at a shared cell.
    #[test]
    fn crossover_is_at_a_shared_cell() {
        let a = [c(0, 0), c(1, 1), c(2, 2), c(3, 2), c(4, 2)];
        let b = [c(0, 0), c(1, 0), c(2, 1), c(3, 2), c(4, 1), c(4, 2)];
        let mut rng = stream_rng(key_of(0), 0, 0);
        // The only shared inner cell is (3,2).
        let child = crossover(&a, &b, &mut rng);
        assert_eq!(
            child,
            vec![c(0, 0), c(1, 1), c(2, 2), c(3, 2), c(4, 1), c(4, 2)]
        );
        let disjoint = [c(0, 0), c(0, 1), c(4, 2)];
        assert_eq!(crossover(&a, &disjoint, &mut rng), a.to_vec());
    }

    #[test]
    fn parameters_are_set_and_checked_by_name() {
        let mut config = GaConfig::default();
        for name in GaConfig::PARAMETERS.names() {
            let before = config.clone();
            config
                .set(name, "0.5")
                .or_else(|_| config.set(name, "7"))
                .unwrap();
            assert_ne!(config, before, "setting {name} changed nothing");
        }
        let Err(ParamError { name, reason }) = config.set("ants", "3") else {
            panic!("an unknown key must be rejected");
        };
        assert_eq!(name, "parameter");
        for known in GaConfig::PARAMETERS.names() {
            assert!(reason.contains(known), "{reason}");
        }
        let bad = |k: &str, v: &str| {
            GaConfig::default()
                .with_overrides(&[(k.to_string(), v.to_string())])
                .unwrap_err()
        };
        for (k, v) in [
            ("population", "1"),
            ("iterations", "0"),
            ("crossover-rate", "1.5"),
            ("mutation-rate", "-0.1"),
            ("elite", "50"),
            ("tournament", "0"),
            ("population", "x"),
        ] {
            let ParamError { name, .. } = bad(k, v);
            assert_eq!(name, k, "{k}={v}");
        }
    }
}
