//! `report.md`: the paper's table shapes for plan scenarios, planned versus executed for drive
//! scenarios, the paper's figures beside ours, and every failure with its reason. Every figure
//! is computed from the rows of the results set it is given.

use std::fmt::Write;

use antnav_metrics::summary::{RunSample, RunSummary, Spread};
use antnav_planners::Convergence;

use super::results::{ResultsSet, Row, ScenarioMeta};

fn f(v: Option<f64>, p: usize) -> String {
    v.map_or("–".to_string(), |v| format!("{v:.p$}"))
}

/// The paper's table columns of `planner` over `rows` (rows of one plan scenario), by the
/// aggregation `antnav plan` uses ([`RunSummary::from_samples`]).
pub fn plan_stats(planner: &str, rows: &[&Row]) -> RunSummary {
    let samples: Vec<RunSample> = rows
        .iter()
        .filter(|r| r.planner == planner)
        .map(|r| RunSample {
            length_m: r.length_m,
            turns: r.turns,
            convergence: r.iterations.map(|_| Convergence {
                best_so_far_reached: r.convergence_best_so_far,
                iteration_best_settled: r.convergence_settled,
            }),
            compute_time_s: r.compute_time_s.unwrap_or(0.0),
            error: r.error.clone(),
        })
        .collect();
    let optimum = rows
        .iter()
        .filter(|r| r.planner == planner)
        .find_map(|r| r.optimum_m);
    RunSummary::from_samples(planner, &samples, optimum)
}

fn plan_section(out: &mut String, meta: &ScenarioMeta, rows: &[&Row]) {
    let optimum = rows.iter().find_map(|r| r.optimum_m);
    let _ = writeln!(
        out,
        "Map `{}` ({}x{} cells of {} m), {}, {} run(s) per planner from seed {}{}. Dijkstra optimum: {}.\n",
        meta.world,
        meta.grid.0,
        meta.grid.1,
        meta.grid.2,
        meta.diagonal,
        meta.runs,
        meta.seed,
        if meta.set.is_empty() {
            String::new()
        } else {
            format!(", overrides `{}`", meta.set.join("`, `"))
        },
        f(optimum, 3)
    );
    let _ = writeln!(
        out,
        "| planner | best (m) | mean (m) | std (m) | worst (m) | hits of optimum | convergence best | convergence mean | turns | median time (ms) | success |"
    );
    let _ = writeln!(
        out,
        "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"
    );
    for p in &meta.planners {
        let s = plan_stats(p, rows);
        let l = s.length_m;
        let _ = writeln!(
            out,
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {}/{} |",
            s.planner,
            f(l.map(|x| x.best), 3),
            f(l.map(|x| x.mean), 3),
            f(l.map(|x| x.std), 3),
            f(s.worst_length_m, 3),
            s.optimum_hits
                .map_or("–".into(), |h| format!("{h}/{}", s.runs)),
            f(s.convergence_best_so_far.map(|c| c.best), 0),
            f(s.convergence_best_so_far.map(|c| c.mean), 1),
            s.best_path_turns.map_or("–".into(), |t| t.to_string()),
            f(s.median_compute_time_s.map(|t| 1e3 * t), 2),
            s.successes,
            s.runs
        );
    }
    let _ = writeln!(
        out,
        "\nConvergence: the first iteration at which the best-so-far length reaches its final value (colonies only); std is the sample deviation (n − 1); turns are those of the best path; time is the median compute time per run (the runs of a suite share the machine's cores).\n"
    );
    if !meta.paper.is_empty() {
        paper_plan_table(out, meta, rows, optimum);
    }
    if let Some(note) = &meta.note {
        let _ = writeln!(out, "{note}\n");
    }
}

/// `100 (value − optimum) / optimum`.
fn gap_pct(value: Option<f64>, optimum: Option<f64>) -> String {
    match (value, optimum) {
        (Some(v), Some(o)) if o > 0.0 => format!("{:+.1}%", 100.0 * (v - o) / o),
        _ => "–".into(),
    }
}

/// The paper's rows beside ours. Our maps are not the paper's, so lengths are also compared
/// through each map's own optimum (the paper's `paper_optimum_m`, our Dijkstra's).
fn paper_plan_table(out: &mut String, meta: &ScenarioMeta, rows: &[&Row], optimum: Option<f64>) {
    let _ = writeln!(
        out,
        "The paper's {} beside ours. Lengths differ with the map; \"vs optimum\" is each best length against its own map's optimum (paper: {} m; ours: Dijkstra's, {} m).\n",
        meta.table.as_deref().unwrap_or("figures"),
        f(meta.paper_optimum_m, 3),
        f(optimum, 3)
    );
    let _ = writeln!(
        out,
        "| planner | paper best (m) | ours best (m) | paper mean (m) | ours mean (m) | paper best vs optimum | ours best vs optimum | paper convergence (best / mean) | ours (best / mean) | paper turns | ours turns |"
    );
    let _ = writeln!(
        out,
        "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"
    );
    for pr in &meta.paper {
        let pc = format!("{} / {}", f(pr.convergence, 0), f(pr.convergence_mean, 1));
        if !meta.planners.contains(&pr.planner) {
            let _ = writeln!(
                out,
                "| {} | {} | not available yet | {} | not available yet | {} | not available yet | {} | not available yet | {} | not available yet |",
                pr.planner,
                f(pr.best_m, 3),
                f(pr.mean_m, 3),
                gap_pct(pr.best_m, meta.paper_optimum_m),
                pc,
                f(pr.turns, 0)
            );
            continue;
        }
        let s = plan_stats(&pr.planner, rows);
        let _ = writeln!(
            out,
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} / {} | {} | {} |",
            pr.planner,
            f(pr.best_m, 3),
            f(s.length_m.map(|l| l.best), 3),
            f(pr.mean_m, 3),
            f(s.length_m.map(|l| l.mean), 3),
            gap_pct(pr.best_m, meta.paper_optimum_m),
            gap_pct(s.length_m.map(|l| l.best), optimum),
            pc,
            f(s.convergence_best_so_far.map(|c| c.best), 0),
            f(s.convergence_best_so_far.map(|c| c.mean), 1),
            f(pr.turns, 0),
            s.best_path_turns.map_or("–".into(), |t| t.to_string())
        );
    }
    let _ = writeln!(out);
    for pr in meta
        .paper
        .iter()
        .filter(|pr| meta.planners.contains(&pr.planner))
    {
        let s = plan_stats(&pr.planner, rows);
        let _ = writeln!(
            out,
            "- `{}`: best length {} from our optimum against the paper's {} from its own; mean {} against {}; {} of {} runs at the optimum; mean convergence iteration {} against the paper's {}; best path turns {} against {}.",
            pr.planner,
            gap_pct(s.length_m.map(|l| l.best), optimum),
            gap_pct(pr.best_m, meta.paper_optimum_m),
            gap_pct(s.length_m.map(|l| l.mean), optimum),
            gap_pct(pr.mean_m, meta.paper_optimum_m),
            s.optimum_hits.unwrap_or(0),
            s.runs,
            f(s.convergence_best_so_far.map(|c| c.mean), 1),
            f(pr.convergence_mean.or(pr.convergence), 1),
            s.best_path_turns.map_or("–".into(), |t| t.to_string()),
            f(pr.turns, 0)
        );
    }
    let _ = writeln!(out);
}

/// The paper's driven rows (Table 12) beside our planned paths: the planner's grid path (what
/// the paper's lengths and turns count) and the post-processed path the robot drove.
fn paper_drive_table(out: &mut String, meta: &ScenarioMeta, rows: &[&Row]) {
    let _ = writeln!(
        out,
        "The paper's {} beside ours (the room layout and query are ours):\n",
        meta.table.as_deref().unwrap_or("figures")
    );
    let _ = writeln!(
        out,
        "| planner | paper best (m) | ours grid best (m) | paper mean (m) | ours grid mean (m) | ours smoothed mean (m) | paper turns | ours grid turns (best) |"
    );
    let _ = writeln!(out, "|---|---:|---:|---:|---:|---:|---:|---:|");
    for pr in &meta.paper {
        if !meta.planners.contains(&pr.planner) {
            let _ = writeln!(
                out,
                "| {} | {} | not available yet | {} | not available yet | not available yet | {} | not available yet |",
                pr.planner,
                f(pr.best_m, 3),
                f(pr.mean_m, 3),
                f(pr.turns, 0)
            );
            continue;
        }
        let mine: Vec<&&Row> = rows.iter().filter(|r| r.planner == pr.planner).collect();
        let grid: Vec<(f64, usize)> = mine
            .iter()
            .filter_map(|r| Some((r.length_m?, r.turns?)))
            .collect();
        let lengths: Vec<f64> = grid.iter().map(|m| m.0).collect();
        let smoothed: Vec<f64> = mine
            .iter()
            .filter_map(|r| r.drive.as_ref()?.planned_length_m)
            .collect();
        let best = grid.iter().copied().reduce(|a, b| {
            if b.0 < a.0 || (b.0 == a.0 && b.1 < a.1) {
                b
            } else {
                a
            }
        });
        let _ = writeln!(
            out,
            "| {} | {} | {} | {} | {} | {} | {} | {} |",
            pr.planner,
            f(pr.best_m, 3),
            f(best.map(|b| b.0), 3),
            f(pr.mean_m, 3),
            f(Spread::of(&lengths).map(|s| s.mean), 3),
            f(Spread::of(&smoothed).map(|s| s.mean), 3),
            f(pr.turns, 0),
            best.map_or("–".into(), |b| b.1.to_string())
        );
    }
    let _ = writeln!(out);
}

fn pct_err(measured: f64, analytic: Option<f64>) -> String {
    match analytic {
        Some(a) if measured != 0.0 => format!("{:+.1}%", 100.0 * (a - measured) / measured),
        _ => "–".into(),
    }
}

fn drive_section(out: &mut String, meta: &ScenarioMeta, rows: &[&Row]) {
    let _ = writeln!(
        out,
        "Pairs/world `{}` (grid {}x{} cells of {} m), {}, post-processing {}, {} run(s) from seed {}.\n",
        meta.world,
        meta.grid.0,
        meta.grid.1,
        meta.grid.2,
        meta.diagonal,
        meta.post,
        meta.runs,
        meta.seed
    );
    let _ = writeln!(
        out,
        "| planner | pair | seed | outcome | planning | raw (m / turns) | planned (m / turns) | executed (m) | cross-track mean / max (m) | travel (s) | rotation (s) | E measured (J) | E analytic (J) | E error | R measured | R analytic |"
    );
    let _ = writeln!(
        out,
        "|---|---|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"
    );
    for r in rows {
        match &r.drive {
            Some(d) => {
                let _ = writeln!(
                    out,
                    "| {} | {} | {} | {} | {} | {} / {} | {} / {} | {:.3} | {} / {} | {:.1} | {:.1} | {:.2} | {} | {} | {} | {} |",
                    r.planner,
                    r.pair.as_deref().unwrap_or("–"),
                    r.seed,
                    d.outcome,
                    super::verdict::secs(d.planning_time_s),
                    f(r.length_m, 3),
                    r.turns.map_or("–".into(), |t| t.to_string()),
                    f(d.planned_length_m, 3),
                    d.turns_planned.map_or("–".into(), |t| t.to_string()),
                    d.executed_length_m,
                    f(d.cross_track_mean_m, 3),
                    f(d.cross_track_max_m, 3),
                    d.travel_time_s,
                    d.rotation_time_s,
                    d.energy_j,
                    f(d.e_analytic_j, 2),
                    pct_err(d.energy_j, d.e_analytic_j),
                    f(d.r_measured, 3),
                    f(d.r_analytic, 3)
                );
            }
            None => {
                let _ = writeln!(
                    out,
                    "| {} | {} | {} | error | – | – | – | – | – | – | – | – | – | – | – | – |",
                    r.planner,
                    r.pair.as_deref().unwrap_or("–"),
                    r.seed
                );
            }
        }
    }
    let _ = writeln!(
        out,
        "\nPer planner (means over the runs that reached the goal):\n"
    );
    let _ = writeln!(
        out,
        "| planner | reached | median planning | planned (m) | executed (m) | cross-track mean (m) | travel (s) | E measured (J) | E analytic (J) | R measured | R analytic |"
    );
    let _ = writeln!(
        out,
        "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"
    );
    for p in &meta.planners {
        let mine: Vec<_> = rows.iter().filter(|r| &r.planner == p).collect();
        let ok: Vec<_> = mine
            .iter()
            .filter_map(|r| r.drive.as_ref().filter(|d| d.reached_goal))
            .collect();
        let mean = |g: &dyn Fn(&super::results::DriveFields) -> Option<f64>| {
            let v: Vec<f64> = ok.iter().filter_map(|d| g(d)).collect();
            Spread::of(&v).map(|s| s.mean)
        };
        let summary = super::verdict::drive_summary(p, rows);
        let _ = writeln!(
            out,
            "| {p} | {}/{} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
            ok.len(),
            mine.len(),
            summary
                .planning_s
                .map_or("–".to_string(), super::verdict::secs),
            f(mean(&|d| d.planned_length_m), 3),
            f(summary.executed_m, 3),
            f(mean(&|d| d.cross_track_mean_m), 3),
            f(summary.travel_s, 1),
            f(summary.energy_j, 2),
            f(mean(&|d| d.e_analytic_j), 2),
            f(mean(&|d| d.r_measured), 3),
            f(mean(&|d| d.r_analytic), 3)
        );
    }
    let _ = writeln!(
        out,
        "\nRaw: the planner's grid path (cell centres); planned: the post-processed path the tracker follows, from the exact start to the exact goal. Planning is the planner's compute time (wall clock; the suite's runs share the machine's cores). E measured is the servos' draw above standby (the motion energy basis: standby and the other electronics grow with the time alone and are not in E). E error = (analytic − measured) / measured. R (Eq. 31) measured takes the executed length, S, measured E and travel time; analytic takes the planned path and the calibrated Eq. 24–28.\n"
    );
    if !meta.paper.is_empty() {
        paper_drive_table(out, meta, rows);
    }
    if let Some(note) = &meta.note {
        let _ = writeln!(out, "{note}\n");
    }
}

/// The markdown report of `results`; `plots` lists the plot files (relative to the report)
/// of each scenario, grouped by pair.
pub fn render(results: &ResultsSet, plots: &[super::plots::ScenarioPlots]) -> String {
    let mut out = String::new();
    let _ = writeln!(out, "# Suite `{}`\n", results.suite);
    if let Some(d) = &results.description {
        let _ = writeln!(out, "{d}\n");
    }
    let ok = results.rows.iter().filter(|r| r.ok).count();
    let _ = writeln!(
        out,
        "Suite file `{}`: {} scenario(s), {} job(s), {} succeeded, {} failed; jobs' wall time {:.1} s.\n",
        results.suite_file,
        results.scenarios.len(),
        results.rows.len(),
        ok,
        results.rows.len() - ok,
        results.wall_time_s
    );
    out.push_str(&super::verdict::render(results));
    for meta in &results.scenarios {
        let rows: Vec<&Row> = results
            .rows
            .iter()
            .filter(|r| r.scenario == meta.name)
            .collect();
        let _ = writeln!(
            out,
            "## {} ({}{})\n",
            meta.name,
            meta.kind,
            meta.table
                .as_ref()
                .map(|t| format!(", after the paper's {t}"))
                .unwrap_or_default()
        );
        if meta.kind == "plan" {
            plan_section(&mut out, meta, &rows);
        } else {
            drive_section(&mut out, meta, &rows);
        }
        if let Some(p) = plots.iter().find(|p| p.scenario == meta.name) {
            for (label, files) in &p.groups {
                if !label.is_empty() {
                    let _ = writeln!(out, "### {label}\n");
                }
                // Side by side where the viewer allows: each plot is small.
                let images: Vec<String> = files
                    .iter()
                    .map(|f| format!("<img src=\"{f}\" alt=\"{f}\" width=\"49%\">"))
                    .collect();
                let _ = writeln!(out, "{}\n", images.join("\n"));
            }
        }
        if meta.record {
            let files: Vec<&str> = rows.iter().filter_map(|r| r.recording.as_deref()).collect();
            if files.is_empty() {
                let _ = writeln!(
                    out,
                    "Marked for recording (`record = true`): no recording was written in this run.\n"
                );
            } else {
                let _ = writeln!(
                    out,
                    "Recordings (MCAP, open in Foxglove with crates/record/layouts/antnav.foxglove-layout.json): {}\n",
                    files
                        .iter()
                        .map(|f| format!("[{f}]({f})"))
                        .collect::<Vec<_>>()
                        .join(", ")
                );
            }
        }
    }
    if !results.skipped.is_empty() {
        let _ = writeln!(out, "## Skipped\n");
        for (name, why) in &results.skipped {
            let _ = writeln!(
                out,
                "- `{name}`: {why} (optional data; the scenario runs when it is present)."
            );
        }
        let _ = writeln!(out);
    }
    let _ = writeln!(out, "## Failures\n");
    let failed: Vec<&Row> = results.rows.iter().filter(|r| !r.ok).collect();
    if failed.is_empty() {
        let _ = writeln!(out, "None: every run succeeded.");
    } else {
        let _ = writeln!(out, "| scenario | planner | pair | seed | reason |");
        let _ = writeln!(out, "|---|---|---|---:|---|");
        for r in failed {
            let _ = writeln!(
                out,
                "| {} | {} | {} | {} | {} |",
                r.scenario,
                r.planner,
                r.pair.as_deref().unwrap_or("–"),
                r.seed,
                r.error
                    .as_deref()
                    .unwrap_or("?")
                    .replace('|', "\\|")
                    .replace('\n', " ")
            );
        }
    }
    out
}
