//! Loading and checking everything a suite names before any job runs, and expanding its
//! scenarios into jobs.

use std::path::Path;

use antnav_grid::io::{matrix, movingai, ros};
use antnav_grid::numbering::coord_from_paper_number;
use antnav_grid::{GridCoord, OccupancyGrid, inflate};
use antnav_metrics::MetricsConfig;
use antnav_planners as registry;
use antnav_planners::{ParamError, PlanError, Planner, check_endpoints};
use antnav_robot::DiffDriveModel;
use antnav_sim::SimConfig;
use antnav_world::{Bounds, World};

use super::SuiteError;
use super::file::{Endpoint, MapSource, ScenarioDef, ScenarioKind, SuiteFile};
use crate::query::PlanQuery;
use crate::{AccelLimits, Calibrations, EnergyScope, PairsFile, calibrate_robot};

/// One start/goal query of a scenario.
#[derive(Debug, Clone, PartialEq)]
pub struct Query {
    /// The pair's name (pairs files), `None` for a scenario's own start and goal.
    pub pair: Option<String>,
    /// Start cell of the planning grid (plan scenarios).
    pub start_cell: Option<GridCoord>,
    /// Goal cell of the planning grid (plan scenarios).
    pub goal_cell: Option<GridCoord>,
    /// Start, world frame, m.
    pub start_m: [f64; 2],
    /// Goal, world frame, m.
    pub goal_m: [f64; 2],
    /// Start heading, rad (drive).
    pub start_yaw_rad: Option<f64>,
    /// Goal heading, rad (drive).
    pub goal_yaw_rad: Option<f64>,
    /// Dijkstra's length under the scenario's diagonal rule, m (plan scenarios; `None` when
    /// the goal is unreachable).
    pub optimum_m: Option<f64>,
}

/// A scenario with everything it needs loaded.
pub struct PreparedScenario {
    /// The scenario as written.
    pub def: ScenarioDef,
    /// Plan: the planning grid (the map, inflated by `inflate_m`). Drive: the world's raw
    /// raster at its resolution (for plots).
    pub grid: OccupancyGrid,
    /// The world (drive scenarios).
    pub world: Option<World>,
    /// The robot (drive scenarios, and plan scenarios whose planners score R).
    pub robot: DiffDriveModel,
    /// The queries, in file order.
    pub queries: Vec<Query>,
    /// The planners of plan scenarios, in the scenario's order (empty for drive: the run loop
    /// builds its own).
    pub planners: Vec<Box<dyn Planner>>,
    /// The objective the planners score R with.
    pub objective: MetricsConfig,
}

impl std::fmt::Debug for PreparedScenario {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("PreparedScenario")
            .field("def", &self.def)
            .field("queries", &self.queries)
            .finish_non_exhaustive()
    }
}

/// One (scenario, query, planner, run).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Job {
    /// Position in the suite's job list (shards split by it).
    pub index: usize,
    /// Scenario index.
    pub scenario: usize,
    /// Query index within the scenario.
    pub query: usize,
    /// Planner index within the scenario.
    pub planner: usize,
    /// Run index, from 0.
    pub run: usize,
    /// Planner seed: the scenario's seed plus the run index.
    pub seed: u64,
}

/// A suite ready to run.
#[derive(Debug)]
pub struct Prepared {
    /// The suite file.
    pub suite: SuiteFile,
    /// Its scenarios, loaded.
    pub scenarios: Vec<PreparedScenario>,
    /// Every job, in order: scenario, query, planner, run.
    pub jobs: Vec<Job>,
    /// Optional scenarios left out, with the reason.
    pub skipped: Vec<(String, String)>,
    /// Where drive runs marked for recording write their MCAP files, named
    /// `<scenario>-<pair>-<planner>-run<k>.mcap`; `None`: nothing is recorded. The folder must
    /// exist. Rows carry the file's name relative to this folder's parent.
    pub record_dir: Option<std::path::PathBuf>,
    /// The calibrations measured for the suite's robots, handed to every drive run: each robot
    /// is calibrated once, however many runs drive it.
    pub calibrations: Calibrations,
}

/// Reads a grid file by its extension: `.map` MovingAI, `.yaml`/`.yml` ROS map_server, `.toml`
/// a world file (rasterised at its resolution), anything else the 0/1 matrix text.
fn load_grid(path: &Path) -> Result<OccupancyGrid, String> {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase)
        .unwrap_or_default();
    match ext.as_str() {
        "map" => movingai::read_map(path).map_err(|e| e.to_string()),
        "yaml" | "yml" => ros::read_map_yaml(path).map_err(|e| e.to_string()),
        "toml" => World::from_file(path)
            .and_then(|w| w.rasterise())
            .map_err(|e| e.to_string()),
        _ => matrix::read_matrix(path).map_err(|e| e.to_string()),
    }
}

/// The first file `def` needs that does not exist (its source, or the world its pairs file
/// names).
fn missing_file(def: &ScenarioDef) -> Option<std::path::PathBuf> {
    let path = def.source.path();
    if !path.is_file() {
        return Some(path.to_path_buf());
    }
    if let MapSource::Pairs(p) = &def.source
        && let Ok(pairs) = PairsFile::from_file(p)
        && let Some(w) = pairs.world
        && !w.is_file()
    {
        return Some(w);
    }
    None
}

/// Reads a world to drive in: a world file (`.toml`), or a ROS map_server map (`.yaml`) whose
/// occupied and unknown cells become obstacles at its own resolution.
fn load_world(path: &Path) -> Result<World, String> {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase)
        .unwrap_or_default();
    match ext.as_str() {
        "yaml" | "yml" => {
            let grid = ros::read_map_yaml(path).map_err(|e| e.to_string())?;
            World::from_grid(&grid, grid.resolution_m()).map_err(|e| e.to_string())
        }
        _ => World::from_file(path).map_err(|e| e.to_string()),
    }
}

fn inside(bounds: &Bounds, p: [f64; 2]) -> bool {
    p[0] >= bounds.min_m.x
        && p[0] <= bounds.max_m.x
        && p[1] >= bounds.min_m.y
        && p[1] <= bounds.max_m.y
}

/// The energy-scored objective for `robot`: its calibrated constants at the run loop's default
/// tracker speeds (what `antnav plan` scores with), measured once through `calibrations`.
fn objective_for(
    robot: &DiffDriveModel,
    calibrations: &Calibrations,
) -> Result<MetricsConfig, crate::ScenarioError> {
    let calibrated = calibrate_robot(
        robot,
        &SimConfig::default(),
        &AccelLimits::default(),
        calibrations,
    )?;
    Ok(MetricsConfig {
        energy: Some(calibrated.calibration.constants(EnergyScope::default())),
        ..MetricsConfig::default()
    })
}

/// Loads and checks every scenario of `suite` (maps, worlds, pairs files, robots, planner names
/// and overrides, start and goal cells) and expands the jobs; `runs` replaces every scenario's
/// run count when given. `default_robot` drives scenarios that name no robot.
pub fn prepare(
    suite: SuiteFile,
    default_robot: &DiffDriveModel,
    runs: Option<usize>,
) -> Result<Prepared, SuiteError> {
    if runs == Some(0) {
        return Err(SuiteError::Parameter {
            name: "runs",
            message: "at least 1".into(),
        });
    }
    let file = suite.path.display().to_string();
    let mut scenarios = Vec::with_capacity(suite.scenarios.len());
    let mut jobs = Vec::new();
    let calibrations = Calibrations::default();
    let mut skipped = Vec::new();
    for def in &suite.scenarios {
        if def.optional
            && let Some(missing) = missing_file(def)
        {
            skipped.push((
                def.name.clone(),
                format!("{}: no such file", missing.display()),
            ));
            continue;
        }
        let si = scenarios.len();
        let mut def = def.clone();
        if let Some(r) = runs {
            def.runs = r;
        }
        let fail = |line: usize, key: &str, message: String| SuiteError::File {
            file: file.clone(),
            line,
            key: key.to_string(),
            message: format!("scenario `{}`: {message}", def.name),
        };
        let source_err = |message: String| fail(def.source_line, def.source.key(), message);
        if !def.source.path().is_file() {
            return Err(source_err(format!(
                "{}: no such file",
                def.source.path().display()
            )));
        }
        let robot = match &def.robot {
            Some(p) => antnav_robot::load_urdf_file(p)
                .map_err(|e| fail(def.robot_line, "robot", e.to_string()))?,
            None => default_robot.clone(),
        };
        let mut prepared = match def.kind {
            ScenarioKind::Plan => {
                let map = load_grid(def.source.path()).map_err(source_err)?;
                let grid = if def.inflate_m > 0.0 {
                    inflate::inflate(&map, def.inflate_m)
                        .map_err(|e| fail(def.source_line, "inflate_m", e.to_string()))?
                } else {
                    map
                };
                let cell = |e: Option<Endpoint>,
                            line: usize,
                            which: &str|
                 -> Result<GridCoord, SuiteError> {
                    match e {
                        Some(Endpoint::Cell(n)) => {
                            coord_from_paper_number(grid.width(), grid.height(), n)
                                .map_err(|e| fail(line, &format!("{which}_cell"), e.to_string()))
                        }
                        Some(Endpoint::Point([x, y])) => {
                            grid.cell_from_world(x, y).ok_or_else(|| {
                                fail(
                                    line,
                                    &format!("{which}_m"),
                                    format!("({x}, {y}) m is outside the map"),
                                )
                            })
                        }
                        None => Err(fail(line, which, "missing".into())),
                    }
                };
                let start = cell(def.start, def.start_line, "start")?;
                let goal = cell(def.goal, def.goal_line, "goal")?;
                let plan_query = PlanQuery {
                    grid: &grid,
                    start,
                    goal,
                    diagonal: def.diagonal,
                    cancel: None,
                };
                check_endpoints(&plan_query.request()).map_err(|e| {
                    let (line, key) = match &e {
                        PlanError::Request(r) if r.is_about_goal() => (def.goal_line, "goal"),
                        _ => (def.start_line, "start"),
                    };
                    fail(line, key, e.to_string())
                })?;
                let optimum_m = plan_query.optimum_m();
                let query = Query {
                    pair: None,
                    start_cell: Some(start),
                    goal_cell: Some(goal),
                    start_m: grid.world_from_cell(start),
                    goal_m: grid.world_from_cell(goal),
                    start_yaw_rad: None,
                    goal_yaw_rad: None,
                    optimum_m,
                };
                PreparedScenario {
                    def: def.clone(),
                    grid,
                    world: None,
                    robot,
                    queries: vec![query],
                    planners: Vec::new(),
                    objective: MetricsConfig::default(),
                }
            }
            ScenarioKind::Drive => {
                let (world_path, queries) = match &def.source {
                    MapSource::Pairs(p) => {
                        let pairs =
                            PairsFile::from_file(p).map_err(|e| source_err(e.to_string()))?;
                        let Some(w) = pairs.world else {
                            return Err(source_err(format!(
                                "{}: the pairs file names no world",
                                p.display()
                            )));
                        };
                        let mut chosen = pairs.pairs;
                        if let Some(only) = &def.only {
                            for name in only {
                                if !chosen.iter().any(|q| &q.name == name) {
                                    return Err(fail(
                                        def.only_line,
                                        "only",
                                        format!("{}: no pair `{name}`", p.display()),
                                    ));
                                }
                            }
                            chosen.retain(|q| only.contains(&q.name));
                        }
                        let queries = chosen
                            .into_iter()
                            .map(|q| Query {
                                pair: Some(q.name),
                                start_cell: None,
                                goal_cell: None,
                                start_m: q.start_m,
                                goal_m: q.goal_m,
                                start_yaw_rad: q.start_yaw_rad,
                                goal_yaw_rad: q.goal_yaw_rad,
                                optimum_m: None,
                            })
                            .collect();
                        (w, queries)
                    }
                    other => {
                        let point = |e: Option<Endpoint>, line: usize, which: &str| match e {
                            Some(Endpoint::Point(p)) => Ok(p),
                            _ => Err(fail(
                                line,
                                &format!("{which}_m"),
                                "drive scenarios need start_m and goal_m".into(),
                            )),
                        };
                        let q = Query {
                            pair: None,
                            start_cell: None,
                            goal_cell: None,
                            start_m: point(def.start, def.start_line, "start")?,
                            goal_m: point(def.goal, def.goal_line, "goal")?,
                            start_yaw_rad: def.start_yaw_rad,
                            goal_yaw_rad: def.goal_yaw_rad,
                            optimum_m: None,
                        };
                        (other.path().to_path_buf(), vec![q])
                    }
                };
                if !world_path.is_file() {
                    return Err(source_err(format!(
                        "world {}: no such file",
                        world_path.display()
                    )));
                }
                let world = load_world(&world_path).map_err(source_err)?;
                for q in &queries {
                    for (which, p, line) in [
                        ("start", q.start_m, def.start_line),
                        ("goal", q.goal_m, def.goal_line),
                    ] {
                        if !inside(&world.bounds, p) {
                            let key = if q.pair.is_some() {
                                def.source.key().to_string()
                            } else {
                                format!("{which}_m")
                            };
                            let line = if q.pair.is_some() {
                                def.source_line
                            } else {
                                line
                            };
                            return Err(fail(
                                line,
                                &key,
                                format!(
                                    "{}{which} ({}, {}) m is outside the world {}",
                                    q.pair
                                        .as_ref()
                                        .map(|n| format!("pair `{n}`: "))
                                        .unwrap_or_default(),
                                    p[0],
                                    p[1],
                                    world.name
                                ),
                            ));
                        }
                    }
                }
                let grid = world.rasterise().map_err(|e| source_err(e.to_string()))?;
                PreparedScenario {
                    def: def.clone(),
                    grid,
                    world: Some(world),
                    robot,
                    queries,
                    planners: Vec::new(),
                    objective: MetricsConfig::default(),
                }
            }
        };
        // Planner names and overrides: build each once (plan scenarios keep them).
        let needs_objective = def.planners.iter().any(|p| {
            registry::planner(p)
                .and_then(|row| row.uses_objective(&def.overrides_for(p)))
                .unwrap_or(false)
        });
        if needs_objective {
            prepared.objective = objective_for(&prepared.robot, &calibrations)
                .map_err(|e| fail(def.robot_line, "robot", format!("calibration: {e}")))?;
        }
        for p in &def.planners {
            let planner = registry::make_planner_for(p, &def.overrides_for(p), &prepared.objective)
                .map_err(|e| match e {
                    PlanError::Parameter(ParamError {
                        name: "planner", ..
                    }) => fail(def.planners_line, "planners", e.to_string()),
                    _ => fail(def.set_line, "set", format!("planner `{p}`: {e}")),
                })?;
            if def.kind == ScenarioKind::Plan {
                prepared.planners.push(planner);
            }
        }
        for query in 0..prepared.queries.len() {
            for planner in 0..def.planners.len() {
                for run in 0..def.runs {
                    jobs.push(Job {
                        index: jobs.len(),
                        scenario: si,
                        query,
                        planner,
                        run,
                        seed: def.seed.wrapping_add(run as u64),
                    });
                }
            }
        }
        scenarios.push(prepared);
    }
    Ok(Prepared {
        suite,
        scenarios,
        jobs,
        skipped,
        record_dir: None,
        calibrations,
    })
}
