//! `antnav plan`: plan on a map with one or more planners, once or over several seeded runs.
//!
//! One planner and one run prints the path, its metrics and compute time (text draws small maps);
//! several planners or runs print one table with the paper's columns (Tables 4, 6, 7, 9, 11).
//! `--svg FILE` draws the map, the inflated cells and every planner's best path.
//!
//! `--format json` is the stable machine interface, always `{"query", "runs", "summaries"}`:
//! `query` holds the map, its size, resolution and origin, the diagonal rule, the inflation, the
//! start and goal in every frame, the optimum and the units; `runs` one object per run (planner,
//! seed for seeded planners, length, turns, the path as world points in m and as grid cells,
//! metrics, compute time or the error); `summaries` one [`RunSummary`] per planner.
//!
//! Positions: world points are in metres in the map's frame; grid cells are `(x, y)`, column from
//! the left and row from the bottom (`x = floor((X − origin_x) / resolution)`); Eq. 1 cell numbers
//! count from 1 at the top-left, row by row; MovingAI `(x, y)` count rows from the top.

use std::path::PathBuf;
use std::process::ExitCode;

use antnav_grid::distance::distance_transform;
use antnav_grid::numbering::{
    coord_from_paper_number, coord_from_top_left, paper_number_from_coord, top_left_from_coord,
};
use antnav_grid::{CellState, DiagonalRule, GridCoord, OccupancyGrid, inflate};
use antnav_metrics::summary::{RunSample, RunSummary};
use antnav_metrics::{MetricsConfig, SafetyParams};
use antnav_planners as registry;
use antnav_planners::{NoopObserver, PlanError};
use antnav_scenario::query::score;
use antnav_scenario::{InflationBlame, PlanQuery, PlanRun, Scored};
use anyhow::{Context, Result, bail};
use serde_json::{Value, json};

use crate::args::parse_numbers;
use crate::maps::{MapKind, load_grid};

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
    /// Map file: `.map` (MovingAI), `.yaml`/`.yml` (ROS map_server), `.toml` (antnav world,
    /// rasterised at its resolution), otherwise 0/1 matrix text (unit cells of 1 m).
    #[arg(long)]
    map: PathBuf,
    /// Start as a world point `X,Y` in m (on unit grids the paper's coordinates: 0.5,19.5 is the
    /// centre of cell 1 of a 20x20 map).
    #[arg(
        long,
        value_name = "X,Y",
        allow_hyphen_values = true,
        required_unless_present_any = ["start_cell", "start_movingai"],
        conflicts_with_all = ["start_cell", "start_movingai"]
    )]
    start: Option<String>,
    /// Start as a cell number of the paper's Eq. 1 (1 = top-left, row by row).
    #[arg(long, value_name = "N", conflicts_with = "start_movingai")]
    start_cell: Option<u64>,
    /// Start as MovingAI `X,Y` of a `.scen` line: column from the left, row from the top.
    #[arg(long, value_name = "X,Y")]
    start_movingai: Option<String>,
    /// Goal as a world point `X,Y` in m.
    #[arg(
        long,
        value_name = "X,Y",
        allow_hyphen_values = true,
        required_unless_present_any = ["goal_cell", "goal_movingai"],
        conflicts_with_all = ["goal_cell", "goal_movingai"]
    )]
    goal: Option<String>,
    /// Goal as a cell number of the paper's Eq. 1.
    #[arg(long, value_name = "N", conflicts_with = "goal_movingai")]
    goal_cell: Option<u64>,
    /// Goal as MovingAI `X,Y`: column from the left, row from the top.
    #[arg(long, value_name = "X,Y")]
    goal_movingai: Option<String>,
    /// Planners, comma-separated (see `antnav planners`).
    #[arg(long, value_delimiter = ',', default_value = "astar")]
    planner: Vec<String>,
    /// Diagonal rule: no-corner-cutting or corner-cutting.
    #[arg(long, default_value = "no-corner-cutting")]
    diagonal: DiagonalRule,
    /// Seed of run 1 of a seeded planner; run r uses seed + r − 1.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Runs per planner.
    #[arg(long, default_value_t = 1)]
    runs: usize,
    /// Parameter `KEY=VALUE` for every listed planner that has KEY (the others are named as
    /// skipped), or `PLANNER:KEY=VALUE` for one listed planner.
    #[arg(long = "set", value_name = "[PLANNER:]KEY=VALUE")]
    set: Vec<String>,
    /// Inflate obstacles by this radius, m, before planning. Default on metric maps (`.toml`,
    /// `.yaml`): the robot's circumscribed radius plus half a cell diagonal, as `antnav run`;
    /// on unit grids (`.txt`, `.map`): none.
    #[arg(long, value_name = "M", allow_hyphen_values = true)]
    inflate_m: Option<f64>,
    /// The robot: `--robot FILE.urdf`, `--motors PRESET|FILE`.
    #[command(flatten)]
    robot: crate::robot::RobotArgs,
    /// Safety radius R_s of Eq. 20–23, m. Default: 0.5 (Table 5) on unit grids, the robot's
    /// circumscribed radius plus one cell on metric maps.
    #[arg(long)]
    safety_radius_m: Option<f64>,
    /// Draw the map, the inflated cells and each planner's best path to this SVG file.
    #[arg(long, value_name = "FILE.svg")]
    svg: Option<PathBuf>,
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

impl antnav_planners::PlanObserver for RecordPlan<'_> {
    fn on_iteration(&mut self, snapshot: &antnav_planners::IterationSnapshot<'_>) {
        use antnav_scenario::RunObserver;
        self.observer.on_plan_iteration(snapshot, self.grid);
    }
    fn wants_pheromone(&self, iteration: usize) -> bool {
        use antnav_scenario::RunObserver;
        self.observer.wants_pheromone(iteration)
    }
}

/// How the user gave a position.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Given {
    /// A world point, m.
    World([f64; 2]),
    /// A cell number of Eq. 1.
    Cell(u64),
    /// MovingAI `(x, y)`: column, row from the top.
    MovingAi([usize; 2]),
}

/// A start or goal: what the user typed and the cell it names.
#[derive(Debug, Clone)]
pub struct Endpoint {
    /// `start` or `goal`.
    which: &'static str,
    /// The flag and value as typed, e.g. `--start 0.05,0.05`.
    typed: String,
    given: Given,
    /// The cell it falls in.
    pub cell: GridCoord,
}

/// Resolves `--start`/`--start-cell`/`--start-movingai` (or the goal's) into a cell.
fn resolve(
    grid: &OccupancyGrid,
    which: &'static str,
    point: Option<&str>,
    cell: Option<u64>,
    movingai: Option<&str>,
) -> Result<Endpoint> {
    let (w, h) = (grid.width(), grid.height());
    let size = || {
        format!(
            "{w}x{h} cells of {} m, grid x 0..{}, y 0..{}",
            grid.resolution_m(),
            w.saturating_sub(1),
            h.saturating_sub(1)
        )
    };
    match (point, cell, movingai) {
        (_, Some(n), _) => {
            let c = coord_from_paper_number(w, h, n).with_context(|| {
                format!("--{which}-cell {n}: Eq. 1 numbers run from 1 to {}", w * h)
            })?;
            Ok(Endpoint {
                which,
                typed: format!("--{which}-cell {n}"),
                given: Given::Cell(n),
                cell: c,
            })
        }
        (_, None, Some(text)) => {
            let [x, y] = parse_numbers::<2>(&format!("{which}-movingai"), text, "X,Y of MovingAI")?;
            let whole = |v: f64| (v >= 0.0 && v.fract() == 0.0).then_some(v as usize);
            let (Some(xi), Some(yi)) = (whole(x), whole(y)) else {
                bail!("--{which}-movingai {text}: MovingAI x and y are whole cell indices");
            };
            let c = coord_from_top_left(w, h, yi, xi).with_context(|| {
                format!("--{which}-movingai {text} is outside the map ({})", size())
            })?;
            Ok(Endpoint {
                which,
                typed: format!("--{which}-movingai {text}"),
                given: Given::MovingAi([xi, yi]),
                cell: c,
            })
        }
        (Some(p), None, None) => {
            let [x, y] = parse_numbers::<2>(which, p, "X,Y in m")?;
            let c = grid.cell_from_world(x, y).with_context(|| {
                let [x0, y0] = grid.world_from_cell(GridCoord::new(0, 0));
                let r = grid.resolution_m() / 2.0;
                let [x1, y1] = grid.world_from_cell(GridCoord::new(w - 1, h - 1));
                format!(
                    "--{which} {x},{y} m is outside the map ({}; x {:.3}..{:.3} m, y {:.3}..{:.3} m)",
                    size(),
                    x0 - r,
                    x1 + r,
                    y0 - r,
                    y1 + r
                )
            })?;
            Ok(Endpoint {
                which,
                typed: format!("--{which} {p}"),
                given: Given::World([x, y]),
                cell: c,
            })
        }
        (None, None, None) => {
            bail!("one of --{which}, --{which}-cell and --{which}-movingai is required")
        }
    }
}

/// `grid (x, y) = (X, Y) m` of a cell: its grid coordinate and its centre.
fn grid_and_world(grid: &OccupancyGrid, c: GridCoord) -> String {
    let [x, y] = grid.world_from_cell(c);
    format!("grid ({}, {}) = ({x:.3}, {y:.3}) m", c.x, c.y)
}

/// An echoed position, labelled in every frame: what was typed, then the grid cell and its
/// centre in world metres (`cell 400 (Eq. 1) = grid (19, 0) = (19.500, 0.500) m`).
fn describe(grid: &OccupancyGrid, e: &Endpoint) -> String {
    let at = grid_and_world(grid, e.cell);
    match e.given {
        Given::Cell(n) => format!("{} cell {n} (Eq. 1) = {at}", e.which),
        Given::MovingAi([x, y]) => format!("{} MovingAI ({x}, {y}) = {at}", e.which),
        Given::World([x, y]) => format!("{} ({x:.3}, {y:.3}) m, in cell {at} (centre)", e.which),
    }
}

/// The JSON of a position: as typed, the grid cell, its Eq. 1 number, its MovingAI `(x, y)`
/// and the cell centre in m.
fn endpoint_json(grid: &OccupancyGrid, e: &Endpoint) -> Value {
    let (w, h) = (grid.width(), grid.height());
    let mut v = json!({
        "given": e.typed,
        "cell": [e.cell.x, e.cell.y],
        "eq1_cell": paper_number_from_coord(w, h, e.cell).ok(),
        "movingai_xy": top_left_from_coord(w, h, e.cell).ok().map(|(row, col)| [col, row]),
        "world_m": grid.world_from_cell(e.cell),
    });
    if let Given::World(p) = e.given {
        v["given_world_m"] = json!(p);
    }
    v
}

/// Exit code for a planning error: 1 when no path could be found, 2 for bad input.
pub fn exit_code_for(e: &PlanError) -> ExitCode {
    if e.is_bad_input() {
        ExitCode::from(2)
    } else {
        ExitCode::from(1)
    }
}

/// The warning for obstacles of the metric map `map` inflated by less than `robot`'s
/// circumscribed radius (`None` when they are not).
pub fn thin_inflation_warning(
    map: &std::path::Path,
    inflation_m: f64,
    robot: &antnav_robot::DiffDriveModel,
) -> Option<String> {
    let radius_m = robot.footprint.circumscribed_radius_m;
    (inflation_m < radius_m).then(|| {
        format!(
            "{} is a metric map and obstacles are inflated by {inflation_m:.3} m, less than {}'s radius {radius_m:.3} m: the path may pass closer to obstacles than the robot fits (leave out --inflate-m to inflate by the robot)",
            map.display(),
            robot.name
        )
    })
}

/// Whether runs of `planner` depend on the seed (the registry's row says).
fn seeded(planner: &str) -> bool {
    registry::planner(planner).is_ok_and(|row| row.seeded)
}

/// The inflation used and why.
struct Inflation {
    radius_m: f64,
    why: String,
}

/// Explains a planning error that inflation caused (see [`PlanQuery::blame_inflation`]), in
/// the user's words.
fn blame_inflation(
    query: &PlanQuery<'_>,
    map: &OccupancyGrid,
    inflation: &Inflation,
    endpoints: [&Endpoint; 2],
    error: &PlanError,
) -> Option<String> {
    if inflation.radius_m <= 0.0 {
        return None;
    }
    let r = format!("{:.3} m ({})", inflation.radius_m, inflation.why);
    let advice = "move it, or give a smaller --inflate-m (below the robot's radius the path may touch obstacles)";
    Some(match query.blame_inflation(map, error)? {
        InflationBlame::EndpointCovered { goal } => {
            let e = endpoints[usize::from(goal)];
            format!(
                "the {} {} is free on the map but closer than the inflation radius {r} to an obstacle; {advice}",
                e.which,
                grid_and_world(map, e.cell)
            )
        }
        InflationBlame::PassageClosed => format!(
            "the map without inflation connects start and goal, but obstacles inflated by {r} close every way (a passage narrower than the robot); give a smaller --inflate-m to see the tight path"
        ),
    })
}

/// A planner's run, for output and pictures.
#[derive(Clone)]
struct RunRecord {
    planner: String,
    run: PlanRun,
    scored: Option<Scored>,
}

/// The most runs per planner `--runs` takes: each run's sample is kept for the table (and
/// its whole path for `--format json`), so the count bounds the memory a typo can claim.
pub const MAX_RUNS: usize = 100_000;

/// Runs `antnav plan`.
pub fn run(args: &PlanArgs) -> Result<ExitCode> {
    if args.runs == 0 || args.runs > MAX_RUNS {
        bail!(
            "--runs {}: give 1 to {MAX_RUNS} runs per planner (the paper's tables use 50)",
            args.runs
        );
    }
    if let Some(r) = args.inflate_m
        && !(r.is_finite() && r >= 0.0)
    {
        bail!("--inflate-m {r}: the inflation radius must be a finite number of metres, 0 or more");
    }
    if let Some(r) = args.safety_radius_m
        && !(r.is_finite() && r >= 0.0)
    {
        bail!("--safety-radius-m {r}: must be a finite number of metres, 0 or more");
    }
    if let Some(svg) = &args.svg {
        crate::args::check_output("svg", svg, "svg", "")?;
    }
    args.recording.check()?;
    let split = crate::overrides::split(&args.planner, &args.set)?;
    let kind = MapKind::of(&args.map);
    let map = load_grid(&args.map)?;
    let robot = args.robot.load()?;
    let robot_radius_m = robot.footprint.circumscribed_radius_m;
    let inflation = match args.inflate_m {
        Some(r) => Inflation {
            radius_m: r,
            why: "--inflate-m".into(),
        },
        None if kind.is_metric() => Inflation {
            radius_m: antnav_scenario::default_inflation_m(&robot, map.resolution_m()),
            why: format!(
                "{}'s circumscribed radius {robot_radius_m:.3} m + half a cell diagonal",
                robot.name
            ),
        },
        None => Inflation {
            radius_m: 0.0,
            why: "unit grid: not inflated".into(),
        },
    };
    if kind.is_metric()
        && let Some(w) = thin_inflation_warning(&args.map, inflation.radius_m, &robot)
    {
        eprintln!("warning: {w}");
    }
    for note in &split.notes {
        eprintln!("note: {note}");
    }
    let grid = if inflation.radius_m > 0.0 {
        inflate::inflate(&map, inflation.radius_m)?
    } else {
        map.clone()
    };
    let start = resolve(
        &grid,
        "start",
        args.start.as_deref(),
        args.start_cell,
        args.start_movingai.as_deref(),
    )?;
    let goal = resolve(
        &grid,
        "goal",
        args.goal.as_deref(),
        args.goal_cell,
        args.goal_movingai.as_deref(),
    )?;
    if kind == MapKind::MovingAi {
        for e in [&start, &goal] {
            if let Given::World(_) = e.given {
                eprintln!(
                    "note: {} is a world point in m with y up (row 0 at the bottom); the x,y of a MovingAI .scen line count rows from the top: use --{}-movingai X,Y",
                    e.typed, e.which
                );
            }
        }
    }
    // Ctrl-C stops the run under way (between colony iterations) and the runs not started;
    // what finished is reported, with exit code 130.
    let cancel = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
    let flag = cancel.clone();
    ctrlc::set_handler(move || flag.store(true, std::sync::atomic::Ordering::Relaxed))
        .context("installing the Ctrl-C handler")?;
    let cancelled = || cancel.load(std::sync::atomic::Ordering::Relaxed);
    let query = PlanQuery {
        grid: &grid,
        start: start.cell,
        goal: goal.cell,
        diagonal: args.diagonal,
        cancel: Some(&cancel),
    };
    if let Err(e) = query.validate() {
        eprintln!("error: {}: {e}", args.map.display());
        eprintln!("  {}", describe(&grid, &start));
        eprintln!("  {}", describe(&grid, &goal));
        if let Some(why) = blame_inflation(&query, &map, &inflation, [&start, &goal], &e) {
            eprintln!("  {why}");
        }
        return Ok(exit_code_for(&e));
    }
    let safety = match args.safety_radius_m {
        Some(r) => SafetyParams {
            safety_radius_m: r,
            ..SafetyParams::default()
        },
        None if kind.is_metric() => SafetyParams::for_robot(robot_radius_m, grid.resolution_m()),
        None => SafetyParams::default(),
    };
    safety.validate()?;
    let objective = MetricsConfig {
        safety,
        energy: Some(crate::robot::default_energy_constants(&robot)?),
        ..MetricsConfig::default()
    };
    // Clearance is measured to the obstacles themselves, not to the inflated cells.
    let distance = distance_transform(&map);
    // The recorder is created before planning, so a bad output path fails before anything runs.
    let mut recording = if args.recording.any() {
        if args.planner.len() != 1 || args.runs != 1 {
            bail!(
                "--record and --rerun record one planner's single run: give one --planner and --runs 1"
            );
        }
        let files = crate::maps::input_files(&args.map)?;
        let meta = crate::record::meta(Some(args.seed), &files, &args.robot)?;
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
    for (name, overrides) in args.planner.iter().zip(&split.per_planner) {
        let planner = registry::make_planner_for(name, overrides, &objective)
            .map_err(|e| anyhow::anyhow!("--planner {name}: {e}"))?;
        planners.push(planner);
    }
    let detail = planners.len() == 1 && args.runs == 1;
    let optimum_m = query.optimum_m();
    let progress = crate::progress::bar(
        (planners.len() * args.runs) as u64,
        "planning",
        planners.iter().any(|p| seeded(p.name())) && (args.runs > 1 || grid.len() > 40_000),
    );
    // Only what is reported is kept: each run's sample for the table, its JSON when JSON is
    // asked for, and each planner's first and best runs (the detail and the picture).
    let mut first_records: Vec<RunRecord> = Vec::new();
    let mut best_records: Vec<RunRecord> = Vec::new();
    let mut run_values = Vec::new();
    let mut summaries = Vec::new();
    let mut runs_done = 0usize;
    'planners: for planner in &planners {
        let mut samples = Vec::with_capacity(args.runs);
        for r in 0..args.runs {
            if cancelled() {
                summaries.push(RunSummary::from_samples(
                    planner.name(),
                    &samples,
                    optimum_m,
                ));
                break 'planners;
            }
            progress.set_message(format!("{} run {}/{}", planner.name(), r + 1, args.runs));
            let seed = args.seed.wrapping_add(r as u64);
            let run = match recording.as_mut() {
                Some(observer) => query.plan(
                    planner.as_ref(),
                    seed,
                    &mut RecordPlan {
                        observer,
                        grid: &grid,
                    },
                ),
                None => query.plan(planner.as_ref(), seed, &mut NoopObserver),
            };
            progress.inc(1);
            if let (Some(observer), Ok(o)) = (recording.as_mut(), &run.result) {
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
            if let Err(e @ PlanError::Parameter(_)) = &run.result {
                progress.finish_and_clear();
                bail!("--planner {}: {e}", planner.name());
            }
            if run
                .result
                .as_ref()
                .err()
                .is_some_and(PlanError::is_cancelled)
            {
                summaries.push(RunSummary::from_samples(
                    planner.name(),
                    &samples,
                    optimum_m,
                ));
                break 'planners;
            }
            let scored = match &run.result {
                Ok(o) => Some(score(o, &map, &distance, &objective, run.compute_time_s)?),
                Err(_) => None,
            };
            samples.push(RunSample::of(&run.result, run.compute_time_s));
            runs_done += 1;
            let record = RunRecord {
                planner: planner.name().to_string(),
                run,
                scored,
            };
            if args.format == Format::Json {
                run_values.push(run_json(&record, r, seed, &grid));
            }
            let better = match best_records
                .iter()
                .position(|b| b.planner == record.planner)
            {
                None => true,
                Some(i) => is_better(&record, &best_records[i]),
            };
            if better {
                best_records.retain(|b| b.planner != record.planner);
                best_records.push(record.clone());
            }
            if r == 0 {
                first_records.push(record);
            }
        }
        summaries.push(RunSummary::from_samples(
            planner.name(),
            &samples,
            optimum_m,
        ));
    }
    progress.finish_and_clear();
    let interrupted = cancelled();
    if interrupted {
        eprintln!(
            "interrupted (Ctrl-C): {runs_done} of {} runs finished; reporting those",
            planners.len() * args.runs
        );
    }

    if let Some(observer) = recording {
        observer.finish().context("finishing the recording")?;
        let (xr, yr) = antnav_scenario::plots::grid_extent(&map);
        args.recording
            .write_layout([xr.start, yr.start], [xr.end, yr.end])?;
    }
    if let Some(svg) = &args.svg {
        let world = match crate::maps::MapKind::of(&args.map) {
            crate::maps::MapKind::World => Some(antnav_world::World::from_file(&args.map)?),
            _ => None,
        };
        crate::pictures::draw_plan(
            svg,
            &args.map.file_name().map_or_else(
                || args.map.display().to_string(),
                |n| n.to_string_lossy().into_owned(),
            ),
            &map,
            world.as_ref(),
            &grid,
            &best_runs(&planners, &best_records),
            start.cell,
            goal.cell,
        )?;
    }
    let blame = first_records.iter().find_map(|r| match &r.run.result {
        Err(e) => blame_inflation(&query, &map, &inflation, [&start, &goal], e),
        Ok(_) => None,
    });
    match args.format {
        Format::Json => {
            let v = json!({
                "query": query_json(args, kind, &grid, &inflation, &start, &goal, &safety, optimum_m),
                "runs": run_values,
                "summaries": summaries,
            });
            outln!("{}", serde_json::to_string_pretty(&v)?);
        }
        Format::Text => {
            outln!(
                "map {} ({}, {}x{} cells of {} m), {}, obstacles inflated by {:.3} m ({})",
                args.map.display(),
                kind.name(),
                grid.width(),
                grid.height(),
                grid.resolution_m(),
                args.diagonal,
                inflation.radius_m,
                inflation.why
            );
            outln!("{}", describe(&grid, &start));
            outln!("{}", describe(&grid, &goal));
            match optimum_m {
                Some(opt) => outln!("optimum {opt:.3} m (Dijkstra, same rule and inflation)"),
                None => outln!("optimum: none (Dijkstra found no path)"),
            }
            if let (true, Some(first)) = (detail, first_records.first()) {
                print_detail(args, kind, &grid, &start, &goal, first, &safety)?;
            } else {
                print_table(args, &summaries)?;
            }
        }
    }
    if let Some(why) = blame {
        eprintln!("note: {why}");
    }
    let every_planner_found_a_path = summaries.iter().all(|s| s.successes > 0);
    Ok(if interrupted {
        ExitCode::from(130)
    } else if every_planner_found_a_path {
        ExitCode::SUCCESS
    } else if let Some(Err(e)) = first_records
        .first()
        .map(|r| &r.run.result)
        .filter(|_| detail)
    {
        exit_code_for(e)
    } else {
        ExitCode::from(1)
    })
}

/// Whether `a` is a better run than `b`: a path against none, else shorter, then fewer turns.
fn is_better(a: &RunRecord, b: &RunRecord) -> bool {
    match (&a.run.result, &b.run.result) {
        (Ok(_), Err(_)) => true,
        (Ok(x), Ok(y)) => {
            x.length_m < y.length_m || (x.length_m == y.length_m && x.turns < y.turns)
        }
        _ => false,
    }
}

/// The best run of each planner with a path (shortest, then fewest turns), in the order of
/// `planners`.
fn best_runs(
    planners: &[Box<dyn antnav_planners::Planner>],
    best: &[RunRecord],
) -> Vec<crate::pictures::PlannedPath> {
    planners
        .iter()
        .filter_map(|p| best.iter().find(|b| b.planner == p.name()))
        .filter_map(|r| {
            let o = r.run.result.as_ref().ok()?;
            Some(crate::pictures::PlannedPath {
                planner: r.planner.clone(),
                length_m: o.length_m,
                turns: o.turns,
                cells: o.path.clone(),
            })
        })
        .collect()
}

/// The `query` object of the JSON.
#[allow(clippy::too_many_arguments)]
fn query_json(
    args: &PlanArgs,
    kind: MapKind,
    grid: &OccupancyGrid,
    inflation: &Inflation,
    start: &Endpoint,
    goal: &Endpoint,
    safety: &SafetyParams,
    optimum_m: Option<f64>,
) -> Value {
    let origin = grid.origin();
    json!({
        "map": args.map.display().to_string(),
        "map_kind": kind.name(),
        "width_cells": grid.width(),
        "height_cells": grid.height(),
        "resolution_m": grid.resolution_m(),
        "origin": {"x_m": origin.x_m, "y_m": origin.y_m, "yaw_rad": origin.yaw_rad},
        "diagonal": args.diagonal.name(),
        "inflation_m": inflation.radius_m,
        "inflation_from": inflation.why,
        "safety_radius_m": safety.safety_radius_m,
        "start": endpoint_json(grid, start),
        "goal": endpoint_json(grid, goal),
        "optimum_m": optimum_m,
        "optimum_from": "dijkstra on the same grid, rule and inflation",
        "runs_per_planner": args.runs,
        "first_seed": args.seed,
        "units": {
            "lengths": "m",
            "times": "s",
            "energy": "J (Eq. 24-28, analytic, calibrated on the simulated robot)",
            "path_world_m": "[x, y] cell centres in the map's world frame, m",
            "path_cells": "[x, y] grid cells: column from the left, row from the bottom",
            "eq1_cell": "the paper's Eq. 1 number: 1 at the top-left, row by row",
            "movingai_xy": "[x, y] of MovingAI files: column from the left, row from the top",
            "safety": "S of Eq. 22, m: sum of clearances / (dangerous points + varpi); with no dangerous point it is sum / varpi (varpi = 1e-6)",
            "objective": "R of Eq. 31: h_L L + h_S / S + h_E E + h_T T, weighted sum of unlike units",
            "min_clearance_m": "from path cell centres to the nearest obstacle cell centre of the map before inflation",
        },
    })
}

/// The JSON object of one run.
fn run_json(r: &RunRecord, index: usize, seed: u64, grid: &OccupancyGrid) -> Value {
    let mut v = json!({
        "planner": r.planner,
        "run": index + 1,
        "ok": r.run.result.is_ok(),
        "compute_time_s": r.run.compute_time_s,
    });
    if seeded(&r.planner) {
        v["seed"] = json!(seed);
    }
    match &r.run.result {
        Ok(o) => {
            v["length_m"] = json!(o.length_m);
            v["turns"] = json!(o.turns);
            v["path_world_m"] = json!(
                o.path
                    .iter()
                    .map(|&c| grid.world_from_cell(c))
                    .collect::<Vec<_>>()
            );
            v["path_cells"] = json!(o.path.iter().map(|c| [c.x, c.y]).collect::<Vec<_>>());
            v["min_clearance_m"] = json!(
                r.scored
                    .as_ref()
                    .map(|s| s.clearance_m)
                    .filter(|c| c.is_finite())
            );
            v["metrics"] = json!(r.scored.as_ref().map(|s| s.metrics));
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

/// The table of several planners or runs, with units and a complete legend.
fn print_table(args: &PlanArgs, summaries: &[RunSummary]) -> anyhow::Result<()> {
    let runs = if args.runs == 1 { "run" } else { "runs" };
    outln!(
        "{} {runs} per planner; seeded planners from seed {}",
        args.runs,
        args.seed
    );
    outln!(
        "{:<15} {:>9} {:>9} {:>8} {:>7} {:>7} | {:>4} {:>6} {:>5} | {:>4} {:>6} {:>4} | {:>5} {:>7} {:>5} {:>9}",
        "planner",
        "best_m",
        "mean_m",
        "std_m",
        "gap_%",
        "mgap_%",
        "cv",
        "mean",
        "std",
        "set",
        "mean",
        "n/s",
        "turns",
        "success",
        "hits",
        "median_s"
    );
    let f = |x: Option<f64>, p: usize| x.map_or("–".to_string(), |v| format!("{v:.p$}"));
    for s in summaries {
        let l = s.length_m;
        let gap = |v: Option<f64>| match (v, s.optimum_m) {
            (Some(v), Some(o)) if o > 0.0 => Some(100.0 * (v - o) / o),
            _ => None,
        };
        let c = s.convergence_best_so_far;
        let st = s.convergence_settled;
        let has_iterations = c.is_some() || st.is_some() || s.never_settled > 0;
        let dash = |x: String| if has_iterations { x } else { "–".into() };
        outln!(
            "{:<15} {:>9} {:>9} {:>8} {:>7} {:>7} | {:>4} {:>6} {:>5} | {:>4} {:>6} {:>4} | {:>5} {:>7} {:>5} {:>9}",
            s.planner,
            f(l.map(|x| x.best), 3),
            f(l.map(|x| x.mean), 3),
            f(l.map(|x| x.std), 3),
            f(gap(l.map(|x| x.best)), 2),
            f(gap(l.map(|x| x.mean)), 2),
            f(c.map(|x| x.best), 0),
            f(c.map(|x| x.mean), 1),
            f(c.map(|x| x.std), 1),
            f(st.map(|x| x.best), 0),
            f(st.map(|x| x.mean), 1),
            dash(s.never_settled.to_string()),
            s.best_path_turns.map_or("–".into(), |t| t.to_string()),
            format!("{}/{}", s.successes, s.runs),
            s.optimum_hits
                .map_or("–".into(), |h| format!("{h}/{}", s.runs)),
            f(s.median_compute_time_s, 4),
        );
    }
    for line in [
        "best_m, mean_m, std_m: shortest, mean and sample std of the path length over runs with a path, m",
        "gap_%, mgap_%: best and mean length above the optimum, %",
        "cv: convergence iteration (first at the final best-so-far length): best, mean, std",
        "set: iteration from which the iteration-best stays there: best, mean; n/s: runs that never settled",
        "turns: turns of the best path; success: runs with a path; hits: runs at the optimum (relative 1e-6)",
        "median_s: median compute time per run, s; –: not applicable (no iterations, or no path)",
    ] {
        outln!("  {line}");
    }
    for s in summaries {
        for (msg, n) in &s.errors {
            outln!("{}: {n} run(s) failed: {msg}", s.planner);
        }
    }
    Ok(())
}

/// Text output of one planner's single run: the map with the path (small maps), then the
/// figures with their units.
fn print_detail(
    args: &PlanArgs,
    kind: MapKind,
    grid: &OccupancyGrid,
    start: &Endpoint,
    goal: &Endpoint,
    record: &RunRecord,
    safety: &SafetyParams,
) -> anyhow::Result<()> {
    let planner = &record.planner;
    let o = match &record.run.result {
        Ok(o) => o,
        Err(e) => {
            outln!("{planner}: no path: {e}");
            return Ok(());
        }
    };
    let small = grid.width() <= 160 && grid.height() <= 160;
    if small {
        let mut on_path = vec![false; grid.len()];
        // The cells the path sweeps (an any-angle path's segments, a grid path's cells).
        for c in antnav_grid::path::traced_cells(&o.path) {
            on_path[grid.index(c)] = true;
        }
        for y in (0..grid.height()).rev() {
            let row: String = (0..grid.width())
                .map(|x| {
                    let c = GridCoord::new(x, y);
                    if c == start.cell {
                        'S'
                    } else if c == goal.cell {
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
            outln!("{row}");
        }
    } else {
        outln!(
            "({}x{} cells: too large to draw as text; --svg FILE draws it)",
            grid.width(),
            grid.height()
        );
    }
    let seed = if seeded(planner) {
        format!(", seed {}", args.seed)
    } else {
        String::new()
    };
    outln!("planner        {planner} ({}{seed})", args.diagonal);
    outln!("length         {:.4} m", o.length_m);
    outln!("turns          {}", o.turns);
    match record.scored.as_ref().map(|s| s.clearance_m) {
        Some(c) if c.is_finite() => outln!(
            "min clearance  {c:.3} m (path cell centres to the nearest obstacle cell centre, uninflated map)"
        ),
        _ => outln!("min clearance  no obstacle on the map"),
    }
    if let Some(m) = record.scored.as_ref().map(|s| &s.metrics) {
        if m.dangerous_points == 0 {
            outln!(
                "safety S       no dangerous point: every path cell at least R_s = {:.3} m from obstacles (Eq. 22's S then only measures how far; its value is in the JSON)",
                safety.safety_radius_m
            );
        } else {
            outln!(
                "safety S       {:.4} m (Eq. 22; {} dangerous points closer than R_s = {:.3} m)",
                m.safety,
                m.dangerous_points,
                safety.safety_radius_m
            );
        }
        outln!(
            "energy E       {:.3} J (Eq. 24-28, analytic, calibrated on the simulated robot)",
            m.energy.total
        );
        outln!(
            "objective R    {:.4} (Eq. 31: weighted sum of L in m, 1/S, E in J and T in s)",
            m.objective
        );
    }
    outln!("compute time   {:.6} s", record.run.compute_time_s);
    outln!("path points    {}", o.path.len());
    if small && !kind.is_metric() {
        let (w, h) = (grid.width(), grid.height());
        let cells: Vec<String> = o
            .path
            .iter()
            .map(|&c| {
                paper_number_from_coord(w, h, c).map_or_else(|_| "?".into(), |n| n.to_string())
            })
            .collect();
        outln!("path (Eq. 1 cell numbers) {}", cells.join(" "));
    } else {
        let (a, b) = (o.path[0], o.path[o.path.len() - 1]);
        outln!(
            "path           {} -> {}; --format json lists every point",
            grid_and_world(grid, a),
            grid_and_world(grid, b)
        );
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn points_parse_and_reject_garbage() {
        let point = |t| parse_numbers::<2>("start", t, "X,Y in m");
        assert_eq!(point("0.5, 19.5").unwrap(), [0.5, 19.5]);
        assert!(point("1").is_err());
        assert!(point("a,b").is_err());
        assert!(point("nan,1").is_err());
    }

    #[test]
    fn positions_are_echoed_in_every_frame() {
        let grid = OccupancyGrid::new(20, 20, 1.0).unwrap();
        let e = resolve(&grid, "goal", None, Some(400), None).unwrap();
        assert_eq!(
            describe(&grid, &e),
            "goal cell 400 (Eq. 1) = grid (19, 0) = (19.500, 0.500) m"
        );
        let e = resolve(&grid, "start", None, None, Some("3,17")).unwrap();
        assert_eq!(e.cell, GridCoord::new(3, 2));
        assert_eq!(
            describe(&grid, &e),
            "start MovingAI (3, 17) = grid (3, 2) = (3.500, 2.500) m"
        );
        let e = resolve(&grid, "start", Some("0.05,0.05"), None, None).unwrap();
        assert_eq!(
            describe(&grid, &e),
            "start (0.050, 0.050) m, in cell grid (0, 0) = (0.500, 0.500) m (centre)"
        );
        let err = resolve(&grid, "start", None, None, Some("3.5,1"))
            .err()
            .map(|e| format!("{e:#}"))
            .unwrap_or_default();
        assert!(err.contains("whole cell indices"), "{err}");
        let err = resolve(&grid, "start", Some("25,1"), None, None)
            .err()
            .map(|e| format!("{e:#}"))
            .unwrap_or_default();
        assert!(
            err.contains("outside the map") && err.contains("x 0.000..20.000 m"),
            "{err}"
        );
    }
}
