//! Seeded, deterministic fuzzing of antnav's file readers on the stable toolchain.
//!
//! Each [`Reader`] is a harness around one reader of the project: the 0/1 matrix, MovingAI map and
//! scenario files, ROS map_server YAML and PGM, world TOML, URDF and the motor sidecar, scenario
//! suite files and start/goal pairs files. [`run_reader`] feeds it inputs made by [`input`] from a
//! seeded ChaCha stream, one per (seed, reader, index): arbitrary bytes, printable noise and
//! structure-aware mutations of the project's own files (numbers swapped for extreme ones, lines
//! duplicated, dropped, swapped or spliced in from another file, bytes flipped, ranges cut or
//! doubled). A reader passes an input when it returns (a value or an error) without panicking,
//! within the time limit, and with its peak memory within [`memory_bound`] of the input's size,
//! measured by the counting global allocator of [`alloc`] that the harness binary installs.
//! Inputs that fail are written to `regressions/<reader>/`, which `tests/regressions.rs` replays.

pub mod alloc;

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use antnav_grid::io::{matrix, movingai, ros};
use antnav_robot::{DiffDriveModel, Electronics, MotorConstants};
use antnav_scenario::PairsFile;
use antnav_scenario::suite::SuiteFile;
use antnav_world::World;
use rand::rngs::ChaCha8Rng;
use rand::{RngExt, SeedableRng};

/// The repository root.
pub fn repo_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// One reader under test.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Reader {
    /// `antnav_grid::io::matrix::parse_matrix` (0/1 rows and MATLAB `G=[...]`).
    Matrix,
    /// `antnav_grid::io::movingai::parse_map`.
    MovingAiMap,
    /// `antnav_grid::io::movingai::parse_scen`.
    MovingAiScen,
    /// `antnav_grid::io::ros::parse_map_yaml`.
    RosYaml,
    /// `antnav_grid::io::ros::parse_pgm`, then `grid_from_image` under our lab map's YAML.
    RosPgm,
    /// `antnav_world::World::from_toml_str` (relative map paths resolve in `worlds/`).
    WorldToml,
    /// `antnav_robot::DiffDriveModel::from_urdf_str` with the XL430 constants.
    Urdf,
    /// `MotorConstants::from_toml_str` and `Electronics::from_toml_str` on the same text.
    MotorSidecar,
    /// `antnav_scenario::suite::SuiteFile::from_toml_str` (paths resolve in `scenarios/`).
    SuiteFile,
    /// `antnav_scenario::PairsFile::from_toml_str`.
    PairsFile,
}

/// Every reader, in a fixed order.
pub const READERS: [Reader; 10] = [
    Reader::Matrix,
    Reader::MovingAiMap,
    Reader::MovingAiScen,
    Reader::RosYaml,
    Reader::RosPgm,
    Reader::WorldToml,
    Reader::Urdf,
    Reader::MotorSidecar,
    Reader::SuiteFile,
    Reader::PairsFile,
];

impl Reader {
    /// The reader's name on the command line and as its regression folder.
    pub fn name(self) -> &'static str {
        match self {
            Reader::Matrix => "matrix",
            Reader::MovingAiMap => "movingai-map",
            Reader::MovingAiScen => "movingai-scen",
            Reader::RosYaml => "ros-yaml",
            Reader::RosPgm => "ros-pgm",
            Reader::WorldToml => "world-toml",
            Reader::Urdf => "urdf",
            Reader::MotorSidecar => "motor-sidecar",
            Reader::SuiteFile => "suite-file",
            Reader::PairsFile => "pairs-file",
        }
    }

    /// The reader called `name`.
    pub fn from_name(name: &str) -> Option<Reader> {
        READERS.into_iter().find(|r| r.name() == name)
    }

    /// The project's own files of this reader's format, the seeds of the mutations.
    pub fn corpus(self) -> std::io::Result<Vec<Vec<u8>>> {
        let root = repo_root();
        let files = |dir: &str, ext: &str| -> std::io::Result<Vec<Vec<u8>>> {
            let mut paths: Vec<PathBuf> = std::fs::read_dir(root.join(dir))?
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| p.extension().is_some_and(|x| x == ext))
                .collect();
            paths.sort();
            paths.iter().map(std::fs::read).collect()
        };
        let matrices = || -> std::io::Result<Vec<String>> {
            let mut texts = Vec::new();
            for dir in ["worlds", "worlds/heldout"] {
                for bytes in files(dir, "txt")? {
                    texts.push(String::from_utf8_lossy(&bytes).into_owned());
                }
            }
            Ok(texts)
        };
        Ok(match self {
            Reader::Matrix => {
                let mut c = files("worlds", "txt")?;
                c.extend(files("worlds/heldout", "txt")?);
                c.extend(files("crates/world/tests/fixtures", "txt")?);
                c
            }
            // No MovingAI files of our own: our matrices written in MovingAI's format.
            Reader::MovingAiMap => matrices()?
                .iter()
                .filter_map(|t| matrix::parse_matrix(t, "corpus").ok())
                .map(|g| movingai_map_text(&g).into_bytes())
                .collect(),
            Reader::MovingAiScen => matrices()?
                .iter()
                .filter_map(|t| matrix::parse_matrix(t, "corpus").ok())
                .map(|g| movingai_scen_text(&g).into_bytes())
                .collect(),
            Reader::RosYaml => {
                let mut c = files("worlds/maps", "yaml")?;
                c.extend(files("crates/grid/tests/fixtures/ros", "yaml")?);
                c
            }
            Reader::RosPgm => {
                let mut c = files("worlds/maps", "pgm")?;
                c.extend(files("crates/grid/tests/fixtures/ros", "pgm")?);
                c
            }
            Reader::WorldToml => {
                let mut c = files("worlds", "toml")?;
                c.extend(files("crates/world/tests/fixtures", "toml")?);
                c
            }
            Reader::Urdf => files("robots", "urdf")?,
            Reader::MotorSidecar => files("robots", "toml")?,
            Reader::SuiteFile => files("scenarios", "toml")?,
            Reader::PairsFile => files("scenarios/pairs", "toml")?,
        })
    }

    /// Runs the reader on `bytes`. Text readers see the bytes as UTF-8, invalid sequences
    /// replaced (the file readers refuse invalid UTF-8 before parsing). Whether it returned a
    /// value or an error does not matter here; only that it returned.
    pub fn run(self, bytes: &[u8]) {
        let text = String::from_utf8_lossy(bytes);
        let root = repo_root();
        match self {
            Reader::Matrix => drop(matrix::parse_matrix(&text, "fuzz.txt")),
            Reader::MovingAiMap => drop(movingai::parse_map(&text, "fuzz.map")),
            Reader::MovingAiScen => drop(movingai::parse_scen(&text, "fuzz.scen")),
            Reader::RosYaml => drop(ros::parse_map_yaml(&text, "fuzz.yaml")),
            Reader::RosPgm => {
                if let Ok(image) = ros::parse_pgm(bytes, "fuzz.pgm") {
                    let meta = ros::parse_map_yaml(LAB_YAML, "lab_scan.yaml");
                    if let Ok(meta) = meta {
                        drop(ros::grid_from_image(&meta, &image, "fuzz.pgm"));
                    }
                }
            }
            Reader::WorldToml => {
                let source = root.join("worlds/fuzz.toml");
                drop(World::from_toml_str(&text, &source.display().to_string()));
            }
            Reader::Urdf => drop(DiffDriveModel::from_urdf_str(
                &text,
                "fuzz.urdf",
                MotorConstants::xl430_w250_t(),
            )),
            Reader::MotorSidecar => {
                drop(MotorConstants::from_toml_str(&text, "fuzz.motors.toml"));
                drop(Electronics::from_toml_str(&text, "fuzz.motors.toml"));
            }
            Reader::SuiteFile => {
                let dir = root.join("scenarios");
                drop(SuiteFile::from_toml_str(
                    &text,
                    &dir.join("fuzz.toml"),
                    &dir,
                ));
            }
            Reader::PairsFile => drop(PairsFile::from_toml_str(&text, "fuzz.toml")),
        }
    }
}

/// The YAML the PGM harness reads images under (our lab map's, as the repository has it).
const LAB_YAML: &str = include_str!("../../../worlds/maps/lab_scan.yaml");

/// `grid` as a MovingAI `.map` text (`@` obstacles, `.` free, top row first).
pub fn movingai_map_text(grid: &antnav_grid::OccupancyGrid) -> String {
    let mut out = format!(
        "type octile\nheight {}\nwidth {}\nmap\n",
        grid.height(),
        grid.width()
    );
    for y in (0..grid.height()).rev() {
        for x in 0..grid.width() {
            let free = grid.is_free(antnav_grid::GridCoord::new(x, y));
            out.push(if free { '.' } else { '@' });
        }
        out.push('\n');
    }
    out
}

/// A MovingAI `.scen` text over `grid`: a few queries between free cells, lengths as printed by
/// the benchmark's `%g` files (not optimal; the reader does not check them).
pub fn movingai_scen_text(grid: &antnav_grid::OccupancyGrid) -> String {
    let (w, h) = (grid.width(), grid.height());
    let free: Vec<(usize, usize)> = (0..h)
        .flat_map(|y| (0..w).map(move |x| (x, y)))
        .filter(|&(x, y)| grid.is_free(antnav_grid::GridCoord::new(x, h - 1 - y)))
        .collect();
    let mut out = String::from("version 1\n");
    for (i, pair) in free.windows(2).step_by(free.len().max(8) / 8).enumerate() {
        let ((sx, sy), (gx, gy)) = (pair[0], pair[1]);
        let len = (sx.abs_diff(gx) + sy.abs_diff(gy)) as f64 * std::f64::consts::SQRT_2;
        out.push_str(&format!(
            "{}\tfuzz.map\t{w}\t{h}\t{sx}\t{sy}\t{gx}\t{gy}\t{len:.5}\n",
            i / 10
        ));
    }
    out
}

/// Numbers that readers meet at their edges: zero, signs, the sizes that overflow, ten to the
/// ninth cells, non-finite values.
const EXTREME_NUMBERS: [&str; 20] = [
    "0",
    "-1",
    "1",
    "-0",
    "0.0",
    "1000000000",
    "100000",
    "65536",
    "4294967296",
    "18446744073709551616",
    "9223372036854775807",
    "1e9",
    "1e308",
    "1e309",
    "-1e309",
    "nan",
    "inf",
    "-inf",
    "0.000001",
    "2147483648",
];

/// Tokens that break structure: brackets, quotes, separators, a BOM, a multibyte character.
const TOKENS: [&str; 16] = [
    "[", "]", "{", "}", "=", "\"", "'", ",", "\n", "\r\n", "\t", "#", "\u{feff}", "é", "[[", "<",
];

/// The `index`-th input for a reader seeded by `seed`: the same (seed, index, corpus) give the
/// same bytes.
pub fn input(seed: u64, index: u64, corpus: &[Vec<u8>]) -> Vec<u8> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(index);
    let kind = rng.random_range(0..10u32);
    if kind == 0 || corpus.is_empty() {
        let n = rng.random_range(0..256usize);
        return (0..n).map(|_| rng.random::<u8>()).collect();
    }
    if kind == 1 {
        let n = rng.random_range(0..512usize);
        return (0..n)
            .map(|_| {
                let c = rng.random_range(0..100u8);
                match c {
                    0..=94 => b' ' + c,
                    _ => b'\n',
                }
            })
            .collect();
    }
    let mut bytes = corpus[rng.random_range(0..corpus.len())].clone();
    let mutations = rng.random_range(1..=8u32);
    for _ in 0..mutations {
        mutate(&mut rng, &mut bytes, corpus);
    }
    bytes
}

/// One mutation of `bytes`.
fn mutate(rng: &mut ChaCha8Rng, bytes: &mut Vec<u8>, corpus: &[Vec<u8>]) {
    let len = bytes.len();
    let at = |rng: &mut ChaCha8Rng| rng.random_range(0..=len);
    match rng.random_range(0..10u32) {
        // A number replaced by an extreme one.
        0 | 1 => {
            let starts: Vec<usize> = (0..len)
                .filter(|&i| {
                    bytes[i].is_ascii_digit() && (i == 0 || !bytes[i - 1].is_ascii_alphanumeric())
                })
                .collect();
            if starts.is_empty() {
                return;
            }
            let s = starts[rng.random_range(0..starts.len())];
            let mut e = s;
            while e < len && (bytes[e].is_ascii_digit() || matches!(bytes[e], b'.' | b'e' | b'-')) {
                e += 1;
            }
            let with = EXTREME_NUMBERS[rng.random_range(0..EXTREME_NUMBERS.len())];
            bytes.splice(s..e, with.bytes());
        }
        // A line duplicated, dropped, or swapped with another.
        2 => {
            let mut lines: Vec<Vec<u8>> =
                bytes.split(|&b| b == b'\n').map(<[u8]>::to_vec).collect();
            let n = lines.len();
            let (i, j) = (rng.random_range(0..n), rng.random_range(0..n));
            match rng.random_range(0..3u32) {
                0 => {
                    let times = rng.random_range(1..=4usize);
                    for _ in 0..times {
                        lines.insert(i, lines[i].clone());
                    }
                }
                1 => drop(lines.remove(i)),
                _ => lines.swap(i, j),
            }
            *bytes = lines.join(&b'\n');
        }
        // A line of another file spliced in.
        3 => {
            let other = &corpus[rng.random_range(0..corpus.len())];
            let lines: Vec<&[u8]> = other.split(|&b| b == b'\n').collect();
            let line = lines[rng.random_range(0..lines.len())];
            let p = at(rng);
            let mut ins = line.to_vec();
            ins.push(b'\n');
            bytes.splice(p..p, ins);
        }
        // A structural token inserted.
        4 => {
            let p = at(rng);
            let t = TOKENS[rng.random_range(0..TOKENS.len())];
            bytes.splice(p..p, t.bytes());
        }
        // A byte set to any value.
        5 => {
            if len > 0 {
                let i = rng.random_range(0..len);
                bytes[i] = rng.random();
            }
        }
        // A range cut.
        6 => {
            let (a, b) = (at(rng), at(rng));
            bytes.drain(a.min(b)..a.max(b).min(a.min(b) + 64));
        }
        // A range doubled.
        7 => {
            let (a, b) = (at(rng), at(rng));
            let (a, b) = (a.min(b), a.max(b).min(a.min(b) + 256));
            let copy = bytes[a..b].to_vec();
            bytes.splice(b..b, copy);
        }
        // Truncated.
        8 => {
            let p = at(rng);
            bytes.truncate(p);
        }
        // A few random bytes inserted.
        _ => {
            let p = at(rng);
            let n = rng.random_range(1..=8usize);
            let ins: Vec<u8> = (0..n).map(|_| rng.random()).collect();
            bytes.splice(p..p, ins);
        }
    }
}

/// The most memory one input may take while it is read: 16 MiB plus 256 bytes per input byte.
/// Our largest own file (the lab map PGM) reads in well under it; a header that claims 10^9
/// cells and is believed does not.
pub fn memory_bound(input_len: usize) -> usize {
    16 * 1024 * 1024 + 256 * input_len
}

/// What went wrong with one input.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Failure {
    /// The reader panicked, with the panic's message.
    Panic(String),
    /// The reader took longer than the time limit.
    Slow(Duration),
    /// The reader's peak memory exceeded [`memory_bound`].
    Memory {
        /// Peak bytes above those live before the call.
        peak_bytes: usize,
        /// The bound.
        bound_bytes: usize,
    },
}

/// How a reader fared over a run.
#[derive(Clone, Debug, Default)]
pub struct ReaderReport {
    /// Inputs tried.
    pub inputs: u64,
    /// The inputs that failed, by index, with their bytes.
    pub failures: Vec<(u64, Failure, Vec<u8>)>,
    /// The most memory any input took above what was live before it, bytes.
    pub peak_bytes: usize,
    /// The slowest input.
    pub slowest: Duration,
    /// Wall time of the run.
    pub elapsed: Duration,
}

/// The peak-memory probe of the counting allocator, when the binary installs one.
pub trait MemoryProbe {
    /// Starts a new peak; returns the bytes live now.
    fn reset_peak(&self) -> usize;
    /// The peak since the reset, bytes.
    fn peak_bytes(&self) -> usize;
    /// Names the input in flight.
    fn set_in_flight(&self, index: usize);
}

impl MemoryProbe for alloc::CountingAlloc {
    fn reset_peak(&self) -> usize {
        alloc::CountingAlloc::reset_peak(self)
    }
    fn peak_bytes(&self) -> usize {
        alloc::CountingAlloc::peak_bytes(self)
    }
    fn set_in_flight(&self, index: usize) {
        alloc::CountingAlloc::set_in_flight(self, index);
    }
}

/// Runs one input through `reader` and says what went wrong, if anything.
pub fn check_one(
    reader: Reader,
    bytes: &[u8],
    probe: &dyn MemoryProbe,
    time_limit: Duration,
) -> (Option<Failure>, usize, Duration) {
    let before = probe.reset_peak();
    let t0 = Instant::now();
    let result = catch_unwind(AssertUnwindSafe(|| reader.run(bytes)));
    let took = t0.elapsed();
    let peak = probe.peak_bytes().saturating_sub(before);
    let bound = memory_bound(bytes.len());
    let failure = match result {
        Err(payload) => Some(Failure::Panic(panic_message(payload.as_ref()))),
        Ok(()) if took > time_limit => Some(Failure::Slow(took)),
        Ok(()) if peak > bound => Some(Failure::Memory {
            peak_bytes: peak,
            bound_bytes: bound,
        }),
        Ok(()) => None,
    };
    (failure, peak, took)
}

fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        (*s).to_string()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "a panic without a message".to_string()
    }
}

/// The seed of `reader`'s own input stream under the run's `seed`, so adding a reader changes
/// no other reader's inputs.
pub fn reader_seed(seed: u64, reader: Reader) -> u64 {
    let position = READERS.iter().position(|r| *r == reader).unwrap_or(0) as u64;
    seed ^ (position + 1).wrapping_mul(0x9e37_79b9_7f4a_7c15)
}

/// Runs `inputs` inputs of seed `seed` through `reader`.
pub fn run_reader(
    reader: Reader,
    corpus: &[Vec<u8>],
    seed: u64,
    inputs: u64,
    probe: &dyn MemoryProbe,
    time_limit: Duration,
) -> ReaderReport {
    let t0 = Instant::now();
    let mut report = ReaderReport {
        inputs,
        ..ReaderReport::default()
    };
    let reader_seed = reader_seed(seed, reader);
    for index in 0..inputs {
        let bytes = input(reader_seed, index, corpus);
        probe.set_in_flight(index as usize);
        let (failure, peak, took) = check_one(reader, &bytes, probe, time_limit);
        report.peak_bytes = report.peak_bytes.max(peak);
        report.slowest = report.slowest.max(took);
        if let Some(f) = failure {
            report.failures.push((index, f, bytes));
        }
    }
    report.elapsed = t0.elapsed();
    report
}

/// The regression inputs of `reader`: the files of `regressions/<name>/`, sorted.
pub fn regression_files(reader: Reader) -> std::io::Result<Vec<PathBuf>> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("regressions")
        .join(reader.name());
    if !dir.is_dir() {
        return Ok(Vec::new());
    }
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.is_file())
        .collect();
    files.sort();
    Ok(files)
}
