//! SVG plots of a suite's results (drawn by [`crate::plots`]): each plan scenario's map with every
//! planner's best path (like the paper's Figs 16, 18, 20, 22, 24) and its convergence curves
//! (Figs 17, 19, 21, 23); for each pair of a drive scenario, run 0 of every planner: planned and
//! executed paths over the map, cross-track error, measured and commanded speed, and power over
//! time, each planner in its colour.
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

/// What a scenario's plots draw under the paths: its grid, and the world it was rasterised
/// from if it has one (drawn as its true shapes).
#[derive(Debug, Clone, Copy)]
pub struct ScenarioMap<'a> {
    /// The grid (plan scenarios: the planning grid; drive: the world's raster).
    pub grid: &'a OccupancyGrid,
    /// The world, if the scenario has one.
    pub world: Option<&'a World>,
}

/// The plot files of one scenario, in groups: a plan scenario's one group (label empty), a
/// drive scenario's one group per pair (labelled with the pair's name).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ScenarioPlots {
    /// The scenario.
    pub scenario: String,
    /// `(label, file names relative to the output folder)`.
    pub groups: Vec<(String, Vec<String>)>,
}

impl ScenarioPlots {
    /// Every file, in order.
    pub fn files(&self) -> impl Iterator<Item = &String> {
        self.groups.iter().flat_map(|(_, f)| f)
    }
}

/// Draws every plot of `results` into `dir`, `maps[i]` being scenario i's map; returns the
/// files of each scenario's plots.
pub fn draw_all(
    results: &ResultsSet,
    maps: &[ScenarioMap<'_>],
    dir: &Path,
) -> Result<Vec<ScenarioPlots>, SuiteError> {
    let mut out = Vec::new();
    for (meta, map) in results.scenarios.iter().zip(maps) {
        let rows: Vec<&Row> = results
            .rows
            .iter()
            .filter(|r| r.scenario == meta.name)
            .collect();
        let mut groups: Vec<(String, Vec<String>)> = Vec::new();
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
            // One group of small plots per pair: the paths over the map, then cross-track,
            // speed (measured and commanded) and power over time, one curve per planner.
            let mut pairs: Vec<Option<&str>> = Vec::new();
            for r in rows.iter().filter(|r| r.run == 0) {
                if !pairs.contains(&r.pair.as_deref()) {
                    pairs.push(r.pair.as_deref());
                }
            }
            for pair in pairs {
                let of_pair: Vec<&Row> = rows
                    .iter()
                    .copied()
                    .filter(|r| r.run == 0 && r.pair.as_deref() == pair)
                    .collect();
                let stem = match pair {
                    Some(p) => format!("{}-{p}", meta.name),
                    None => meta.name.clone(),
                };
                let what =
                    pair.map_or_else(|| meta.name.clone(), |p| format!("{}, {p}", meta.name));
                let mut group = Vec::new();
                let mut file = |suffix: &str| -> (String, PathBuf) {
                    let name = format!("{stem}-{suffix}.svg");
                    group.push(name.clone());
                    let p = dir.join(&name);
                    (name, p)
                };
                let mut lines = Vec::new();
                let mut ends = Vec::new();
                for r in &of_pair {
                    let c = planner_colour(&r.planner);
                    if !r.path_world_m.is_empty() {
                        lines.push(Line::new(
                            format!("{} planned", r.planner),
                            c,
                            r.path_world_m.iter().map(|q| (q[0], q[1])).collect(),
                            1,
                        ));
                    }
                    if let (Some(a), Some(b)) = (r.executed.first(), r.executed.last()) {
                        lines.push(Line::new(
                            format!("{} executed", r.planner),
                            c,
                            r.executed.iter().map(|s| (s[1], s[2])).collect(),
                            3,
                        ));
                        if ends.is_empty() {
                            ends.push(((a[1], a[2]), (b[1], b[2])));
                        }
                    }
                }
                if lines.is_empty() {
                    continue;
                }
                let (_, path) = file("trajectories");
                map_plot(
                    &path,
                    &format!("{what}: planned (thin) and executed (thick)"),
                    map,
                    &lines,
                    &ends,
                )?;
                let series = |column: usize, width_px: u32, label: &str| -> Vec<Line> {
                    of_pair
                        .iter()
                        .filter(|r| !r.executed.is_empty())
                        .map(|r| {
                            Line::new(
                                format!("{}{label}", r.planner),
                                planner_colour(&r.planner),
                                r.executed.iter().map(|s| (s[0], s[column])).collect(),
                                width_px,
                            )
                        })
                        .collect()
                };
                let (_, path) = file("cross-track");
                curves_plot(
                    &path,
                    &format!("{what}: distance from the planned path"),
                    "time (s)",
                    "cross-track (m)",
                    &series(6, 2, ""),
                )?;
                let mut speed = series(3, 2, " measured");
                speed.extend(series(5, 1, " commanded"));
                let (_, path) = file("speed");
                curves_plot(
                    &path,
                    &format!("{what}: forward speed, measured (thick) and commanded (thin)"),
                    "time (s)",
                    "speed (m/s)",
                    &speed,
                )?;
                let (_, path) = file("power");
                curves_plot(
                    &path,
                    &format!("{what}: electrical power (servo motion)"),
                    "time (s)",
                    "power (W)",
                    &series(4, 2, ""),
                )?;
                groups.push((pair.unwrap_or_default().to_string(), group));
            }
        }
        if !files.is_empty() {
            groups.insert(0, (String::new(), files));
        }
        out.push(ScenarioPlots {
            scenario: meta.name.clone(),
            groups,
        });
    }
    Ok(out)
}
