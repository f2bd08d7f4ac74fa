//! Pheromone on directed edges (`cell * 8 + dir`), stored as `ln τ`.
//!
//! The logarithm makes evaporation (Eq. 4's `(1 − ρ) τ`) one addition per edge, the MMAS clamp
//! (Eq. 16) a comparison, and the transition weight `τ^α` one `exp(α ln τ)`; only the edges that
//! received a deposit this iteration pay a `ln`/`exp` pair.

use super::schedule::initial_pheromone;
use super::topology::Topology;

/// The pheromone field of one plan.
#[derive(Debug, Clone)]
pub(crate) struct PheromoneField {
    ln_tau: Vec<f64>,
    /// The initial field, kept only for the MMAS reinitialisation (see
    /// [`PheromoneField::keep_initial`]).
    initial: Option<Vec<f64>>,
    delta: Vec<f64>,
    touched: Vec<u32>,
    /// `ln τ + ln(1 − ρ)` of the touched edges during [`PheromoneField::update`] (a reused
    /// buffer).
    evaporated: Vec<f64>,
}

impl PheromoneField {
    /// Initial pheromone: uniform `τ_initial`, or Eq. 6–7 when `nonuniform`, where edge
    /// i → j starts at the node value of j. Edges that are not allowed hold `ln 0 = −∞`.
    pub fn new(topo: &Topology, tau_initial: f64, nonuniform: bool) -> Self {
        let mut ln_tau = vec![f64::NEG_INFINITY; topo.cells * 8];
        for i in 0..topo.cells {
            let mask = topo.allowed[i];
            for d in 0..8 {
                if mask & (1 << d) == 0 {
                    continue;
                }
                let j = topo.step(i as u32, d) as usize;
                let tau = if nonuniform {
                    initial_pheromone(
                        topo.d_goal[j],
                        topo.d_st,
                        topo.free_neighbours[j] as usize,
                        tau_initial,
                    )
                } else {
                    tau_initial
                };
                ln_tau[i * 8 + d] = tau.ln();
            }
        }
        Self {
            delta: vec![0.0; ln_tau.len()],
            initial: None,
            ln_tau,
            touched: Vec::new(),
            evaporated: Vec::new(),
        }
    }

    /// Initial pheromone from a value per node: edge i → j starts at `node_tau[j]` (MAACO's
    /// line pheromone, see [`line_pheromone`]). Edges that are not allowed
    /// hold `ln 0 = −∞`.
    pub fn from_node_values(topo: &Topology, node_tau: &[f64]) -> Self {
        let mut ln_tau = vec![f64::NEG_INFINITY; topo.cells * 8];
        for i in 0..topo.cells {
            let mask = topo.allowed[i];
            for d in 0..8 {
                if mask & (1 << d) != 0 {
                    let j = topo.step(i as u32, d) as usize;
                    ln_tau[i * 8 + d] = node_tau[j].ln();
                }
            }
        }
        Self {
            delta: vec![0.0; ln_tau.len()],
            initial: None,
            ln_tau,
            touched: Vec::new(),
            evaporated: Vec::new(),
        }
    }

    /// Keeps a copy of the field as it is now, for [`PheromoneField::reset`] (a copy as large
    /// as the field, so only plans that may reset it pay for it).
    pub fn keep_initial(&mut self) {
        self.initial = Some(self.ln_tau.clone());
    }

    /// Puts every edge back to the values kept by [`PheromoneField::keep_initial`] (MMAS
    /// reinitialisation on stagnation); without them, nothing changes.
    pub fn reset(&mut self) {
        if let Some(initial) = &self.initial {
            self.ln_tau.copy_from_slice(initial);
        }
    }

    /// Multiplies every edge by `factor` (> 0), the initial values included.
    pub fn scale(&mut self, factor: f64) {
        let ln = factor.ln();
        for x in self
            .ln_tau
            .iter_mut()
            .chain(self.initial.iter_mut().flatten())
        {
            *x += ln;
        }
    }

    /// The mean λ-branching factor over `cells` (Gambardella & Dorigo 1995): per cell, the
    /// number of allowed edges whose τ is at least `τ_min,i + λ (τ_max,i − τ_min,i)`, with the
    /// extremes taken over that cell's allowed edges. 0 for no cells.
    pub fn branching_factor(&self, topo: &Topology, cells: &[u32], lambda: f64) -> f64 {
        if cells.is_empty() {
            return 0.0;
        }
        let mut total = 0usize;
        for &c in cells {
            let c = c as usize;
            // The clamp of Eq. 16 lifts edges that are not allowed to τ_min: skip them.
            let allowed = (0..8)
                .filter(|d| topo.allowed[c] & (1 << d) != 0)
                .map(|d| self.ln_tau[c * 8 + d].exp());
            let (lo, hi) = allowed
                .clone()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), t| {
                    (lo.min(t), hi.max(t))
                });
            let cut = lo + lambda * (hi - lo);
            total += allowed.filter(|&t| t >= cut).count();
        }
        total as f64 / cells.len() as f64
    }

    /// `ln τ` of every edge (`cell * 8 + dir`).
    #[inline]
    pub fn ln_tau(&self) -> &[f64] {
        &self.ln_tau
    }

    /// Writes `α ln τ` of every edge into `out` (the transition's per-iteration table: the
    /// products the score of Eq. 2 and 8 would otherwise compute per candidate).
    pub fn alpha_ln_tau_into(&self, alpha: f64, out: &mut Vec<f64>) {
        out.clear();
        out.extend(self.ln_tau.iter().map(|&x| alpha * x));
    }

    /// `τ` of edge `e`.
    #[cfg(test)]
    pub fn tau(&self, e: usize) -> f64 {
        self.ln_tau[e].exp()
    }

    /// Adds `amount` to the pending deposit `Δτ` of edge `e` (Eq. 4–5). A negative amount (a
    /// penalty) can take τ to 0 at most, never below; a floor or the MMAS clamp then lifts it.
    pub fn deposit(&mut self, e: usize, amount: f64) {
        if self.delta[e] == 0.0 && amount != 0.0 {
            self.touched.push(e as u32);
        }
        self.delta[e] += amount;
    }

    /// Eq. 4: `τ ← (1 − ρ) τ + Δτ` on every edge with the pending deposits, then, with
    /// `bounds = Some((τ_min, τ_max))`, the MMAS clamp of Eq. 16.
    ///
    /// One pass over the field evaporates and clamps; the edges with a deposit (few) are
    /// redone from their evaporated value afterwards, in the order the deposits arrived, and
    /// clamped again, which gives every edge the value of evaporate-deposit-clamp bit for bit.
    pub fn update(&mut self, rho: f64, bounds: Option<(f64, f64)>) {
        let keep = (1.0 - rho).ln();
        self.evaporated.clear();
        self.evaporated
            .extend(self.touched.iter().map(|&e| self.ln_tau[e as usize] + keep));
        let (lo, hi) = bounds.map_or((f64::NEG_INFINITY, f64::INFINITY), |(lo, hi)| {
            (lo.ln(), hi.ln())
        });
        if bounds.is_some() {
            for x in &mut self.ln_tau {
                *x = (*x + keep).clamp(lo, hi);
            }
        } else {
            for x in &mut self.ln_tau {
                *x += keep;
            }
        }
        for (&e, &x) in self.touched.iter().zip(&self.evaporated) {
            self.ln_tau[e as usize] = x;
        }
        for &e in &self.touched {
            let e = e as usize;
            // `max` keeps a penalty from taking τ below 0; for τ + Δτ > 0 it changes nothing.
            self.ln_tau[e] = (self.ln_tau[e].exp() + self.delta[e])
                .max(f64::MIN_POSITIVE)
                .ln();
            self.delta[e] = 0.0;
        }
        if bounds.is_some() {
            for &e in &self.touched {
                let x = &mut self.ln_tau[e as usize];
                *x = x.clamp(lo, hi);
            }
        }
        self.touched.clear();
    }

    /// Pheromone per cell for observers: the largest τ on an allowed edge entering the cell
    /// (0 for a cell no edge enters).
    pub fn per_cell(&self, topo: &Topology) -> Vec<f64> {
        let mut best = vec![f64::NEG_INFINITY; topo.cells];
        for i in 0..topo.cells {
            let mask = topo.allowed[i];
            for d in 0..8 {
                if mask & (1 << d) != 0 {
                    let j = topo.step(i as u32, d) as usize;
                    best[j] = best[j].max(self.ln_tau[i * 8 + d]);
                }
            }
        }
        best.into_iter().map(f64::exp).collect()
    }
}

/// MAACO's initial pheromone of a cell, `τ_i0 = d_ST / (d_Si + d_iT) · t0` (1 on the straight
/// segment S–T, smaller away from it). A cell at S and T at once gets `t0`.
pub(crate) fn line_pheromone(d_si: f64, d_it: f64, d_st: f64, t0: f64) -> f64 {
    let sum = d_si + d_it;
    if sum <= 0.0 { t0 } else { d_st / sum * t0 }
}

/// The node values of [`line_pheromone`] for every cell, distances between cell centres in
/// cells.
pub(crate) fn line_pheromone_nodes(topo: &Topology, t0: f64) -> Vec<f64> {
    let s = topo.coord(topo.start);
    (0..topo.cells)
        .map(|i| {
            let c = topo.coord(i as u32);
            let d_si = (c.x as f64 - s.x as f64).hypot(c.y as f64 - s.y as f64);
            line_pheromone(d_si, topo.d_goal[i], topo.d_st, t0)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use antnav_grid::{DiagonalRule, GridCoord, OccupancyGrid};

    /// An open 3×3 grid from (0,0) to (2,2), no corner cutting.
    fn open_3x3() -> Topology {
        let g = OccupancyGrid::new(3, 3, 1.0).unwrap();
        Topology::new(
            &g,
            GridCoord::new(0, 0),
            GridCoord::new(2, 2),
            DiagonalRule::NoCornerCutting,
        )
    }

    #[test]
    fn evaporation_deposit_and_clamp_follow_eq_4_and_16() {
        let topo = open_3x3();
        let mut f = PheromoneField::new(&topo, 2.0, false);
        let (e0, e1) = (0, 1); // (0,0)→E, (0,0)→NE
        assert!((f.tau(e0) - 2.0).abs() < 1e-12);
        f.deposit(e0, 0.5);
        f.deposit(e0, 0.25);
        f.update(0.3, None);
        assert!((f.tau(e0) - (0.7 * 2.0 + 0.75)).abs() < 1e-12);
        assert!((f.tau(e1) - 1.4).abs() < 1e-12);
        f.update(0.5, Some((0.1, 1.0)));
        assert!((f.tau(e0) - 1.0).abs() < 1e-12);
        assert!((f.tau(e1) - 0.7).abs() < 1e-12);
        // Edges leaving the grid are not allowed and stay unused; (0,0)→W is index 4.
        assert!(topo.allowed[0] & (1 << 4) == 0);
        let cells = f.per_cell(&topo);
        // (1,0) is entered from (0,0) by e0 (clamped to 1.0) and from others at ≤ 1.0.
        assert!((cells[1] - 1.0).abs() < 1e-12);
    }

    #[test]
    fn branching_factor_counts_strong_edges_and_reset_restores_the_start() {
        let topo = open_3x3();
        let mut f = PheromoneField::new(&topo, 1.0, false);
        f.keep_initial();
        // (0,0) has 3 allowed edges (E, NE, N), all equal: all three count.
        assert!((f.branching_factor(&topo, &[0], 0.05) - 3.0).abs() < 1e-12);
        f.deposit(1, 5.0);
        f.update(0.5, Some((0.01, 2.0)));
        // NE is at τ_max = 2, the others at 0.5: cut 0.5 + 0.05 · 1.5 leaves one edge.
        assert!((f.branching_factor(&topo, &[0], 0.05) - 1.0).abs() < 1e-12);
        assert_eq!(f.branching_factor(&topo, &[], 0.05), 0.0);
        f.scale(3.0);
        assert!((f.tau(1) - 6.0).abs() < 1e-12);
        f.reset();
        assert!((f.tau(0) - 3.0).abs() < 1e-12);
        assert!((f.tau(1) - 3.0).abs() < 1e-12);
    }

    #[test]
    fn nonuniform_edges_start_at_the_value_of_their_target_node() {
        let g = OccupancyGrid::new(4, 4, 1.0).unwrap();
        let topo = Topology::new(
            &g,
            GridCoord::new(0, 3),
            GridCoord::new(3, 0),
            DiagonalRule::NoCornerCutting,
        );
        let f = PheromoneField::new(&topo, 1.0, true);
        // Edge (2,0) → E enters the goal (3,0), a corner with 3 free neighbours: D = e^(−1/d_ST).
        let e = 2 * 8;
        let expect = (-1.0 / topo.d_st).exp() * 3.0 / 8.0;
        assert!((f.tau(e) - expect).abs() < 1e-12);
    }

    #[test]
    fn maaco_pheromone_is_one_on_the_line_and_smaller_off_it() {
        close_to(line_pheromone(3.0, 2.0, 5.0, 1.0), 1.0);
        // A cell at (0, 4) with S = (0, 0), T = (3, 0): d_Si = 4, d_iT = 5, d_ST = 3.
        close_to(line_pheromone(4.0, 5.0, 3.0, 2.0), 2.0 * 3.0 / 9.0);
        close_to(line_pheromone(0.0, 0.0, 0.0, 0.7), 0.7);
    }

    fn close_to(a: f64, b: f64) {
        assert!((a - b).abs() < 1e-12, "{a} != {b}");
    }
}
