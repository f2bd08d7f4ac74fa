//! Theta* and Lazy Theta* lengths on the MovingAI scenarios in `../shared/bench-data/movingai`
//! against the printed 8-connected optimum (no corner cutting), per map: how much shorter
//! the any-angle paths are (median, mean, extremes of length / optimum), whether any is
//! longer than the optimum (beyond the file's printed precision), and the median time per
//! plan. Needs the benchmark data; without it, it says so and exits 0.
//!
//! ```sh
//! cargo run --release -p antnav-plan --example anyangle_movingai            # up to 200 per file
//! cargo run --release -p antnav-plan --example anyangle_movingai -- --all   # every scenario
//! cargo run --release -p antnav-plan --example anyangle_movingai -- DIR     # another folder
//! ```

use std::collections::HashMap;
use std::time::Instant;

use antnav_grid::io::movingai::{read_map, read_scen};
use antnav_grid::{DiagonalRule, OccupancyGrid};
use antnav_plan::{LazyThetaStar, NoopObserver, PlanRequest, Planner, ThetaStar};

/// Scenarios per file unless `--all`: evenly spread over the file, so every length bucket is
/// represented.
const PER_FILE: usize = 200;

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n == 0 {
        f64::NAN
    } else if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let all = args.iter().any(|a| a == "--all");
    let dir = match args.iter().find(|a| !a.starts_with("--")) {
        Some(d) => std::path::PathBuf::from(d),
        None => match antnav_testdata::bench_data("movingai", "Theta* lengths on MovingAI maps") {
            Some(d) => d,
            None => return Ok(()),
        },
    };
    if !dir.is_dir() {
        return Err(format!("{}: not a folder", dir.display()).into());
    }
    let planners: [&dyn Planner; 2] = [&ThetaStar, &LazyThetaStar];
    let mut maps: HashMap<String, OccupancyGrid> = HashMap::new();
    println!(
        "| file | scenarios | planner | length / optimum: median | mean | min | max | longer than optimum | median time per plan |"
    );
    println!("|---|---:|---|---:|---:|---:|---:|---:|---:|");
    let mut totals: Vec<(usize, Vec<f64>, usize)> = vec![(0, Vec::new(), 0); planners.len()];
    for scen_path in antnav_testdata::files_with(&dir, "scen")? {
        let scenarios = read_scen(&scen_path)?;
        // Skip the zero-length scenarios some files start with.
        let usable: Vec<_> = scenarios
            .iter()
            .filter(|s| s.optimal_length > 0.0)
            .collect();
        let step = if all {
            1
        } else {
            usable.len().div_ceil(PER_FILE).max(1)
        };
        let picked: Vec<_> = usable.iter().step_by(step).collect();
        let file = scen_path
            .file_name()
            .map(|f| f.to_string_lossy().into_owned())
            .unwrap_or_default();
        for (p, planner) in planners.iter().enumerate() {
            let (mut ratios, mut times, mut longer) = (Vec::new(), Vec::new(), 0);
            for s in &picked {
                let name = s.map_file_name().to_string();
                if !maps.contains_key(&name) {
                    maps.insert(name.clone(), read_map(&dir.join(&name))?);
                }
                let grid = &maps[&name];
                let request = PlanRequest::new(grid, s.start, s.goal)
                    .with_diagonal(DiagonalRule::NoCornerCutting);
                let t0 = Instant::now();
                let out = planner.plan(&request, 0, &mut NoopObserver)?;
                times.push(t0.elapsed().as_secs_f64());
                // The file's printed precision (as tests/exact_movingai.rs): 1e-4, one unit
                // of the sixth significant digit for `%g` files, 0.005 for two decimals.
                let opt = s.optimal_length;
                let slack = 1e-4f64
                    .max(10f64.powi(opt.log10().floor() as i32 - 5))
                    .max(if s.optimal_decimals == 2 { 0.005 } else { 0.0 });
                if out.length_m > opt + slack {
                    longer += 1;
                }
                ratios.push(out.length_m / s.optimal_length);
            }
            let n = ratios.len();
            let mean = ratios.iter().sum::<f64>() / n.max(1) as f64;
            let min = ratios.iter().copied().fold(f64::INFINITY, f64::min);
            let max = ratios.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            totals[p].0 += n;
            totals[p].1.extend_from_slice(&ratios);
            totals[p].2 += longer;
            println!(
                "| {file} | {n} | {} | {:.4} | {:.4} | {:.4} | {:.4} | {longer} | {:.2} ms |",
                planner.name(),
                median(&mut ratios),
                mean,
                min,
                max,
                1e3 * median(&mut times)
            );
        }
    }
    for (p, planner) in planners.iter().enumerate() {
        let (n, ratios, longer) = &mut totals[p];
        let mean = ratios.iter().sum::<f64>() / (*n).max(1) as f64;
        println!(
            "| all | {n} | {} | {:.4} | {:.4} | | | {longer} | |",
            planner.name(),
            median(ratios),
            mean
        );
    }
    Ok(())
}
