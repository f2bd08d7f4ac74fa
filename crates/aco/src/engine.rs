//! The colony loop: K iterations of M ants, the pheromone update and the statistics.
//!
//! **Iteration k (1..=K).** α(k), β(k) (Eq. 10–11 or fixed), ε0(k) (Eq. 9) and the heuristic's
//! δ2(k) (Eq. 13) are fixed for the iteration; the M ants walk in parallel (rayon), each from
//! its own RNG stream; their walks are collected into a vector indexed by ant and everything
//! after that is sequential in ant order, so the result does not depend on the number of
//! threads. Then: the iteration's best ant by the ranking key (length, or R of Eq. 31 under
//! Sec. 4.6; ties go to the lowest ant index) updates the best so far; every ant that reached T
//! deposits `Q(k)/L` (or `Q(k)/R`) on each directed edge of its path (Eq. 5, L in cells; the
//! `deposit` option can restrict this to the iteration-best or best-so-far ant); the
//! field evaporates with ρ(k) and takes the deposits (Eq. 4, with Eq. 14–15 when dynamic); with
//! MMAS the field is clamped to the bounds of Eq. 17 computed from ρ(k) and the best length so
//! far (Eq. 16). Ants that fail deposit nothing and are counted. With `local-search-window`,
//! every successful ant's path is shortened (the `local_search` module) before the ranking
//! (`local-search-scope = iteration-best`: only the iteration's five shortest).
//! After the last iteration, `local-search-scope = final` shortens the returned path, then
//! `turn-smoothing` replaces it by a shortest path with the fewest turns within a band of it
//! (the `turns` module; never longer). With `stall-iterations = S` the run ends after
//! iteration k when the best path has not improved (a smaller key, or fewer turns at the same
//! key) in iterations k − S + 1..=k; the iterations it runs are exactly the first ones of the
//! run without the stop (the schedules still read K). It counts only once some ant has
//! reached T.
//!
//! **Randomness.** The plan's seed gives one ChaCha8 key (`seed_from_u64`); ant m of iteration k
//! uses that key with stream number `k << 32 | m` (ChaCha's 64-bit nonce), from word 0. Streams are independent
//! and fixed by (seed, k, m) alone.
//! HGA-ACO's genetic step (`genetic`) draws from stream `k << 32 | 0xFFFF_FFFF`, after the
//! walks, in one thread.

use antnav_plan::Stopped;
use std::sync::Mutex;

use antnav_grid::distance::distance_transform;
use rand::SeedableRng;
use rand::rngs::ChaCha8Rng;
use rayon::prelude::*;

use super::ant::{AntScratch, AntWalk, EtaMemo, EtaModel, Transition};
use super::config::{
    AcoConfig, DeltaAt, DeltaRule, DepositRule, LocalSearchScope, MmasRestart, TauMinRule,
    WeightCache,
};
use super::local_search::{BEST_ANTS, LocalSearch};
use super::pheromone::PheromoneField;
use super::schedule::{alpha_at, beta_at, epsilon0, q_at, rho_at, tau_bounds, tau_min_p_best};
use super::topology::Topology;
use super::variants::{self, Q0Rule, RhoRule};
use super::{genetic, pheromone, ranking, transition};
use antnav_grid::path::count_turns;
use antnav_metrics::PathMetrics;
use antnav_plan::stats::{convergence, iteration_stats};
use antnav_plan::{
    IterationSnapshot, PlanError, PlanObserver, PlanOutcome, PlanRequest, PlanStats,
    validate_request,
};

/// The RNG stream of ant `ant` in iteration `k`.
pub(crate) fn stream_id(k: usize, ant: usize) -> u64 {
    ((k as u64) << 32) | ant as u64
}

/// How ants are ranked and how much they deposit.
enum Ranking<'a> {
    /// By length (Eq. 5: `Q/L`).
    Length,
    /// By the objective R of Eq. 31 (Sec. 4.6: `Q/R`), with the clearance of every cell.
    Objective {
        clearance_m: Vec<f64>,
        config: &'a antnav_metrics::MetricsConfig,
    },
}

/// The best path so far.
struct Best {
    cells: Vec<u32>,
    dirs: Vec<u8>,
    key: f64,
    length_cells: f64,
    /// Its turns, when MAACO's length-then-turns comparison is on (0 otherwise).
    turns: usize,
}

/// True when `(key, turns)` ranks before `(other, other_turns)`: a smaller key, or the same
/// key and fewer turns (the turns are all 0 unless `tie-break-turns` is on).
fn better(key: f64, turns: usize, other: f64, other_turns: usize) -> bool {
    key < other || (key == other && turns < other_turns)
}

/// IAACO's reward and penalty: the iteration's best ant by key deposits `Q/L_best` more,
/// the worst `−Q/L_worst` (ties: the first ant). `keys` is NaN for failed ants.
fn best_worst_deposit(field: &mut PheromoneField, walks: &[AntWalk], keys: &[f64], q: f64) {
    let ok = || (0..walks.len()).filter(|&a| walks[a].succeeded());
    let best = ok().min_by(|&a, &b| keys[a].total_cmp(&keys[b]));
    let worst = ok().rev().max_by(|&a, &b| keys[a].total_cmp(&keys[b]));
    if let (Some(b), Some(w)) = (best, worst)
        && b != w
    {
        let (wb, ww) = (&walks[b], &walks[w]);
        deposit_path(field, &wb.cells, &wb.dirs, q / wb.length_cells());
        deposit_path(field, &ww.cells, &ww.dirs, -q / ww.length_cells());
    }
}

/// The bounds of the clamp with a floor on τ (`tau-floor`, 0: none): the larger lower bound.
fn with_floor(bounds: Option<(f64, f64)>, floor: f64) -> Option<(f64, f64)> {
    match bounds {
        _ if floor <= 0.0 => bounds,
        Some((lo, hi)) => Some((lo.max(floor), hi.max(floor))),
        None => Some((floor, f64::INFINITY)),
    }
}

/// Runs the colony of `config` on `request` (see the module docs).
pub(crate) fn run(
    config: &AcoConfig,
    request: &PlanRequest<'_>,
    seed: u64,
    observer: &mut dyn PlanObserver,
) -> Result<PlanOutcome, PlanError> {
    run_counting(config, request, seed, observer, &mut 0)
}

/// [`run`], adding the ant steps it takes to `steps` whatever the outcome (an error carries
/// no statistics; the `coarse` option counts the steps of lattice levels that fail).
pub(crate) fn run_counting(
    config: &AcoConfig,
    request: &PlanRequest<'_>,
    seed: u64,
    observer: &mut dyn PlanObserver,
    steps: &mut u64,
) -> Result<PlanOutcome, PlanError> {
    config.validate()?;
    validate_request(request)?;
    let grid = request.grid;
    let topo = Topology::new(grid, request.start, request.goal, request.diagonal);
    let vc = &config.variant;
    let mut field = if vc.line_pheromone {
        PheromoneField::from_node_values(
            &topo,
            &pheromone::line_pheromone_nodes(&topo, config.tau_initial),
        )
    } else {
        PheromoneField::new(&topo, config.tau_initial, config.nonuniform_pheromone)
    };
    if config.mmas_restart != MmasRestart::Off {
        field.keep_initial();
    }
    let eta = if config.multi_objective_heuristic {
        EtaModel::MultiObjective {
            turn: config.turn_angle,
            delta: config.delta_rule,
            delta1: config.delta1,
            delta2: config.delta2,
            angle_weight: config.angle_weight,
        }
    } else if vc.maaco_heuristic {
        EtaModel::Maaco {
            w_hmax: vc.w_hmax,
            w_hmin: vc.w_hmin,
            turn_weight: vc.turn_cost_weight,
        }
    } else {
        EtaModel::base(config.heuristic)
    };
    // IAACO's μ^λ ξ per edge, MAACO's candidate order per cell (variants only).
    let guide = vc.has_guide().then(|| {
        let half_cell_m = 0.5 * grid.resolution_m();
        let clearance_m: Vec<f64> = distance_transform(grid)
            .as_slice()
            .iter()
            .map(|d| d - half_cell_m)
            .collect();
        transition::guide_scores(&topo, vc, &clearance_m)
    });
    let candidate_order = (vc.candidate_limit > 0).then(|| transition::goal_direction_order(&topo));
    let ranking = if config.objective_ranking {
        let field = distance_transform(grid);
        Ranking::Objective {
            clearance_m: field.as_slice().to_vec(),
            config: &config.objective,
        }
    } else {
        Ranking::Length
    };
    let memoise = match config.weight_cache {
        WeightCache::Auto => topo.cells <= WeightCache::TABLE_MAX_CELLS,
        WeightCache::Table => true,
        WeightCache::OnDemand => false,
    };
    let mut memo = memoise.then(|| EtaMemo::new(topo.cells));
    // With the memo: `ln η` of every (cell, variant) when it does not depend on k (computed
    // in the first iteration), and the iteration's `α ln τ` per edge.
    let mut ln_eta_table: Vec<f64> = Vec::new();
    let mut alpha_ln_tau: Vec<f64> = Vec::new();
    let max_steps = config
        .max_steps
        .map_or(2 * topo.free_cells as u64, |s| s as u64);
    let (m, big_k) = (config.ants, config.iterations);
    let kf = big_k as f64;
    let key = ChaCha8Rng::seed_from_u64(seed).get_seed();
    let pool: Mutex<Vec<AntScratch>> = Mutex::new(Vec::new());
    let resolution_m = grid.resolution_m();
    // `a` of the p-best rule (only that rule reads it; a pass over every cell on large maps).
    let mean_choices = match config.tau_min_rule {
        TauMinRule::PBest => topo.mean_allowed_moves(),
        TauMinRule::FreeCells => 0.0,
    };

    let mut local_search = LocalSearch::new(config.local_search_window);
    let mut best: Option<Best> = None;
    // The last iteration that improved `best` (for `stall-iterations`).
    let mut improved_at = 0usize;
    // The walks of the current iteration, one per ant; their buffers are reused.
    let mut walks_buffer: Vec<AntWalk> = Vec::with_capacity(m);
    let mut iterations = Vec::with_capacity(big_k);
    let mut iteration_keys = Vec::with_capacity(big_k);
    let mut best_keys = Vec::with_capacity(big_k);
    let (mut steps_total, mut ants_failed, mut ants_total) = (0u64, 0u64, 0u64);

    for k in 1..=big_k {
        if request.budget.is_cancelled() {
            return Err(Stopped::Cancelled.into());
        }
        let kk = k as f64;
        let (alpha, beta) = if config.adaptive_exponents {
            (
                alpha_at(config.alpha, config.alpha_offset, kk, kf),
                beta_at(config.beta, kk, kf),
            )
        } else {
            (config.alpha, config.beta)
        };
        let beta = if vc.heuristic_decay {
            beta * super::schedule::heuristic_decay(kk, kf)
        } else {
            beta
        };
        // The pseudo-random proportional rule greedy with probability q0 is Eq. 8's ε-greedy
        // rule with ε0 = 1 − q0.
        let eps0 = match vc.q0_rule {
            Q0Rule::Off => config
                .epsilon_greedy
                .then(|| epsilon0(kk, kf, config.epsilon_peak, config.epsilon_centre)),
            Q0Rule::Fixed => Some(1.0 - vc.q0),
            Q0Rule::Decay => Some(1.0 - super::schedule::q0_decay(kk, kf, vc.q0)),
            Q0Rule::Piecewise => Some(1.0 - super::schedule::q0_piecewise(kk, kf, vc.q0)),
        };
        if let Some(m) = memo.as_mut() {
            // The memo holds β(k) ln η: refreshed every iteration.
            if eta.depends_on_iteration() {
                m.clear();
            } else {
                if ln_eta_table.is_empty() {
                    let t = Transition::new(
                        &topo, &field, alpha, beta, eta, eps0, kk, kf, max_steps, None,
                    );
                    ln_eta_table = t.ln_eta_table();
                }
                m.scale_from(&ln_eta_table, beta);
            }
            field.alpha_ln_tau_into(alpha, &mut alpha_ln_tau);
        }
        {
            let mut transition = Transition::new(
                &topo,
                &field,
                alpha,
                beta,
                eta,
                eps0,
                kk,
                kf,
                max_steps,
                memo.as_ref(),
            );
            transition.dead_end = config.dead_end;
            if memo.is_some() {
                transition.alpha_ln_tau = Some(&alpha_ln_tau);
                transition.memo_full = !eta.depends_on_iteration();
            }
            transition.delta_at_current = config.multi_objective_heuristic
                && config.delta_at == DeltaAt::Current
                && config.delta_rule != DeltaRule::Fixed;
            transition.guide = guide.as_deref();
            transition.candidates = candidate_order
                .as_deref()
                .map(|order| (order, vc.candidate_limit));
            walks_buffer.resize_with(m, AntWalk::default);
            walks_buffer
                .par_iter_mut()
                .enumerate()
                .for_each(|(ant, walk)| {
                    let mut rng = ChaCha8Rng::from_seed(key);
                    rng.set_stream(stream_id(k, ant));
                    let taken = pool.lock().ok().and_then(|mut p| p.pop());
                    let mut scratch = taken.unwrap_or_else(|| AntScratch::new(topo.cells));
                    transition.walk_into(&mut rng, &mut scratch, walk);
                    if let Ok(mut p) = pool.lock() {
                        p.push(scratch);
                    }
                });
        }
        if config.local_search_window > 0 {
            match config.local_search_scope {
                LocalSearchScope::Ants => local_search.improve_all(&topo, &mut walks_buffer),
                LocalSearchScope::IterationBest => {
                    local_search.improve_best(&topo, &mut walks_buffer, BEST_ANTS)
                }
                LocalSearchScope::Final => {}
            }
        }
        let walks = &walks_buffer;

        // Sequential reduction in ant order.
        let best_before = best.as_ref().map(|b| (b.key, b.turns));
        let mut lengths = Vec::with_capacity(m);
        let mut keys = Vec::with_capacity(m);
        // What `deposit = all` divides Q by: the key, except under the path index J (Q/L).
        let mut deposit_keys = Vec::with_capacity(m);
        // Turns per ant, for MAACO's length-then-turns comparison (0 otherwise).
        let mut turns = vec![0usize; m];
        let mut iteration_best: Option<(usize, f64)> = None;
        for (ant, w) in walks.iter().enumerate() {
            steps_total += w.steps;
            ants_total += 1;
            if !w.succeeded() {
                ants_failed += 1;
                keys.push(f64::NAN);
                continue;
            }
            let length = w.length_cells();
            let key = match &ranking {
                Ranking::Length if vc.path_index => {
                    ranking::path_index(length, &w.dirs, vc.k_length, vc.k_smooth, vc.k_energy)
                }
                Ranking::Length => length,
                Ranking::Objective {
                    clearance_m,
                    config,
                } => objective_of(&topo, grid, &w.cells, clearance_m, config)?,
            };
            if vc.tie_break_turns {
                turns[ant] = ranking::turns_and_heading_change(&w.dirs).0;
            }
            lengths.push(length);
            keys.push(key);
            deposit_keys.push(if vc.path_index { length } else { key });
            if iteration_best.is_none_or(|(b_ant, b)| better(key, turns[ant], b, turns[b_ant])) {
                iteration_best = Some((ant, key));
            }
        }
        if let Some((ant, key)) = iteration_best
            && best
                .as_ref()
                .is_none_or(|b| better(key, turns[ant], b.key, b.turns))
        {
            best = Some(Best {
                cells: walks[ant].cells.clone(),
                dirs: walks[ant].dirs.clone(),
                key,
                length_cells: walks[ant].length_cells(),
                turns: turns[ant],
            });
        }
        // HGA-ACO: the genetic step on this iteration's ant paths; its best child competes
        // for the best path and deposits below. Its draws come from a stream no ant uses.
        let offspring = if vc.genetic {
            let parents: Vec<&[u32]> = walks
                .iter()
                .filter(|w| w.succeeded())
                .map(|w| w.cells.as_slice())
                .collect();
            let mut rng = ChaCha8Rng::from_seed(key);
            rng.set_stream(stream_id(k, u32::MAX as usize));
            genetic::genetic_step(&topo, &parents, vc, &mut rng)
        } else {
            None
        };
        let mut iteration_best_key = iteration_best.map(|(_, key)| key);
        if let Some(child) = &offspring {
            let length = child.length_cells();
            let child_turns = ranking::turns_and_heading_change(&child.dirs).0;
            if iteration_best_key.is_none_or(|b| length < b) {
                iteration_best_key = Some(length);
            }
            if best
                .as_ref()
                .is_none_or(|b| better(length, child_turns, b.key, b.turns))
            {
                best = Some(Best {
                    cells: child.cells.clone(),
                    dirs: child.dirs.clone(),
                    key: length,
                    length_cells: length,
                    turns: child_turns,
                });
            }
        }
        iteration_keys.push(iteration_best_key);
        best_keys.push(best.as_ref().map(|b| b.key));
        if best.as_ref().map(|b| (b.key, b.turns)) != best_before {
            improved_at = k;
        }

        // Pheromone update (Eq. 4–5, 14–17).
        let (rho, q) = if config.dynamic_update {
            (
                rho_at(config.rho, kk, kf, config.dynamic_until),
                q_at(config.q, kk, kf, m, config.dynamic_until),
            )
        } else {
            (config.rho, config.q)
        };
        let rho = match (vc.rho_rule, &best) {
            (RhoRule::PathIndex, Some(b)) => super::schedule::rho_path_index(
                vc.rho_kappa,
                topo.d_st,
                b.key,
                variants::RHO_PATH_INDEX_MAX,
            ),
            _ => rho,
        };
        match config.deposit {
            DepositRule::All | DepositRule::Elitist => {
                let mut successful = deposit_keys.iter();
                for w in walks {
                    if w.succeeded()
                        && let Some(&key) = successful.next()
                    {
                        deposit_path(&mut field, &w.cells, &w.dirs, q / key);
                    }
                }
                if config.deposit == DepositRule::Elitist
                    && let Some(b) = &best
                {
                    let e = config.elitist_weight.unwrap_or(b.dirs.len() as f64);
                    deposit_path(&mut field, &b.cells, &b.dirs, e * q / b.key);
                }
            }
            DepositRule::IterationBest => {
                if let Some((ant, key)) = iteration_best {
                    deposit_path(&mut field, &walks[ant].cells, &walks[ant].dirs, q / key);
                }
            }
            DepositRule::BestSoFar => {
                if let Some(b) = &best {
                    deposit_path(&mut field, &b.cells, &b.dirs, q / b.key);
                }
            }
            DepositRule::Rank => {
                let w = config.rank_width;
                let mut ranked: Vec<usize> =
                    (0..walks.len()).filter(|&a| walks[a].succeeded()).collect();
                // Stable: ties keep the ant order.
                ranked.sort_by(|&a, &b| keys[a].total_cmp(&keys[b]));
                for (r, &ant) in ranked.iter().take(w - 1).enumerate() {
                    let weight = (w - 1 - r) as f64;
                    deposit_path(
                        &mut field,
                        &walks[ant].cells,
                        &walks[ant].dirs,
                        weight * q / keys[ant],
                    );
                }
                if let Some(b) = &best {
                    deposit_path(&mut field, &b.cells, &b.dirs, w as f64 * q / b.key);
                }
            }
            DepositRule::MmasSchedule => {
                let every = match k {
                    0..=25 => None,
                    26..=75 => Some(5),
                    76..=125 => Some(3),
                    126..=250 => Some(2),
                    _ => Some(1),
                };
                if every.is_some_and(|f| k % f == 0) {
                    if let Some(b) = &best {
                        deposit_path(&mut field, &b.cells, &b.dirs, q / b.key);
                    }
                } else if let Some((ant, key)) = iteration_best {
                    deposit_path(&mut field, &walks[ant].cells, &walks[ant].dirs, q / key);
                }
            }
        }
        if vc.best_worst {
            best_worst_deposit(&mut field, walks, &keys, q);
        }
        if let Some(child) = &offspring {
            deposit_path(
                &mut field,
                &child.cells,
                &child.dirs,
                q / child.length_cells(),
            );
        }
        let bounds = match (&best, config.mmas) {
            (Some(b), true) => {
                let (lo, hi) = tau_bounds(topo.d_st, rho, b.length_cells, topo.free_cells);
                let lo = match config.tau_min_rule {
                    TauMinRule::FreeCells => lo,
                    TauMinRule::PBest => {
                        tau_min_p_best(hi, config.p_best, b.dirs.len(), mean_choices)
                    }
                };
                Some((lo, hi))
            }
            _ => None,
        };
        let bounds = with_floor(bounds, vc.tau_floor);
        if k == 1
            && config.mmas_init_max
            && let Some((_, hi)) = bounds
        {
            field.scale(hi / config.tau_initial);
        }
        field.update(rho, bounds);
        if config.mmas_restart == MmasRestart::Branching
            && let (Some(b), Some(_)) = (&best, bounds)
            && field.branching_factor(&topo, &b.cells[..b.cells.len() - 1], 0.05) <= 1.0 + 1e-5
        {
            field.reset();
            field.update(0.0, bounds);
        }

        let stats = iteration_stats(
            k,
            &lengths,
            m,
            best.as_ref().map(|b| b.length_cells),
            resolution_m,
        );
        let iteration_best_path =
            iteration_best.map(|(ant, _)| to_coords(&topo, &walks[ant].cells));
        let best_path = best.as_ref().map(|b| to_coords(&topo, &b.cells));
        let pheromone = observer.wants_pheromone(k).then(|| field.per_cell(&topo));
        observer.on_iteration(&IterationSnapshot {
            stats: &stats,
            iteration_best_path: iteration_best_path.as_deref(),
            best_path: best_path.as_deref(),
            pheromone_per_cell: pheromone.as_deref(),
        });
        iterations.push(stats);
        if request.budget.is_spent(steps_total) {
            break;
        }
        if config.stall_iterations > 0
            && best.is_some()
            && k - improved_at >= config.stall_iterations
        {
            break;
        }
    }

    *steps += steps_total;
    let Some(best) = best else {
        if request.budget.is_spent(steps_total) {
            return Err(Stopped::BudgetExhausted {
                expanded: steps_total,
            }
            .into());
        }
        return Err(Stopped::NoAntSucceeded {
            iterations: iterations.len(),
            ants_failed,
        }
        .into());
    };
    let mut best = best;
    if config.local_search_window > 0 && config.local_search_scope == LocalSearchScope::Final {
        let mut walk = AntWalk::from_path(best.cells, best.dirs);
        super::local_search::improve_all(
            &topo,
            std::slice::from_mut(&mut walk),
            config.local_search_window,
        );
        best.length_cells = walk.length_cells();
        best.cells = walk.cells;
    }
    if config.turn_smoothing
        && let Some((cells, dirs)) =
            super::turns::fewest_turns(&topo, &best.cells, config.turn_band_cells)
    {
        best.length_cells = AntWalk::from_path(cells.clone(), dirs).length_cells();
        best.cells = cells;
    }
    let path = to_coords(&topo, &best.cells);
    Ok(PlanOutcome {
        turns: count_turns(&path),
        length_m: best.length_cells * resolution_m,
        path,
        stats: PlanStats {
            nodes_expanded: steps_total,
            iterations,
            convergence: Some(convergence(&iteration_keys, &best_keys)),
            ants_failed,
            ants_total,
        },
    })
}

/// Adds `amount` to every directed edge of a path (Eq. 5): the move `dirs[i]` out of
/// `cells[i]`.
fn deposit_path(field: &mut PheromoneField, cells: &[u32], dirs: &[u8], amount: f64) {
    for (&c, &d) in cells.iter().zip(dirs) {
        field.deposit(c as usize * 8 + d as usize, amount);
    }
}

fn to_coords(topo: &Topology, cells: &[u32]) -> Vec<antnav_grid::GridCoord> {
    cells.iter().map(|&c| topo.coord(c)).collect()
}

/// R of Eq. 31 for an ant's path (the time term is 0: the colony reads no clock).
fn objective_of(
    topo: &Topology,
    grid: &antnav_grid::OccupancyGrid,
    cells: &[u32],
    clearance_m: &[f64],
    config: &antnav_metrics::MetricsConfig,
) -> Result<f64, PlanError> {
    let path = to_coords(topo, cells);
    let w = topo.width;
    let metrics =
        PathMetrics::evaluate_with_clearance(&path, grid, |c| clearance_m[c.y * w + c.x], config)?;
    Ok(metrics.objective)
}
