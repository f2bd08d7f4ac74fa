//! The ant-colony engine: IEACO (Li, Wei & Wu, Sensors 2025, 25(5), 1326) with its six
//! strategies of Sec. 4.1–4.6 as independent switches, classic ACO (Eq. 2–5) and the paper's
//! ablations as named presets of one [`AcoConfig`].
//!
//! - [`config`]: parameters with the paper's defaults and equation numbers, presets, overrides
//!   by name, validation.
//! - [`schedule`]: the per-iteration formulas (Eq. 7, 9–11, 13–15, 17) as pure functions.
//! - `ant`: one ant's walk (roulette of Eq. 2, ε-greedy of Eq. 8, heuristics of Eq. 3 and
//!   12, tabu list, backtracking, step cap).
//! - `pheromone`: the field on directed edges (Eq. 4–7, 16).
//! - `local_search`: exact shortening of ant paths within a small window (the ACO + local
//!   search hybrid, `local-search-window`).
//! - `turns`: the fewest-turns pass on the returned path (`turn-smoothing`), never longer.
//! - `engine`: the colony loop, parallel over ants with one RNG stream per (seed,
//!   iteration, ant).
//! - `coarse`: the coarse-to-fine colony of the `coarse` option (the colony on a lattice of
//!   blocks, then an exact search in a corridor of its route; off by default).
//! - [`variants`]: the options of IAACO, IACO, MAACO and HGA-ACO, the variants the paper
//!   compares with (presets [`VARIANT_NAMES`]), their sources and every guessed detail; their
//!   rules by concern: [`transition`] (IAACO's angle guidance and obstacle exclusion, MAACO's
//!   candidate set and heuristic), [`ranking`] (IAACO's path index), `pheromone` (MAACO's
//!   initial field along the start-target line) and [`genetic`] (HGA-ACO's genetic step).
//! - `parameters`: every `--set` key, declared once ([`PARAMETERS`]).
//!
//! Equation readings follow `docs/paper-notes.md`; where it marks a reading as a choice,
//! the choice is an option of [`AcoConfig`] with a documented default.

pub mod config;
pub mod genetic;
pub mod ranking;
pub mod schedule;
pub mod transition;
pub mod variants;

mod ant;
mod coarse;
mod engine;
mod local_search;
mod parameters;
mod pheromone;
mod planner;
#[cfg(test)]
mod test_support;
mod topology;
mod turns;

pub use coarse::MAX_CORRIDOR_RADIUS_BLOCKS;
pub use config::{
    AcoConfig, BaseHeuristic, CoarseConfig, DeadEnd, DeltaAt, DeltaRule, DepositRule,
    LocalSearchScope, MmasRestart, PRESET_NAMES, TauMinRule, TurnAngle, VARIANT_NAMES, WeightCache,
};
pub use parameters::PARAMETERS;
pub use planner::AcoPlanner;
pub use variants::{Q0Rule, RhoRule, VariantConfig};
