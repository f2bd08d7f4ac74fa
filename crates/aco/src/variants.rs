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
//!   fixed q0), as `comparators.md` reads the table.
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
use std::f64::consts::FRAC_PI_4;

use rand::Rng;
use rand::rngs::ChaCha8Rng;

use super::topology::{Topology, turn_class};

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
    /// `path-index`: rank ants by IAACO's `J = K_L L + K_S S + K_E E` ([`path_index`])
    /// instead of by length; ants still deposit `Q/L` under `deposit = all`.
    pub path_index: bool,
    /// `k-length`: K_L (Table 5: 0.7).
    pub k_length: f64,
    /// `k-smooth`: K_S (Table 5: 0.1).
    pub k_smooth: f64,
    /// `k-energy`: K_E (Table 5: 0.2).
    pub k_energy: f64,
    /// `line-pheromone`: MAACO's non-uniform initial pheromone
    /// `τ_i0 = d_ST / (d_Si + d_iT) · τ_initial` ([`line_pheromone`]); edge i → j starts at
    /// the value of j, as under Eq. 6. Excludes `nonuniform-pheromone`.
    pub line_pheromone: bool,
    /// `candidate-limit`: MAACO's candidate set, the `n` allowed moves closest to the goal
    /// direction (Wu et al.: 3); 0 keeps every allowed move ([`limit_candidates`]).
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
    /// `genetic`: HGA-ACO's genetic operators on the iteration's ant paths ([`genetic_step`]).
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

// ---------------------------------------------------------------------------------------
// IAACO: angle guidance, obstacle exclusion, path index.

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

/// Turns (direction changes) and total heading change (rad) of a path given by its move
/// directions (`MOVES` indices).
pub fn turns_and_heading_change(dirs: &[u8]) -> (usize, f64) {
    let mut turns = 0;
    let mut total = 0.0;
    for w in dirs.windows(2) {
        let class = turn_class(w[0] as usize, w[1] as usize);
        if class > 0 {
            turns += 1;
            total += class as f64 * FRAC_PI_4;
        }
    }
    (turns, total)
}

/// IAACO's path index `J = K_L L + K_S S + K_E E`, with L the length (cells), S the number of
/// turns and E the total heading change (rad). **Guessed**: what S and E measure (the summary
/// names them smoothness and energy; a turn costs the robot a stop and a rotation, so both are
/// read off the turns).
pub fn path_index(
    length_cells: f64,
    dirs: &[u8],
    k_length: f64,
    k_smooth: f64,
    k_energy: f64,
) -> f64 {
    let (turns, heading) = turns_and_heading_change(dirs);
    k_length * length_cells + k_smooth * turns as f64 + k_energy * heading
}

// ---------------------------------------------------------------------------------------
// MAACO: initial pheromone along the start–target line, candidate set, heuristic.

/// MAACO's initial pheromone of a cell, `τ_i0 = d_ST / (d_Si + d_iT) · t0` (1 on the straight
/// segment S–T, smaller away from it). A cell at S and T at once gets `t0`.
pub fn line_pheromone(d_si: f64, d_it: f64, d_st: f64, t0: f64) -> f64 {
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

// ---------------------------------------------------------------------------------------
// HGA-ACO: genetic operators on the iteration's ant paths.

/// HGA-ACO's fitness of a path, `F = A / (a L) + B / (b + n)`, with L the length (cells) and n
/// its turns. **Guessed**: the paper's Table 10 prints a = 1, b = 70, A = 100, B = 100 without
/// the formula; this reading rewards short paths first and few turns second.
pub fn fitness(length_cells: f64, turns: usize, c: &VariantConfig) -> f64 {
    c.fitness_big_a / (c.fitness_a * length_cells) + c.fitness_big_b / (c.fitness_b + turns as f64)
}

/// A path as cells and move directions.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Chromosome {
    pub cells: Vec<u32>,
    pub dirs: Vec<u8>,
}

impl Chromosome {
    /// Length in cells.
    pub fn length_cells(&self) -> f64 {
        let diagonal = self.dirs.iter().filter(|&&d| d & 1 == 1).count();
        (self.dirs.len() - diagonal) as f64 + diagonal as f64 * std::f64::consts::SQRT_2
    }
}

/// The directions of a cell sequence, `None` when two consecutive cells are not joined by an
/// allowed move.
pub(crate) fn dirs_of(topo: &Topology, cells: &[u32]) -> Option<Vec<u8>> {
    cells
        .windows(2)
        .map(|w| {
            let delta = w[1] as isize - w[0] as isize;
            (0..8)
                .find(|&d| topo.allowed[w[0] as usize] & (1 << d) != 0 && topo.offsets[d] == delta)
                .map(|d| d as u8)
        })
        .collect()
}

/// Cuts every loop out of a cell sequence: when a cell comes back, the cells between its two
/// visits are dropped. The result visits each cell once and keeps the ends.
pub fn remove_loops(cells: &[u32]) -> Vec<u32> {
    let mut out: Vec<u32> = Vec::with_capacity(cells.len());
    for &c in cells {
        if let Some(p) = out.iter().position(|&x| x == c) {
            out.truncate(p + 1);
        } else {
            out.push(c);
        }
    }
    out
}

/// Crossover at a shared cell: the cells (other than the first and last) both parents visit,
/// the `pick`-th of them in `a`'s order; the children are `a` up to that cell then `b` after
/// it, and `b` up to it then `a` after it, loops cut. `None` when the parents share no inner
/// cell.
pub fn crossover_at_shared_cell(a: &[u32], b: &[u32], pick: usize) -> Option<(Vec<u32>, Vec<u32>)> {
    let inner = |p: &[u32]| p.len().saturating_sub(1);
    let shared: Vec<(usize, usize)> = a
        .iter()
        .enumerate()
        .take(inner(a))
        .skip(1)
        .filter_map(|(ia, c)| {
            b.iter()
                .take(inner(b))
                .skip(1)
                .position(|x| x == c)
                .map(|ib| (ia, ib + 1))
        })
        .collect();
    if shared.is_empty() {
        return None;
    }
    let (ia, ib) = shared[pick % shared.len()];
    let child1: Vec<u32> = a[..=ia].iter().chain(&b[ib + 1..]).copied().collect();
    let child2: Vec<u32> = b[..=ib].iter().chain(&a[ia + 1..]).copied().collect();
    Some((remove_loops(&child1), remove_loops(&child2)))
}

/// Mutation by re-routing a segment: the part of `cells` between positions `i` and `j`
/// (`i + 2 ≤ j`) is replaced by a fewest-moves route between the same two cells through a
/// free cell `via` (breadth-first, allowed moves only, avoiding the path's other cells),
/// then loops are cut. `None` when no such route exists.
pub(crate) fn reroute(
    topo: &Topology,
    cells: &[u32],
    i: usize,
    j: usize,
    via: u32,
) -> Option<Vec<u32>> {
    if i + 2 > j || j >= cells.len() {
        return None;
    }
    let mut blocked = vec![false; topo.cells];
    for (p, &c) in cells.iter().enumerate() {
        if p < i || p > j {
            blocked[c as usize] = true;
        }
    }
    if blocked[via as usize] || topo.allowed[via as usize] == 0 && via != cells[j] {
        return None;
    }
    let first = bfs(topo, cells[i], via, &blocked)?;
    let second = bfs(topo, via, cells[j], &blocked)?;
    let mut out: Vec<u32> = cells[..i].to_vec();
    out.extend_from_slice(&first);
    out.extend_from_slice(&second[1..]);
    out.extend_from_slice(&cells[j + 1..]);
    Some(remove_loops(&out))
}

/// Fewest allowed moves from `from` to `to` avoiding `blocked` cells (both ends inclusive).
fn bfs(topo: &Topology, from: u32, to: u32, blocked: &[bool]) -> Option<Vec<u32>> {
    let mut parent = vec![u32::MAX; topo.cells];
    parent[from as usize] = from;
    let mut queue = std::collections::VecDeque::from([from]);
    while let Some(c) = queue.pop_front() {
        if c == to {
            let mut path = vec![to];
            let mut x = to;
            while x != from {
                x = parent[x as usize];
                path.push(x);
            }
            path.reverse();
            return Some(path);
        }
        for d in 0..8 {
            if topo.allowed[c as usize] & (1 << d) == 0 {
                continue;
            }
            let n = topo.step(c, d);
            if parent[n as usize] == u32::MAX && !blocked[n as usize] {
                parent[n as usize] = c;
                queue.push_back(n);
            }
        }
    }
    None
}

/// HGA-ACO's genetic step on the iteration's successful ant paths (**Guessed** as a whole:
/// only the abstract is public): ⌈n/2⌉ pairs of parents drawn by fitness-proportional
/// roulette ([`fitness`]); with probability Pc a pair is crossed at a shared cell
/// ([`crossover_at_shared_cell`], uniform choice of the cell), else the children are copies;
/// each child is mutated with probability Pm by re-routing the segment between two random
/// positions through a random free cell of the box they span, grown by one cell
/// ([`reroute`]). Returns the best child by length (ties: higher fitness, then the first),
/// which the engine lets deposit and compete for the best path. Every random draw comes from
/// `rng`.
pub(crate) fn genetic_step(
    topo: &Topology,
    parents: &[&[u32]],
    config: &VariantConfig,
    rng: &mut ChaCha8Rng,
) -> Option<Chromosome> {
    if parents.is_empty() {
        return None;
    }
    let fit: Vec<f64> = parents
        .iter()
        .map(|p| {
            let dirs = dirs_of(topo, p).unwrap_or_default();
            let c = Chromosome {
                cells: p.to_vec(),
                dirs,
            };
            fitness(
                c.length_cells(),
                turns_and_heading_change(&c.dirs).0,
                config,
            )
        })
        .collect();
    let total: f64 = fit.iter().sum();
    let pick = |rng: &mut ChaCha8Rng| -> usize {
        let target = unit_draw(rng) * total;
        let mut acc = 0.0;
        for (i, f) in fit.iter().enumerate() {
            acc += f;
            if target < acc {
                return i;
            }
        }
        fit.len() - 1
    };
    let mut best: Option<(Chromosome, f64, f64)> = None;
    for _ in 0..parents.len().div_ceil(2) {
        let (a, b) = (parents[pick(rng)], parents[pick(rng)]);
        let cross = unit_draw(rng) < config.crossover_rate;
        let shared_pick = rng.next_u32() as usize;
        let (c1, c2) = if cross {
            crossover_at_shared_cell(a, b, shared_pick).unwrap_or_else(|| (a.to_vec(), b.to_vec()))
        } else {
            (a.to_vec(), b.to_vec())
        };
        for mut child in [c1, c2] {
            if unit_draw(rng) < config.mutation_rate && child.len() >= 3 {
                let n = child.len();
                let i = range_draw(rng, 0, n - 2);
                let j = range_draw(rng, i + 2, n);
                let via = random_cell_near(topo, child[i], child[j], rng);
                if let Some(m) = via.and_then(|v| reroute(topo, &child, i, j, v)) {
                    child = m;
                }
            }
            let Some(dirs) = dirs_of(topo, &child) else {
                continue;
            };
            let c = Chromosome { cells: child, dirs };
            let length = c.length_cells();
            let f = fitness(length, turns_and_heading_change(&c.dirs).0, config);
            if best
                .as_ref()
                .is_none_or(|(_, l, bf)| length < *l || (length == *l && f > *bf))
            {
                best = Some((c, length, f));
            }
        }
    }
    best.map(|(c, _, _)| c)
}

/// A uniform draw in [0, 1) from 53 random bits.
fn unit_draw(rng: &mut ChaCha8Rng) -> f64 {
    (rng.next_u64() >> 11) as f64 * (1.0 / 9_007_199_254_740_992.0)
}

/// A draw in `lo..hi` (`lo < hi`) by the multiply-shift of a 32-bit word (bias below 2^−32
/// per value for the ranges of a grid path).
fn range_draw(rng: &mut ChaCha8Rng, lo: usize, hi: usize) -> usize {
    lo + ((u64::from(rng.next_u32()) * (hi - lo) as u64) >> 32) as usize
}

/// A uniformly drawn free cell of the box spanned by cells `a` and `b`, grown by one cell
/// (`None` when the box has no free cell).
fn random_cell_near(topo: &Topology, a: u32, b: u32, rng: &mut ChaCha8Rng) -> Option<u32> {
    let (ca, cb) = (topo.coord(a), topo.coord(b));
    let height = topo.cells / topo.width;
    let x0 = ca.x.min(cb.x).saturating_sub(1);
    let x1 = (ca.x.max(cb.x) + 1).min(topo.width - 1);
    let y0 = ca.y.min(cb.y).saturating_sub(1);
    let y1 = (ca.y.max(cb.y) + 1).min(height - 1);
    let free: Vec<u32> = (y0..=y1)
        .flat_map(|y| (x0..=x1).map(move |x| (y * topo.width + x) as u32))
        .filter(|&c| topo.allowed[c as usize] != 0 || c == topo.goal)
        .collect();
    if free.is_empty() {
        return None;
    }
    Some(free[range_draw(rng, 0, free.len())])
}

#[cfg(test)]
mod tests {
    use super::*;
    use antnav_grid::CellState::{Free as F, Occupied as O};
    use antnav_grid::{DiagonalRule, GridCoord, OccupancyGrid};
    use std::f64::consts::PI;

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
    fn maaco_pheromone_is_one_on_the_line_and_smaller_off_it() {
        close(line_pheromone(3.0, 2.0, 5.0, 1.0), 1.0);
        // A cell at (0, 4) with S = (0, 0), T = (3, 0): d_Si = 4, d_iT = 5, d_ST = 3.
        close(line_pheromone(4.0, 5.0, 3.0, 2.0), 2.0 * 3.0 / 9.0);
        close(line_pheromone(0.0, 0.0, 0.0, 0.7), 0.7);
    }

    #[test]
    fn maaco_heuristic_is_hand_computed() {
        // h = 0.9, g = 0.1: d_Sj = 2, d_jT = 10, a = 1, a 45° turn.
        let want = -(0.1f64 * 2.0 + 0.9 * 10.0 + FRAC_PI_4).ln();
        close(maaco_ln_eta(0.9, 2.0, 10.0, 1.0, FRAC_PI_4), want);
    }

    #[test]
    fn iaaco_factors_and_path_index_are_hand_computed() {
        close(angle_guidance(0.0), 1.0);
        close(angle_guidance(PI), 1.0 / 3.0);
        close(angle_guidance(PI / 2.0), 2.0 / 3.0);
        close(obstacle_exclusion(0.5, 0.5), 1.0);
        close(obstacle_exclusion(0.25, 0.5), 0.5);
        close(obstacle_exclusion(0.0, 0.5), 0.01);
        // E, E, NE, N, N: turns at E→NE and NE→N, each π/4.
        let dirs = [0u8, 0, 1, 2, 2];
        let (turns, heading) = turns_and_heading_change(&dirs);
        assert_eq!(turns, 2);
        close(heading, PI / 2.0);
        let l = 4.0 + std::f64::consts::SQRT_2;
        close(
            path_index(l, &dirs, 0.7, 0.1, 0.2),
            0.7 * l + 0.1 * 2.0 + 0.2 * PI / 2.0,
        );
    }

    #[test]
    fn crossover_joins_the_parents_at_a_shared_cell() {
        // a: 1 2 3 4 5 ; b: 1 7 3 8 5 (shared inner cell: 3).
        let a = [1, 2, 3, 4, 5];
        let b = [1, 7, 3, 8, 5];
        let (c1, c2) = crossover_at_shared_cell(&a, &b, 0).unwrap();
        assert_eq!(c1, vec![1, 2, 3, 8, 5]);
        assert_eq!(c2, vec![1, 7, 3, 4, 5]);
        // Two shared cells (3 and 4): pick chooses in a's order, modulo their count.
        let b2 = [1, 4, 9, 3, 5];
        let (d1, d2) = crossover_at_shared_cell(&a, &b2, 1).unwrap();
        // At 4: a up to 4 = 1 2 3 4, then b2 after 4 = 9 3 5 -> loop at 3 cut: 1 2 3 5.
        assert_eq!(d1, vec![1, 2, 3, 5]);
        // b2 up to 4 = 1 4, then a after 4 = 5.
        assert_eq!(d2, vec![1, 4, 5]);
        let (e1, _) = crossover_at_shared_cell(&a, &b2, 2).unwrap();
        // At 3 (pick 2 mod 2 = 0): 1 2 3 then b2 after 3 = 5.
        assert_eq!(e1, vec![1, 2, 3, 5]);
        // Only the ends shared: no crossover.
        assert!(crossover_at_shared_cell(&[1, 2, 5], &[1, 6, 5], 0).is_none());
        assert_eq!(remove_loops(&[1, 2, 3, 2, 4, 1, 5]), vec![1, 5]);
    }

    fn topo(rows: &[&str], rule: DiagonalRule) -> Topology {
        let h = rows.len();
        let w = rows[0].len();
        let cells: Vec<_> = rows
            .iter()
            .flat_map(|r| r.chars().map(|c| if c == '#' { O } else { F }))
            .collect();
        let g = OccupancyGrid::from_rows_top_first(w, h, 1.0, cells).unwrap();
        Topology::new(&g, GridCoord::new(0, 0), GridCoord::new(w - 1, h - 1), rule)
    }

    fn feasible(topo: &Topology, cells: &[u32]) -> bool {
        let mut seen = std::collections::HashSet::new();
        cells.iter().all(|c| seen.insert(*c)) && dirs_of(topo, cells).is_some()
    }

    #[test]
    fn rerouting_keeps_paths_feasible() {
        use rand::SeedableRng;
        // 6×5, a wall with a gap; start bottom-left, goal top-right.
        let t = topo(
            &["......", "..#...", "..#.#.", "..#.#.", "......"],
            DiagonalRule::NoCornerCutting,
        );
        let w = 6u32;
        // Along the bottom row then up the right column.
        let mut path: Vec<u32> = (0..6).collect();
        path.extend((1..5).map(|y| y * w + 5));
        assert!(feasible(&t, &path));
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let mut changed = 0;
        for _ in 0..300 {
            let n = path.len();
            let i = range_draw(&mut rng, 0, n - 2);
            let j = range_draw(&mut rng, i + 2, n);
            let Some(via) = random_cell_near(&t, path[i], path[j], &mut rng) else {
                continue;
            };
            if let Some(m) = reroute(&t, &path, i, j, via) {
                assert!(feasible(&t, &m), "{m:?}");
                assert_eq!((m[0], *m.last().unwrap()), (path[0], path[n - 1]));
                changed += usize::from(m != path);
            }
        }
        assert!(changed > 10, "{changed}");
        // A route through an occupied cell is refused.
        assert!(reroute(&t, &path, 0, 5, 2 * w + 2).is_none());
    }

    #[test]
    fn the_genetic_step_returns_feasible_children() {
        use rand::SeedableRng;
        let t = topo(
            &["......", "..#...", "..#.#.", "..#.#.", "......"],
            DiagonalRule::CornerCutting,
        );
        let w = 6u32;
        let mut a: Vec<u32> = (0..6).collect();
        a.extend((1..5).map(|y| y * w + 5));
        let mut b: Vec<u32> = (0..5).map(|y| y * w).collect();
        b.extend((1..6).map(|x| 4 * w + x));
        let config = VariantConfig {
            crossover_rate: 1.0,
            mutation_rate: 1.0,
            ..VariantConfig::hga_aco()
        };
        for seed in 0..20 {
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            let child = genetic_step(&t, &[&a, &b], &config, &mut rng).unwrap();
            assert!(feasible(&t, &child.cells), "{child:?}");
            assert_eq!(dirs_of(&t, &child.cells).unwrap(), child.dirs);
            assert_eq!(child.cells[0], 0);
            assert_eq!(*child.cells.last().unwrap(), 4 * w + 5);
        }
    }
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
