//! Every planner of antnav by name: the one door through which scenario, cli and xtask reach
//! planners.
//!
//! [`PLANNERS`] is a table, one [`PlannerInfo`] row per name the command line and scenario files
//! accept, in the order reports list them: its one-line description, its family, whether its
//! runs depend on the seed, whether it scores the objective R (and so needs the caller's robot
//! constants), its parameter table and its constructor. `antnav planners`, the strict `--set`
//! check, the suite and the benchmarks read the table; nothing builds a planner to ask it a
//! question. A new planner is one more row.
//!
//! The planning interface (request, outcome, errors, observer) is re-exported here, so a caller
//! needs no other crate of the planning family.
//!
//! S-IACO, which the paper's Tables 8 and 9 compare with, is not a planner here: no public
//! description of it exists, so comparison tables list it as [`NOT_AVAILABLE`].

use antnav_aco::{AcoConfig, AcoPlanner};
use antnav_evolve::{GaConfig, GaPlanner, PsoConfig, PsoPlanner};
use antnav_metrics::MetricsConfig;
use antnav_params::ParamInfo;
use antnav_plan::anyangle::{LazyThetaStar, ThetaStar};
use antnav_plan::search::{AStar, Dijkstra};

pub use antnav_plan::{
    Budget, Convergence, IterationSnapshot, IterationStats, NoPath, NoopObserver, ParamError,
    PlanError, PlanObserver, PlanOutcome, PlanRequest, PlanStats, Planner, RequestError, Stopped,
    check_endpoints, validate_request,
};

/// Systems the paper compares with that have no public description and so no planner here;
/// a comparison table lists each as [`NOT_AVAILABLE`] (`docs/comparators.md`).
pub const UNAVAILABLE_SYSTEMS: &[&str] = &["S-IACO"];

/// What a comparison table shows for a system in [`UNAVAILABLE_SYSTEMS`].
pub const NOT_AVAILABLE: &str = "not available";

/// `(parameter, value)` pairs, as `--set` and scenario files give them.
pub type Overrides = [(String, String)];

/// A row's constructor: the planner of that name with the overrides, scoring R with the
/// objective where it ranks by R.
type Build = fn(&'static str, &Overrides, &MetricsConfig) -> Result<Box<dyn Planner>, PlanError>;

/// The kind of a planner.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Family {
    /// Exact shortest paths on the 8-connected grid (A*, Dijkstra): no parameters, no seed.
    Exact,
    /// Any-angle searches (Theta*, Lazy Theta*): vertices only, no parameters, no seed.
    AnyAngle,
    /// A preset of the colony engine (`antnav-aco`).
    Colony,
    /// A population planner over grid paths (`antnav-evolve`: GA, PSO).
    Population,
}

/// One row of the registry.
pub struct PlannerInfo {
    /// The name `--planner` and scenario files use.
    pub name: &'static str,
    /// One line: what it is, with its source.
    pub description: &'static str,
    /// Its kind.
    pub family: Family,
    /// Whether runs depend on the seed (the exact and any-angle searches do not).
    pub seeded: bool,
    /// Whether it ranks by the objective R (Eq. 31) as its preset stands, and so needs the
    /// caller's objective (the robot's calibrated energy constants); see also
    /// [`PlannerInfo::uses_objective`].
    pub needs_objective: bool,
    parameters: fn(&'static str) -> Vec<ParamInfo>,
    uses_objective: fn(&'static str, &Overrides) -> Result<bool, PlanError>,
    build: Build,
}

impl std::fmt::Debug for PlannerInfo {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("PlannerInfo")
            .field("name", &self.name)
            .field("family", &self.family)
            .field("seeded", &self.seeded)
            .field("needs_objective", &self.needs_objective)
            .finish_non_exhaustive()
    }
}

impl PlannerInfo {
    /// Its parameters with their types, its preset's values and their doc lines (empty for
    /// the searches).
    pub fn parameters(&self) -> Vec<ParamInfo> {
        (self.parameters)(self.name)
    }

    /// The names `--set` accepts for it, in table order.
    pub fn parameter_names(&self) -> Vec<&'static str> {
        self.parameters().into_iter().map(|p| p.name).collect()
    }

    /// Whether, with `overrides` applied, it ranks by the objective R (`objective-ranking`),
    /// and so needs the caller's objective. Reads the configuration; builds no planner.
    pub fn uses_objective(&self, overrides: &Overrides) -> Result<bool, PlanError> {
        (self.uses_objective)(self.name, overrides)
    }

    /// The planner with `overrides` applied; presets that rank by R score it with
    /// `objective` (the robot's energy constants, safety radius and weights; the others ignore
    /// it). Bad overrides are [`PlanError::Parameter`] naming the key.
    pub fn build(
        &self,
        overrides: &Overrides,
        objective: &MetricsConfig,
    ) -> Result<Box<dyn Planner>, PlanError> {
        (self.build)(self.name, overrides, objective)
    }
}

const fn search(
    name: &'static str,
    family: Family,
    description: &'static str,
    build: Build,
) -> PlannerInfo {
    PlannerInfo {
        name,
        description,
        family,
        seeded: false,
        needs_objective: false,
        parameters: |_| Vec::new(),
        uses_objective: |_, _| Ok(false),
        build,
    }
}

const fn colony(
    name: &'static str,
    needs_objective: bool,
    description: &'static str,
) -> PlannerInfo {
    PlannerInfo {
        name,
        description,
        family: Family::Colony,
        seeded: true,
        needs_objective,
        parameters: |name| {
            colony_config(name).map_or_else(|_| Vec::new(), |c| antnav_aco::PARAMETERS.list(&c))
        },
        uses_objective: |name, overrides| {
            let mut config = colony_config(name)?;
            antnav_aco::PARAMETERS.apply(&mut config, overrides)?;
            Ok(config.objective_ranking)
        },
        build: |name, overrides, objective| {
            Ok(Box::new(AcoPlanner::preset_for(
                name, overrides, objective,
            )?))
        },
    }
}

fn colony_config(name: &str) -> Result<AcoConfig, PlanError> {
    AcoConfig::preset(name).ok_or_else(|| unknown_planner(name))
}

/// Every planner, in the order reports list them: the exact and any-angle searches, the
/// colony presets (the paper's Table 2 ladder, then ours), the colony variants the paper
/// compares with, then GA and PSO.
pub static PLANNERS: &[PlannerInfo] = &[
    search(
        "astar",
        Family::Exact,
        "A*, octile heuristic: the exact 8-connected shortest path",
        |name, o, _| {
            reject_overrides(name, o)?;
            Ok(Box::new(AStar::new()))
        },
    ),
    search(
        "dijkstra",
        Family::Exact,
        "Dijkstra: the exact 8-connected shortest path, no heuristic",
        |name, o, _| {
            reject_overrides(name, o)?;
            Ok(Box::new(Dijkstra::new()))
        },
    ),
    search(
        "theta-star",
        Family::AnyAngle,
        "Theta* (Nash et al. 2007): any-angle A*, line of sight to the parent's parent",
        |name, o, _| {
            reject_overrides(name, o)?;
            Ok(Box::new(ThetaStar))
        },
    ),
    search(
        "lazy-theta-star",
        Family::AnyAngle,
        "Lazy Theta* (Nash, Koenig & Tovey 2010): Theta* testing line of sight at expansion",
        |name, o, _| {
            reject_overrides(name, o)?;
            Ok(Box::new(LazyThetaStar))
        },
    ),
    colony(
        "aco",
        false,
        "traditional ACO (Eq. 2-5): roulette, Ant System update",
    ),
    colony(
        "aco-1",
        false,
        "ACO + non-uniform initial pheromone (Sec. 4.1)",
    ),
    colony(
        "aco-2",
        false,
        "ACO-1 + epsilon-greedy transition (Sec. 4.2)",
    ),
    colony("aco-3", false, "ACO-2 + adaptive alpha and beta (Sec. 4.3)"),
    colony(
        "aco-4",
        false,
        "ACO-3 + multi-objective heuristic (Sec. 4.4)",
    ),
    colony(
        "ieaco",
        false,
        "IEACO (Sec. 4.1-4.5): ACO-4 + dynamic rho and Q, MMAS bounds",
    ),
    colony(
        "ieaco-r",
        true,
        "IEACO ranking ants by the objective R of Eq. 31 (Sec. 4.6)",
    ),
    colony(
        "ieaco-asrank",
        false,
        "IEACO with AS_rank deposit, MMAS restart, fixed delta (ours, not the paper's)",
    ),
    colony(
        "ieaco-ls",
        false,
        "ieaco-asrank + local search on every ant's path (ours)",
    ),
    colony(
        "ieaco-nav",
        false,
        "ieaco-ls + coarse-to-fine on large maps + fewest-turns pass (ours; the recommended colony)",
    ),
    colony(
        "iaco",
        false,
        "IACO (Table 5): IAACO with its adaptive rules off",
    ),
    colony(
        "iaaco",
        false,
        "IAACO (Miao et al. 2021): decaying heuristic, angle guidance, adaptive rho, q0(k)",
    ),
    colony(
        "maaco",
        false,
        "MAACO (Wu et al. 2023): three-candidate set, piecewise q0, adaptive heuristic",
    ),
    colony(
        "hga-aco",
        false,
        "HGA-ACO (2021): ACO with a genetic step on each iteration's ant paths",
    ),
    PlannerInfo {
        name: "ga",
        description: "genetic algorithm over grid paths: crossover at a shared cell, re-routing mutation",
        family: Family::Population,
        seeded: true,
        needs_objective: false,
        parameters: |_| GaConfig::PARAMETERS.list(&GaConfig::default()),
        uses_objective: |_, _| Ok(false),
        build: |_, o, _| {
            Ok(Box::new(GaPlanner::new(
                GaConfig::default().with_overrides(o)?,
            )?))
        },
    },
    PlannerInfo {
        name: "pso",
        description: "particle swarm over waypoints, decoded by line of sight and A* repair",
        family: Family::Population,
        seeded: true,
        needs_objective: false,
        parameters: |_| PsoConfig::PARAMETERS.list(&PsoConfig::default()),
        uses_objective: |_, _| Ok(false),
        build: |_, o, _| {
            Ok(Box::new(PsoPlanner::new(
                PsoConfig::default().with_overrides(o)?,
            )?))
        },
    },
];

/// The row of the planner called `name`; an unknown name is [`PlanError::Parameter`] named
/// `planner`, listing the known names.
pub fn planner(name: &str) -> Result<&'static PlannerInfo, PlanError> {
    PLANNERS
        .iter()
        .find(|p| p.name == name)
        .ok_or_else(|| unknown_planner(name))
}

/// Every planner name, in the order of [`PLANNERS`].
pub fn planner_names() -> Vec<&'static str> {
    PLANNERS.iter().map(|p| p.name).collect()
}

/// The one-line description of the planner called `planner` (`None` for an unknown name).
pub fn describe(planner: &str) -> Option<&'static str> {
    self::planner(planner).ok().map(|p| p.description)
}

/// The `--set` keys the planner called `planner` accepts (empty for the searches).
pub fn parameter_names(planner: &str) -> Result<Vec<&'static str>, PlanError> {
    Ok(self::planner(planner)?.parameter_names())
}

/// The planner called `name` with `overrides` applied and no objective: presets that rank by
/// R (`ieaco-r`) then fail, naming the energy constants they miss ([`make_planner_for`] gives
/// them one).
pub fn make_planner(name: &str, overrides: &Overrides) -> Result<Box<dyn Planner>, PlanError> {
    make_planner_for(name, overrides, &MetricsConfig::default())
}

/// The planner called `name` with `overrides` applied, presets that rank by R scoring it with
/// `objective` (the robot's own energy constants, calibrated by the caller, its safety radius
/// and weights).
pub fn make_planner_for(
    name: &str,
    overrides: &Overrides,
    objective: &MetricsConfig,
) -> Result<Box<dyn Planner>, PlanError> {
    planner(name)?.build(overrides, objective)
}

/// The length of the shortest path of `request` (Dijkstra, exact under its diagonal rule), m;
/// `None` when no path exists or the request is invalid. The yardstick of every optimum gap.
pub fn optimum_m(request: &PlanRequest<'_>) -> Option<f64> {
    Dijkstra::new()
        .plan(request, 0, &mut NoopObserver)
        .ok()
        .map(|o| o.length_m)
}

/// The error of an unknown planner name, listing the known ones.
fn unknown_planner(name: &str) -> PlanError {
    let hint = did_you_mean(name)
        .map(|n| format!("did you mean `{n}`? "))
        .unwrap_or_default();
    ParamError::new(
        "planner",
        format!(
            "unknown planner `{name}`: {hint}(known: {})",
            planner_names().join(", ")
        ),
    )
    .into()
}

/// The registry name closest to `name` when it is close enough to be a typo (Jaro-Winkler
/// similarity above 0.8, as clap's suggestions), ignoring case, `_` for `-` and `*` for
/// `-star`.
pub fn did_you_mean(name: &str) -> Option<&'static str> {
    let normal = name
        .trim()
        .to_ascii_lowercase()
        .replace('_', "-")
        .replace('*', "-star");
    planner_names()
        .into_iter()
        .map(|n| (strsim::jaro_winkler(&normal, n), n))
        .filter(|(score, _)| *score > 0.8)
        .max_by(|a, b| a.0.total_cmp(&b.0))
        .map(|(_, n)| n)
}

/// Fails when a planner without parameters is given any override.
fn reject_overrides(planner: &str, overrides: &Overrides) -> Result<(), PlanError> {
    match overrides.first() {
        None => Ok(()),
        Some((key, value)) => Err(ParamError::new(
            "override",
            format!(
                "planner `{planner}` has no parameters, but `{key}={value}` was given{}",
                if overrides.len() > 1 {
                    format!(" (and {} more)", overrides.len() - 1)
                } else {
                    String::new()
                }
            ),
        )
        .into()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mistyped_planner_names_get_a_suggestion() {
        for (typed, meant) in [
            ("a-star", "astar"),
            ("A*", "astar"),
            ("ieaco_nav", "ieaco-nav"),
            ("ieacco-nav", "ieaco-nav"),
            ("theta*", "theta-star"),
            ("dijkstr", "dijkstra"),
        ] {
            assert_eq!(did_you_mean(typed), Some(meant), "{typed}");
        }
        assert_eq!(did_you_mean("rrt-connect"), None);
        let e = planner("ieaco_nav")
            .err()
            .map(|e| e.to_string())
            .unwrap_or_default();
        assert!(e.contains("did you mean `ieaco-nav`?"), "{e}");
    }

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

    fn objective() -> MetricsConfig {
        MetricsConfig::with_energy(energy())
    }

    fn kv(key: &str, value: &str) -> Vec<(String, String)> {
        vec![(key.to_string(), value.to_string())]
    }

    #[test]
    fn every_row_makes_a_planner_of_its_name() {
        assert_eq!(PLANNERS.len(), 20);
        for row in PLANNERS {
            let planner = row.build(&[], &objective()).unwrap();
            assert_eq!(planner.name(), row.name);
            assert!(!row.description.is_empty() && !row.description.contains('\n'));
        }
        let mut names = planner_names();
        names.sort_unstable();
        names.dedup();
        assert_eq!(names.len(), PLANNERS.len(), "names are unique");
    }

    #[test]
    fn the_rows_say_what_each_planner_is() {
        for row in PLANNERS {
            let searches = matches!(row.family, Family::Exact | Family::AnyAngle);
            // Only the searches are unseeded, and only they have no parameters.
            assert_eq!(row.seeded, !searches, "{}", row.name);
            assert_eq!(row.parameters().is_empty(), searches, "{}", row.name);
            // `needs_objective` is what the preset's configuration says.
            if row.family == Family::Colony {
                let ranks = AcoConfig::preset(row.name).unwrap().objective_ranking;
                assert_eq!(row.needs_objective, ranks, "{}", row.name);
            } else {
                assert!(!row.needs_objective, "{}", row.name);
            }
            assert_eq!(row.uses_objective(&[]).unwrap(), row.needs_objective);
        }
        assert_eq!(
            PLANNERS
                .iter()
                .filter(|r| r.needs_objective)
                .map(|r| r.name)
                .collect::<Vec<_>>(),
            ["ieaco-r"]
        );
        // An override can make a colony rank by R, or stop it.
        let on = kv("objective-ranking", "true");
        assert!(planner("ieaco").unwrap().uses_objective(&on).unwrap());
        let off = kv("objective-ranking", "off");
        assert!(!planner("ieaco-r").unwrap().uses_objective(&off).unwrap());
        assert!(
            planner("ieaco")
                .unwrap()
                .uses_objective(&kv("ants", "x"))
                .is_err()
        );
    }

    /// Every listed parameter takes its own listed value back, leaving the planner's
    /// configuration as it was: the table parses what it prints.
    #[test]
    fn every_listed_value_parses_back_to_itself() {
        for row in PLANNERS {
            for p in row.parameters() {
                let o = kv(p.name, &p.value);
                match row.family {
                    Family::Colony => {
                        let mut base = AcoConfig::preset(row.name).unwrap();
                        base.objective.energy = Some(energy());
                        let again = base.clone().with_overrides(&o);
                        assert_eq!(
                            again.as_ref(),
                            Ok(&base),
                            "{} {}={}",
                            row.name,
                            p.name,
                            p.value
                        );
                    }
                    _ if row.name == "ga" => {
                        let again = GaConfig::default().with_overrides(&o).unwrap();
                        assert_eq!(again, GaConfig::default(), "{}={}", p.name, p.value);
                    }
                    _ => {
                        let again = PsoConfig::default().with_overrides(&o).unwrap();
                        assert_eq!(again, PsoConfig::default(), "{}={}", p.name, p.value);
                    }
                }
                assert!(
                    !p.doc.is_empty() && !p.kind.is_empty(),
                    "{} {}",
                    row.name,
                    p.name
                );
            }
        }
    }

    #[test]
    fn unknown_keys_are_refused_naming_the_planners_keys() {
        for row in PLANNERS.iter().filter(|r| r.seeded) {
            let keys = row.parameter_names();
            match row.build(&kv("no-such-key", "1"), &objective()) {
                Err(PlanError::Parameter(ParamError { name, reason })) => {
                    assert_eq!(name, "parameter", "{}", row.name);
                    assert!(reason.contains("no-such-key"), "{}: {reason}", row.name);
                    for key in &keys {
                        assert!(reason.contains(key), "{}: {reason}", row.name);
                    }
                }
                _ => panic!("{} accepted an unknown key", row.name),
            }
            // A known key with a bad value is refused under its own name.
            for key in keys {
                match row.build(&kv(key, "?"), &objective()) {
                    Err(PlanError::Parameter(ParamError { name, .. })) => {
                        assert_eq!(name, key, "{}: `{key}=?`", row.name)
                    }
                    _ => panic!("{}: `{key}=?` was accepted", row.name),
                }
            }
        }
    }

    #[test]
    fn bad_colony_values_are_refused_by_name() {
        for (key, value) in [
            ("ants", "0"),
            ("iterations", "0"),
            ("rho", "1.5"),
            ("rho", "nan"),
        ] {
            let err = make_planner("ieaco", &kv(key, value))
                .err()
                .unwrap_or_else(|| panic!("{key}={value} made a planner"));
            assert!(err.to_string().contains(key), "{key}={value}: {err}");
            assert!(err.is_bad_input());
        }
    }

    #[test]
    fn unknown_names_list_the_known_ones() {
        let Err(PlanError::Parameter(ParamError { name, reason })) = make_planner("a-star", &[])
        else {
            panic!("an unknown planner must be rejected");
        };
        assert_eq!(name, "planner");
        assert!(reason.contains("a-star"), "{reason}");
        for known in planner_names() {
            assert!(reason.contains(known), "{reason}");
        }
        assert!(describe("s-iaco").is_none());
        assert!(parameter_names("s-iaco").is_err());
        assert_eq!(UNAVAILABLE_SYSTEMS, &["S-IACO"]);
    }

    #[test]
    fn searches_reject_overrides() {
        let overrides = vec![
            ("alpha".to_string(), "1".to_string()),
            ("beta".to_string(), "7".to_string()),
        ];
        for row in PLANNERS.iter().filter(|r| !r.seeded) {
            let Err(PlanError::Parameter(ParamError {
                name: param,
                reason,
            })) = row.build(&overrides, &objective())
            else {
                panic!("{} must reject overrides", row.name);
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
        let mut bad = objective();
        if let Some(k) = bad.energy.as_mut() {
            k.voltage_v = -1.0;
        }
        // ieaco-r ranks ants by R, so it validates the energy constants it was given ...
        let Err(PlanError::Parameter(ParamError { name, .. })) =
            make_planner_for("ieaco-r", &[], &bad)
        else {
            panic!("ieaco-r must check the objective it is given");
        };
        assert_eq!(name, "voltage_v");
        // ... and without one it says what it misses, while presets that rank by length and
        // the exact searches do not use it.
        assert!(make_planner("ieaco-r", &[]).is_err());
        assert!(make_planner_for("ieaco", &[], &bad).is_ok());
        assert!(make_planner_for("astar", &[], &bad).is_ok());
        // Overrides still apply and are checked.
        assert!(make_planner_for("ieaco-r", &kv("ants", "0"), &objective()).is_err());
    }
}
