//! `antnav plan`: plan on a map with one or more planners, once or over several seeded runs.
//!
//! One planner and one run prints the path, its metrics and compute time (text draws the map);
//! several planners or runs print one table with the paper's columns (Tables 4, 6, 7, 9, 11).
//! `--format json` is the stable machine interface: for one planner and one run, an object with
//! `planner`, `length`, `turns`, `path`, `metrics`, `compute_time_s` and more; otherwise
//! `{"map", "diagonal", "optimum", "summaries": [...], "runs": [...]}` with one such object per run.

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use antnav_grid::distance::distance_transform;
use antnav_grid::numbering::{coord_from_paper_number, paper_number_from_coord};
use antnav_grid::{CellState, DiagonalRule, GridCoord, OccupancyGrid, inflate};
use antnav_plan::metrics::{MetricsConfig, PathMetrics, SafetyParams};
use antnav_plan::summary::RunSummary;
use antnav_plan::{NoopObserver, PlanError, PlanOutcome, PlanRequest, registry, validate_request};
use anyhow::{Context, Result, bail};
use serde_json::{Value, json};

use crate::args::parse_numbers;
use crate::maps::load_grid;

/// Output format.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Format {
    /// Human-readable text.
    Text,
    /// JSON on stdout.
    Json,
}

/// Flags of `antnav plan`.
#[derive(Debug, clap::Args)]
pub struct PlanArgs {
    /// Map file: `.map` (MovingAI), `.yaml` (ROS map_server), otherwise 0/1 matrix text.
    #[arg(long)]
    map: PathBuf,
    /// Start as a world point `X,Y` in m (on unit grids the paper's coordinates: 0.5,19.5 is cell 1).
    #[arg(
        long,
        value_name = "X,Y",
        allow_hyphen_values = true,
        required_unless_present = "start_cell",
        conflicts_with = "start_cell"
    )]
    start: Option<String>,
    /// Start as a cell number of the paper's Eq. 1 (1 = top-left, row by row).
    #[arg(long, value_name = "N")]
    start_cell: Option<u64>,
    /// Goal as a world point `X,Y` in m.
    #[arg(
        long,
        value_name = "X,Y",
        allow_hyphen_values = true,
        required_unless_present = "goal_cell",
        conflicts_with = "goal_cell"
    )]
    goal: Option<String>,
    /// Goal as a cell number of the paper's Eq. 1.
    #[arg(long, value_name = "N")]
    goal_cell: Option<u64>,
    /// Planners, comma-separated (see `antnav planners`).
    #[arg(long, value_delimiter = ',', default_value = "astar")]
    planner: Vec<String>,
    /// Diagonal rule: no-corner-cutting or corner-cutting.
    #[arg(long, default_value = "no-corner-cutting")]
    diagonal: DiagonalRule,
    /// Seed of run 1; run r uses seed + r − 1.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Runs per planner.
    #[arg(long, default_value_t = 1)]
    runs: usize,
    /// Parameter override `KEY=VALUE` for every planner, or `PLANNER:KEY=VALUE` for one.
    #[arg(long = "set", value_name = "[PLANNER:]KEY=VALUE")]
    set: Vec<String>,
    /// Inflate obstacles by this radius (m) before planning.
    #[arg(long, default_value_t = 0.0)]
    inflate_m: f64,
    /// Robot URDF whose energy constants (calibrated on the simulated robot) score E and R
    /// (Eq. 24–31) and `ieaco-r`'s ranking. Default: the TurtleBot3 Burger, built in.
    #[arg(long)]
    robot: Option<PathBuf>,
    /// Safety radius R_s of Eq. 20–23, m. Default: 0.5 (Table 5), or the inflation radius plus
    /// one cell when inflating.
    #[arg(long)]
    safety_radius_m: Option<f64>,
    /// Output format.
    #[arg(long, value_enum, default_value = "text")]
    format: Format,
    /// Recording of the colony (one planner, one run): `--record FILE.mcap`, `--rerun FILE.rrd`.
    #[command(flatten)]
    recording: crate::record::RecordArgs,
}

/// Feeds a planner's iterations to a run recorder.
struct RecordPlan<'a> {
    observer: &'a mut antnav_scenario::RecordingObserver,
    grid: &'a OccupancyGrid,
}

impl antnav_plan::PlanObserver for RecordPlan<'_> {
    fn on_iteration(&mut self, snapshot: &antnav_plan::IterationSnapshot<'_>) {
        use antnav_scenario::RunObserver;
        self.observer.on_plan_iteration(snapshot, self.grid);
    }
    fn wants_pheromone(&self) -> bool {
        use antnav_scenario::RunObserver;
        self.observer.wants_pheromone()
    }
}

/// Resolves `--start`/`--start-cell` (or the goal pair) into a cell.
fn resolve_cell(
    grid: &OccupancyGrid,
    flag: &str,
    point: Option<&str>,
    cell: Option<u64>,
) -> Result<GridCoord> {
    match (point, cell) {
        (_, Some(n)) => coord_from_paper_number(grid.width(), grid.height(), n)
            .with_context(|| format!("--{flag}-cell {n}")),
        (Some(p), None) => {
            let [x, y] = parse_numbers::<2>(flag, p, "X,Y in m")?;
            grid.cell_from_world(x, y).with_context(|| {
                format!(
                    "--{flag} {x},{y} is outside the map ({}x{} cells of {} m)",
                    grid.width(),
                    grid.height(),
                    grid.resolution_m()
                )
            })
        }
        (None, None) => bail!("one of --{flag} and --{flag}-cell is required"),
    }
}

/// Splits `--set` values into per-planner override lists.
fn overrides_for(planner: &str, set: &[String]) -> Result<Vec<(String, String)>> {
    let mut out = Vec::new();
    for item in set {
        let (target, kv) = match item.split_once(':') {
            Some((p, kv)) if !p.contains('=') => (Some(p), kv),
            _ => (None, item.as_str()),
        };
        let Some((k, v)) = kv.split_once('=') else {
            bail!("--set `{item}`: expected [PLANNER:]KEY=VALUE");
        };
        if target.is_none_or(|t| t == planner) {
            out.push((k.trim().to_string(), v.trim().to_string()));
        }
    }
    Ok(out)
}

/// Exit code for a planning error: 1 when no path could be found, 2 for bad input.
pub fn exit_code_for(e: &PlanError) -> ExitCode {
    match e {
        PlanError::NoPath { .. }
        | PlanError::BudgetExhausted { .. }
        | PlanError::NoAntSucceeded { .. }
        | PlanError::Cancelled => ExitCode::from(1),
        _ => ExitCode::from(2),
    }
}

/// Runs `antnav plan`.
pub fn run(args: &PlanArgs) -> Result<ExitCode> {
    if args.runs == 0 {
        bail!("--runs must be at least 1");
    }
    if !(args.inflate_m.is_finite() && args.inflate_m >= 0.0) {
        bail!(
            "--inflate-m {} must be a finite non-negative radius",
            args.inflate_m
        );
    }
    let map = load_grid(&args.map)?;
    let grid = if args.inflate_m > 0.0 {
        inflate::inflate(&map, args.inflate_m)?
    } else {
        map.clone()
    };
    let start = resolve_cell(&grid, "start", args.start.as_deref(), args.start_cell)?;
    let goal = resolve_cell(&grid, "goal", args.goal.as_deref(), args.goal_cell)?;
    let request = PlanRequest::new(&grid, start, goal).with_diagonal(args.diagonal);
    if let Err(e) = validate_request(&request) {
        eprintln!("error: {}: {e}", args.map.display());
        return Ok(exit_code_for(&e));
    }
    let safety = match args.safety_radius_m {
        Some(r) => SafetyParams {
            safety_radius_m: r,
            ..SafetyParams::default()
        },
        None if args.inflate_m > 0.0 => {
            SafetyParams::for_robot(args.inflate_m, grid.resolution_m())
        }
        None => SafetyParams::default(),
    };
    safety.validate()?;
    let robot = crate::robot::load_robot(args.robot.as_deref())?;
    let objective = MetricsConfig {
        safety,
        energy: Some(crate::robot::default_energy_constants(&robot)?),
        ..MetricsConfig::default()
    };
    let distance = distance_transform(&grid);
    // The recorder is created before planning, so a bad output path fails before anything runs.
    let mut recording = if args.recording.any() {
        if args.planner.len() != 1 || args.runs != 1 {
            bail!(
                "--record and --rerun record one planner's single run: give one --planner and --runs 1"
            );
        }
        let files = vec![(args.map.as_path(), "text/plain")];
        let meta = crate::record::meta(Some(args.seed), &files, args.robot.as_deref())?;
        args.recording.open(&meta)?.map(|recorder| {
            let mut observer = antnav_scenario::RecordingObserver::new(
                recorder,
                &robot,
                args.recording.pheromone_every > 0,
            );
            use antnav_scenario::RunObserver;
            observer.on_grids(&map, &grid);
            observer
        })
    } else {
        None
    };
    let mut planners = Vec::new();
    for name in &args.planner {
        let overrides = overrides_for(name, &args.set)?;
        planners.push(registry::make_planner_for(name, &overrides, &objective)?);
    }
    let detail = planners.len() == 1 && args.runs == 1;
    let mut run_values = Vec::new();
    let mut summaries = Vec::new();
    let optimum_m = if detail {
        None
    } else {
        registry::make_planner("dijkstra", &[])?
            .plan(&request, 0, &mut NoopObserver)
            .ok()
            .map(|o| o.length_m)
    };
    let mut detail_result = None;
    for planner in &planners {
        let mut results = Vec::with_capacity(args.runs);
        for r in 0..args.runs {
            let seed = args.seed.wrapping_add(r as u64);
            let t0 = Instant::now();
            let result = match recording.as_mut() {
                Some(observer) => planner.plan(
                    &request,
                    seed,
                    &mut RecordPlan {
                        observer,
                        grid: &grid,
                    },
                ),
                None => planner.plan(&request, seed, &mut NoopObserver),
            };
            if let (Some(observer), Ok(o)) = (recording.as_mut(), &result) {
                use antnav_scenario::RunObserver;
                let points: Vec<nalgebra::Point2<f64>> = o
                    .path
                    .iter()
                    .map(|&c| {
                        let [x, y] = grid.world_from_cell(c);
                        nalgebra::Point2::new(x, y)
                    })
                    .collect();
                let pose = |p: nalgebra::Point2<f64>| nalgebra::Isometry2::new(p.coords, 0.0);
                if let (Some(&a), Some(&b)) = (points.first(), points.last()) {
                    observer.on_paths(&points, &points, &pose(a), &pose(b));
                }
            }
            let compute_time_s = t0.elapsed().as_secs_f64();
            if let Err(e @ PlanError::InvalidParameter { .. }) = &result {
                bail!("planner `{}`: {e}", planner.name());
            }
            let metrics = match &result {
                Ok(o) => {
                    let config = MetricsConfig {
                        time_term_s: compute_time_s,
                        ..objective
                    };
                    Some(PathMetrics::evaluate(&o.path, &grid, &distance, &config)?)
                }
                Err(_) => None,
            };
            run_values.push(run_json(
                planner.name(),
                args,
                &grid,
                seed,
                &result,
                metrics.as_ref(),
                compute_time_s,
            ));
            if detail {
                detail_result = Some((result.clone(), metrics, compute_time_s));
            }
            results.push((result, compute_time_s));
        }
        summaries.push(RunSummary::from_outcomes(
            planner.name(),
            &results,
            optimum_m,
        ));
    }

    if let Some(observer) = recording {
        observer.finish().context("finishing the recording")?;
    }
    if let Some((result, metrics, compute_time_s)) = detail_result {
        let code = match &result {
            Ok(_) => ExitCode::SUCCESS,
            Err(e) => exit_code_for(e),
        };
        match args.format {
            Format::Json => println!("{}", serde_json::to_string_pretty(&run_values[0])?),
            Format::Text => print_detail(
                args,
                &grid,
                start,
                goal,
                &result,
                metrics.as_ref(),
                compute_time_s,
            ),
        }
        return Ok(code);
    }
    match args.format {
        Format::Json => {
            let v = json!({
                "map": args.map.display().to_string(),
                "diagonal": args.diagonal.name(),
                "optimum": optimum_m,
                "summaries": summaries,
                "runs": run_values,
            });
            println!("{}", serde_json::to_string_pretty(&v)?);
        }
        Format::Text => {
            println!(
                "map {} ({}x{}, {} m cells), start cell {} -> goal cell {}, {}, {} runs from seed {}",
                args.map.display(),
                grid.width(),
                grid.height(),
                grid.resolution_m(),
                paper_number_from_coord(grid.width(), grid.height(), start)?,
                paper_number_from_coord(grid.width(), grid.height(), goal)?,
                args.diagonal,
                args.runs,
                args.seed
            );
            if let Some(opt) = optimum_m {
                println!("Dijkstra optimum: {opt:.3}");
            }
            println!("{}", RunSummary::header());
            for s in &summaries {
                println!("{}", s.row());
            }
            println!(
                "cv = convergence iteration (first iteration at the final best-so-far length); set = iteration from which the iteration-best stays there; n/s = runs that never settled"
            );
            for s in &summaries {
                for (msg, n) in &s.errors {
                    println!("{}: {n} run(s) failed: {msg}", s.planner);
                }
            }
        }
    }
    let every_planner_found_a_path = summaries.iter().all(|s| s.successes > 0);
    Ok(if every_planner_found_a_path {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

/// The JSON object of one run.
fn run_json(
    planner: &str,
    args: &PlanArgs,
    grid: &OccupancyGrid,
    seed: u64,
    result: &Result<PlanOutcome, PlanError>,
    metrics: Option<&PathMetrics>,
    compute_time_s: f64,
) -> Value {
    let mut v = json!({
        "planner": planner,
        "map": args.map.display().to_string(),
        "diagonal": args.diagonal.name(),
        "seed": seed,
        "compute_time_s": compute_time_s,
    });
    match result {
        Ok(o) => {
            v["length"] = json!(o.length_m);
            v["turns"] = json!(o.turns);
            v["path"] = json!(o.path.iter().map(|c| [c.x, c.y]).collect::<Vec<_>>());
            v["path_world_m"] = json!(
                o.path
                    .iter()
                    .map(|&c| grid.world_from_cell(c))
                    .collect::<Vec<_>>()
            );
            v["metrics"] = json!(metrics);
            let c = o.stats.convergence.unwrap_or_default();
            v["stats"] = json!({
                "nodes_expanded": o.stats.nodes_expanded,
                "ants_total": o.stats.ants_total,
                "ants_failed": o.stats.ants_failed,
                "iterations": o.stats.iterations.len(),
                "convergence_best_so_far": c.best_so_far_reached,
                "convergence_settled": c.iteration_best_settled,
            });
        }
        Err(e) => v["error"] = json!(e.to_string()),
    }
    v
}

/// Text output of one planner's single run: the map with the path, then the figures.
fn print_detail(
    args: &PlanArgs,
    grid: &OccupancyGrid,
    start: GridCoord,
    goal: GridCoord,
    result: &Result<PlanOutcome, PlanError>,
    metrics: Option<&PathMetrics>,
    compute_time_s: f64,
) {
    let planner = &args.planner[0];
    let o = match result {
        Ok(o) => o,
        Err(e) => {
            println!("{planner}: no path: {e}");
            return;
        }
    };
    let small = grid.width() <= 160 && grid.height() <= 160;
    if small {
        let mut on_path = vec![false; grid.len()];
        // The cells the path sweeps (an any-angle path's segments, a grid path's cells).
        for c in antnav_plan::postprocess::traced_cells(&o.path) {
            on_path[grid.index(c)] = true;
        }
        for y in (0..grid.height()).rev() {
            let row: String = (0..grid.width())
                .map(|x| {
                    let c = GridCoord::new(x, y);
                    if c == start {
                        'S'
                    } else if c == goal {
                        'G'
                    } else if on_path[grid.index(c)] {
                        '*'
                    } else {
                        match grid.get(c) {
                            CellState::Free => '.',
                            CellState::Occupied => '#',
                            CellState::Unknown => '?',
                        }
                    }
                })
                .collect();
            println!("{row}");
        }
    } else {
        println!(
            "({}x{} map: too large to draw)",
            grid.width(),
            grid.height()
        );
    }
    println!(
        "planner        {planner} ({}, seed {})",
        args.diagonal, args.seed
    );
    println!("length         {:.4}", o.length_m);
    println!("turns          {}", o.turns);
    if let Some(m) = metrics {
        println!(
            "safety S       {:.4} ({} dangerous points)",
            m.safety, m.dangerous_points
        );
        println!("energy E       {:.4}", m.energy.total);
        println!("objective R    {:.4}", m.objective);
    }
    println!("compute time   {:.6} s", compute_time_s);
    println!("path points    {}", o.path.len());
    if small {
        let (w, h) = (grid.width(), grid.height());
        let cells: Vec<String> = o
            .path
            .iter()
            .map(|&c| {
                paper_number_from_coord(w, h, c).map_or_else(|_| "?".into(), |n| n.to_string())
            })
            .collect();
        println!("path (Eq. 1 cell numbers) {}", cells.join(" "));
    } else {
        let [x0, y0] = grid.world_from_cell(start);
        let [x1, y1] = grid.world_from_cell(goal);
        println!(
            "path           ({x0:.3}, {y0:.3}) m -> ({x1:.3}, {y1:.3}) m; --format json lists every point"
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn overrides_split_by_planner_prefix() {
        let set = vec!["ants=10".to_string(), "ieaco:alpha=2".to_string()];
        assert_eq!(
            overrides_for("aco", &set).unwrap(),
            vec![("ants".into(), "10".into())]
        );
        assert_eq!(
            overrides_for("ieaco", &set).unwrap(),
            vec![("ants".into(), "10".into()), ("alpha".into(), "2".into())]
        );
        assert!(overrides_for("aco", &["alpha".to_string()]).is_err());
    }

    #[test]
    fn points_parse_and_reject_garbage() {
        let point = |t| parse_numbers::<2>("start", t, "X,Y in m");
        assert_eq!(point("0.5, 19.5").unwrap(), [0.5, 19.5]);
        assert!(point("1").is_err());
        assert!(point("a,b").is_err());
        assert!(point("nan,1").is_err());
    }
}
