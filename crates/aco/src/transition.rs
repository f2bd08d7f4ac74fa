//! The variants' rules for an ant's next move (see [`crate::variants`] for the options and
//! their sources): IAACO's angle guidance μ^λ and obstacle exclusion ξ in the transition
//! weight, and MAACO's candidate set of the moves closest to the goal direction and its
//! adaptive heuristic. Every detail the public descriptions leave open is marked **Guessed**.

use crate::topology::Topology;
use crate::variants::VariantConfig;

/// IAACO's angle-guidance factor μ of a move whose direction makes the angle `phi_rad` with
/// the direction from the current cell to the goal: `μ = (2 + cos φ) / 3`, 1 straight at the
/// goal, 1/3 straight away from it. **Guessed**: the summary names μ only as "from the angle
/// between the move and the goal direction"; this form keeps every move possible (μ > 0), so
/// an ant is never left without a move the tabu list allows.
pub fn angle_guidance(phi_rad: f64) -> f64 {
    (2.0 + phi_rad.cos()) / 3.0
}

/// IAACO's obstacle-exclusion factor ξ of a cell whose centre is `clearance_m` from the
/// nearest occupied cell's boundary: `min(1, clearance / R_s)`, floored at 0.01.
/// **Guessed**: the form; on a unit grid with R_s = 0.5 m every free cell has at least 0.5 m,
/// so ξ = 1 everywhere and the factor changes nothing (it matters on finer grids).
pub fn obstacle_exclusion(clearance_m: f64, radius_m: f64) -> f64 {
    (clearance_m / radius_m).clamp(0.01, 1.0)
}

/// The extra score `λ ln μ + ln ξ` of every directed edge (`cell * 8 + dir`), added to
/// `α ln τ + β ln η`; 0 on edges that are not allowed. `clearance_m[j]` is the distance from
/// cell j's centre to the nearest occupied cell's boundary (used only with
/// `obstacle-exclusion`).
pub(crate) fn guide_scores(
    topo: &Topology,
    config: &VariantConfig,
    clearance_m: &[f64],
) -> Vec<f64> {
    let mut out = vec![0.0; topo.cells * 8];
    let goal = topo.coord(topo.goal);
    for i in 0..topo.cells {
        let mask = topo.allowed[i];
        if mask == 0 {
            continue;
        }
        let c = topo.coord(i as u32);
        let to_goal = [goal.x as f64 - c.x as f64, goal.y as f64 - c.y as f64];
        for d in 0..8 {
            if mask & (1 << d) == 0 {
                continue;
            }
            let j = topo.step(i as u32, d) as usize;
            let mut s = 0.0;
            if config.angle_guidance {
                let m = antnav_grid::MOVES[d];
                let phi = angle_between([m.dx as f64, m.dy as f64], to_goal);
                s += config.guidance_exponent * angle_guidance(phi).ln();
            }
            if config.obstacle_exclusion {
                s += obstacle_exclusion(clearance_m[j], config.exclusion_radius_m).ln();
            }
            out[i * 8 + d] = s;
        }
    }
    out
}

/// The angle between two vectors (rad, 0..=π); 0 when either is zero.
pub fn angle_between(a: [f64; 2], b: [f64; 2]) -> f64 {
    let (na, nb) = (a[0].hypot(a[1]), b[0].hypot(b[1]));
    if na == 0.0 || nb == 0.0 {
        return 0.0;
    }
    ((a[0] * b[0] + a[1] * b[1]) / (na * nb))
        .clamp(-1.0, 1.0)
        .acos()
}

/// For each cell, the eight directions sorted by their angle to the direction from that cell
/// to the goal (ties in the order of `MOVES`): the order MAACO's candidate set is drawn from.
pub(crate) fn goal_direction_order(topo: &Topology) -> Vec<[u8; 8]> {
    let goal = topo.coord(topo.goal);
    (0..topo.cells)
        .map(|i| {
            let c = topo.coord(i as u32);
            let to_goal = [goal.x as f64 - c.x as f64, goal.y as f64 - c.y as f64];
            direction_order(to_goal)
        })
        .collect()
}

/// The eight directions sorted by their angle to `to_goal` (stable: ties in `MOVES` order).
pub fn direction_order(to_goal: [f64; 2]) -> [u8; 8] {
    let angle = |d: usize| {
        let m = antnav_grid::MOVES[d];
        angle_between([m.dx as f64, m.dy as f64], to_goal)
    };
    let mut order: [u8; 8] = [0, 1, 2, 3, 4, 5, 6, 7];
    order.sort_by(|&a, &b| angle(a as usize).total_cmp(&angle(b as usize)));
    order
}

/// MAACO's candidate set: of the moves in `bits` (bit `dir`), the `limit` that come first in
/// `order` (closest to the goal direction). **Guessed**: the set is taken after the tabu list
/// and the diagonal rule, so a cell with an allowed move is never a dead end because of it.
#[inline]
pub fn limit_candidates(bits: u8, order: &[u8; 8], limit: usize) -> u8 {
    let mut kept = 0u8;
    let mut n = 0;
    for &d in order {
        if n == limit {
            break;
        }
        if bits & (1 << d) != 0 {
            kept |= 1 << d;
            n += 1;
        }
    }
    kept
}

/// `ln η` of MAACO's heuristic `η = 1 / (g d_Sj + h d_jT + a c_j)`, g = 1 − h.
#[inline]
pub fn maaco_ln_eta(h: f64, d_sj: f64, d_jt: f64, turn_weight: f64, turn_rad: f64) -> f64 {
    -((1.0 - h) * d_sj + h * d_jt + turn_weight * turn_rad).ln()
}

#[cfg(test)]
mod tests {
    use std::f64::consts::{FRAC_PI_4, PI};

    use super::*;

    fn close(a: f64, b: f64) {
        assert!((a - b).abs() < 1e-12, "{a} != {b}");
    }

    #[test]
    fn the_candidate_set_keeps_the_three_moves_closest_to_the_goal_direction() {
        // Goal straight east: E (0 rad), then NE and SE (π/4, NE first in MOVES order), then
        // N and S (π/2), ...
        let order = direction_order([5.0, 0.0]);
        assert_eq!(order, [0, 1, 7, 2, 6, 3, 5, 4]);
        // All eight free: E, NE, SE.
        assert_eq!(limit_candidates(0xff, &order, 3), 0b1000_0011);
        // E on the tabu list: NE, SE and N (the first of the π/2 pair).
        assert_eq!(limit_candidates(0xfe, &order, 3), 0b1000_0110);
        // Only W and SW left: both kept.
        assert_eq!(limit_candidates(0b0011_0000, &order, 3), 0b0011_0000);
        // Limit 8 keeps everything.
        assert_eq!(limit_candidates(0b0101_0101, &order, 8), 0b0101_0101);
        // Goal to the north-west at (−1, 2): NW at 18.4°, N at 26.6°, W at 63.4°.
        let order = direction_order([-1.0, 2.0]);
        assert_eq!(
            limit_candidates(0xff, &order, 3),
            (1 << 3) | (1 << 2) | (1 << 4)
        );
    }

    #[test]
    fn maaco_heuristic_is_hand_computed() {
        // h = 0.9, g = 0.1: d_Sj = 2, d_jT = 10, a = 1, a 45° turn.
        let want = -(0.1f64 * 2.0 + 0.9 * 10.0 + FRAC_PI_4).ln();
        close(maaco_ln_eta(0.9, 2.0, 10.0, 1.0, FRAC_PI_4), want);
    }

    #[test]
    fn iaaco_factors_are_hand_computed() {
        close(angle_guidance(0.0), 1.0);
        close(angle_guidance(PI), 1.0 / 3.0);
        close(angle_guidance(PI / 2.0), 2.0 / 3.0);
        close(obstacle_exclusion(0.5, 0.5), 1.0);
        close(obstacle_exclusion(0.25, 0.5), 0.5);
        close(obstacle_exclusion(0.0, 0.5), 0.01);
    }
}
