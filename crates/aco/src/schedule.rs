//! The paper's per-iteration schedules and closed-form terms, as pure functions of the
//! iteration `k` (0..=K): Eq. 7, 9, 10, 11, 13, 14, 15 and 17.
//!
//! Every formula is read as `docs/paper-notes.md` says; the reading is repeated on each
//! function. They are kept free of any engine state so that unit tests can pin their values.

/// `D` of Eq. 7: `exp(−d_iT / d_ST)` with both distances clamped to at least one cell
/// ("d ≥ 1", Sec. 4.1). It is about `e^−1` at S and `exp(−1/d_ST)` (close to 1) at T, so the
/// decay does not flatten out far from T, the reason the paper gives for bringing in `d_ST`.
pub fn distance_factor(d_it_cells: f64, d_st_cells: f64) -> f64 {
    (-(d_it_cells.max(1.0)) / d_st_cells.max(1.0)).exp()
}

/// Eq. 6: the non-uniform initial pheromone of cell i, `D · (n/8) · τ_initial`, with `n` the
/// number of free cells among the 8 neighbours of i (ignoring the diagonal rule).
pub fn initial_pheromone(
    d_it_cells: f64,
    d_st_cells: f64,
    free_neighbours: usize,
    tau_initial: f64,
) -> f64 {
    distance_factor(d_it_cells, d_st_cells) * (free_neighbours as f64 / 8.0) * tau_initial
}

/// Eq. 9, as read: `ε0(k) = peak − (k − centre·K)² / K²`, clamped to [0, 1]. With the paper's
/// `peak = 0.27` and `centre = 0.5` it is 0.02 at k = 0 and k = K and 0.27 at K/2: small early
/// (mostly greedy), larger mid-run (explore), small late (converge), as Sec. 4.2 describes.
pub fn epsilon0(k: f64, big_k: f64, peak: f64, centre: f64) -> f64 {
    let u = (k - centre * big_k) / big_k;
    (peak - u * u).clamp(0.0, 1.0)
}

/// Eq. 10, as read: `α(k) = α · (offset − e^(−k/K))` with the printed `offset = 11/10`: low
/// early (0.1 α at k = 0), rising to ≈ 0.732 α at k = K ("lower α initially", Sec. 4.3).
pub fn alpha_at(alpha: f64, offset: f64, k: f64, big_k: f64) -> f64 {
    alpha * (offset - (-k / big_k).exp())
}

/// Eq. 11, as read: `β(k) = β · e^(−k/K)`: falls from β at k = 0 to β/e at k = K.
pub fn beta_at(beta: f64, k: f64, big_k: f64) -> f64 {
    beta * (-k / big_k).exp()
}

/// Eq. 13, as read for the candidate j: `δ2(k, j) = e^((k − K)/K) · (d_ST − d_jT) / d_ST`,
/// clamped to [0, 1] (a candidate farther from T than S is gives 0). `δ1 = 1 − δ2`.
pub fn delta2_at(k: f64, big_k: f64, d_st_cells: f64, d_jt_cells: f64) -> f64 {
    delta2_from_factor(delta2_factor(k, big_k), d_st_cells, d_jt_cells)
}

/// The iteration factor `e^((k − K)/K)` of Eq. 13 (computed once per iteration).
pub fn delta2_factor(k: f64, big_k: f64) -> f64 {
    ((k - big_k) / big_k).exp()
}

/// Eq. 13 from its iteration factor `e^((k − K)/K)` (see [`delta2_at`]).
pub fn delta2_from_factor(factor: f64, d_st_cells: f64, d_jt_cells: f64) -> f64 {
    let d_st = d_st_cells.max(1.0);
    (factor * (d_st - d_jt_cells) / d_st).clamp(0.0, 1.0)
}

/// Eq. 13 in the `adaptive-exponent` reading, from the iteration factor `f = e^((k − K)/K)`:
/// `δ2 = exp(((k − K)/K) · (d_ST − d_jT)/d_ST) = f^((d_ST − d_jT)/d_ST)`, the position factor
/// clamped to [0, 1]: 1 at S, `e^((k − K)/K)` at T, rising with k.
pub fn delta2_exponent_from_factor(factor: f64, d_st_cells: f64, d_jt_cells: f64) -> f64 {
    let d_st = d_st_cells.max(1.0);
    let position = ((d_st - d_jt_cells) / d_st).clamp(0.0, 1.0);
    factor.powf(position)
}

/// Eq. 14, as printed: `ρ(k) = ρ (1 + k/K)` for `k < until·K` (the paper's `until` = 0.8),
/// else ρ. [`crate::AcoConfig::validate`] keeps `ρ (1 + until) < 1`.
pub fn rho_at(rho: f64, k: f64, big_k: f64, until: f64) -> f64 {
    if k < until * big_k {
        rho * (1.0 + k / big_k)
    } else {
        rho
    }
}

/// Eq. 15, as read: `Q(k) = Q · exp(−4k / (K · ln M))` for `k < until·K`, else Q. For
/// M = 50 it falls smoothly to ≈ 0.44 Q at 0.8 K. `M = 1` (ln M = 0) keeps Q constant.
pub fn q_at(q: f64, k: f64, big_k: f64, ants: usize, until: f64) -> f64 {
    let ln_m = (ants as f64).ln();
    if k < until * big_k && ln_m > 0.0 {
        q * (-4.0 * k / (big_k * ln_m)).exp()
    } else {
        q
    }
}

/// Eq. 17: the MMAS bounds `(τ_min, τ_max)` with `τ_max = d_ST / (2 ρ L_best)` and
/// `τ_min = τ_max / N`, N the number of free cells of the map (our choice: the paper leaves N
/// unnamed; the free-cell count makes `τ_min` shrink with the search space).
pub fn tau_bounds(
    d_st_cells: f64,
    rho: f64,
    best_length_cells: f64,
    free_cells: usize,
) -> (f64, f64) {
    let tau_max = d_st_cells / (2.0 * rho * best_length_cells);
    (tau_max / free_cells.max(1) as f64, tau_max)
}

/// τ_min of Eq. 17 by the rule of Stützle & Hoos (2000, Sec. 3.4): `τ_max (1 − p^(1/n)) /
/// ((a − 1) p^(1/n))`, with `p` the probability of rebuilding the best path once the field has
/// converged, `n` the decisions of one walk (moves of the best path) and `a` the mean number of
/// choices at a decision. `a ≤ 1` or `n = 0` gives τ_max.
pub fn tau_min_p_best(tau_max: f64, p_best: f64, decisions: usize, mean_choices: f64) -> f64 {
    if decisions == 0 || mean_choices <= 1.0 {
        return tau_max;
    }
    let root = p_best.powf(1.0 / decisions as f64);
    (tau_max * (1.0 - root) / ((mean_choices - 1.0) * root)).min(tau_max)
}

/// The turning angle θ_j of Eq. 12 in the `s-j-t` reading: the deviation of the broken line
/// S → j → T at j, `π − ∠SjT` in radians (0 on the straight S–T segment, π behind S or
/// beyond T). Points given in cells; when j coincides with S or T the angle is 0.
pub fn start_target_turn_angle(s: [f64; 2], j: [f64; 2], t: [f64; 2]) -> f64 {
    let a = [s[0] - j[0], s[1] - j[1]];
    let b = [t[0] - j[0], t[1] - j[1]];
    let (na, nb) = (a[0].hypot(a[1]), b[0].hypot(b[1]));
    if na == 0.0 || nb == 0.0 {
        return 0.0;
    }
    let cos = ((a[0] * b[0] + a[1] * b[1]) / (na * nb)).clamp(-1.0, 1.0);
    std::f64::consts::PI - cos.acos()
}

/// IAACO's heuristic decay (Miao et al. 2021): `ε(k) = exp(−2 (k/K)²)`, 1 at k = 0 and
/// e^−2 ≈ 0.135 at k = K. The engine reads it as the factor of β (see
/// [`crate::VariantConfig::heuristic_decay`]).
pub fn heuristic_decay(k: f64, big_k: f64) -> f64 {
    let u = k / big_k;
    (-2.0 * u * u).exp()
}

/// IAACO's pseudo-random proportional rule (Miao et al. 2021): `q0(k) = δ0 exp(−0.5 (k/K)²)`,
/// the probability of the greedy move.
pub fn q0_decay(k: f64, big_k: f64, delta0: f64) -> f64 {
    let u = k / big_k;
    delta0 * (-0.5 * u * u).exp()
}

/// MAACO's piecewise q0 (Wu et al. 2023): `(K − k)/K · q0_init` for k < 0.7 K, else
/// `(k − 0.7 K)/K · q0_init + q0_init / 2`, clamped to [0, 1].
pub fn q0_piecewise(k: f64, big_k: f64, q0_init: f64) -> f64 {
    let q = if k < 0.7 * big_k {
        (big_k - k) / big_k * q0_init
    } else {
        (k - 0.7 * big_k) / big_k * q0_init + q0_init / 2.0
    };
    q.clamp(0.0, 1.0)
}

/// IAACO's adaptive evaporation (Miao et al. 2021): `ρ = κ L_SG / J_best`, with L_SG the
/// straight start–goal distance and J_best the best path's index, capped at `max` (Eq. 4
/// needs ρ < 1; the cap is ours).
pub fn rho_path_index(kappa: f64, l_sg: f64, j_best: f64, max: f64) -> f64 {
    if j_best <= 0.0 {
        return max;
    }
    (kappa * l_sg / j_best).clamp(0.0, max)
}

/// MAACO's goal weight of the heuristic (Wu et al. 2023), as printed:
/// `h = w_hmax − (w_hmax − w_hmin) · exp(−k · d_jT) / d_ST`, k the iteration (1..=K), d_ST
/// clamped to at least one cell, h clamped to [w_hmin, w_hmax]; g = 1 − h. Read literally,
/// h is w_hmax within `(w_hmax − w_hmin) e^(−k d_jT) / d_ST`: the pull towards T is nearly
/// constant except next to T in the first iterations.
pub fn maaco_goal_weight(
    k: f64,
    d_jt_cells: f64,
    d_st_cells: f64,
    w_hmax: f64,
    w_hmin: f64,
) -> f64 {
    let h = w_hmax - (w_hmax - w_hmin) * (-k * d_jt_cells).exp() / d_st_cells.max(1.0);
    h.clamp(w_hmin, w_hmax)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::{E, PI, SQRT_2};

    fn close(a: f64, b: f64) {
        assert!((a - b).abs() < 1e-12, "{a} != {b}");
    }

    #[test]
    fn epsilon0_is_0_02_at_the_ends_and_0_27_mid_run() {
        close(epsilon0(0.0, 100.0, 0.27, 0.5), 0.02);
        close(epsilon0(50.0, 100.0, 0.27, 0.5), 0.27);
        close(epsilon0(100.0, 100.0, 0.27, 0.5), 0.02);
        close(epsilon0(25.0, 100.0, 0.27, 0.5), 0.27 - 0.0625);
        // Clamped at 0 when the peak is too small for the parabola.
        assert_eq!(epsilon0(0.0, 100.0, 0.1, 0.5), 0.0);
    }

    #[test]
    fn alpha_and_beta_follow_eq_10_and_11() {
        close(alpha_at(1.0, 1.1, 0.0, 100.0), 0.1);
        close(alpha_at(1.0, 1.1, 100.0, 100.0), 1.1 - 1.0 / E);
        close(
            alpha_at(2.0, 1.1, 50.0, 100.0),
            2.0 * (1.1 - (-0.5f64).exp()),
        );
        close(beta_at(7.0, 0.0, 100.0), 7.0);
        close(beta_at(7.0, 100.0, 100.0), 7.0 / E);
        close(beta_at(7.0, 50.0, 100.0), 7.0 * (-0.5f64).exp());
    }

    #[test]
    fn delta2_grows_with_k_and_towards_the_target() {
        let d_st = 19.0 * SQRT_2;
        // At T (d_jT = 0) in the last iteration δ2 = 1.
        close(delta2_at(100.0, 100.0, d_st, 0.0), 1.0);
        // At S it is 0 whatever k.
        close(delta2_at(30.0, 100.0, d_st, d_st), 0.0);
        // Half way, k = 0: e^−1 / 2.
        close(delta2_at(0.0, 100.0, d_st, d_st / 2.0), 0.5 / E);
        // Farther than S: clamped to 0.
        assert_eq!(delta2_at(50.0, 100.0, d_st, d_st + 3.0), 0.0);
    }

    #[test]
    fn delta2_in_the_exponent_reading_is_1_at_the_start_and_rises_with_k() {
        let d_st = 19.0 * SQRT_2;
        let f = |k: f64| delta2_factor(k, 100.0);
        // At S the exponent is 0 whatever k.
        close(delta2_exponent_from_factor(f(0.0), d_st, d_st), 1.0);
        // At T it is the iteration factor: e^−1 at k = 0, 1 at k = K.
        close(delta2_exponent_from_factor(f(0.0), d_st, 0.0), 1.0 / E);
        close(delta2_exponent_from_factor(f(100.0), d_st, 0.0), 1.0);
        // Half way at k = 50: exp(−0.5 · 0.5).
        close(
            delta2_exponent_from_factor(f(50.0), d_st, d_st / 2.0),
            (-0.25f64).exp(),
        );
        // Farther than S: the position factor is clamped at 0.
        close(delta2_exponent_from_factor(f(10.0), d_st, d_st + 3.0), 1.0);
    }

    #[test]
    fn rho_and_q_change_until_0_8k_then_return_to_the_base() {
        close(rho_at(0.3, 0.0, 100.0, 0.8), 0.3);
        close(rho_at(0.3, 50.0, 100.0, 0.8), 0.45);
        close(rho_at(0.3, 79.0, 100.0, 0.8), 0.3 * 1.79);
        close(rho_at(0.3, 80.0, 100.0, 0.8), 0.3);
        close(q_at(1.0, 0.0, 100.0, 50, 0.8), 1.0);
        close(q_at(1.0, 50.0, 100.0, 50, 0.8), (-2.0 / 50f64.ln()).exp());
        // ≈ 0.44 Q just before 0.8 K for M = 50 (paper-notes).
        let q79 = q_at(1.0, 79.9, 100.0, 50, 0.8);
        assert!((q79 - 0.441).abs() < 0.002, "{q79}");
        close(q_at(2.5, 80.0, 100.0, 50, 0.8), 2.5);
        close(q_at(2.5, 10.0, 100.0, 1, 0.8), 2.5);
    }

    #[test]
    fn mmas_bounds_follow_eq_17() {
        let (lo, hi) = tau_bounds(19.0 * SQRT_2, 0.3, 29.799, 300);
        close(hi, 19.0 * SQRT_2 / (0.6 * 29.799));
        close(lo, hi / 300.0);
    }

    #[test]
    fn the_p_best_rule_of_stutzle_and_hoos() {
        // n = 28 moves, a = 8 choices, p = 0.05: p^(1/n) = e^(ln 0.05 / 28).
        let root = (0.05f64.ln() / 28.0).exp();
        close(
            tau_min_p_best(1.5, 0.05, 28, 8.0),
            1.5 * (1.0 - root) / (7.0 * root),
        );
        close(tau_min_p_best(1.5, 0.05, 0, 8.0), 1.5);
        close(tau_min_p_best(1.5, 0.05, 5, 1.0), 1.5);
    }

    #[test]
    fn eq_7_values_at_the_start_and_the_target() {
        let d_st = 19.0 * SQRT_2; // cell 1 → cell 400 on 20×20
        close(distance_factor(d_st, d_st), (-1.0f64).exp());
        close(distance_factor(0.0, d_st), (-1.0 / d_st).exp());
        // A corner start with all three neighbours free.
        close(initial_pheromone(d_st, d_st, 3, 1.0), 3.0 / 8.0 / E);
        // An open cell at T.
        close(
            initial_pheromone(0.0, d_st, 8, 2.0),
            2.0 * (-1.0 / d_st).exp(),
        );
    }

    #[test]
    fn the_s_j_t_angle_is_zero_on_the_line_and_pi_behind_the_start() {
        let (s, t) = ([0.5, 19.5], [19.5, 0.5]);
        close(start_target_turn_angle(s, [10.0, 10.0], t), 0.0);
        // acos near −1 loses half the digits.
        assert!((start_target_turn_angle(s, [-0.5, 20.5], t) - PI).abs() < 1e-7);
        close(start_target_turn_angle(s, s, t), 0.0);
        // A right angle at j: S=(0,0), j=(1,0), T=(1,1) deviates by π/2.
        close(
            start_target_turn_angle([0.0, 0.0], [1.0, 0.0], [1.0, 1.0]),
            PI / 2.0,
        );
    }
    #[test]
    fn iaaco_heuristic_decay_and_q0_are_hand_computed() {
        close(heuristic_decay(0.0, 100.0), 1.0);
        close(heuristic_decay(50.0, 100.0), (-0.5f64).exp());
        close(heuristic_decay(100.0, 100.0), (-2.0f64).exp());
        close(q0_decay(0.0, 100.0, 0.15), 0.15);
        close(q0_decay(100.0, 100.0, 0.15), 0.15 * (-0.5f64).exp());
        close(q0_decay(20.0, 100.0, 0.15), 0.15 * (-0.02f64).exp());
    }

    #[test]
    fn iaaco_adaptive_rho_is_hand_computed() {
        // L_SG = 19√2 on a 20×20 corner-to-corner query, J_best = 30: 0.9 · 26.870 / 30.
        let l_sg = 19.0 * SQRT_2;
        close(rho_path_index(0.9, l_sg, 30.0, 0.9), 0.9 * l_sg / 30.0);
        // A J below κ L_SG would give ρ ≥ 0.9: capped.
        close(rho_path_index(0.9, l_sg, 20.0, 0.9), 0.9);
        close(rho_path_index(0.9, l_sg, 0.0, 0.9), 0.9);
    }

    #[test]
    fn maaco_q0_schedule_is_piecewise() {
        // q0_init = 0.5, K = 100.
        close(q0_piecewise(0.0, 100.0, 0.5), 0.5);
        close(q0_piecewise(40.0, 100.0, 0.5), 0.3);
        close(q0_piecewise(69.0, 100.0, 0.5), 0.31 * 0.5);
        // The second piece starts at q0_init / 2 and climbs to 0.3 · q0_init + q0_init / 2.
        close(q0_piecewise(70.0, 100.0, 0.5), 0.25);
        close(q0_piecewise(100.0, 100.0, 0.5), 0.4);
    }

    #[test]
    fn maaco_goal_weight_as_printed() {
        let d_st = 19.0 * SQRT_2;
        close(
            maaco_goal_weight(1.0, 2.0, d_st, 0.9, 0.2),
            0.9 - 0.7 * (-2.0f64).exp() / d_st,
        );
        // At T in iteration 1 the whole range over d_ST.
        close(
            maaco_goal_weight(1.0, 0.0, d_st, 0.9, 0.2),
            0.9 - 0.7 / d_st,
        );
        // A one-cell query: clamped at w_hmin.
        close(maaco_goal_weight(0.0, 0.0, 0.5, 0.9, 0.2), 0.2);
    }
}
