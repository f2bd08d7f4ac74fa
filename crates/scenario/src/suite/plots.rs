//! SVG plots of a suite's results (drawn by [`crate::plots`]): each plan scenario's map with every
//! planner's best path (like the paper's Figs 16, 18, 20, 22, 24) and its convergence curves
//! (Figs 17, 19, 21, 23); each drive scenario's planned and executed trajectories over the map,
//! and speed and power over time for one run.
//!
//! What is drawn comes from the rows alone ([`best_paths`], [`convergence_means`]), so a test
//! can check the drawn polylines against `results.json`.

use std::path::{Path, PathBuf};

use antnav_grid::OccupancyGrid;

use crate::plots::{self, Curve, Xy};

use super::SuiteError;
use super::results::{ResultsSet, Row, ScenarioMeta};

/// A polyline over a map: legend label (empty: none), colour index, points (m), width (px).
type MapLine = (String, usize, Vec<Xy>, u32);

/// The best path of each planner of `meta` over `rows`: the shortest, and among equally short
/// the one with fewest turns (the paper's "optimal path"); planners without a path are left
/// out.
pub fn best_paths<'a>(meta: &ScenarioMeta, rows: &[&'a Row]) -> Vec<(String, &'a Row)> {
    let mut out = Vec::new();
    for p in &meta.planners {
        let mut best: Option<&Row> = None;
        for r in rows.iter().filter(|r| &r.planner == p && r.ok) {
            let (Some(l), Some(t)) = (r.length_m, r.turns) else {
                continue;
            };
            if best.is_none_or(|b| {
                l < b.length_m.unwrap_or(f64::INFINITY)
                    || (Some(l) == b.length_m && Some(t) < b.turns)
            }) {
                best = Some(r);
            }
        }
        if let Some(b) = best {
            out.push((p.clone(), b));
        }
    }
    out
}

/// The mean best-so-far length per iteration of each colony planner (means over the runs
/// that have a value at that iteration), `(iteration from 1, mean m)`.
pub fn convergence_means(meta: &ScenarioMeta, rows: &[&Row]) -> Vec<(String, Vec<(f64, f64)>)> {
    let mut out = Vec::new();
    for p in &meta.planners {
        let curves: Vec<&Vec<Option<f64>>> = rows
            .iter()
            .filter(|r| &r.planner == p && !r.convergence_curve_m.is_empty())
            .map(|r| &r.convergence_curve_m)
            .collect();
        let len = curves.iter().map(|c| c.len()).max().unwrap_or(0);
        if len == 0 {
            continue;
        }
        let mut points = Vec::with_capacity(len);
        for i in 0..len {
            let v: Vec<f64> = curves
                .iter()
                .filter_map(|c| c.get(i).copied().flatten())
                .collect();
            if !v.is_empty() {
                points.push(((i + 1) as f64, v.iter().sum::<f64>() / v.len() as f64));
            }
        }
        out.push((p.clone(), points));
    }
    out
}

fn plot_err(e: crate::plots::PlotError) -> SuiteError {
    SuiteError::Plot {
        path: e.path,
        message: e.message,
    }
}

/// Draws `grid` and the polylines `lines` with the start and goal markers into `path`.
fn map_plot(
    path: &Path,
    title: &str,
    grid: &OccupancyGrid,
    lines: &[MapLine],
    endpoints: &[(Xy, Xy)],
) -> Result<(), SuiteError> {
    let lines: Vec<plots::MapLine> = lines
        .iter()
        .map(|(label, colour, points_m, width_px)| plots::MapLine {
            label: label.clone(),
            colour: *colour,
            points_m: points_m.clone(),
            width_px: *width_px,
        })
        .collect();
    plots::map_plot(
        path,
        &plots::MapPlot {
            title,
            grid,
            inflated: None,
            lines: &lines,
            endpoints,
            endpoint_labels: ["start", "goal"],
        },
    )
    .map_err(plot_err)
}

fn curves_plot(
    path: &Path,
    title: &str,
    x_desc: &str,
    y_desc: &str,
    series: &[Curve],
) -> Result<(), SuiteError> {
    plots::curves_plot(path, title, x_desc, y_desc, series).map_err(plot_err)
}

/// The row whose speed and power a drive scenario plots: the first run marked for recording
/// that reached its goal, else the first that reached it, else the first with a trajectory.
pub fn speed_power_row<'a>(rows: &[&'a Row]) -> Option<&'a Row> {
    let with = |f: &dyn Fn(&Row) -> bool| {
        rows.iter()
            .copied()
            .find(|r| !r.executed.is_empty() && f(r))
    };
    with(&|r| r.record && r.ok)
        .or_else(|| with(&|r| r.ok))
        .or_else(|| with(&|_| true))
}

/// Draws every plot of `results` into `dir`, `grids[i]` being scenario i's grid; returns the
/// file names of each scenario's plots.
pub fn draw_all(
    results: &ResultsSet,
    grids: &[&OccupancyGrid],
    dir: &Path,
) -> Result<Vec<(String, Vec<String>)>, SuiteError> {
    let mut out = Vec::new();
    for (meta, grid) in results.scenarios.iter().zip(grids) {
        let rows: Vec<&Row> = results
            .rows
            .iter()
            .filter(|r| r.scenario == meta.name)
            .collect();
        let mut files = Vec::new();
        let file = |suffix: &str| -> (String, PathBuf) {
            let name = format!("{}-{suffix}.svg", meta.name);
            let p = dir.join(&name);
            (name, p)
        };
        let planner_index = |p: &str| meta.planners.iter().position(|q| q == p).unwrap_or(0);
        if meta.kind == "plan" {
            let best = best_paths(meta, &rows);
            if !best.is_empty() {
                let lines: Vec<_> = best
                    .iter()
                    .map(|(p, r)| {
                        (
                            format!(
                                "{p} ({:.3} m, {} turns)",
                                r.length_m.unwrap_or(f64::NAN),
                                r.turns.unwrap_or(0)
                            ),
                            planner_index(p),
                            r.path_world_m
                                .iter()
                                .map(|q| (q[0], q[1]))
                                .collect::<Vec<_>>(),
                            2,
                        )
                    })
                    .collect();
                let ends: Vec<_> = best
                    .first()
                    .and_then(|(_, r)| Some((*r.path_world_m.first()?, *r.path_world_m.last()?)))
                    .map(|(s, g): ([f64; 2], [f64; 2])| vec![((s[0], s[1]), (g[0], g[1]))])
                    .unwrap_or_default();
                let (name, path) = file("paths");
                map_plot(
                    &path,
                    &format!("{}: best path per planner", meta.name),
                    grid,
                    &lines,
                    &ends,
                )?;
                files.push(name);
            }
            let curves = convergence_means(meta, &rows);
            if !curves.is_empty() {
                let series: Vec<_> = curves
                    .into_iter()
                    .map(|(p, pts)| {
                        let i = planner_index(&p);
                        (p, i, pts)
                    })
                    .collect();
                let (name, path) = file("convergence");
                curves_plot(
                    &path,
                    &format!("{}: best-so-far length, mean over runs", meta.name),
                    "iteration",
                    "path length (m)",
                    &series,
                )?;
                files.push(name);
            }
        } else {
            let mut lines = Vec::new();
            let mut ends = Vec::new();
            for r in rows.iter().filter(|r| r.run == 0) {
                let i = planner_index(&r.planner);
                let first_of_planner = !lines.iter().any(|(_, c, _, _): &MapLine| *c == i);
                let tag = |what: &str| {
                    if first_of_planner {
                        format!("{} {what}", r.planner)
                    } else {
                        String::new()
                    }
                };
                if !r.path_world_m.is_empty() {
                    lines.push((
                        tag("planned"),
                        i,
                        r.path_world_m.iter().map(|q| (q[0], q[1])).collect(),
                        1,
                    ));
                }
                if !r.executed.is_empty() {
                    lines.push((
                        tag("executed"),
                        i,
                        r.executed.iter().map(|s| (s[1], s[2])).collect(),
                        3,
                    ));
                    let a = r.executed[0];
                    let b = r.executed[r.executed.len() - 1];
                    ends.push(((a[1], a[2]), (b[1], b[2])));
                }
            }
            if !lines.is_empty() {
                let (name, path) = file("trajectories");
                map_plot(
                    &path,
                    &format!("{}: planned (thin) and executed (thick)", meta.name),
                    grid,
                    &lines,
                    &ends,
                )?;
                files.push(name);
            }
            if let Some(r) = speed_power_row(&rows) {
                let speed: Vec<(f64, f64)> = r.executed.iter().map(|s| (s[0], s[3])).collect();
                let power: Vec<(f64, f64)> = r.executed.iter().map(|s| (s[0], s[4])).collect();
                let what = format!(
                    "{} {} {}",
                    meta.name,
                    r.planner,
                    r.pair.as_deref().unwrap_or("")
                );
                let (name, path) = file("speed");
                curves_plot(
                    &path,
                    &format!("{what}: forward speed"),
                    "time (s)",
                    "speed (m/s)",
                    &[("speed".into(), 1, speed)],
                )?;
                files.push(name);
                let (name, path) = file("power");
                curves_plot(
                    &path,
                    &format!("{what}: electrical power"),
                    "time (s)",
                    "power (W)",
                    &[("power".into(), 0, power)],
                )?;
                files.push(name);
            }
        }
        out.push((meta.name.clone(), files));
    }
    Ok(out)
}
