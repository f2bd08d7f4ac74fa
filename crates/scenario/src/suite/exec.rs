//! Running a prepared suite's jobs in parallel, one row per job.
//!
//! Each job is independent and seeded from its scenario's seed and run index, and rows are put
//! back in job order, so the rows are the same whatever the thread count (only the timing
//! fields differ).

use std::time::Instant;

use antnav_planners::{IterationSnapshot, PlanObserver};
use rayon::prelude::*;

use super::SuiteError;
use super::file::ScenarioKind;
use super::prepare::{Job, Prepared};
use super::results::{ResultsSet, Row, ScenarioMeta};
use crate::query::{PlanQuery, PlanRun};
use crate::{NoopRunObserver, RunSpec, run};

/// Shard `k` of `n` (1-based): job `i` belongs to shard `(i mod n) + 1`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// This shard, 1..=n.
    pub k: usize,
    /// Number of shards.
    pub n: usize,
}

impl Shard {
    /// Whether job `index` belongs to this shard.
    pub fn owns(&self, index: usize) -> bool {
        index % self.n + 1 == self.k
    }
}

impl std::str::FromStr for Shard {
    type Err = SuiteError;
    /// Parses `k/n`, 1 ≤ k ≤ n.
    fn from_str(s: &str) -> Result<Self, SuiteError> {
        let bad = || SuiteError::Parameter {
            name: "shard",
            message: format!("`{s}`: expected k/n with 1 <= k <= n"),
        };
        let (k, n) = s.split_once('/').ok_or_else(bad)?;
        let k: usize = k.trim().parse().map_err(|_| bad())?;
        let n: usize = n.trim().parse().map_err(|_| bad())?;
        if k == 0 || n == 0 || k > n {
            return Err(bad());
        }
        Ok(Self { k, n })
    }
}

/// Collects the best-so-far length of every colony iteration.
struct Curve(Vec<Option<f64>>);

impl PlanObserver for Curve {
    fn on_iteration(&mut self, snapshot: &IterationSnapshot<'_>) {
        self.0.push(snapshot.stats.best_so_far_length_m);
    }
    fn wants_pheromone(&self, _iteration: usize) -> bool {
        false
    }
}

/// Physics steps between two kept trajectory samples (200 Hz → 10 Hz).
const TRAJECTORY_DECIMATION: usize = 20;

fn base_row(prepared: &Prepared, job: &Job) -> Row {
    let sc = &prepared.scenarios[job.scenario];
    Row {
        job: job.index,
        scenario: sc.def.name.clone(),
        kind: sc.def.kind.name().to_string(),
        planner: sc.def.planners[job.planner].clone(),
        seed: job.seed,
        run: job.run,
        diagonal: sc.def.diagonal.name().to_string(),
        world: sc.def.source_as_written.clone(),
        pair: sc.queries[job.query].pair.clone(),
        record: sc.def.record,
        recording: None,
        ok: false,
        error: None,
        length_m: None,
        turns: None,
        optimum_m: None,
        gap_pct: None,
        convergence_best_so_far: None,
        convergence_settled: None,
        iterations: None,
        compute_time_s: None,
        drive: None,
        path_world_m: Vec::new(),
        convergence_curve_m: Vec::new(),
        executed: Vec::new(),
    }
}

/// Runs one job.
pub fn run_job(prepared: &Prepared, job: &Job) -> Row {
    let sc = &prepared.scenarios[job.scenario];
    let q = &sc.queries[job.query];
    let mut row = base_row(prepared, job);
    match sc.def.kind {
        ScenarioKind::Plan => {
            let (Some(start), Some(goal)) = (q.start_cell, q.goal_cell) else {
                row.error = Some("plan query without cells".into());
                return row;
            };
            let query = PlanQuery {
                grid: &sc.grid,
                start,
                goal,
                diagonal: sc.def.diagonal,
                cancel: None,
            };
            let mut curve = Curve(Vec::new());
            let PlanRun {
                result,
                compute_time_s,
            } = query.plan(sc.planners[job.planner].as_ref(), job.seed, &mut curve);
            row.compute_time_s = Some(compute_time_s);
            row.optimum_m = q.optimum_m;
            row.convergence_curve_m = curve.0;
            match result {
                Ok(o) => {
                    row.ok = true;
                    row.length_m = Some(o.length_m);
                    row.turns = Some(o.turns);
                    row.gap_pct = q.optimum_m.map(|opt| 100.0 * (o.length_m - opt) / opt);
                    if let Some(c) = o.stats.convergence {
                        row.convergence_best_so_far = c.best_so_far_reached;
                        row.convergence_settled = c.iteration_best_settled;
                        row.iterations = Some(o.stats.iterations.len());
                    }
                    row.path_world_m = o.path.iter().map(|&c| sc.grid.world_from_cell(c)).collect();
                }
                Err(e) => row.error = Some(e.to_string()),
            }
        }
        ScenarioKind::Drive => {
            let Some(world) = &sc.world else {
                row.error = Some("drive scenario without a world".into());
                return row;
            };
            let planner = &sc.def.planners[job.planner];
            let mut spec = RunSpec::new(
                world.clone(),
                sc.robot.clone(),
                q.start_m,
                q.goal_m,
                planner,
            );
            spec.start_yaw_rad = q.start_yaw_rad;
            spec.goal_yaw_rad = q.goal_yaw_rad;
            spec.overrides = sc.def.overrides_for(planner);
            spec.seed = job.seed;
            spec.diagonal = sc.def.diagonal;
            spec.post = sc.def.post;
            spec.calibrations = prepared.calibrations.clone();
            let recording = match (&prepared.record_dir, sc.def.record) {
                (Some(dir), true) => {
                    let name = format!(
                        "{}-{}-{planner}-run{}.mcap",
                        sc.def.name,
                        q.pair.as_deref().unwrap_or("query"),
                        job.run
                    )
                    .replace(
                        |c: char| !(c.is_ascii_alphanumeric() || "-_.".contains(c)),
                        "_",
                    );
                    let path = dir.join(&name);
                    match antnav_record::mcap_recorder(
                        &path,
                        &antnav_record::RecordOptions::default(),
                    ) {
                        Ok(recorder) => Some((
                            name,
                            crate::record::RecordingObserver::new(recorder, &sc.robot, true),
                        )),
                        Err(e) => {
                            row.error = Some(format!("recording {}: {e}", path.display()));
                            return row;
                        }
                    }
                }
                _ => None,
            };
            let output = match recording {
                None => run(&spec, &mut NoopRunObserver),
                Some((name, mut observer)) => {
                    let output = run(&spec, &mut observer);
                    if output.is_ok() {
                        match observer.finish() {
                            Ok(()) => {
                                let folder = prepared
                                    .record_dir
                                    .as_ref()
                                    .and_then(|d| d.file_name())
                                    .map_or_else(String::new, |f| {
                                        format!("{}/", f.to_string_lossy())
                                    });
                                row.recording = Some(format!("{folder}{name}"));
                            }
                            Err(e) => {
                                row.error = Some(format!("recording {name}: {e}"));
                                return row;
                            }
                        }
                    }
                    output
                }
            };
            match output {
                Ok(out) => {
                    let r = &out.result;
                    row.ok = r.reached_goal;
                    if !r.reached_goal {
                        row.error = Some(format!("{}: {}", r.outcome, out.detail));
                    }
                    row.drive = Some(r.clone());
                    if let Some(p) = &out.processed {
                        row.length_m = Some(p.before.length_m);
                        row.turns = Some(p.before.turns);
                    }
                    row.path_world_m = out
                        .processed
                        .as_ref()
                        .map(|p| p.points_world_m.clone())
                        .unwrap_or_default();
                    let n = out.trajectory.len();
                    row.executed = out
                        .trajectory
                        .iter()
                        .enumerate()
                        .filter(|(i, _)| i % TRAJECTORY_DECIMATION == 0 || i + 1 == n)
                        .map(|(_, s)| {
                            [
                                s.time_s,
                                s.x_m,
                                s.y_m,
                                s.linear_mps,
                                s.power_w,
                                s.commanded_mps,
                                s.cross_track_m,
                            ]
                        })
                        .collect();
                }
                Err(e) => row.error = Some(e.to_string()),
            }
        }
    }
    row
}

/// The scenario descriptions the results carry.
pub fn scenario_meta(prepared: &Prepared) -> Vec<ScenarioMeta> {
    prepared
        .scenarios
        .iter()
        .map(|sc| {
            let d = &sc.def;
            ScenarioMeta {
                name: d.name.clone(),
                kind: d.kind.name().to_string(),
                world: d.source_as_written.clone(),
                planners: d.planners.clone(),
                set: d
                    .overrides
                    .iter()
                    .map(|o| match &o.planner {
                        Some(p) => format!("{p}:{}={}", o.key, o.value),
                        None => format!("{}={}", o.key, o.value),
                    })
                    .collect(),
                runs: d.runs,
                seed: d.seed,
                diagonal: d.diagonal.name().to_string(),
                post: d.post.name().to_string(),
                record: d.record,
                grid: (sc.grid.width(), sc.grid.height(), sc.grid.resolution_m()),
                table: d.table.clone(),
                paper: d.paper.clone(),
                paper_optimum_m: d.paper_optimum_m,
                note: d.note.clone(),
            }
        })
        .collect()
}

/// Runs the jobs of `prepared` (those of `shard`, when given) on `threads` threads, calling
/// `progress` after each job (from the worker threads), and returns the rows in job order.
pub fn run_jobs(
    prepared: &Prepared,
    threads: usize,
    shard: Option<Shard>,
    progress: &(dyn Fn(&Row) + Sync),
) -> Result<ResultsSet, SuiteError> {
    if threads == 0 {
        return Err(SuiteError::Parameter {
            name: "jobs",
            message: "at least 1 thread".into(),
        });
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| SuiteError::Parameter {
            name: "jobs",
            message: e.to_string(),
        })?;
    let jobs: Vec<&Job> = prepared
        .jobs
        .iter()
        .filter(|j| shard.is_none_or(|s| s.owns(j.index)))
        .collect();
    let t0 = Instant::now();
    let rows: Vec<Row> = pool.install(|| {
        jobs.par_iter()
            .with_max_len(1)
            .map(|job| {
                let row = run_job(prepared, job);
                progress(&row);
                row
            })
            .collect()
    });
    Ok(ResultsSet {
        suite: prepared.suite.name.clone(),
        description: prepared.suite.description.clone(),
        suite_file: prepared.suite.path.display().to_string(),
        jobs_total: prepared.jobs.len(),
        shard: shard.map(|s| [s.k, s.n]),
        wall_time_s: t0.elapsed().as_secs_f64(),
        scenarios: scenario_meta(prepared),
        skipped: prepared.skipped.clone(),
        rows,
    })
}
