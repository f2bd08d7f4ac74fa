//! Planners by name, as the command line and scenario files spell them.
//!
//! [`make_planner`] is one `match` on the name; a new planner is one more arm there and one
//! more entry in [`SEARCH_NAMES`] (a new colony preset only needs its entry in
//! [`crate::aco::PRESET_NAMES`]).

use crate::search::{AStar, Dijkstra};
use crate::{PlanError, Planner};

/// The exact searches [`make_planner`] accepts besides the colony presets.
const SEARCH_NAMES: &[&str] = &["astar", "dijkstra"];

/// The names [`make_planner`] accepts, in the order reports list them: the exact searches,
/// then the colony presets, then the colony variants the paper compares with.
pub fn planner_names() -> Vec<&'static str> {
    SEARCH_NAMES
        .iter()
        .chain(crate::aco::PRESET_NAMES)
        .chain(crate::aco::VARIANT_NAMES)
        .copied()
        .collect()
}

/// The parameter names `planner` accepts in overrides: for a colony preset or variant the keys of
/// [`crate::aco::AcoConfig::set`], for the exact searches none. An unknown planner is
/// `InvalidParameter { name: "planner", .. }` listing the known names.
pub fn parameter_names(planner: &str) -> Result<&'static [&'static str], PlanError> {
    if SEARCH_NAMES.contains(&planner) {
        Ok(&[])
    } else if is_colony(planner) {
        Ok(crate::aco::AcoConfig::PARAMETER_NAMES)
    } else {
        Err(unknown_planner(planner))
    }
}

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
    crate::aco::PRESET_NAMES.contains(&name) || crate::aco::VARIANT_NAMES.contains(&name)
}

/// The planner called `name`, with `overrides` (`(parameter, value)` pairs) applied.
///
/// An unknown name is `InvalidParameter { name: "planner", .. }` listing the known names. The
/// exact searches (`astar`, `dijkstra`) have no parameters and reject any override.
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
        preset if is_colony(preset) => {
            Ok(Box::new(crate::aco::AcoPlanner::preset(preset, overrides)?))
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
    objective: &crate::metrics::MetricsConfig,
) -> Result<Box<dyn Planner>, PlanError> {
    if is_colony(name) {
        return Ok(Box::new(crate::aco::AcoPlanner::preset_for(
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

    #[test]
    fn every_listed_name_makes_a_planner_of_that_name() {
        let objective = crate::metrics::MetricsConfig::with_energy(crate::metrics::tests::energy());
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
            for key in keys {
                let mut config = crate::aco::AcoConfig::ieaco();
                match config.set(key, "?") {
                    Err(PlanError::InvalidParameter { name: param, .. }) => {
                        assert_eq!(param, *key, "{name}: listed key `{key}` is not accepted")
                    }
                    other => panic!("{name}: `{key}=?` gave {other:?}"),
                }
            }
            let mut config = crate::aco::AcoConfig::ieaco();
            let Err(PlanError::InvalidParameter { name: param, .. }) = config.set("no-such", "1")
            else {
                panic!("an unlisted key must be rejected");
            };
            assert_eq!(param, "parameter");
        }
        assert!(parameter_names("ieaco").unwrap().contains(&"ants"));
        assert!(parameter_names("astar").unwrap().is_empty());
        assert!(parameter_names("dijkstra").unwrap().is_empty());
        assert!(parameter_names("a-star").is_err());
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
        for name in ["astar", "dijkstra"] {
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
    fn make_planner_for_hands_the_objective_to_the_colony() {
        let mut objective =
            crate::metrics::MetricsConfig::with_energy(crate::metrics::tests::energy());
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
