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
//! **Cost.** What a window does depends on its cells alone, and what a path becomes on its
//! cells alone, so both are memoised, neither changing any result:
//!
//! - a window whose segment is already as short as the octile distance between its ends (no
//!   path can be shorter) skips its search; most windows of a good path do;
//! - [`LocalSearch`] keeps, over the iterations of one plan, the outcome of every path it has
//!   shortened (late in a run most ants walk the same few paths), and within an iteration
//!   shortens a path that several ants walked once;
//! - each worker's [`LocalSearchScratch`] keeps what every window search found, keyed by the
//!   window's two ends and its box: the shortest path within a box does not depend on the
//!   segment that asked, so another segment with the same ends and box (in a later pass, or
//!   on another ant's path) costs a look-up. A search that stopped early (no path could beat
//!   its segment) leaves a lower bound, which answers every segment no longer than it.
//!
//! The path memo is keyed by a hash of the cells and confirmed by comparing the cells in full,
//! the window memo by its ends and box; each is emptied when it holds [`MEMO_MAX_CELLS`]
//! cells, the window memo also at [`BOX_MEMO_MAX_ENTRIES`] entries (about 16 MiB). The
//! window search works on arrays of the window's box (a few hundred cells, rows a power of
//! two apart so a cell's place in the box needs no division), leaves out the cells that
//! cannot lie on a shorter path (see [`search_window`]; no outcome changes) and allocates
//! nothing once its buffers have grown.
//!
//! `local-search-scope = iteration-best` shortens only the [`BEST_ANTS`] shortest successful
//! paths of each iteration (ties: the lower ant index), a cheaper scope than every ant.

use std::cmp::Reverse;
use std::collections::{BinaryHeap, HashMap};
use std::hash::{BuildHasherDefault, Hasher};
use std::sync::Mutex;

use antnav_grid::MOVES;
use rayon::prelude::*;

use super::ant::AntWalk;
use super::topology::{Topology, is_diagonal};

/// Passes over a path at most.
pub(crate) const MAX_PASSES: usize = 4;

/// Paths `local-search-scope = iteration-best` shortens per iteration: the five ants of the
/// rank deposit below the best (`rank-width − 1` with the original w = 6).
pub(crate) const BEST_ANTS: usize = 5;

/// Tolerance of the length comparison (cells).
const EPS: f64 = 1e-9;

/// A memo is emptied when its keys and results reach this many cells (16 MiB of cells).
pub(crate) const MEMO_MAX_CELLS: usize = 1 << 22;

/// The window memo is emptied when it holds this many entries (about 64 bytes each).
pub(crate) const BOX_MEMO_MAX_ENTRIES: usize = 1 << 18;

/// A hasher that passes on the `u64` it is given (the keys are already mixed hashes).
#[derive(Debug, Default, Clone, Copy)]
struct PassThrough(u64);

impl Hasher for PassThrough {
    fn finish(&self) -> u64 {
        self.0
    }
    fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.0 = (self.0.rotate_left(8) ^ u64::from(b)).wrapping_mul(MIX);
        }
    }
    fn write_u64(&mut self, x: u64) {
        self.0 = x;
    }
}

/// The odd multiplier of the cell hash (2^64 / φ).
const MIX: u64 = 0x9E37_79B9_7F4A_7C15;

/// A hash of a cell sequence (multiply-rotate over the cells, then a final mix).
fn hash_cells(cells: &[u32]) -> u64 {
    let mut h = cells.len() as u64;
    for &c in cells {
        h = (h.rotate_left(5) ^ u64::from(c)).wrapping_mul(MIX);
    }
    h ^ (h >> 29)
}

/// One memo entry: the key's cells, and the cells and moves it turns into (`None`: unchanged).
#[derive(Debug, Clone, Copy)]
struct Entry {
    key: (u32, u32),
    result: Option<(u32, u32, u32)>,
    /// The previous entry with the same hash (`u32::MAX`: none).
    next: u32,
}

/// Outcomes keyed by a cell sequence, with their cells in two arenas.
#[derive(Debug, Default)]
struct Memo {
    heads: HashMap<u64, u32, BuildHasherDefault<PassThrough>>,
    entries: Vec<Entry>,
    cells: Vec<u32>,
    dirs: Vec<u8>,
}

impl Memo {
    /// The outcome stored for `key` (hash `h`): `Some(None)` unchanged, `Some(Some(..))` the
    /// cells and moves it becomes, `None` not stored.
    fn get(&self, h: u64, key: &[u32]) -> Option<Option<(&[u32], &[u8])>> {
        let mut e = *self.heads.get(&h)?;
        while e != u32::MAX {
            let entry = &self.entries[e as usize];
            let (k0, kn) = (entry.key.0 as usize, entry.key.1 as usize);
            if &self.cells[k0..k0 + kn] == key {
                return Some(entry.result.map(|(c0, cn, d0)| {
                    let (c0, cn, d0) = (c0 as usize, cn as usize, d0 as usize);
                    (&self.cells[c0..c0 + cn], &self.dirs[d0..d0 + cn - 1])
                }));
            }
            e = entry.next;
        }
        None
    }

    /// Stores the outcome of `key` (hash `h`), emptying the memo first when it is full.
    fn insert(&mut self, h: u64, key: &[u32], result: Option<(&[u32], &[u8])>) {
        let added = key.len() + result.map_or(0, |(c, _)| c.len());
        if self.cells.len() + added > MEMO_MAX_CELLS || self.entries.len() >= u32::MAX as usize {
            self.heads.clear();
            self.entries.clear();
            self.cells.clear();
            self.dirs.clear();
            if added > MEMO_MAX_CELLS {
                return;
            }
        }
        let k0 = self.cells.len() as u32;
        self.cells.extend_from_slice(key);
        let result = result.map(|(c, d)| {
            let (c0, d0) = (self.cells.len() as u32, self.dirs.len() as u32);
            self.cells.extend_from_slice(c);
            self.dirs.extend_from_slice(d);
            (c0, c.len() as u32, d0)
        });
        let index = self.entries.len() as u32;
        let next = self.heads.insert(h, index).unwrap_or(u32::MAX);
        self.entries.push(Entry {
            key: (k0, key.len() as u32),
            result,
            next,
        });
    }
}

/// Reusable buffers of one worker, with its memo of windows.
#[derive(Debug, Default)]
pub(crate) struct LocalSearchScratch {
    /// Position + 1 of a cell in the path being cleaned of loops (0: not in it), per cell.
    pos: Vec<u32>,
    /// Per cell of the window's box: the best distance so far (cells).
    dist: Vec<f64>,
    /// Per cell of the window's box: the move from its predecessor (read only for cells
    /// that have one).
    parent_dir: Vec<u8>,
    /// `distance bits << 32 | box index`: box indices are row-major like cell indices, so the
    /// order of the queue is that of `(distance, cell)`.
    heap: BinaryHeap<Reverse<u128>>,
    cells: Vec<u32>,
    segment: Vec<u32>,
    segment_dirs: Vec<u8>,
    boxes: BoxMemo,
}

/// What one iteration does with a walk.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Task {
    /// Nothing (failed, too short, not in scope, or taken from the memo).
    Skip,
    /// Shorten it; its cells before are at `inputs[start..start + len]`.
    Shorten { start: usize, len: usize },
    /// Copy the outcome of the walk with this index (the same cells).
    Copy(usize),
}

/// The local search of one plan, with its memo of paths over the iterations.
#[derive(Debug)]
pub(crate) struct LocalSearch {
    window: usize,
    paths: Memo,
    /// Workers' scratch, reused over the iterations.
    pool: Mutex<Vec<LocalSearchScratch>>,
    /// The window searches of every worker in the iterations so far (read-only while the
    /// workers run; their own memos are merged into it after each iteration, so a window
    /// is searched once whichever worker meets it).
    boxes: BoxMemo,
    tasks: Vec<Task>,
    hashes: Vec<u64>,
    /// This iteration's first walk per hash of its cells.
    firsts: HashMap<u64, usize, BuildHasherDefault<PassThrough>>,
    /// The cells of the walks to shorten, before.
    inputs: Vec<u32>,
    /// Indices of the walks in scope (`iteration-best`).
    order: Vec<usize>,
}

impl LocalSearch {
    /// A local search with windows of `window` moves.
    pub fn new(window: usize) -> Self {
        Self {
            window,
            paths: Memo::default(),
            pool: Mutex::new(Vec::new()),
            boxes: BoxMemo::default(),
            tasks: Vec::new(),
            hashes: Vec::new(),
            firsts: HashMap::default(),
            inputs: Vec::new(),
            order: Vec::new(),
        }
    }

    /// Shortens every successful walk (in parallel; each result depends on its walk alone).
    pub fn improve_all(&mut self, topo: &Topology, walks: &mut [AntWalk]) {
        self.improve(topo, walks, None);
    }

    /// Shortens the `k` shortest successful walks (ties: the lower index) and leaves the
    /// others as they are.
    pub fn improve_best(&mut self, topo: &Topology, walks: &mut [AntWalk], k: usize) {
        self.improve(topo, walks, Some(k));
    }

    fn improve(&mut self, topo: &Topology, walks: &mut [AntWalk], best: Option<usize>) {
        let n = walks.len();
        self.tasks.clear();
        self.tasks.resize(n, Task::Skip);
        self.hashes.clear();
        self.hashes.resize(n, 0);
        self.firsts.clear();
        self.inputs.clear();
        self.order.clear();
        let mut order = std::mem::take(&mut self.order);
        order.extend((0..n).filter(|&a| walks[a].succeeded()));
        if let Some(k) = best {
            // Stable: ties keep the ant order.
            order.sort_by(|&a, &b| walks[a].length_cells().total_cmp(&walks[b].length_cells()));
            order.truncate(k);
        }
        // Sequential, in ant order: memo hits, repeats within the iteration, the rest.
        for &a in &order {
            if !eligible(&walks[a], self.window) {
                continue;
            }
            let h = hash_cells(&walks[a].cells);
            self.hashes[a] = h;
            if let Some(outcome) = self.paths.get(h, &walks[a].cells) {
                if let Some((cells, dirs)) = outcome {
                    set_path(&mut walks[a], cells, dirs);
                }
                continue;
            }
            match self.firsts.get(&h) {
                Some(&first) if walks[first].cells == walks[a].cells => {
                    self.tasks[a] = Task::Copy(first);
                }
                Some(_) => self.tasks[a] = self.input_of(&walks[a]),
                None => {
                    self.firsts.insert(h, a);
                    self.tasks[a] = self.input_of(&walks[a]);
                }
            }
        }
        self.order = order;
        let (window, pool, tasks, shared) = (self.window, &self.pool, &self.tasks, &self.boxes);
        walks
            .par_iter_mut()
            .zip(tasks.par_iter())
            .filter(|(_, t)| matches!(t, Task::Shorten { .. }))
            .for_each(|(w, _)| {
                let taken = pool.lock().ok().and_then(|mut p| p.pop());
                let mut s = taken.unwrap_or_default();
                shorten_with(topo, w, window, &mut s, shared);
                if let Ok(mut p) = pool.lock() {
                    p.push(s);
                }
            });
        // What the workers searched, for every worker of the next iterations.
        if let Ok(pool) = self.pool.get_mut() {
            for s in pool.iter_mut() {
                self.boxes.absorb(&mut s.boxes);
            }
        }
        for a in 0..n {
            match self.tasks[a] {
                Task::Skip => {}
                Task::Shorten { start, len } => {
                    let before = &self.inputs[start..start + len];
                    let w = &walks[a];
                    let result = (w.cells != before).then_some((&w.cells[..], &w.dirs[..]));
                    self.paths.insert(self.hashes[a], before, result);
                }
                Task::Copy(first) => {
                    let (head, tail) = walks.split_at_mut(a);
                    let (from, to) = (&head[first], &mut tail[0]);
                    if from.cells != to.cells {
                        set_path(to, &from.cells, &from.dirs);
                    }
                }
            }
        }
    }

    /// Saves the cells of `walk` before it is shortened.
    fn input_of(&mut self, walk: &AntWalk) -> Task {
        let start = self.inputs.len();
        self.inputs.extend_from_slice(&walk.cells);
        Task::Shorten {
            start,
            len: walk.cells.len(),
        }
    }
}

/// True when `shorten` can change `walk`.
fn eligible(walk: &AntWalk, window: usize) -> bool {
    walk.succeeded() && window >= 2 && walk.cells.len() >= 3
}

/// Gives `walk` the path `cells` with the moves `dirs` and recounts its moves (as `shorten`
/// leaves a path it changed).
fn set_path(walk: &mut AntWalk, cells: &[u32], dirs: &[u8]) {
    walk.cells.clear();
    walk.cells.extend_from_slice(cells);
    walk.dirs.clear();
    walk.dirs.extend_from_slice(dirs);
    count_moves(walk);
}

fn count_moves(walk: &mut AntWalk) {
    let diagonal = walk.dirs.iter().filter(|&&d| d & 1 == 1).count() as u32;
    walk.diagonal = diagonal;
    walk.straight = walk.dirs.len() as u32 - diagonal;
}

/// Shortens every successful walk of `walks` once (no memo kept beyond the call).
pub(crate) fn improve_all(topo: &Topology, walks: &mut [AntWalk], window: usize) {
    LocalSearch::new(window).improve_all(topo, walks);
}

/// Cost of a move (cells).
fn step_cost(dir: usize) -> f64 {
    if is_diagonal(dir) {
        std::f64::consts::SQRT_2
    } else {
        1.0
    }
}

/// The direction of the allowed move `a → b`, if there is one.
fn dir_between(topo: &Topology, a: u32, b: u32) -> Option<u8> {
    let row = &topo.neighbours[a as usize * 8..a as usize * 8 + 8];
    row.iter().position(|&j| j == b).map(|d| d as u8)
}

/// Shortens `walk` in place (see the module docs); returns whether it changed.
#[cfg(test)]
pub(crate) fn shorten(
    topo: &Topology,
    walk: &mut AntWalk,
    window: usize,
    s: &mut LocalSearchScratch,
) -> bool {
    shorten_with(topo, walk, window, s, &BoxMemo::default())
}

/// [`shorten`], looking windows up in `shared` (what every worker found in earlier
/// iterations) before the worker's own memo, which takes what this call searches.
fn shorten_with(
    topo: &Topology,
    walk: &mut AntWalk,
    window: usize,
    s: &mut LocalSearchScratch,
    shared: &BoxMemo,
) -> bool {
    if !eligible(walk, window) {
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
            if j >= i + 2 && improve_window(topo, walk, i, j, s, shared) {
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

/// The bounding box of a window's cells grown by one cell (clipped to the map), inclusive.
#[derive(Debug, Clone, Copy)]
struct WindowBox {
    x0: usize,
    y0: usize,
    x1: usize,
    y1: usize,
}

/// What a window search has learnt about the shortest path between two cells in a box.
#[derive(Debug, Clone, Copy)]
struct BoxEntry {
    /// `[a, b, x0, y0, x1, y1]`.
    key: [u32; 6],
    /// With `path`: the shortest distance (cells; infinite when `b` cannot be reached in the
    /// box). Without: a lower bound on it (the search stopped once no path could beat the
    /// segment it was asked about).
    dist: f64,
    /// The shortest path's cells and moves in the memo's arenas: `(cells start, cells, moves
    /// start)`.
    path: Option<(u32, u32, u32)>,
}

/// Window outcomes keyed by their ends and box: the shortest path within a box does not
/// depend on the segment that asked for it, so segments with the same ends and box share
/// one search.
#[derive(Debug, Default)]
struct BoxMemo {
    slots: HashMap<u64, BoxEntry, BuildHasherDefault<PassThrough>>,
    cells: Vec<u32>,
    dirs: Vec<u8>,
}

impl BoxMemo {
    fn get(&self, h: u64, key: &[u32; 6]) -> Option<BoxEntry> {
        self.slots.get(&h).filter(|e| &e.key == key).copied()
    }

    /// Stores what a search found (another key with the same hash is replaced), emptying
    /// the memo first when its arenas are full.
    fn insert(&mut self, h: u64, key: [u32; 6], dist: f64, path: Option<(&[u32], &[u8])>) {
        let added = path.map_or(0, |(c, _)| c.len());
        if self.cells.len() + added > MEMO_MAX_CELLS || self.slots.len() >= BOX_MEMO_MAX_ENTRIES {
            self.slots.clear();
            self.cells.clear();
            self.dirs.clear();
        }
        let path = path.map(|(c, d)| {
            let (c0, d0) = (self.cells.len() as u32, self.dirs.len() as u32);
            self.cells.extend_from_slice(c);
            self.dirs.extend_from_slice(d);
            (c0, c.len() as u32, d0)
        });
        self.slots.insert(h, BoxEntry { key, dist, path });
    }

    /// Moves every entry of `other` into this memo (an entry of `other` replaces one of the
    /// same hash), leaving `other` empty.
    fn absorb(&mut self, other: &mut BoxMemo) {
        for (h, e) in other.slots.drain() {
            let path = e.path.map(|(c0, cn, d0)| {
                let (c0, cn, d0) = (c0 as usize, cn as usize, d0 as usize);
                (&other.cells[c0..c0 + cn], &other.dirs[d0..d0 + cn - 1])
            });
            self.insert(h, e.key, e.dist, path);
        }
        other.cells.clear();
        other.dirs.clear();
    }
}

/// The moves whose column change (`by_column`) or row change is `change`, as a mask.
const fn moves_with(by_column: bool, change: i64) -> u8 {
    let mut mask = 0u8;
    let mut d = 0;
    while d < 8 {
        let m = if by_column { MOVES[d].dx } else { MOVES[d].dy };
        if m == change {
            mask |= 1 << d;
        }
        d += 1;
    }
    mask
}
const WEST: u8 = moves_with(true, -1);
const EAST: u8 = moves_with(true, 1);
const SOUTH: u8 = moves_with(false, -1);
const NORTH: u8 = moves_with(false, 1);

/// Replaces `cells[i..=j]` by the shortest path between its ends in their bounding box grown
/// by one cell, when that is shorter; what a search of the same ends and box found before
/// comes from the memo.
fn improve_window(
    topo: &Topology,
    walk: &mut AntWalk,
    i: usize,
    j: usize,
    s: &mut LocalSearchScratch,
    shared: &BoxMemo,
) -> bool {
    let (a, b) = (walk.cells[i], walk.cells[j]);
    // The segment's length and box from its moves (cells[k + 1] = cells[k] + move dirs[k]):
    // no division per cell.
    let (mut current, mut x, mut y) = (0.0f64, 0i64, 0i64);
    let (mut lo_x, mut lo_y, mut hi_x, mut hi_y) = (0i64, 0i64, 0i64, 0i64);
    for &d in &walk.dirs[i..j] {
        let m = &MOVES[d as usize & 7];
        current += step_cost(d as usize);
        (x, y) = (x + m.dx, y + m.dy);
        (lo_x, hi_x) = (lo_x.min(x), hi_x.max(x));
        (lo_y, hi_y) = (lo_y.min(y), hi_y.max(y));
    }
    let (dx, dy) = (x.abs(), y.abs());
    let (lo, hi) = (dx.min(dy), dx.max(dy));
    // The octile distance between the ends: no path between them is shorter.
    if current <= lo as f64 * std::f64::consts::SQRT_2 + (hi - lo) as f64 + EPS {
        return false;
    }
    let (w, h) = (topo.width as i64, (topo.cells / topo.width) as i64);
    let (ax, ay) = (a as i64 % w, a as i64 / w);
    let bx = WindowBox {
        x0: (ax + lo_x - 1).max(0) as usize,
        y0: (ay + lo_y - 1).max(0) as usize,
        x1: (ax + hi_x + 1).min(w - 1) as usize,
        y1: (ay + hi_y + 1).min(h - 1) as usize,
    };
    let key = [a, b, bx.x0 as u32, bx.y0 as u32, bx.x1 as u32, bx.y1 as u32];
    let h = hash_cells(&key);
    // A bound that already rules out a shorter path, or the shortest path itself.
    let answers = |e: &BoxEntry| e.path.is_some() || e.dist + EPS >= current;
    let (entry, memo) = match shared.get(h, &key).filter(answers) {
        Some(e) => (e, shared),
        None => match s.boxes.get(h, &key).filter(answers) {
            Some(e) => (e, &s.boxes),
            None => {
                search_window(topo, (h, key), bx, current, s);
                match s.boxes.get(h, &key) {
                    Some(e) => (e, &s.boxes),
                    None => return false,
                }
            }
        },
    };
    match entry.path {
        Some((c0, cn, d0)) if entry.dist + EPS < current => {
            let (c0, cn, d0) = (c0 as usize, cn as usize, d0 as usize);
            let (cells, dirs) = (&memo.cells[c0..c0 + cn], &memo.dirs[d0..d0 + cn - 1]);
            walk.cells.splice(i..=j, cells.iter().copied());
            walk.dirs.splice(i..j, dirs.iter().copied());
            true
        }
        _ => false,
    }
}

/// How far above the segment's length a cell's distance plus its octile distance to `b`
/// must be for the search to leave it out (cells; see [`search_window`]).
const PRUNE_MARGIN: f64 = 0.25;

/// Dijkstra from `a` to `b` in the box `bx`, stopping as soon as no path can be shorter than
/// `current` (cells); what it learns goes into the memo under `h`: the hash of the key
/// `[a, b, x0, y0, x1, y1]`, and the key.
///
/// The queue is ordered by `(distance, box index)`, box indices being row-major like cell
/// indices, and a cell's predecessor is replaced only by a shorter distance (by more than
/// `EPS`): so a cell's predecessor depends on the box alone, never on `current`, and a
/// stored path answers every later segment with the same ends and box.
///
/// **Pruning.** A cell whose distance `g` plus its octile distance `h` to `b` is at least
/// `current + PRUNE_MARGIN` is labelled but never queued: no path through it can beat the
/// segment. This changes no outcome. `h` is consistent, so every cell of a path to `b`
/// shorter than `current`, and every neighbour that could be its predecessor (within
/// `EPS` of its distance), has `g + h < current + 2 EPS`; a cell left out offers any such
/// cell a distance worse by more than `PRUNE_MARGIN − 2 EPS`, which the predecessor's
/// offer replaces whenever it comes. The queue order of the cells kept is the same, so the
/// path found, and its distance, are those of the full search. Every path through a cell
/// left out is at least `current + PRUNE_MARGIN` long (up to rounding: `floor`), so a search
/// that ends without a shorter path stores a bound on the distance to `b`: the last
/// distance popped or `floor`, whichever is lower, when it stopped early; `floor` when it
/// ran out of cells having left some out, "unreachable" when it left none out. When `b` is
/// reached below `floor` its path is the full search's and is stored, shorter or not.
fn search_window(
    topo: &Topology,
    h: (u64, [u32; 6]),
    bx: WindowBox,
    current: f64,
    s: &mut LocalSearchScratch,
) {
    let (a, b) = (h.1[0], h.1[1]);
    let w = topo.width;
    let (bw, bh) = (bx.x1 - bx.x0 + 1, bx.y1 - bx.y0 + 1);
    // Box indices `y << shift | x`: row-major like cell indices (so the queue's order is that
    // of `(distance, cell)`), and a cell's coordinates in the box need no division.
    let shift = bw.next_power_of_two().trailing_zeros();
    let stride = 1usize << shift;
    let n = bh << shift;
    let origin = bx.y0 * w + bx.x0;
    let local = |c: u32| -> usize {
        let (x, y) = (c as usize % w, c as usize / w);
        (y - bx.y0) << shift | (x - bx.x0)
    };
    let (la, lb) = (local(a), local(b));
    let (xb, yb) = (lb & (stride - 1), lb >> shift);
    let offset: [isize; 8] =
        std::array::from_fn(|d| MOVES[d].dx as isize + (MOVES[d].dy as isize) * stride as isize);
    s.dist.clear();
    s.dist.resize(n, f64::INFINITY);
    // Read only along a path of labelled cells, each of which has its move set.
    if s.parent_dir.len() < n {
        s.parent_dir.resize(n, u8::MAX);
    }
    s.heap.clear();
    let cut = current + PRUNE_MARGIN;
    // No path through a cell left out is shorter than this.
    let floor = cut - 4.0 * EPS;
    let mut pruned = false;
    s.dist[la] = 0.0;
    s.heap.push(Reverse(la as u128));
    let mut reached = false;
    while let Some(Reverse(key)) = s.heap.pop() {
        let lc = key as u32 as usize;
        let d = f64::from_bits((key >> 32) as u64);
        if d > s.dist[lc] {
            continue;
        }
        if lc == lb {
            reached = true;
            break;
        }
        // Queue order is distance order: nothing popped later reaches `b` shorter than
        // `current`.
        if d + EPS >= current {
            s.boxes.insert(h.0, h.1, d.min(floor), None);
            return;
        }
        let (x, y) = (lc & (stride - 1), lc >> shift);
        // The allowed moves that stay in the box.
        let mut out = 0u8;
        out |= if x == 0 { WEST } else { 0 };
        out |= if x + 1 == bw { EAST } else { 0 };
        out |= if y == 0 { SOUTH } else { 0 };
        out |= if y + 1 == bh { NORTH } else { 0 };
        let mut allowed = topo.allowed[origin + y * w + x] & !out;
        while allowed != 0 {
            let dir = allowed.trailing_zeros() as usize;
            allowed &= allowed - 1;
            let ln = (lc as isize + offset[dir]) as usize;
            let nd = d + step_cost(dir);
            if nd + EPS < s.dist[ln] {
                s.dist[ln] = nd;
                s.parent_dir[ln] = dir as u8;
                let (nx, ny) = (ln & (stride - 1), ln >> shift);
                let (dx, dy) = (nx.abs_diff(xb), ny.abs_diff(yb));
                let (lo, hi) = (dx.min(dy), dx.max(dy));
                let to_b = lo as f64 * std::f64::consts::SQRT_2 + (hi - lo) as f64;
                if nd + to_b >= cut {
                    pruned = true;
                } else {
                    // Non-negative f64s order like their bits.
                    s.heap
                        .push(Reverse(u128::from(nd.to_bits()) << 32 | ln as u128));
                }
            }
        }
    }
    if !reached {
        let bound = if pruned { floor } else { f64::INFINITY };
        s.boxes.insert(h.0, h.1, bound, None);
        return;
    }
    if s.dist[lb] >= floor {
        // Reached at the margin (so not shorter): a predecessor of its path may have been
        // left out, so only the bound is kept.
        s.boxes.insert(h.0, h.1, floor, None);
        return;
    }
    s.segment.clear();
    s.segment_dirs.clear();
    let mut l = lb;
    while l != la {
        s.segment
            .push((origin + (l >> shift) * w + (l & (stride - 1))) as u32);
        let dir = s.parent_dir[l];
        s.segment_dirs.push(dir);
        l = (l as isize - offset[dir as usize & 7]) as usize;
    }
    s.segment.push(a);
    s.segment.reverse();
    s.segment_dirs.reverse();
    s.boxes
        .insert(h.0, h.1, s.dist[lb], Some((&s.segment, &s.segment_dirs)));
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
    count_moves(walk);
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

    /// The octile distance between two cells (cells): a lower bound on any path between them.
    fn octile(topo: &Topology, a: u32, b: u32) -> f64 {
        let w = topo.width as i64;
        let (ax, ay) = (a as i64 % w, a as i64 / w);
        let (bx, by) = (b as i64 % w, b as i64 / w);
        let (dx, dy) = ((ax - bx).abs(), (ay - by).abs());
        let (lo, hi) = (dx.min(dy), dx.max(dy));
        lo as f64 * std::f64::consts::SQRT_2 + (hi - lo) as f64
    }

    /// The search as first written (global cell indices in the queue, the box test per
    /// neighbour, no memo): the fast one must give the same paths, bit for bit.
    fn reference_shorten(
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
                if j >= i + 2 && reference_window(topo, walk, i, j, s) {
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

    fn reference_window(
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
        let mut parent = vec![u32::MAX; n];
        let mut heap = BinaryHeap::new();
        let (Some(la), Some(lb)) = (local(a), local(b)) else {
            return false;
        };
        s.dist[la] = 0.0;
        heap.push(Reverse((0, a)));
        while let Some(Reverse((dbits, c))) = heap.pop() {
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
                    parent[ln] = c;
                    heap.push(Reverse((nd.to_bits(), nb)));
                }
            }
        }
        if s.dist[lb] + EPS >= current {
            return false;
        }
        let mut segment = Vec::new();
        let mut c = b;
        while c != a {
            segment.push(c);
            let Some(lc) = local(c) else { return false };
            c = parent[lc];
            if c == u32::MAX {
                return false;
            }
        }
        segment.push(a);
        segment.reverse();
        let mut dirs = Vec::with_capacity(segment.len() - 1);
        for pair in segment.windows(2) {
            match dir_between(topo, pair[0], pair[1]) {
                Some(d) => dirs.push(d),
                None => return false,
            }
        }
        walk.cells.splice(i..=j, segment.iter().copied());
        walk.dirs.splice(i..j, dirs);
        true
    }

    /// A random map and a random self-avoiding walk on it (at least 3 cells), from `seed`.
    fn random_case(seed: u64) -> Option<(Topology, AntWalk)> {
        use rand::{RngExt, SeedableRng};
        let mut rng = rand::rngs::ChaCha8Rng::seed_from_u64(seed);
        let (w, h) = (rng.random_range(3..16usize), rng.random_range(3..16usize));
        let density = rng.random_range(0.0..0.35);
        let rows = (0..w * h)
            .map(|_| if rng.random_bool(density) { O } else { F })
            .collect();
        let g = OccupancyGrid::from_rows_top_first(w, h, 1.0, rows).ok()?;
        let free: Vec<GridCoord> = (0..w * h)
            .map(|i| GridCoord::new(i % w, i / w))
            .filter(|&c| g.is_free(c))
            .collect();
        if free.len() < 2 {
            return None;
        }
        let rule = if rng.random_bool(0.5) {
            DiagonalRule::NoCornerCutting
        } else {
            DiagonalRule::CornerCutting
        };
        let s = free[rng.random_range(0..free.len())];
        let topo = Topology::new(&g, s, free[0], rule);
        let walk = random_walk(&topo, topo.start, &mut rng)?;
        Some((topo, walk))
    }

    /// A random self-avoiding walk of at least 3 cells from `from`.
    fn random_walk(
        topo: &Topology,
        from: u32,
        rng: &mut rand::rngs::ChaCha8Rng,
    ) -> Option<AntWalk> {
        use rand::RngExt;
        let mut cells = vec![from];
        let mut seen = vec![false; topo.cells];
        seen[from as usize] = true;
        let steps = rng.random_range(2..80usize);
        for _ in 0..steps {
            let c = *cells.last()? as usize;
            let options: Vec<u32> = topo.neighbours[c * 8..c * 8 + 8]
                .iter()
                .copied()
                .filter(|&n| (n as usize) < topo.cells && !seen[n as usize])
                .collect();
            if options.is_empty() {
                break;
            }
            let n = options[rng.random_range(0..options.len())];
            seen[n as usize] = true;
            cells.push(n);
        }
        (cells.len() >= 3).then(|| walk_of(topo, cells))
    }

    /// One scratch shortens many walks of one map: the memo of (ends, box) answers windows
    /// of other segments, with other lengths, and must still give the reference's walks.
    #[test]
    fn the_box_memo_serves_other_segments_of_the_same_map() {
        use rand::{RngExt, SeedableRng};
        let mut hits = 0;
        for seed in 0..40u64 {
            let Some((topo, _)) = random_case(seed) else {
                continue;
            };
            let mut rng = rand::rngs::ChaCha8Rng::seed_from_u64(seed ^ 0xABCD);
            let mut s = LocalSearchScratch::default();
            for _ in 0..60 {
                let from = rng.random_range(0..topo.cells) as u32;
                if topo.allowed[from as usize] == 0 {
                    continue;
                }
                let Some(walk) = random_walk(&topo, from, &mut rng) else {
                    continue;
                };
                let window = rng.random_range(2..12usize);
                let mut want = walk.clone();
                reference_shorten(&topo, &mut want, window, &mut LocalSearchScratch::default());
                let searched = s.boxes.slots.len();
                let mut got = walk.clone();
                shorten(&topo, &mut got, window, &mut s);
                assert_eq!(got, want, "seed {seed}");
                hits += usize::from(s.boxes.slots.len() == searched && got != walk);
            }
        }
        // Walks that were shortened with no new search: the memo did answer other segments.
        assert!(hits > 0);
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(300))]

        /// The memoised search gives the walk of the reference, bit for bit, for one walk,
        /// for a batch with repeated walks, and again for the same batch (memo hits).
        #[test]
        fn memoised_search_matches_the_reference(seed in 0u64..u64::MAX, window in 2usize..12) {
            let Some((topo, walk)) = random_case(seed) else { return Ok(()) };
            let mut want = walk.clone();
            let mut s = LocalSearchScratch::default();
            let changed = reference_shorten(&topo, &mut want, window, &mut s);
            let mut got = walk.clone();
            let mut s = LocalSearchScratch::default();
            proptest::prop_assert_eq!(shorten(&topo, &mut got, window, &mut s), changed);
            proptest::prop_assert_eq!(&got, &want);
            // The scratch's memo now holds the windows: the same walk again.
            let mut again = walk.clone();
            shorten(&topo, &mut again, window, &mut s);
            proptest::prop_assert_eq!(&again, &want);
            // Another walk of the same map: the first cells of this one.
            let other = walk_of(&topo, walk.cells[..walk.cells.len().div_ceil(2).max(3)].to_vec());
            let batch = vec![walk.clone(), AntWalk::default(), walk.clone(), other, walk.clone()];
            let mut ls = LocalSearch::new(window);
            for round in 0..2 {
                let mut walks = batch.clone();
                ls.improve_all(&topo, &mut walks);
                for (k, (got, before)) in walks.iter().zip(&batch).enumerate() {
                    let mut want = before.clone();
                    let mut s = LocalSearchScratch::default();
                    reference_shorten(&topo, &mut want, window, &mut s);
                    proptest::prop_assert_eq!(got, &want, "round {}, walk {}", round, k);
                }
            }
        }
    }
}
