//! `antnav movingai`: check a planner against every scenario of a MovingAI `.scen` file.
//!
//! Exit 0 when every scenario's length matches the file's optimum (within its printed
//! precision), 1 when any does not. The exact planners must match every one; a colony planner
//! (seed 0) is checked the same way, so its misses are counted and listed and the exit is 1.

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use antnav_grid::DiagonalRule;
use antnav_grid::io::movingai;
use antnav_plan::{NoopObserver, PlanRequest, registry};
use anyhow::{Context, Result, bail};

/// Flags of `antnav movingai`.
#[derive(Debug, clap::Args)]
pub struct MovingAiArgs {
    /// The `.map` file. Default: the map the scenarios name, looked up beside the `.scen`.
    #[arg(long)]
    map: Option<PathBuf>,
    /// The `.scen` file.
    #[arg(long)]
    scen: PathBuf,
    /// Planner to check (see `antnav planners`). The exact ones (astar, dijkstra) must match
    /// every optimum; a colony planner runs with seed 0 and its misses make the exit code 1.
    #[arg(long, default_value = "astar")]
    planner: String,
    /// Diagonal rule. MovingAI's optimal lengths assume no corner cutting.
    #[arg(long, default_value = "no-corner-cutting")]
    diagonal: DiagonalRule,
    /// Check only the first N scenarios.
    #[arg(long)]
    limit: Option<usize>,
}

/// The absolute tolerance for an optimum `optimal` from a file whose lines print at most
/// `file_decimals` digits after the point.
///
/// Files that print two decimals get 0.005. The others print either many fixed decimals or six
/// significant digits, C's `%g` (`3.41421`, `102.426`). The generator of the `%g` files sometimes
/// truncates rather than rounds at the sixth digit (`294.764` for 294.76450199), so the tolerance
/// is one unit of the sixth significant digit, and never tighter than 1e-4.
pub fn tolerance(file_decimals: usize, optimal: f64) -> f64 {
    if file_decimals <= 2 {
        return 0.005;
    }
    let magnitude = optimal.abs().max(1.0).log10().floor() as i32;
    let sixth_digit = 10f64.powi(magnitude - 5);
    (sixth_digit * (1.0 + 1e-9)).max(1e-4)
}

/// Runs `antnav movingai`. Exit 0 when every scenario matches, 1 otherwise.
pub fn run(args: &MovingAiArgs) -> Result<ExitCode> {
    let mut scenarios = movingai::read_scen(&args.scen)?;
    if let Some(limit) = args.limit {
        scenarios.truncate(limit);
    }
    let Some(first) = scenarios.first() else {
        bail!("{}: no scenarios", args.scen.display());
    };
    let map_path = match &args.map {
        Some(p) => p.clone(),
        None => args
            .scen
            .parent()
            .unwrap_or_else(|| std::path::Path::new("."))
            .join(first.map_file_name()),
    };
    let grid = movingai::read_map(&map_path)
        .with_context(|| format!("loading the map for {}", args.scen.display()))?;
    let planner = registry::make_planner(&args.planner, &[])?;
    // A file prints every optimum to the same precision, but drops trailing zeros on some lines;
    // the most digits seen on any line is the file's precision.
    let decimals = scenarios
        .iter()
        .map(|s| s.optimal_decimals)
        .max()
        .unwrap_or(0);

    let mut times_s = Vec::with_capacity(scenarios.len());
    let mut mismatches = Vec::new();
    let progress = crate::progress::bar(
        scenarios.len() as u64,
        "scenarios",
        scenarios.len() > 2000 || !registry::parameter_names(&args.planner)?.is_empty(),
    );
    for (i, s) in scenarios.iter().enumerate() {
        progress.inc(1);
        if (s.map_width, s.map_height) != (grid.width(), grid.height()) {
            bail!(
                "{}: scenario {} is for a {}x{} map, but {} is {}x{}",
                args.scen.display(),
                i + 1,
                s.map_width,
                s.map_height,
                map_path.display(),
                grid.width(),
                grid.height()
            );
        }
        let request = PlanRequest::new(&grid, s.start, s.goal).with_diagonal(args.diagonal);
        let t0 = Instant::now();
        let outcome = planner.plan(&request, 0, &mut NoopObserver);
        times_s.push(t0.elapsed().as_secs_f64());
        let found = outcome.as_ref().map(|o| o.length_m).ok();
        let ok = found
            .is_some_and(|l| (l - s.optimal_length).abs() <= tolerance(decimals, s.optimal_length));
        if !ok {
            mismatches.push((i + 1, s, outcome.map(|o| o.length_m)));
        }
    }
    progress.finish_and_clear();
    times_s.sort_by(f64::total_cmp);
    let median_s = times_s[times_s.len() / 2];
    let total_s: f64 = times_s.iter().sum();
    let matched = scenarios.len() - mismatches.len();
    println!(
        "{}: {} {}/{} matched the optimum ({}), median {:.3} ms/query, mean {:.3} ms/query",
        args.scen.display(),
        args.planner,
        matched,
        scenarios.len(),
        args.diagonal,
        median_s * 1e3,
        total_s / scenarios.len() as f64 * 1e3
    );
    for (line, s, found) in mismatches.iter().take(10) {
        // MovingAI x, y: column from the left, row from the top.
        let xy = |c: antnav_grid::GridCoord| format!("({}, {})", c.x, grid.height() - 1 - c.y);
        let what = format!(
            "  scenario {line} (MovingAI {} -> {}): optimal {} m",
            xy(s.start),
            xy(s.goal),
            s.optimal_length
        );
        match found {
            Ok(l) => println!("{what}, found {l:.8} m"),
            Err(e) => println!("{what}, planner failed: {e}"),
        }
    }
    if mismatches.len() > 10 {
        println!("  ... and {} more", mismatches.len() - 10);
    }
    Ok(if mismatches.is_empty() {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

#[cfg(test)]
mod tests {
    use super::tolerance;

    #[test]
    fn tolerance_follows_the_printed_precision() {
        assert_eq!(tolerance(2, 102.43), 0.005);
        // `%g` files: 102.426 is printed to the 0.001 digit, 3.41421 to the 0.00001 digit.
        assert!((tolerance(5, 102.426) - 0.001).abs() < 1e-9);
        assert!((294.76450199f64 - 294.764).abs() <= tolerance(5, 294.764));
        assert!((294.766f64 - 294.764).abs() > tolerance(5, 294.764));
        assert!((tolerance(5, 3.41421) - 1e-4).abs() < 1e-12);
        assert!((tolerance(8, 31.3137085) - 1e-4).abs() < 1e-12);
        assert!((tolerance(5, 1002.43) - 0.01).abs() < 1e-8);
    }
}
