//! The colony presets against A* on large grids, one thread (issue 13, "Large grids").
//!
//! `cargo run --release -p antnav-scenario --example large_grids -- [--planners a,b,..]
//! [--seeds N] [--max-steps-factor F] [--scenarios N] [--maps a,b,..] [--skip-worlds]
//! [--skip-movingai] [--set key=value ...] [--threads N] [--resolution M] [--pairs N]
//! [--pairs-files a.toml,b.toml]`
//!
//! 1. The office and warehouse worlds at their 0.05 m resolution, inflated as `antnav run`
//!    inflates them (`RunSpec::inflation_m`, the Burger's circumscribed radius plus half a cell
//!    diagonal, then `World::planning_grid`), the 10 pairs of each of
//!    `scenarios/pairs/{office,warehouse}.toml`, no corner cutting. Per pair and planner:
//!    reached or not, raw planned length (cell centres), gap to A*'s length, turns against
//!    A*'s, planning time; then per world and planner the median gap, median time and how many
//!    plans have no more turns than A*'s.
//! 2. The 512x512 MovingAI maps random512-10-0, 8room_000 and maze512-32-9 of
//!    `../shared/bench-data/movingai` (or `$ANTNAV_BENCH_DATA/movingai`; skipped with a note when
//!    absent, each map skipped with a note when its files are): the last ten scenarios of each
//!    `.scen` (the longest bucket; `--scenarios N` takes the last N, `--maps` a subset of the
//!    maps), no corner cutting (the MovingAI optimum's rule). Per map and
//!    planner: reached count, median gap to the scenario's optimal length, median time, and
//!    how many plans have no more turns than A*'s.
//!
//! The planners are A* and `ieaco-nav` unless `--planners` names others.
//!
//! A planner may carry overrides after a colon, `+` between them:
//! `--planners astar,ieaco-ls,ieaco-ls:turn-smoothing=on+turn-band-cells=4` runs `ieaco-ls`
//! as it is and with the fewest-turns pass; tables name it as written.
//!
//! The colonies run with their preset parameters (M = 50, K = 100) and the default step cap
//! (`max-steps = auto`, twice the free cells; with backtracking out of dead ends every ant then
//! reaches a reachable goal). `--max-steps-factor F` sets `max-steps = ceil(F x optimal length
//! in cells)` on the MovingAI maps instead (the cap `cargo bench --bench aco` used). `--seeds N`
//! runs seeds 1..=N per plan (default 1). `--set key=value` (repeatable) overrides a colony
//! parameter of every planner but A* (`--set coarse=auto` for the coarse-to-fine option).
//! `--resolution M` rasterises the worlds at M metres per cell instead of their own (0.01 for
//! a ~1 cm building map), `--pairs N` takes the first N pairs of each world, `--pairs-files` plans the pairs files
//! given (each naming its world, e.g. one with a `[ros_map]`) instead of the office's and the
//! warehouse's. Everything runs
//! inside a rayon pool of `--threads N` threads (default 1); times are wall-clock medians on
//! whatever the machine is doing.

use std::path::{Path, PathBuf};
use std::time::Instant;

use antnav_grid::io::movingai::{read_map, read_scen};
use antnav_grid::{DiagonalRule, GridCoord, OccupancyGrid};
use antnav_planners as registry;
use antnav_planners::{NoopObserver, PlanOutcome, PlanRequest};
use antnav_scenario::{PairsFile, RunSpec};

type Error = Box<dyn std::error::Error>;

fn repo(path: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .join(path)
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    if v.is_empty() {
        return f64::NAN;
    }
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// Per planner over one world: gaps to A* (%), times (s), reached, turns <= A*'s, plans,
/// turns of the reached plans.
type Tally = (Vec<f64>, Vec<f64>, usize, usize, usize, Vec<f64>);

/// One plan: its outcome (or the error text) and its wall-clock time, s.
struct Timed {
    outcome: Result<PlanOutcome, String>,
    time_s: f64,
    ants_failed: u64,
    ants_total: u64,
}

/// `key=value` overrides of a planner.
type Overrides = Vec<(String, String)>;

/// A planner as `--planners` writes it: the registry name and its `key=value` overrides.
fn split_spec(spec: &str) -> Result<(&str, Overrides), Error> {
    let Some((name, rest)) = spec.split_once(':') else {
        return Ok((spec, Vec::new()));
    };
    let overrides = rest
        .split('+')
        .map(|kv| {
            kv.split_once('=')
                .map(|(k, v)| (k.to_string(), v.to_string()))
                .ok_or_else(|| format!("`{spec}`: override `{kv}` is not key=value").into())
        })
        .collect::<Result<Overrides, Error>>()?;
    Ok((name, overrides))
}

fn plan_once(
    pool: &rayon::ThreadPool,
    spec: &str,
    extra: &[(String, String)],
    grid: &OccupancyGrid,
    start: GridCoord,
    goal: GridCoord,
    seed: u64,
) -> Result<Timed, Error> {
    let (planner_name, mut overrides) = split_spec(spec)?;
    overrides.extend_from_slice(extra);
    let planner = registry::make_planner(planner_name, &overrides)?;
    let request = PlanRequest::new(grid, start, goal).with_diagonal(DiagonalRule::NoCornerCutting);
    let t = Instant::now();
    let outcome = pool.install(|| planner.plan(&request, seed, &mut NoopObserver));
    let time_s = t.elapsed().as_secs_f64();
    let (ants_failed, ants_total) = outcome
        .as_ref()
        .map_or((0, 0), |o| (o.stats.ants_failed, o.stats.ants_total));
    Ok(Timed {
        outcome: outcome.map_err(|e| e.to_string()),
        time_s,
        ants_failed,
        ants_total,
    })
}

/// The three 512x512 maps of the issue.
const MAPS: [&str; 3] = ["random512-10-0.map", "8room_000.map", "maze512-32-9.map"];

struct Options {
    planners: Vec<String>,
    seeds: u64,
    max_steps_factor: Option<f64>,
    scenarios: usize,
    maps: Vec<String>,
    worlds: bool,
    movingai: bool,
    overrides: Vec<(String, String)>,
    threads: usize,
    resolution_m: Option<f64>,
    pairs: usize,
    pairs_files: Vec<PathBuf>,
}

impl Options {
    /// The overrides of `planner` (none for A*).
    fn overrides_of(&self, planner: &str) -> Vec<(String, String)> {
        if planner == "astar" {
            Vec::new()
        } else {
            self.overrides.clone()
        }
    }
}

fn parse_args() -> Result<Options, Error> {
    let mut o = Options {
        planners: vec!["astar".into(), "ieaco-nav".into()],
        seeds: 1,
        max_steps_factor: None,
        scenarios: 10,
        maps: MAPS.iter().map(|m| m.to_string()).collect(),
        worlds: true,
        movingai: true,
        overrides: Vec::new(),
        threads: 1,
        resolution_m: None,
        pairs: usize::MAX,
        pairs_files: vec![
            repo("scenarios/pairs/office.toml"),
            repo("scenarios/pairs/warehouse.toml"),
        ],
    };
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        let mut value = |name: &str| args.next().ok_or(format!("{name} needs a value"));
        match a.as_str() {
            "--planners" => {
                o.planners = value("--planners")?
                    .split(',')
                    .map(str::to_string)
                    .collect()
            }
            "--seeds" => o.seeds = value("--seeds")?.parse()?,
            "--max-steps-factor" => {
                o.max_steps_factor = Some(value("--max-steps-factor")?.parse()?)
            }
            "--scenarios" => o.scenarios = value("--scenarios")?.parse()?,
            "--maps" => {
                o.maps = value("--maps")?
                    .split(',')
                    .map(|m| format!("{}.map", m.trim_end_matches(".map")))
                    .collect()
            }
            "--skip-worlds" => o.worlds = false,
            "--skip-movingai" => o.movingai = false,
            "--set" => {
                let kv = value("--set")?;
                let (k, v) = kv
                    .split_once('=')
                    .ok_or(format!("--set {kv}: expected key=value"))?;
                o.overrides.push((k.to_string(), v.to_string()));
            }
            "--threads" => o.threads = value("--threads")?.parse()?,
            "--resolution" => o.resolution_m = Some(value("--resolution")?.parse()?),
            "--pairs" => o.pairs = value("--pairs")?.parse()?,
            "--pairs-files" => {
                o.pairs_files = value("--pairs-files")?
                    .split(',')
                    .map(PathBuf::from)
                    .collect()
            }
            other => return Err(format!("unknown argument `{other}`").into()),
        }
    }
    if o.seeds == 0 {
        return Err("--seeds must be at least 1".into());
    }
    if !o.planners.iter().any(|p| p == "astar") {
        o.planners.insert(0, "astar".into());
    }
    Ok(o)
}

fn main() -> Result<(), Error> {
    let o = parse_args()?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(o.threads)
        .build()?;
    if !o.overrides.is_empty() {
        println!("colony overrides: {:?}", o.overrides);
    }
    if o.worlds {
        worlds(&o, &pool)?;
    }
    if o.movingai {
        match antnav_testdata::bench_data("movingai", "the 512x512 MovingAI part") {
            Some(folder) => movingai(&o, &pool, &folder)?,
            None => println!("\n512x512 MovingAI maps: skipped (bench data absent)"),
        }
    }
    Ok(())
}

fn worlds(o: &Options, pool: &rayon::ThreadPool) -> Result<(), Error> {
    let robot = antnav_robot::load_urdf_file(&repo("robots/turtlebot3_burger.urdf"))?;
    for path in &o.pairs_files {
        let pairs = PairsFile::from_file(path)?;
        let world_path = pairs
            .world
            .clone()
            .ok_or(format!("{}: names no world", path.display()))?;
        let mut world = antnav_world::World::from_file(&world_path)?;
        if let Some(r) = o.resolution_m {
            world.resolution_m = r;
        }
        let first = pairs
            .pairs
            .first()
            .ok_or(format!("{}: no pairs", path.display()))?;
        // The inflation `antnav run` uses for this world and robot.
        let inflation_m = RunSpec::new(
            world.clone(),
            robot.clone(),
            first.start_m,
            first.goal_m,
            "astar",
        )
        .inflation_m();
        let grid = world.planning_grid(inflation_m)?;
        println!(
            "\n## {} ({}x{} cells at {} m, inflated by {:.4} m), {} pairs, {} thread(s), seeds 1..={}\n",
            world.name,
            grid.width(),
            grid.height(),
            world.resolution_m,
            inflation_m,
            pairs.pairs.len().min(o.pairs),
            o.threads,
            o.seeds
        );
        println!(
            "| pair | planner | seed | reached | length m | gap to A* % | turns (A*) | time s |"
        );
        println!("|---|---|---:|---|---:|---:|---:|---:|");
        let mut per_planner: Vec<Tally> =
            vec![(Vec::new(), Vec::new(), 0, 0, 0, Vec::new()); o.planners.len()];
        for pair in pairs.pairs.iter().take(o.pairs) {
            let cell = |what: &str, p: [f64; 2]| {
                grid.cell_from_world(p[0], p[1])
                    .filter(|&c| grid.is_free(c))
                    .ok_or(format!(
                        "{}: pair {} {what} ({}, {}) is not a free cell of the planning grid",
                        path.display(),
                        pair.name,
                        p[0],
                        p[1]
                    ))
            };
            let (start, goal) = (cell("start", pair.start_m)?, cell("goal", pair.goal_m)?);
            let astar = plan_once(pool, "astar", &[], &grid, start, goal, 1)?;
            let a = astar
                .outcome
                .as_ref()
                .map_err(|e| format!("pair {}: A* found no path: {e}", pair.name))?;
            let (a_len, a_turns) = (a.length_m, a.turns);
            for (i, planner) in o.planners.iter().enumerate() {
                let seeds = if planner == "astar" { 1 } else { o.seeds };
                for seed in 1..=seeds {
                    let t = if planner == "astar" {
                        astar_clone(&astar)
                    } else {
                        plan_once(
                            pool,
                            planner,
                            &o.overrides_of(planner),
                            &grid,
                            start,
                            goal,
                            seed,
                        )?
                    };
                    let acc = &mut per_planner[i];
                    acc.4 += 1;
                    acc.1.push(t.time_s);
                    match &t.outcome {
                        Ok(p) => {
                            let gap = 100.0 * (p.length_m - a_len) / a_len;
                            acc.0.push(gap);
                            acc.2 += 1;
                            acc.5.push(p.turns as f64);
                            if p.turns <= a_turns {
                                acc.3 += 1;
                            }
                            println!(
                                "| {} | {planner} | {seed} | yes | {:.3} | {gap:.2} | {} ({a_turns}) | {:.3} |",
                                pair.name, p.length_m, p.turns, t.time_s
                            );
                        }
                        Err(e) => {
                            acc.0.push(f64::INFINITY);
                            println!(
                                "| {} | {planner} | {seed} | no: {e} | | | | {:.3} |",
                                pair.name, t.time_s
                            );
                        }
                    }
                }
            }
        }
        println!(
            "\n| {} | reached | median gap to A* % | median time s | median turns | turns <= A*'s |",
            world.name
        );
        println!("|---|---:|---:|---:|---:|---:|");
        for (planner, (gaps, times, reached, turns_ok, n, turns)) in
            o.planners.iter().zip(per_planner)
        {
            println!(
                "| {planner} | {reached}/{n} | {:.2} | {:.3} | {:.1} | {turns_ok}/{n} |",
                median(gaps),
                median(times),
                median(turns)
            );
        }
    }
    Ok(())
}

/// A copy of A*'s timed plan (printed in its row without planning again).
fn astar_clone(t: &Timed) -> Timed {
    Timed {
        outcome: t.outcome.clone(),
        time_s: t.time_s,
        ants_failed: t.ants_failed,
        ants_total: t.ants_total,
    }
}

fn movingai(o: &Options, pool: &rayon::ThreadPool, folder: &Path) -> Result<(), Error> {
    println!(
        "\n## 512x512 MovingAI maps, last {} scenarios (longest bucket), no corner cutting, {} thread(s), seeds 1..={}, max-steps {}\n",
        o.scenarios,
        o.threads,
        o.seeds,
        o.max_steps_factor
            .map_or("auto (2 x free cells)".to_string(), |f| format!(
                "{f} x optimal length"
            ))
    );
    println!(
        "| map | bucket | optimum | planner | seed | reached | length | gap % | turns (A*) | failed ants | time s |"
    );
    println!("|---|---:|---:|---|---:|---|---:|---:|---:|---:|---:|");
    let mut summary = Vec::new();
    for map in &o.maps {
        let (map_path, scen_path) = (folder.join(map), folder.join(format!("{map}.scen")));
        if !map_path.is_file() || !scen_path.is_file() {
            println!("note: {} or its .scen absent; skipped", map_path.display());
            continue;
        }
        let grid = read_map(&map_path)?;
        let scen = read_scen(&scen_path)?;
        // A*'s turns per scenario, for the turns column.
        let mut astar_turns = Vec::new();
        for s in scen.iter().rev().take(o.scenarios) {
            let t = plan_once(pool, "astar", &[], &grid, s.start, s.goal, 1)?;
            astar_turns.push(t.outcome.map_or(usize::MAX, |p| p.turns));
        }
        for planner in &o.planners {
            let (mut gaps, mut times, mut reached, mut n) = (Vec::new(), Vec::new(), 0, 0);
            let mut turns_ok = 0;
            for (si, s) in scen.iter().rev().take(o.scenarios).enumerate() {
                let mut overrides = o.overrides_of(planner);
                if let (false, Some(f)) = (planner == "astar", o.max_steps_factor) {
                    overrides.push((
                        "max-steps".to_string(),
                        ((f * s.optimal_length).ceil() as usize).to_string(),
                    ));
                }
                let a_turns = astar_turns[si];
                let seeds = if planner == "astar" { 1 } else { o.seeds };
                for seed in 1..=seeds {
                    let t = plan_once(pool, planner, &overrides, &grid, s.start, s.goal, seed)?;
                    n += 1;
                    times.push(t.time_s);
                    match &t.outcome {
                        Ok(p) => {
                            // The MovingAI grids have unit cells, so length_m is in cells.
                            let gap = 100.0 * (p.length_m - s.optimal_length) / s.optimal_length;
                            gaps.push(gap);
                            reached += 1;
                            if p.turns <= a_turns {
                                turns_ok += 1;
                            }
                            println!(
                                "| {map} | {} | {:.2} | {planner} | {seed} | yes | {:.2} | {gap:.2} | {} ({a_turns}) | {}/{} | {:.3} |",
                                s.bucket,
                                s.optimal_length,
                                p.length_m,
                                p.turns,
                                t.ants_failed,
                                t.ants_total,
                                t.time_s
                            );
                        }
                        Err(e) => {
                            gaps.push(f64::INFINITY);
                            println!(
                                "| {map} | {} | {:.2} | {planner} | {seed} | no: {e} | | | | | {:.3} |",
                                s.bucket, s.optimal_length, t.time_s
                            );
                        }
                    }
                }
            }
            summary.push((
                map,
                planner.clone(),
                reached,
                n,
                median(gaps),
                median(times),
                turns_ok,
            ));
        }
    }
    println!(
        "\n| map | planner | reached | median gap to optimum % | median time s | turns <= A*'s |"
    );
    println!("|---|---|---:|---:|---:|---:|");
    for (map, planner, reached, n, gap, time, turns_ok) in summary {
        println!("| {map} | {planner} | {reached}/{n} | {gap:.2} | {time:.3} | {turns_ok}/{n} |");
    }
    Ok(())
}
