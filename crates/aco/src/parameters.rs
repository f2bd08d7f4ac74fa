//! The colony's parameters, declared once: every `--set` key of the colony presets and the
//! variants, the field it sets, its type and range, and a one-line doc with the equation it
//! feeds. [`AcoConfig::set`](crate::AcoConfig::set) parses through this table,
//! [`AcoConfig::validate`](crate::AcoConfig::validate) checks its ranges, and listings read it.
//! The values are the configuration's: a preset's are its defaults.

use antnav_params::{Choice, Param, ParamError, Range, Table};

use crate::config::{
    AcoConfig, BaseHeuristic, DeadEnd, DeltaAt, DeltaRule, DepositRule, LocalSearchScope,
    MmasRestart, TauMinRule, TurnAngle, WeightCache,
};
use crate::variants::{Q0Rule, RhoRule};

/// Every parameter of the colony, the Table 2 strategies and our options first, then the
/// variants' rules.
pub static PARAMETERS: Table<AcoConfig> = Table {
    owner: "ACO",
    params: &[
        Param::count(
            "ants",
            1,
            |c| &mut c.ants,
            "M, ants released per iteration (Eq. 2-5); paper 50",
        ),
        Param::count(
            "iterations",
            1,
            |c| &mut c.iterations,
            "K, the number of iterations; paper 100",
        ),
        Param::real(
            "alpha",
            Range::NonNegative,
            |c| &mut c.alpha,
            "α, the pheromone exponent (Eq. 2, 8; base of Eq. 10); paper 1",
        ),
        Param::real(
            "beta",
            Range::NonNegative,
            |c| &mut c.beta,
            "β, the heuristic exponent (Eq. 2, 8; base of Eq. 11); paper 7",
        ),
        Param::real(
            "rho",
            Range::OpenUnit,
            |c| &mut c.rho,
            "ρ, evaporation (Eq. 4; base of Eq. 14); Table 3's 1 read as the classic 0.3",
        ),
        Param::real(
            "q",
            Range::Positive,
            |c| &mut c.q,
            "Q, pheromone intensity (Eq. 5; base of Eq. 15); paper 1",
        ),
        Param::real(
            "tau-initial",
            Range::Positive,
            |c| &mut c.tau_initial,
            "τ_initial, the initial pheromone (uniform, or the factor of Eq. 6)",
        ),
        Param::choice(
            "heuristic",
            |c| &mut c.heuristic,
            "Eq. 3's heuristic when the multi-objective heuristic is off",
        ),
        Param::flag(
            "nonuniform-pheromone",
            |c| &mut c.nonuniform_pheromone,
            "Sec. 4.1: initial pheromone by Eq. 6-7",
        ),
        Param::flag(
            "epsilon-greedy",
            |c| &mut c.epsilon_greedy,
            "Sec. 4.2: the ε-greedy transition of Eq. 8 with ε0 of Eq. 9",
        ),
        Param::real(
            "epsilon-peak",
            Range::Unit,
            |c| &mut c.epsilon_peak,
            "the 0.27 of Eq. 9 (ε0 at its peak)",
        ),
        Param::real(
            "epsilon-centre",
            Range::Unit,
            |c| &mut c.epsilon_centre,
            "where Eq. 9 peaks, as a fraction of K",
        ),
        Param::flag(
            "adaptive-exponents",
            |c| &mut c.adaptive_exponents,
            "Sec. 4.3: α(k) and β(k) of Eq. 10-11",
        ),
        Param::real(
            "alpha-offset",
            Range::AtLeast(1.0),
            |c| &mut c.alpha_offset,
            "the 11/10 of Eq. 10, α(k) = α (offset − e^(−k/K))",
        ),
        Param::flag(
            "multi-objective-heuristic",
            |c| &mut c.multi_objective_heuristic,
            "Sec. 4.4: the heuristic of Eq. 12-13",
        ),
        Param::choice(
            "turn-angle",
            |c| &mut c.turn_angle,
            "the reading of θ_j in Eq. 12",
        ),
        Param::choice(
            "delta-rule",
            |c| &mut c.delta_rule,
            "Eq. 13's adaptive δ1, δ2 (three readings) or fixed ones",
        ),
        Param::real(
            "delta1",
            Range::Unit,
            |c| &mut c.delta1,
            "δ1 under the fixed rule (Table 5: 0.1); δ1 + δ2 = 1",
        ),
        Param::real(
            "delta2",
            Range::Unit,
            |c| &mut c.delta2,
            "δ2 under the fixed rule (Table 5: 0.9)",
        ),
        Param::choice(
            "delta-at",
            |c| &mut c.delta_at,
            "where Eq. 13 measures the distance to T: at the candidate j or at i",
        ),
        Param::real(
            "angle-weight",
            Range::NonNegative,
            |c| &mut c.angle_weight,
            "the coefficient of θ_j in Eq. 12 (rad); paper 1",
        ),
        Param::flag(
            "dynamic-update",
            |c| &mut c.dynamic_update,
            "Sec. 4.5: ρ(k) and Q(k) of Eq. 14-15",
        ),
        Param::real(
            "dynamic-until",
            Range::Unit,
            |c| &mut c.dynamic_until,
            "the 0.8 of Eq. 14-15, as a fraction of K",
        ),
        Param::flag(
            "mmas",
            |c| &mut c.mmas,
            "Sec. 4.5: the MMAS bounds of Eq. 16-17 after every update",
        ),
        Param::choice(
            "deposit",
            |c| &mut c.deposit,
            "which ants deposit (Eq. 4-5: all)",
        ),
        Param::count(
            "rank-width",
            1,
            |c| &mut c.rank_width,
            "w of the rank deposit (Bullnheimer et al. 1999: 6)",
        ),
        Param::real_or_auto(
            "elitist-weight",
            Range::NonNegative,
            |c| &mut c.elitist_weight,
            "e of the elitist deposit; auto: the moves of the best path",
        ),
        Param::choice(
            "tau-min-rule",
            |c| &mut c.tau_min_rule,
            "the N of τ_min = τ_max / N (Eq. 17)",
        ),
        Param::real(
            "p-best",
            Range::OpenUnit,
            |c| &mut c.p_best,
            "p of the p-best τ_min rule (Stützle & Hoos 2000: 0.05)",
        ),
        Param::choice(
            "mmas-restart",
            |c| &mut c.mmas_restart,
            "reinitialise the field on stagnation (MMAS)",
        ),
        Param::flag(
            "mmas-init-max",
            |c| &mut c.mmas_init_max,
            "with MMAS, start the field at τ_max (Stützle & Hoos 2000)",
        ),
        Param::flag(
            "objective-ranking",
            |c| &mut c.objective_ranking,
            "Sec. 4.6: rank ants by R of Eq. 31 and deposit Q/R",
        ),
        Param::real(
            "h-length",
            Range::NonNegative,
            |c| &mut c.objective.weights.h_length,
            "h_L of R (Eq. 31; Table 5's K_L = 0.7)",
        ),
        Param::real(
            "h-safety",
            Range::NonNegative,
            |c| &mut c.objective.weights.h_safety,
            "h_S of R (Eq. 31; Table 5's K_S = 0.1)",
        ),
        Param::real(
            "h-energy",
            Range::NonNegative,
            |c| &mut c.objective.weights.h_energy,
            "h_E of R (Eq. 31; Table 5's K_E = 0.2)",
        ),
        Param::real(
            "safety-radius",
            Range::NonNegative,
            |c| &mut c.objective.safety.safety_radius_m,
            "R_s of the safety index (Eq. 20-23), m",
        ),
        Param::count_or_auto(
            "max-steps",
            1,
            |c| &mut c.max_steps,
            "the step cap of one ant; auto: twice the free cells",
        ),
        Param::choice(
            "weight-cache",
            |c| &mut c.weight_cache,
            "how transition weights are evaluated (speed only)",
        ),
        Param::choice(
            "dead-end",
            |c| &mut c.dead_end,
            "what an ant does at a dead end",
        ),
        Param::count(
            "local-search-window",
            0,
            |c| &mut c.local_search_window,
            "moves per window of the exact local search on ant paths; 0 off (ours)",
        ),
        Param::choice(
            "local-search-scope",
            |c| &mut c.local_search_scope,
            "which paths the local search shortens",
        ),
        Param::switch(
            "coarse",
            "off",
            "auto",
            |c| &mut c.coarse.enabled,
            "the coarse-to-fine colony above coarse-max-cells cells (ours)",
        ),
        Param::count(
            "coarse-max-cells",
            1,
            |c| &mut c.coarse.max_cells,
            "the map size above which coarse acts, and the largest lattice",
        ),
        Param::flag(
            "turn-smoothing",
            |c| &mut c.turn_smoothing,
            "the fewest-turns pass on the returned path, never longer (ours)",
        ),
        Param::count(
            "turn-band-cells",
            0,
            |c| &mut c.turn_band_cells,
            "the band of turn-smoothing, cells",
        ),
        Param::count(
            "stall-iterations",
            0,
            |c| &mut c.stall_iterations,
            "stop after this many iterations without a better path; 0 off",
        ),
        Param::flag(
            "heuristic-decay",
            |c| &mut c.variant.heuristic_decay,
            "IAACO's ε(k) = exp(−2 (k/K)²) on the heuristic's weight",
        ),
        Param::flag(
            "angle-guidance",
            |c| &mut c.variant.angle_guidance,
            "IAACO's angle-guidance factor μ^λ",
        ),
        Param::real(
            "guidance-exponent",
            Range::NonNegative,
            |c| &mut c.variant.guidance_exponent,
            "λ of μ^λ (Table 5: 7)",
        ),
        Param::flag(
            "obstacle-exclusion",
            |c| &mut c.variant.obstacle_exclusion,
            "IAACO's obstacle-exclusion factor ξ",
        ),
        Param::real(
            "exclusion-radius",
            Range::Positive,
            |c| &mut c.variant.exclusion_radius_m,
            "R_s of ξ, m (Table 5: 0.5)",
        ),
        Param::choice(
            "q0-rule",
            |c| &mut c.variant.q0_rule,
            "the pseudo-random proportional rule (IACO fixed, IAACO decay, MAACO piecewise)",
        ),
        Param::real(
            "q0",
            Range::Unit,
            |c| &mut c.variant.q0,
            "δ0 of IAACO (0.15), q0_init of MAACO (0.5), q0 of fixed",
        ),
        Param::choice(
            "rho-rule",
            |c| &mut c.variant.rho_rule,
            "fixed ρ or IAACO's ρ = κ L_SG / J_best",
        ),
        Param::real(
            "rho-kappa",
            Range::Positive,
            |c| &mut c.variant.rho_kappa,
            "κ of IAACO's ρ (Table 5: 0.9)",
        ),
        Param::flag(
            "best-worst",
            |c| &mut c.variant.best_worst,
            "IAACO's reward of the best and penalty of the worst path",
        ),
        Param::real(
            "tau-floor",
            Range::NonNegative,
            |c| &mut c.variant.tau_floor,
            "lower bound of every τ after each update (IAACO: 0.1); 0 none",
        ),
        Param::flag(
            "path-index",
            |c| &mut c.variant.path_index,
            "rank ants by IAACO's J = K_L L + K_S S + K_E E",
        ),
        Param::real(
            "k-length",
            Range::NonNegative,
            |c| &mut c.variant.k_length,
            "K_L of J (Table 5: 0.7)",
        ),
        Param::real(
            "k-smooth",
            Range::NonNegative,
            |c| &mut c.variant.k_smooth,
            "K_S of J (Table 5: 0.1)",
        ),
        Param::real(
            "k-energy",
            Range::NonNegative,
            |c| &mut c.variant.k_energy,
            "K_E of J (Table 5: 0.2)",
        ),
        Param::flag(
            "line-pheromone",
            |c| &mut c.variant.line_pheromone,
            "MAACO's initial pheromone along the S-T line",
        ),
        Param::count_in(
            "candidate-limit",
            0,
            8,
            |c| &mut c.variant.candidate_limit,
            "MAACO's candidate set: the n moves closest to the goal direction; 0 all",
        ),
        Param::flag(
            "maaco-heuristic",
            |c| &mut c.variant.maaco_heuristic,
            "MAACO's adaptive heuristic with turning cost",
        ),
        Param::real(
            "w-hmax",
            Range::Unit,
            |c| &mut c.variant.w_hmax,
            "w_hmax of MAACO's h (Table 10: 0.9)",
        ),
        Param::real(
            "w-hmin",
            Range::Unit,
            |c| &mut c.variant.w_hmin,
            "w_hmin of MAACO's h (Table 10: 0.2)",
        ),
        Param::real(
            "turn-cost-weight",
            Range::NonNegative,
            |c| &mut c.variant.turn_cost_weight,
            "a, the weight of MAACO's turning cost (Table 10: 1)",
        ),
        Param::flag(
            "tie-break-turns",
            |c| &mut c.variant.tie_break_turns,
            "MAACO's comparison of paths: length, then turns",
        ),
        Param::flag(
            "genetic",
            |c| &mut c.variant.genetic,
            "HGA-ACO's genetic step on each iteration's ant paths",
        ),
        Param::real(
            "crossover-rate",
            Range::Unit,
            |c| &mut c.variant.crossover_rate,
            "Pc (Table 10: 0.8)",
        ),
        Param::real(
            "mutation-rate",
            Range::Unit,
            |c| &mut c.variant.mutation_rate,
            "Pm (Table 10: 0.2)",
        ),
        Param::real(
            "fitness-a",
            Range::Positive,
            |c| &mut c.variant.fitness_a,
            "a of HGA-ACO's fitness (Table 10: 1)",
        ),
        Param::real(
            "fitness-b",
            Range::Positive,
            |c| &mut c.variant.fitness_b,
            "b of HGA-ACO's fitness (Table 10: 70)",
        ),
        Param::real(
            "fitness-big-a",
            Range::NonNegative,
            |c| &mut c.variant.fitness_big_a,
            "A of HGA-ACO's fitness (Table 10: 100)",
        ),
        Param::real(
            "fitness-big-b",
            Range::NonNegative,
            |c| &mut c.variant.fitness_big_b,
            "B of HGA-ACO's fitness (Table 10: 100)",
        ),
    ],
};

/// Setting, checking and listing the colony's parameters, all through [`PARAMETERS`].
impl AcoConfig {
    /// Every parameter name [`AcoConfig::set`] accepts, the variants' options last (the rows
    /// of [`PARAMETERS`]).
    pub fn parameter_names() -> Vec<&'static str> {
        PARAMETERS.names()
    }

    /// Sets the parameter `key` (as the CLI spells it) from text, through [`PARAMETERS`]; an
    /// unknown key lists the known ones.
    pub fn set(&mut self, key: &str, value: &str) -> Result<(), ParamError> {
        PARAMETERS.set(self, key, value)
    }

    /// This configuration with every `(key, value)` applied in order, then validated.
    pub fn with_overrides(mut self, overrides: &[(String, String)]) -> Result<Self, ParamError> {
        PARAMETERS.apply(&mut self, overrides)?;
        self.validate()?;
        Ok(self)
    }

    /// Rejects parameters the equations cannot take, naming the parameter as the CLI spells
    /// it: M = 0, K = 0, ρ outside (0, 1) (and ρ(k) of Eq. 14 reaching 1), negative or
    /// non-finite α, β, weights, Q ≤ 0, τ_initial ≤ 0, δ1 + δ2 ≠ 1, NaN anywhere.
    pub fn validate(&self) -> Result<(), ParamError> {
        PARAMETERS.check(self)?;
        if (self.delta1 + self.delta2 - 1.0).abs() > 1e-9 {
            return Err(invalid(
                "delta2",
                format!(
                    "delta1 + delta2 = {} + {} must be 1 (Eq. 12)",
                    self.delta1, self.delta2
                ),
            ));
        }
        if self.dynamic_update {
            // ρ(k) of Eq. 14 peaks just below ρ (1 + until).
            let peak = self.rho * (1.0 + self.dynamic_until);
            if peak >= 1.0 {
                return Err(invalid(
                    "rho",
                    format!(
                        "with dynamic-update, ρ(k) = ρ (1 + k/K) reaches {peak} ≥ 1 before {}K (Eq. 14)",
                        self.dynamic_until
                    ),
                ));
            }
        }
        if self.objective_ranking {
            let w = &self.objective.weights;
            if w.h_length + w.h_safety + w.h_energy <= 0.0 {
                return Err(invalid(
                    "h-length",
                    "objective-ranking needs at least one positive weight".into(),
                ));
            }
            self.objective.energy_constants()?;
            self.objective.safety.validate()?;
        }
        self.variant.validate()?;
        self.validate_variant_combinations()
    }

    /// Rejects combinations of a variant's rule with the IEACO rule it replaces.
    fn validate_variant_combinations(&self) -> Result<(), ParamError> {
        let v = &self.variant;
        if v.q0_rule != super::variants::Q0Rule::Off && self.epsilon_greedy {
            return Err(invalid(
                "q0-rule",
                "a q0 rule replaces the ε-greedy rule of Eq. 8; turn epsilon-greedy off".into(),
            ));
        }
        if v.line_pheromone && self.nonuniform_pheromone {
            return Err(invalid(
                "line-pheromone",
                "MAACO's initial pheromone replaces Eq. 6; turn nonuniform-pheromone off".into(),
            ));
        }
        if v.maaco_heuristic && self.multi_objective_heuristic {
            return Err(invalid(
                "maaco-heuristic",
                "MAACO's heuristic replaces Eq. 12; turn multi-objective-heuristic off".into(),
            ));
        }
        if v.path_index && self.objective_ranking {
            return Err(invalid(
                "path-index",
                "ants are ranked by J or by R (objective-ranking), not both".into(),
            ));
        }
        Ok(())
    }
}

fn invalid(name: &'static str, reason: String) -> ParamError {
    ParamError { name, reason }
}

impl Choice for BaseHeuristic {
    const NAMES: &'static [(&'static str, Self)] = &[
        ("inverse-step", Self::InverseStep),
        ("inverse-goal-distance", Self::InverseGoalDistance),
    ];
}

impl Choice for TurnAngle {
    const NAMES: &'static [(&'static str, Self)] = &[
        ("s-j-t", Self::StartTarget),
        ("heading-change", Self::HeadingChange),
    ];
}

impl Choice for DeltaRule {
    const NAMES: &'static [(&'static str, Self)] = &[
        ("adaptive", Self::Adaptive),
        ("adaptive-exponent", Self::AdaptiveExponent),
        ("adaptive-iteration", Self::AdaptiveIteration),
        ("fixed", Self::Fixed),
    ];
}

impl Choice for DeltaAt {
    const NAMES: &'static [(&'static str, Self)] =
        &[("candidate", Self::Candidate), ("current", Self::Current)];
}

impl Choice for DepositRule {
    const NAMES: &'static [(&'static str, Self)] = &[
        ("all", Self::All),
        ("iteration-best", Self::IterationBest),
        ("best-so-far", Self::BestSoFar),
        ("rank", Self::Rank),
        ("elitist", Self::Elitist),
        ("mmas-schedule", Self::MmasSchedule),
    ];
}

impl Choice for TauMinRule {
    const NAMES: &'static [(&'static str, Self)] =
        &[("free-cells", Self::FreeCells), ("p-best", Self::PBest)];
}

impl Choice for MmasRestart {
    const NAMES: &'static [(&'static str, Self)] =
        &[("off", Self::Off), ("branching", Self::Branching)];
}

impl Choice for WeightCache {
    const NAMES: &'static [(&'static str, Self)] = &[
        ("auto", Self::Auto),
        ("table", Self::Table),
        ("on-demand", Self::OnDemand),
    ];
}

impl Choice for DeadEnd {
    const NAMES: &'static [(&'static str, Self)] =
        &[("backtrack", Self::Backtrack), ("die", Self::Die)];
}

impl Choice for LocalSearchScope {
    const NAMES: &'static [(&'static str, Self)] = &[
        ("ants", Self::Ants),
        ("final", Self::Final),
        ("iteration-best", Self::IterationBest),
    ];
}

impl Choice for Q0Rule {
    const NAMES: &'static [(&'static str, Self)] = &[
        ("off", Self::Off),
        ("fixed", Self::Fixed),
        ("decay", Self::Decay),
        ("piecewise", Self::Piecewise),
    ];
}

impl Choice for RhoRule {
    const NAMES: &'static [(&'static str, Self)] =
        &[("fixed", Self::Fixed), ("path-index", Self::PathIndex)];
}
