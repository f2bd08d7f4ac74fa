//! The report's verdict: which planner to use on what, read off the same figures the report's
//! tables print (so a reader can check every number against them), with the caveat that it
//! holds for this suite's maps and seeds.
//!
//! - Plan scenarios: the planners at the optimum in every run, and the fastest of them by
//!   median compute time (the table's "hits of optimum" and "median time" columns).
//! - Drive scenarios: among the planners that reached every goal, the spread of their mean
//!   executed length and measured energy, and the range of their median planning times (the
//!   "Per planner" table); the planner to drive with is the fastest to plan among those within
//!   [`ENERGY_TOLERANCE`] of the least energy.

use std::fmt::Write;

use antnav_metrics::summary::Spread;

use super::report::plan_stats;
use super::results::{ResultsSet, Row, ScenarioMeta};

/// Planners whose mean measured energy is within this fraction of the least are counted as
/// equally good to drive with: below it, the differences are smaller than a seed or a pair
/// changes them.
pub const ENERGY_TOLERANCE: f64 = 0.01;

/// One planner's figures in a drive scenario (the report's "Per planner" table).
#[derive(Debug, Clone, PartialEq)]
pub struct DriveSummary {
    /// The planner.
    pub planner: String,
    /// Runs that reached the goal.
    pub reached: usize,
    /// Runs.
    pub runs: usize,
    /// Mean executed length over the runs that reached the goal, m.
    pub executed_m: Option<f64>,
    /// Mean measured energy over the same runs, J.
    pub energy_j: Option<f64>,
    /// Mean travel time over the same runs, s.
    pub travel_s: Option<f64>,
    /// Median planning compute time over every run, s.
    pub planning_s: Option<f64>,
}

/// The median of `v` (`None` when empty).
pub fn median(mut v: Vec<f64>) -> Option<f64> {
    if v.is_empty() {
        return None;
    }
    v.sort_by(f64::total_cmp);
    let n = v.len();
    Some(if n % 2 == 1 {
        v[n / 2]
    } else {
        (v[n / 2 - 1] + v[n / 2]) / 2.0
    })
}

/// The figures of `planner` over `rows` (the rows of one drive scenario).
pub fn drive_summary(planner: &str, rows: &[&Row]) -> DriveSummary {
    let mine: Vec<&&Row> = rows.iter().filter(|r| r.planner == planner).collect();
    let ok: Vec<_> = mine
        .iter()
        .filter_map(|r| r.drive.as_ref().filter(|d| d.reached_goal))
        .collect();
    let mean = |g: &dyn Fn(&super::results::DriveFields) -> f64| {
        let v: Vec<f64> = ok.iter().map(|d| g(d)).collect();
        Spread::of(&v).map(|s| s.mean)
    };
    DriveSummary {
        planner: planner.to_string(),
        reached: ok.len(),
        runs: mine.len(),
        executed_m: mean(&|d| d.executed_length_m),
        energy_j: mean(&|d| d.energy_j),
        travel_s: mean(&|d| d.travel_time_s),
        planning_s: median(
            mine.iter()
                .filter_map(|r| r.drive.as_ref().map(|d| d.planning_time_s))
                .collect(),
        ),
    }
}

/// `100 (max − min) / min` of `v`, %.
fn spread_pct(v: &[f64]) -> f64 {
    let lo = v.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    if lo > 0.0 {
        100.0 * (hi - lo) / lo
    } else {
        0.0
    }
}

/// Seconds as the drive tables print them, with a unit that keeps three figures.
pub fn secs(s: f64) -> String {
    if s < 0.01 {
        format!("{:.2} ms", 1e3 * s)
    } else {
        format!("{s:.2} s")
    }
}

fn plan_line(out: &mut String, meta: &ScenarioMeta, rows: &[&Row]) {
    let stats: Vec<_> = meta.planners.iter().map(|p| plan_stats(p, rows)).collect();
    let optimum = rows.iter().find_map(|r| r.optimum_m);
    let always: Vec<_> = stats
        .iter()
        .filter(|s| s.runs > 0 && s.optimum_hits == Some(s.runs))
        .collect();
    let mut line = format!("- **Planning, `{}`**", meta.name);
    if let Some(o) = optimum {
        let _ = write!(line, " (optimum {o:.3} m)");
    }
    line.push_str(": ");
    if always.is_empty() {
        let best = stats
            .iter()
            .max_by(|a, b| {
                a.optimum_hits.cmp(&b.optimum_hits).then(
                    b.length_m
                        .map(|l| l.mean)
                        .unwrap_or(f64::INFINITY)
                        .total_cmp(&a.length_m.map(|l| l.mean).unwrap_or(f64::INFINITY)),
                )
            })
            .map(|s| s.planner.as_str())
            .unwrap_or("–");
        let _ = write!(
            line,
            "no planner reaches the optimum in every run; the most often: **{best}**."
        );
    } else {
        let fastest = always
            .iter()
            .min_by(|a, b| {
                a.median_compute_time_s
                    .unwrap_or(f64::INFINITY)
                    .total_cmp(&b.median_compute_time_s.unwrap_or(f64::INFINITY))
            })
            .map(|s| s.planner.as_str())
            .unwrap_or("–");
        let list: Vec<String> = always
            .iter()
            .map(|s| {
                format!(
                    "{} ({} ms)",
                    s.planner,
                    s.median_compute_time_s
                        .map_or("–".into(), |t| format!("{:.2}", 1e3 * t))
                )
            })
            .collect();
        let _ = write!(
            line,
            "at the optimum in every run: {} (median compute time). The shortest path, fastest: **{fastest}**.",
            list.join(", ")
        );
        let never: Vec<String> = stats
            .iter()
            .filter(|s| s.optimum_hits == Some(0))
            .map(|s| {
                let gap = match (s.length_m, optimum) {
                    (Some(l), Some(o)) if o > 0.0 => {
                        format!(" (best {:+.1} %)", 100.0 * (l.best - o) / o)
                    }
                    _ => String::new(),
                };
                format!("{}{gap}", s.planner)
            })
            .collect();
        if !never.is_empty() {
            let _ = write!(line, " Never at it: {}.", never.join(", "));
        }
    }
    let _ = writeln!(out, "{line}");
}

fn drive_line(out: &mut String, meta: &ScenarioMeta, rows: &[&Row]) {
    let sums: Vec<DriveSummary> = meta
        .planners
        .iter()
        .map(|p| drive_summary(p, rows))
        .collect();
    let mut line = format!("- **Driving, `{}`**: ", meta.name);
    let missed: Vec<String> = sums
        .iter()
        .filter(|s| s.reached < s.runs)
        .map(|s| format!("{} reached {}/{}", s.planner, s.reached, s.runs))
        .collect();
    let full: Vec<&DriveSummary> = sums
        .iter()
        .filter(|s| s.runs > 0 && s.reached == s.runs)
        .collect();
    if !missed.is_empty() {
        let _ = write!(line, "{}; ", missed.join(", "));
    }
    match full.as_slice() {
        [] => {
            let _ = write!(
                line,
                "no planner reached every goal, so none is recommended here (the failures are listed at the end)."
            );
        }
        [one] if sums.len() == 1 => {
            let _ = write!(
                line,
                "one planner, {}, reached every goal ({:.3} m, {:.2} J mean): nothing to compare.",
                one.planner,
                one.executed_m.unwrap_or(f64::NAN),
                one.energy_j.unwrap_or(f64::NAN)
            );
        }
        _ => {
            let lengths: Vec<f64> = full.iter().filter_map(|s| s.executed_m).collect();
            let energies: Vec<f64> = full.iter().filter_map(|s| s.energy_j).collect();
            let least_j = energies.iter().copied().fold(f64::INFINITY, f64::min);
            let good: Vec<&&DriveSummary> = full
                .iter()
                .filter(|s| {
                    s.energy_j
                        .is_some_and(|e| e <= least_j * (1.0 + ENERGY_TOLERANCE))
                })
                .collect();
            let pick = good
                .iter()
                .min_by(|a, b| {
                    a.planning_s
                        .unwrap_or(f64::INFINITY)
                        .total_cmp(&b.planning_s.unwrap_or(f64::INFINITY))
                })
                .map(|s| s.planner.as_str())
                .unwrap_or("–");
            let planning: Vec<(f64, &str)> = full
                .iter()
                .filter_map(|s| s.planning_s.map(|t| (t, s.planner.as_str())))
                .collect();
            let fastest = planning.iter().min_by(|a, b| a.0.total_cmp(&b.0));
            let slowest = planning.iter().max_by(|a, b| a.0.total_cmp(&b.0));
            let names: Vec<&str> = full.iter().map(|s| s.planner.as_str()).collect();
            let _ = write!(
                line,
                "{} reached every goal and, after post-processing ({}), drive within {:.1} % of each other in mean length ({:.3}–{:.3} m) and {:.1} % in mean measured energy ({:.2}–{:.2} J)",
                names.join(", "),
                meta.post,
                spread_pct(&lengths),
                lengths.iter().copied().fold(f64::INFINITY, f64::min),
                lengths.iter().copied().fold(f64::NEG_INFINITY, f64::max),
                spread_pct(&energies),
                least_j,
                energies.iter().copied().fold(f64::NEG_INFINITY, f64::max),
            );
            if let (Some(f), Some(s)) = (fastest, slowest) {
                let _ = write!(
                    line,
                    ", while their median planning time runs from {} ({}) to {} ({})",
                    secs(f.0),
                    f.1,
                    secs(s.0),
                    s.1
                );
            }
            let _ = write!(
                line,
                ". To drive with here: **{pick}**, the fastest to plan of those within {:.0} % of the least energy.",
                100.0 * ENERGY_TOLERANCE
            );
        }
    }
    let _ = writeln!(out, "{line}");
}

/// The verdict section of `results`' report (empty when the suite has no scenario).
pub fn render(results: &ResultsSet) -> String {
    let mut out = String::new();
    if results.scenarios.is_empty() {
        return out;
    }
    let _ = writeln!(out, "## Verdict\n");
    let _ = writeln!(
        out,
        "Read off the tables below (plan: \"hits of optimum\" and \"median time\"; drive: \"Per planner\"). It holds for this suite's maps, pairs and seeds: for other maps, run a suite of them (format: docs/suites.md in the repository).\n"
    );
    for meta in &results.scenarios {
        let rows: Vec<&Row> = results
            .rows
            .iter()
            .filter(|r| r.scenario == meta.name)
            .collect();
        if meta.kind == "plan" {
            plan_line(&mut out, meta, &rows);
        } else {
            drive_line(&mut out, meta, &rows);
        }
    }
    let _ = writeln!(out);
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Outcome;

    /// A drive row of `planner` on `pair`.
    fn row(
        planner: &str,
        pair: &str,
        reached: bool,
        length_m: f64,
        energy_j: f64,
        plan_s: f64,
    ) -> Row {
        let mut d = crate::run::score::no_path_result(
            if reached {
                Outcome::Reached
            } else {
                Outcome::Stalled
            },
            0.1,
            plan_s,
        );
        d.reached_goal = reached;
        d.executed_length_m = length_m;
        d.energy_j = energy_j;
        d.travel_time_s = length_m / 0.2;
        Row {
            job: 0,
            scenario: "s".into(),
            kind: "drive".into(),
            planner: planner.into(),
            seed: 1,
            run: 0,
            diagonal: "no-corner-cutting".into(),
            world: "w".into(),
            pair: Some(pair.into()),
            record: false,
            recording: None,
            ok: reached,
            error: None,
            length_m: None,
            turns: None,
            optimum_m: None,
            gap_pct: None,
            convergence_best_so_far: None,
            convergence_settled: None,
            iterations: None,
            compute_time_s: None,
            drive: Some(d),
            path_world_m: Vec::new(),
            convergence_curve_m: Vec::new(),
            executed: Vec::new(),
        }
    }

    fn meta(planners: &[&str]) -> ScenarioMeta {
        ScenarioMeta {
            name: "s".into(),
            kind: "drive".into(),
            world: "w".into(),
            planners: planners.iter().map(|p| p.to_string()).collect(),
            set: Vec::new(),
            runs: 1,
            seed: 1,
            diagonal: "no-corner-cutting".into(),
            post: "smooth".into(),
            record: false,
            grid: (10, 10, 0.05),
            table: None,
            paper: Vec::new(),
            paper_optimum_m: None,
            note: None,
        }
    }

    fn verdict(rows: &[Row], planners: &[&str]) -> String {
        let refs: Vec<&Row> = rows.iter().collect();
        let mut out = String::new();
        drive_line(&mut out, &meta(planners), &refs);
        out
    }

    #[test]
    fn the_fastest_planner_within_one_percent_of_the_least_energy_is_picked() {
        // b plans slower and saves 0.5 % energy: a, the faster, is as good.
        let rows = [
            row("a", "p", true, 10.0, 100.0, 0.001),
            row("b", "p", true, 10.1, 99.5, 0.5),
        ];
        let v = verdict(&rows, &["a", "b"]);
        assert!(v.contains("To drive with here: **a**"), "{v}");
        assert!(
            v.contains("within 1.0 % of each other in mean length (10.000–10.100 m)"),
            "{v}"
        );
        assert!(
            v.contains("0.5 % in mean measured energy (99.50–100.00 J)"),
            "{v}"
        );
        assert!(v.contains("from 1.00 ms (a) to 0.50 s (b)"), "{v}");
        // b saves 5 %: it is worth its planning time.
        let rows = [
            row("a", "p", true, 10.0, 100.0, 0.001),
            row("b", "p", true, 10.1, 95.0, 0.5),
        ];
        assert!(verdict(&rows, &["a", "b"]).contains("**b**"));
    }

    #[test]
    fn a_planner_that_missed_a_goal_is_named_and_not_picked() {
        let rows = [
            row("a", "p", true, 10.0, 100.0, 0.001),
            row("a", "q", false, 3.0, 20.0, 0.001),
            row("b", "p", true, 10.0, 100.5, 0.5),
            row("b", "q", true, 12.0, 110.0, 0.5),
        ];
        let v = verdict(&rows, &["a", "b"]);
        assert!(v.contains("a reached 1/2"), "{v}");
        assert!(v.contains("**b**"), "{v}");
        // The figures are the per-planner table's: b's means over its two runs.
        let b = drive_summary("b", &rows.iter().collect::<Vec<_>>());
        assert_eq!(b.executed_m, Some(11.0));
        assert_eq!(b.energy_j, Some(105.25));
        assert_eq!(b.planning_s, Some(0.5));
    }

    #[test]
    fn medians_and_spreads() {
        assert_eq!(median(vec![3.0, 1.0, 2.0]), Some(2.0));
        assert_eq!(median(vec![4.0, 1.0, 2.0, 3.0]), Some(2.5));
        assert_eq!(median(Vec::new()), None);
        assert!((spread_pct(&[100.0, 101.3, 100.5]) - 1.3).abs() < 1e-9);
        assert_eq!(secs(0.0004), "0.40 ms");
        assert_eq!(secs(0.54), "0.54 s");
    }
}
