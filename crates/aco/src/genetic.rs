//! HGA-ACO's genetic step on each iteration's ant paths ("improved hybrid genetic algorithm –
//! ant colony optimization", *Computational Intelligence and Neuroscience* 2021, article
//! 8025730; only its abstract is public, so the operators are **Guessed**, see
//! `genetic_step`): fitness, crossover at a shared cell and mutation by re-routing a segment,
//! on paths as cell indices of the colony's topology. The options are in
//! [`crate::variants`].

use antnav_grid::path::remove_loops;
use rand::Rng;
use rand::rngs::ChaCha8Rng;

use crate::ranking::turns_and_heading_change;
use crate::topology::Topology;
use crate::variants::VariantConfig;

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
}
