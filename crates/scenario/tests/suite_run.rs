//! Running suites: failed runs are rows with their reasons, rows do not depend on the thread
//! count, merged shards equal the unsharded run, the files carry the stable keys, and the
//! plotted paths are the paths of `results.json`.

use std::path::{Path, PathBuf};

use antnav_scenario::suite::{
    Prepared, ResultsSet, Shard, SuiteFile, merge, prepare, results::CSV_COLUMNS, run_jobs,
    write_outputs,
};

fn dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("antnav-suite-run-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("temp dir");
    d
}

fn burger() -> antnav_robot::DiffDriveModel {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../robots/turtlebot3_burger.urdf");
    antnav_robot::load_urdf_file(&p).expect("the repository's Burger loads")
}

/// A 5x5 open grid, and a 5x5 grid cut in two by a full wall in its middle column.
const OPEN: &str = "0 0 0 0 0\n0 0 0 0 0\n0 0 0 0 0\n0 0 0 0 0\n0 0 0 0 0\n";
const CUT: &str = "0 0 1 0 0\n0 0 1 0 0\n0 0 1 0 0\n0 0 1 0 0\n0 0 1 0 0\n";

/// A 1.6 m x 1.0 m room cut in two by a wall at x = 0.8 m (for a drive with no path).
const CUT_ROOM: &str = "name = \"cut\"\nresolution_m = 0.05\n[bounds]\nmin_m = [0.0, 0.0]\nmax_m = [1.6, 1.0]\n[walls]\nthickness_m = 0.05\n[[obstacle]]\nkind = \"rectangle\"\ncentre_m = [0.8, 0.5]\nsize_m = [0.1, 1.0]\n";

fn plan_suite(d: &Path) -> Prepared {
    std::fs::write(d.join("open.txt"), OPEN).expect("grid");
    std::fs::write(d.join("cut.txt"), CUT).expect("grid");
    std::fs::write(d.join("cut_room.toml"), CUT_ROOM).expect("world");
    // Cell 21 is the bottom-left corner, 5 the top-right (Eq. 1: top-left is 1).
    let text = r#"
name = "t"
[[scenario]]
name = "open"
kind = "plan"
map = "open.txt"
start_cell = 21
goal_cell = 5
planners = ["aco", "astar"]
set = ["aco:ants=4", "aco:iterations=6"]
runs = 3
seed = 5

[[scenario]]
name = "cut"
kind = "plan"
map = "cut.txt"
start_cell = 21
goal_cell = 5
planners = ["astar"]

[[scenario]]
name = "cut-room"
kind = "drive"
world = "cut_room.toml"
start_m = [0.3, 0.5]
goal_m = [1.3, 0.5]
planners = ["astar"]
record = true
"#;
    let file = d.join("t.toml");
    std::fs::write(&file, text).expect("suite");
    let suite = SuiteFile::from_file(&file).expect("suite parses");
    prepare(suite, &burger(), None).expect("suite prepares")
}

fn no_progress(_: &antnav_scenario::suite::Row) {}

#[test]
fn failing_scenarios_are_rows_with_reasons_and_the_rest_is_right() {
    let d = dir("fail");
    let p = plan_suite(&d);
    // Jobs: open 2 planners x 3 runs, cut 1, cut-room 1.
    assert_eq!(p.jobs.len(), 8);
    let r = run_jobs(&p, 2, None, &no_progress).expect("runs");
    assert_eq!(r.rows.len(), 8);
    let open: Vec<_> = r.rows.iter().filter(|r| r.scenario == "open").collect();
    // Seeds are the scenario seed plus the run index.
    assert_eq!(
        open.iter().map(|r| r.seed).collect::<Vec<_>>(),
        vec![5, 6, 7, 5, 6, 7]
    );
    // On an open 5x5 grid, corner to corner is 4 diagonal steps: 4 sqrt(2) m, 0 turns.
    let diag = 4.0 * std::f64::consts::SQRT_2;
    for row in open.iter().filter(|r| r.planner == "astar") {
        assert!(row.ok);
        assert!((row.length_m.expect("length") - diag).abs() < 1e-9);
        assert!((row.optimum_m.expect("optimum") - diag).abs() < 1e-9);
        assert!(row.gap_pct.expect("gap").abs() < 1e-9);
        assert_eq!(row.turns, Some(0));
        assert_eq!(row.path_world_m.first(), Some(&[0.5, 0.5]));
        assert_eq!(row.path_world_m.last(), Some(&[4.5, 4.5]));
    }
    for row in open.iter().filter(|r| r.planner == "aco") {
        assert!(row.ok, "{:?}", row.error);
        assert_eq!(row.convergence_curve_m.len(), 6, "one value per iteration");
        assert_eq!(row.iterations, Some(6));
        let l = row.length_m.expect("length");
        assert!(l >= diag - 1e-9, "no path beats the optimum");
        // The best-so-far curve never rises and ends at the run's length.
        let curve: Vec<f64> = row.convergence_curve_m.iter().flatten().copied().collect();
        assert!(curve.windows(2).all(|w| w[1] <= w[0]));
        assert_eq!(curve.last().copied(), Some(l));
    }
    let cut = r
        .rows
        .iter()
        .find(|r| r.scenario == "cut")
        .expect("cut row");
    assert!(!cut.ok);
    assert!(cut.length_m.is_none() && cut.optimum_m.is_none());
    assert!(
        cut.error.as_deref().is_some_and(|e| !e.is_empty()),
        "{:?}",
        cut.error
    );
    let room = r
        .rows
        .iter()
        .find(|r| r.scenario == "cut-room")
        .expect("cut-room row");
    assert!(!room.ok);
    assert!(room.record, "record = true is carried");
    let reason = room.error.as_deref().unwrap_or_default();
    assert!(
        reason.contains("no_path") || reason.contains("path"),
        "{reason}"
    );
    // The report lists both failures with their reasons.
    let out = d.join("out");
    write_outputs(&r, &p, &out).expect("writes");
    let report = std::fs::read_to_string(out.join("report.md")).expect("report");
    let failures = report
        .split("## Failures")
        .nth(1)
        .expect("failures section");
    assert!(failures.contains("| cut | astar |"));
    assert!(failures.contains("| cut-room | astar |"));
    assert!(!failures.contains("| open |"));
}

#[test]
fn rows_do_not_depend_on_threads_and_merged_shards_equal_the_whole_run() {
    let d = dir("shards");
    let p = plan_suite(&d);
    let whole = run_jobs(&p, 1, None, &no_progress).expect("runs");
    let two = run_jobs(&p, 2, None, &no_progress).expect("runs");
    assert_eq!(whole.without_timing(), two.without_timing());
    let mut dirs = Vec::new();
    for k in 1..=3 {
        let shard = Shard { k, n: 3 };
        let r = run_jobs(&p, 2, Some(shard), &no_progress).expect("runs");
        assert!(r.rows.iter().all(|row| row.job % 3 + 1 == k));
        let out = d.join(format!("shard-{k}"));
        r.write(&out).expect("writes");
        dirs.push(out);
    }
    let merged = merge(&dirs).expect("merges");
    let whole_dir = d.join("whole");
    whole.write(&whole_dir).expect("writes");
    let merged_dir = d.join("merged");
    merged.write(&merged_dir).expect("writes");
    // The merged set (read back from the shards' files) equals the whole run's rows in memory,
    // apart from the timing fields: the JSON round trip loses no bit of any figure.
    assert_eq!(merged.without_timing(), whole.without_timing());
    // And byte for byte on disk, apart from the timing fields.
    let strip = |dir: &Path| {
        let r = ResultsSet::read(&dir.join("results.json")).expect("reads");
        serde_json::to_string_pretty(&r.without_timing()).expect("json")
    };
    assert_eq!(strip(&whole_dir), strip(&merged_dir));
    let bytes = |set: &ResultsSet, name: &str| {
        let out = d.join(name);
        set.without_timing().write(&out).expect("writes");
        std::fs::read(out.join("results.json")).expect("reads")
    };
    assert_eq!(
        bytes(&whole, "whole-untimed"),
        bytes(&merged, "merged-untimed")
    );
    // A missing shard is an error, not a short results set.
    assert!(merge(&dirs[..2]).is_err());
    // The same shard twice too.
    assert!(
        merge(&[
            dirs[0].clone(),
            dirs[0].clone(),
            dirs[1].clone(),
            dirs[2].clone()
        ])
        .is_err()
    );
}

#[test]
fn results_files_carry_the_stable_keys() {
    let d = dir("keys");
    let p = plan_suite(&d);
    let r = run_jobs(&p, 2, None, &no_progress).expect("runs");
    let out = d.join("out");
    write_outputs(&r, &p, &out).expect("writes");
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("results.json")).expect("json"))
            .expect("parses");
    let rows = v["rows"].as_array().expect("rows");
    assert_eq!(rows.len(), 8);
    for key in [
        "scenario",
        "kind",
        "planner",
        "seed",
        "run",
        "diagonal",
        "world",
        "pair",
        "ok",
        "error",
        "length_m",
        "turns",
        "optimum_m",
        "gap_pct",
        "convergence_best_so_far",
        "convergence_settled",
        "compute_time_s",
        "path_world_m",
    ] {
        assert!(
            rows.iter().all(|row| row.get(key).is_some()),
            "results.json rows lack `{key}`"
        );
    }
    // The drive row's `drive` object holds exactly the RunResult keys, as documented on
    // antnav_scenario::RunResult (listed here by hand from its definition).
    let run_result_keys = [
        "outcome",
        "reached_goal",
        "contacts",
        "planned_length_m",
        "executed_length_m",
        "cross_track_mean_m",
        "cross_track_rms_m",
        "cross_track_max_m",
        "travel_time_s",
        "rotation_time_s",
        "turns_planned",
        "turns_executed",
        "min_clearance_m",
        "energy_j",
        "energy_translate_j",
        "energy_rotate_j",
        "energy_motion_j",
        "energy_standby_j",
        "energy_baseline_j",
        "e_analytic_j",
        "r_analytic",
        "r_measured",
        "planning_time_s",
        "sim_wall_time_s",
    ];
    let drive = rows
        .iter()
        .find(|r| r["kind"] == "drive")
        .expect("drive row");
    {
        let obj = drive["drive"]
            .as_object()
            .expect("a no_path drive still has its RunResult");
        let mut keys: Vec<&str> = obj.keys().map(String::as_str).collect();
        keys.sort_unstable();
        let mut want = run_result_keys.to_vec();
        want.sort_unstable();
        assert_eq!(keys, want);
    }
    // The CSV has one header and one line per row, with every RunResult key as a column.
    let csv = std::fs::read_to_string(out.join("results.csv")).expect("csv");
    let header: Vec<&str> = csv.lines().next().expect("header").split(',').collect();
    assert_eq!(header, CSV_COLUMNS);
    for k in run_result_keys {
        assert!(header.contains(&k), "results.csv lacks `{k}`");
    }
    assert_eq!(csv.lines().count(), 1 + 8);
}

/// The points of every `<polyline>` of an SVG, px.
fn polylines(svg: &str) -> Vec<Vec<(f64, f64)>> {
    svg.split("<polyline")
        .skip(1)
        .filter_map(|el| {
            let pts = el.split("points=\"").nth(1)?.split('"').next()?;
            Some(
                pts.split_whitespace()
                    .filter_map(|p| {
                        let (x, y) = p.split_once(',')?;
                        Some((x.parse().ok()?, y.parse().ok()?))
                    })
                    .collect(),
            )
        })
        .collect()
}

#[test]
fn the_drawn_best_paths_are_the_paths_in_results_json() {
    let d = dir("plots");
    let p = plan_suite(&d);
    let r = run_jobs(&p, 2, None, &no_progress).expect("runs");
    let out = d.join("out");
    write_outputs(&r, &p, &out).expect("writes");
    let results = ResultsSet::read(&out.join("results.json")).expect("reads");
    let svg = std::fs::read_to_string(out.join("open-paths.svg")).expect("paths plot");
    assert!(
        svg.contains("x (m)") && svg.contains("y (m)"),
        "axes carry units"
    );
    let drawn = polylines(&svg);
    // Each planner's best path (shortest, then fewest turns) must appear as a polyline that is
    // the path under one axis-aligned scale and offset (the chart's mapping, y flipped).
    for planner in ["aco", "astar"] {
        let best = results
            .rows
            .iter()
            .filter(|row| row.scenario == "open" && row.planner == planner && row.ok)
            .min_by(|a, b| {
                (a.length_m, a.turns)
                    .partial_cmp(&(b.length_m, b.turns))
                    .expect("finite")
            })
            .expect("a path");
        assert!(svg.contains(planner), "legend names {planner}");
        let path = &best.path_world_m;
        let found = drawn.iter().any(|line| {
            if line.len() != path.len() || path.len() < 2 {
                return false;
            }
            // Fit x_px = a + b x_m and y_px = c + e y_m on the first and last points.
            let (p0, p1) = (path[0], path[path.len() - 1]);
            let (q0, q1) = (line[0], line[line.len() - 1]);
            if p0[0] == p1[0] || p0[1] == p1[1] {
                return false;
            }
            let b = (q1.0 - q0.0) / (p1[0] - p0[0]);
            let e = (q1.1 - q0.1) / (p1[1] - p0[1]);
            b > 0.0
                && e < 0.0
                && path.iter().zip(line).all(|(pm, q)| {
                    (q0.0 + b * (pm[0] - p0[0]) - q.0).abs() <= 1.0
                        && (q0.1 + e * (pm[1] - p0[1]) - q.1).abs() <= 1.0
                })
        });
        assert!(
            found,
            "no polyline of open-paths.svg is {planner}'s best path {path:?}"
        );
    }
}

/// A 1.4 m x 1.0 m empty room.
const ROOM: &str = "name = \"room\"\nresolution_m = 0.05\n[bounds]\nmin_m = [0.0, 0.0]\nmax_m = [1.4, 1.0]\n[walls]\nthickness_m = 0.05\n";

#[test]
fn a_driven_run_reaches_its_goal_and_is_plotted() {
    let d = dir("drive");
    std::fs::write(d.join("room.toml"), ROOM).expect("world");
    let text = "name = \"d\"\n[[scenario]]\nname = \"room\"\nkind = \"drive\"\nworld = \"room.toml\"\nstart_m = [0.35, 0.5]\nstart_yaw_deg = 0.0\ngoal_m = [1.05, 0.5]\nplanners = [\"astar\"]\npost = \"shortcut\"\n";
    let file = d.join("d.toml");
    std::fs::write(&file, text).expect("suite");
    let p = prepare(
        SuiteFile::from_file(&file).expect("parses"),
        &burger(),
        None,
    )
    .expect("prepares");
    let r = run_jobs(&p, 1, None, &no_progress).expect("runs");
    let row = &r.rows[0];
    assert!(row.ok, "{:?}", row.error);
    let drive = row.drive.as_ref().expect("drive fields");
    assert_eq!(drive.outcome, antnav_scenario::Outcome::Reached);
    // Straight along y = 0.5 m from x = 0.35 to 1.05: the planned path's cell centres lie on
    // that line, 0.7 m apart at most a cell's half-width off each end.
    let planned = drive.planned_length_m.expect("planned length");
    assert!((planned - 0.7).abs() <= 0.05 + 1e-9, "{planned}");
    // The kept trajectory starts at the start and ends within the goal tolerance (0.05 m).
    let first = row.executed.first().expect("samples");
    let last = row.executed.last().expect("samples");
    assert!((first[1] - 0.35).abs() < 1e-6 && (first[2] - 0.5).abs() < 1e-6);
    assert!(((last[1] - 1.05).powi(2) + (last[2] - 0.5).powi(2)).sqrt() <= 0.05 + 1e-9);
    // 10 Hz samples: consecutive times 0.1 s apart (the last may be closer).
    let dt = row.executed[1][0] - row.executed[0][0];
    assert!((dt - 0.1).abs() < 1e-9, "{dt}");
    let out = d.join("out");
    write_outputs(&r, &p, &out).expect("writes");
    for f in [
        "room-trajectories.svg",
        "room-cross-track.svg",
        "room-speed.svg",
        "room-power.svg",
    ] {
        assert!(out.join(f).is_file(), "{f}");
    }
    let speed = std::fs::read_to_string(out.join("room-speed.svg")).expect("svg");
    assert!(speed.contains("time (s)") && speed.contains("speed (m/s)"));
    // Measured (thick) and commanded (thin) speed, both in astar's colour, with the row's
    // samples: the commanded curve is not the measured one.
    let c = antnav_scenario::plots::planner_colour("astar");
    let drawn = antnav_scenario::plots::svg_polylines(&speed, c);
    assert!(speed.contains("astar measured") && speed.contains("astar commanded"));
    assert!(drawn.len() >= 2, "{} astar polylines", drawn.len());
    assert!(
        drawn
            .iter()
            .all(|l| l.len() == row.executed.len() || l.len() == 2)
    );
    let commanded: Vec<f64> = row.executed.iter().map(|s| s[5]).collect();
    let measured: Vec<f64> = row.executed.iter().map(|s| s[3]).collect();
    assert!(commanded != measured);
    assert!(
        commanded
            .iter()
            .all(|v| v.is_finite() && *v >= 0.0 && *v <= 0.23)
    );
    // Cross-track: a small distance from the path, never negative.
    let cross: Vec<f64> = row.executed.iter().map(|s| s[6]).collect();
    assert!(cross.iter().all(|c| (0.0..0.05).contains(c)), "{cross:?}");
    // The report opens with a verdict and gives each pair's plots.
    let report = std::fs::read_to_string(out.join("report.md")).expect("report");
    let verdict = report.find("## Verdict").expect("a verdict");
    assert!(verdict < report.find("## room").expect("the scenario"));
    assert!(report.contains("room-cross-track.svg"));
}

#[test]
fn results_json_round_trips_every_float_exactly() {
    let d = dir("roundtrip");
    let p = plan_suite(&d);
    let mut r = run_jobs(&p, 1, None, &no_progress).expect("runs");
    // Values whose shortest decimal form needs all 17 digits, and extremes.
    let awkward = [
        0.1 + 0.2,
        9.325000000000001,
        1.0 / 3.0,
        2.0f64.sqrt() * 1e-300,
        f64::MAX,
        5e-324,
    ];
    r.rows[0].path_world_m = awkward.iter().map(|&v| [v, -v]).collect();
    r.write(&d.join("out")).expect("writes");
    let back = ResultsSet::read(&d.join("out").join("results.json")).expect("reads");
    for (a, b) in r.rows[0]
        .path_world_m
        .iter()
        .zip(&back.rows[0].path_world_m)
    {
        assert_eq!(a[0].to_bits(), b[0].to_bits());
        assert_eq!(a[1].to_bits(), b[1].to_bits());
    }
    assert_eq!(back, r);
}
