//! The planning interface of antnav and its exact planners.
//!
//! Every planner implements [`Planner`]: it takes a [`PlanRequest`] (grid, start, goal, diagonal
//! rule, budget), a seed and an observer, and returns a [`PlanOutcome`] or a typed [`PlanError`].
//! Planners do no file IO and read no clock: the caller measures compute time. This crate holds
//! the interface, the statistics every iterative planner reports ([`stats`]), the exact
//! searches A* and Dijkstra ([`search`]) and the any-angle Theta* and Lazy Theta*
//! ([`anyangle`]); the colony, GA and PSO live in crates of their own, and `antnav-planners`
//! names them all.

mod request;

pub use request::{
    Budget, Convergence, IterationSnapshot, IterationStats, NoPath, NoopObserver, ParamError,
    PlanError, PlanObserver, PlanOutcome, PlanRequest, PlanStats, Planner, RequestError, Stopped,
    check_endpoints, validate_request,
};

pub mod anyangle;
pub mod search;
pub mod stats;

pub use anyangle::{LazyThetaStar, ThetaStar};
pub use search::{AStar, Dijkstra};
