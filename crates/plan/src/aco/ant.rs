//! One ant's walk: transition weights (Eq. 2, 3, 8, 12), the roulette and ε-greedy moves, the
//! tabu list, backtracking out of dead ends and the step cap.
//!
//! **Walk.** The ant starts at S with S on its tabu list. At each cell it looks at the allowed
//! moves (diagonal rule) to cells not on its tabu list. If T is among them it steps onto T:
//! the limit of Eq. 3 (`1/d_jT`) and Eq. 12 (`d_jT = 0`) at j = T, which the classic code
//! writes as a large constant. Otherwise it picks a move by Eq. 8 (argmax with probability
//! `1 − ε0`, else the roulette of Eq. 2), or by the roulette alone. With no move left the cell
//! is a dead end: the ant steps back to the previous cell of its path and the dead cell stays on
//! its tabu list, so it is never entered again by this ant (with `dead-end = die` the ant fails there instead). Every move and every step back
//! counts towards the step cap; an ant that reaches the cap, or backs out of S, fails. A path
//! built this way never repeats a cell.
//!
//! **Weights.** A move's weight `τ^α η^β` is handled as its logarithm, the score
//! `α ln τ + β ln η`: the argmax of Eq. 8 compares scores, and the roulette of Eq. 2 draws with
//! weights `exp(score − max score)` (the same probabilities; no underflow). `ln η` is memoised
//! per (cell, variant) on small maps (per iteration when it depends on k), computed at each step
//! on large ones.
//!
//! **Randomness.** Each ant draws from its own stream (see `engine`), one 32-bit word for ε and
//! one for the roulette, so its walk does not depend on other ants or on threads.

use std::sync::atomic::{AtomicU64, Ordering};

use rand::Rng;
use rand::rngs::ChaCha8Rng;

use super::config::{BaseHeuristic, DeadEnd, DeltaRule, TurnAngle};
use super::pheromone::PheromoneField;
use super::schedule::delta2_from_factor;
use super::topology::{Topology, is_diagonal, turn_class};

/// The heuristic of this plan (Eq. 3 or Eq. 12–13).
#[derive(Debug, Clone, Copy)]
pub(crate) enum EtaModel {
    /// Eq. 3 as printed: `1/d_ij`.
    InverseStep,
    /// Eq. 3 as the classic code: `1/d_jT`.
    InverseGoal,
    /// Eq. 12: `1 / (δ1 d_ij + δ2 d_jT + w θ_j)`.
    MultiObjective {
        /// θ reading.
        turn: TurnAngle,
        /// δ rule.
        delta: DeltaRule,
        /// Fixed δ1 (δ rule `fixed`).
        delta1: f64,
        /// Fixed δ2 (δ rule `fixed`).
        delta2: f64,
        /// Coefficient of θ.
        angle_weight: f64,
    },
}

impl EtaModel {
    /// The variant index of every move `dir` after every previous move: row 0 for the first
    /// move, row `p + 1` after a move in `p`.
    fn variant_table(&self) -> [[u8; 8]; 9] {
        let mut t = [[0u8; 8]; 9];
        for (row, r) in t.iter_mut().enumerate() {
            let previous = row.checked_sub(1);
            for (dir, v) in r.iter_mut().enumerate() {
                *v = self.variant(dir, previous) as u8;
            }
        }
        t
    }

    /// Whether `ln η` changes with the iteration k (Eq. 13's adaptive δ): if not, a memo of it
    /// can be kept for the whole plan instead of being cleared every iteration.
    pub fn depends_on_iteration(&self) -> bool {
        matches!(
            self,
            EtaModel::MultiObjective { delta, .. } if *delta != DeltaRule::Fixed
        )
    }

    /// The model for a base heuristic.
    pub fn base(h: BaseHeuristic) -> Self {
        match h {
            BaseHeuristic::InverseStep => EtaModel::InverseStep,
            BaseHeuristic::InverseGoalDistance => EtaModel::InverseGoal,
        }
    }

    /// The variant index of a move in `dir` after a move in `previous`.
    #[inline]
    fn variant(&self, dir: usize, previous: Option<usize>) -> usize {
        match self {
            EtaModel::InverseGoal => 0,
            EtaModel::InverseStep
            | EtaModel::MultiObjective {
                turn: TurnAngle::StartTarget,
                ..
            } => dir & 1,
            EtaModel::MultiObjective {
                turn: TurnAngle::HeadingChange,
                ..
            } => (dir & 1) + 2 * previous.map_or(0, |p| turn_class(p, dir)),
        }
    }
}

/// Everything an ant needs to weigh its moves in iteration k.
#[derive(Debug)]
pub(crate) struct Transition<'a> {
    topo: &'a Topology,
    field: &'a PheromoneField,
    /// α(k).
    alpha: f64,
    /// β(k).
    beta: f64,
    eta: EtaModel,
    /// ε0(k) as a threshold on a 32-bit draw, when the ε-greedy rule is on.
    epsilon0_u32: Option<u64>,
    /// `e^((k − K)/K)` of Eq. 13.
    delta2_factor: f64,
    /// `ln η` per (cell, variant), filled lazily (`table` mode).
    ln_eta_memo: Option<&'a EtaMemo>,
    /// [`EtaModel::variant`] for every (previous move + 1, move).
    variants: [[u8; 8]; 9],
    /// Step cap of one ant.
    pub max_steps: u64,
    /// What the ant does at a dead end.
    pub dead_end: DeadEnd,
    /// Eq. 13's δ2 from the current cell's distance to T (`delta-at = current`) instead of
    /// the candidate's; set only with an adaptive δ rule.
    pub delta_at_current: bool,
}

/// The result of one walk.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct AntWalk {
    /// The path's cells from S to T (empty when the ant failed).
    pub cells: Vec<u32>,
    /// Straight moves of the path.
    pub straight: u32,
    /// Diagonal moves of the path.
    pub diagonal: u32,
    /// The directions of the path's moves (`MOVES` indices), one per move.
    pub dirs: Vec<u8>,
    /// Moves and steps back taken.
    pub steps: u64,
}

impl AntWalk {
    /// True when the ant reached T.
    pub fn succeeded(&self) -> bool {
        !self.cells.is_empty()
    }

    /// The walk of a finished path (`dirs[i]` the move out of `cells[i]`).
    pub fn from_path(cells: Vec<u32>, dirs: Vec<u8>) -> Self {
        let diagonal = dirs.iter().filter(|&&d| d & 1 == 1).count() as u32;
        Self {
            straight: dirs.len() as u32 - diagonal,
            diagonal,
            steps: dirs.len() as u64,
            cells,
            dirs,
        }
    }

    /// Path length in cells (Eq. 18–19), counted on integers and multiplied once.
    pub fn length_cells(&self) -> f64 {
        self.straight as f64 + self.diagonal as f64 * std::f64::consts::SQRT_2
    }
}

/// Reusable buffers of one walk; reused across ants and iterations so a step allocates nothing.
#[derive(Debug, Clone)]
pub(crate) struct AntScratch {
    mark: Vec<u32>,
    token: u32,
    path: Vec<u32>,
    dirs: Vec<u8>,
}

impl AntScratch {
    /// Buffers for a map of `cells` cells.
    pub fn new(cells: usize) -> Self {
        Self {
            // One more: the sentinel cell of `Topology::neighbours`.
            mark: vec![0; cells + 1],
            token: 0,
            path: Vec::new(),
            dirs: Vec::new(),
        }
    }

    fn begin(&mut self) -> u32 {
        if self.token == u32::MAX {
            self.mark.iter_mut().for_each(|m| *m = 0);
            self.token = 0;
        }
        self.token += 1;
        if let Some(sentinel) = self.mark.last_mut() {
            *sentinel = self.token;
        }
        self.path.clear();
        self.dirs.clear();
        self.token
    }
}

/// A memo of `ln η` per (cell, variant), shared by the ants of an iteration (and kept across
/// iterations when the heuristic does not depend on k).
///
/// Entries hold the bits of an `f64`, NaN meaning "not computed yet". Any ant may fill an entry,
/// and every ant computes the same value for it, so which ant (or thread) fills it first cannot
/// change a result: the memo only saves the logarithms of cells no ant visits.
#[derive(Debug)]
pub(crate) struct EtaMemo {
    bits: Vec<AtomicU64>,
    /// δ2 of Eq. 13 per cell (it does not depend on the move; δ1 = 1 − δ2), same convention.
    /// One word per cell, so a reader never sees half an entry.
    delta2: Vec<AtomicU64>,
}

impl EtaMemo {
    /// A memo for `cells` cells with `variants` entries each (the most any model needs).
    pub fn new(cells: usize) -> Self {
        Self {
            bits: (0..cells * MAX_VARIANTS)
                .map(|_| AtomicU64::new(f64::NAN.to_bits()))
                .collect(),
            delta2: (0..cells)
                .map(|_| AtomicU64::new(f64::NAN.to_bits()))
                .collect(),
        }
    }

    /// Forgets every entry (the heuristic changes with k).
    pub fn clear(&mut self) {
        for b in &mut self.bits {
            *b.get_mut() = f64::NAN.to_bits();
        }
        for d in &mut self.delta2 {
            *d.get_mut() = f64::NAN.to_bits();
        }
    }
}

/// The most heuristic variants per cell (`heading-change`: 2 step lengths × 5 turn classes).
const MAX_VARIANTS: usize = 10;

impl<'a> Transition<'a> {
    /// The weights of iteration `k` of `big_k`, with `epsilon0` for the ε-greedy rule.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        topo: &'a Topology,
        field: &'a PheromoneField,
        alpha: f64,
        beta: f64,
        eta: EtaModel,
        epsilon0: Option<f64>,
        k: f64,
        big_k: f64,
        max_steps: u64,
        memo: Option<&'a EtaMemo>,
    ) -> Self {
        Self {
            topo,
            field,
            alpha,
            beta,
            eta,
            epsilon0_u32: epsilon0.map(|e| (e * 4_294_967_296.0) as u64),
            delta2_factor: super::schedule::delta2_factor(k, big_k),
            ln_eta_memo: memo,
            variants: eta.variant_table(),
            max_steps,
            dead_end: DeadEnd::Backtrack,
            delta_at_current: false,
        }
    }

    /// `ln η` (Eq. 3 or Eq. 12–13) of a move onto `j` (diagonal or not, after a turn of
    /// `class`·π/4), with Eq. 13's δ2 set by the distance to T of `delta_cell` (j, or the
    /// current cell under `delta-at = current`). Never called with j = T.
    #[inline]
    fn ln_eta(&self, j: usize, diagonal: bool, class: usize, delta_cell: usize) -> f64 {
        let step = if diagonal {
            std::f64::consts::SQRT_2
        } else {
            1.0
        };
        let d_jt = self.topo.d_goal[j];
        match self.eta {
            EtaModel::InverseStep => -step.ln(),
            EtaModel::InverseGoal => -d_jt.ln(),
            EtaModel::MultiObjective {
                turn,
                delta,
                delta1,
                delta2,
                angle_weight,
            } => {
                let (d1, d2) = match delta {
                    DeltaRule::Fixed => (delta1, delta2),
                    _ => {
                        let d2 = match self.ln_eta_memo {
                            Some(memo) => {
                                let slot = &memo.delta2[delta_cell];
                                let cached = f64::from_bits(slot.load(Ordering::Relaxed));
                                if cached.is_nan() {
                                    let d2 = self.delta2(delta, self.topo.d_goal[delta_cell]);
                                    slot.store(d2.to_bits(), Ordering::Relaxed);
                                    d2
                                } else {
                                    cached
                                }
                            }
                            None => self.delta2(delta, self.topo.d_goal[delta_cell]),
                        };
                        (1.0 - d2, d2)
                    }
                };
                let theta = match turn {
                    TurnAngle::StartTarget => self.topo.theta_sjt[j],
                    TurnAngle::HeadingChange => class as f64 * std::f64::consts::FRAC_PI_4,
                };
                -(d1 * step + d2 * d_jt + angle_weight * theta).ln()
            }
        }
    }

    /// δ2 of Eq. 13 at a cell `d_jt` from T (for the adaptive δ rules; δ1 = 1 − δ2).
    #[inline]
    fn delta2(&self, delta: DeltaRule, d_jt: f64) -> f64 {
        match delta {
            DeltaRule::Adaptive => delta2_from_factor(self.delta2_factor, self.topo.d_st, d_jt),
            DeltaRule::AdaptiveExponent => super::schedule::delta2_exponent_from_factor(
                self.delta2_factor,
                self.topo.d_st,
                d_jt,
            ),
            DeltaRule::AdaptiveIteration | DeltaRule::Fixed => self.delta2_factor,
        }
    }

    /// The score `α ln τ + β ln η` of the move `cell → j` in `dir`, heuristic variant `v`.
    #[inline]
    fn score(&self, cell: usize, dir: usize, j: usize, v: usize) -> f64 {
        if self.delta_at_current {
            // η depends on (i, j): no per-j memo of ln η (the δ2 memo is per cell and stays).
            let ln_eta = self.ln_eta(j, is_diagonal(dir), v >> 1, cell);
            return self.alpha * self.field.ln_tau(cell * 8 + dir) + self.beta * ln_eta;
        }
        let ln_eta = match self.ln_eta_memo {
            Some(memo) => {
                let slot = &memo.bits[j * MAX_VARIANTS + v];
                let cached = f64::from_bits(slot.load(Ordering::Relaxed));
                if cached.is_nan() {
                    let x = self.ln_eta(j, is_diagonal(dir), v >> 1, j);
                    slot.store(x.to_bits(), Ordering::Relaxed);
                    x
                } else {
                    cached
                }
            }
            None => self.ln_eta(j, is_diagonal(dir), v >> 1, j),
        };
        self.alpha * self.field.ln_tau(cell * 8 + dir) + self.beta * ln_eta
    }

    /// One ant's walk from S (see the module docs).
    pub fn walk(&self, rng: &mut ChaCha8Rng, s: &mut AntScratch) -> AntWalk {
        let topo = self.topo;
        let token = s.begin();
        let goal = topo.goal;
        let mut cur = topo.start;
        s.mark[cur as usize] = token;
        s.path.push(cur);
        let mut steps = 0u64;
        let failed = |steps| AntWalk {
            cells: Vec::new(),
            straight: 0,
            diagonal: 0,
            dirs: Vec::new(),
            steps,
        };
        while cur != goal {
            if steps >= self.max_steps {
                return failed(steps);
            }
            let ci = cur as usize;
            let to_goal = topo.goal_dir[ci];
            let mut cand_dir = [0u8; 8];
            let mut cand_s = [0.0f64; 8];
            let mut n = 0usize;
            let mut best = 0usize;
            if to_goal >= 8 {
                let row = &self.variants[s.dirs.last().map_or(0, |&d| d as usize + 1)];
                // The allowed moves onto cells off the tabu list, without branches: a move
                // that is not allowed leads to the sentinel cell, always on the list.
                let nbr = &topo.neighbours[ci * 8..ci * 8 + 8];
                let mut bits = 0u8;
                for (d, &j) in nbr.iter().enumerate() {
                    bits |= u8::from(s.mark[j as usize] != token) << d;
                }
                // In the order of `MOVES`.
                while bits != 0 {
                    let d = bits.trailing_zeros() as usize;
                    bits &= bits - 1;
                    let j = nbr[d] as usize;
                    let score = self.score(ci, d, j, row[d] as usize);
                    cand_dir[n] = d as u8;
                    cand_s[n] = score;
                    // Ties go to the first candidate (the order of `MOVES`).
                    best = if score > cand_s[best] { n } else { best };
                    n += 1;
                }
            }
            steps += 1;
            let dir = if to_goal < 8 {
                to_goal as usize
            } else if n == 0 {
                if self.dead_end == DeadEnd::Die {
                    return failed(steps);
                }
                // Dead end: step back; the dead cell stays on the tabu list.
                s.path.pop();
                s.dirs.pop();
                match s.path.last() {
                    Some(&p) => {
                        cur = p;
                        continue;
                    }
                    None => return failed(steps),
                }
            } else {
                let greedy = match self.epsilon0_u32 {
                    Some(threshold) => u64::from(rng.next_u32()) >= threshold,
                    None => false,
                };
                let pick = if greedy {
                    best
                } else {
                    let top = cand_s[best];
                    let mut w = [0.0f64; 8];
                    let mut total = 0.0;
                    for (wi, &si) in w.iter_mut().zip(&cand_s[..n]) {
                        *wi = (si - top).exp();
                        total += *wi;
                    }
                    roulette(&w[..n], total, rng.next_u32())
                };
                cand_dir[pick] as usize
            };
            cur = topo.step(cur, dir);
            s.mark[cur as usize] = token;
            s.path.push(cur);
            s.dirs.push(dir as u8);
        }
        let diagonal = s.dirs.iter().filter(|&&d| d & 1 == 1).count() as u32;
        AntWalk {
            cells: s.path.clone(),
            straight: s.dirs.len() as u32 - diagonal,
            diagonal,
            dirs: s.dirs.clone(),
            steps,
        }
    }
}

/// The roulette of Eq. 2: index i with probability `w_i / Σ w`, from a uniform 32-bit draw.
/// When every weight has underflowed to 0 (or the sum is not finite), the choice is uniform.
#[inline]
fn roulette(w: &[f64], total: f64, draw: u32) -> usize {
    let u = f64::from(draw) * (1.0 / 4_294_967_296.0);
    if !(total > 0.0 && total.is_finite()) {
        return ((u * w.len() as f64) as usize).min(w.len() - 1);
    }
    let target = u * total;
    let mut acc = 0.0;
    for (i, &x) in w.iter().enumerate() {
        acc += x;
        if target < acc {
            return i;
        }
    }
    // Rounding left `target` at the very end: the last candidate with a positive weight.
    w.iter().rposition(|&x| x > 0.0).unwrap_or(w.len() - 1)
}

#[cfg(test)]
mod tests {
    use super::*;
    use antnav_grid::CellState::{Free as F, Occupied as O};
    use antnav_grid::{DiagonalRule, GridCoord, OccupancyGrid};
    use rand::SeedableRng;

    #[test]
    fn the_roulette_picks_by_weight() {
        let w = [1.0, 3.0, 0.0, 4.0];
        let at = |u: f64| roulette(&w, 8.0, (u * 4_294_967_296.0) as u32);
        assert_eq!(at(0.0), 0);
        assert_eq!(at(0.124), 0);
        assert_eq!(at(0.126), 1);
        assert_eq!(at(0.49), 1);
        assert_eq!(at(0.51), 3);
        assert_eq!(at(0.999_999), 3);
        // Underflowed weights: uniform.
        assert_eq!(roulette(&[0.0, 0.0], 0.0, u32::MAX), 1);
    }

    /// ```text
    /// S . . #
    /// . # . #
    /// . # . .
    /// . # # T
    /// ```
    /// A pocket to the left: an ant that goes down first must back out. No corner cutting.
    fn pocket_map() -> Topology {
        #[rustfmt::skip]
        let rows = vec![
            F, F, F, O,
            F, O, F, O,
            F, O, F, F,
            F, O, O, F,
        ];
        let g = OccupancyGrid::from_rows_top_first(4, 4, 1.0, rows).unwrap();
        let (s, t) = (GridCoord::new(0, 3), GridCoord::new(3, 0));
        Topology::new(&g, s, t, DiagonalRule::NoCornerCutting)
    }

    /// On the pocket map, an ant that goes down first must back out.
    #[test]
    fn ants_back_out_of_dead_ends_and_never_repeat_a_cell() {
        let topo = pocket_map();
        let field = PheromoneField::new(&topo, 1.0, false);
        let memo = EtaMemo::new(topo.cells);
        let tr = Transition::new(
            &topo,
            &field,
            1.0,
            0.0,
            EtaModel::InverseGoal,
            None,
            1.0,
            10.0,
            1000,
            Some(&memo),
        );
        let mut scratch = AntScratch::new(topo.cells);
        for seed in 0..50 {
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            let walk = tr.walk(&mut rng, &mut scratch);
            assert!(walk.succeeded(), "seed {seed}");
            let mut seen = walk.cells.clone();
            seen.sort_unstable();
            seen.dedup();
            assert_eq!(seen.len(), walk.cells.len());
            assert_eq!(walk.cells.first(), Some(&topo.start));
            assert_eq!(walk.cells.last(), Some(&topo.goal));
            // Only one way round: S, right, right, down, down, right, down.
            assert_eq!(walk.straight, 6, "seed {seed}");
            assert!(walk.steps as usize >= walk.cells.len() - 1);
        }
        // With a cap of 3 steps no ant can arrive.
        let capped = Transition::new(
            &topo,
            &field,
            1.0,
            0.0,
            EtaModel::InverseGoal,
            None,
            1.0,
            10.0,
            3,
            None,
        );
        let walk = capped.walk(&mut ChaCha8Rng::seed_from_u64(1), &mut scratch);
        assert!(!walk.succeeded());
        assert_eq!(walk.steps, 3);
    }

    /// The pocket map of the test above with `dead-end = die`: ants that enter the pocket fail
    /// at its bottom instead of backing out; the others never step back.
    #[test]
    fn with_die_ants_fail_in_dead_ends() {
        let topo = pocket_map();
        let field = PheromoneField::new(&topo, 1.0, false);
        let mut tr = Transition::new(
            &topo,
            &field,
            1.0,
            0.0,
            EtaModel::InverseGoal,
            None,
            1.0,
            10.0,
            1000,
            None,
        );
        tr.dead_end = DeadEnd::Die;
        let mut scratch = AntScratch::new(topo.cells);
        let (mut died, mut arrived) = (0, 0);
        for seed in 0..50 {
            let walk = tr.walk(&mut ChaCha8Rng::seed_from_u64(seed), &mut scratch);
            if walk.succeeded() {
                arrived += 1;
                assert_eq!(walk.steps as usize, walk.cells.len() - 1, "seed {seed}");
                assert_eq!(walk.straight, 6, "seed {seed}");
            } else {
                died += 1;
                // Down the pocket: (0,3) → (0,0) is 3 moves, the 4th step finds the dead end.
                assert_eq!(walk.steps, 4, "seed {seed}");
            }
        }
        // β = 0: the first move is a fair coin between right and down.
        assert!(died > 10 && arrived > 10, "{died} died, {arrived} arrived");
    }
}
