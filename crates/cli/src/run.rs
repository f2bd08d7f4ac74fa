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
    /// Planner (see `antnav planners`).
    #[arg(long, default_value = "astar")]
    planner: String,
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
    let mut spec = RunSpec::new(world, robot, start.0, goal.0, &args.planner);
    spec.start_yaw_rad = start.1;
    spec.goal_yaw_rad = goal.1;
    spec.seed = args.seed;
    spec.overrides = crate::plan::overrides_for_one(&args.planner, &args.set)?;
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
    let spinner = crate::progress::spinner("planning, then driving in the simulator");
    let output = match recorder {
        None => antnav_scenario::run(&spec, &mut NoopRunObserver),
        Some(recorder) => {
            let mut observer = antnav_scenario::RecordingObserver::new(
                recorder,
                &spec.robot,
                args.recording.pheromone_every > 0,
            );
            let output = antnav_scenario::run(&spec, &mut observer);
            // A run that could not start leaves no recording: the unfinished recorder removes
            // its temporary file when dropped.
            if output.is_ok() {
                observer.finish().context("finishing the recording")?;
            }
            output
        }
    }
    .with_context(|| format!("antnav run on {}", world_path.display()));
    spinner.finish_and_clear();
    let output = output?;
    match args.format {
        Format::Json => outln!("{}", serde_json::to_string_pretty(&output.result)?),
        Format::Text => print_text(&spec, &world_path, &output)?,
    }
    if matches!(output.result.outcome, Outcome::Stalled | Outcome::Collision)
        && output.inflation_radius_m < robot_radius_m
    {
        eprintln!(
            "note: obstacles were inflated by {:.3} m, less than the robot's radius {robot_radius_m:.3} m, so the plan runs closer to obstacles than the robot fits and the tracker's collision check (or the obstacle) stopped it; leave out --inflate-m to inflate by the robot",
            output.inflation_radius_m
        );
    }
    Ok(match output.result.outcome {
        Outcome::Reached => ExitCode::SUCCESS,
        // The shell's code for a process ended by SIGINT.
        Outcome::Cancelled => ExitCode::from(130),
        _ => ExitCode::from(1),
    })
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
    outln!(
        "energy ({})  measured {:.3} J (translating {:.3} J, turning in place {:.3} J); motion {:.3} J, servo standby {:.3} J, other electronics {:.3} J",
        spec.energy_basis,
        r.energy_j,
        r.energy_translate_j,
        r.energy_rotate_j,
        r.energy_motion_j,
        r.energy_standby_j,
        r.energy_baseline_j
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
