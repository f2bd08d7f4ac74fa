//! `cargo xtask trapmaps`: seeded trap maps for judging the colony on maps nobody tuned it on.
//!
//! Each seed gives one square unit-grid map of 20×20 to 64×64 cells (the size is drawn from
//! the seed), S at the top-left cell (cell 1 of the paper's Eq. 1) and T at the bottom-right
//! (cell N²). On it:
//!
//! - **Barriers with near-equal corridors.** One to four two-cell-thick walls across the
//!   start–goal diagonal (cells with `r + c ∈ {s, s + 1}`, top row first, so no diagonal move
//!   slips through under either diagonal rule), each with two or three gaps placed nearly
//!   symmetrically about the diagonal: the routes through them differ by a few cells only, the
//!   case that a colony settling early gets wrong.
//! - **Concave pockets facing the start–goal line.** L- and U-shaped cups on the diagonal
//!   whose mouth faces S (a walk greedily heading for T runs into them), and cups beside the
//!   diagonal whose mouth faces the line.
//!
//! A map whose T cannot be reached from S is drawn again from the same stream. The header
//! holds the seed, `start-cell:` and `goal-cell:` (read by the `aco_table` bench) and the
//! Dijkstra optima under both diagonal rules (`optimum no-corner-cutting:` and
//! `optimum corner-cutting:`, as in `worlds/sim1_traps_20x20.txt`).
//!
//! Seeds are split into [`TUNING_SEEDS`] (the only maps any choice of a colony option may look
//! at) and [`TEST_SEEDS`] (never used for a choice; reported). Maps are written to
//! `target/trapmaps/{tuning,test}/` and not committed: the generator and its seed lists are
//! the data. `cargo xtask trapmaps [--out DIR] [--seeds A..B]` writes the two sets, or with
//! `--seeds` the maps of seeds A to B − 1 into DIR (default `target/trapmaps/custom`).
//!
//! `--kind random|maze|rooms` (with `--seeds`) draws maps of another family instead (see
//! [`crate::mapkinds`]), with the same header, S, T and size range, and the file names
//! `KIND{seed}_{n}x{n}.txt`: maps no choice of the colony looked at, of a kind it was not
//! tuned on. `--kind trap` is the default.

use std::path::{Path, PathBuf};

use antnav_grid::io::matrix::write_matrix_with_header;
use antnav_grid::{CellState, DiagonalRule, GridCoord, OccupancyGrid};
use antnav_planners::PlanRequest;
use anyhow::{Context, Result, bail};
use rand::rngs::ChaCha8Rng;
use rand::{RngExt, SeedableRng};

/// The generator's version, written into every header; change it when a seed's map changes.
pub const GENERATOR_VERSION: u32 = 1;

/// Seeds of the tuning set: 20 maps.
pub const TUNING_SEEDS: std::ops::Range<u64> = 100..120;

/// Seeds of the test set: 24 maps, never used for a choice.
pub const TEST_SEEDS: std::ops::Range<u64> = 200..224;

/// A family of generated maps.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MapKind {
    /// The trap maps of this module.
    Trap,
    /// Random obstacles ([`crate::mapkinds::random`]).
    Random,
    /// Braided mazes ([`crate::mapkinds::maze`]).
    Maze,
    /// Rooms with doors ([`crate::mapkinds::rooms`]).
    Rooms,
}

impl MapKind {
    /// The kind called `name` on the command line, which is also its file-name prefix.
    pub fn parse(name: &str) -> Result<Self> {
        Ok(match name {
            "trap" => Self::Trap,
            "random" => Self::Random,
            "maze" => Self::Maze,
            "rooms" => Self::Rooms,
            other => bail!("--kind: `{other}` is not one of trap, random, maze, rooms"),
        })
    }

    /// The name and file-name prefix.
    pub fn name(self) -> &'static str {
        match self {
            Self::Trap => "trap",
            Self::Random => "random",
            Self::Maze => "maze",
            Self::Rooms => "rooms",
        }
    }
}

/// One generated map.
pub struct TrapMap {
    /// Its family.
    pub kind: MapKind,
    /// What the draw chose (the header's second line).
    pub description: String,
    /// The seed it was drawn from.
    pub seed: u64,
    /// Side length in cells.
    pub n: usize,
    /// Obstacles, top row first (`true` = occupied).
    pub blocked: Vec<bool>,
    /// The Dijkstra optima without and with corner cutting (m, one cell = 1 m).
    pub optimum_no_cut_m: f64,
    /// With corner cutting.
    pub optimum_cut_m: f64,
}

impl TrapMap {
    /// The map as an occupancy grid (row 0 at the bottom, 1 m cells).
    pub fn grid(&self) -> Result<OccupancyGrid> {
        let cells = self
            .blocked
            .iter()
            .map(|&b| {
                if b {
                    CellState::Occupied
                } else {
                    CellState::Free
                }
            })
            .collect();
        OccupancyGrid::from_rows_top_first(self.n, self.n, 1.0, cells)
            .context("building the generated grid")
    }

    /// The file text: header and 0/1 rows.
    pub fn to_text(&self) -> Result<String> {
        let n = self.n;
        let (command, source, version) = match self.kind {
            MapKind::Trap => (
                "cargo xtask trapmaps".to_string(),
                "xtask/src/trapmaps.rs",
                GENERATOR_VERSION,
            ),
            kind => (
                format!("cargo xtask trapmaps --kind {}", kind.name()),
                "xtask/src/mapkinds.rs",
                crate::mapkinds::VERSION,
            ),
        };
        let header = format!(
            "antnav {kind} map, generated by `{command}` ({source}), \
             version {version}, seed {seed}\n\
             {n}x{n} unit grid: {description}.\n\
             Format: 0/1 rows, top row first (1 = obstacle), one cell = 1 m; cells numbered \
             as the paper's Eq. 1.\n\
             start-cell: 1\n\
             goal-cell: {goal}\n\
             optimum no-corner-cutting: {a:.6}\n\
             optimum corner-cutting: {b:.6}\n\
             (Dijkstra optima under both diagonal rules.)",
            kind = self.kind.name(),
            description = self.description,
            seed = self.seed,
            goal = n * n,
            a = self.optimum_no_cut_m,
            b = self.optimum_cut_m,
        );
        Ok(write_matrix_with_header(&self.grid()?, &[&header]))
    }
}

/// The Dijkstra optimum from the top-left to the bottom-right cell, if T is reachable.
fn optimum(grid: &OccupancyGrid, rule: DiagonalRule) -> Option<f64> {
    let n = grid.width();
    let s = GridCoord::new(0, n - 1);
    let t = GridCoord::new(n - 1, 0);
    let request = PlanRequest::new(grid, s, t).with_diagonal(rule);
    antnav_planners::optimum_m(&request)
}

/// What the trap maps' header says of them.
const TRAP_DESCRIPTION: &str = "barriers across the start-goal diagonal with near-equal \
     corridors, concave pockets facing the start-goal line";

/// Draws the trap map of `seed` (see the module docs).
#[cfg(test)]
pub fn generate(seed: u64) -> Result<TrapMap> {
    generate_kind(MapKind::Trap, seed)
}

/// Draws the map of `kind` and `seed`.
pub fn generate_kind(kind: MapKind, seed: u64) -> Result<TrapMap> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let drawn: usize = rng.random_range(20..=64);
    let n = match kind {
        MapKind::Maze => crate::mapkinds::maze_side(drawn),
        _ => drawn,
    };
    for _attempt in 0..100 {
        let (blocked, description) = match kind {
            MapKind::Trap => (draw(&mut rng, n), TRAP_DESCRIPTION.to_string()),
            MapKind::Random => crate::mapkinds::random(&mut rng, n),
            MapKind::Maze => crate::mapkinds::maze(&mut rng, n),
            MapKind::Rooms => crate::mapkinds::rooms(&mut rng, n),
        };
        let mut map = TrapMap {
            kind,
            description,
            seed,
            n,
            blocked,
            optimum_no_cut_m: 0.0,
            optimum_cut_m: 0.0,
        };
        let grid = map.grid()?;
        if let (Some(a), Some(b)) = (
            optimum(&grid, DiagonalRule::NoCornerCutting),
            optimum(&grid, DiagonalRule::CornerCutting),
        ) {
            map.optimum_no_cut_m = a;
            map.optimum_cut_m = b;
            return Ok(map);
        }
    }
    bail!("{} seed {seed}: no connected map in 100 draws", kind.name())
}

/// One draw of the obstacles of an `n`×`n` map (top row first).
fn draw(rng: &mut ChaCha8Rng, n: usize) -> Vec<bool> {
    let mut b = vec![false; n * n];
    let ni = n as i64;
    let set = |b: &mut Vec<bool>, r: i64, c: i64| {
        if (0..ni).contains(&r) && (0..ni).contains(&c) {
            b[(r * ni + c) as usize] = true;
        }
    };
    // Barriers: r + c ∈ {s, s + 1}, s spread over the middle of the diagonal (its full range
    // is 0 ..= 2n − 2).
    let barriers = 1 + n / 20 + rng.random_range(0..=1usize);
    let mut sums = Vec::new();
    for i in 0..barriers {
        let centre = (2 * n - 2) as f64 * (i as f64 + 1.0) / (barriers as f64 + 1.0);
        let jitter = rng.random_range(-2..=2i64);
        let s = centre as i64 + jitter;
        sums.push(s);
        let gaps = rng.random_range(2..=3usize);
        // Half the barrier's span along u = c − r.
        let span = s.min(2 * ni - 2 - s);
        let a = rng.random_range((span / 4).max(2)..=(span / 2).max(3));
        let mut centres = vec![
            -a + rng.random_range(-1..=1i64),
            a + rng.random_range(-1..=1i64),
        ];
        if gaps == 3 {
            centres.push(rng.random_range(-2..=2i64));
        }
        let half_width = rng.random_range(1..=2i64);
        for sum in [s, s + 1] {
            for r in 0..ni {
                let c = sum - r;
                if !(0..ni).contains(&c) {
                    continue;
                }
                let u = c - r;
                if centres.iter().any(|&g| (u - g).abs() <= half_width) {
                    continue;
                }
                set(&mut b, r, c);
            }
        }
    }
    // Pockets on the diagonal, mouth towards S (walls on the T side: bottom and right).
    let pockets = n / 10 + rng.random_range(0..=2usize);
    for _ in 0..pockets {
        let size = rng.random_range(3..=(n as i64 / 6 + 3));
        let along = rng.random_range(size..(2 * ni - 2 - 3 * size).max(size + 1));
        let u = rng.random_range(-3..=3i64);
        // Cell (r0, c0) is the pocket's top-left corner: r0 + c0 = along, c0 − r0 = u.
        let (r0, c0) = ((along - u) / 2, (along + u) / 2);
        for k in 0..=size {
            set(&mut b, r0 + size, c0 + k);
            set(&mut b, r0 + k, c0 + size);
        }
        if rng.random_bool(0.5) {
            // A U: half walls on the top and left as well, the mouth still towards S.
            for k in size / 2..=size {
                set(&mut b, r0, c0 + k);
                set(&mut b, r0 + k, c0);
            }
        }
    }
    // Pockets beside the diagonal, mouth towards the line.
    let side = n / 12 + rng.random_range(0..=2usize);
    for _ in 0..side {
        let size = rng.random_range(3..=(n as i64 / 8 + 3));
        let along = rng.random_range(size..(2 * ni - 2 - 3 * size).max(size + 1));
        let off = rng.random_range(size..=(size + n as i64 / 5));
        let above = rng.random_bool(0.5);
        let u = if above { off } else { -off };
        let (r0, c0) = ((along - u) / 2, (along + u) / 2);
        for k in 0..=size {
            if above {
                // Upper-right of the line: walls on the top and the right, open down-left.
                set(&mut b, r0, c0 + k);
                set(&mut b, r0 + k, c0 + size);
            } else {
                // Lower-left: walls on the bottom and the left, open up-right.
                set(&mut b, r0 + size, c0 + k);
                set(&mut b, r0 + k, c0);
            }
        }
    }
    // S and T and their neighbours stay free.
    crate::mapkinds::clear_corners(&mut b, n);
    b
}

/// Writes the maps of `seeds` into `dir`, one file per seed, and prints one line each.
fn write_set(dir: &Path, kind: MapKind, seeds: std::ops::Range<u64>) -> Result<()> {
    std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    for seed in seeds {
        let map = generate_kind(kind, seed)?;
        let name = format!("{}{seed:04}_{n}x{n}.txt", kind.name(), n = map.n);
        let path = dir.join(&name);
        let tmp = dir.join(format!(".{name}.tmp"));
        std::fs::write(&tmp, map.to_text()?)
            .with_context(|| format!("writing {}", tmp.display()))?;
        std::fs::rename(&tmp, &path).with_context(|| format!("writing {}", path.display()))?;
        println!(
            "{}: optimum {:.3} (no corner cutting), {:.3} (corner cutting)",
            path.display(),
            map.optimum_no_cut_m,
            map.optimum_cut_m
        );
    }
    Ok(())
}

/// Parses `A..B`.
fn parse_range(v: &str) -> Result<std::ops::Range<u64>> {
    let (a, b) = v
        .split_once("..")
        .with_context(|| format!("--seeds: `{v}` is not A..B"))?;
    let a: u64 = a
        .parse()
        .with_context(|| format!("--seeds: `{a}` is not a number"))?;
    let b: u64 = b
        .parse()
        .with_context(|| format!("--seeds: `{b}` is not a number"))?;
    if b <= a {
        bail!("--seeds: `{v}` is empty");
    }
    Ok(a..b)
}

/// `cargo xtask trapmaps [--out DIR] [--seeds A..B] [--kind KIND]`.
pub fn trapmaps(root: &Path, args: &[String]) -> Result<()> {
    let (mut out, mut seeds): (Option<PathBuf>, Option<std::ops::Range<u64>>) = (None, None);
    let mut kind = MapKind::Trap;
    let mut it = args.iter();
    while let Some(a) = it.next() {
        match a.as_str() {
            "--out" => out = Some(PathBuf::from(it.next().context("--out needs a folder")?)),
            "--seeds" => seeds = Some(parse_range(it.next().context("--seeds needs A..B")?)?),
            "--kind" => kind = MapKind::parse(it.next().context("--kind needs a name")?)?,
            other => bail!(
                "trapmaps: unknown argument `{other}`\n{}",
                crate::usage(Some("trapmaps"))
            ),
        }
    }
    match seeds {
        Some(range) => {
            let dir = out.unwrap_or_else(|| root.join("target/trapmaps/custom"));
            write_set(&dir, kind, range)
        }
        None if kind != MapKind::Trap => {
            bail!("trapmaps: --kind {} needs --seeds A..B", kind.name())
        }
        None => {
            let dir = out.unwrap_or_else(|| root.join("target/trapmaps"));
            write_set(&dir.join("tuning"), kind, TUNING_SEEDS)?;
            write_set(&dir.join("test"), kind, TEST_SEEDS)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn maps_are_seeded_connected_and_carry_their_optima() {
        let a = generate(TUNING_SEEDS.start).unwrap();
        let b = generate(TUNING_SEEDS.start).unwrap();
        assert_eq!(a.blocked, b.blocked);
        assert!((20..=64).contains(&a.n));
        let text = a.to_text().unwrap();
        let grid = antnav_grid::io::matrix::parse_matrix(&text, "generated").unwrap();
        assert_eq!(grid.width(), a.n);
        assert!(text.contains(&format!("# goal-cell: {}", a.n * a.n)));
        assert!(text.contains(&format!("optimum corner-cutting: {:.6}", a.optimum_cut_m)));
        // Corner cutting never makes the optimum longer; the obstacles make it longer than the
        // free diagonal.
        assert!(a.optimum_cut_m <= a.optimum_no_cut_m + 1e-9);
        let free_diagonal = (a.n - 1) as f64 * std::f64::consts::SQRT_2;
        assert!(a.optimum_cut_m > free_diagonal + 1.0, "{}", a.optimum_cut_m);
        let c = generate(TUNING_SEEDS.start + 1).unwrap();
        assert_ne!(a.blocked, c.blocked);
    }

    #[test]
    fn the_two_seed_sets_are_disjoint_and_span_the_sizes() {
        const { assert!(TUNING_SEEDS.end <= TEST_SEEDS.start) };
        assert!(TEST_SEEDS.count() >= 20);
        let sizes: Vec<usize> = TEST_SEEDS.map(|s| generate(s).unwrap().n).collect();
        assert!(sizes.iter().any(|&n| n <= 30), "{sizes:?}");
        assert!(sizes.iter().any(|&n| n >= 50), "{sizes:?}");
    }

    #[test]
    fn the_other_kinds_are_seeded_connected_and_named() {
        for kind in [MapKind::Random, MapKind::Maze, MapKind::Rooms] {
            for seed in 0..4 {
                let a = generate_kind(kind, seed).unwrap();
                assert_eq!(a.blocked, generate_kind(kind, seed).unwrap().blocked);
                assert!((20..=64).contains(&a.n), "{} {}", kind.name(), a.n);
                // `generate_kind` keeps only maps where T is reachable: both optima exist, and
                // corner cutting never makes one longer.
                assert!(a.optimum_no_cut_m > 0.0 && a.optimum_cut_m <= a.optimum_no_cut_m + 1e-9);
                let text = a.to_text().unwrap();
                assert!(text.contains(&format!("--kind {}", kind.name())), "{text}");
                assert!(text.contains(&format!("# goal-cell: {}", a.n * a.n)));
                let blocked = a.blocked.iter().filter(|&&b| b).count() as f64;
                let share = blocked / (a.n * a.n) as f64;
                match kind {
                    // p from 0.20 to 0.35, minus the cleared corners.
                    MapKind::Random => assert!((0.1..0.45).contains(&share), "{share}"),
                    // Odd sides; corridors on the even cells, every odd-odd cell a wall.
                    MapKind::Maze => {
                        assert_eq!(a.n % 2, 1);
                        assert!(a.blocked[a.n + 1]);
                        assert!(!a.blocked[0] && !a.blocked[a.n * a.n - 1]);
                    }
                    MapKind::Rooms | MapKind::Trap => assert!(share < 0.4, "{share}"),
                }
            }
        }
        assert_ne!(
            generate_kind(MapKind::Random, 1).unwrap().blocked,
            generate_kind(MapKind::Rooms, 1).unwrap().blocked
        );
        assert!(MapKind::parse("mazes").is_err());
        // Another kind has no tuning and test sets: it needs its seeds.
        let root = std::env::temp_dir();
        let args = ["--kind".to_string(), "maze".to_string()];
        let err = trapmaps(&root, &args).unwrap_err().to_string();
        assert!(err.contains("--kind maze needs --seeds"), "{err}");
        let args = ["--kind".to_string()];
        assert!(trapmaps(&root, &args).is_err());
        assert_eq!(MapKind::parse("maze").unwrap(), MapKind::Maze);
    }

    #[test]
    fn bad_seed_ranges_are_rejected() {
        assert!(parse_range("5..5").is_err());
        assert!(parse_range("x..5").is_err());
        assert_eq!(parse_range("3..7").unwrap(), 3..7);
    }
}
