//! Suite files: a named list of scenarios in TOML, checked key by key with the line of every
//! fault.
//!
//! ```toml
//! name = "default"
//! description = "what the suite shows"        # optional
//!
//! [[scenario]]
//! name = "sim1-traps"
//! kind = "plan"                    # plan: planner comparison on a grid, no robot
//! map = "../worlds/sim1_traps_20x20.txt"   # relative to this file
//! start_cell = 1                   # the paper's Eq. 1 numbering (or start_m = [x, y])
//! goal_cell = 400
//! diagonal = "no-corner-cutting"   # or "corner-cutting"
//! planners = ["aco", "ieaco", "astar"]
//! set = ["ants=20", "ieaco:iterations=50"]   # [PLANNER:]KEY=VALUE
//! runs = 10
//! seed = 1                         # run r (from 0) plans with seed + r
//! table = "Table 4"                # optional: the paper's table this reproduces
//! paper_optimum_m = 29.799         # optional: the optimum of the paper's own map
//! paper = [{ planner = "ieaco", best_m = 29.799, mean_m = 29.799, convergence = 9, turns = 2 }]
//!
//! [[scenario]]
//! name = "office"
//! kind = "drive"                   # drive: plan, post-process and drive the robot
//! pairs = "pairs/office.toml"      # names its world; or world = ".." with start_m/goal_m
//! planners = ["ieaco", "astar"]
//! post = "smooth"                  # off | shortcut | smooth
//! only = ["a-to-e", "b-to-d"]     # optional: these pairs of the file only
//! optional = true                  # skip with a note when the file is missing
//! record = true                    # carried in the results; recordings are written elsewhere
//! ```
//! Unknown keys and bad values are errors naming the file, line and key ([`SuiteError::File`]).

use std::ops::Range;
use std::path::{Path, PathBuf};

use antnav_grid::DiagonalRule;
use antnav_postprocess::PostProcess;
use serde::{Deserialize, Serialize};
use toml::Spanned;

use super::SuiteError;

/// What a scenario does.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ScenarioKind {
    /// Planner comparison on a grid: no robot, no driving (the paper's Simulations I-IV).
    Plan,
    /// Plan, post-process and drive the simulated robot (planned versus executed).
    Drive,
}

impl ScenarioKind {
    /// The name used in files and reports.
    pub fn name(self) -> &'static str {
        match self {
            ScenarioKind::Plan => "plan",
            ScenarioKind::Drive => "drive",
        }
    }
}

/// Where a scenario's map comes from (paths resolved against the suite file's folder).
#[derive(Debug, Clone, PartialEq)]
pub enum MapSource {
    /// A grid file: 0/1 matrix text, MovingAI `.map`, ROS `.yaml`.
    Map(PathBuf),
    /// A world file (`.toml`), rasterised at its resolution.
    World(PathBuf),
    /// A pairs file; its world is the one it names.
    Pairs(PathBuf),
}

impl MapSource {
    /// The file.
    pub fn path(&self) -> &Path {
        match self {
            MapSource::Map(p) | MapSource::World(p) | MapSource::Pairs(p) => p,
        }
    }
    /// The key the file was given under (`map`, `world`, `pairs`).
    pub fn key(&self) -> &'static str {
        match self {
            MapSource::Map(_) => "map",
            MapSource::World(_) => "world",
            MapSource::Pairs(_) => "pairs",
        }
    }
}

/// A start or goal as written.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Endpoint {
    /// A cell number of the paper's Eq. 1 (1 = top-left, row by row).
    Cell(u64),
    /// A world point, m.
    Point([f64; 2]),
}

/// One of the paper's table rows, to print beside ours.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PaperRow {
    /// Planner as the paper names it (`ieaco`, `aco-1`, `ga`, ...); planners we do not have
    /// print "not available yet" on our side.
    pub planner: String,
    /// The paper's optimal (best) length, m.
    pub best_m: Option<f64>,
    /// The paper's mean length, m.
    pub mean_m: Option<f64>,
    /// The paper's standard deviation of the length, m.
    pub std_m: Option<f64>,
    /// The paper's convergence iteration (best over its runs, or its only figure).
    pub convergence: Option<f64>,
    /// The paper's mean convergence iteration, where it gives one.
    pub convergence_mean: Option<f64>,
    /// The paper's turns.
    pub turns: Option<f64>,
}

/// A `set` entry: `[PLANNER:]KEY=VALUE`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Override {
    /// The planner it applies to; `None`: every planner of the scenario.
    pub planner: Option<String>,
    /// Parameter name.
    pub key: String,
    /// Value as written.
    pub value: String,
}

/// A line of the suite file, for errors found after parsing.
pub type Line = usize;

/// One scenario of a suite file, checked for form (files are checked by
/// [`super::prepare()`]).
#[derive(Debug, Clone, PartialEq)]
pub struct ScenarioDef {
    /// Name, unique in the suite.
    pub name: String,
    /// Plan or drive.
    pub kind: ScenarioKind,
    /// The map, world or pairs file.
    pub source: MapSource,
    /// The source as written in the suite file (reports and results show this).
    pub source_as_written: String,
    /// Line of the source key.
    pub source_line: Line,
    /// Start (absent with a pairs file).
    pub start: Option<Endpoint>,
    /// Goal (absent with a pairs file).
    pub goal: Option<Endpoint>,
    /// Line of the start key.
    pub start_line: Line,
    /// Line of the goal key.
    pub goal_line: Line,
    /// Start heading, rad (drive; `None`: face the path).
    pub start_yaw_rad: Option<f64>,
    /// Goal heading, rad (drive; `None`: any).
    pub goal_yaw_rad: Option<f64>,
    /// Diagonal rule of every search.
    pub diagonal: DiagonalRule,
    /// Planner names, in report order.
    pub planners: Vec<String>,
    /// Line of the planners key.
    pub planners_line: Line,
    /// Parameter overrides.
    pub overrides: Vec<Override>,
    /// Line of the set key.
    pub set_line: Line,
    /// Post-processing (drive).
    pub post: PostProcess,
    /// Runs per planner (and pair).
    pub runs: usize,
    /// Seed of run 0; run r uses `seed + r`.
    pub seed: u64,
    /// Whether the runs should be recorded (carried in the results).
    pub record: bool,
    /// Robot URDF (with its `*.motors.toml` beside it); `None`: the caller's default robot.
    pub robot: Option<PathBuf>,
    /// Line of the robot key.
    pub robot_line: Line,
    /// Inflation radius of plan scenarios' grids, m (0: plan on the map as it is).
    pub inflate_m: f64,
    /// The paper's table this scenario reproduces.
    pub table: Option<String>,
    /// The paper's rows to print beside ours.
    pub paper: Vec<PaperRow>,
    /// A sentence on the comparison with the paper (printed under the table).
    pub note: Option<String>,
    /// The optimum of the paper's own map, m (its gaps are taken against it).
    pub paper_optimum_m: Option<f64>,
    /// When the map, world or pairs file is missing, skip the scenario with a note instead of
    /// failing (data outside the repository, such as `../shared/bench-data`).
    pub optional: bool,
    /// With a pairs file: drive only these pairs (`None`: every pair).
    pub only: Option<Vec<String>>,
    /// Line of the only key.
    pub only_line: Line,
}

impl ScenarioDef {
    /// The overrides that apply to `planner`, in file order.
    pub fn overrides_for(&self, planner: &str) -> Vec<(String, String)> {
        self.overrides
            .iter()
            .filter(|o| o.planner.as_deref().is_none_or(|p| p == planner))
            .map(|o| (o.key.clone(), o.value.clone()))
            .collect()
    }
}

/// A suite file.
#[derive(Debug, Clone, PartialEq)]
pub struct SuiteFile {
    /// The file it was read from (as given; `<text>` for strings).
    pub path: PathBuf,
    /// Suite name (the output folder's name).
    pub name: String,
    /// What the suite shows.
    pub description: Option<String>,
    /// The scenarios, in file order.
    pub scenarios: Vec<ScenarioDef>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSuite {
    name: Spanned<String>,
    description: Option<String>,
    #[serde(default)]
    scenario: Vec<Spanned<RawScenario>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawScenario {
    name: Spanned<String>,
    kind: Spanned<String>,
    map: Option<Spanned<String>>,
    world: Option<Spanned<String>>,
    pairs: Option<Spanned<String>>,
    start_cell: Option<Spanned<i64>>,
    goal_cell: Option<Spanned<i64>>,
    start_m: Option<Spanned<[f64; 2]>>,
    goal_m: Option<Spanned<[f64; 2]>>,
    start_yaw_deg: Option<Spanned<f64>>,
    goal_yaw_deg: Option<Spanned<f64>>,
    diagonal: Option<Spanned<String>>,
    planners: Spanned<Vec<String>>,
    set: Option<Spanned<Vec<String>>>,
    post: Option<Spanned<String>>,
    runs: Option<Spanned<i64>>,
    seed: Option<Spanned<i64>>,
    record: Option<bool>,
    robot: Option<Spanned<String>>,
    inflate_m: Option<Spanned<f64>>,
    table: Option<String>,
    paper: Option<Vec<PaperRow>>,
    note: Option<String>,
    only: Option<Spanned<Vec<String>>>,
    paper_optimum_m: Option<Spanned<f64>>,
    optional: Option<bool>,
}

/// 1-based line of byte `offset` in `text`.
pub(crate) fn line_of(text: &str, offset: usize) -> usize {
    text[..offset.min(text.len())].matches('\n').count() + 1
}

impl SuiteFile {
    /// Reads and checks a suite file; relative paths in it are resolved against its folder.
    pub fn from_file(path: &Path) -> Result<Self, SuiteError> {
        let text = std::fs::read_to_string(path).map_err(|error| SuiteError::Io {
            path: path.to_path_buf(),
            error,
        })?;
        let dir = path.parent().unwrap_or(Path::new("."));
        Self::from_toml_str(&text, path, dir)
    }

    /// Parses a suite file's text; `source` names it in errors, `dir` resolves its paths.
    pub fn from_toml_str(text: &str, source: &Path, dir: &Path) -> Result<Self, SuiteError> {
        let file = source.display().to_string();
        let err = |span: Range<usize>, key: &str, message: String| SuiteError::File {
            file: file.clone(),
            line: line_of(text, span.start),
            key: key.to_string(),
            message,
        };
        let raw: RawSuite = toml::from_str(text).map_err(|e| {
            let line = e.span().map_or(0, |s| line_of(text, s.start));
            let message = e.message().to_string();
            let key = message
                .split('`')
                .nth(1)
                .filter(|_| {
                    message.starts_with("unknown field") || message.starts_with("missing field")
                })
                .unwrap_or("toml")
                .to_string();
            SuiteError::File {
                file: file.clone(),
                line,
                key,
                message,
            }
        })?;
        let name = raw.name.get_ref().trim().to_string();
        if name.is_empty()
            || !name
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || "-_.".contains(c))
        {
            return Err(err(
                raw.name.span(),
                "name",
                format!("`{name}`: a suite name is a folder name (letters, digits, - _ .)"),
            ));
        }
        if raw.scenario.is_empty() {
            return Err(err(
                0..0,
                "scenario",
                "the suite has no [[scenario]]".into(),
            ));
        }
        let mut scenarios: Vec<ScenarioDef> = Vec::with_capacity(raw.scenario.len());
        for s in raw.scenario {
            let table_span = s.span();
            let s = s.into_inner();
            let name = s.name.get_ref().trim().to_string();
            if name.is_empty() {
                return Err(err(s.name.span(), "name", "a scenario needs a name".into()));
            }
            if scenarios.iter().any(|q| q.name == name) {
                return Err(err(
                    s.name.span(),
                    "name",
                    format!("scenario `{name}` appears twice"),
                ));
            }
            let kind = match s.kind.get_ref().as_str() {
                "plan" => ScenarioKind::Plan,
                "drive" => ScenarioKind::Drive,
                other => {
                    return Err(err(
                        s.kind.span(),
                        "kind",
                        format!("unknown kind `{other}` (expected plan or drive)"),
                    ));
                }
            };
            let sources: Vec<(&str, &Spanned<String>)> =
                [("map", &s.map), ("world", &s.world), ("pairs", &s.pairs)]
                    .into_iter()
                    .filter_map(|(k, v)| v.as_ref().map(|v| (k, v)))
                    .collect();
            let (source_key, source_value) = match sources.as_slice() {
                [one] => *one,
                [] => {
                    return Err(err(
                        table_span,
                        "map",
                        format!("scenario `{name}` needs one of map, world or pairs"),
                    ));
                }
                [_, (k, v), ..] => {
                    return Err(err(
                        v.span(),
                        k,
                        format!("scenario `{name}`: give only one of map, world or pairs"),
                    ));
                }
            };
            let resolved = dir.join(source_value.get_ref());
            let source = match source_key {
                "map" => MapSource::Map(resolved),
                "world" => MapSource::World(resolved),
                _ => MapSource::Pairs(resolved),
            };
            if kind == ScenarioKind::Drive && source_key == "map" {
                return Err(err(
                    source_value.span(),
                    "map",
                    "a drive scenario needs a world or pairs file (a grid map has no shapes to drive among)".into(),
                ));
            }
            if kind == ScenarioKind::Plan && source_key == "pairs" {
                return Err(err(
                    source_value.span(),
                    "pairs",
                    "a plan scenario needs a map or world with start and goal".into(),
                ));
            }
            let endpoint = |cell: &Option<Spanned<i64>>,
                            point: &Option<Spanned<[f64; 2]>>,
                            which: &str|
             -> Result<(Option<Endpoint>, Line), SuiteError> {
                match (cell, point) {
                    (Some(c), None) => {
                        let key = format!("{which}_cell");
                        if kind == ScenarioKind::Drive {
                            return Err(err(
                                c.span(),
                                &key,
                                "drive scenarios take start_m/goal_m in m".into(),
                            ));
                        }
                        let n = *c.get_ref();
                        if n < 1 {
                            return Err(err(
                                c.span(),
                                &key,
                                format!("{n}: cell numbers start at 1 (Eq. 1)"),
                            ));
                        }
                        Ok((
                            Some(Endpoint::Cell(n as u64)),
                            line_of(text, c.span().start),
                        ))
                    }
                    (None, Some(p)) => {
                        if !p.get_ref().iter().all(|v| v.is_finite()) {
                            return Err(err(
                                p.span(),
                                &format!("{which}_m"),
                                "coordinates must be finite".into(),
                            ));
                        }
                        Ok((
                            Some(Endpoint::Point(*p.get_ref())),
                            line_of(text, p.span().start),
                        ))
                    }
                    (Some(_), Some(p)) => Err(err(
                        p.span(),
                        &format!("{which}_m"),
                        format!("give {which}_cell or {which}_m, not both"),
                    )),
                    (None, None) => Ok((None, line_of(text, table_span.start))),
                }
            };
            let (start, start_line) = endpoint(&s.start_cell, &s.start_m, "start")?;
            let (goal, goal_line) = endpoint(&s.goal_cell, &s.goal_m, "goal")?;
            match (&source, start, goal) {
                (MapSource::Pairs(_), None, None) => {}
                (MapSource::Pairs(_), _, _) => {
                    return Err(err(
                        table_span,
                        if start.is_some() { "start" } else { "goal" },
                        "a pairs file gives the starts and goals; leave start/goal out".into(),
                    ));
                }
                (_, Some(_), Some(_)) => {}
                (_, None, _) => {
                    return Err(err(
                        table_span,
                        "start",
                        format!("scenario `{name}` needs a start (start_cell or start_m)"),
                    ));
                }
                (_, _, None) => {
                    return Err(err(
                        table_span,
                        "goal",
                        format!("scenario `{name}` needs a goal (goal_cell or goal_m)"),
                    ));
                }
            }
            if let Some(o) = &s.only
                && !matches!(source, MapSource::Pairs(_))
            {
                return Err(err(
                    o.span(),
                    "only",
                    "`only` selects pairs of a pairs file".into(),
                ));
            }
            let yaw = |v: &Option<Spanned<f64>>, key: &str| -> Result<Option<f64>, SuiteError> {
                match v {
                    Some(s) if kind == ScenarioKind::Plan => Err(err(
                        s.span(),
                        key,
                        "headings belong to drive scenarios".into(),
                    )),
                    Some(s) if !s.get_ref().is_finite() => {
                        Err(err(s.span(), key, "the heading must be finite".into()))
                    }
                    Some(s) => Ok(Some(s.get_ref().to_radians())),
                    None => Ok(None),
                }
            };
            let start_yaw_rad = yaw(&s.start_yaw_deg, "start_yaw_deg")?;
            let goal_yaw_rad = yaw(&s.goal_yaw_deg, "goal_yaw_deg")?;
            let diagonal = match &s.diagonal {
                Some(d) => d
                    .get_ref()
                    .parse::<DiagonalRule>()
                    .map_err(|m| err(d.span(), "diagonal", m))?,
                None => DiagonalRule::NoCornerCutting,
            };
            let planners: Vec<String> = s
                .planners
                .get_ref()
                .iter()
                .map(|p| p.trim().to_string())
                .collect();
            if planners.is_empty() {
                return Err(err(
                    s.planners.span(),
                    "planners",
                    "name at least one planner".into(),
                ));
            }
            for (i, p) in planners.iter().enumerate() {
                if planners[..i].contains(p) {
                    return Err(err(
                        s.planners.span(),
                        "planners",
                        format!("planner `{p}` appears twice"),
                    ));
                }
            }
            let mut overrides = Vec::new();
            let set_line = s
                .set
                .as_ref()
                .map_or(start_line, |v| line_of(text, v.span().start));
            if let Some(set) = &s.set {
                for item in set.get_ref() {
                    let (planner, kv) = match item.split_once(':') {
                        Some((p, kv)) if !p.contains('=') => (Some(p.trim().to_string()), kv),
                        _ => (None, item.as_str()),
                    };
                    let Some((k, v)) = kv.split_once('=') else {
                        return Err(err(
                            set.span(),
                            "set",
                            format!("`{item}`: expected [PLANNER:]KEY=VALUE"),
                        ));
                    };
                    if let Some(p) = &planner
                        && !planners.contains(p)
                    {
                        return Err(err(
                            set.span(),
                            "set",
                            format!("`{item}`: planner `{p}` is not in this scenario's planners"),
                        ));
                    }
                    overrides.push(Override {
                        planner,
                        key: k.trim().to_string(),
                        value: v.trim().to_string(),
                    });
                }
            }
            let post = match &s.post {
                Some(p) if kind == ScenarioKind::Plan => {
                    return Err(err(
                        p.span(),
                        "post",
                        "post-processing belongs to drive scenarios".into(),
                    ));
                }
                Some(p) => p
                    .get_ref()
                    .parse::<PostProcess>()
                    .map_err(|e| err(p.span(), "post", e.to_string()))?,
                None => PostProcess::Smooth,
            };
            let runs = match &s.runs {
                Some(r) if *r.get_ref() < 1 => {
                    return Err(err(
                        r.span(),
                        "runs",
                        format!("{}: at least 1", r.get_ref()),
                    ));
                }
                Some(r) => *r.get_ref() as usize,
                None => 1,
            };
            let seed = match &s.seed {
                Some(r) if *r.get_ref() < 0 => {
                    return Err(err(
                        r.span(),
                        "seed",
                        format!("{}: seeds are non-negative", r.get_ref()),
                    ));
                }
                Some(r) => *r.get_ref() as u64,
                None => 1,
            };
            let inflate_m = match &s.inflate_m {
                Some(v) if kind == ScenarioKind::Drive => {
                    return Err(err(
                        v.span(),
                        "inflate_m",
                        "drive scenarios inflate by the robot's radius".into(),
                    ));
                }
                Some(v) if !(v.get_ref().is_finite() && *v.get_ref() >= 0.0) => {
                    return Err(err(
                        v.span(),
                        "inflate_m",
                        format!("{}: a finite non-negative radius", v.get_ref()),
                    ));
                }
                Some(v) => *v.get_ref(),
                None => 0.0,
            };
            let (robot, robot_line) = match &s.robot {
                Some(r) => (Some(dir.join(r.get_ref())), line_of(text, r.span().start)),
                None => (None, 0),
            };
            scenarios.push(ScenarioDef {
                name,
                kind,
                source,
                source_as_written: source_value.get_ref().clone(),
                source_line: line_of(text, source_value.span().start),
                start,
                goal,
                start_line,
                goal_line,
                start_yaw_rad,
                goal_yaw_rad,
                diagonal,
                planners_line: line_of(text, s.planners.span().start),
                planners,
                overrides,
                set_line,
                post,
                runs,
                seed,
                record: s.record.unwrap_or(false),
                robot,
                robot_line,
                inflate_m,
                table: s.table,
                paper: s.paper.unwrap_or_default(),
                note: s.note,
                paper_optimum_m: match &s.paper_optimum_m {
                    Some(v) if !(v.get_ref().is_finite() && *v.get_ref() > 0.0) => {
                        return Err(err(v.span(), "paper_optimum_m", "a positive length".into()));
                    }
                    v => v.as_ref().map(|v| *v.get_ref()),
                },
                optional: s.optional.unwrap_or(false),
                only_line: s.only.as_ref().map_or(0, |o| line_of(text, o.span().start)),
                only: s.only.map(|o| o.into_inner()),
            });
        }
        Ok(Self {
            path: source.to_path_buf(),
            name,
            description: raw.description,
            scenarios,
        })
    }
}
