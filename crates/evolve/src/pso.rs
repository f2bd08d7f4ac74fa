//! Particle swarm optimisation over waypoints (registry name `pso`), the PSO of the paper's
//! Table 9 in the standard grid formulation of `docs/comparators.md`. The paper prints
//! no PSO parameters; the swarm size and iteration count are the ACO runs' (50 x 100), the
//! inertia and acceleration coefficients are Clerc & Kennedy's constriction values (2002;
//! w = 0.7298, c1 = c2 = 1.49618), a common default (guessed).
//!
//! **A particle** is `waypoints` points in the grid's continuous frame (cell units, x right,
//! y up), position `x` and velocity `v` in R^(2n). **Update** (Kennedy & Eberhart 1995 with
//! inertia, Shi & Eberhart 1998), per coordinate with `r1, r2` uniform in [0, 1) from the
//! particle's stream `(k, i)`: `v <- w v + c1 r1 (p_best - x) + c2 r2 (g_best - x)`, each
//! coordinate of `v` clamped to `max-speed` times the map's larger side (guessed), then
//! `x <- x + v` clamped to the map. `g_best` is the swarm's best after the previous iteration.
//!
//! **Initialisation** (iteration 1, stream `(0, i)`): waypoints uniform over the map, sorted
//! by their projection on the start-goal line (guessed, so a first path does not zigzag);
//! velocities zero (guessed).
//!
//! **Decoding** a particle into a grid path: each waypoint is floored to its cell; a waypoint on
//! a cell that is not free or not reachable from the start under the diagonal rule is dropped
//! (guessed); the start, the remaining cells and the goal are joined in order, each pair by the
//! cells of the straight segment ([`antnav_grid::path::traced_cells`]) when it has line of
//! sight ([`antnav_grid::path::line_of_sight`]), else repaired by the shortest grid path
//! between them (A*, [`antnav_plan::search::GridSearch`]); loops are cut. Every decoded path is
//! feasible, so the fitness is its length in cells (no penalty term is needed) and every
//! iteration's statistics cover the whole swarm.

use antnav_plan::{ParamError, Stopped};
use std::sync::Mutex;

use antnav_grid::{GridCoord, reach};
use rand::RngExt;
use rayon::prelude::*;

use super::{Progress, key_of, length_cells, stream_rng};
use antnav_grid::path::remove_loops;
use antnav_grid::path::{line_of_sight, traced_cells};
use antnav_params::{Param, Range, Table};
use antnav_plan::search::GridSearch;
use antnav_plan::{PlanError, PlanObserver, PlanOutcome, PlanRequest, Planner, validate_request};

/// The PSO's parameters, each settable by name ([`PsoConfig::set`]).
#[derive(Debug, Clone, PartialEq)]
pub struct PsoConfig {
    /// Particles (`population`, default 50, the ACO runs' M).
    pub population: usize,
    /// Iterations, the initial swarm included (`iterations`, default 100, the ACO runs' K).
    pub iterations: usize,
    /// Waypoints per particle (`waypoints`, default 5; guessed).
    pub waypoints: usize,
    /// Inertia weight w (`inertia`, default 0.7298).
    pub inertia: f64,
    /// Cognitive coefficient c1 (`c1`, default 1.49618).
    pub c1: f64,
    /// Social coefficient c2 (`c2`, default 1.49618).
    pub c2: f64,
    /// Largest velocity per coordinate as a fraction of the map's larger side (`max-speed`,
    /// default 0.2; guessed).
    pub max_speed: f64,
}

impl Default for PsoConfig {
    fn default() -> Self {
        Self {
            population: 50,
            iterations: 100,
            waypoints: 5,
            inertia: 0.7298,
            c1: 1.49618,
            c2: 1.49618,
            max_speed: 0.2,
        }
    }
}

impl PsoConfig {
    /// Every parameter, declared once: name, field, range and doc.
    pub const PARAMETERS: Table<PsoConfig> = Table {
        owner: "PSO",
        params: &[
            Param::count(
                "population",
                1,
                |c| &mut c.population,
                "particles (the ACO runs' M)",
            ),
            Param::count(
                "iterations",
                1,
                |c| &mut c.iterations,
                "iterations, the initial swarm included (the ACO runs' K)",
            ),
            Param::count(
                "waypoints",
                1,
                |c| &mut c.waypoints,
                "waypoints per particle (guessed)",
            ),
            Param::real(
                "inertia",
                Range::NonNegative,
                |c| &mut c.inertia,
                "inertia weight w (Clerc & Kennedy 2002: 0.7298; guessed)",
            ),
            Param::real(
                "c1",
                Range::NonNegative,
                |c| &mut c.c1,
                "cognitive coefficient (Clerc & Kennedy 2002: 1.49618; guessed)",
            ),
            Param::real(
                "c2",
                Range::NonNegative,
                |c| &mut c.c2,
                "social coefficient (Clerc & Kennedy 2002: 1.49618; guessed)",
            ),
            Param::real(
                "max-speed",
                Range::Positive,
                |c| &mut c.max_speed,
                "largest velocity per coordinate, as a fraction of the map's larger side (guessed)",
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

    /// Rejects values the update cannot take, naming the parameter: no particle, iteration or
    /// waypoint, a negative inertia or coefficient, a maximum speed not above 0.
    pub fn validate(&self) -> Result<(), ParamError> {
        Self::PARAMETERS.check(self)
    }
}

/// The PSO planner: a validated [`PsoConfig`].
#[derive(Debug, Default)]
pub struct PsoPlanner {
    config: PsoConfig,
    pool: Mutex<Vec<GridSearch>>,
}

impl PsoPlanner {
    /// A planner running `config` (validated here).
    pub fn new(config: PsoConfig) -> Result<Self, PlanError> {
        config.validate()?;
        Ok(Self {
            config,
            pool: Mutex::new(Vec::new()),
        })
    }

    /// Its configuration.
    pub fn config(&self) -> &PsoConfig {
        &self.config
    }
}

impl Planner for PsoPlanner {
    fn name(&self) -> &str {
        "pso"
    }

    fn plan(
        &self,
        request: &PlanRequest<'_>,
        seed: u64,
        observer: &mut dyn PlanObserver,
    ) -> Result<PlanOutcome, PlanError> {
        run(self, request, seed, observer)
    }
}

/// One particle: position, velocity, personal best and its current decoded path.
struct Particle {
    x: Vec<f64>,
    v: Vec<f64>,
    best_x: Vec<f64>,
    best_len: f64,
    path: Vec<GridCoord>,
    len: f64,
}

fn run(
    planner: &PsoPlanner,
    request: &PlanRequest<'_>,
    seed: u64,
    observer: &mut dyn PlanObserver,
) -> Result<PlanOutcome, PlanError> {
    let config = &planner.config;
    config.validate()?;
    validate_request(request)?;
    let grid = request.grid;
    let (w, h) = (grid.width() as f64, grid.height() as f64);
    let vmax = config.max_speed * w.max(h);
    let reachable = reach::reachable_mask(grid, request.start, request.diagonal);
    let key = key_of(seed);
    let n = config.waypoints;
    let decode = |x: &[f64]| -> Result<Vec<GridCoord>, PlanError> {
        let mut points = vec![request.start];
        for p in x.chunks_exact(2) {
            let c = GridCoord::new(p[0] as usize, p[1] as usize);
            if grid.is_free(c) && reachable[grid.index(c)] && points.last() != Some(&c) {
                points.push(c);
            }
        }
        if points.last() != Some(&request.goal) {
            points.push(request.goal);
        }
        let mut path = vec![request.start];
        for s in points.windows(2) {
            if line_of_sight(grid, s[0], s[1], request.diagonal) {
                path.extend(traced_cells(s).into_iter().skip(1));
            } else {
                let leg = PlanRequest {
                    start: s[0],
                    goal: s[1],
                    ..*request
                };
                let taken = planner.pool.lock().ok().and_then(|mut p| p.pop());
                let mut search = taken.unwrap_or_default();
                let found = search.astar(&leg);
                if let Ok(mut p) = planner.pool.lock() {
                    p.push(search);
                }
                path.extend(found?.path.into_iter().skip(1));
            }
        }
        Ok(remove_loops(&path))
    };
    let (sx, sy) = (request.start.x as f64 + 0.5, request.start.y as f64 + 0.5);
    let (dx, dy) = (
        request.goal.x as f64 + 0.5 - sx,
        request.goal.y as f64 + 0.5 - sy,
    );
    let mut swarm: Vec<Particle> = (0..config.population)
        .into_par_iter()
        .map(|i| {
            let mut rng = stream_rng(key, 0, i);
            let mut pts: Vec<[f64; 2]> = (0..n)
                .map(|_| [rng.random::<f64>() * w, rng.random::<f64>() * h])
                .collect();
            let along = |p: &[f64; 2]| (p[0] - sx) * dx + (p[1] - sy) * dy;
            pts.sort_by(|a, b| along(a).total_cmp(&along(b)));
            let x: Vec<f64> = pts.into_iter().flatten().collect();
            let path = decode(&x)?;
            let len = length_cells(&path);
            Ok(Particle {
                v: vec![0.0; 2 * n],
                best_x: x.clone(),
                best_len: len,
                x,
                path,
                len,
            })
        })
        .collect::<Result<_, PlanError>>()?;
    let mut progress = Progress::new(grid.resolution_m(), config.iterations);
    let mut global: Option<(Vec<f64>, f64)> = None;
    for k in 1..=config.iterations {
        if request.budget.is_cancelled() {
            return Err(Stopped::Cancelled.into());
        }
        if k > 1 {
            let g_best = global.as_ref().map(|(x, _)| x.clone()).unwrap_or_default();
            swarm
                .par_iter_mut()
                .enumerate()
                .try_for_each(|(i, p)| -> Result<(), PlanError> {
                    let mut rng = stream_rng(key, k, i);
                    for (d, &g) in g_best.iter().enumerate() {
                        let (r1, r2) = (rng.random::<f64>(), rng.random::<f64>());
                        let v = config.inertia * p.v[d]
                            + config.c1 * r1 * (p.best_x[d] - p.x[d])
                            + config.c2 * r2 * (g - p.x[d]);
                        p.v[d] = v.clamp(-vmax, vmax);
                        let hi = if d % 2 == 0 { w } else { h };
                        p.x[d] = (p.x[d] + p.v[d]).clamp(0.0, hi - 1e-9);
                    }
                    p.path = decode(&p.x)?;
                    p.len = length_cells(&p.path);
                    if p.len < p.best_len {
                        p.best_len = p.len;
                        p.best_x.clone_from(&p.x);
                    }
                    Ok(())
                })?;
        }
        // Sequential in particle order: the swarm's best (ties: lower index).
        for p in &swarm {
            if global.as_ref().is_none_or(|(_, l)| p.best_len < *l) {
                global = Some((p.best_x.clone(), p.best_len));
            }
        }
        let view: Vec<(&[GridCoord], Option<f64>)> = swarm
            .iter()
            .map(|p| (p.path.as_slice(), Some(p.len)))
            .collect();
        progress.record(k, &view, observer);
    }
    progress.finish()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parameters_are_set_and_checked_by_name() {
        let mut config = PsoConfig::default();
        for name in PsoConfig::PARAMETERS.names() {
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
        for known in PsoConfig::PARAMETERS.names() {
            assert!(reason.contains(known), "{reason}");
        }
        for (k, v) in [
            ("population", "0"),
            ("iterations", "0"),
            ("waypoints", "0"),
            ("inertia", "-1"),
            ("c1", "-0.5"),
            ("c2", "nan"),
            ("max-speed", "0"),
        ] {
            let Err(ParamError { name, .. }) =
                PsoConfig::default().with_overrides(&[(k.to_string(), v.to_string())])
            else {
                panic!("{k}={v}");
            };
            assert_eq!(name, k);
        }
    }
}
