//! `antnav movingai`: check a planner against every scenario of a MovingAI `.scen` file.
//!
//! Exit 0 when every scenario's length matches the file's optimum (within its printed
//! precision), 1 when any does not. The exact planners must match every one; a colony planner
//! (seed 0) is checked the same way, so its misses are counted and listed and the exit is 1.

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use antnav_grid::DiagonalRule;
use antnav_grid::io::movingai::{self, length_tolerance};
use antnav_planners as registry;
use antnav_planners::{NoopObserver, PlanRequest};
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
    let decimals = movingai::file_decimals(&scenarios);

    let mut times_s = Vec::with_capacity(scenarios.len());
    let mut mismatches = Vec::new();
    let progress = crate::progress::bar(
        scenarios.len() as u64,
        "scenarios",
        scenarios.len() > 2000 || registry::planner(&args.planner)?.seeded,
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
        let ok = found.is_some_and(|l| {
            (l - s.optimal_length).abs() <= length_tolerance(decimals, s.optimal_length)
        });
        if !ok {
            mismatches.push((i + 1, s, outcome.map(|o| o.length_m)));
        }
    }
    progress.finish_and_clear();
    times_s.sort_by(f64::total_cmp);
    let median_s = times_s[times_s.len() / 2];
    let total_s: f64 = times_s.iter().sum();
    let matched = scenarios.len() - mismatches.len();
    outln!(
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
            Ok(l) => outln!("{what}, found {l:.8} m"),
            Err(e) => outln!("{what}, planner failed: {e}"),
        }
    }
    if mismatches.len() > 10 {
        outln!("  ... and {} more", mismatches.len() - 10);
    }
    Ok(if mismatches.is_empty() {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}
