//! Planners by name, as the command line and scenario files spell them.
//!
//! [`make_planner`] is one `match` on the name; a new planner is one more arm there, one more
//! entry in [`SEARCH_NAMES`] or [`POPULATION_NAMES`], and its line in [`describe`] and
//! [`parameter_names`] (a new colony preset needs its entry in [`antnav_aco::PRESET_NAMES`]
//! and its line in [`describe`]).
//!
//! S-IACO, which the paper's Tables 8 and 9 compare with, is not a planner here: no public
//! description of it exists, so comparison tables list it as [`NOT_AVAILABLE`].

use antnav_evolve::{GaConfig, GaPlanner, PsoConfig, PsoPlanner};
use antnav_plan::anyangle::{LazyThetaStar, ThetaStar};
use antnav_plan::search::{AStar, Dijkstra};

pub use antnav_plan::{
    Budget, Convergence, IterationSnapshot, IterationStats, NoopObserver, PlanError, PlanObserver,
    PlanOutcome, PlanRequest, PlanStats, Planner, check_endpoints, validate_request,
};

/// The length of the shortest path of `request` (Dijkstra, exact under its diagonal rule), m;
/// `None` when no path exists or the request is invalid. The yardstick of every optimum gap.
pub fn optimum_m(request: &PlanRequest<'_>) -> Option<f64> {
    Dijkstra::new()
        .plan(request, 0, &mut NoopObserver)
        .ok()
        .map(|o| o.length_m)
}

/// Whether the planner called `name` with `overrides` ranks by the objective R (Eq. 31), and so
/// needs the caller's objective (the robot's energy constants) in [`make_planner_for`].
pub fn needs_objective(name: &str, overrides: &[(String, String)]) -> bool {
    antnav_aco::AcoPlanner::preset(name, overrides).is_ok_and(|a| a.config().objective_ranking)
}

/// The searches [`make_planner`] accepts besides the colony presets: the exact ones, then the
/// any-angle ones.
const SEARCH_NAMES: &[&str] = &["astar", "dijkstra", "theta-star", "lazy-theta-star"];

/// The population planners besides the colony: GA and PSO ([`antnav_evolve`]).
const POPULATION_NAMES: &[&str] = &["ga", "pso"];

/// Systems the paper compares with that have no public description and so no planner here;
/// a comparison table lists each as [`NOT_AVAILABLE`] (`shared/docs/comparators.md`).
pub const UNAVAILABLE_SYSTEMS: &[&str] = &["S-IACO"];

/// What a comparison table shows for a system in [`UNAVAILABLE_SYSTEMS`].
pub const NOT_AVAILABLE: &str = "not available";

/// The names [`make_planner`] accepts, in the order reports list them: the exact and
/// any-angle searches, the colony presets, the colony variants the paper compares with, then
/// GA and PSO.
pub fn planner_names() -> Vec<&'static str> {
    SEARCH_NAMES
        .iter()
        .chain(antnav_aco::PRESET_NAMES)
        .chain(antnav_aco::VARIANT_NAMES)
        .chain(POPULATION_NAMES)
        .copied()
        .collect()
}

/// A one-line description of the planner called `planner` (`None` for an unknown name).
pub fn describe(planner: &str) -> Option<&'static str> {
    Some(match planner {
        "astar" => "A*, octile heuristic: the exact 8-connected shortest path",
        "dijkstra" => "Dijkstra: the exact 8-connected shortest path, no heuristic",
        "theta-star" => {
            "Theta* (Nash et al. 2007): any-angle A*, line of sight to the parent's parent"
        }
        "lazy-theta-star" => {
            "Lazy Theta* (Nash, Koenig & Tovey 2010): Theta* testing line of sight at expansion"
        }
        "aco" => "traditional ACO (Eq. 2-5): roulette, Ant System update",
        "aco-1" => "ACO + non-uniform initial pheromone (Sec. 4.1)",
        "aco-2" => "ACO-1 + epsilon-greedy transition (Sec. 4.2)",
        "aco-3" => "ACO-2 + adaptive alpha and beta (Sec. 4.3)",
        "aco-4" => "ACO-3 + multi-objective heuristic (Sec. 4.4)",
        "ieaco" => "IEACO (Sec. 4.1-4.5): ACO-4 + dynamic rho and Q, MMAS bounds",
        "ieaco-r" => "IEACO ranking ants by the objective R of Eq. 31 (Sec. 4.6)",
        "ieaco-asrank" => {
            "IEACO with AS_rank deposit, MMAS restart, fixed delta (ours, not the paper's)"
        }
        "ieaco-ls" => "ieaco-asrank + local search on every ant's path (ours)",
        "ieaco-nav" => {
            "ieaco-ls + coarse-to-fine on large maps + fewest-turns pass (ours; the recommended colony)"
        }
        "iaco" => "IACO (Table 5): IAACO with its adaptive rules off",
        "iaaco" => {
            "IAACO (Miao et al. 2021): decaying heuristic, angle guidance, adaptive rho, q0(k)"
        }
        "maaco" => "MAACO (Wu et al. 2023): three-candidate set, piecewise q0, adaptive heuristic",
        "hga-aco" => "HGA-ACO (2021): ACO with a genetic step on each iteration's ant paths",
        "ga" => {
            "genetic algorithm over grid paths: crossover at a shared cell, re-routing mutation"
        }
        "pso" => "particle swarm over waypoints, decoded by line of sight and A* repair",
        _ => return None,
    })
}

/// The `--set` keys the planner called `planner` accepts (`&[]` for the searches).
pub fn parameter_names(planner: &str) -> Result<&'static [&'static str], PlanError> {
    match planner {
        p if SEARCH_NAMES.contains(&p) => Ok(&[]),
        p if is_colony(p) => Ok(antnav_aco::AcoConfig::all_parameter_names()),
        "ga" => Ok(GaConfig::PARAMETER_NAMES),
        "pso" => Ok(PsoConfig::PARAMETER_NAMES),
        other => Err(unknown_planner(other)),
    }
}

/// The error of an unknown planner name, listing the known ones.
fn unknown_planner(name: &str) -> PlanError {
    PlanError::InvalidParameter {
        name: "planner",
        reason: format!(
            "unknown planner `{name}` (known: {})",
            planner_names().join(", ")
        ),
    }
}

/// True for the names of colony presets and variants.
fn is_colony(name: &str) -> bool {
    antnav_aco::PRESET_NAMES.contains(&name) || antnav_aco::VARIANT_NAMES.contains(&name)
}

/// The planner called `name`, with `overrides` (`(parameter, value)` pairs) applied.
///
/// An unknown name is `InvalidParameter { name: "planner", .. }` listing the known names. The
/// searches (`astar`, `dijkstra`, `theta-star`, `lazy-theta-star`) have no parameters and
/// reject any override; the others accept the keys of [`parameter_names`].
pub fn make_planner(
    name: &str,
    overrides: &[(String, String)],
) -> Result<Box<dyn Planner>, PlanError> {
    match name {
        "astar" => {
            reject_overrides(name, overrides)?;
            Ok(Box::new(AStar::new()))
        }
        "dijkstra" => {
            reject_overrides(name, overrides)?;
            Ok(Box::new(Dijkstra::new()))
        }
        "theta-star" => {
            reject_overrides(name, overrides)?;
            Ok(Box::new(ThetaStar))
        }
        "lazy-theta-star" => {
            reject_overrides(name, overrides)?;
            Ok(Box::new(LazyThetaStar))
        }
        "ga" => Ok(Box::new(GaPlanner::new(
            GaConfig::default().with_overrides(overrides)?,
        )?)),
        "pso" => Ok(Box::new(PsoPlanner::new(
            PsoConfig::default().with_overrides(overrides)?,
        )?)),
        preset if is_colony(preset) => {
            Ok(Box::new(antnav_aco::AcoPlanner::preset(preset, overrides)?))
        }
        other => Err(unknown_planner(other)),
    }
}

/// [`make_planner`], with the colony presets' objective R (Eq. 31, used when
/// `objective-ranking` is on, as in `ieaco-r`) scored with `objective`: the robot's own energy
/// constants (calibrated by the caller), safety radius and weights. The exact searches have no
/// objective and ignore it.
pub fn make_planner_for(
    name: &str,
    overrides: &[(String, String)],
    objective: &antnav_metrics::MetricsConfig,
) -> Result<Box<dyn Planner>, PlanError> {
    if is_colony(name) {
        return Ok(Box::new(antnav_aco::AcoPlanner::preset_for(
            name, overrides, objective,
        )?));
    }
    make_planner(name, overrides)
}

/// Fails when a planner without parameters is given any override.
fn reject_overrides(planner: &str, overrides: &[(String, String)]) -> Result<(), PlanError> {
    match overrides.first() {
        None => Ok(()),
        Some((key, value)) => Err(PlanError::InvalidParameter {
            name: "override",
            reason: format!(
                "planner `{planner}` has no parameters, but `{key}={value}` was given{}",
                if overrides.len() > 1 {
                    format!(" (and {} more)", overrides.len() - 1)
                } else {
                    String::new()
                }
            ),
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Valid energy constants (any valid numbers do).
    fn energy() -> antnav_metrics::RobotEnergyConstants {
        antnav_metrics::RobotEnergyConstants {
            voltage_v: 10.0,
            translate_current_a: 0.2,
            speed_m_per_s: 0.2,
            rotate_power_w: 2.0,
            rotate_speed_rad_per_s: 1.5,
            mu1_j_per_rad: 0.0,
            mu2_j_per_turn: 0.02,
        }
    }

    #[test]
    fn every_listed_name_makes_a_planner_of_that_name() {
        let objective = antnav_metrics::MetricsConfig::with_energy(energy());
        for name in planner_names() {
            let planner = make_planner_for(name, &[], &objective).unwrap();
            assert_eq!(planner.name(), name);
        }
    }

    #[test]
    fn every_listed_parameter_is_accepted() {
        // An unknown key fails as `parameter`; a known key given a bad value fails naming the
        // key itself, so `?` tells the two apart without a valid value per key.
        for name in planner_names() {
            let keys = parameter_names(name).unwrap();
            let set = |key: &str, value: &str| match name {
                "ga" => GaConfig::default().set(key, value),
                "pso" => PsoConfig::default().set(key, value),
                _ => antnav_aco::AcoConfig::ieaco().set(key, value),
            };
            for key in keys {
                match set(key, "?") {
                    Err(PlanError::InvalidParameter { name: param, .. }) => {
                        assert_eq!(param, *key, "{name}: listed key `{key}` is not accepted")
                    }
                    other => panic!("{name}: `{key}=?` gave {other:?}"),
                }
            }
            if keys.is_empty() {
                continue;
            }
            let Err(PlanError::InvalidParameter { name: param, .. }) = set("no-such", "1") else {
                panic!("{name}: an unlisted key must be rejected");
            };
            assert_eq!(param, "parameter", "{name}");
        }
        assert!(parameter_names("ieaco").unwrap().contains(&"ants"));
        assert!(parameter_names("astar").unwrap().is_empty());
        assert!(parameter_names("dijkstra").unwrap().is_empty());
        assert!(parameter_names("a-star").is_err());
    }

    #[test]
    fn bad_colony_values_are_refused_by_name() {
        for (key, value) in [
            ("ants", "0"),
            ("iterations", "0"),
            ("rho", "1.5"),
            ("rho", "nan"),
        ] {
            let o = [(key.to_string(), value.to_string())];
            let err = make_planner("ieaco", &o)
                .err()
                .unwrap_or_else(|| panic!("{key}={value} made a planner"));
            assert!(err.to_string().contains(key), "{key}={value}: {err}");
        }
    }

    #[test]
    fn unknown_names_list_the_known_ones() {
        let Err(PlanError::InvalidParameter { name, reason }) = make_planner("a-star", &[]) else {
            panic!("an unknown planner must be rejected");
        };
        assert_eq!(name, "planner");
        assert!(reason.contains("a-star"), "{reason}");
        for known in planner_names() {
            assert!(reason.contains(known), "{reason}");
        }
    }

    #[test]
    fn exact_planners_reject_overrides() {
        let overrides = vec![
            ("alpha".to_string(), "1".to_string()),
            ("beta".to_string(), "7".to_string()),
        ];
        for name in ["astar", "dijkstra", "theta-star", "lazy-theta-star"] {
            let Err(PlanError::InvalidParameter {
                name: param,
                reason,
            }) = make_planner(name, &overrides)
            else {
                panic!("{name} must reject overrides");
            };
            assert_eq!(param, "override");
            assert!(
                reason.contains("alpha=1") && reason.contains("1 more"),
                "{reason}"
            );
        }
    }

    #[test]
    fn every_name_has_a_description_and_its_parameter_list() {
        for name in planner_names() {
            let d = describe(name).unwrap_or_else(|| panic!("{name} has no description"));
            assert!(!d.is_empty() && !d.contains('\n'), "{name}: {d:?}");
            let keys = parameter_names(name).unwrap();
            // Every listed key is accepted by the planner it is listed for (the colony variants'
            // options, whose values differ key by key, are checked in `aco::variants`) ...
            for key in keys {
                if antnav_aco::VariantConfig::PARAMETER_NAMES.contains(key) {
                    continue;
                }
                let value = match *key {
                    "heuristic" => "inverse-step",
                    "turn-angle" => "s-j-t",
                    "delta-rule" => "fixed",
                    "weight-cache" => "on-demand",
                    "dead-end" => "die",
                    "deposit" => "iteration-best",
                    "tau-min-rule" => "p-best",
                    "mmas-restart" => "branching",
                    "max-steps" => "auto",
                    "delta-at" => "current",
                    "local-search-scope" => "final",
                    "coarse" => "auto",
                    k if k.contains("rate") || k.contains("delta") || k == "rho" => "0.5",
                    k if k.starts_with("epsilon") || k == "dynamic-until" || k == "p-best" => "0.4",
                    "alpha-offset" => "1.2",
                    _ => "3",
                };
                let value = match *key {
                    "nonuniform-pheromone"
                    | "epsilon-greedy"
                    | "adaptive-exponents"
                    | "multi-objective-heuristic"
                    | "dynamic-update"
                    | "mmas"
                    | "mmas-init-max"
                    | "objective-ranking"
                    | "turn-smoothing" => "true",
                    _ => value,
                };
                let set = match name {
                    "ga" => GaConfig::default().set(key, value),
                    "pso" => PsoConfig::default().set(key, value),
                    _ => antnav_aco::AcoConfig::ieaco().set(key, value),
                };
                set.unwrap_or_else(|e| panic!("{name}: {key}={value}: {e}"));
            }
            // ... and a key outside the list is refused, naming the planner's parameters.
            match make_planner(name, &[("no-such-key".into(), "1".into())]) {
                Err(PlanError::InvalidParameter { reason, .. }) => {
                    assert!(reason.contains("no-such-key"), "{name}: {reason}");
                    for key in keys {
                        assert!(reason.contains(key), "{name}: {reason}");
                    }
                }
                _ => panic!("{name} accepted an unknown key"),
            }
        }
        assert!(describe("s-iaco").is_none());
        assert!(matches!(
            parameter_names("s-iaco"),
            Err(PlanError::InvalidParameter {
                name: "planner",
                ..
            })
        ));
        assert_eq!(UNAVAILABLE_SYSTEMS, &["S-IACO"]);
    }

    #[test]
    fn make_planner_for_hands_the_objective_to_the_colony() {
        let mut objective = antnav_metrics::MetricsConfig::with_energy(energy());
        if let Some(k) = objective.energy.as_mut() {
            k.voltage_v = -1.0;
        }
        // ieaco-r ranks ants by R, so it validates the energy constants it was given ...
        let Err(PlanError::InvalidParameter { name, .. }) =
            make_planner_for("ieaco-r", &[], &objective)
        else {
            panic!("ieaco-r must check the objective it is given");
        };
        assert_eq!(name, "voltage_v");
        // ... while presets that rank by length and the exact searches do not use it.
        assert!(make_planner_for("ieaco", &[], &objective).is_ok());
        assert!(make_planner_for("astar", &[], &objective).is_ok());
        // Overrides still apply and are checked.
        assert!(
            make_planner_for(
                "ieaco-r",
                &[("ants".into(), "0".into())],
                &Default::default()
            )
            .is_err()
        );
    }
}
