//! Global planners on occupancy grids and the paper's path metrics.
//!
//! Every planner implements [`Planner`]: it takes a [`PlanRequest`] (grid, start, goal, diagonal
//! rule, budget), a seed and an observer, and returns a [`PlanOutcome`] or a typed [`PlanError`].
//! Planners do no file IO and read no clock: the caller measures compute time.

mod request;

pub use request::{
    Budget, Convergence, IterationSnapshot, IterationStats, NoopObserver, PlanError, PlanObserver,
    PlanOutcome, PlanRequest, PlanStats, Planner, check_endpoints, validate_request,
};

pub mod aco;
pub mod anyangle;
pub mod evolve;
pub mod metrics;
pub mod postprocess;
pub mod registry;
pub mod search;
pub mod summary;

pub use anyangle::{LazyThetaStar, ThetaStar};
pub use search::{AStar, Dijkstra};
