//! `antnav drive`: drive the simulated robot with a constant command or a command script and
//! print the trajectory (sampled at 10 Hz in the JSON and `--csv`), contacts and the energy drawn.
//!
//! A script (`--script FILE`) has one `t,v,omega` line per command change (s, m/s, rad/s;
//! commas or spaces between the numbers, as `--cmd`; `#` starts a comment); each command holds
//! from its time until the next line's, the robot stands still before the first.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use antnav_sim::{
    DriveCommand, EnergyScope, Sim, SimConfig, SimObserver, SimStep, TrajectorySummary,
};
use antnav_world::World;
use anyhow::{Context, Result, bail};
use nalgebra::{Isometry2, Vector2};
use serde_json::json;

use crate::args::parse_numbers;

/// Output format.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Format {
    /// Human-readable text.
    Text,
    /// JSON on stdout.
    Json,
}

/// Flags of `antnav drive`.
#[derive(Debug, clap::Args)]
pub struct DriveArgs {
    /// World: a `.toml` world file (see worlds/), a ROS map_server `.yaml` (occupied and unknown
    /// cells become obstacles), or a grid map (`.map`, 0/1 matrix: blocks of `--cell-size-m`).
    #[arg(long)]
    world: PathBuf,
    /// Side of one cell of a grid map (`.map`, 0/1 matrix) given as `--world`, m; ROS maps use
    /// their resolution. Default: 1 m, as `antnav plan` reads such maps.
    #[arg(long, default_value_t = crate::maps::UNIT_CELL_M)]
    cell_size_m: f64,
    /// The robot: `--robot FILE.urdf`, `--motors PRESET|FILE`.
    #[command(flatten)]
    robot: crate::robot::RobotArgs,
    /// Constant command `V,OMEGA`: forward speed m/s, yaw rate rad/s. Beyond what the motors
    /// reach the robot drives at its limit, with a warning.
    #[arg(
        long,
        allow_hyphen_values = true,
        conflicts_with = "script",
        required_unless_present = "script"
    )]
    cmd: Option<String>,
    /// Command script: lines `t,v,omega` (s, m/s, rad/s; commas or spaces).
    #[arg(long)]
    script: Option<PathBuf>,
    /// Simulated duration, s (at most one simulated day, 86400 s).
    #[arg(long = "for", value_name = "SECONDS", allow_hyphen_values = true)]
    for_s: String,
    /// Start pose `X,Y[,YAW]`: world frame, m; YAW with its unit (`90deg`, `1.57rad`), default
    /// 0 (heading +x). Default pose: the centre of the world's bounds, heading +x.
    #[arg(long, allow_hyphen_values = true)]
    start: Option<String>,
    /// Also write the sampled trajectory (10 Hz) as CSV to this file.
    #[arg(long, value_name = "FILE.csv")]
    csv: Option<PathBuf>,
    /// Draw the world and the trajectory to this SVG file.
    #[arg(long, value_name = "FILE.svg")]
    svg: Option<PathBuf>,
    /// Physics rate, Hz.
    #[arg(long, default_value_t = 200.0)]
    physics_hz: f64,
    /// Output format.
    #[arg(long, value_enum, default_value = "text")]
    format: Format,
    /// Which energy parts `energy_scored_j` adds up: `motion` (the servos above standby, what the
    /// path changes; default), `servos` (motion + standby) or `robot` (+ the other electronics).
    #[arg(long, default_value = "motion")]
    energy_scope: EnergyScope,
}

/// The longest `--for`, s: one simulated day (about 25 s of computing at the simulator's speed
/// in the office); a longer one is far more likely a typo (`1e12` for `12`) than a wish.
const MAX_DURATION_S: f64 = 86_400.0;

/// Parses `--for`: a positive, finite number of seconds up to [`MAX_DURATION_S`].
fn parse_duration(text: &str) -> Result<f64> {
    match text.trim().parse::<f64>() {
        Ok(v) if v.is_finite() && v > MAX_DURATION_S => bail!(
            "--for `{text}`: {v} s is more than one simulated day ({MAX_DURATION_S} s); drive in shorter pieces"
        ),
        Ok(v) if v.is_finite() && v > 0.0 => Ok(v),
        Ok(v) => {
            bail!("--for `{text}`: the duration must be a positive number of seconds, got {v}")
        }
        Err(_) => bail!("--for `{text}`: not a number of seconds"),
    }
}

/// One script line: from `t_s` on, drive `(v_m_s, omega_rad_s)`.
#[derive(Debug, Clone, Copy, PartialEq)]
struct ScriptLine {
    t_s: f64,
    v_m_s: f64,
    omega_rad_s: f64,
}

/// Parses a command script; `name` labels errors as `name:line`.
fn parse_script(text: &str, name: &str) -> Result<Vec<ScriptLine>> {
    let mut lines: Vec<ScriptLine> = Vec::new();
    for (index, raw) in text.lines().enumerate() {
        let line_no = index + 1;
        let content = raw.split('#').next().unwrap_or("").trim();
        if content.is_empty() {
            continue;
        }
        let fields: Vec<&str> = content
            .split(|c: char| c == ',' || c.is_whitespace())
            .filter(|f| !f.is_empty())
            .collect();
        let [t, v, omega] = fields[..] else {
            bail!("{name}:{line_no}: expected `t,v,omega` (s, m/s, rad/s), found `{content}`");
        };
        let number = |field: &str, what: &str| -> Result<f64> {
            field
                .parse::<f64>()
                .ok()
                .filter(|x| x.is_finite())
                .with_context(|| {
                    format!("{name}:{line_no}: {what} `{field}` is not a finite number")
                })
        };
        let parsed = ScriptLine {
            t_s: number(t, "t")?,
            v_m_s: number(v, "v")?,
            omega_rad_s: number(omega, "omega")?,
        };
        if parsed.t_s < 0.0 {
            bail!("{name}:{line_no}: t = {} s is negative", parsed.t_s);
        }
        if let Some(previous) = lines.last()
            && parsed.t_s <= previous.t_s
        {
            bail!(
                "{name}:{line_no}: t = {} s does not come after the previous line's {} s",
                parsed.t_s,
                previous.t_s
            );
        }
        lines.push(parsed);
    }
    if lines.is_empty() {
        bail!("{name}: the script has no command lines");
    }
    Ok(lines)
}

/// The script's command at time `t_s`.
fn script_command(lines: &[ScriptLine], t_s: f64) -> DriveCommand {
    // A tiny tolerance so a line at t = 0.3 applies to the step that starts at 0.3 s even when
    // steps × dt rounds just below it.
    match lines.iter().rev().find(|l| l.t_s <= t_s + 1e-9) {
        Some(l) => DriveCommand::Unicycle {
            v_m_s: l.v_m_s,
            omega_rad_s: l.omega_rad_s,
        },
        None => DriveCommand::STOP,
    }
}

/// The trajectory's sampling interval, s.
const SAMPLE_S: f64 = 0.1;

/// One trajectory sample: the step at or after each multiple of [`SAMPLE_S`], and the last.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
struct Sample {
    t_s: f64,
    x_m: f64,
    y_m: f64,
    yaw_rad: f64,
    v_m_s: f64,
    omega_rad_s: f64,
    power_w: f64,
    energy_j: f64,
    contact: bool,
}

impl Sample {
    fn of(step: &SimStep) -> Self {
        Self {
            t_s: step.time_s,
            x_m: step.world_from_robot.translation.x,
            y_m: step.world_from_robot.translation.y,
            yaw_rad: step.world_from_robot.rotation.angle(),
            v_m_s: step.twist.forward_m_s,
            omega_rad_s: step.twist.yaw_rate_rad_s,
            power_w: step.power_w,
            energy_j: step.energy_j,
            contact: !step.contacts.is_empty(),
        }
    }
}

/// Collects the summary, the first contact and the sampled trajectory.
struct Collector {
    summary: TrajectorySummary,
    first_contact_s: Option<f64>,
    samples: Vec<Sample>,
    next_sample_s: f64,
}

impl SimObserver for Collector {
    fn on_step(&mut self, step: &SimStep) {
        self.summary.on_step(step);
        if self.first_contact_s.is_none() && !step.contacts.is_empty() {
            self.first_contact_s = Some(step.time_s);
        }
        if step.time_s + 1e-9 >= self.next_sample_s {
            self.samples.push(Sample::of(step));
            self.next_sample_s += SAMPLE_S;
        }
    }
}

/// Everything the run reports.
struct Report {
    world: String,
    world_shapes: World,
    robot: String,
    warnings: Vec<String>,
    physics_hz: f64,
    energy_scope: EnergyScope,
    baseline: antnav_robot::Electronics,
    start: Isometry2<f64>,
    collector: Collector,
    last: Option<SimStep>,
}

/// The command at each step's start time, s.
type CommandFn = Box<dyn Fn(f64) -> DriveCommand>;

/// Runs `antnav drive`.
pub fn run(args: &DriveArgs) -> Result<ExitCode> {
    if let Some(csv) = &args.csv {
        crate::args::check_output("csv", csv, "csv", "")?;
    }
    if let Some(svg) = &args.svg {
        crate::args::check_output("svg", svg, "svg", "")?;
    }
    let report = simulate(args)?;
    for w in &report.warnings {
        eprintln!("warning: {w}");
    }
    if let Some(csv) = &args.csv {
        crate::args::write_whole(csv, &to_csv(&report.collector.samples)?)?;
    }
    if let Some(svg) = &args.svg {
        draw(svg, &report)?;
    }
    match args.format {
        Format::Json => outln!("{}", serde_json::to_string_pretty(&to_json(&report))?),
        Format::Text => print_text(&report)?,
    }
    Ok(ExitCode::SUCCESS)
}

fn simulate(args: &DriveArgs) -> Result<Report> {
    let duration_s = parse_duration(&args.for_s)?;
    if !(args.physics_hz.is_finite() && args.physics_hz >= 1.0) {
        bail!(
            "--physics-hz {}: must be a rate of at least 1 Hz",
            args.physics_hz
        );
    }
    let (command, commands): (CommandFn, Vec<(String, f64, f64)>) = match (&args.cmd, &args.script)
    {
        (Some(cmd), _) => {
            let spaced = cmd.split_whitespace().collect::<Vec<_>>().join(",");
            let [v_m_s, omega_rad_s] =
                parse_numbers::<2>("cmd", &spaced, "V,OMEGA in m/s and rad/s")?;
            (
                Box::new(move |_| DriveCommand::Unicycle { v_m_s, omega_rad_s }),
                vec![(format!("--cmd {cmd}"), v_m_s, omega_rad_s)],
            )
        }
        (None, Some(path)) => {
            let text = std::fs::read_to_string(path)
                .with_context(|| format!("cannot read script {}", path.display()))?;
            let name = path.display().to_string();
            let lines = parse_script(&text, &name)?;
            let listed = lines
                .iter()
                .map(|l| (format!("{name} at {} s", l.t_s), l.v_m_s, l.omega_rad_s))
                .collect();
            (Box::new(move |t| script_command(&lines, t)), listed)
        }
        (None, None) => bail!("give --cmd V,OMEGA or --script FILE"),
    };
    if !(args.cell_size_m.is_finite() && args.cell_size_m > 0.0) {
        bail!(
            "--cell-size-m {}: must be a positive number of metres",
            args.cell_size_m
        );
    }
    let world = crate::maps::load_world(&args.world, args.cell_size_m)?;
    let model = args.robot.load()?;
    let (v_max, w_max) = (
        model.max_linear_speed_m_s(),
        model.max_angular_speed_rad_s(),
    );
    let mut warnings = Vec::new();
    for (what, v, w) in &commands {
        // A wheel's speed is v ± ω·b/2; the motors cap it at v_max.
        let wheel = v.abs() + w.abs() * model.wheel_separation_m / 2.0;
        if wheel > v_max * (1.0 + 1e-9) {
            warnings.push(format!(
                "{what}: v = {v} m/s, omega = {w} rad/s asks a wheel for {wheel:.3} m/s, more than the motors reach ({v_max:.3} m/s at the wheel, so at most {v_max:.3} m/s straight or {w_max:.3} rad/s on the spot); the robot drives at its limit"
            ));
        }
    }
    let start = match &args.start {
        Some(text) => {
            let ([x, y], yaw) = crate::args::parse_pose("start", text)?;
            Isometry2::new(Vector2::new(x, y), yaw.unwrap_or(0.0))
        }
        None => Isometry2::new(
            (world.bounds.min_m.coords + world.bounds.max_m.coords) / 2.0,
            0.0,
        ),
    };
    let config = SimConfig {
        physics_hz: args.physics_hz,
        ..SimConfig::default()
    };
    let mut sim = Sim::new(&world, &model, start, config).map_err(|e| match e {
        antnav_sim::SimError::StartInCollision { .. } => {
            anyhow::anyhow!(
                "{e} (start at {}; choose another with --start X,Y[,YAW])",
                describe_pose(&start)
            )
        }
        other => anyhow::Error::new(other),
    })?;
    let mut collector = Collector {
        summary: TrajectorySummary::new(start),
        first_contact_s: None,
        samples: Vec::new(),
        next_sample_s: SAMPLE_S,
    };
    // In pieces of 60 simulated seconds, so long drives show progress.
    let pieces = (duration_s / 60.0).ceil().max(1.0) as u64;
    let progress = crate::progress::bar(pieces, "driving", duration_s > 3600.0);
    let steps_total = (duration_s * args.physics_hz).round() as u64;
    let mut done = 0u64;
    let mut last = None;
    for k in 1..=pieces {
        let until = ((k as f64 * 60.0).min(duration_s) * args.physics_hz).round() as u64;
        let n = until.min(steps_total).saturating_sub(done);
        if n == 0 {
            continue;
        }
        if let Some(step) = sim.run(n as f64 / args.physics_hz, &command, &mut collector) {
            last = Some(step);
        }
        done += n;
        progress.inc(1);
    }
    progress.finish_and_clear();
    if let Some(l) = &last
        && collector.samples.last().map(|s| s.t_s) != Some(l.time_s)
    {
        collector.samples.push(Sample::of(l));
    }
    Ok(Report {
        world: display_name(&args.world),
        world_shapes: world,
        robot: args
            .robot
            .robot
            .as_deref()
            .map_or_else(|| "TurtleBot3 Burger (built in)".into(), display_name),
        warnings,
        physics_hz: args.physics_hz,
        energy_scope: args.energy_scope,
        baseline: model.electronics.clone(),
        start,
        collector,
        last,
    })
}

fn display_name(path: &Path) -> String {
    path.display().to_string()
}

fn describe_pose(pose: &Isometry2<f64>) -> String {
    // Values that round to zero print as 0 (and `+ 0.0` clears the sign of -0.0), so a straight
    // drive does not end at "-0.0°".
    let or_zero = |v: f64| if v.abs() < 5e-4 { 0.0 } else { v };
    format!(
        "({:.3} m, {:.3} m, {:.1}°)",
        or_zero(pose.translation.x) + 0.0,
        or_zero(pose.translation.y) + 0.0,
        or_zero(pose.rotation.angle().to_degrees()) + 0.0
    )
}

/// An obstacle of the world by its shape and place, for contact reports.
fn describe_obstacle(world: &World, index: usize) -> String {
    use antnav_world::Shape;
    match world.obstacles.get(index) {
        Some(Shape::Rectangle {
            centre_m,
            half_extents_m,
            yaw_rad,
        }) => {
            let turned = if *yaw_rad == 0.0 {
                String::new()
            } else {
                format!(" turned {:.0}°", yaw_rad.to_degrees())
            };
            format!(
                "rectangle {:.2} x {:.2} m at ({:.2}, {:.2}) m{turned}",
                2.0 * half_extents_m.x,
                2.0 * half_extents_m.y,
                centre_m.x,
                centre_m.y
            )
        }
        Some(Shape::Circle { centre_m, radius_m }) => format!(
            "circle r {radius_m:.2} m at ({:.2}, {:.2}) m",
            centre_m.x, centre_m.y
        ),
        Some(Shape::Polygon { vertices_m }) => {
            let n = vertices_m.len().max(1) as f64;
            let (sx, sy) = vertices_m
                .iter()
                .fold((0.0, 0.0), |(a, b), p| (a + p.x, b + p.y));
            format!(
                "polygon of {} vertices around ({:.2}, {:.2}) m",
                vertices_m.len(),
                sx / n,
                sy / n
            )
        }
        None => format!("obstacle {index}"),
    }
}

/// The sampled trajectory as CSV, one header line then one line per sample.
fn to_csv(samples: &[Sample]) -> Result<Vec<u8>> {
    let mut w = csv::Writer::from_writer(Vec::new());
    for s in samples {
        w.serialize(s).context("writing the trajectory CSV")?;
    }
    w.into_inner().context("writing the trajectory CSV")
}

/// Draws the world (its true shapes) and the trajectory into `svg`.
fn draw(svg: &Path, report: &Report) -> Result<()> {
    use antnav_scenario::plots::{Line, MapPlot, colour, map_plot};
    let grid = report.world_shapes.rasterise()?;
    let points: Vec<(f64, f64)> =
        std::iter::once((report.start.translation.x, report.start.translation.y))
            .chain(report.collector.samples.iter().map(|s| (s.x_m, s.y_m)))
            .collect();
    let end = *points.last().unwrap_or(&points[0]);
    let s = &report.collector.summary;
    let title = format!(
        "{}: driven {:.2} m in {:.1} s",
        report.world, s.distance_m, s.duration_s
    );
    map_plot(
        svg,
        &MapPlot {
            title: &title,
            grid: &grid,
            world: Some(&report.world_shapes),
            inflated: None,
            lines: &[Line::new(
                format!("trajectory ({} contact steps)", s.contact_steps),
                colour(1),
                points.clone(),
                2,
            )],
            endpoints: &[(points[0], end)],
            endpoint_labels: ["start", "end"],
        },
    )
    .with_context(|| format!("drawing {}", svg.display()))
}

fn to_json(report: &Report) -> serde_json::Value {
    let s = &report.collector.summary;
    let end = s.end.unwrap_or(report.start);
    let last = report.last.as_ref();
    json!({
        "world": report.world,
        "robot": report.robot,
        "physics_hz": report.physics_hz,
        "steps": s.steps,
        "duration_s": s.duration_s,
        "start": {"x_m": report.start.translation.x, "y_m": report.start.translation.y, "yaw_rad": report.start.rotation.angle()},
        "end": {"x_m": end.translation.x, "y_m": end.translation.y, "yaw_rad": end.rotation.angle()},
        "distance_m": s.distance_m,
        "turned_rad": s.turned_rad,
        "mean_speed_m_s": s.mean_speed_m_s(),
        "max_speed_m_s": s.max_speed_m_s,
        "final_speed_m_s": last.map_or(0.0, |l| l.twist.forward_m_s),
        "final_yaw_rate_rad_s": last.map_or(0.0, |l| l.twist.yaw_rate_rad_s),
        "contact_steps": s.contact_steps,
        "first_contact_s": report.collector.first_contact_s,
        "obstacles_touched": s.obstacles_touched.iter().map(|&i| json!({
            "index": i,
            "shape": describe_obstacle(&report.world_shapes, i),
        })).collect::<Vec<_>>(),
        "trajectory_sample_s": SAMPLE_S,
        "trajectory": report.collector.samples,
        "in_contact_at_end": last.is_some_and(|l| !l.contacts.is_empty()),
        "energy_j": s.energy_j,
        "mean_power_w": s.mean_power_w(),
        "max_power_w": s.max_power_w,
        "energy_motion_j": s.energy_motion_j,
        "energy_standby_j": s.energy_standby_j,
        "energy_baseline_j": s.energy_baseline_j,
        "energy_scope": report.energy_scope.name(),
        "energy_scored_j": s.energy_in_j(report.energy_scope),
        "peak_power_w": s.peak_power_w,
        "peak_power_window_s": s.peak_power_window_s,
        "peak_winding_current_a": s.peak_winding_current_a,
        "baseline_parts": report.baseline.parts.iter().map(|p| json!({
            "name": p.name,
            "power_w": p.power_w,
            "source": p.source,
        })).collect::<Vec<_>>(),
    })
}

fn print_text(report: &Report) -> anyhow::Result<()> {
    let s = &report.collector.summary;
    let end = s.end.unwrap_or(report.start);
    outln!(
        "world {}  robot {}  physics {} Hz  {} steps, {:.3} s",
        report.world,
        report.robot,
        report.physics_hz,
        s.steps,
        s.duration_s
    );
    outln!("start {}", describe_pose(&report.start));
    outln!("end   {}", describe_pose(&end));
    outln!(
        "distance {:.3} m  turned {:.1}°  mean speed {:.4} m/s  max speed {:.4} m/s",
        s.distance_m,
        s.turned_rad.to_degrees(),
        s.mean_speed_m_s(),
        s.max_speed_m_s
    );
    match report.collector.first_contact_s {
        None => outln!("contacts none"),
        Some(t) => {
            outln!(
                "contacts {} steps ({:.2} s), first at {t:.3} s{}, with:",
                s.contact_steps,
                s.contact_steps as f64 / report.physics_hz,
                if report.last.as_ref().is_some_and(|l| !l.contacts.is_empty()) {
                    ", touching at the end"
                } else {
                    ""
                }
            );
            for &i in &s.obstacles_touched {
                outln!("  {}", describe_obstacle(&report.world_shapes, i));
            }
        }
    }
    outln!(
        "energy {:.3} J  mean power {:.3} W  max power {:.3} W (one step)",
        s.energy_j,
        s.mean_power_w(),
        s.max_power_w
    );
    outln!(
        "energy parts: motion {:.3} J  standby {:.3} J  baseline {:.3} J; scored ({}) {:.3} J",
        s.energy_motion_j,
        s.energy_standby_j,
        s.energy_baseline_j,
        report.energy_scope.name(),
        s.energy_in_j(report.energy_scope)
    );
    outln!(
        "peak power {:.3} W over {:.0} ms  peak winding current {:.3} A",
        s.peak_power_w,
        s.peak_power_window_s * 1000.0,
        s.peak_winding_current_a
    );
    outln!(
        "trajectory: {} samples every {SAMPLE_S} s in --format json and --csv FILE",
        report.collector.samples.len()
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn commands_and_durations_parse_or_say_why_not() {
        assert_eq!(
            parse_numbers::<2>("cmd", "0.2, -1.5", "V,OMEGA").ok(),
            Some([0.2, -1.5])
        );
        let err = parse_numbers::<2>("cmd", "0.2", "V,OMEGA in m/s and rad/s")
            .err()
            .map(|e| e.to_string());
        assert_eq!(
            err.as_deref(),
            Some("--cmd `0.2`: expected V,OMEGA in m/s and rad/s")
        );
        let err = parse_numbers::<2>("cmd", "fast,0", "V,OMEGA")
            .err()
            .map(|e| format!("{e:#}"));
        assert_eq!(
            err.as_deref(),
            Some("--cmd `fast,0`: `fast` is not a finite number (expected V,OMEGA)")
        );
        assert!(parse_numbers::<2>("cmd", "inf,0", "V,OMEGA").is_err());
        assert_eq!(parse_duration("5").ok(), Some(5.0));
        let err = parse_duration("-1").err().map(|e| e.to_string());
        assert_eq!(
            err.as_deref(),
            Some("--for `-1`: the duration must be a positive number of seconds, got -1")
        );
        let err = parse_duration("1e12").err().map(|e| e.to_string());
        assert_eq!(
            err.as_deref(),
            Some(
                "--for `1e12`: 1000000000000 s is more than one simulated day (86400 s); drive in shorter pieces"
            )
        );
        assert_eq!(parse_duration("86400").ok(), Some(86400.0));
        assert!(
            parse_duration("0").is_err()
                && parse_duration("soon").is_err()
                && parse_duration("NaN").is_err()
        );
    }

    #[test]
    fn scripts_parse_with_file_and_line_in_errors() {
        let lines =
            parse_script("# route\n0 0.2 0\n\n2.5, 0, 1.0  # spin\n", "r.txt").unwrap_or_default();
        assert_eq!(lines.len(), 2);
        assert_eq!(
            script_command(&lines, 1.0),
            DriveCommand::Unicycle {
                v_m_s: 0.2,
                omega_rad_s: 0.0
            }
        );
        assert_eq!(
            script_command(&lines, 2.5),
            DriveCommand::Unicycle {
                v_m_s: 0.0,
                omega_rad_s: 1.0
            }
        );
        let late = parse_script("1 0.2 0\n", "r.txt").unwrap_or_default();
        assert_eq!(script_command(&late, 0.5), DriveCommand::STOP);
        let err = |text: &str| {
            parse_script(text, "r.txt")
                .err()
                .map(|e| format!("{e:#}"))
                .unwrap_or_default()
        };
        assert_eq!(
            err("0 0.2\n"),
            "r.txt:1: expected `t,v,omega` (s, m/s, rad/s), found `0 0.2`"
        );
        assert_eq!(
            err("0 0.2 0\n1 x 0\n"),
            "r.txt:2: v `x` is not a finite number"
        );
        assert_eq!(
            err("1 0 0\n1 0 0\n"),
            "r.txt:2: t = 1 s does not come after the previous line's 1 s"
        );
        assert_eq!(err("-1 0 0\n"), "r.txt:1: t = -1 s is negative");
        assert_eq!(err("# nothing\n"), "r.txt: the script has no command lines");
    }

    fn repo(relative: &str) -> PathBuf {
        PathBuf::from(env!("CARGO_MANIFEST_DIR"))
            .join("../..")
            .join(relative)
    }

    fn args(
        world: &str,
        cmd: Option<&str>,
        script: Option<PathBuf>,
        for_s: &str,
        start: Option<&str>,
    ) -> DriveArgs {
        DriveArgs {
            world: repo(world),
            cell_size_m: 1.0,
            csv: None,
            svg: None,
            robot: crate::robot::RobotArgs::default(),
            cmd: cmd.map(str::to_owned),
            script,
            for_s: for_s.to_owned(),
            start: start.map(str::to_owned),
            physics_hz: 200.0,
            format: Format::Json,
            energy_scope: EnergyScope::Motion,
        }
    }

    /// Along the office corridor at 0.2 m/s for 2 s: the motor-limited 0.1966 m/s, no contact.
    #[test]
    fn drives_the_office_corridor() {
        let report = simulate(&args(
            "worlds/office_10x8.toml",
            Some("0.2,0"),
            None,
            "2",
            Some("0.6,4.25,0deg"),
        ));
        let report = report.unwrap_or_else(|e| panic!("{e:#}"));
        let json = to_json(&report);
        assert_eq!(json["steps"], 400);
        let end_x = json["end"]["x_m"].as_f64().unwrap_or(f64::NAN);
        assert!(end_x > 0.6 + 0.37 && end_x < 0.6 + 0.40, "{json}");
        assert!(
            (json["final_speed_m_s"].as_f64().unwrap_or(0.0) - 0.1966).abs() < 5e-4,
            "{json}"
        );
        assert_eq!(json["contact_steps"], 0);
        assert!(json["energy_j"].as_f64().unwrap_or(0.0) > 2.0 * 1.1544);
        // The parts: standby 2 servos x 11.1 V x 0.052 A for 2 s; baseline the sidecar's
        // 2.0 + 1.2 + 0.5 W for 2 s; motion the rest of the servos' energy.
        let part = |key: &str| json[key].as_f64().unwrap_or(f64::NAN);
        assert!(
            (part("energy_standby_j") - 2.0 * 11.1 * 0.052 * 2.0).abs() < 1e-9,
            "{json}"
        );
        assert!(
            (part("energy_baseline_j") - 3.7 * 2.0).abs() < 1e-9,
            "{json}"
        );
        assert!(
            (part("energy_motion_j") + part("energy_standby_j") - part("energy_j")).abs() < 1e-9,
            "{json}"
        );
        assert!(part("energy_motion_j") > 0.0, "{json}");
        assert_eq!(json["energy_scope"], "motion");
        assert_eq!(part("energy_scored_j"), part("energy_motion_j"));
        assert_eq!(part("peak_power_window_s"), 0.010);
        assert_eq!(json["baseline_parts"].as_array().map(Vec::len), Some(3));
        // The robot scope adds every part.
        let mut whole = args(
            "worlds/office_10x8.toml",
            Some("0.2,0"),
            None,
            "2",
            Some("0.6,4.25,0deg"),
        );
        whole.energy_scope = EnergyScope::Robot;
        let whole = to_json(&simulate(&whole).unwrap_or_else(|e| panic!("{e:#}")));
        assert_eq!(whole["energy_scope"], "robot");
        let sum = part("energy_motion_j") + part("energy_standby_j") + part("energy_baseline_j");
        assert!(
            (whole["energy_scored_j"].as_f64().unwrap_or(f64::NAN) - sum).abs() < 1e-9,
            "{whole}"
        );
    }

    #[test]
    fn bad_inputs_are_clear_errors() {
        let err = |a: DriveArgs| {
            simulate(&a)
                .err()
                .map(|e| format!("{e:#}"))
                .unwrap_or_default()
        };
        let office = "worlds/office_10x8.toml";
        assert!(
            err(args("worlds/absent.toml", Some("0.2,0"), None, "1", None)).contains("absent.toml")
        );
        let mut no_robot = args(office, Some("0.2,0"), None, "1", None);
        no_robot.robot.robot = Some(repo("robots/absent.urdf"));
        assert!(err(no_robot).contains("absent.urdf"));
        assert!(err(args(office, Some("0.2"), None, "1", None)).starts_with("--cmd `0.2`"));
        assert!(err(args(office, Some("0.2,0"), None, "-3", None)).starts_with("--for `-3`"));
        let missing_script = args(office, None, Some(repo("scripts/absent.txt")), "1", None);
        assert!(err(missing_script).starts_with("cannot read script"));
        // (0, 0) is inside the office's corner walls.
        let msg = err(args(office, Some("0.2,0"), None, "1", Some("0,0")));
        assert!(
            msg.contains("overlaps obstacle") && msg.contains("--start"),
            "{msg}"
        );
    }
}
