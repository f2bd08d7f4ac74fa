//! The fewest-turns pass on the path a colony returns (`turn-smoothing`).
//!
//! Among the paths that stay within a band around the returned path (the cells within
//! Chebyshev distance `turn-band-cells` of one of its cells), the pass finds one that is
//! shortest (Eq. 18–19: straight moves 1, diagonal moves √2, under the request's diagonal
//! rule) and, among the shortest, has the fewest turns (`N_turn` of Eq. 24: every change of
//! direction between consecutive moves counts one). The returned path lies in its own band,
//! so the result is never longer than it, and when it is as long, it has no more turns.
//!
//! The search is Dijkstra over (cell, heading) states with the lexicographic cost (length,
//! turns): the state augmentation of turn-penalised shortest paths (Caldwell 1961, "On finding
//! minimum routes in a network with turn penalties", Commun. ACM 4(2); Winter 2002, "Modeling
//! costs of turns in route planning", GeoInformatica 6(4)), here with the turn count as a
//! second key rather than a penalty added to the length, so the length never grows. Lengths
//! are compared exactly as `a + b√2` with integer move counts (`a + b√2 = a' + b'√2` only when
//! `a = a'` and `b = b'`), so "as long" means the same counts of straight and diagonal moves.
//! No randomness; the result depends on the path, the map and the band alone. Ties between
//! equal (length, turns) go to the state popped first (lower band index, then heading).

use std::cmp::{Ordering, Reverse};
use std::collections::BinaryHeap;

use super::topology::{Topology, is_diagonal};

/// The cost of a partial path: straight moves, diagonal moves, turns; ordered by the exact
/// length `straight + diagonal √2`, then turns (also the `coarse` corridor search's key).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Cost {
    pub straight: u32,
    pub diagonal: u32,
    pub turns: u32,
}

/// The sign of `x + y√2` for integers, exactly.
fn sign_of(x: i64, y: i64) -> Ordering {
    match (x.cmp(&0), y.cmp(&0)) {
        (Ordering::Equal, o) | (o, Ordering::Equal) => o,
        (a, b) if a == b => a,
        // Opposite signs: compare x² with 2y².
        (Ordering::Greater, _) => (x * x).cmp(&(2 * y * y)),
        (Ordering::Less, _) => (2 * y * y).cmp(&(x * x)),
    }
}

impl Cost {
    /// Compares the lengths `straight + diagonal √2` exactly.
    fn cmp_length(&self, other: &Self) -> Ordering {
        sign_of(
            i64::from(self.straight) - i64::from(other.straight),
            i64::from(self.diagonal) - i64::from(other.diagonal),
        )
    }
}

impl Ord for Cost {
    fn cmp(&self, other: &Self) -> Ordering {
        self.cmp_length(other).then(self.turns.cmp(&other.turns))
    }
}

impl PartialOrd for Cost {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

/// No heading yet (the first move is not a turn).
const NO_HEADING: usize = 8;
/// States per cell: eight headings and none.
const HEADINGS: usize = 9;

/// The shortest path from the first to the last cell of `cells` within the band of
/// `band_cells` around them, with the fewest turns among the shortest (see the module docs):
/// its cells and moves (`MOVES` indices), or `None` when `cells` has fewer than two cells.
pub(crate) fn fewest_turns(
    topo: &Topology,
    cells: &[u32],
    band_cells: usize,
) -> Option<(Vec<u32>, Vec<u8>)> {
    let (&start, &goal) = (cells.first()?, cells.last()?);
    if cells.len() < 2 {
        return None;
    }
    let w = topo.width;
    let h = topo.cells / w;
    // Band cells get consecutive indices in the order they are first marked.
    let mut index = vec![u32::MAX; topo.cells];
    let mut band: Vec<u32> = Vec::new();
    let r = band_cells as isize;
    for &c in cells {
        let (x, y) = ((c as usize % w) as isize, (c as usize / w) as isize);
        for ny in (y - r).max(0)..=(y + r).min(h as isize - 1) {
            for nx in (x - r).max(0)..=(x + r).min(w as isize - 1) {
                let n = ny as usize * w + nx as usize;
                // Cells no move leaves are occupied (or walled in): only the path's own count.
                if index[n] == u32::MAX && (topo.allowed[n] != 0 || n == c as usize) {
                    index[n] = band.len() as u32;
                    band.push(n as u32);
                }
            }
        }
    }
    let states = band.len() * HEADINGS;
    let mut best: Vec<Option<Cost>> = vec![None; states];
    let mut parent = vec![u32::MAX; states];
    let mut heap: BinaryHeap<Reverse<(Cost, u32)>> = BinaryHeap::new();
    let s0 = index[start as usize] as usize * HEADINGS + NO_HEADING;
    let zero = Cost {
        straight: 0,
        diagonal: 0,
        turns: 0,
    };
    best[s0] = Some(zero);
    heap.push(Reverse((zero, s0 as u32)));
    let mut reached = None;
    while let Some(Reverse((cost, state))) = heap.pop() {
        let state = state as usize;
        if best[state].is_some_and(|b| cost > b) {
            continue;
        }
        let (b, heading) = (state / HEADINGS, state % HEADINGS);
        let c = band[b];
        if c == goal {
            reached = Some(state);
            break;
        }
        let mut allowed = topo.allowed[c as usize];
        while allowed != 0 {
            let dir = allowed.trailing_zeros() as usize;
            allowed &= allowed - 1;
            let n = topo.step(c, dir);
            let nb = index[n as usize];
            if nb == u32::MAX {
                continue;
            }
            let diagonal = u32::from(is_diagonal(dir));
            let next = Cost {
                straight: cost.straight + 1 - diagonal,
                diagonal: cost.diagonal + diagonal,
                turns: cost.turns + u32::from(heading != NO_HEADING && heading != dir),
            };
            let ns = nb as usize * HEADINGS + dir;
            if best[ns].is_none_or(|b| next < b) {
                best[ns] = Some(next);
                parent[ns] = state as u32;
                heap.push(Reverse((next, ns as u32)));
            }
        }
    }
    let mut state = reached?;
    let mut path = vec![goal];
    let mut dirs = Vec::new();
    while state != s0 {
        dirs.push((state % HEADINGS) as u8);
        state = parent[state] as usize;
        path.push(band[state / HEADINGS]);
    }
    path.reverse();
    dirs.reverse();
    Some((path, dirs))
}

#[cfg(test)]
mod tests {
    use super::*;
    use antnav_grid::CellState::{Free as F, Occupied as O};
    use antnav_grid::path::count_turns;
    use antnav_grid::{DiagonalRule, GridCoord, OccupancyGrid};

    fn coords(topo: &Topology, cells: &[u32]) -> Vec<GridCoord> {
        cells.iter().map(|&c| topo.coord(c)).collect()
    }

    fn length(dirs: &[u8]) -> f64 {
        dirs.iter()
            .map(|&d| {
                if is_diagonal(d as usize) {
                    std::f64::consts::SQRT_2
                } else {
                    1.0
                }
            })
            .sum()
    }

    #[test]
    fn exact_length_comparison() {
        // 3 + 0√2 against 1 + 1√2 = 2.414: longer. 1 + 2√2 = 3.83 against 4: shorter.
        assert_eq!(sign_of(2, -1), Ordering::Greater);
        assert_eq!(sign_of(-3, 2), Ordering::Less);
        assert_eq!(sign_of(0, 0), Ordering::Equal);
        assert_eq!(sign_of(-1, 0), Ordering::Less);
        let a = Cost {
            straight: 1,
            diagonal: 2,
            turns: 9,
        };
        let b = Cost {
            straight: 4,
            diagonal: 0,
            turns: 0,
        };
        assert!(a < b, "a shorter path ranks first, whatever its turns");
    }

    /// On an open 5×3 map a staircase from (0,0) to (4,2) (E, NE, E, NE: 3 turns) becomes a
    /// path of the same length 2 + 2√2 with one turn (NE, NE, E, E or E, E, NE, NE).
    #[test]
    fn a_staircase_becomes_one_turn() {
        let g = OccupancyGrid::from_rows_top_first(5, 3, 1.0, vec![F; 15]).unwrap();
        let topo = Topology::new(
            &g,
            GridCoord::new(0, 0),
            GridCoord::new(4, 2),
            DiagonalRule::NoCornerCutting,
        );
        // Row 0 is the bottom: (x, y) is cell y * 5 + x.
        let stairs = [0, 1, 7, 8, 14];
        assert_eq!(count_turns(&coords(&topo, &stairs)), 3);
        let (cells, dirs) = fewest_turns(&topo, &stairs, 1).unwrap();
        assert_eq!(count_turns(&coords(&topo, &cells)), 1);
        assert_eq!(length(&dirs), 2.0 + 2.0 * std::f64::consts::SQRT_2);
        assert_eq!((cells[0], *cells.last().unwrap()), (0, 14));
        // With a band of 0 the path can only use its own cells: 0-1 E, 1-7 NE, 7-8 E, 8-14 NE
        // has no shortcut with fewer turns inside {0, 1, 7, 8, 14}, so it stays.
        let (cells, _) = fewest_turns(&topo, &stairs, 0).unwrap();
        assert_eq!(cells, stairs);
    }

    /// Around a wall: the band keeps the path on its side; the turns it can save, it saves;
    /// a longer input comes back as short as the band allows.
    #[test]
    fn walls_and_bands_are_respected() {
        #[rustfmt::skip]
        let rows = vec![
            F, F, F, F, F, F,
            F, F, O, O, F, F,
            F, F, F, F, F, F,
        ];
        let g = OccupancyGrid::from_rows_top_first(6, 3, 1.0, rows).unwrap();
        let rule = DiagonalRule::NoCornerCutting;
        let topo = Topology::new(&g, GridCoord::new(0, 1), GridCoord::new(5, 1), rule);
        // Over the top row (y = 2, cells 12..17) from (0,1)=6 to (5,1)=11: up, along, down.
        // 6 -> 12 (N) -> 13 .. 16 (E) -> 17 (E) -> 11 (S): 2 turns, length 7.
        let top = [6, 12, 13, 14, 15, 16, 17, 11];
        let (cells, dirs) = fewest_turns(&topo, &top, 0).unwrap();
        // (1,1) and (0,2) are free, so NE from (0,1) to (1,2) is allowed: within its own
        // cells 6 -> 13 -> 14 -> 15 -> 16 -> 11 (NE, E, E, E, SE) is 3 + 2√2 = 5.83.
        assert!(length(&dirs) < 7.0);
        assert!(cells.iter().all(|c| top.contains(c)));
        assert_eq!(count_turns(&coords(&topo, &cells)), 2);
        // The bottom row is as short; a band of 2 reaches it, but no path is shorter than
        // 3 + 2√2 and none has fewer than 2 turns, so length and turns stay.
        let (wide, wide_dirs) = fewest_turns(&topo, &top, 2).unwrap();
        assert_eq!(length(&wide_dirs), length(&dirs));
        assert_eq!(count_turns(&coords(&topo, &wide)), 2);
        for c in &wide {
            assert!(g.is_free(topo.coord(*c)));
        }
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(300))]

        /// On random maps and random self-avoiding walks: the result joins the same ends by
        /// allowed moves (so free cells and the diagonal rule) inside the band, repeats no
        /// cell, is never longer, and when as long has no more turns.
        #[test]
        fn never_longer_and_only_allowed_moves(seed in 0u64..u64::MAX, band in 0usize..4) {
            use rand::{RngExt, SeedableRng};
            let mut rng = rand::rngs::ChaCha8Rng::seed_from_u64(seed);
            let (w, h) = (rng.random_range(2..14usize), rng.random_range(2..14usize));
            let density = rng.random_range(0.0..0.4);
            let rows = (0..w * h)
                .map(|_| if rng.random_bool(density) { O } else { F })
                .collect();
            let g = OccupancyGrid::from_rows_top_first(w, h, 1.0, rows).unwrap();
            let free: Vec<GridCoord> = (0..w * h)
                .map(|i| GridCoord::new(i % w, i / w))
                .filter(|&c| g.is_free(c))
                .collect();
            if free.is_empty() {
                return Ok(());
            }
            let rule = if rng.random_bool(0.5) {
                DiagonalRule::NoCornerCutting
            } else {
                DiagonalRule::CornerCutting
            };
            let s = free[rng.random_range(0..free.len())];
            let topo = Topology::new(&g, s, s, rule);
            let mut cells = vec![(s.y * w + s.x) as u32];
            let mut dirs = Vec::new();
            for _ in 0..rng.random_range(1..60usize) {
                let c = *cells.last().unwrap();
                let options: Vec<usize> = (0..8)
                    .filter(|&d| topo.allowed[c as usize] & (1 << d) != 0)
                    .filter(|&d| !cells.contains(&topo.step(c, d)))
                    .collect();
                if options.is_empty() {
                    break;
                }
                let d = options[rng.random_range(0..options.len())];
                cells.push(topo.step(c, d));
                dirs.push(d as u8);
            }
            let Some((got, got_dirs)) = fewest_turns(&topo, &cells, band) else {
                proptest::prop_assert!(cells.len() < 2);
                return Ok(());
            };
            proptest::prop_assert_eq!(got.first(), cells.first());
            proptest::prop_assert_eq!(got.last(), cells.last());
            proptest::prop_assert_eq!(got_dirs.len() + 1, got.len());
            for (k, &d) in got_dirs.iter().enumerate() {
                proptest::prop_assert!(topo.allowed[got[k] as usize] & (1 << d) != 0);
                proptest::prop_assert_eq!(topo.step(got[k], d as usize), got[k + 1]);
            }
            let mut sorted = got.clone();
            sorted.sort_unstable();
            sorted.dedup();
            proptest::prop_assert_eq!(sorted.len(), got.len(), "a cell repeats");
            for &c in &got {
                let (cx, cy) = (c as usize % w, c as usize / w);
                let near = cells.iter().any(|&p| {
                    let (px, py) = (p as usize % w, p as usize / w);
                    cx.abs_diff(px) <= band && cy.abs_diff(py) <= band
                });
                proptest::prop_assert!(near, "cell {} is outside the band", c);
            }
            let (before, after) = (length(&dirs), length(&got_dirs));
            proptest::prop_assert!(after <= before + 1e-9, "{} > {}", after, before);
            if after > before - 1e-9 {
                proptest::prop_assert!(
                    count_turns(&coords(&topo, &got)) <= count_turns(&coords(&topo, &cells))
                );
            }
        }
    }
}
