//! The plan stage, one for `antnav plan`, `antnav run` and the suites: a query (the planning
//! grid, start, goal, diagonal rule), its check and its optimum, a planner run on it with its
//! compute time measured around it, and the path scored with the paper's metrics (Eq. 18-31)
//! and its clearance on the map it was inflated from.
//!
//! Clearance and the safety index are measured to the obstacles of the map before inflation:
//! the inflated cells are where the robot's centre may not go, not where obstacles are.

use std::sync::atomic::AtomicBool;
use std::time::Instant;

use antnav_grid::path::traced_cells;
use antnav_grid::{DiagonalRule, DistanceField, GridCoord, OccupancyGrid};
use antnav_metrics::{MetricsConfig, PathMetrics};
use antnav_planners::{
    PlanError, PlanObserver, PlanOutcome, PlanRequest, Planner, RequestError, validate_request,
};

/// Where and what to plan.
#[derive(Debug, Clone, Copy)]
pub struct PlanQuery<'a> {
    /// The grid planners search (the map inflated, or the map itself).
    pub grid: &'a OccupancyGrid,
    /// Start cell.
    pub start: GridCoord,
    /// Goal cell.
    pub goal: GridCoord,
    /// Diagonal rule of every step.
    pub diagonal: DiagonalRule,
    /// Set by the caller to stop planning.
    pub cancel: Option<&'a AtomicBool>,
}

/// One planner run on a query.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanRun {
    /// The path, or why there is none.
    pub result: Result<PlanOutcome, PlanError>,
    /// Wall time of the planner's `plan` call, s.
    pub compute_time_s: f64,
}

/// A run's path scored on the query's map.
#[derive(Debug, Clone, PartialEq)]
pub struct Scored {
    /// The paper's metrics (Eq. 18-31), with the compute time as the time term.
    pub metrics: PathMetrics,
    /// The smallest clearance of the cells the path passes through, m (infinite on a map
    /// without obstacles).
    pub clearance_m: f64,
}

/// Why inflation, and not the map, refused a query.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum InflationBlame {
    /// The start (`goal == false`) or the goal is free on the map but covered by the inflated
    /// obstacles.
    EndpointCovered {
        /// Whether it is the goal.
        goal: bool,
    },
    /// The map connects start and goal; the inflated obstacles close every way.
    PassageClosed,
}

impl<'a> PlanQuery<'a> {
    /// The planning request, with the query's cancel flag.
    pub fn request(&self) -> PlanRequest<'a> {
        let mut request =
            PlanRequest::new(self.grid, self.start, self.goal).with_diagonal(self.diagonal);
        request.budget.cancel = self.cancel;
        request
    }

    /// Checks bounds, occupancy and reachability before any planner runs.
    pub fn validate(&self) -> Result<(), PlanError> {
        validate_request(&self.request())
    }

    /// The shortest path's length under the query's rule (Dijkstra), m; `None` without a path.
    pub fn optimum_m(&self) -> Option<f64> {
        antnav_planners::optimum_m(&self.request())
    }

    /// Runs `planner` once with `seed`, its compute time measured around the call.
    pub fn plan(
        &self,
        planner: &dyn Planner,
        seed: u64,
        observer: &mut dyn PlanObserver,
    ) -> PlanRun {
        let request = self.request();
        let t0 = Instant::now();
        let result = planner.plan(&request, seed, observer);
        PlanRun {
            result,
            compute_time_s: t0.elapsed().as_secs_f64(),
        }
    }

    /// Whether inflation caused `error`: an endpoint free on `map` (the map before inflation)
    /// but covered by the inflated obstacles, or a query `map` connects (never, when the
    /// planning grid is the map).
    pub fn blame_inflation(
        &self,
        map: &OccupancyGrid,
        error: &PlanError,
    ) -> Option<InflationBlame> {
        match error {
            PlanError::Request(
                e @ (RequestError::StartOccupied { .. } | RequestError::GoalOccupied { .. }),
            ) => {
                let goal = e.is_about_goal();
                let cell = if goal { self.goal } else { self.start };
                map.is_free(cell)
                    .then_some(InflationBlame::EndpointCovered { goal })
            }
            PlanError::NoPath(_) => {
                let raw = PlanRequest::new(map, self.start, self.goal).with_diagonal(self.diagonal);
                validate_request(&raw)
                    .is_ok()
                    .then_some(InflationBlame::PassageClosed)
            }
            _ => None,
        }
    }
}

/// Scores a run's path on `map` (the map before inflation) and its distance field `distance`,
/// with `objective` (its time term the run's compute time).
pub fn score(
    outcome: &PlanOutcome,
    map: &OccupancyGrid,
    distance: &DistanceField,
    objective: &MetricsConfig,
    compute_time_s: f64,
) -> Result<Scored, PlanError> {
    let config = MetricsConfig {
        time_term_s: compute_time_s,
        ..*objective
    };
    Ok(Scored {
        metrics: PathMetrics::evaluate(&outcome.path, map, distance, &config)?,
        clearance_m: clearance_m(&outcome.path, distance),
    })
}

/// The smallest clearance along `path`, m: from the centres of the cells it passes through (an
/// any-angle path's segments included) to the nearest obstacle cell centre of the map whose
/// distance field is `distance` (infinite with no obstacle).
pub fn clearance_m(path: &[GridCoord], distance: &DistanceField) -> f64 {
    traced_cells(path)
        .into_iter()
        .map(|c| distance.distance_m(c))
        .fold(f64::INFINITY, f64::min)
}
