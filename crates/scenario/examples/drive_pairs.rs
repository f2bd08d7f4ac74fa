//! Drives every pair of one or more pairs files with each planner and prints the planned-
//! versus-executed table, the energy prediction errors, and rotation against turns.
//!
//! `cargo run --release -p antnav-scenario --example drive_pairs -- [--planners a,b] FILE...`
//! (default planners `ieaco,ieaco-asrank,astar`; default files the office and warehouse pairs).
//! `--random N --seed S` replaces each file's pairs by N pairs drawn with a seeded RNG: start
//! and goal uniform over the free cells of the planning grid, at least 3 m apart, headings
//! uniform (pairs nobody picked).

use std::path::PathBuf;

use antnav_scenario::{
    EnergyScope, NoopRunObserver, Outcome, PairsFile, RunOutput, RunSpec, analytic_energy_on, run,
};
use rayon::prelude::*;

fn repo(path: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .join(path)
}

/// One driven job: world name, pair name, planner, its spec and what it gave.
type Job = (String, String, String, RunSpec, Result<RunOutput, String>);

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

fn mean(v: &[f64]) -> f64 {
    v.iter().sum::<f64>() / v.len().max(1) as f64
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args: Vec<String> = std::env::args().skip(1).collect();
    let mut planners = vec!["ieaco".to_string(), "ieaco-asrank".into(), "astar".into()];
    if let Some(i) = args.iter().position(|a| a == "--planners") {
        planners = args[i + 1].split(',').map(str::to_string).collect();
        args.drain(i..=i + 1);
    }
    let mut random: Option<(usize, u64)> = None;
    if let Some(i) = args.iter().position(|a| a == "--random") {
        let n: usize = args[i + 1].parse()?;
        let seed = match args.iter().position(|a| a == "--seed") {
            Some(j) => {
                let s: u64 = args[j + 1].parse()?;
                args.drain(j..=j + 1);
                s
            }
            None => 1,
        };
        let i = args.iter().position(|a| a == "--random").unwrap_or(i);
        args.drain(i..=i + 1);
        random = Some((n, seed));
    }
    let files: Vec<PathBuf> = if args.is_empty() {
        vec![
            repo("scenarios/pairs/office.toml"),
            repo("scenarios/pairs/warehouse.toml"),
        ]
    } else {
        args.iter().map(PathBuf::from).collect()
    };
    let robot = antnav_robot::load_urdf_file(&repo("robots/turtlebot3_burger.urdf"))?;
    let mut jobs = Vec::new();
    for file in &files {
        let pairs = PairsFile::from_file(file)?;
        let world_path = pairs.world.clone().ok_or("pairs file names no world")?;
        let world = antnav_world::World::from_file(&world_path)?;
        let pairs = match random {
            Some((n, seed)) => random_pairs(&world, &robot, n, seed)?,
            None => pairs.pairs.clone(),
        };
        for pair in &pairs {
            for planner in &planners {
                let mut spec = RunSpec::new(
                    world.clone(),
                    robot.clone(),
                    pair.start_m,
                    pair.goal_m,
                    planner,
                );
                spec.start_yaw_rad = pair.start_yaw_rad;
                spec.goal_yaw_rad = pair.goal_yaw_rad;
                jobs.push((world.name.clone(), pair.name.clone(), planner.clone(), spec));
            }
        }
    }
    let outputs: Vec<Job> = jobs
        .into_par_iter()
        .map(|(w, p, pl, spec)| {
            let out = run(&spec, &mut NoopRunObserver).map_err(|e| e.to_string());
            (w, p, pl, spec, out)
        })
        .collect();

    println!("## Runs\n");
    println!(
        "| world | pair | planner | outcome | planned m | executed m | xt rms m | xt max m | goal err m | yaw err rad | travel s | rot s | turns p/e | E meas J | E an J | motion meas J | motion an J | R an | R meas | plan s |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|");
    for (w, p, pl, spec, out) in &outputs {
        match out {
            Err(e) => println!("| {w} | {p} | {pl} | error: {e} |"),
            Ok(o) => {
                let r = &o.result;
                let last = o.trajectory.last();
                let goal_err = last.map_or(f64::NAN, |s| {
                    (s.x_m - spec.goal_m[0]).hypot(s.y_m - spec.goal_m[1])
                });
                let yaw_err = match (last, spec.goal_yaw_rad) {
                    (Some(s), Some(g)) => antnav_math::wrap_angle_rad(s.yaw_rad - g).abs(),
                    _ => f64::NAN,
                };
                println!(
                    "| {w} | {p} | {pl} | {} | {:.3} | {:.3} | {:.4} | {:.4} | {:.4} | {:.4} | {:.2} | {:.2} | {}/{} | {:.2} | {:.2} | {:.3} | {:.3} | {:.3} | {:.3} | {:.3} |",
                    r.outcome,
                    r.planned_length_m.unwrap_or(f64::NAN),
                    r.executed_length_m,
                    r.cross_track_rms_m.unwrap_or(f64::NAN),
                    r.cross_track_max_m.unwrap_or(f64::NAN),
                    goal_err,
                    yaw_err,
                    r.travel_time_s,
                    r.rotation_time_s,
                    r.turns_planned.unwrap_or(0),
                    r.turns_executed,
                    r.energy_j,
                    r.e_analytic_j.unwrap_or(f64::NAN),
                    r.energy_motion_j,
                    analytic_energy_on(o, EnergyScope::Motion).unwrap_or(f64::NAN),
                    r.r_analytic.unwrap_or(f64::NAN),
                    r.r_measured.unwrap_or(f64::NAN),
                    r.planning_time_s,
                );
            }
        }
    }

    println!("\n## Runs that did not reach the goal\n");
    for (w, p, pl, spec, out) in &outputs {
        if let Ok(o) = out
            && o.result.outcome == Outcome::Reached
        {
            continue;
        }
        let why = match out {
            Ok(o) => format!("{}: {}", o.result.outcome, o.detail),
            Err(e) => e.clone(),
        };
        println!(
            "- {w} {p} {pl}: start {:?} yaw {:?}, goal {:?} yaw {:?}: {why}",
            spec.start_m, spec.start_yaw_rad, spec.goal_m, spec.goal_yaw_rad
        );
    }

    println!("\n## Per planner (means over runs that reached the goal)\n");
    println!(
        "| planner | reached | contacts | planned m | executed m | xt rms m | xt max m | travel s | rot s | E meas J | E an J | R meas | R an | median |E err| robot total | worst total err | median |E err| motion | worst motion err |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|");
    for pl in &planners {
        let runs: Vec<&RunOutput> = outputs
            .iter()
            .filter(|o| &o.2 == pl)
            .filter_map(|o| o.4.as_ref().ok())
            .collect();
        let total = outputs.iter().filter(|o| &o.2 == pl).count();
        let ok: Vec<&RunOutput> = runs
            .iter()
            .copied()
            .filter(|o| o.result.outcome == Outcome::Reached)
            .collect();
        let f = |g: &dyn Fn(&RunOutput) -> f64| mean(&ok.iter().map(|o| g(o)).collect::<Vec<_>>());
        let err_total: Vec<f64> = ok
            .iter()
            .map(|o| {
                let r = &o.result;
                let measured = r.energy_motion_j + r.energy_standby_j + r.energy_baseline_j;
                let analytic = analytic_energy_on(o, EnergyScope::Robot).unwrap_or(0.0);
                ((analytic - measured) / measured).abs()
            })
            .collect();
        let err_motion: Vec<f64> = ok
            .iter()
            .map(|o| {
                ((analytic_energy_on(o, EnergyScope::Motion).unwrap_or(0.0)
                    - o.result.energy_motion_j)
                    / o.result.energy_motion_j)
                    .abs()
            })
            .collect();
        println!(
            "| {pl} | {}/{total} | {} | {:.3} | {:.3} | {:.4} | {:.4} | {:.2} | {:.2} | {:.2} | {:.2} | {:.3} | {:.3} | {:.1} % | {:.1} % | {:.1} % | {:.1} % |",
            ok.len(),
            runs.iter().map(|o| o.result.contacts).sum::<u64>(),
            f(&|o| o.result.planned_length_m.unwrap_or(0.0)),
            f(&|o| o.result.executed_length_m),
            f(&|o| o.result.cross_track_rms_m.unwrap_or(0.0)),
            ok.iter()
                .map(|o| o.result.cross_track_max_m.unwrap_or(0.0))
                .fold(0.0, f64::max),
            f(&|o| o.result.travel_time_s),
            f(&|o| o.result.rotation_time_s),
            f(&|o| o.result.energy_j),
            f(&|o| o.result.e_analytic_j.unwrap_or(0.0)),
            f(&|o| o.result.r_measured.unwrap_or(0.0)),
            f(&|o| o.result.r_analytic.unwrap_or(0.0)),
            100.0 * median(err_total.clone()),
            100.0 * err_total.iter().copied().fold(0.0, f64::max),
            100.0 * median(err_motion.clone()),
            100.0 * err_motion.iter().copied().fold(0.0, f64::max),
        );
    }

    // Rotation against turns: rank correlation of rotation time and rotation energy with the
    // planned path's turns and total heading change.
    let ok: Vec<&RunOutput> = outputs
        .iter()
        .filter_map(|o| o.4.as_ref().ok())
        .filter(|o| o.result.outcome == Outcome::Reached)
        .collect();
    let heading: Vec<f64> = ok
        .iter()
        .map(|o| {
            o.processed
                .as_ref()
                .map_or(0.0, |p| p.after.total_heading_change_rad)
                + o.alignment_rad
        })
        .collect();
    let rot_t: Vec<f64> = ok.iter().map(|o| o.result.rotation_time_s).collect();
    let rot_e: Vec<f64> = ok.iter().map(|o| o.result.energy_rotate_j).collect();
    let turns: Vec<f64> = ok.iter().map(|o| o.result.turns_executed as f64).collect();
    println!("\n## Rotation against turns ({} runs)\n", ok.len());
    // Runs in quartiles of the heading change they plan (path turns + turning onto the path at
    // the start and onto the goal heading at the end).
    let mut order: Vec<usize> = (0..ok.len()).collect();
    order.sort_by(|&a, &b| heading[a].total_cmp(&heading[b]));
    println!(
        "| quartile of planned heading change | runs | heading change rad | rotation time s | rotation energy J | executed turns |"
    );
    println!("|---|---|---|---|---|---|");
    for q in 0..4 {
        let part = &order[q * order.len() / 4..(q + 1) * order.len() / 4];
        let m = |v: &[f64]| mean(&part.iter().map(|&i| v[i]).collect::<Vec<_>>());
        println!(
            "| Q{} | {} | {:.2} | {:.2} | {:.3} | {:.1} |",
            q + 1,
            part.len(),
            m(&heading),
            m(&rot_t),
            m(&rot_e),
            m(&turns)
        );
    }
    println!();
    println!(
        "Spearman rank correlation: rotation time vs heading change {:.3}, rotation energy vs heading change {:.3}, rotation time vs executed turns {:.3}",
        spearman(&heading, &rot_t),
        spearman(&heading, &rot_e),
        spearman(&turns, &rot_t)
    );
    Ok(())
}

/// `n` pairs drawn uniformly from the free cells of `world`'s planning grid for `robot`, each
/// at least 3 m apart, with uniform headings.
fn random_pairs(
    world: &antnav_world::World,
    robot: &antnav_robot::DiffDriveModel,
    n: usize,
    seed: u64,
) -> Result<Vec<antnav_scenario::Pair>, Box<dyn std::error::Error>> {
    use rand::{RngExt, SeedableRng};
    let grid = antnav_grid::inflate::inflate(
        &world.rasterise()?,
        antnav_scenario::default_inflation_m(robot, world.resolution_m),
    )?;
    let free: Vec<[f64; 2]> = (0..grid.len())
        .map(|i| grid.coord(i))
        .filter(|&c| grid.is_free(c))
        .map(|c| grid.world_from_cell(c))
        .collect();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let mut out = Vec::new();
    while out.len() < n {
        let a = free[rng.random_range(0..free.len())];
        let b = free[rng.random_range(0..free.len())];
        if (a[0] - b[0]).hypot(a[1] - b[1]) < 3.0 {
            continue;
        }
        let yaw = |r: &mut rand_chacha::ChaCha8Rng| {
            r.random_range(-std::f64::consts::PI..std::f64::consts::PI)
        };
        out.push(antnav_scenario::Pair {
            name: format!("random-{seed}-{}", out.len()),
            start_m: a,
            start_yaw_rad: Some(yaw(&mut rng)),
            goal_m: b,
            goal_yaw_rad: Some(yaw(&mut rng)),
        });
    }
    Ok(out)
}

fn ranks(v: &[f64]) -> Vec<f64> {
    let mut idx: Vec<usize> = (0..v.len()).collect();
    idx.sort_by(|&a, &b| v[a].total_cmp(&v[b]));
    let mut r = vec![0.0; v.len()];
    let mut i = 0;
    while i < idx.len() {
        let mut j = i;
        while j + 1 < idx.len() && v[idx[j + 1]] == v[idx[i]] {
            j += 1;
        }
        let rank = (i + j) as f64 / 2.0;
        for k in i..=j {
            r[idx[k]] = rank;
        }
        i = j + 1;
    }
    r
}

fn spearman(a: &[f64], b: &[f64]) -> f64 {
    let (ra, rb) = (ranks(a), ranks(b));
    let (ma, mb) = (mean(&ra), mean(&rb));
    let cov: f64 = ra.iter().zip(&rb).map(|(x, y)| (x - ma) * (y - mb)).sum();
    let va: f64 = ra.iter().map(|x| (x - ma).powi(2)).sum();
    let vb: f64 = rb.iter().map(|y| (y - mb).powi(2)).sum();
    cov / (va * vb).sqrt()
}
