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
//! weights `exp(score − max score)` (the same probabilities; no underflow). On small maps
//! (`weight-cache`) the two products come from tables: `α ln τ` per edge, written by the engine
//! once per iteration, and `β ln η` per (cell, variant) in the [`EtaMemo`] (lazily filled per
//! iteration when η depends on k, else `ln η` computed once per plan and scaled by β(k)), so a
//! candidate costs two loads and an addition; on large maps both are computed at each step.
//!
//! **Cost of a step.** A step allocates nothing (the path buffers live in the ant's scratch and
//! in the engine's per-ant walks, written through a mask). The tabu test of the eight
//! neighbours is branch-free: on maps at most 62 cells wide the tabu list is one `u64` per row
//! and the test three shifts and a look-up of the 3×3 pattern; on wider ones a power-of-two
//! mark array indexed through a mask, the sentinel cell for moves that are not allowed. The ε
//! draw comes before any score, so a greedy step only tracks the argmax; the
//! roulette skips the `exp` of the best candidate (`exp(0) = 1`) and needs none with one
//! candidate. Scores are summed in the same order as always, so every preset's outcome is bit
//! for bit what it was (the golden files of `tests/aco_regression.rs`).
//!
//! **Randomness.** Each ant draws from its own stream (see `engine`), one 32-bit word for ε and
//! one for the roulette, so its walk does not depend on other ants or on threads.

use std::sync::atomic::{AtomicU64, Ordering};

use rand::Rng;
use rand::rngs::ChaCha8Rng;

use super::config::{BaseHeuristic, DeadEnd, DeltaRule, TurnAngle};
use super::pheromone::PheromoneField;
use super::schedule::delta2_from_factor;
use super::topology::{PATTERN_DIRS, Topology, is_diagonal, turn_class};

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
    /// MAACO's heuristic (Wu et al. 2023): `1 / (g d_Sj + h d_jT + a c_j)`, see
    /// [`super::transition::maaco_ln_eta`].
    Maaco {
        /// w_hmax of h.
        w_hmax: f64,
        /// w_hmin of h.
        w_hmin: f64,
        /// a, the weight of the turning cost.
        turn_weight: f64,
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
        ) || matches!(self, EtaModel::Maaco { .. })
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
            }
            | EtaModel::Maaco { .. } => (dir & 1) + 2 * previous.map_or(0, |p| turn_class(p, dir)),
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
    /// `β ln η` per (cell, variant) (`table` mode, see [`EtaMemo`]).
    ln_eta_memo: Option<&'a EtaMemo>,
    /// `α ln τ` per directed edge for this iteration (`table` mode; computed by the engine
    /// once per iteration, so a candidate costs an addition instead of a multiplication).
    pub alpha_ln_tau: Option<&'a [f64]>,
    /// The memo holds every entry a move can read ([`EtaMemo::scale_from`] this iteration), so
    /// no entry is checked for "not computed yet".
    pub memo_full: bool,
    /// [`EtaModel::variant`] for every (previous move + 1, move).
    variants: [[u8; 8]; 9],
    /// Step cap of one ant.
    pub max_steps: u64,
    /// What the ant does at a dead end.
    pub dead_end: DeadEnd,
    /// Eq. 13's δ2 from the current cell's distance to T (`delta-at = current`) instead of
    /// the candidate's; set only with an adaptive δ rule.
    pub delta_at_current: bool,
    /// The iteration k (MAACO's heuristic reads it).
    iteration: f64,
    /// An extra score per directed edge added to `α ln τ + β ln η` (IAACO's `λ ln μ + ln ξ`).
    pub guide: Option<&'a [f64]>,
    /// MAACO's candidate set: per cell the directions by angle to the goal, and how many of
    /// the allowed moves to keep.
    pub candidates: Option<(&'a [[u8; 8]], usize)>,
}

/// The result of one walk.
#[derive(Debug, Clone, PartialEq, Default)]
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
    /// The tabu list: `mark[c] == token` for the cells of the current walk.
    mark: Vec<u32>,
    /// The index of the sentinel cell (`Topology::cells`).
    sentinel: usize,
    token: u32,
    /// The current path's cells, `path[..n]`, and its moves, `dirs[..n - 1]`: buffers of a
    /// power-of-two length above every cell index (a path never repeats a cell), written
    /// through a mask, so a step needs neither a capacity nor a bounds check.
    path: Vec<u32>,
    dirs: Vec<u8>,
    /// The tabu list as bits, one `u64` per row (see [`Topology::row_slot`]), used instead of
    /// `mark` on maps narrow enough: the eight neighbours of a cell are then three shifts and
    /// a table look-up instead of eight loads.
    rows: Vec<u64>,
}

impl AntScratch {
    /// Buffers for a map of `cells` cells.
    pub fn new(cells: usize) -> Self {
        Self {
            // One more: the sentinel cell of `Topology::neighbours`; rounded up to a power of
            // two so that a masked index needs no bounds check.
            mark: vec![0; (cells + 1).next_power_of_two()],
            sentinel: cells,
            token: 0,
            path: vec![0; (cells + 1).next_power_of_two()],
            dirs: vec![0; (cells + 1).next_power_of_two()],
            rows: Vec::new(),
        }
    }

    fn begin(&mut self) -> u32 {
        if self.token == u32::MAX {
            self.mark.iter_mut().for_each(|m| *m = 0);
            self.token = 0;
        }
        self.token += 1;
        if let Some(sentinel) = self.mark.get_mut(self.sentinel) {
            *sentinel = self.token;
        }
        self.token
    }
}

/// A memo of `β(k) ln η` per (cell, variant), shared by the ants of an iteration.
///
/// Entries hold the bits of an `f64`, NaN meaning "not computed yet". Any ant may fill an entry,
/// and every ant computes the same value for it, so which ant (or thread) fills it first cannot
/// change a result. When the heuristic depends on k (Eq. 13's adaptive δ, MAACO) the memo is
/// cleared every iteration and filled lazily, so only the cells the ants look at pay a `ln`;
/// otherwise `ln η` of every (cell, variant) is computed once per plan
/// ([`Transition::ln_eta_table`]) and the memo is that table times β(k)
/// ([`EtaMemo::scale_from`]), one multiplication per entry and iteration.
#[derive(Debug)]
pub(crate) struct EtaMemo {
    /// `β(k) ln η` per `cell * MAX_VARIANTS + variant`.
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

    /// Sets every entry to `beta · ln_eta[i]` (`ln_eta` from [`Transition::ln_eta_table`]);
    /// NaN entries of the table (variants no move uses) stay "not computed".
    pub fn scale_from(&mut self, ln_eta: &[f64], beta: f64) {
        for (b, &x) in self.bits.iter_mut().zip(ln_eta) {
            *b.get_mut() = (beta * x).to_bits();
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
            alpha_ln_tau: None,
            memo_full: false,
            variants: eta.variant_table(),
            max_steps,
            dead_end: DeadEnd::Backtrack,
            delta_at_current: false,
            iteration: k,
            guide: None,
            candidates: None,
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
            EtaModel::Maaco {
                w_hmax,
                w_hmin,
                turn_weight,
            } => {
                let (s, c) = (self.topo.coord(self.topo.start), self.topo.coord(j as u32));
                let d_sj = (c.x as f64 - s.x as f64).hypot(c.y as f64 - s.y as f64);
                let h = super::schedule::maaco_goal_weight(
                    self.iteration,
                    d_jt,
                    self.topo.d_st,
                    w_hmax,
                    w_hmin,
                );
                super::transition::maaco_ln_eta(
                    h,
                    d_sj,
                    d_jt,
                    turn_weight,
                    class as f64 * std::f64::consts::FRAC_PI_4,
                )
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

    /// `ln η` of every (cell, variant) (`cell * MAX_VARIANTS + variant`; NaN for variants no
    /// move uses), for a heuristic that does not depend on k; the values are those
    /// [`Transition::ln_eta`] gives a move, bit for bit.
    pub fn ln_eta_table(&self) -> Vec<f64> {
        let used = self
            .variants
            .iter()
            .flatten()
            .map(|&v| v as usize + 1)
            .max();
        let used = used.unwrap_or(0).min(MAX_VARIANTS);
        let mut table = vec![f64::NAN; self.topo.cells * MAX_VARIANTS];
        for (j, entries) in table.chunks_exact_mut(MAX_VARIANTS).enumerate() {
            for (v, x) in entries.iter_mut().enumerate().take(used) {
                // A variant's parity is its move's (see `EtaModel::variant`).
                *x = self.ln_eta(j, v & 1 == 1, v >> 1, j);
            }
        }
        table
    }

    /// `ln η` of the move in `dir` onto `j`, heuristic variant `v`.
    #[cfg(test)]
    fn ln_eta_of(&self, dir: usize, j: usize, v: usize) -> f64 {
        self.ln_eta(j, is_diagonal(dir), v >> 1, j)
    }

    /// `β ln η` of the move in `dir` onto `j`, heuristic variant `v`, from the memo (filled
    /// here when the entry is not computed yet, unless the memo is `FULL`: then every entry a
    /// move can read is there, and one that is NaN would be NaN again).
    #[inline(always)]
    fn beta_ln_eta<const FULL: bool>(&self, memo: &EtaMemo, dir: usize, j: usize, v: usize) -> f64 {
        let slot = &memo.bits[j * MAX_VARIANTS + v];
        let cached = f64::from_bits(slot.load(Ordering::Relaxed));
        if !FULL && cached.is_nan() {
            let x = self.beta * self.ln_eta(j, is_diagonal(dir), v >> 1, j);
            slot.store(x.to_bits(), Ordering::Relaxed);
            x
        } else {
            cached
        }
    }

    /// The score of the move in `dir` out of `ci` (`ln_tau`, `nbr`: the cell's eight edges and
    /// neighbours; `row`: the heuristic variants after the previous move). With `MEMO` (the
    /// memo is there and η depends on the candidate alone) `ln_tau` holds `α ln τ` and the memo
    /// `β ln η`, and `alpha` is 1; the sum is the same `f64` either way. `FULL`: see
    /// [`Transition::beta_ln_eta`]; it comes with the table of `α ln τ` and multiplies by
    /// nothing.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn score<const MEMO: bool, const FULL: bool>(
        &self,
        ci: usize,
        dir: usize,
        alpha: f64,
        ln_tau: &[f64; 8],
        nbr: &[u32; 8],
        row: &[u8; 8],
    ) -> f64 {
        let d = dir & 7;
        let j = nbr[d] as usize;
        // α ln τ + β ln η, in this order (every pinned outcome depends on it); `alpha` is 1
        // when `ln_tau` is already `α ln τ`, and 1 · x = x exactly.
        let score = match (MEMO, self.ln_eta_memo) {
            (true, Some(memo)) if FULL => {
                ln_tau[d] + self.beta_ln_eta::<true>(memo, d, j, row[d] as usize)
            }
            (true, Some(memo)) => {
                alpha * ln_tau[d] + self.beta_ln_eta::<false>(memo, d, j, row[d] as usize)
            }
            _ => {
                let delta_cell = if self.delta_at_current { ci } else { j };
                // η depends on (i, j) under `delta-at = current`: no per-j memo of ln η (the
                // δ2 memo is per cell).
                let ln_eta = self.ln_eta(j, is_diagonal(d), row[d] as usize >> 1, delta_cell);
                alpha * ln_tau[d] + self.beta * ln_eta
            }
        };
        // IAACO's λ ln μ + ln ξ (variants only; added after, so the sum above is unchanged for
        // every other preset).
        match self.guide {
            Some(g) => score + g[ci * 8 + d],
            None => score,
        }
    }

    /// One ant's walk from S (see the module docs).
    #[cfg(test)]
    pub fn walk(&self, rng: &mut ChaCha8Rng, s: &mut AntScratch) -> AntWalk {
        let mut out = AntWalk::default();
        self.walk_into(rng, s, &mut out);
        out
    }

    /// One ant's walk from S (see the module docs), written into `out` (its buffers are
    /// reused, so a walk allocates only when a path is longer than any before it).
    pub fn walk_into(&self, rng: &mut ChaCha8Rng, s: &mut AntScratch, out: &mut AntWalk) {
        let memo = self.ln_eta_memo.is_some() && !self.delta_at_current;
        let full = memo && self.memo_full && self.alpha_ln_tau.is_some();
        match (memo, full, !self.topo.row_slot.is_empty()) {
            (true, true, true) => self.walk_with::<true, true, true>(rng, s, out),
            (true, true, false) => self.walk_with::<true, true, false>(rng, s, out),
            (true, false, true) => self.walk_with::<true, false, true>(rng, s, out),
            (true, false, false) => self.walk_with::<true, false, false>(rng, s, out),
            (false, _, true) => self.walk_with::<false, false, true>(rng, s, out),
            (false, _, false) => self.walk_with::<false, false, false>(rng, s, out),
        }
    }

    /// [`Transition::walk_into`] with the memo of `β ln η` (`MEMO`, `FULL` when complete) or
    /// without, with the tabu list in row bits (`ROWS`, see [`AntScratch::rows`]) or in `mark`.
    fn walk_with<const MEMO: bool, const FULL: bool, const ROWS: bool>(
        &self,
        rng: &mut ChaCha8Rng,
        s: &mut AntScratch,
        out: &mut AntWalk,
    ) {
        let topo = self.topo;
        // `α ln τ` from the engine's table, or `ln τ` times α.
        let (alpha, tau_rows) = match self.alpha_ln_tau {
            Some(t) if MEMO => (1.0, t),
            _ => (self.alpha, self.field.ln_tau()),
        };
        let token = s.begin();
        let goal = topo.goal;
        let mut cur = topo.start;
        let AntScratch {
            mark,
            path,
            dirs,
            rows,
            ..
        } = s;
        // `mark.len()` is a power of two above every cell index.
        let mask = mark.len() - 1;
        let mark = &mut mark[..=mask];
        if ROWS {
            rows.clear();
            rows.resize(topo.height() + 2, 0);
        }
        let slots = &topo.row_slot[..];
        // Puts a cell on the tabu list.
        macro_rules! tabu {
            ($c:expr) => {
                if ROWS {
                    let slot = slots[$c as usize];
                    rows[(slot >> 8) as usize] |= 1 << (slot & 63);
                } else {
                    mark[$c as usize & mask] = token;
                }
            };
        }
        tabu!(cur);
        // `path` and `dirs` have the length of `mark`.
        let (path, dirs) = (&mut path[..=mask], &mut dirs[..=mask]);
        path[0] = cur;
        // Cells on the path.
        let mut n = 1usize;
        let mut steps = 0u64;
        // The last move's direction + 1 (0 before the first move): the row of `variants`.
        let mut previous = 0usize;
        let mut cand_dir = [0u8; 8];
        let mut cand_s = [0.0f64; 8];
        let failed = |out: &mut AntWalk, steps| {
            out.cells.clear();
            out.dirs.clear();
            out.straight = 0;
            out.diagonal = 0;
            out.steps = steps;
        };
        while cur != goal {
            if steps >= self.max_steps {
                return failed(out, steps);
            }
            let ci = cur as usize;
            let to_goal = topo.goal_dir[ci];
            steps += 1;
            if to_goal < 8 {
                // T is a neighbour: the limit of Eq. 3 and 12 at j = T.
                let dir = to_goal as usize;
                cur = topo.step(cur, dir);
                tabu!(cur);
                path[n & mask] = cur;
                dirs[(n - 1) & mask] = dir as u8;
                n += 1;
                previous = dir + 1;
                continue;
            }
            let row = &self.variants[previous];
            let ln_tau: Option<&[f64; 8]> = tau_rows
                .get(ci * 8..ci * 8 + 8)
                .and_then(|r| r.try_into().ok());
            let (Some(nbr), Some(ln_tau)) = (topo.neighbours_of(ci), ln_tau) else {
                return failed(out, steps);
            };
            // The allowed moves onto cells off the tabu list, without branches: a move that
            // is not allowed leads to the sentinel cell, always on the list.
            let mut bits = 0u32;
            if ROWS {
                // The 3×3 bits around the cell: its row and the rows below and above, columns
                // x − 1..=x + 1 (from slot x, the column slots being x + 1).
                let slot = slots[ci];
                let (r, shift) = ((slot >> 8) as usize, (slot & 63) - 1);
                let three = |row: u64| ((row >> shift) & 7) as usize;
                let pattern = three(rows[r - 1]) | three(rows[r]) << 3 | three(rows[r + 1]) << 6;
                bits = u32::from(topo.allowed[ci] & !PATTERN_DIRS[pattern & 511]);
            } else {
                for (d, &j) in nbr.iter().enumerate() {
                    bits |= u32::from(mark[j as usize & mask] != token) << d;
                }
            }
            if let Some((order, limit)) = self.candidates {
                bits = u32::from(super::transition::limit_candidates(
                    bits as u8, &order[ci], limit,
                ));
            }
            if bits == 0 {
                if self.dead_end == DeadEnd::Die {
                    return failed(out, steps);
                }
                // Dead end: step back; the dead cell stays on the tabu list.
                n -= 1;
                if n == 0 {
                    return failed(out, steps);
                }
                cur = path[(n - 1) & mask];
                previous = if n >= 2 {
                    dirs[(n - 2) & mask] as usize + 1
                } else {
                    0
                };
                continue;
            }
            let score = |d: usize| self.score::<MEMO, FULL>(ci, d, alpha, ln_tau, nbr, row);
            // The ε draw comes first (no draw is taken before it in a step), so the greedy
            // branch only needs the argmax.
            let greedy = match self.epsilon0_u32 {
                Some(threshold) => u64::from(rng.next_u32()) >= threshold,
                None => false,
            };
            let dir = if greedy {
                // Eq. 8: the argmax, ties to the first candidate (the order of `MOVES`).
                let mut best_d = bits.trailing_zeros() as usize & 7;
                bits &= bits - 1;
                let mut best_s = score(best_d);
                while bits != 0 {
                    let d = bits.trailing_zeros() as usize & 7;
                    bits &= bits - 1;
                    let s = score(d);
                    if s > best_s {
                        best_s = s;
                        best_d = d;
                    }
                }
                best_d
            } else {
                // Eq. 2: the roulette, in the order of `MOVES`.
                let mut n = 0usize;
                let mut best = 0usize;
                while bits != 0 {
                    let d = bits.trailing_zeros() as usize & 7;
                    bits &= bits - 1;
                    let s = score(d);
                    cand_dir[n & 7] = d as u8;
                    cand_s[n & 7] = s;
                    best = if s > cand_s[best & 7] { n } else { best };
                    n += 1;
                }
                let draw = rng.next_u32();
                let top = cand_s[best & 7];
                let pick = if n == 1 && top.is_finite() {
                    // One weight exp(0) = 1: the roulette can only pick it.
                    0
                } else {
                    let mut w = [0.0f64; 8];
                    let mut total = 0.0;
                    for (wi, &si) in w.iter_mut().zip(&cand_s[..n]) {
                        // exp(0) = 1 exactly: the best candidate costs no `exp`.
                        *wi = if si == top && top.is_finite() {
                            1.0
                        } else {
                            (si - top).exp()
                        };
                        total += *wi;
                    }
                    roulette(&w[..n], total, draw)
                };
                cand_dir[pick & 7] as usize
            };
            cur = topo.step(cur, dir);
            tabu!(cur);
            path[n & mask] = cur;
            dirs[(n - 1) & mask] = dir as u8;
            n += 1;
            previous = dir + 1;
        }
        let (path, dirs) = (&path[..n], &dirs[..n - 1]);
        let diagonal = dirs.iter().filter(|&&d| d & 1 == 1).count() as u32;
        out.cells.clear();
        out.cells.extend_from_slice(path);
        out.dirs.clear();
        out.dirs.extend_from_slice(dirs);
        out.straight = dirs.len() as u32 - diagonal;
        out.diagonal = diagonal;
        out.steps = steps;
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

    /// The tabu list in row bits and in `mark` give the same walks: a 16×12 map with walls
    /// and pockets, both diagonal rules, the memo on and off, 200 seeds each.
    #[test]
    fn row_bits_and_marks_give_the_same_walks() {
        let (w, h) = (16, 12);
        let rows: Vec<_> = (0..w * h)
            .map(|i| {
                let (x, y) = (i % w, i / w);
                let wall =
                    (x == 5 && y > 2) || (x == 10 && y < 9) || (y == 6 && (1..4).contains(&x));
                if wall && (x, y) != (0, 0) { O } else { F }
            })
            .collect();
        let g = OccupancyGrid::from_rows_top_first(w, h, 1.0, rows).unwrap();
        for rule in [DiagonalRule::NoCornerCutting, DiagonalRule::CornerCutting] {
            let with_rows = Topology::new(&g, GridCoord::new(0, 0), GridCoord::new(15, 11), rule);
            assert!(!with_rows.row_slot.is_empty());
            let mut with_marks = with_rows.clone();
            with_marks.row_slot.clear();
            let field = PheromoneField::new(&with_rows, 1.0, true);
            let eta = EtaModel::MultiObjective {
                turn: TurnAngle::HeadingChange,
                delta: DeltaRule::Fixed,
                delta1: 0.1,
                delta2: 0.9,
                angle_weight: 1.0,
            };
            for memoise in [false, true] {
                let (m1, m2) = (EtaMemo::new(with_rows.cells), EtaMemo::new(with_rows.cells));
                let make = |topo, memo| {
                    Transition::new(topo, &field, 1.0, 3.0, eta, Some(0.2), 1.0, 10.0, 500, memo)
                };
                let a = make(&with_rows, memoise.then_some(&m1));
                let b = make(&with_marks, memoise.then_some(&m2));
                let (mut sa, mut sb) = (
                    AntScratch::new(with_rows.cells),
                    AntScratch::new(with_rows.cells),
                );
                let mut arrived = 0;
                for seed in 0..200 {
                    let wa = a.walk(&mut ChaCha8Rng::seed_from_u64(seed), &mut sa);
                    let wb = b.walk(&mut ChaCha8Rng::seed_from_u64(seed), &mut sb);
                    assert_eq!(wa, wb, "{rule} memo {memoise} seed {seed}");
                    arrived += usize::from(wa.succeeded());
                }
                assert!(arrived > 50, "{arrived}");
            }
        }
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

    /// ```text
    /// y=2  . . . T
    /// y=1  # . . .
    /// y=0  S . . .
    /// ```
    /// No corner cutting. From S only E is allowed ((0,1) is a wall, so NE would cut its
    /// corner); from (1,0), after that move E, the candidates are E → (2,0), NE → (2,1) and
    /// N → (1,1): heading changes of 0, π/4 and π/2, all three off T. Distances between cell
    /// centres: d_jT = √5 for (2,0) and (1,1) (1 and 2 cells apart), √2 for (2,1), and
    /// d_ST = √(3² + 2²) = √13.
    fn turn_map() -> Topology {
        #[rustfmt::skip]
        let rows = vec![
            F, F, F, F,
            O, F, F, F,
            F, F, F, F,
        ];
        let g = OccupancyGrid::from_rows_top_first(4, 3, 1.0, rows).unwrap();
        let (s, t) = (GridCoord::new(0, 0), GridCoord::new(3, 2));
        Topology::new(&g, s, t, DiagonalRule::NoCornerCutting)
    }

    /// Cells of the second decision on [`turn_map`]: (2,0), (2,1), (1,1).
    const SECOND: [usize; 3] = [2, 6, 5];

    /// The walk's second move on [`turn_map`] as the rules of Eq. 2 and 8 predict it from the
    /// ant's random stream alone: `cumulative` are the roulette's cumulative probabilities of
    /// E and NE (N takes the rest), `epsilon` ε0 when the ε-greedy rule is on, with E the
    /// argmax. Each decision draws one 32-bit word for ε (ε-greedy on) and, unless greedy, one
    /// for the roulette; the first decision has the single candidate E. `None` for a draw
    /// within 1e-9 of a boundary, where rounding decides.
    fn predicted_second_move(seed: u64, cumulative: [f64; 2], epsilon: Option<f64>) -> Option<u8> {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let threshold = epsilon.map(|e| (e * 4_294_967_296.0) as u64);
        let greedy =
            |rng: &mut ChaCha8Rng| threshold.is_some_and(|t| u64::from(rng.next_u32()) >= t);
        if !greedy(&mut rng) {
            rng.next_u32();
        }
        if greedy(&mut rng) {
            return Some(0);
        }
        let u = f64::from(rng.next_u32()) / 4_294_967_296.0;
        if cumulative.iter().any(|c| (u - c).abs() < 1e-9) {
            return None;
        }
        Some(if u < cumulative[0] {
            0
        } else if u < cumulative[1] {
            1
        } else {
            2
        })
    }

    /// Runs 400 seeds of `tr` on [`turn_map`] and checks every second move against
    /// [`predicted_second_move`]; each of E, NE and N must occur more than 10 times.
    fn check_second_moves(tr: &Transition<'_>, cumulative: [f64; 2], epsilon: Option<f64>) {
        let mut scratch = AntScratch::new(tr.topo.cells);
        let mut seen = [0usize; 3];
        let mut boundary = 0;
        for seed in 0..400 {
            let walk = tr.walk(&mut ChaCha8Rng::seed_from_u64(seed), &mut scratch);
            assert!(walk.succeeded(), "seed {seed}");
            assert_eq!(walk.dirs[0], 0, "seed {seed}: the first move is forced");
            let Some(want) = predicted_second_move(seed, cumulative, epsilon) else {
                boundary += 1;
                continue;
            };
            assert_eq!(walk.dirs[1], want, "seed {seed}");
            seen[want as usize] += 1;
        }
        assert!(boundary < 3, "{boundary} draws on a boundary");
        // Every branch is exercised.
        assert!(seen.iter().all(|&n| n > 10), "{seen:?}");
    }

    fn close(a: f64, b: f64) {
        assert!((a - b).abs() < 1e-12, "{a} != {b}");
    }

    /// Eq. 3 with β = 2 and uniform τ = 1 (so α ln τ = 0): the weight of a move is
    /// η^β = 1/d_jT² in the classic code's reading, 1/d_ij² as printed.
    #[test]
    fn eq_3_weights_with_beta_2_by_value() {
        let topo = turn_map();
        let field = PheromoneField::new(&topo, 1.0, false);
        // One memo per model: a memo holds one model's values.
        let (memo_goal, memo_step) = (EtaMemo::new(topo.cells), EtaMemo::new(topo.cells));
        let make = |eta, memo| {
            Transition::new(
                &topo,
                &field,
                1.0,
                2.0,
                eta,
                None,
                1.0,
                10.0,
                100,
                Some(memo),
            )
        };
        // 1/d_jT: ln η = −ln √5 = −0.804719, −ln √2 = −0.346574.
        let goal = make(EtaModel::InverseGoal, &memo_goal);
        close(goal.ln_eta_of(0, SECOND[0], 0), -(5f64.sqrt()).ln());
        close(goal.ln_eta_of(1, SECOND[1], 0), -(2f64.sqrt()).ln());
        close(goal.ln_eta_of(2, SECOND[2], 0), -(5f64.sqrt()).ln());
        // Weights 1/5, 1/2, 1/5 (sum 0.9): P(E) = 0.2/0.9 = 2/9 = 0.222222,
        // P(E or NE) = 0.7/0.9 = 7/9 = 0.777778.
        check_second_moves(&goal, [2.0 / 9.0, 7.0 / 9.0], None);
        // 1/d_ij: weights 1, 1/2, 1 (sum 2.5): cumulative 0.4, 0.6.
        let step = make(EtaModel::InverseStep, &memo_step);
        close(step.ln_eta_of(1, SECOND[1], 1), -(2f64.sqrt()).ln());
        close(step.ln_eta_of(0, SECOND[0], 0), 0.0);
        check_second_moves(&step, [0.4, 0.6], None);
    }

    /// The multi-objective heuristic with `turn-angle = heading-change` and fixed δ1 = δ2 = 0.5,
    /// w = 1, β = 2: Eq. 12's `1 / (δ1 d_ij + δ2 d_jT + w θ)` on the second decision.
    #[test]
    fn eq_12_weights_with_the_turn_term_by_value() {
        let topo = turn_map();
        let field = PheromoneField::new(&topo, 1.0, false);
        let memo = EtaMemo::new(topo.cells);
        let eta = EtaModel::MultiObjective {
            turn: TurnAngle::HeadingChange,
            delta: DeltaRule::Fixed,
            delta1: 0.5,
            delta2: 0.5,
            angle_weight: 1.0,
        };
        let tr = Transition::new(
            &topo,
            &field,
            1.0,
            2.0,
            eta,
            None,
            1.0,
            10.0,
            100,
            Some(&memo),
        );
        // Variants after a move E: E = 0 (straight, no turn), NE = 1 + 2·1, N = 0 + 2·2.
        // E:  0.5·1  + 0.5·√5 + 0      = 0.5 + 1.118034 = 1.618034
        // NE: 0.5·√2 + 0.5·√2 + π/4    = 1.414214 + 0.785398 = 2.199612
        // N:  0.5·1  + 0.5·√5 + π/2    = 1.618034 + 1.570796 = 3.188830
        close(
            tr.ln_eta_of(0, SECOND[0], 0),
            -1.618_033_988_749_895f64.ln(),
        );
        close(
            tr.ln_eta_of(1, SECOND[1], 3),
            -2.199_611_725_770_543f64.ln(),
        );
        close(
            tr.ln_eta_of(2, SECOND[2], 4),
            -3.188_830_315_544_791_5f64.ln(),
        );
        // β = 2: weights 1/1.618034² = 0.381966, 1/2.199612² = 0.206685,
        // 1/3.188830² = 0.098342; sum 0.686992: cumulative 0.381966/0.686992 = 0.555998 and
        // 0.588651/0.686992 = 0.856852. (Without the turn term they would be 0.302, 0.698.)
        check_second_moves(
            &tr,
            [0.555_997_668_680_280_4, 0.856_851_951_812_647_7],
            None,
        );
    }

    /// Eq. 13's adaptive δ at the candidate j, k = 50 of K = 100 (factor e^(−0.5) = 0.606531),
    /// with Eq. 12 as above (w = 1, β = 2): δ2 = 0.606531 · (d_ST − d_jT)/d_ST, δ1 = 1 − δ2.
    #[test]
    fn eq_13_adaptive_delta_at_the_candidate_by_value() {
        let topo = turn_map();
        let field = PheromoneField::new(&topo, 1.0, false);
        let memo = EtaMemo::new(topo.cells);
        let eta = EtaModel::MultiObjective {
            turn: TurnAngle::HeadingChange,
            delta: DeltaRule::Adaptive,
            delta1: 0.5,
            delta2: 0.5,
            angle_weight: 1.0,
        };
        let tr = Transition::new(
            &topo,
            &field,
            1.0,
            2.0,
            eta,
            None,
            50.0,
            100.0,
            100,
            Some(&memo),
        );
        // d_ST = √13 = 3.605551.
        // (2,0), (1,1): d_jT = √5 = 2.236068, δ2 = 0.606531 · 1.369483/3.605551 = 0.230376,
        //   δ1 = 0.769624; E: 0.769624·1 + 0.230376·2.236068 + 0 = 1.284761;
        //   N: 1.284761 + π/2 = 2.855557.
        // (2,1): d_jT = d_ij = √2, so δ1 + δ2 = 1 leaves √2 + π/4 = 2.199612.
        close(
            tr.ln_eta_of(0, SECOND[0], 0),
            -1.284_760_782_932_939_3f64.ln(),
        );
        close(
            tr.ln_eta_of(1, SECOND[1], 3),
            -2.199_611_725_770_543f64.ln(),
        );
        close(
            tr.ln_eta_of(2, SECOND[2], 4),
            -2.855_557_109_727_836f64.ln(),
        );
        // β = 2: weights 0.605837, 0.206685, 0.122636; sum 0.935157: cumulative 0.647845,
        // 0.868860.
        check_second_moves(
            &tr,
            [0.647_844_629_199_279_1, 0.868_860_445_205_246_9],
            None,
        );
    }

    /// Eq. 8 with β = 2: with probability 1 − ε0 the argmax of τ^α η^β (here E, weight
    /// 0.381966 of Eq. 12 above), else the roulette of Eq. 2; ε0 = 0.3 so both occur.
    #[test]
    fn the_epsilon_greedy_rule_with_beta_2_by_value() {
        let topo = turn_map();
        let field = PheromoneField::new(&topo, 1.0, false);
        let memo = EtaMemo::new(topo.cells);
        let eta = EtaModel::MultiObjective {
            turn: TurnAngle::HeadingChange,
            delta: DeltaRule::Fixed,
            delta1: 0.5,
            delta2: 0.5,
            angle_weight: 1.0,
        };
        let tr = Transition::new(
            &topo,
            &field,
            1.0,
            2.0,
            eta,
            Some(0.3),
            1.0,
            10.0,
            100,
            Some(&memo),
        );
        check_second_moves(
            &tr,
            [0.555_997_668_680_280_4, 0.856_851_951_812_647_7],
            Some(0.3),
        );
        // The greedy branch is taken about 70 % of the time: E in about 0.7 + 0.3 · 0.556.
        let mut scratch = AntScratch::new(topo.cells);
        let east = (0..400)
            .filter(|&seed| {
                tr.walk(&mut ChaCha8Rng::seed_from_u64(seed), &mut scratch)
                    .dirs[1]
                    == 0
            })
            .count();
        // 400 · 0.8668 = 346.7, σ = √(400 · 0.8668 · 0.1332) = 6.8.
        assert!((320..=372).contains(&east), "{east}");
    }
}
