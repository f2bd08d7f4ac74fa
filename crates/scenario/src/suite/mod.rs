//! Scenario suites: a TOML file of plan and drive scenarios, expanded into jobs, run in
//! parallel with deterministic results, and written as `results.json`, `results.csv`,
//! `report.md` and SVG plots.
//!
//! - [`file`](mod@file): the suite format and its parser (errors name file, line and key).
//! - [`prepare()`]: loads every map, world, pairs file and robot and builds every planner once,
//!   so bad input fails before anything runs; expands the scenarios into [`Job`]s.
//! - [`run_jobs`]: runs jobs on a rayon pool of a given size; each job's seed comes from its
//!   scenario's seed and run index, so results do not depend on the thread count. A failed job
//!   (no path, collision, timeout, stall) is a row with its reason.
//! - [`results`]: rows, the results set, its JSON and CSV forms, and merging shards.
//! - [`report`]: `report.md`, every figure computed from the rows; [`verdict`]: its opening
//!   section, which planner to use on what, read off the same figures.
//! - [`plots`]: SVG plots (plotters).

pub mod exec;
pub mod file;
pub mod plots;
pub mod prepare;
pub mod report;
pub mod results;
pub mod verdict;

pub use exec::{Shard, run_jobs};
pub use file::{Endpoint, MapSource, Override, PaperRow, ScenarioDef, ScenarioKind, SuiteFile};
pub use prepare::{Job, Prepared, PreparedScenario, Query, prepare};
pub use results::{DriveFields, ResultsSet, Row, merge};

use std::path::PathBuf;

/// What can stop a suite before or after its runs (a failing run is a row, not an error).
#[derive(Debug, thiserror::Error)]
pub enum SuiteError {
    /// The suite file is malformed or names something that does not work.
    #[error("{file}:{line}: {key}: {message}")]
    File {
        /// The suite file.
        file: String,
        /// 1-based line (0 when unknown).
        line: usize,
        /// The key at fault.
        key: String,
        /// What is wrong.
        message: String,
    },
    /// A file could not be read or written.
    #[error("{path}: {error}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The OS error.
        error: std::io::Error,
    },
    /// A results file is malformed.
    #[error("{path}: {message}")]
    Results {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// Shards that do not belong together, or a bad shard spec.
    #[error("shard: {0}")]
    Shard(String),
    /// A parameter of the call is out of range (names it).
    #[error("{name}: {message}")]
    Parameter {
        /// The parameter.
        name: &'static str,
        /// What is wrong.
        message: String,
    },
    /// A plot could not be drawn.
    #[error("plot {path}: {message}")]
    Plot {
        /// The file.
        path: PathBuf,
        /// What went wrong.
        message: String,
    },
}

/// Writes `results.json`, `results.csv`, the SVG plots and `report.md` into `dir`; `prepared`
/// gives the grids the plots draw. Returns the files written.
pub fn write_outputs(
    results: &ResultsSet,
    prepared: &Prepared,
    dir: &std::path::Path,
) -> Result<Vec<PathBuf>, SuiteError> {
    results.write(dir)?;
    let mut written = vec![dir.join("results.json"), dir.join("results.csv")];
    let maps: Vec<plots::ScenarioMap<'_>> = prepared
        .scenarios
        .iter()
        .map(|s| plots::ScenarioMap {
            grid: &s.grid,
            world: s.world.as_ref(),
        })
        .collect();
    let plots = plots::draw_all(results, &maps, dir)?;
    for p in &plots {
        written.extend(p.files().map(|f| dir.join(f)));
    }
    let report = report::render(results, &plots);
    results::write_file(&dir.join("report.md"), report.as_bytes())?;
    written.push(dir.join("report.md"));
    Ok(written)
}
