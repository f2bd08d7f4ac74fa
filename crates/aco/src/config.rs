//! The colony's parameters, the six strategy switches of Sec. 4.1–4.6 and the named presets.
//!
//! Every field carries the equation it feeds and the paper's value. Parameters are overridden
//! by name with [`AcoConfig::set`] / [`AcoConfig::with_overrides`]; the names are those of the
//! command line and the scenario files (kebab-case), declared once in the table of
//! `parameters` module ([`crate::PARAMETERS`]) with the variants' options of [`super::variants`] last.

use antnav_grid::OccupancyGrid;
use antnav_metrics::MetricsConfig;

use super::variants::VariantConfig;

/// The baseline heuristic of Eq. 3, used when the multi-objective heuristic (Sec. 4.4) is off.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum BaseHeuristic {
    /// `inverse-step`: `η_ij = 1/d_ij`, Eq. 3 as printed (1 or 1/√2 on a grid, so it barely
    /// steers).
    InverseStep,
    /// `inverse-goal-distance`: `η_ij = 1/d_jT`, the heuristic of the classic grid-ACO code the
    /// field uses (and our reading of the paper's ACO baseline row). The default, used by
    /// every preset that has Eq. 3.
    #[default]
    InverseGoalDistance,
}

/// What θ of Eq. 12 measures (a reading choice; see `docs/paper-notes.md`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
///
/// The default is `heading-change`, chosen by an ablation (`docs/paper-notes.md`, Eq. 12): Table 4
/// has turns fall from ACO-3 to ACO-4 (6 → 3). With `heading-change` (and the default Eq. 13
/// reading) they fall in 9 of the 16 map × rule cases of the `aco_table` bench, stay in 4 and
/// rise in 3; with `s-j-t` they rose several-fold (16–26 turns, measured under the product reading
/// of Eq. 13), because `δ1 d_ij` (which prefers straight steps) against an angle that pulls
/// towards the start–target line makes ants staircase along the line.
pub enum TurnAngle {
    /// `s-j-t`: the turning angle of the broken line S → j → T at the candidate j,
    /// `π − ∠SjT` (0 on the straight start–target segment): the paper's `angle_SiT` evaluated
    /// at the candidate so that it can steer.
    StartTarget,
    /// `heading-change`: the heading change between the ant's previous move and the move
    /// i → j (0, π/4, …, π; 0 for the first move): a turn penalty ("penalize excessive
    /// turning, promoting smoother paths", Sec. 4.4). The default.
    #[default]
    HeadingChange,
}

/// How δ1 and δ2 of Eq. 12 are set.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum DeltaRule {
    /// `adaptive`: Eq. 13 read as a product, `δ2 = e^((k−K)/K) · (d_ST − d_jT)/d_ST` per
    /// iteration and candidate, δ1 = 1 − δ2. δ2 is 0 at S, so near S the heuristic has no pull
    /// towards T (the `aco_table` bench: IEACO hits the optimum in 1 of 160 runs).
    Adaptive,
    /// `adaptive-exponent`: Eq. 13 read with the position factor inside the exponent (the
    /// extracted "δ 2 = e k K K d S T d i T d S T" cannot tell a product from an exponent),
    /// `δ2 = exp(((k−K)/K) · (d_ST − d_jT)/d_ST)`, δ1 = 1 − δ2: between e^−1 and 1, equal to
    /// 1 at S and rising with k everywhere ("As iterations progress, the value of δ2
    /// gradually increases", Sec. 4.4), so the target distance steers from the first step
    /// ("helping to enhance the goal-oriented nature of the search"). The default: on the
    /// `aco_table` bench it lifts IEACO from 1 to 21 optimum hits in 160 runs (16 map × rule
    /// cases × 10 seeds) over `adaptive`.
    #[default]
    AdaptiveExponent,
    /// `adaptive-iteration`: Eq. 13's iteration factor alone, `δ2 = e^((k−K)/K)` (e^−1 at
    /// k = 0, 1 at k = K), δ1 = 1 − δ2, the same for every candidate.
    AdaptiveIteration,
    /// `fixed`: the configured `delta1` and `delta2` (Table 5: 0.1 and 0.9).
    Fixed,
}

/// Where Eq. 13 measures the distance to T that sets δ2 (a reading choice).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum DeltaAt {
    /// `candidate`: `d_jT`, the distance of the candidate cell j, so δ1 and δ2 change from
    /// one candidate to the next. The default (and what every preset has used).
    #[default]
    Candidate,
    /// `current`: `d_iT`, the distance of the ant's current cell i, as Eq. 13 prints it
    /// ("d_iT"): δ1 and δ2 are the same for every candidate of one step, and Eq. 12 then
    /// weighs `d_ij` against `d_jT` with them. Only the adaptive δ rules read it.
    Current,
}

/// Which paths the local search of `local-search-window` shortens.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LocalSearchScope {
    /// `ants`: every successful ant's path in every iteration, before the ranking and the
    /// deposit (the ACO + local search hybrid). The default.
    #[default]
    Ants,
    /// `final`: only the path the plan returns, after the last iteration: the colony runs
    /// without it, so this measures what the local search adds on its own.
    Final,
    /// `iteration-best`: in every iteration, only the five shortest successful ant paths
    /// (ties: the lower ant index; the five that the `rank` deposit weights below the best
    /// so far), before the ranking and the deposit: a cheaper scope than `ants`.
    IterationBest,
}

/// Which ants deposit pheromone (Eq. 4–5).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum DepositRule {
    /// `all`: every ant that reached T, as Eq. 4–5 and Algorithm 1 ("update global pheromone
    /// on all effective paths"). The default.
    #[default]
    All,
    /// `iteration-best`: only the iteration's best ant (the update of Stützle & Hoos' MMAS,
    /// which the paper names but does not spell out).
    IterationBest,
    /// `best-so-far`: only the best path so far.
    BestSoFar,
    /// `rank`: the rank-based Ant System of Bullnheimer, Hartl & Strauss (1999, AS_rank): the
    /// `rank-width − 1` best ants of the iteration deposit `(w − r) Q/L_r` (r = 1 for the
    /// best) and the best path so far deposits `w Q/L_best`, with w = `rank-width` (6 in the
    /// original).
    Rank,
    /// `elitist`: the elitist Ant System (Dorigo, Maniezzo & Colorni 1996): every ant that
    /// reached T deposits as under `all`, and the best path so far takes an extra
    /// `e Q/L_best`, e = `elitist-weight` (`auto`: the number of moves of the best path, the
    /// `e = n` of Dorigo & Stützle 2004, Sec. 3.3.2, with n the nodes of a TSP tour).
    Elitist,
    /// `mmas-schedule`: Stützle & Hoos (2000, MMAS): one ant deposits, the iteration's best,
    /// except every `f`-th iteration the best so far, with f = ∞ up to iteration 25, 5 up to
    /// 75, 3 up to 125, 2 up to 250, then 1 (their schedule for the TSP).
    MmasSchedule,
}

/// How τ_min of Eq. 17 is derived from τ_max (the paper writes `τ_max / N` without naming N).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum TauMinRule {
    /// `free-cells`: N is the number of free cells of the map. The default.
    #[default]
    FreeCells,
    /// `p-best`: the rule of Stützle & Hoos (2000): `τ_min = τ_max (1 − p^(1/n)) / ((a − 1)
    /// p^(1/n))` with p = `p-best` (0.05 in the original), n the number of moves of the best
    /// path so far (the decisions of one walk) and a the mean number of allowed moves per free
    /// cell (the choices at one decision): the best path is rebuilt with probability p once
    /// the field has converged to it.
    PBest,
}

/// What the MMAS field does on stagnation (Stützle & Hoos 2000).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum MmasRestart {
    /// `off`: no reinitialisation. The default.
    #[default]
    Off,
    /// `branching`: when the mean λ-branching factor (λ = 0.05) over the cells of the best
    /// path so far falls to 1 (every cell of that path has a single edge whose τ is above
    /// `τ_min + λ (τ_max,i − τ_min,i)`), the field is reset to its initial values (Eq. 6–7 or
    /// uniform) before the clamp; the best path so far is kept.
    Branching,
}

/// What an ant does at a dead end (a cell whose allowed moves all lead onto its tabu list).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum DeadEnd {
    /// `backtrack`: step back to the previous cell of the path; the dead cell stays on the
    /// ant's tabu list (issue: "dead ends handled by backtracking"). The step counts towards the
    /// step cap; an ant that backs out of S fails. The default.
    #[default]
    Backtrack,
    /// `die`: the ant fails at once (counted in the statistics, no deposit). This is what the
    /// classic grid-ACO MATLAB code the field uses does: an ant with no allowed neighbour left
    /// is abandoned.
    Die,
}

/// How `ln η` of the transition weights `τ^α η^β` is evaluated. A performance choice only:
/// both modes compute the same expression and give bit-identical results.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum WeightCache {
    /// `auto`: `table` on maps of at most [`WeightCache::TABLE_MAX_CELLS`] cells, else
    /// `on-demand`. The default.
    #[default]
    Auto,
    /// `table`: memoised per (cell, variant) (fast on small maps, where ants revisit cells;
    /// the memo is cleared every iteration when the heuristic depends on k, i.e. under
    /// Eq. 13's adaptive δ, and kept for the whole plan otherwise).
    Table,
    /// `on-demand`: computed for the candidates at each step (fast on large maps, where
    /// clearing a memo would cost more than the ants save).
    OnDemand,
}

impl WeightCache {
    /// The largest map (cells) on which `auto` memoises.
    pub const TABLE_MAX_CELLS: usize = 128 * 128;
}

/// Parameters of one colony. `Default` is the `ieaco` preset.
#[derive(Debug, Clone, PartialEq)]
pub struct AcoConfig {
    /// `ants`: M, ants released per iteration (Eq. 2–5). Paper: 50 (Tables 3, 5, 8, 10).
    pub ants: usize,
    /// `iterations`: K, the number of iterations. Paper: 100.
    pub iterations: usize,
    /// `alpha`: α, the pheromone exponent (Eq. 2, 8; base of Eq. 10). Paper: 1.
    pub alpha: f64,
    /// `beta`: β, the heuristic exponent (Eq. 2, 8; base of Eq. 11). Paper: 7.
    pub beta: f64,
    /// `rho`: ρ, evaporation (Eq. 4; base of Eq. 14), in (0, 1). Table 3 prints 1, which Eq. 4
    /// excludes; the classic code's 0.3 (Table 10) is used.
    pub rho: f64,
    /// `q`: Q, pheromone intensity (Eq. 5; base of Eq. 15). Paper: 1 (Tables 3, 10).
    pub q: f64,
    /// `tau-initial`: τ_initial, the initial pheromone (uniform, or the factor of Eq. 6).
    /// Not printed in the paper; 1.
    pub tau_initial: f64,
    /// `heuristic`: Eq. 3's heuristic when the multi-objective heuristic is off.
    pub heuristic: BaseHeuristic,

    /// `nonuniform-pheromone`: Sec. 4.1, initial pheromone by Eq. 6–7 (edge i → j starts at
    /// the value of node j).
    pub nonuniform_pheromone: bool,

    /// `epsilon-greedy`: Sec. 4.2, the ε-greedy transition of Eq. 8 with ε0 from Eq. 9.
    pub epsilon_greedy: bool,
    /// `epsilon-peak`: the constant 0.27 of Eq. 9 (ε0 at its peak).
    pub epsilon_peak: f64,
    /// `epsilon-centre`: where Eq. 9 peaks, as a fraction of K (the 0.5 of `k − 0.5K`).
    pub epsilon_centre: f64,

    /// `adaptive-exponents`: Sec. 4.3, α(k) and β(k) of Eq. 10–11.
    pub adaptive_exponents: bool,
    /// `alpha-offset`: the 11/10 of Eq. 10, `α(k) = α (offset − e^(−k/K))`; at least 1 so that
    /// α(k) ≥ 0.
    pub alpha_offset: f64,

    /// `multi-objective-heuristic`: Sec. 4.4, Eq. 12–13:
    /// `η_ij = 1 / (δ1 d_ij + δ2 d_jT + angle-weight · θ_j)`.
    pub multi_objective_heuristic: bool,
    /// `turn-angle`: the reading of θ_j in Eq. 12.
    pub turn_angle: TurnAngle,
    /// `delta-rule`: Eq. 13 (adaptive) or fixed δ1, δ2.
    pub delta_rule: DeltaRule,
    /// `delta1`: δ1 under the fixed rule. Table 5: 0.1. δ1 + δ2 = 1.
    pub delta1: f64,
    /// `delta2`: δ2 under the fixed rule. Table 5: 0.9.
    pub delta2: f64,
    /// `delta-at`: whether Eq. 13's position factor uses the candidate's (`d_jT`) or the
    /// current cell's (`d_iT`, as printed) distance to T.
    pub delta_at: DeltaAt,
    /// `angle-weight`: the coefficient of θ_j in Eq. 12 (radians). The paper adds the angle
    /// unweighted: 1.
    pub angle_weight: f64,

    /// `dynamic-update`: Sec. 4.5, ρ(k) and Q(k) of Eq. 14–15.
    pub dynamic_update: bool,
    /// `dynamic-until`: the 0.8 of Eq. 14–15 (fraction of K after which ρ and Q are the base
    /// values again).
    pub dynamic_until: f64,
    /// `mmas`: Sec. 4.5, MMAS bounds of Eq. 16–17 after every update.
    pub mmas: bool,
    /// `deposit`: which ants deposit (Eq. 4–5: all).
    pub deposit: DepositRule,
    /// `rank-width`: w of the `rank` deposit (Bullnheimer et al. 1999: 6). At least 1.
    pub rank_width: usize,
    /// `elitist-weight`: e of the `elitist` deposit; `None` (`auto`) is the number of moves of
    /// the best path so far.
    pub elitist_weight: Option<f64>,
    /// `tau-min-rule`: the N of `τ_min = τ_max / N` (Eq. 17).
    pub tau_min_rule: TauMinRule,
    /// `p-best`: p of the `p-best` τ_min rule (Stützle & Hoos 2000: 0.05), in (0, 1).
    pub p_best: f64,
    /// `mmas-restart`: reinitialise the field on stagnation (MMAS only).
    pub mmas_restart: MmasRestart,
    /// `mmas-init-max`: with MMAS, start the field at τ_max (Stützle & Hoos 2000): after the
    /// first iteration's ants, before its update, every edge (and the reinitialisation values)
    /// is multiplied by `τ_max(1) / τ_initial`, so the Eq. 6–7 shape is kept and
    /// `τ_initial` maps to τ_max. Off by default.
    pub mmas_init_max: bool,

    /// `objective-ranking`: Sec. 4.6, rank ants by the objective R of Eq. 31 (metrics of the
    /// `metrics` module: length, safety, analytic energy; the time term is 0 inside the colony,
    /// which reads no clock) and deposit `Q/R` instead of `Q/L`.
    pub objective_ranking: bool,
    /// The weights and constants of R (`h-length`, `h-safety`, `h-energy`, `safety-radius`).
    /// Default: Table 5's `K_L = 0.7`, `K_S = 0.1`, `K_E = 0.2`, `R_s = 0.5`.
    pub objective: MetricsConfig,

    /// `max-steps`: the step cap of one ant (moves plus backtracks); an ant that reaches it
    /// fails. `None` (`auto`) is twice the number of free cells, which an ant that backtracks
    /// out of dead ends never needs: with it, every ant reaches a reachable goal.
    pub max_steps: Option<usize>,
    /// `weight-cache`: how transition weights are evaluated (performance only).
    pub weight_cache: WeightCache,
    /// `dead-end`: what an ant does at a dead end (`backtrack`, the default, or `die`).
    pub dead_end: DeadEnd,
    /// `local-search-window`: the ACO + local search hybrid (see the `local_search` module):
    /// every successful ant's path is shortened exactly within windows of this many moves
    /// before it is ranked and deposits. 0 (the default) is off.
    pub local_search_window: usize,
    /// `turn-smoothing`: after the last iteration, replace the returned path by a shortest
    /// path with the fewest turns (Eq. 24's `N_turn`) within `turn-band-cells` of it (see the
    /// `turns` module): never longer (Eq. 18–19), and as long only with no more turns. Off by
    /// default; runs after `local-search-scope = final`.
    pub turn_smoothing: bool,
    /// `turn-band-cells`: the band of `turn-smoothing`, cells (Chebyshev distance from a cell
    /// of the path). Default 8, the reach of `ieaco-ls`'s 8-move windows.
    pub turn_band_cells: usize,
    /// `local-search-scope`: which paths the local search shortens (`ants`, `final` or
    /// `iteration-best`).
    pub local_search_scope: LocalSearchScope,
    /// `stall-iterations`: stop the run after this many iterations in a row that do not
    /// improve the best path so far (the "no improvement for a given number of iterations"
    /// termination condition of Dorigo & Stützle 2004, Sec. 3.3.1; `iterations` stays the
    /// cap). 0 (the default, and every preset's) is off: every run takes all `iterations`.
    /// A speed option: with `ieaco-nav`, 40 (chosen on the trap tuning maps and the tuning
    /// maps of `cargo xtask trapmaps --kind`) makes runs shorter but loses the optimum in some
    /// seeds on maps where the colony finds it late (braided mazes);
    /// `docs/colonies.md#the-stall-iterations-stop` has the figures.
    pub stall_iterations: usize,
    /// The rules of the variants the paper compares with (IAACO, IACO, MAACO, HGA-ACO), each
    /// its own option; all off except in those presets (see [`super::variants`]).
    pub variant: VariantConfig,
    /// `coarse`, `coarse-max-cells`: the coarse-to-fine colony on large maps (not the paper's;
    /// see the `coarse` module). Off in every preset but `ieaco-nav`.
    pub coarse: CoarseConfig,
}

/// The `coarse` and `coarse-max-cells` options.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct CoarseConfig {
    /// `coarse`: `auto` (true) runs the colony coarse-to-fine on maps of more than `max_cells`
    /// cells; `off` (false, the default) never.
    pub enabled: bool,
    /// `coarse-max-cells`: the map size (cells) above which `auto` acts, and the largest
    /// lattice it builds (before the alignment shift). Default
    /// [`CoarseConfig::DEFAULT_MAX_CELLS`].
    pub max_cells: usize,
}

impl CoarseConfig {
    /// 128 × 128: the lattice of a 512 × 512 map with 8 × 8 blocks fits. Set before any
    /// measurement, not tuned.
    pub const DEFAULT_MAX_CELLS: usize = 128 * 128;

    /// Whether the option acts on `grid`.
    pub fn acts_on(&self, grid: &OccupancyGrid) -> bool {
        self.enabled && grid.len() > self.max_cells
    }
}

impl Default for CoarseConfig {
    fn default() -> Self {
        Self {
            enabled: false,
            max_cells: Self::DEFAULT_MAX_CELLS,
        }
    }
}

impl Default for AcoConfig {
    fn default() -> Self {
        Self::ieaco()
    }
}

/// The presets of the variants the paper compares IEACO with (see
/// [`AcoConfig::variant_preset`]), in the order reports list them.
pub const VARIANT_NAMES: &[&str] = &["iaco", "iaaco", "maaco", "hga-aco"];

/// The presets' names, in the order reports list them.
/// The first seven are the paper's Table 2 ladder; `ieaco-asrank`, `ieaco-ls` and `ieaco-nav`
/// are our variants (see [`AcoConfig::preset`]).
pub const PRESET_NAMES: &[&str] = &[
    "aco",
    "aco-1",
    "aco-2",
    "aco-3",
    "aco-4",
    "ieaco",
    "ieaco-r",
    "ieaco-asrank",
    "ieaco-ls",
    "ieaco-nav",
];

impl AcoConfig {
    /// `ieaco-nav`'s `coarse-max-cells`, 64 × 64: maps up to the largest of the colony's own
    /// benchmarks (the trap maps) stay with the colony itself, and on the MovingAI maps the
    /// value was chosen on (none of them in a reported figure) smaller lattices planned faster
    /// at no cost in length; `docs/colonies.md#coarse-to-fine-on-large-maps` has the sweep.
    pub const NAV_COARSE_MAX_CELLS: usize = 64 * 64;

    /// `ieaco-nav`'s `local-search-window`, 16 moves (`ieaco-ls` has 8): the smallest of 8, 16
    /// and 32 that kept every tuning case, on the trap tuning maps and on tuning maps of three
    /// other kinds (`cargo xtask trapmaps --kind random|maze|rooms --seeds 600..624`), where 8
    /// missed two braided mazes; `docs/colonies.md#the-local-search-window` has the figures on
    /// the maps judged afterwards.
    pub const NAV_LOCAL_SEARCH_WINDOW: usize = 16;

    /// `aco`: the traditional ACO of Eq. 2–5 (roulette, Ant System update), Table 3's
    /// parameters with ρ = 0.3 and the `inverse-goal-distance` heuristic.
    pub fn aco() -> Self {
        Self {
            ants: 50,
            iterations: 100,
            alpha: 1.0,
            beta: 7.0,
            rho: 0.3,
            q: 1.0,
            tau_initial: 1.0,
            heuristic: BaseHeuristic::InverseGoalDistance,
            nonuniform_pheromone: false,
            epsilon_greedy: false,
            epsilon_peak: 0.27,
            epsilon_centre: 0.5,
            adaptive_exponents: false,
            alpha_offset: 1.1,
            multi_objective_heuristic: false,
            turn_angle: TurnAngle::HeadingChange,
            delta_rule: DeltaRule::AdaptiveExponent,
            delta1: 0.1,
            delta2: 0.9,
            delta_at: DeltaAt::Candidate,
            angle_weight: 1.0,
            dynamic_update: false,
            dynamic_until: 0.8,
            mmas: false,
            deposit: DepositRule::All,
            rank_width: 6,
            elitist_weight: None,
            tau_min_rule: TauMinRule::FreeCells,
            p_best: 0.05,
            mmas_restart: MmasRestart::Off,
            mmas_init_max: false,
            objective_ranking: false,
            objective: MetricsConfig::default(),
            max_steps: None,
            weight_cache: WeightCache::Auto,
            dead_end: DeadEnd::Backtrack,
            local_search_window: 0,
            local_search_scope: LocalSearchScope::Ants,
            turn_smoothing: false,
            turn_band_cells: 8,
            stall_iterations: 0,
            variant: VariantConfig::default(),
            coarse: CoarseConfig::default(),
        }
    }

    /// `ieaco`: Sec. 4.1–4.5 (Table 2).
    pub fn ieaco() -> Self {
        Self::preset("ieaco").unwrap_or_else(Self::aco)
    }

    /// The preset called `name` (see [`PRESET_NAMES`]). Table 2 of the paper:
    /// `aco` (Eq. 2–5), `aco-1` (+4.1), `aco-2` (+4.2), `aco-3` (+4.3), `aco-4` (+4.4),
    /// `ieaco` (+4.5: dynamic ρ and Q, MMAS) and `ieaco-r` (+4.6: ranking by R).
    ///
    /// `ieaco-asrank` is not the paper's algorithm: it is `ieaco` (all of Sec. 4.1–4.5 on)
    /// with three changes, each a published rule or a value the paper prints:
    /// `deposit = rank` (AS_rank, Bullnheimer, Hartl & Strauss 1999, w = 6) instead of every
    /// ant's deposit, `mmas-restart = branching` (the MMAS reinitialisation on stagnation of
    /// Stützle & Hoos 2000) and `delta-rule = fixed` (Table 5's δ1 = 0.1, δ2 = 0.9) instead of
    /// Eq. 13. With the paper's all-ant deposit every ant reinforces the heuristic's trap
    /// routes and the pheromone is too weak to pull ants off them
    /// (`docs/results.md#ieaco-and-the-papers-table-4`); these three are what the `aco_table`
    /// bench found to lift IEACO towards the optimum. They were picked on the maps of that
    /// bench (about forty variants measured) and then checked on five maps drawn afterwards;
    /// `docs/colonies.md#ieaco-asrank` has the figures.
    ///
    /// `ieaco-ls` is `ieaco-asrank` with the local search of the `local_search` module on every
    /// ant's path (`local-search-window = 8`, the ACO + local search hybrid of Dorigo & Stützle
    /// 2004, Sec. 3.7.2): the window was chosen on the tuning seeds of `cargo xtask trapmaps`
    /// (4, 8 and 16 measured), and the preset judged on the curated, held-out and test maps.
    ///
    /// `ieaco-nav`, the recommended colony, is `ieaco-ls` for navigation maps of any size and
    /// kind: `local-search-window` = [`Self::NAV_LOCAL_SEARCH_WINDOW`], `coarse = auto` (the
    /// `coarse` module: above `coarse-max-cells` cells the colony runs on a lattice of blocks
    /// and an exact search places its route inside a corridor) with `coarse-max-cells` =
    /// [`Self::NAV_COARSE_MAX_CELLS`], and `turn-smoothing = on` (the `turns` module: the
    /// returned path replaced by the shortest with the fewest turns in a band of it, never
    /// longer).
    pub fn preset(name: &str) -> Option<Self> {
        if let Some(c) = Self::variant_preset(name) {
            return Some(c);
        }
        if name == "ieaco-nav" {
            let mut c = Self::preset("ieaco-ls")?;
            c.local_search_window = Self::NAV_LOCAL_SEARCH_WINDOW;
            c.coarse = CoarseConfig {
                enabled: true,
                max_cells: Self::NAV_COARSE_MAX_CELLS,
            };
            c.turn_smoothing = true;
            return Some(c);
        }
        if name == "ieaco-ls" {
            let mut c = Self::preset("ieaco-asrank")?;
            c.local_search_window = 8;
            return Some(c);
        }
        if name == "ieaco-asrank" {
            let mut c = Self::preset("ieaco")?;
            c.deposit = DepositRule::Rank;
            c.mmas_restart = MmasRestart::Branching;
            c.delta_rule = DeltaRule::Fixed;
            return Some(c);
        }
        let level = PRESET_NAMES.iter().position(|&p| p == name)?;
        let mut c = Self::aco();
        c.nonuniform_pheromone = level >= 1;
        c.epsilon_greedy = level >= 2;
        c.adaptive_exponents = level >= 3;
        c.multi_objective_heuristic = level >= 4;
        c.dynamic_update = level >= 5;
        c.mmas = level >= 5;
        c.objective_ranking = level >= 6;
        Some(c)
    }

    /// The presets of the variants the paper compares IEACO with ([`VARIANT_NAMES`]); the
    /// rules, their sources and every guessed detail are in [`super::variants`].
    ///
    /// - `iaaco` (Miao et al. 2021; paper Table 5): M = 50, K = 100, α = 1, β = 7, Q = 2.5;
    ///   heuristic `1/(σ1 d_ij + σ2 d_jG)` with σ1 = 0.1, σ2 = 0.9 (Eq. 12's form with
    ///   fixed δ1, δ2 and no angle term) decayed by ε(k); angle guidance μ^λ, λ = 7;
    ///   obstacle exclusion ξ, R_s = 0.5 m; q0(k) with δ0 = 0.15; ρ = κ L_SG / J_best,
    ///   κ = 0.9 (ρ = 0.2 before any path is found, Table 5's ACO value: **guessed**); every
    ///   successful ant deposits Q/L, the best is rewarded and the worst penalised;
    ///   τ ≥ 0.1; ants ranked by J with K_L = 0.7, K_S = 0.1, K_E = 0.2.
    /// - `iaco` (Table 5): `iaaco` with the adaptive switches off: no ε(k) decay,
    ///   q0 = δ0 = 0.15 fixed, ρ = 0.2 fixed (Table 5 prints no ρ for IACO; ACO's 0.2 is
    ///   **guessed**).
    /// - `maaco` (Wu et al. 2023; paper Table 10): α = 1, β = 7, Q = 1, ρ = 0.3 (Table 10;
    ///   `docs/comparators.md` quotes Q = 2.5, ρ = 0.2 from the source, Table 10 wins here);
    ///   initial pheromone along the S–T line; three candidates closest to the goal
    ///   direction; the adaptive heuristic with turning cost (w_hmax = 0.9, w_hmin = 0.2,
    ///   a = 1); piecewise q0 with q0_init = 0.5; max–min bounds by Eq. 17 (**guessed**: the
    ///   source's own bounds are not public); paths compared by length, then turns.
    /// - `hga-aco` (Comput. Intell. Neurosci. 2021, 8025730; paper Table 10): the `aco`
    ///   colony (α = 1, β = 7, Q = 1, ρ = 0.3, every ant deposits, backtracking out of dead
    ///   ends as its "deadlock elimination") with the genetic step on each iteration's ant
    ///   paths, Pc = 0.8, Pm = 0.2, fitness constants a = 1, b = 70, A = 100, B = 100. Its
    ///   "improved pheromone update" is not public: the best offspring deposits `Q/L` on top
    ///   of the ants' deposit (**guessed**).
    pub fn variant_preset(name: &str) -> Option<Self> {
        let mut c = Self::aco();
        match name {
            "iaaco" | "iaco" => {
                c.q = 2.5;
                c.rho = 0.2;
                c.multi_objective_heuristic = true;
                c.delta_rule = DeltaRule::Fixed;
                c.delta1 = 0.1;
                c.delta2 = 0.9;
                c.angle_weight = 0.0;
                c.variant = if name == "iaaco" {
                    VariantConfig::iaaco()
                } else {
                    VariantConfig::iaco()
                };
            }
            "maaco" => {
                c.mmas = true;
                c.variant = VariantConfig::maaco();
            }
            "hga-aco" => c.variant = VariantConfig::hga_aco(),
            _ => return None,
        }
        Some(c)
    }
}

#[cfg(test)]
mod tests {
    use antnav_params::ParamError;

    use super::*;

    fn rejected(overrides: &[(&str, &str)]) -> &'static str {
        let o: Vec<(String, String)> = overrides
            .iter()
            .map(|(k, v)| (k.to_string(), v.to_string()))
            .collect();
        match AcoConfig::ieaco().with_overrides(&o) {
            Err(ParamError { name, .. }) => name,
            other => panic!("{overrides:?} must be rejected, got {other:?}"),
        }
    }

    #[test]
    fn presets_add_the_strategies_of_table_2_in_order() {
        let flags = |c: &AcoConfig| {
            [
                c.nonuniform_pheromone,
                c.epsilon_greedy,
                c.adaptive_exponents,
                c.multi_objective_heuristic,
                c.dynamic_update && c.mmas,
                c.objective_ranking,
            ]
        };
        // The Table 2 ladder: each preset adds one strategy.
        for (level, name) in PRESET_NAMES[..7].iter().enumerate() {
            let mut c = AcoConfig::preset(name).unwrap();
            c.objective.energy = Some(crate::test_support::energy());
            c.validate().unwrap();
            let f = flags(&c);
            for (i, on) in f.iter().enumerate() {
                assert_eq!(*on, i < level, "{name}: strategy 4.{}", i + 1);
            }
            assert_eq!((c.ants, c.iterations, c.alpha, c.beta), (50, 100, 1.0, 7.0));
            assert_eq!((c.rho, c.q), (0.3, 1.0));
        }
        assert!(AcoConfig::preset("ieaco-x").is_none());
        // Our variant: `ieaco` with exactly three changes.
        let mut want = AcoConfig::preset("ieaco").unwrap();
        want.deposit = DepositRule::Rank;
        want.mmas_restart = MmasRestart::Branching;
        want.delta_rule = DeltaRule::Fixed;
        let got = AcoConfig::preset("ieaco-asrank").unwrap();
        got.validate().unwrap();
        assert_eq!(got, want);
        assert_eq!((got.rank_width, got.delta1, got.delta2), (6, 0.1, 0.9));
        let mut want_ls = got.clone();
        want_ls.local_search_window = 8;
        assert_eq!(AcoConfig::preset("ieaco-ls").unwrap(), want_ls);
        let mut want_nav = want_ls.clone();
        want_nav.local_search_window = 16;
        want_nav.coarse.enabled = true;
        want_nav.coarse.max_cells = AcoConfig::NAV_COARSE_MAX_CELLS;
        want_nav.turn_smoothing = true;
        assert_eq!(AcoConfig::preset("ieaco-nav").unwrap(), want_nav);
        assert_eq!(PRESET_NAMES.len(), 10);
        assert_eq!(AcoConfig::default(), AcoConfig::preset("ieaco").unwrap());
    }

    #[test]
    fn bad_parameters_are_rejected_by_name() {
        assert_eq!(rejected(&[("ants", "0")]), "ants");
        assert_eq!(rejected(&[("iterations", "0")]), "iterations");
        assert_eq!(rejected(&[("rho", "0")]), "rho");
        assert_eq!(rejected(&[("rho", "1")]), "rho");
        assert_eq!(rejected(&[("rho", "-0.2")]), "rho");
        // ρ(k) = 0.6 · 1.8 ≥ 1 under Eq. 14.
        assert_eq!(rejected(&[("rho", "0.6")]), "rho");
        assert_eq!(rejected(&[("alpha", "-1")]), "alpha");
        assert_eq!(rejected(&[("beta", "NaN")]), "beta");
        assert_eq!(rejected(&[("q", "0")]), "q");
        assert_eq!(rejected(&[("h-energy", "-0.2")]), "h-energy");
        assert_eq!(rejected(&[("delta1", "0.2")]), "delta2");
        assert_eq!(rejected(&[("delta1", "1.5"), ("delta2", "-0.5")]), "delta1");
        assert_eq!(rejected(&[("epsilon-peak", "1.2")]), "epsilon-peak");
        assert_eq!(rejected(&[("alpha-offset", "0.9")]), "alpha-offset");
        assert_eq!(rejected(&[("max-steps", "0")]), "max-steps");
        assert_eq!(rejected(&[("ants", "-3")]), "ants");
        assert_eq!(rejected(&[("mmas", "maybe")]), "mmas");
        assert_eq!(rejected(&[("turn-angle", "sit")]), "turn-angle");
        assert_eq!(rejected(&[("dead-end", "retry")]), "dead-end");
        assert_eq!(rejected(&[("coarse", "on")]), "coarse");
        assert_eq!(rejected(&[("coarse-max-cells", "0")]), "coarse-max-cells");
        assert_eq!(
            rejected(&[("turn-smoothing", "sometimes")]),
            "turn-smoothing"
        );
        assert_eq!(rejected(&[("turn-band-cells", "-1")]), "turn-band-cells");
        assert_eq!(
            rejected(&[("local-search-scope", "best")]),
            "local-search-scope"
        );
        assert_eq!(rejected(&[("gamma", "1")]), "parameter");
        // Without dynamic-update, ρ = 0.6 is fine.
        let o = [("rho", "0.6"), ("dynamic-update", "false")];
        let o: Vec<_> = o
            .iter()
            .map(|(k, v)| (k.to_string(), v.to_string()))
            .collect();
        assert_eq!(AcoConfig::ieaco().with_overrides(&o).unwrap().rho, 0.6);
    }

    #[test]
    fn every_listed_parameter_can_be_set() {
        let value = |name: &str| match name {
            "heuristic" => "inverse-step",
            "turn-angle" => "s-j-t",
            "delta-rule" => "fixed",
            "weight-cache" => "on-demand",
            "dead-end" => "die",
            "delta-at" => "current",
            "local-search-scope" => "final",
            "coarse" => "auto",
            "deposit" => "iteration-best",
            "tau-min-rule" => "p-best",
            "mmas-restart" => "branching",
            "elitist-weight" => "2",
            "nonuniform-pheromone"
            | "epsilon-greedy"
            | "adaptive-exponents"
            | "multi-objective-heuristic"
            | "dynamic-update"
            | "mmas"
            | "mmas-init-max"
            | "objective-ranking"
            | "turn-smoothing" => "false",
            "ants"
            | "iterations"
            | "max-steps"
            | "rank-width"
            | "local-search-window"
            | "coarse-max-cells"
            | "turn-band-cells"
            | "stall-iterations" => "7",
            "delta1" | "delta2" | "epsilon-peak" | "dynamic-until" => "0.5",
            "epsilon-centre" => "0.4",
            "alpha-offset" => "1.2",
            _ => "0.25",
        };
        // The colony's own rows, before the variants' (`variants` tests those).
        let names = AcoConfig::parameter_names();
        let first_variant = names.iter().position(|n| *n == "heuristic-decay").unwrap();
        assert_eq!(first_variant, 46);
        for name in &names[..first_variant] {
            let mut c = AcoConfig::ieaco();
            c.objective.energy = Some(crate::test_support::energy());
            let before = c.clone();
            c.set(name, value(name)).unwrap();
            if c == before && value(name) == "false" {
                c.set(name, "true").unwrap();
            }
            if name.starts_with("delta") && *name != "delta-rule" {
                c.delta1 = 0.5;
                c.delta2 = 0.5;
            }
            assert_ne!(c, before, "setting {name} changed nothing");
            c.validate().unwrap_or_else(|e| panic!("{name}: {e}"));
        }
        let mut c = AcoConfig::ieaco();
        c.set("max-steps", "12").unwrap();
        c.set("max-steps", "auto").unwrap();
        assert_eq!(c.max_steps, None);
    }

    #[test]
    fn unknown_parameters_are_refused_with_the_known_ones() {
        for key in ["ant", "population", "Alpha", ""] {
            let Err(ParamError { name, reason }) = AcoConfig::ieaco().set(key, "1") else {
                panic!("`{key}` must be refused");
            };
            assert_eq!(name, "parameter");
            assert!(reason.contains(&format!("`{key}`")), "{reason}");
            for known in AcoConfig::parameter_names() {
                assert!(reason.contains(known), "{reason}");
            }
        }
    }
}
