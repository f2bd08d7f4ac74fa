//! Local search on ant paths: exact shortening within a small window of the grid.
//!
//! The usual ACO + local search hybrid (Dorigo & Stützle 2004, *Ant Colony Optimization*,
//! Sec. 2.4.5 and 3.7.2; Stützle & Hoos 2000 run MMAS with 2-opt and 3-opt): every ant's
//! path is improved before the pheromone update, and the improved path is what is ranked and
//! deposited. On a grid the neighbourhood is a window of the path: for the cells
//! `p[i] .. p[i + w]` (w = `local-search-window` moves), the shortest path between `p[i]` and
//! `p[i + w]` through the cells of their bounding box grown by one cell (under the request's
//! diagonal rule, Dijkstra with step costs 1 and √2, Eq. 18–19) replaces the segment when it
//! is shorter. Windows start every w/2 moves; passes repeat until one changes nothing (at most
//! [`MAX_PASSES`]). Loops the splice may close are cut (only shortening the path), so the
//! result never repeats a cell. No randomness: the result depends on the path alone.
//!
//! A window skips its search when the segment is already as short as the octile distance
//! between its ends (no path can be shorter), which is most windows on a good path.

use std::cmp::Reverse;
use std::collections::BinaryHeap;

use rayon::prelude::*;

use super::ant::AntWalk;
use super::topology::{Topology, is_diagonal};

/// Passes over a path at most.
pub(crate) const MAX_PASSES: usize = 4;

/// Tolerance of the length comparison (cells).
const EPS: f64 = 1e-9;

/// Reusable buffers (one per thread).
#[derive(Debug, Default)]
pub(crate) struct LocalSearchScratch {
    /// Position + 1 of a cell in the path being cleaned of loops (0: not in it), per cell.
    pos: Vec<u32>,
    dist: Vec<f64>,
    parent: Vec<u32>,
    heap: BinaryHeap<Reverse<(u64, u32)>>,
    cells: Vec<u32>,
    segment: Vec<u32>,
}

/// Shortens every successful walk (in parallel; each result depends on its walk alone).
pub(crate) fn improve_all(topo: &Topology, walks: &mut [AntWalk], window: usize) {
    walks
        .par_iter_mut()
        .for_each_init(LocalSearchScratch::default, |s, w| {
            shorten(topo, w, window, s);
        });
}

/// Cost of a move (cells).
fn step_cost(dir: usize) -> f64 {
    if is_diagonal(dir) {
        std::f64::consts::SQRT_2
    } else {
        1.0
    }
}

/// The octile distance between two cells (cells): a lower bound on any path between them.
fn octile(topo: &Topology, a: u32, b: u32) -> f64 {
    let w = topo.width as i64;
    let (ax, ay) = (a as i64 % w, a as i64 / w);
    let (bx, by) = (b as i64 % w, b as i64 / w);
    let (dx, dy) = ((ax - bx).abs(), (ay - by).abs());
    let (lo, hi) = (dx.min(dy), dx.max(dy));
    lo as f64 * std::f64::consts::SQRT_2 + (hi - lo) as f64
}

/// The direction of the allowed move `a → b`, if there is one.
fn dir_between(topo: &Topology, a: u32, b: u32) -> Option<u8> {
    let row = &topo.neighbours[a as usize * 8..a as usize * 8 + 8];
    row.iter().position(|&j| j == b).map(|d| d as u8)
}

/// Shortens `walk` in place (see the module docs); returns whether it changed.
pub(crate) fn shorten(
    topo: &Topology,
    walk: &mut AntWalk,
    window: usize,
    s: &mut LocalSearchScratch,
) -> bool {
    if !walk.succeeded() || window < 2 || walk.cells.len() < 3 {
        return false;
    }
    if s.pos.len() != topo.cells {
        s.pos = vec![0; topo.cells];
    }
    let mut changed = false;
    for _ in 0..MAX_PASSES {
        let mut pass_changed = false;
        let mut i = 0;
        let stride = (window / 2).max(1);
        while i + 1 < walk.cells.len() {
            let j = (i + window).min(walk.cells.len() - 1);
            if j >= i + 2 && improve_window(topo, walk, i, j, s) {
                pass_changed = true;
            }
            i += stride;
        }
        changed |= pass_changed;
        if !pass_changed {
            break;
        }
    }
    if changed {
        remove_loops(topo, walk, s);
    }
    changed
}

/// Replaces `cells[i..=j]` by the shortest path between its ends in their bounding box grown
/// by one cell, when that is shorter.
fn improve_window(
    topo: &Topology,
    walk: &mut AntWalk,
    i: usize,
    j: usize,
    s: &mut LocalSearchScratch,
) -> bool {
    let (a, b) = (walk.cells[i], walk.cells[j]);
    let current: f64 = walk.dirs[i..j].iter().map(|&d| step_cost(d as usize)).sum();
    if current <= octile(topo, a, b) + EPS {
        return false;
    }
    let w = topo.width;
    let h = topo.cells / w;
    let (mut x0, mut y0, mut x1, mut y1) = (usize::MAX, usize::MAX, 0, 0);
    for &c in &walk.cells[i..=j] {
        let (x, y) = (c as usize % w, c as usize / w);
        x0 = x0.min(x);
        y0 = y0.min(y);
        x1 = x1.max(x);
        y1 = y1.max(y);
    }
    let (x0, y0) = (x0.saturating_sub(1), y0.saturating_sub(1));
    let (x1, y1) = ((x1 + 1).min(w - 1), (y1 + 1).min(h - 1));
    let bw = x1 - x0 + 1;
    let n = bw * (y1 - y0 + 1);
    let local = |c: u32| -> Option<usize> {
        let (x, y) = (c as usize % w, c as usize / w);
        (x >= x0 && x <= x1 && y >= y0 && y <= y1).then(|| (y - y0) * bw + (x - x0))
    };
    s.dist.clear();
    s.dist.resize(n, f64::INFINITY);
    s.parent.clear();
    s.parent.resize(n, u32::MAX);
    s.heap.clear();
    let (Some(la), Some(lb)) = (local(a), local(b)) else {
        return false;
    };
    s.dist[la] = 0.0;
    s.heap.push(Reverse((0, a)));
    while let Some(Reverse((dbits, c))) = s.heap.pop() {
        let lc = local(c).unwrap_or(usize::MAX);
        let d = f64::from_bits(dbits);
        if lc == usize::MAX || d > s.dist[lc] {
            continue;
        }
        if c == b {
            break;
        }
        for dir in 0..8 {
            let nb = topo.neighbours[c as usize * 8 + dir];
            if nb as usize >= topo.cells {
                continue;
            }
            let Some(ln) = local(nb) else { continue };
            let nd = d + step_cost(dir);
            if nd + EPS < s.dist[ln] {
                s.dist[ln] = nd;
                s.parent[ln] = c;
                // Non-negative f64s order like their bits.
                s.heap.push(Reverse((nd.to_bits(), nb)));
            }
        }
    }
    if s.dist[lb] + EPS >= current {
        return false;
    }
    s.segment.clear();
    let mut c = b;
    while c != a {
        s.segment.push(c);
        let Some(lc) = local(c) else { return false };
        c = s.parent[lc];
        if c == u32::MAX {
            return false;
        }
    }
    s.segment.push(a);
    s.segment.reverse();
    let mut dirs = Vec::with_capacity(s.segment.len() - 1);
    for pair in s.segment.windows(2) {
        match dir_between(topo, pair[0], pair[1]) {
            Some(d) => dirs.push(d),
            None => return false,
        }
    }
    walk.cells.splice(i..=j, s.segment.iter().copied());
    walk.dirs.splice(i..j, dirs);
    true
}

/// Cuts the loops of a path (a cell visited twice keeps its first visit and drops the loop
/// between), then recounts its moves.
fn remove_loops(topo: &Topology, walk: &mut AntWalk, s: &mut LocalSearchScratch) {
    s.cells.clear();
    for &c in &walk.cells {
        let p = s.pos[c as usize];
        if p != 0 {
            for &dropped in &s.cells[p as usize..] {
                s.pos[dropped as usize] = 0;
            }
            s.cells.truncate(p as usize);
        } else {
            s.cells.push(c);
            s.pos[c as usize] = s.cells.len() as u32;
        }
    }
    for &c in &s.cells {
        s.pos[c as usize] = 0;
    }
    if s.cells.len() != walk.cells.len() {
        walk.dirs.clear();
        for pair in s.cells.windows(2) {
            // Consecutive cells of a loop-free cut stay neighbours: the cell after a cut loop
            // followed the same cell.
            if let Some(d) = dir_between(topo, pair[0], pair[1]) {
                walk.dirs.push(d);
            }
        }
        std::mem::swap(&mut walk.cells, &mut s.cells);
    }
    let diagonal = walk.dirs.iter().filter(|&&d| d & 1 == 1).count() as u32;
    walk.diagonal = diagonal;
    walk.straight = walk.dirs.len() as u32 - diagonal;
}

#[cfg(test)]
mod tests {
    use super::*;
    use antnav_grid::CellState::{Free as F, Occupied as O};
    use antnav_grid::{DiagonalRule, GridCoord, OccupancyGrid};

    fn walk_of(topo: &Topology, cells: Vec<u32>) -> AntWalk {
        let dirs: Vec<u8> = cells
            .windows(2)
            .map(|p| dir_between(topo, p[0], p[1]).unwrap())
            .collect();
        let diagonal = dirs.iter().filter(|&&d| d & 1 == 1).count() as u32;
        AntWalk {
            straight: dirs.len() as u32 - diagonal,
            diagonal,
            steps: dirs.len() as u64,
            cells,
            dirs,
        }
    }

    /// A detour on an open 5×3 map becomes the straight row; a wall it must keep is kept.
    #[test]
    fn detours_are_cut_and_walls_respected() {
        #[rustfmt::skip]
        let rows = vec![
            F, F, F, F, F,
            F, F, O, F, F,
            F, F, F, F, F,
        ];
        let g = OccupancyGrid::from_rows_top_first(5, 3, 1.0, rows).unwrap();
        let rule = DiagonalRule::NoCornerCutting;
        let topo = Topology::new(&g, GridCoord::new(0, 0), GridCoord::new(4, 0), rule);
        // Row 0 is the bottom: cells 0..5. The detour goes up to row 2 and back down.
        let detour = vec![0, 5, 10, 11, 12, 13, 14, 9, 4];
        let mut walk = walk_of(&topo, detour);
        let mut s = LocalSearchScratch::default();
        assert!(shorten(&topo, &mut walk, 8, &mut s));
        assert_eq!(walk.cells, vec![0, 1, 2, 3, 4]);
        assert_eq!((walk.straight, walk.diagonal), (4, 0));
        // Around the wall at (2, 1) from (0, 1) to (4, 1): the best way is 2 + 2√2 = 4.83
        // (over the top row, diagonals at both ends); a path already that long is left as it is.
        let topo = Topology::new(&g, GridCoord::new(0, 1), GridCoord::new(4, 1), rule);
        let mut walk = walk_of(&topo, vec![5, 11, 12, 13, 9]);
        assert!(!shorten(&topo, &mut walk, 8, &mut s));
        assert_eq!(walk.length_cells(), 2.0 + 2.0 * std::f64::consts::SQRT_2);
        // A longer way round (up and over row 2 with straight moves) is shortened to it.
        let mut walk = walk_of(&topo, vec![5, 10, 11, 12, 13, 14, 9]);
        assert!(shorten(&topo, &mut walk, 8, &mut s));
        assert!((walk.length_cells() - (2.0 + 2.0 * std::f64::consts::SQRT_2)).abs() < 1e-12);
        assert!(!walk.cells.contains(&7));
        assert_eq!(walk.dirs.len(), walk.cells.len() - 1);
    }

    #[test]
    fn loops_are_cut() {
        let g = OccupancyGrid::from_rows_top_first(3, 3, 1.0, vec![F; 9]).unwrap();
        let topo = Topology::new(
            &g,
            GridCoord::new(0, 0),
            GridCoord::new(2, 0),
            DiagonalRule::NoCornerCutting,
        );
        let mut walk = walk_of(&topo, vec![0, 1, 4, 3, 1, 2]);
        let mut s = LocalSearchScratch {
            pos: vec![0; topo.cells],
            ..Default::default()
        };
        remove_loops(&topo, &mut walk, &mut s);
        assert_eq!(walk.cells, vec![0, 1, 2]);
        assert_eq!(walk.dirs.len(), 2);
        assert!(s.pos.iter().all(|&p| p == 0));
    }
}
