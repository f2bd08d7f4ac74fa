//! The rows of a suite run and their files: `results.json` (everything, with paths and series)
//! and `results.csv` (one row per run, the scalar columns), and merging shards.

use std::io::Write;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::SuiteError;
use crate::RunResult;

/// The fields of a drive row: the run's [`RunResult`], under its stable JSON keys.
pub type DriveFields = RunResult;

/// One run of one planner on one query of one scenario.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Row {
    /// Index in the suite's job list.
    pub job: usize,
    /// Scenario name.
    pub scenario: String,
    /// `plan` or `drive`.
    pub kind: String,
    /// Planner name.
    pub planner: String,
    /// Planner seed.
    pub seed: u64,
    /// Run index, from 0.
    pub run: usize,
    /// Diagonal rule.
    pub diagonal: String,
    /// The map or world file as the suite names it (for pairs: the pairs file).
    pub world: String,
    /// Pair name (pairs files).
    pub pair: Option<String>,
    /// Whether the run was marked for recording.
    pub record: bool,
    /// The MCAP recording written for this run, relative to the output folder (drive runs
    /// marked for recording, when the runner was given a folder for them).
    #[serde(default)]
    pub recording: Option<String>,
    /// Whether the run succeeded: a path (plan) or the goal reached (drive).
    pub ok: bool,
    /// Why it did not, in words.
    pub error: Option<String>,
    /// Length of the planner's grid path (cell centres, before any post-processing), m
    /// (Eq. 18-19); plan and drive rows.
    pub length_m: Option<f64>,
    /// Turns of the same path.
    pub turns: Option<usize>,
    /// Plan: Dijkstra's length under the same rule, m.
    pub optimum_m: Option<f64>,
    /// Plan: `100 (length − optimum) / optimum`.
    pub gap_pct: Option<f64>,
    /// Plan: first iteration at the final best-so-far length.
    pub convergence_best_so_far: Option<usize>,
    /// Plan: iteration from which the iteration-best stays at the final value.
    pub convergence_settled: Option<usize>,
    /// Plan: iterations run (colonies).
    pub iterations: Option<usize>,
    /// Plan: wall time of the planner, s (a timing field).
    pub compute_time_s: Option<f64>,
    /// Drive: the run's result.
    pub drive: Option<DriveFields>,
    /// The path: plan, the grid path's cell centres; drive, the post-processed path the
    /// tracker followed. World frame, m.
    pub path_world_m: Vec<[f64; 2]>,
    /// Plan: best-so-far length after each iteration, m (colonies).
    pub convergence_curve_m: Vec<Option<f64>>,
    /// Drive: the executed trajectory at 10 Hz, `[time_s, x_m, y_m, linear_mps, power_w,
    /// commanded_mps, cross_track_m]` (see [`EXECUTED_COLUMNS`]).
    pub executed: Vec<[f64; 7]>,
}

/// The columns of [`Row::executed`], in order.
pub const EXECUTED_COLUMNS: [&str; 7] = [
    "time_s",
    "x_m",
    "y_m",
    "linear_mps",
    "power_w",
    "commanded_mps",
    "cross_track_m",
];

/// The fields of a row that hold wall-clock times.
pub const TIMING_FIELDS: &[&str] = &[
    "compute_time_s",
    "planning_time_s",
    "sim_wall_time_s",
    "wall_time_s",
];

impl Row {
    /// The row with its wall-clock fields set to 0.
    pub fn without_timing(&self) -> Self {
        let mut r = self.clone();
        r.compute_time_s = r.compute_time_s.map(|_| 0.0);
        if let Some(d) = &mut r.drive {
            d.planning_time_s = 0.0;
            d.sim_wall_time_s = 0.0;
        }
        r
    }
}

/// What a scenario was, for reports made from the results alone.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ScenarioMeta {
    /// Name.
    pub name: String,
    /// `plan` or `drive`.
    pub kind: String,
    /// Map, world or pairs file as written.
    pub world: String,
    /// Planners in order.
    pub planners: Vec<String>,
    /// Overrides as written.
    pub set: Vec<String>,
    /// Runs per planner and query.
    pub runs: usize,
    /// Seed of run 0.
    pub seed: u64,
    /// Diagonal rule.
    pub diagonal: String,
    /// Post-processing (drive).
    pub post: String,
    /// Marked for recording.
    pub record: bool,
    /// Grid size, cells, and resolution, m.
    pub grid: (usize, usize, f64),
    /// The paper's table it reproduces.
    pub table: Option<String>,
    /// The paper's rows.
    pub paper: Vec<super::PaperRow>,
    /// The optimum of the paper's own map, m.
    pub paper_optimum_m: Option<f64>,
    /// A note on the comparison.
    pub note: Option<String>,
}

/// Every row of a suite run (or of one shard).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ResultsSet {
    /// Suite name.
    pub suite: String,
    /// Suite description.
    pub description: Option<String>,
    /// The suite file.
    pub suite_file: String,
    /// Jobs of the whole suite.
    pub jobs_total: usize,
    /// `[k, n]` for a shard, `None` for a whole run.
    pub shard: Option<[usize; 2]>,
    /// Wall time of the jobs, s (a timing field; merged shards: the longest shard's).
    pub wall_time_s: f64,
    /// The scenarios.
    pub scenarios: Vec<ScenarioMeta>,
    /// Optional scenarios left out (their data is missing), with the reason.
    pub skipped: Vec<(String, String)>,
    /// One row per job, in job order.
    pub rows: Vec<Row>,
}

/// The columns of `results.csv`, in order.
pub const CSV_COLUMNS: &[&str] = &[
    "job",
    "scenario",
    "kind",
    "planner",
    "seed",
    "run",
    "diagonal",
    "world",
    "pair",
    "record",
    "ok",
    "error",
    "length_m",
    "turns",
    "optimum_m",
    "gap_pct",
    "convergence_best_so_far",
    "convergence_settled",
    "iterations",
    "compute_time_s",
    "outcome",
    "reached_goal",
    "contacts",
    "planned_length_m",
    "executed_length_m",
    "cross_track_mean_m",
    "cross_track_rms_m",
    "cross_track_max_m",
    "travel_time_s",
    "rotation_time_s",
    "turns_planned",
    "turns_executed",
    "min_clearance_m",
    "energy_j",
    "energy_translate_j",
    "energy_rotate_j",
    "energy_motion_j",
    "energy_standby_j",
    "energy_baseline_j",
    "e_analytic_j",
    "r_analytic",
    "r_measured",
    "planning_time_s",
    "sim_wall_time_s",
];

fn opt<T: ToString>(v: Option<T>) -> String {
    v.map(|v| v.to_string()).unwrap_or_default()
}

impl ResultsSet {
    /// The set with every timing field set to 0: what must be identical between runs.
    pub fn without_timing(&self) -> Self {
        Self {
            wall_time_s: 0.0,
            rows: self.rows.iter().map(Row::without_timing).collect(),
            ..self.clone()
        }
    }

    /// The CSV record of `row`, in [`CSV_COLUMNS`] order.
    pub fn csv_record(row: &Row) -> Vec<String> {
        let d = row.drive.as_ref();
        let mut v = vec![
            row.job.to_string(),
            row.scenario.clone(),
            row.kind.clone(),
            row.planner.clone(),
            row.seed.to_string(),
            row.run.to_string(),
            row.diagonal.clone(),
            row.world.clone(),
            opt(row.pair.clone()),
            row.record.to_string(),
            row.ok.to_string(),
            opt(row.error.clone()),
            opt(row.length_m),
            opt(row.turns),
            opt(row.optimum_m),
            opt(row.gap_pct),
            opt(row.convergence_best_so_far),
            opt(row.convergence_settled),
            opt(row.iterations),
            opt(row.compute_time_s),
        ];
        v.extend([
            opt(d.map(|d| d.outcome.name().to_string())),
            opt(d.map(|d| d.reached_goal)),
            opt(d.map(|d| d.contacts)),
            opt(d.and_then(|d| d.planned_length_m)),
            opt(d.map(|d| d.executed_length_m)),
            opt(d.and_then(|d| d.cross_track_mean_m)),
            opt(d.and_then(|d| d.cross_track_rms_m)),
            opt(d.and_then(|d| d.cross_track_max_m)),
            opt(d.map(|d| d.travel_time_s)),
            opt(d.map(|d| d.rotation_time_s)),
            opt(d.and_then(|d| d.turns_planned)),
            opt(d.map(|d| d.turns_executed)),
            opt(d.map(|d| d.min_clearance_m)),
            opt(d.map(|d| d.energy_j)),
            opt(d.map(|d| d.energy_translate_j)),
            opt(d.map(|d| d.energy_rotate_j)),
            opt(d.map(|d| d.energy_motion_j)),
            opt(d.map(|d| d.energy_standby_j)),
            opt(d.map(|d| d.energy_baseline_j)),
            opt(d.and_then(|d| d.e_analytic_j)),
            opt(d.and_then(|d| d.r_analytic)),
            opt(d.and_then(|d| d.r_measured)),
            opt(d.map(|d| d.planning_time_s)),
            opt(d.map(|d| d.sim_wall_time_s)),
        ]);
        v
    }

    /// Writes `results.json` and `results.csv` into `dir`.
    pub fn write(&self, dir: &Path) -> Result<(), SuiteError> {
        std::fs::create_dir_all(dir).map_err(|error| SuiteError::Io {
            path: dir.to_path_buf(),
            error,
        })?;
        let json_path = dir.join("results.json");
        let json = serde_json::to_string_pretty(self).map_err(|e| SuiteError::Results {
            path: json_path.clone(),
            message: e.to_string(),
        })?;
        write_file(&json_path, json.as_bytes())?;
        let csv_path = dir.join("results.csv");
        let csv_err = |e: csv::Error| SuiteError::Results {
            path: csv_path.clone(),
            message: e.to_string(),
        };
        let mut w = csv::Writer::from_writer(Vec::new());
        w.write_record(CSV_COLUMNS).map_err(csv_err)?;
        for row in &self.rows {
            w.write_record(Self::csv_record(row)).map_err(csv_err)?;
        }
        let bytes = w.into_inner().map_err(|e| SuiteError::Results {
            path: csv_path.clone(),
            message: e.to_string(),
        })?;
        write_file(&csv_path, &bytes)
    }

    /// Reads a `results.json`.
    pub fn read(path: &Path) -> Result<Self, SuiteError> {
        let text = std::fs::read_to_string(path).map_err(|error| SuiteError::Io {
            path: path.to_path_buf(),
            error,
        })?;
        serde_json::from_str(&text).map_err(|e| SuiteError::Results {
            path: path.to_path_buf(),
            message: e.to_string(),
        })
    }
}

/// Writes `bytes` to `path`.
pub(crate) fn write_file(path: &Path, bytes: &[u8]) -> Result<(), SuiteError> {
    let io = |error| SuiteError::Io {
        path: path.to_path_buf(),
        error,
    };
    let mut f = std::fs::File::create(path).map_err(io)?;
    f.write_all(bytes).map_err(io)
}

/// Joins the shard outputs in `dirs` (each holding a `results.json`) into one set, rows in job
/// order: the set the unsharded run writes, apart from timing fields. Fails when the shards
/// are of different suites, overlap, or leave jobs out.
pub fn merge(dirs: &[PathBuf]) -> Result<ResultsSet, SuiteError> {
    let Some(first_dir) = dirs.first() else {
        return Err(SuiteError::Shard("no shard folders given".into()));
    };
    let mut merged = ResultsSet::read(&first_dir.join("results.json"))?;
    merged.shard = None;
    for dir in &dirs[1..] {
        let other = ResultsSet::read(&dir.join("results.json"))?;
        if other.suite != merged.suite
            || other.jobs_total != merged.jobs_total
            || other.scenarios != merged.scenarios
        {
            return Err(SuiteError::Shard(format!(
                "{} is of another suite or suite version than {}",
                dir.display(),
                first_dir.display()
            )));
        }
        merged.wall_time_s = merged.wall_time_s.max(other.wall_time_s);
        merged.rows.extend(other.rows);
    }
    merged.rows.sort_by_key(|r| r.job);
    for (i, r) in merged.rows.iter().enumerate() {
        if r.job != i {
            let what = if r.job < i {
                "appears twice"
            } else {
                "is missing"
            };
            let job = if r.job < i { r.job } else { i };
            return Err(SuiteError::Shard(format!(
                "job {job} {what} in the shards given"
            )));
        }
    }
    if merged.rows.len() != merged.jobs_total {
        return Err(SuiteError::Shard(format!(
            "the shards hold {} of {} jobs",
            merged.rows.len(),
            merged.jobs_total
        )));
    }
    Ok(merged)
}
