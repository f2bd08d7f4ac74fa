//! SVG plots of a suite's results (drawn by [`crate::plots`]): each plan scenario's map with every
//! planner's best path (like the paper's Figs 16, 18, 20, 22, 24) and its convergence curves
//! (Figs 17, 19, 21, 23); each drive scenario's planned and executed trajectories over the map,
//! and speed and power over time for one run.
//!
//! What is drawn comes from the rows alone ([`best_paths`], [`convergence_means`]), so a test
//! can check the drawn polylines against `results.json`.

use std::path::{Path, PathBuf};

use antnav_grid::OccupancyGrid;
use antnav_world::World;

use crate::plots::{self, Line, Xy, planner_colour};

use super::SuiteError;
use super::results::{ResultsSet, Row, ScenarioMeta};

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

/// Draws `map` (its world's true shapes where it has one) and the polylines `lines` with the
/// start and goal markers into `path`.
fn map_plot(
    path: &Path,
    title: &str,
    map: &ScenarioMap<'_>,
    lines: &[Line],
    endpoints: &[(Xy, Xy)],
) -> Result<(), SuiteError> {
    plots::map_plot(
        path,
        &plots::MapPlot {
            title,
            grid: map.grid,
            world: map.world,
            inflated: None,
            lines,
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
    series: &[Line],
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

/// What a scenario's plots draw under the paths: its grid, and the world it was rasterised
/// from if it has one (drawn as its true shapes).
#[derive(Debug, Clone, Copy)]
pub struct ScenarioMap<'a> {
    /// The grid (plan scenarios: the planning grid; drive: the world's raster).
    pub grid: &'a OccupancyGrid,
    /// The world, if the scenario has one.
    pub world: Option<&'a World>,
}

/// Draws every plot of `results` into `dir`, `maps[i]` being scenario i's map; returns the
/// file names of each scenario's plots.
pub fn draw_all(
    results: &ResultsSet,
    maps: &[ScenarioMap<'_>],
    dir: &Path,
) -> Result<Vec<(String, Vec<String>)>, SuiteError> {
    let mut out = Vec::new();
    for (meta, map) in results.scenarios.iter().zip(maps) {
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
        if meta.kind == "plan" {
            let best = best_paths(meta, &rows);
            if !best.is_empty() {
                let lines: Vec<_> = best
                    .iter()
                    .map(|(p, r)| {
                        Line::new(
                            format!(
                                "{p} ({:.3} m, {} turns)",
                                r.length_m.unwrap_or(f64::NAN),
                                r.turns.unwrap_or(0)
                            ),
                            planner_colour(p),
                            r.path_world_m.iter().map(|q| (q[0], q[1])).collect(),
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
                    map,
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
                        let c = planner_colour(&p);
                        Line::new(p, c, pts, 2)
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
                let c = planner_colour(&r.planner);
                let first_of_planner = !lines.iter().any(|l: &Line| l.colour == c);
                let tag = |what: &str| {
                    if first_of_planner {
                        format!("{} {what}", r.planner)
                    } else {
                        String::new()
                    }
                };
                if !r.path_world_m.is_empty() {
                    lines.push(Line::new(
                        tag("planned"),
                        c,
                        r.path_world_m.iter().map(|q| (q[0], q[1])).collect(),
                        1,
                    ));
                }
                if !r.executed.is_empty() {
                    lines.push(Line::new(
                        tag("executed"),
                        c,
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
                    map,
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
                    &[Line::new("speed", planner_colour(&r.planner), speed, 2)],
                )?;
                files.push(name);
                let (name, path) = file("power");
                curves_plot(
                    &path,
                    &format!("{what}: electrical power"),
                    "time (s)",
                    "power (W)",
                    &[Line::new("power", planner_colour(&r.planner), power, 2)],
                )?;
                files.push(name);
            }
        }
        out.push((meta.name.clone(), files));
    }
    Ok(out)
}
