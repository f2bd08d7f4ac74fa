//! One colony run traced iteration by iteration: how the ants' lengths move and whether the
//! iteration-best path repeats (the figures of `docs/results.md#ieaco-and-the-papers-table-4`).
//!
//! `cargo run --release -p antnav-aco --example colony_trace -- MAP PRESET [RULE] [SEED]
//! [KEY=VALUE...]` with MAP a unit-grid 0/1 matrix (start and goal from its `# start-cell:` /
//! `# goal-cell:` header, default cell 1 and the last cell), RULE `no-corner-cutting` (default)
//! or `corner-cutting`, SEED 0 by default. Prints per iteration k: the iteration-best, mean and
//! worst ant length, the best so far and whether the iteration-best path is the previous
//! iteration's; then a summary: the range of the mean ant length, in how many iterations the
//! iteration-best path repeated, and the last iteration that improved the best so far.

use std::path::PathBuf;

use antnav_aco::AcoPlanner;
use antnav_grid::io::matrix::read_matrix;
use antnav_grid::numbering::coord_from_paper_number;
use antnav_grid::{DiagonalRule, GridCoord};
use antnav_plan::{IterationSnapshot, PlanObserver, PlanRequest, Planner};
use anyhow::{Context, Result, bail};

#[derive(Default)]
struct Trace {
    previous: Option<Vec<GridCoord>>,
    repeats: usize,
    compared: usize,
    mean_range: Option<(f64, f64)>,
    best: Option<f64>,
    last_improvement: usize,
}

impl PlanObserver for Trace {
    fn wants_pheromone(&self, _iteration: usize) -> bool {
        false
    }

    fn on_iteration(&mut self, snap: &IterationSnapshot<'_>) {
        let s = snap.stats;
        let same = match (&self.previous, snap.iteration_best_path) {
            (Some(p), Some(q)) => {
                self.compared += 1;
                p.as_slice() == q
            }
            _ => false,
        };
        self.repeats += usize::from(same);
        self.previous = snap.iteration_best_path.map(<[GridCoord]>::to_vec);
        if let Some(m) = s.mean_length_m {
            self.mean_range = Some(match self.mean_range {
                None => (m, m),
                Some((lo, hi)) => (lo.min(m), hi.max(m)),
            });
        }
        if let Some(b) = s.best_so_far_length_m
            && self.best.is_none_or(|old| b < old - 1e-9)
        {
            self.best = Some(b);
            self.last_improvement = s.iteration;
        }
        let f = |x: Option<f64>| x.map_or("-".to_string(), |v| format!("{v:.3}"));
        println!(
            "k {:3}  iteration-best {:>8}  mean {:>8}  worst {:>8}  best so far {:>8}{}",
            s.iteration,
            f(s.best_length_m),
            f(s.mean_length_m),
            f(s.worst_length_m),
            f(s.best_so_far_length_m),
            if same { "  (same path as k-1)" } else { "" }
        );
    }
}

fn header_number(text: &str, key: &str) -> Option<u64> {
    text.lines()
        .filter_map(|l| l.strip_prefix('#'))
        .find_map(|l| l.trim().strip_prefix(key)?.trim().parse().ok())
}

fn main() -> Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (Some(map), Some(preset)) = (args.first(), args.get(1)) else {
        bail!("usage: colony_trace MAP PRESET [RULE] [SEED] [KEY=VALUE...]");
    };
    let mut rule = DiagonalRule::NoCornerCutting;
    let mut seed = 0u64;
    let mut overrides = Vec::new();
    for a in &args[2..] {
        match a.as_str() {
            "no-corner-cutting" => rule = DiagonalRule::NoCornerCutting,
            "corner-cutting" => rule = DiagonalRule::CornerCutting,
            kv if kv.contains('=') => {
                let (k, v) = kv.split_once('=').context("KEY=VALUE")?;
                overrides.push((k.to_string(), v.to_string()));
            }
            n => seed = n.parse().with_context(|| format!("`{n}` is not a seed"))?,
        }
    }
    let path = PathBuf::from(map);
    let grid = read_matrix(&path)?;
    let text = std::fs::read_to_string(&path).with_context(|| format!("reading {map}"))?;
    let (w, h) = (grid.width(), grid.height());
    let s = header_number(&text, "start-cell:").unwrap_or(1);
    let g = header_number(&text, "goal-cell:").unwrap_or((w * h) as u64);
    let start = coord_from_paper_number(w, h, s).with_context(|| format!("{map}: start-cell"))?;
    let goal = coord_from_paper_number(w, h, g).with_context(|| format!("{map}: goal-cell"))?;
    let planner = AcoPlanner::preset(preset, &overrides)?;
    let request = PlanRequest::new(&grid, start, goal).with_diagonal(rule);
    let mut trace = Trace::default();
    let outcome = planner.plan(&request, seed, &mut trace)?;
    let (lo, hi) = trace.mean_range.unwrap_or((f64::NAN, f64::NAN));
    println!(
        "\n{map}, {preset}, {rule}, seed {seed}: best {:.3}; mean ant length {lo:.1}-{hi:.1}; \
         the iteration-best path repeated in {} of {} iterations; best so far last improved \
         at k = {}",
        outcome.length_m, trace.repeats, trace.compared, trace.last_improvement
    );
    Ok(())
}
