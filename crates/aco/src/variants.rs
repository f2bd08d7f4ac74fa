//! The distinctive rules of the colony variants the paper compares IEACO with (Tables 5–11),
//! each a named option of [`VariantConfig`] (part of [`super::AcoConfig`], set by `--set` like
//! the colony's other options, so the ablation machinery applies to them).
//!
//! - **IAACO**: Miao, Chen, Yan et al., "Path planning optimization of indoor mobile robot
//!   based on adaptive ant colony algorithm", *Computers & Industrial Engineering* 156 (2021)
//!   107230. Options `heuristic-decay` (ε(k)), `angle-guidance` (μ^λ), `obstacle-exclusion`
//!   (ξ), `q0-rule = decay` (q0(k)), `rho-rule = path-index` (ρ = κ L_SG / J_best),
//!   `best-worst` (reward/penalty), `path-index` (J = K_L L + K_S S + K_E E), `tau-floor`.
//! - **IACO** (paper Table 5): IAACO with its adaptive switches off (no ε(k) decay, fixed ρ,
//!   fixed q0), as `docs/comparators.md` reads the table.
//! - **MAACO**: Wu, Huang, Cui et al., "Modified adaptive ant colony optimization algorithm
//!   and its application for solving path planning of mobile robot", *Expert Systems with
//!   Applications* 215 (2023) 119410. Options `line-pheromone`, `candidate-limit`,
//!   `maaco-heuristic`, `q0-rule = piecewise`, `tie-break-turns`.
//! - **HGA-ACO**: "improved hybrid genetic algorithm – ant colony optimization",
//!   *Computational Intelligence and Neuroscience* 2021, article 8025730 (only its abstract is
//!   public). Option `genetic` with `crossover-rate`, `mutation-rate` and the fitness
//!   constants `fitness-a`, `fitness-b`, `fitness-big-a`, `fitness-big-b`.
//!
//! Every detail the public descriptions leave open is marked **Guessed** where it is
//! implemented. The per-iteration formulas are pure functions in [`super::schedule`].

use antnav_params::ParamError;

/// How the pseudo-random proportional rule's q0 (probability of the greedy move) is set.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Q0Rule {
    /// `off`: no pseudo-random proportional rule (the `epsilon-greedy` switch or the roulette
    /// alone). The default.
    #[default]
    Off,
    /// `fixed`: q0 = `q0` every iteration (IACO).
    Fixed,
    /// `decay`: IAACO's `q0(k) = δ0 exp(−0.5 (k/K)²)`, δ0 = `q0`
    /// ([`super::schedule::q0_decay`]).
    Decay,
    /// `piecewise`: MAACO's schedule with q0_init = `q0`
    /// ([`super::schedule::q0_piecewise`]).
    Piecewise,
}

/// How ρ is set each iteration.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum RhoRule {
    /// `fixed`: the configured `rho` (with Eq. 14 when `dynamic-update` is on). The default.
    #[default]
    Fixed,
    /// `path-index`: IAACO's adaptive evaporation `ρ = κ L_SG / J_best`
    /// ([`super::schedule::rho_path_index`]), κ = `rho-kappa`.
    PathIndex,
}

/// The variants' options. `Default` turns every rule off, so the presets of Table 2 and
/// `ieaco-asrank` are untouched by them.
#[derive(Debug, Clone, PartialEq)]
pub struct VariantConfig {
    /// `heuristic-decay`: IAACO's ε(k) = exp(−2 (k/K)²). Read as decaying the heuristic's
    /// weight, `η^(β ε(k))`. **Guessed**: the summary writes `η = ε(k) / (σ1 d_ij + σ2 d_jG)`,
    /// but a factor common to every candidate cancels out of the transition probability, so
    /// as printed it could not change a walk.
    pub heuristic_decay: bool,
    /// `angle-guidance`: IAACO's angle-guidance factor μ^λ in the transition weight.
    pub angle_guidance: bool,
    /// `guidance-exponent`: λ of μ^λ (Table 5: 7).
    pub guidance_exponent: f64,
    /// `obstacle-exclusion`: IAACO's obstacle-exclusion factor ξ in the transition weight.
    pub obstacle_exclusion: bool,
    /// `exclusion-radius`: the safety radius R_s of ξ, m (Table 5: 0.5).
    pub exclusion_radius_m: f64,
    /// `q0-rule`: the pseudo-random proportional rule (IACO fixed, IAACO decay, MAACO
    /// piecewise). Excludes `epsilon-greedy`.
    pub q0_rule: Q0Rule,
    /// `q0`: δ0 of IAACO (Table 5: 0.15), q0_init of MAACO (Table 10: 0.5), q0 of `fixed`.
    pub q0: f64,
    /// `rho-rule`: fixed or IAACO's adaptive ρ.
    pub rho_rule: RhoRule,
    /// `rho-kappa`: κ of `ρ = κ L_SG / J_best` (Table 5: 0.9).
    pub rho_kappa: f64,
    /// `best-worst`: IAACO's reward for the iteration's best path (an extra `Q/L_best` on its
    /// edges) and penalty for the worst (`−Q/L_worst`). **Guessed**: the amounts.
    pub best_worst: bool,
    /// `tau-floor`: the lower bound of every edge's τ after each update (IAACO's τ_min = 0.1;
    /// 0 is none). Applied with or without the MMAS bounds of Eq. 17 (the larger lower bound
    /// wins).
    pub tau_floor: f64,
    /// `path-index`: rank ants by IAACO's `J = K_L L + K_S S + K_E E` ([`crate::ranking::path_index`])
    /// instead of by length; ants still deposit `Q/L` under `deposit = all`.
    pub path_index: bool,
    /// `k-length`: K_L (Table 5: 0.7).
    pub k_length: f64,
    /// `k-smooth`: K_S (Table 5: 0.1).
    pub k_smooth: f64,
    /// `k-energy`: K_E (Table 5: 0.2).
    pub k_energy: f64,
    /// `line-pheromone`: MAACO's non-uniform initial pheromone
    /// `τ_i0 = d_ST / (d_Si + d_iT) · τ_initial` (the `pheromone` module); edge i → j starts at
    /// the value of j, as under Eq. 6. Excludes `nonuniform-pheromone`.
    pub line_pheromone: bool,
    /// `candidate-limit`: MAACO's candidate set, the `n` allowed moves closest to the goal
    /// direction (Wu et al.: 3); 0 keeps every allowed move ([`crate::transition::limit_candidates`]).
    pub candidate_limit: usize,
    /// `maaco-heuristic`: MAACO's adaptive heuristic
    /// `η = 1 / (g d_Sj + h d_jT + a c_j)` with h of [`super::schedule::maaco_goal_weight`],
    /// g = 1 − h and c_j the heading change of the move (rad). **Guessed**: d_Sj is the
    /// Euclidean distance from S, c_j the heading change in radians.
    pub maaco_heuristic: bool,
    /// `w-hmax`: w_hmax of h (Table 10: 0.9).
    pub w_hmax: f64,
    /// `w-hmin`: w_hmin of h (Table 10: 0.2).
    pub w_hmin: f64,
    /// `turn-cost-weight`: a, the weight of the turning cost c_j (Table 10: 1).
    pub turn_cost_weight: f64,
    /// `tie-break-turns`: MAACO's comparison of paths, by length and then by turns.
    pub tie_break_turns: bool,
    /// `genetic`: HGA-ACO's genetic operators on the iteration's ant paths ([`crate::genetic`]).
    pub genetic: bool,
    /// `crossover-rate`: Pc (Table 10: 0.8).
    pub crossover_rate: f64,
    /// `mutation-rate`: Pm (Table 10: 0.2).
    pub mutation_rate: f64,
    /// `fitness-a`: a of the fitness (Table 10: 1).
    pub fitness_a: f64,
    /// `fitness-b`: b of the fitness (Table 10: 70).
    pub fitness_b: f64,
    /// `fitness-big-a`: A of the fitness (Table 10: 100).
    pub fitness_big_a: f64,
    /// `fitness-big-b`: B of the fitness (Table 10: 100).
    pub fitness_big_b: f64,
}

impl Default for VariantConfig {
    fn default() -> Self {
        Self {
            heuristic_decay: false,
            angle_guidance: false,
            guidance_exponent: 7.0,
            obstacle_exclusion: false,
            exclusion_radius_m: 0.5,
            q0_rule: Q0Rule::Off,
            q0: 0.15,
            rho_rule: RhoRule::Fixed,
            rho_kappa: 0.9,
            best_worst: false,
            tau_floor: 0.0,
            path_index: false,
            k_length: 0.7,
            k_smooth: 0.1,
            k_energy: 0.2,
            line_pheromone: false,
            candidate_limit: 0,
            maaco_heuristic: false,
            w_hmax: 0.9,
            w_hmin: 0.2,
            turn_cost_weight: 1.0,
            tie_break_turns: false,
            genetic: false,
            crossover_rate: 0.8,
            mutation_rate: 0.2,
            fitness_a: 1.0,
            fitness_b: 70.0,
            fitness_big_a: 100.0,
            fitness_big_b: 100.0,
        }
    }
}

/// The largest ρ the `path-index` rule gives (**Guessed**: `κ L_SG / J_best` exceeds 1 when
/// J, which weighs L by K_L = 0.7, is below κ L_SG; Eq. 4 needs ρ < 1). On the 20×20
/// corner-to-corner queries of `worlds/` J is about 0.75-0.8 L, so `κ L_SG / J` is near 1 and ρ
/// is at or near this cap: the field keeps about a tenth of its pheromone each iteration.
pub const RHO_PATH_INDEX_MAX: f64 = 0.9;

impl VariantConfig {
    /// IAACO's rules with Table 5's values (see [`super::AcoConfig::preset`]).
    pub fn iaaco() -> Self {
        Self {
            heuristic_decay: true,
            angle_guidance: true,
            obstacle_exclusion: true,
            q0_rule: Q0Rule::Decay,
            q0: 0.15,
            rho_rule: RhoRule::PathIndex,
            best_worst: true,
            tau_floor: 0.1,
            path_index: true,
            ..Self::default()
        }
    }

    /// IACO: IAACO with the adaptive switches off (no ε(k), fixed q0 = δ0, fixed ρ).
    pub fn iaco() -> Self {
        Self {
            heuristic_decay: false,
            q0_rule: Q0Rule::Fixed,
            rho_rule: RhoRule::Fixed,
            ..Self::iaaco()
        }
    }

    /// MAACO's rules with Table 10's values.
    pub fn maaco() -> Self {
        Self {
            line_pheromone: true,
            candidate_limit: 3,
            maaco_heuristic: true,
            q0_rule: Q0Rule::Piecewise,
            q0: 0.5,
            tie_break_turns: true,
            ..Self::default()
        }
    }

    /// HGA-ACO's genetic step with Table 10's values.
    pub fn hga_aco() -> Self {
        Self {
            genetic: true,
            ..Self::default()
        }
    }

    /// Rejects combinations the rules cannot take, naming the option (each option's own range
    /// is checked by the colony's parameter table).
    pub fn validate(&self) -> Result<(), ParamError> {
        if self.path_index && self.k_length + self.k_smooth + self.k_energy <= 0.0 {
            return Err(invalid(
                "k-length",
                "path-index needs at least one positive weight".into(),
            ));
        }
        if self.w_hmin > self.w_hmax {
            return Err(invalid(
                "w-hmin",
                format!("{} is above w-hmax = {}", self.w_hmin, self.w_hmax),
            ));
        }
        Ok(())
    }

    /// True when the transition weight has IAACO's extra factors μ^λ or ξ.
    pub(crate) fn has_guide(&self) -> bool {
        self.angle_guidance || self.obstacle_exclusion
    }
}

fn invalid(name: &'static str, reason: String) -> ParamError {
    ParamError { name, reason }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rejected(preset: &str, overrides: &[(&str, &str)]) -> &'static str {
        let o: Vec<(String, String)> = overrides
            .iter()
            .map(|(k, v)| (k.to_string(), v.to_string()))
            .collect();
        let base = crate::config::AcoConfig::preset(preset).unwrap();
        match base.with_overrides(&o) {
            Err(ParamError { name, .. }) => name,
            other => panic!("{overrides:?} must be rejected, got {other:?}"),
        }
    }

    #[test]
    fn bad_variant_options_are_rejected_by_name() {
        let cases: &[(&str, &str)] = &[
            ("heuristic-decay", "maybe"),
            ("guidance-exponent", "-1"),
            ("exclusion-radius", "0"),
            ("q0", "1.5"),
            ("q0-rule", "sometimes"),
            ("rho-rule", "adaptive"),
            ("rho-kappa", "0"),
            ("tau-floor", "-0.1"),
            ("k-length", "-0.1"),
            ("candidate-limit", "9"),
            ("candidate-limit", "three"),
            ("w-hmax", "1.2"),
            ("turn-cost-weight", "NaN"),
            ("crossover-rate", "2"),
            ("mutation-rate", "-0.1"),
            ("fitness-a", "0"),
            ("fitness-b", "-1"),
            ("fitness-big-a", "-1"),
            ("fitness-big-b", "inf"),
            ("genetic", "2"),
            ("line-pheromone", "yes please"),
        ];
        for (key, value) in cases {
            assert_eq!(rejected("maaco", &[(key, value)]), *key, "{key}={value}");
        }
        // w_hmin above w_hmax.
        assert_eq!(rejected("maaco", &[("w-hmin", "0.95")]), "w-hmin");
        // J with every weight 0.
        assert_eq!(
            rejected(
                "iaaco",
                &[("k-length", "0"), ("k-smooth", "0"), ("k-energy", "0")]
            ),
            "k-length"
        );
        // A variant's rule together with the IEACO rule it replaces.
        assert_eq!(rejected("ieaco", &[("q0-rule", "fixed")]), "q0-rule");
        assert_eq!(
            rejected("ieaco", &[("line-pheromone", "true")]),
            "line-pheromone"
        );
        assert_eq!(
            rejected("ieaco", &[("maaco-heuristic", "true")]),
            "maaco-heuristic"
        );
        let mut r = crate::config::AcoConfig::preset("ieaco-r").unwrap();
        r.objective.energy = Some(crate::test_support::energy());
        r.validate().unwrap();
        r.variant.path_index = true;
        let Err(ParamError { name, .. }) = r.validate() else {
            panic!("path-index with objective-ranking accepted");
        };
        assert_eq!(name, "path-index");
        // An unknown key lists the variants' options too.
        let mut c = crate::config::AcoConfig::aco();
        let Err(ParamError { name, reason }) = c.set("candidates", "3") else {
            panic!("unknown key accepted");
        };
        assert_eq!(name, "parameter");
        assert!(
            reason.contains("candidate-limit") && reason.contains("ants"),
            "{reason}"
        );
    }

    #[test]
    fn every_variant_option_can_be_set() {
        let value = |name: &str| match name {
            "q0-rule" => "piecewise",
            "rho-rule" => "path-index",
            "candidate-limit" => "5",
            "heuristic-decay" | "angle-guidance" | "obstacle-exclusion" | "best-worst"
            | "path-index" | "line-pheromone" | "maaco-heuristic" | "tie-break-turns"
            | "genetic" => "true",
            "w-hmin" => "0.3",
            _ => "0.45",
        };
        let names = crate::config::AcoConfig::parameter_names();
        let first_variant = names.iter().position(|n| *n == "heuristic-decay").unwrap();
        assert_eq!(names.len() - first_variant, 29);
        for name in &names[first_variant..] {
            let mut c = crate::config::AcoConfig::aco();
            let before = c.clone();
            c.set(name, value(name)).unwrap();
            assert_ne!(c, before, "setting {name} changed nothing");
            c.validate().unwrap_or_else(|e| panic!("{name}: {e}"));
        }
    }
}
