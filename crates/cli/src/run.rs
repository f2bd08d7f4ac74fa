//! `antnav run`: plan on a world, post-process, drive the simulated robot along the path with
//! regulated pure pursuit, and report planned versus executed with measured energy and R.
//!
//! `--format json` prints the `RunResult` object (its keys are the stable machine interface);
//! text prints the same figures with units, for people. Exit codes: 0 reached, 1 not reached
//! (collision, timeout, stall) or no path, 2 bad input, 130 interrupted by Ctrl-C (recordings
//! are finished, the result covers what was driven).

use std::path::PathBuf;
use std::process::ExitCode;

use antnav_grid::DiagonalRule;
use antnav_postprocess::PostProcess;
use antnav_scenario::{EnergyScope, NoopRunObserver, Outcome, PairsFile, RunOutput, RunSpec};
use anyhow::{Context, Result, bail};

use crate::maps::load_world;

/// Output format.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Format {
    /// Human-readable text.
    Text,
    /// The `RunResult` as JSON on stdout.
    Json,
}

/// Flags of `antnav run`.
#[derive(Debug, clap::Args)]
pub struct RunArgs {
    /// World: a `.toml` world file, a ROS map `.yaml`, or a grid map (`.map`, 0/1 matrix `.txt`)
    /// built into blocks of `--cell-size-m`. Optional with `--pairs` when the pairs file names
    /// its world.
    #[arg(long)]
    world: Option<PathBuf>,
    /// Side of one cell of a grid map (`.map`, 0/1 matrix) given as `--world`, m; ROS maps use
    /// their resolution. Default: 1 m, as `antnav plan` reads such maps.
    #[arg(long, default_value_t = crate::maps::UNIT_CELL_M)]
    cell_size_m: f64,
    /// The robot: `--robot FILE.urdf`, `--motors PRESET|FILE`.
    #[command(flatten)]
    robot: crate::robot::RobotArgs,
    /// Start pose `X,Y[,YAW]`: world frame, m; YAW with its unit, `90deg` or `1.57rad`.
    /// Without YAW the robot starts facing its path.
    #[arg(long, allow_hyphen_values = true, required_unless_present = "pair")]
    start: Option<String>,
    /// Goal `X,Y[,YAW]`, as `--start`. Without YAW any final heading is accepted.
    #[arg(long, allow_hyphen_values = true, required_unless_present = "pair")]
    goal: Option<String>,
    /// Pairs file (see scenarios/pairs/); with `--pair` instead of `--start`/`--goal`.
    #[arg(long, requires = "pair")]
    pairs: Option<PathBuf>,
    /// Name of the pair in `--pairs` to drive.
    #[arg(long, requires = "pairs", conflicts_with_all = ["start", "goal"])]
    pair: Option<String>,
    /// Planners, comma-separated (see `antnav planners`): each plans and drives the same pair,
    /// and one table compares them.
    #[arg(long, value_delimiter = ',', default_value = "astar")]
    planner: Vec<String>,
    /// Seed of the planner.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Planner parameter override `KEY=VALUE` (or `PLANNER:KEY=VALUE` naming the planner).
    #[arg(long = "set", value_name = "[PLANNER:]KEY=VALUE")]
    set: Vec<String>,
    /// Tracker parameter `NAME=VALUE`, with Nav2 Regulated Pure Pursuit's names
    /// (`desired_linear_vel=0.15`, `xy_goal_tolerance=0.05`, ...).
    #[arg(long = "tracker", value_name = "NAME=VALUE")]
    tracker: Vec<String>,
    /// Post-processing of the planned path: off, shortcut or smooth.
    #[arg(long, default_value = "smooth")]
    smooth: PostProcess,
    /// Diagonal rule of the grid search: no-corner-cutting or corner-cutting.
    #[arg(long, default_value = "no-corner-cutting")]
    diagonal: DiagonalRule,
    /// Inflation radius, m. Default: the robot footprint's circumscribed radius plus half a
    /// cell diagonal (so the tracker's footprint check holds on every free cell).
    #[arg(long, allow_hyphen_values = true)]
    inflate_m: Option<f64>,
    /// Which power the energy E counts: motion (default), servos or robot.
    #[arg(long, default_value = "motion")]
    energy_basis: EnergyScope,
    /// Physics rate, Hz.
    #[arg(long, default_value_t = 200.0, allow_hyphen_values = true)]
    physics_hz: f64,
    /// Time limit, simulated s. Default: 60 s plus three times the path's calibrated time.
    #[arg(long, allow_hyphen_values = true)]
    timeout_s: Option<f64>,
    /// The run stalls after this long without progress, simulated s.
    #[arg(long, default_value_t = 10.0, allow_hyphen_values = true)]
    stall_s: f64,
    /// Output format.
    #[arg(long, value_enum, default_value = "text")]
    format: Format,
    #[command(flatten)]
    recording: crate::record::RecordArgs,
}

/// Runs `antnav run`.
pub fn run(args: &RunArgs) -> Result<ExitCode> {
    let (world_path, start, goal) = match (&args.pairs, &args.pair) {
        (Some(file), Some(name)) => {
            let pairs = PairsFile::from_file(file)?;
            let pair = pairs
                .pairs
                .iter()
                .find(|p| &p.name == name)
                .with_context(|| {
                    format!(
                        "--pair `{name}` is not in {} (it has: {})",
                        file.display(),
                        pairs
                            .pairs
                            .iter()
                            .map(|p| p.name.as_str())
                            .collect::<Vec<_>>()
                            .join(", ")
                    )
                })?;
            let world = args
                .world
                .clone()
                .or(pairs.world.clone())
                .with_context(|| format!("{} names no world: give --world", file.display()))?;
            (
                world,
                (pair.start_m, pair.start_yaw_rad),
                (pair.goal_m, pair.goal_yaw_rad),
            )
        }
        _ => {
            let world = args.world.clone().context("--world is required")?;
            let start =
                crate::args::parse_pose("start", args.start.as_deref().unwrap_or_default())?;
            let goal = crate::args::parse_pose("goal", args.goal.as_deref().unwrap_or_default())?;
            (world, start, goal)
        }
    };
    let world = load_world(&world_path, args.cell_size_m)?;
    let robot = args.robot.load()?;
    if let Some(r) = args.inflate_m
        && let Some(w) = crate::plan::thin_inflation_warning(&world_path, r, &robot)
    {
        eprintln!("warning: {w}");
    }
    let robot_radius_m = robot.footprint.circumscribed_radius_m;
    let split = crate::overrides::split(&args.planner, &args.set)?;
    for note in &split.notes {
        eprintln!("note: {note}");
    }
    if args.recording.any() && args.planner.len() != 1 {
        bail!("--record and --rerun record one run: give one --planner");
    }
    let mut spec = RunSpec::new(world, robot, start.0, goal.0, &args.planner[0]);
    spec.start_yaw_rad = start.1;
    spec.goal_yaw_rad = goal.1;
    spec.seed = args.seed;
    for item in &args.tracker {
        let Some((k, v)) = item.split_once('=') else {
            bail!("--tracker `{item}`: expected NAME=VALUE");
        };
        // Checked here so the error names the flag; applied after the robot's limits are known.
        antnav_track::TrackerParams::default()
            .set(k.trim(), v.trim())
            .with_context(|| format!("--tracker `{item}`"))?;
        spec.tracker_overrides
            .push((k.trim().to_string(), v.trim().to_string()));
    }
    spec.post = args.smooth;
    spec.diagonal = args.diagonal;
    spec.inflation_radius_m = args.inflate_m;
    spec.energy_basis = args.energy_basis;
    spec.sim.physics_hz = args.physics_hz;
    spec.timeout_s = args.timeout_s;
    spec.stall_time_s = args.stall_s;
    // Ctrl-C stops the run at the next control tick (or between colony iterations); the run
    // then ends as `cancelled` and its recordings are finished and renamed as usual.
    let cancel = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
    let flag = cancel.clone();
    ctrlc::set_handler(move || flag.store(true, std::sync::atomic::Ordering::Relaxed))
        .context("installing the Ctrl-C handler")?;
    spec.cancel = Some(cancel);
    // Recorders are created before the run, so a bad output path fails before anything runs.
    let files = crate::maps::input_files(&world_path)?;
    let recorder = if args.recording.any() {
        args.recording
            .open(&crate::record::meta(Some(args.seed), &files, &args.robot)?)?
    } else {
        None
    };
    let mut runs: Vec<(RunSpec, RunOutput)> = Vec::new();
    let mut recorder = recorder;
    for (name, overrides) in args.planner.iter().zip(&split.per_planner) {
        if spec
            .cancel
            .as_ref()
            .is_some_and(|c| c.load(std::sync::atomic::Ordering::Relaxed))
        {
            break;
        }
        let mut one = spec.clone();
        one.planner = name.clone();
        one.overrides = overrides.clone();
        let spinner =
            crate::progress::spinner(&format!("{name}: planning, then driving in the simulator"));
        let output = match recorder.take() {
            None => antnav_scenario::run(&one, &mut NoopRunObserver),
            Some(recorder) => {
                let mut observer = antnav_scenario::RecordingObserver::new(
                    recorder,
                    &one.robot,
                    args.recording.pheromone_every > 0,
                );
                let output = antnav_scenario::run(&one, &mut observer);
                // A run that could not start leaves no recording: the unfinished recorder
                // removes its temporary file when dropped.
                if output.is_ok() {
                    observer.finish().context("finishing the recording")?;
                    let b = &one.world.bounds;
                    args.recording
                        .write_layout([b.min_m.x, b.min_m.y], [b.max_m.x, b.max_m.y])?;
                }
                output
            }
        }
        .with_context(|| format!("antnav run on {}", world_path.display()));
        spinner.finish_and_clear();
        runs.push((one, output?));
    }
    match (args.format, runs.as_slice()) {
        (Format::Json, [(one, output)]) => {
            outln!(
                "{}",
                serde_json::to_string_pretty(&run_json(one, &world_path, output))?
            )
        }
        (Format::Json, _) => {
            let all: Vec<serde_json::Value> = runs
                .iter()
                .map(|(one, output)| run_json(one, &world_path, output))
                .collect();
            outln!("{}", serde_json::to_string_pretty(&all)?)
        }
        (Format::Text, [(one, output)]) => print_text(one, &world_path, output)?,
        (Format::Text, _) => print_table(&spec, &world_path, &runs)?,
    }
    for (_, output) in &runs {
        if matches!(output.result.outcome, Outcome::Stalled | Outcome::Collision)
            && output.inflation_radius_m < robot_radius_m
        {
            eprintln!(
                "note: obstacles were inflated by {:.3} m, less than the robot's radius {robot_radius_m:.3} m, so the plan runs closer to obstacles than the robot fits and the tracker's collision check (or the obstacle) stopped it; leave out --inflate-m to inflate by the robot",
                output.inflation_radius_m
            );
            break;
        }
    }
    let outcomes: Vec<Outcome> = runs.iter().map(|(_, o)| o.result.outcome).collect();
    Ok(
        if outcomes.contains(&Outcome::Cancelled) || runs.len() < args.planner.len() {
            // The shell's code for a process ended by SIGINT.
            ExitCode::from(130)
        } else if outcomes.iter().all(|o| *o == Outcome::Reached) {
            ExitCode::SUCCESS
        } else {
            ExitCode::from(1)
        },
    )
}

/// Physics steps between two executed samples of the JSON (200 Hz → 10 Hz).
const JSON_TRAJECTORY_EVERY: usize = 20;

/// The JSON of one run: the result's keys (as before, so scripts keep working), the query it
/// answered and the paths, planned and executed.
fn run_json(spec: &RunSpec, world_path: &std::path::Path, out: &RunOutput) -> serde_json::Value {
    let mut v = serde_json::to_value(&out.result).unwrap_or_default();
    let pose = |p: [f64; 2], yaw: Option<f64>| serde_json::json!({"x_m": p[0], "y_m": p[1], "yaw_rad": yaw});
    let last = out.trajectory.len().saturating_sub(1);
    let executed: Vec<[f64; 4]> = out
        .trajectory
        .iter()
        .enumerate()
        .filter(|(i, _)| i % JSON_TRAJECTORY_EVERY == 0 || *i == last)
        .map(|(_, s)| [s.time_s, s.x_m, s.y_m, s.yaw_rad])
        .collect();
    if let Some(map) = v.as_object_mut() {
        map.insert(
            "query".into(),
            serde_json::json!({
                "planner": spec.planner,
                "overrides": spec.overrides,
                "seed": spec.seed,
                "world": world_path.display().to_string(),
                "world_name": spec.world.name,
                "robot": spec.robot.name,
                "start": pose(spec.start_m, Some(out.start.rotation.angle())),
                "goal": pose(spec.goal_m, spec.goal_yaw_rad),
                "diagonal": spec.diagonal.to_string(),
                "post_processing": spec.post.to_string(),
                "inflation_radius_m": out.inflation_radius_m,
                "energy_basis": spec.energy_basis.to_string(),
                "frame": "world: x right, y up, m",
            }),
        );
        map.insert(
            "paths".into(),
            serde_json::json!({
                "planned_cells_world_m": out.planned_world_m,
                "tracked_world_m": out.tracked_world_m,
                "executed_t_x_y_yaw": executed,
                "executed_every_s": JSON_TRAJECTORY_EVERY as f64 / spec.sim.physics_hz,
            }),
        );
    }
    v
}

/// One table of several planners' runs on the same pair.
fn print_table(
    spec: &RunSpec,
    world_path: &std::path::Path,
    runs: &[(RunSpec, RunOutput)],
) -> anyhow::Result<()> {
    outln!(
        "world {} ({}), robot {}, seed {}, {}, post-processing {}, --energy-basis {}",
        world_path.display(),
        spec.world.name,
        spec.robot.name,
        spec.seed,
        spec.diagonal,
        spec.post,
        spec.energy_basis
    );
    outln!(
        "start ({:.3}, {:.3}) m  ->  goal ({:.3}, {:.3}) m",
        spec.start_m[0],
        spec.start_m[1],
        spec.goal_m[0],
        spec.goal_m[1]
    );
    outln!(
        "{:<16} {:<9} {:>8} {:>9} {:>6} {:>9} {:>6} {:>9} {:>8} {:>8} {:>9} {:>9}",
        "planner",
        "outcome",
        "plan_s",
        "raw_m",
        "raw_t",
        "planned_m",
        "turns",
        "driven_m",
        "xt_rms_m",
        "time_s",
        "E_J",
        "R_meas"
    );
    let f = |v: Option<f64>, d: usize| v.map_or_else(|| "-".to_string(), |x| format!("{x:.d$}"));
    for (one, out) in runs {
        let r = &out.result;
        let p = out.processed.as_ref();
        outln!(
            "{:<16} {:<9} {:>8.3} {:>9} {:>6} {:>9} {:>6} {:>9.3} {:>8} {:>8.2} {:>9.3} {:>9}",
            one.planner,
            r.outcome.name(),
            r.planning_time_s,
            f(p.map(|p| p.before.length_m), 3),
            p.map_or("-".to_string(), |p| p.before.turns.to_string()),
            f(r.planned_length_m, 3),
            r.turns_planned.map_or("-".to_string(), |t| t.to_string()),
            r.executed_length_m,
            f(r.cross_track_rms_m, 4),
            r.travel_time_s,
            r.energy_j,
            f(r.r_measured, 4)
        );
    }
    outln!(
        "  plan_s: planning compute time; raw_m, raw_t: the planner's grid path (cell centres) and its turns;"
    );
    outln!(
        "  planned_m, turns: the post-processed path the tracker follows (exact start to goal); driven_m: executed"
    );
    outln!(
        "  xt_rms_m: cross-track RMS; time_s: travel; E_J: measured energy on the basis above; R_meas: Eq. 31, measured"
    );
    Ok(())
}

fn opt(v: Option<f64>, digits: usize, unit: &str) -> String {
    v.map_or_else(
        || "-".to_string(),
        |x| format!("{x:.digits$} {unit}").trim_end().to_string(),
    )
}

/// The text report.
fn print_text(spec: &RunSpec, world_path: &std::path::Path, out: &RunOutput) -> anyhow::Result<()> {
    let r = &out.result;
    let yaw = |y: Option<f64>| y.map_or("any".to_string(), |y| format!("{:.1}°", y.to_degrees()));
    outln!(
        "world {} ({}), robot {}, planner {} (seed {}, {}), post-processing {}",
        world_path.display(),
        spec.world.name,
        spec.robot.name,
        spec.planner,
        spec.seed,
        spec.diagonal,
        spec.post
    );
    outln!(
        "start ({:.3}, {:.3}) m heading {:.1}°  ->  goal ({:.3}, {:.3}) m heading {}",
        out.start.translation.x,
        out.start.translation.y,
        out.start.rotation.angle().to_degrees(),
        spec.goal_m[0],
        spec.goal_m[1],
        yaw(spec.goal_yaw_rad)
    );
    outln!(
        "inflation {:.3} m; tracker limits {:.4} m/s, {:.3} rad/s (what the motors reach)",
        out.inflation_radius_m,
        out.limits.max_linear_vel_mps,
        out.limits.max_angular_vel_radps
    );
    outln!("outcome          {} ({})", r.outcome, out.detail);
    let (Some(p), Some(planned_m)) = (&out.processed, r.planned_length_m) else {
        // Nothing was planned, so nothing was driven: no executed figures to show.
        outln!(
            "executed         nothing ({}); the footprint's clearance where the robot stands is {:.3} m",
            if r.outcome == Outcome::Cancelled {
                "cancelled while planning"
            } else {
                "no path"
            },
            r.min_clearance_m
        );
        outln!("compute          planning {:.4} s", r.planning_time_s);
        return Ok(());
    };
    // One planned length: the path the tracker follows, as in the JSON, the report and the
    // recording; the planner's grid path and the post-processed cell-centre path are named
    // as what they are.
    outln!(
        "planned          {planned_m:.3} m, {} turns, min clearance {:.3} m: the path the tracker follows ({}, from the exact start to the exact goal)",
        p.after.turns,
        p.after.min_clearance_m,
        p.mode
    );
    outln!(
        "                 planner's grid path {} cells, {:.3} m, {} turns; after {} between cell centres {:.3} m",
        out.planned_world_m.len(),
        p.before.length_m,
        p.before.turns,
        p.mode,
        p.after.length_m
    );
    outln!(
        "executed         {:.3} m, {} turns, min footprint clearance {:.3} m, {} contact steps",
        r.executed_length_m,
        r.turns_executed,
        r.min_clearance_m,
        r.contacts
    );
    outln!(
        "cross-track      mean {}, rms {}, max {}",
        opt(r.cross_track_mean_m, 4, "m"),
        opt(r.cross_track_rms_m, 4, "m"),
        opt(r.cross_track_max_m, 4, "m")
    );
    outln!(
        "time             travel {:.2} s, turning in place {:.2} s (|v| < {} m/s, |ω| > {} rad/s)",
        r.travel_time_s,
        r.rotation_time_s,
        spec.rotation.max_linear_mps,
        spec.rotation.min_angular_radps
    );
    // What E counts and what it leaves out, so no figure stands beside it unexplained.
    let parts = [
        ("servo motion", r.energy_motion_j, true),
        (
            "servo standby",
            r.energy_standby_j,
            spec.energy_basis != EnergyScope::Motion,
        ),
        (
            "other electronics",
            r.energy_baseline_j,
            spec.energy_basis == EnergyScope::Robot,
        ),
    ];
    let list = |inside: bool| {
        parts
            .iter()
            .filter(|p| p.2 == inside)
            .map(|p| format!("{} {:.3} J", p.0, p.1))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let left_out = list(false);
    outln!(
        "energy E         {:.3} J measured, --energy-basis {}: {} (translating {:.3} J, turning in place {:.3} J){}",
        r.energy_j,
        spec.energy_basis,
        list(true),
        r.energy_translate_j,
        r.energy_rotate_j,
        if left_out.is_empty() {
            String::new()
        } else {
            format!("; not in E: {left_out}")
        }
    );
    outln!(
        "                 analytic (Eq. 24-28, calibrated) {}",
        opt(r.e_analytic_j, 3, "J")
    );
    outln!(
        "objective R      analytic {}, measured {} (Eq. 31, weights h_L {}, h_S {}, h_E {}, h_T {})",
        opt(r.r_analytic, 4, ""),
        opt(r.r_measured, 4, ""),
        spec.weights.h_length,
        spec.weights.h_safety,
        spec.weights.h_energy,
        spec.weights.h_time
    );
    outln!(
        "compute          planning {:.4} s, post-processing {:.4} s, tracking + simulation {:.4} s ({:.0}x real time)",
        r.planning_time_s,
        out.stages.post_processing_s,
        r.sim_wall_time_s,
        if r.sim_wall_time_s > 0.0 {
            r.travel_time_s / r.sim_wall_time_s
        } else {
            0.0
        }
    );
    Ok(())
}
