//! Records a run in the office world to MCAP and Rerun files and reports their sizes and costs.
//!
//! The colony is the real IEACO planner (`antnav-aco`, through `antnav-planners`) on the rasterised, inflated office map;
//! the drive is a kinematic stand-in for the simulator (the real run loop lives elsewhere): the
//! robot follows the planned path at a cruise speed with physics-rate (200 Hz) samples whose
//! wheel speeds, torques, currents and powers vary smoothly, so the recorded numbers have the
//! entropy of real telemetry. The drive lasts `--drive-s` simulated seconds (60 by default),
//! looping along the path if it ends earlier.
//!
//! ```text
//! cargo run -p antnav-scenario --example record_office -- [OUT_DIR] [--iterations N] [--ants N]
//!     [--pheromone-every N] [--drive-s S] [--repeat N]
//! ```
//! With `--repeat N` the runs without a recorder and with MCAP are made N times each and the
//! smallest times are printed (the machine is shared; the minimum is the least disturbed).
//! Writes `office.mcap`, `office.rrd`, `office_plan.mcap` (the colony alone) and
//! `office_nopheromone.mcap` into OUT_DIR (default `target/record-example`).

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Instant;

use antnav_grid::{GridCoord, OccupancyGrid};
use antnav_planners::{IterationSnapshot, PlanObserver, PlanRequest};
use antnav_record::{
    Attachment, ColonyIteration, ContactSample, MapLayer, PathKind, RecordError, RecordMeta,
    RecordOptions, Recorder, RobotSample, RobotShape, WheelSample, mcap_recorder, noop_recorder,
};
use nalgebra::{Isometry2, Point2, Vector2};

const PHYSICS_HZ: f64 = 200.0;
const CONTROL_HZ: f64 = 20.0;
const CRUISE_MPS: f64 = 0.2;
const WHEEL_RADIUS_M: f64 = 0.033;
const WHEEL_SEPARATION_M: f64 = 0.16;
const ROBOT_RADIUS_M: f64 = 0.105;

struct Args {
    out_dir: PathBuf,
    iterations: usize,
    ants: usize,
    pheromone_every: usize,
    drive_s: f64,
    repeat: usize,
}

fn parse_args() -> Result<Args, String> {
    let mut args = Args {
        out_dir: PathBuf::from("target/record-example"),
        iterations: 100,
        ants: 50,
        pheromone_every: 5,
        drive_s: 60.0,
        repeat: 1,
    };
    let mut it = std::env::args().skip(1);
    while let Some(a) = it.next() {
        let mut value = |name: &str| it.next().ok_or_else(|| format!("{name} needs a value"));
        match a.as_str() {
            "--iterations" => args.iterations = parse(&value("--iterations")?)?,
            "--ants" => args.ants = parse(&value("--ants")?)?,
            "--pheromone-every" => args.pheromone_every = parse(&value("--pheromone-every")?)?,
            "--drive-s" => args.drive_s = parse(&value("--drive-s")?)?,
            "--repeat" => args.repeat = parse::<usize>(&value("--repeat")?)?.max(1),
            other if !other.starts_with("--") => args.out_dir = PathBuf::from(other),
            other => return Err(format!("unknown flag {other}")),
        }
    }
    Ok(args)
}

fn parse<T: std::str::FromStr>(s: &str) -> Result<T, String> {
    s.parse().map_err(|_| format!("bad number {s}"))
}

/// Forwards the colony's snapshots to a recorder, converting cells to world points.
struct Forward<'a> {
    rec: &'a mut dyn Recorder,
    grid: &'a OccupancyGrid,
    /// Whether the recorder wants the pheromone field at any iteration; if not, the colony is
    /// told so and spares building it (as a run without recording would).
    wants_any_pheromone: bool,
    error: Option<RecordError>,
}

fn to_world(grid: &OccupancyGrid, cells: &[GridCoord]) -> Vec<Point2<f64>> {
    cells
        .iter()
        .map(|c| {
            let [x, y] = grid.world_from_cell(*c);
            Point2::new(x, y)
        })
        .collect()
}

impl PlanObserver for Forward<'_> {
    fn wants_pheromone(&self, iteration: usize) -> bool {
        self.wants_any_pheromone && self.rec.wants_pheromone(iteration.saturating_sub(1))
    }

    fn on_iteration(&mut self, snapshot: &IterationSnapshot<'_>) {
        if self.error.is_some() {
            return;
        }
        let iteration = snapshot.stats.iteration.saturating_sub(1);
        let best = snapshot.best_path.map(|p| to_world(self.grid, p));
        let wants = self.rec.wants_pheromone(iteration);
        let it = ColonyIteration {
            iteration,
            best_length_m: snapshot.stats.best_so_far_length_m,
            iteration_best_length_m: snapshot.stats.best_length_m,
            mean_length_m: snapshot.stats.mean_length_m,
            best_path_world_m: best.as_deref(),
            pheromone_per_cell: snapshot.pheromone_per_cell.filter(|_| wants),
        };
        if let Err(e) = self.rec.colony_iteration(&it) {
            self.error = Some(e);
        }
    }
}

struct Planned {
    path_world_m: Vec<Point2<f64>>,
    length_m: f64,
    plan_s: f64,
}

fn plan(
    rec: &mut dyn Recorder,
    grid: &OccupancyGrid,
    start: GridCoord,
    goal: GridCoord,
    args: &Args,
) -> Result<Planned, Box<dyn std::error::Error>> {
    let overrides = vec![
        ("iterations".to_string(), args.iterations.to_string()),
        ("ants".to_string(), args.ants.to_string()),
    ];
    let planner = antnav_planners::make_planner("ieaco", &overrides)?;
    let wants_any_pheromone = (0..args.iterations).any(|k| rec.wants_pheromone(k));
    let mut forward = Forward {
        rec,
        grid,
        wants_any_pheromone,
        error: None,
    };
    let t0 = Instant::now();
    let outcome = planner.plan(&PlanRequest::new(grid, start, goal), 7, &mut forward)?;
    let plan_s = t0.elapsed().as_secs_f64();
    if let Some(e) = forward.error {
        return Err(e.into());
    }
    Ok(Planned {
        path_world_m: to_world(grid, &outcome.path),
        length_m: outcome.length_m,
        plan_s,
    })
}

/// Position and heading at arc length `s_m` along `path` (looping).
fn along(path: &[Point2<f64>], total_m: f64, s_m: f64) -> (Point2<f64>, f64) {
    let mut s = s_m % total_m.max(1e-9);
    for w in path.windows(2) {
        let d = w[1] - w[0];
        let len = d.norm();
        if s <= len && len > 0.0 {
            return (w[0] + d * (s / len), d.y.atan2(d.x));
        }
        s -= len;
    }
    (path[path.len() - 1], 0.0)
}

/// Drives the path kinematically for `drive_s` seconds, feeding `rec` at the physics rate.
fn drive(rec: &mut dyn Recorder, path: &[Point2<f64>], drive_s: f64) -> Result<usize, RecordError> {
    let total_m: f64 = path.windows(2).map(|w| (w[1] - w[0]).norm()).sum();
    let steps = (drive_s * PHYSICS_HZ).round() as usize;
    let per_command = (PHYSICS_HZ / CONTROL_HZ).round() as usize;
    let mut s_m = 0.0;
    let mut energy_j = 0.0;
    let mut last_yaw = along(path, total_m, 0.0).1;
    let mut executed = Vec::new();
    let odom_drift = Isometry2::new(Vector2::new(0.0, 0.0), 0.0);
    for step in 0..=steps {
        let t = step as f64 / PHYSICS_HZ;
        // A speed that breathes around the cruise speed, as a tracker's regulation would.
        let v = CRUISE_MPS * (0.85 + 0.15 * (0.7 * t).sin());
        s_m += v / PHYSICS_HZ;
        let (p, yaw) = along(path, total_m, s_m);
        let mut dyaw = yaw - last_yaw;
        dyaw = dyaw.sin().atan2(dyaw.cos());
        let omega = dyaw * PHYSICS_HZ;
        last_yaw = yaw;
        let pose = Isometry2::new(Vector2::new(p.x, p.y), yaw);
        let drift = Isometry2::new(Vector2::new(0.002 * t, -0.001 * t), 0.0005 * t);
        let odom = drift * odom_drift * pose;
        let wheel = |side: f64| {
            let speed = (v + side * omega * WHEEL_SEPARATION_M / 2.0) / WHEEL_RADIUS_M;
            let torque = 0.02 + 0.01 * (1.3 * t + side).sin();
            let current = 0.1 + torque * 2.5;
            let voltage = 11.1 - 0.05 * current;
            WheelSample {
                speed_radps: speed,
                torque_nm: torque,
                current_a: current,
                voltage_v: voltage,
                power_w: voltage * current,
            }
        };
        let wheels = [wheel(-1.0), wheel(1.0)];
        let power_w = wheels[0].power_w + wheels[1].power_w;
        energy_j += power_w / PHYSICS_HZ;
        if step % per_command == 0 {
            rec.cmd_vel(t, v, omega.clamp(-2.84, 2.84))?;
        }
        // A brush with a wall for a quarter second in the middle of the run.
        let contact = [ContactSample {
            point_world_m: Point2::new(p.x + 0.1, p.y),
            normal_world: Vector2::new(-1.0, 0.0),
            depth_m: 0.0005,
            obstacle: "wall".to_string(),
        }];
        let in_contact = (t - drive_s / 2.0).abs() < 0.125;
        rec.robot_sample(&RobotSample {
            time_s: t,
            world_from_robot: pose,
            odom_from_robot: odom,
            linear_mps: v,
            angular_radps: omega,
            wheels,
            power_w,
            energy_j,
            contacts: if in_contact { &contact } else { &[] },
        })?;
        if step % per_command == 0 {
            executed.push(p);
        }
    }
    rec.path(PathKind::Executed, drive_s, &executed)?;
    rec.metrics(
        drive_s,
        &serde_json::json!({"drive_s": drive_s, "energy_j": energy_j, "distance_m": s_m, "reached": true}),
    )?;
    Ok(steps + 1)
}

struct Report {
    plan_s: f64,
    drive_s: f64,
    finish_s: f64,
    length_m: f64,
    steps: usize,
    /// Wall time spent inside the recorder's methods (finish included).
    in_recorder_s: f64,
}

/// Forwards every call to `inner` and adds the wall time spent in it to `spent_ns`: the
/// recording's own cost, measured apart from the planner's and the loop's (which vary with
/// the load of a shared machine far more than the recording costs).
struct Timed {
    inner: Box<dyn Recorder>,
    spent_ns: Arc<AtomicU64>,
}

impl Timed {
    fn time<T>(&mut self, f: impl FnOnce(&mut dyn Recorder) -> T) -> T {
        let t0 = Instant::now();
        let r = f(self.inner.as_mut());
        self.spent_ns
            .fetch_add(t0.elapsed().as_nanos() as u64, Ordering::Relaxed);
        r
    }
}

impl Recorder for Timed {
    fn meta(&mut self, meta: &RecordMeta) -> Result<(), RecordError> {
        self.time(|r| r.meta(meta))
    }
    fn robot(&mut self, shape: &RobotShape) -> Result<(), RecordError> {
        self.time(|r| r.robot(shape))
    }
    fn map(&mut self, layer: MapLayer, grid: &OccupancyGrid) -> Result<(), RecordError> {
        self.time(|r| r.map(layer, grid))
    }
    fn start_goal(
        &mut self,
        start: Isometry2<f64>,
        goal: Isometry2<f64>,
    ) -> Result<(), RecordError> {
        self.time(|r| r.start_goal(start, goal))
    }
    fn colony_iteration(&mut self, it: &ColonyIteration<'_>) -> Result<(), RecordError> {
        self.time(|r| r.colony_iteration(it))
    }
    fn wants_pheromone(&self, iteration: usize) -> bool {
        self.inner.wants_pheromone(iteration)
    }
    fn path(
        &mut self,
        kind: PathKind,
        time_s: f64,
        points: &[Point2<f64>],
    ) -> Result<(), RecordError> {
        self.time(|r| r.path(kind, time_s, points))
    }
    fn cmd_vel(
        &mut self,
        time_s: f64,
        linear_mps: f64,
        angular_radps: f64,
    ) -> Result<(), RecordError> {
        self.time(|r| r.cmd_vel(time_s, linear_mps, angular_radps))
    }
    fn robot_sample(&mut self, s: &RobotSample<'_>) -> Result<(), RecordError> {
        self.time(|r| r.robot_sample(s))
    }
    fn metrics(&mut self, time_s: f64, metrics: &serde_json::Value) -> Result<(), RecordError> {
        self.time(|r| r.metrics(time_s, metrics))
    }
    fn finish(self: Box<Self>) -> Result<(), RecordError> {
        let t0 = Instant::now();
        let r = self.inner.finish();
        self.spent_ns
            .fetch_add(t0.elapsed().as_nanos() as u64, Ordering::Relaxed);
        r
    }
}

#[allow(clippy::too_many_arguments)]
fn run(
    inner: Box<dyn Recorder>,
    raw: &OccupancyGrid,
    inflated: &OccupancyGrid,
    start: (GridCoord, Isometry2<f64>),
    goal: (GridCoord, Isometry2<f64>),
    args: &Args,
    meta: &RecordMeta,
    with_drive: bool,
) -> Result<Report, Box<dyn std::error::Error>> {
    let spent_ns = Arc::new(AtomicU64::new(0));
    let mut rec: Box<dyn Recorder> = Box::new(Timed {
        inner,
        spent_ns: Arc::clone(&spent_ns),
    });
    rec.meta(meta)?;
    rec.robot(&RobotShape {
        footprint_robot_m: vec![
            Point2::new(-0.081, -0.0895),
            Point2::new(0.057, -0.0895),
            Point2::new(0.057, 0.0895),
            Point2::new(-0.081, 0.0895),
        ],
        wheel_separation_m: WHEEL_SEPARATION_M,
        wheel_radius_m: WHEEL_RADIUS_M,
    })?;
    rec.map(MapLayer::Raw, raw)?;
    rec.map(MapLayer::Inflated, inflated)?;
    rec.start_goal(start.1, goal.1)?;
    let planned = plan(rec.as_mut(), inflated, start.0, goal.0, args)?;
    let t0 = Instant::now();
    let mut steps = 0;
    if with_drive {
        rec.path(PathKind::Planned, 0.0, &planned.path_world_m)?;
        rec.path(PathKind::Smoothed, 0.0, &planned.path_world_m)?;
        steps = drive(rec.as_mut(), &planned.path_world_m, args.drive_s)?;
    }
    let drive_s = t0.elapsed().as_secs_f64();
    let t1 = Instant::now();
    rec.finish()?;
    Ok(Report {
        plan_s: planned.plan_s,
        drive_s,
        finish_s: t1.elapsed().as_secs_f64(),
        length_m: planned.length_m,
        steps,
        in_recorder_s: spent_ns.load(Ordering::Relaxed) as f64 * 1e-9,
    })
}

/// Everything a run needs but the recorder.
struct World<'a> {
    raw: &'a OccupancyGrid,
    inflated: &'a OccupancyGrid,
    start: (GridCoord, Isometry2<f64>),
    goal: (GridCoord, Isometry2<f64>),
    args: &'a Args,
    meta: &'a RecordMeta,
}

type MakeRecorder<'a> = dyn Fn(&Path) -> Result<Box<dyn Recorder>, RecordError> + 'a;

impl World<'_> {
    /// Runs `args.repeat` times with a fresh recorder each (writing `path`, if any) and keeps
    /// the smallest times.
    fn timed(
        &self,
        make: &MakeRecorder<'_>,
        path: Option<&Path>,
        with_drive: bool,
    ) -> Result<Report, Box<dyn std::error::Error>> {
        let dummy = PathBuf::new();
        let path = path.unwrap_or(&dummy);
        let mut best: Option<Report> = None;
        for _ in 0..self.args.repeat {
            let r = run(
                make(path)?,
                self.raw,
                self.inflated,
                self.start,
                self.goal,
                self.args,
                self.meta,
                with_drive,
            )?;
            best = Some(match best {
                None => r,
                Some(b) => Report {
                    plan_s: b.plan_s.min(r.plan_s),
                    drive_s: b.drive_s.min(r.drive_s),
                    finish_s: b.finish_s.min(r.finish_s),
                    in_recorder_s: b.in_recorder_s.min(r.in_recorder_s),
                    ..r
                },
            });
        }
        best.ok_or_else(|| "no run".into())
    }
}

fn size(path: &Path) -> u64 {
    std::fs::metadata(path).map(|m| m.len()).unwrap_or(0)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args = parse_args()?;
    std::fs::create_dir_all(&args.out_dir)?;
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let world_path = root.join("worlds/office_10x8.toml");
    let urdf_path = root.join("robots/turtlebot3_burger.urdf");
    let world = antnav_world::World::from_file(&world_path)?;
    let raw = world.rasterise()?;
    let inflated = world.planning_grid(ROBOT_RADIUS_M)?;
    let cell = |x: f64, y: f64| {
        inflated
            .cell_from_world(x, y)
            .ok_or("start/goal outside the map")
    };
    let start = (cell(1.5, 1.5)?, Isometry2::new(Vector2::new(1.5, 1.5), 0.0));
    let goal = (cell(8.5, 6.5)?, Isometry2::new(Vector2::new(8.5, 6.5), 0.0));
    let meta = RecordMeta {
        command_line: std::env::args().collect::<Vec<_>>().join(" "),
        antnav_version: env!("CARGO_PKG_VERSION").to_string(),
        seed: Some(7),
        attachments: vec![
            Attachment {
                name: "office_10x8.toml".to_string(),
                media_type: "application/toml".to_string(),
                data: std::fs::read(&world_path)?,
            },
            Attachment {
                name: "turtlebot3_burger.urdf".to_string(),
                media_type: "application/xml".to_string(),
                data: std::fs::read(&urdf_path)?,
            },
        ],
    };
    let options = RecordOptions {
        pheromone_every: args.pheromone_every,
        ..RecordOptions::default()
    };
    println!(
        "office {}x{} cells at {} m; IEACO {} iterations x {} ants; pheromone every {}; drive {} s at {} Hz",
        inflated.width(),
        inflated.height(),
        inflated.resolution_m(),
        args.iterations,
        args.ants,
        args.pheromone_every,
        args.drive_s,
        PHYSICS_HZ
    );

    let world = World {
        raw: &raw,
        inflated: &inflated,
        start,
        goal,
        args: &args,
        meta: &meta,
    };
    let none = world.timed(&|_| Ok(noop_recorder()), None, true)?;
    println!(
        "no recorder:             plan {:.3} s, drive loop {:.4} s ({} steps), path {:.2} m",
        none.plan_s, none.drive_s, none.steps, none.length_m
    );
    let mcap_path = args.out_dir.join("office.mcap");
    let full = world.timed(&|p| mcap_recorder(p, &options), Some(&mcap_path), true)?;
    println!(
        "MCAP:                    plan {:.3} s, drive loop {:.4} s, finish {:.4} s -> {} bytes",
        full.plan_s,
        full.drive_s,
        full.finish_s,
        size(&mcap_path)
    );
    let no_ph_options = RecordOptions {
        pheromone_every: 0,
        ..options.clone()
    };
    let no_ph_path = args.out_dir.join("office_nopheromone.mcap");
    let no_ph = world.timed(
        &|p| mcap_recorder(p, &no_ph_options),
        Some(&no_ph_path),
        true,
    )?;
    println!(
        "MCAP without pheromone:  plan {:.3} s, drive loop {:.4} s, finish {:.4} s -> {} bytes",
        no_ph.plan_s,
        no_ph.drive_s,
        no_ph.finish_s,
        size(&no_ph_path)
    );
    let plan_path = args.out_dir.join("office_plan.mcap");
    let plan_only = world.timed(&|p| mcap_recorder(p, &options), Some(&plan_path), false)?;
    let grids = if args.pheromone_every == 0 {
        0
    } else {
        args.iterations.div_ceil(args.pheromone_every)
    };
    let per_grid = (size(&mcap_path) as f64 - size(&no_ph_path) as f64) / grids.max(1) as f64;
    let per_step = (size(&mcap_path) as f64 - size(&plan_path) as f64) / full.steps.max(1) as f64;
    println!(
        "colony alone (plan --record): {} bytes, plan {:.3} s",
        size(&plan_path),
        plan_only.plan_s
    );
    println!(
        "size: {:.0} bytes per pheromone grid ({} grids of {} cells); {:.1} bytes per physics step ({:.0} bytes per simulated second)",
        per_grid,
        grids,
        inflated.len(),
        per_step,
        per_step * PHYSICS_HZ
    );
    let run_s = none.plan_s + none.drive_s;
    for (what, r) in [("MCAP", &full), ("MCAP without pheromone", &no_ph)] {
        println!(
            "time inside the {what} recorder: {:.4} s = {:.1} % of the run without recording ({:.3} s)",
            r.in_recorder_s,
            100.0 * r.in_recorder_s / run_s,
            run_s
        );
    }
    for (what, r) in [("MCAP", &full), ("MCAP without pheromone", &no_ph)] {
        let whole_none = none.plan_s + none.drive_s;
        let whole = r.plan_s + r.drive_s + r.finish_s;
        println!(
            "cost of {what}: whole run {:+.1} % ({:.3} s -> {:.3} s); plan {:+.1} %; drive loop {:+.4} s ({:.2} us per physics step)",
            100.0 * (whole / whole_none - 1.0),
            whole_none,
            whole,
            100.0 * (r.plan_s / none.plan_s - 1.0),
            r.drive_s - none.drive_s,
            1e6 * (r.drive_s - none.drive_s) / r.steps.max(1) as f64
        );
    }

    #[cfg(feature = "rerun")]
    {
        let rrd_path = args.out_dir.join("office.rrd");
        let rr = world.timed(
            &|p| antnav_record::rerun_recorder(p, &options),
            Some(&rrd_path),
            true,
        )?;
        println!(
            "Rerun:                   plan {:.3} s, drive loop {:.4} s, finish {:.4} s -> {} bytes; {:.4} s inside the recorder",
            rr.plan_s,
            rr.drive_s,
            rr.finish_s,
            size(&rrd_path),
            rr.in_recorder_s
        );
    }
    Ok(())
}
