//! Map families other than the trap maps, for `cargo xtask trapmaps --kind KIND`: the same
//! square unit grids of 20×20 to 64×64 cells, S at the top-left and T at the bottom-right, drawn
//! by other rules, so that a colony chosen on trap maps can be judged on maps of another kind.
//!
//! - **`random`**: every cell an obstacle with probability p, p drawn from 0.20 to 0.35 per
//!   map: scattered blocks with many routes of nearly equal length around them (the kind of
//!   the MovingAI `random512-*` maps, small).
//! - **`maze`**: a maze of one-cell corridors (a depth-first maze on the cells of even row and
//!   column, side n odd, 21 to 63) braided by opening a share b of its inner walls, b from 0.05
//!   to 0.20: loops, so a maze has several routes of different length.
//! - **`rooms`**: k × k rooms (k from 3 to 6) with one-cell walls, each wall between two rooms
//!   opened by a door of one or two cells with probability 0.75, and n²/25 single obstacle
//!   cells of clutter.
//!
//! The `random` and `rooms` draws keep S, T and their eight neighbours free; in a maze S and T
//! are corridor cells. A map whose T cannot be reached is drawn again by the caller.

use rand::RngExt;
use rand::rngs::ChaCha8Rng;

/// The version of these generators, written into every header; change it when a seed's map
/// changes.
pub const VERSION: u32 = 1;

/// One draw of a `random` map of `n`×`n` cells (top row first, `true` = occupied), and its
/// description for the header.
pub fn random(rng: &mut ChaCha8Rng, n: usize) -> (Vec<bool>, String) {
    let p: f64 = rng.random_range(0.20..0.35);
    let mut b: Vec<bool> = (0..n * n).map(|_| rng.random_bool(p)).collect();
    clear_corners(&mut b, n);
    (
        b,
        format!("random obstacles, each cell with probability {p:.3}"),
    )
}

/// The side of a maze for a drawn side `n` (20 to 64): odd, so that both corners are
/// corridor cells, and 21 to 63.
pub fn maze_side(n: usize) -> usize {
    match n % 2 {
        1 => n,
        _ if n < 64 => n + 1,
        _ => n - 1,
    }
}

/// One draw of a braided `maze` of `n`×`n` cells, `n` odd (see [`maze_side`]).
pub fn maze(rng: &mut ChaCha8Rng, n: usize) -> (Vec<bool>, String) {
    let mut b = vec![true; n * n];
    // Corridor cells: even row and even column; a depth-first walk opens the wall between a
    // cell and an unvisited neighbour two cells away.
    let cells = n.div_ceil(2);
    let mut seen = vec![false; cells * cells];
    let mut stack = vec![(0usize, 0usize)];
    seen[0] = true;
    b[0] = false;
    while let Some(&(r, c)) = stack.last() {
        let mut next = [(0usize, 0usize); 4];
        let mut count = 0;
        for (dr, dc) in [(0i64, 1i64), (1, 0), (0, -1), (-1, 0)] {
            let (nr, nc) = (r as i64 + dr, c as i64 + dc);
            if (0..cells as i64).contains(&nr)
                && (0..cells as i64).contains(&nc)
                && !seen[nr as usize * cells + nc as usize]
            {
                next[count] = (nr as usize, nc as usize);
                count += 1;
            }
        }
        if count == 0 {
            stack.pop();
            continue;
        }
        let (nr, nc) = next[rng.random_range(0..count)];
        seen[nr * cells + nc] = true;
        b[(r + nr) * n + (c + nc)] = false;
        b[2 * nr * n + 2 * nc] = false;
        stack.push((nr, nc));
    }
    // Braiding: inner walls between two corridor cells (one coordinate even, the other odd).
    let braid: f64 = rng.random_range(0.05..0.20);
    for r in 0..n {
        for c in 0..n {
            if b[r * n + c] && (r % 2) != (c % 2) && rng.random_bool(braid) {
                b[r * n + c] = false;
            }
        }
    }
    (
        b,
        format!("braided maze of one-cell corridors, a share {braid:.3} of inner walls opened"),
    )
}

/// One draw of a `rooms` map of `n`×`n` cells.
pub fn rooms(rng: &mut ChaCha8Rng, n: usize) -> (Vec<bool>, String) {
    let k: usize = rng.random_range(3..=6);
    let step = n / k;
    let walls: Vec<usize> = (1..k).map(|i| i * step).collect();
    let mut b = vec![false; n * n];
    for &w in &walls {
        for i in 0..n {
            b[i * n + w] = true;
            b[w * n + i] = true;
        }
    }
    // The wall segments between two crossings (or a crossing and the border): one door each
    // with probability 0.75, on the vertical walls (`w` a column) and the horizontal ones.
    let mut bounds = vec![0usize];
    bounds.extend(walls.iter().map(|&w| w + 1));
    let mut ends: Vec<usize> = walls.clone();
    ends.push(n);
    for &w in &walls {
        for (&lo, &hi) in bounds.iter().zip(&ends) {
            for vertical in [true, false] {
                if hi <= lo + 1 || !rng.random_bool(0.75) {
                    continue;
                }
                let at = rng.random_range(lo..hi - 1);
                let width = rng.random_range(1..=2usize);
                for along in at..(at + width).min(hi) {
                    let i = if vertical {
                        along * n + w
                    } else {
                        w * n + along
                    };
                    b[i] = false;
                }
            }
        }
    }
    for _ in 0..n * n / 25 {
        let i = rng.random_range(0..n * n);
        b[i] = true;
    }
    clear_corners(&mut b, n);
    (
        b,
        format!("{k}x{k} rooms with doors of one or two cells, clutter of single cells"),
    )
}

/// Frees S (top-left), T (bottom-right) and their neighbours.
pub fn clear_corners(b: &mut [bool], n: usize) {
    let ni = n as i64;
    for (r, c) in [(0, 0), (ni - 1, ni - 1)] {
        for dr in -1..=1 {
            for dc in -1..=1 {
                let (rr, cc) = (r + dr, c + dc);
                if (0..ni).contains(&rr) && (0..ni).contains(&cc) {
                    b[(rr * ni + cc) as usize] = false;
                }
            }
        }
    }
}
