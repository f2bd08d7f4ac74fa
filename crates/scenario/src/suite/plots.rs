//! SVG plots of a suite's results (plotters, SVG backend): each plan scenario's map with every
//! planner's best path (like the paper's Figs 16, 18, 20, 22, 24) and its convergence curves
//! (Figs 17, 19, 21, 23); each drive scenario's planned and executed trajectories over the map,
//! and speed and power over time for one run.
//!
//! What is drawn comes from the rows alone ([`best_paths`], [`convergence_means`]), so a test
//! can check the drawn polylines against `results.json`.

use std::path::{Path, PathBuf};

use antnav_grid::{CellState, GridCoord, OccupancyGrid};
use plotters::prelude::*;

use super::SuiteError;
use super::results::{ResultsSet, Row, ScenarioMeta};

/// A point of a plot, in its axes' units.
type Xy = (f64, f64);

/// A polyline over a map: legend label (empty: none), colour index, points (m), width (px).
type MapLine = (String, usize, Vec<Xy>, u32);

/// A curve: legend label, colour index, points.
type Curve = (String, usize, Vec<Xy>);

/// Plot size, px.
const SIZE_PX: (u32, u32) = (900, 760);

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

/// Occupied (and unknown) cells as rectangles: runs of cells along each row, world m.
fn obstacle_rects(grid: &OccupancyGrid) -> Vec<[(f64, f64); 2]> {
    let h = grid.resolution_m();
    let mut rects = Vec::new();
    for y in 0..grid.height() {
        let mut x = 0;
        while x < grid.width() {
            if grid.get(GridCoord::new(x, y)) == CellState::Free {
                x += 1;
                continue;
            }
            let x0 = x;
            while x < grid.width() && grid.get(GridCoord::new(x, y)) != CellState::Free {
                x += 1;
            }
            let [cx0, cy] = grid.world_from_cell(GridCoord::new(x0, y));
            let [cx1, _] = grid.world_from_cell(GridCoord::new(x - 1, y));
            rects.push([(cx0 - h / 2.0, cy - h / 2.0), (cx1 + h / 2.0, cy + h / 2.0)]);
        }
    }
    rects
}

fn grid_extent(grid: &OccupancyGrid) -> (std::ops::Range<f64>, std::ops::Range<f64>) {
    let h = grid.resolution_m();
    let [x0, y0] = grid.world_from_cell(GridCoord::new(0, 0));
    let [x1, y1] = grid.world_from_cell(GridCoord::new(grid.width() - 1, grid.height() - 1));
    (
        (x0 - h / 2.0)..(x1 + h / 2.0),
        (y0 - h / 2.0)..(y1 + h / 2.0),
    )
}

fn plot_err(path: &Path) -> impl Fn(String) -> SuiteError + '_ {
    move |message| SuiteError::Plot {
        path: path.to_path_buf(),
        message,
    }
}

fn colour(i: usize) -> RGBColor {
    const C: [RGBColor; 8] = [
        RGBColor(230, 25, 75),
        RGBColor(60, 120, 216),
        RGBColor(60, 180, 75),
        RGBColor(245, 130, 48),
        RGBColor(145, 30, 180),
        RGBColor(0, 160, 160),
        RGBColor(170, 110, 40),
        RGBColor(128, 128, 0),
    ];
    C[i % C.len()]
}

/// Draws `grid` and the polylines `lines` (label, colour index, points, width) with the
/// start and goal markers into `path`.
fn map_plot(
    path: &Path,
    title: &str,
    grid: &OccupancyGrid,
    lines: &[MapLine],
    endpoints: &[(Xy, Xy)],
) -> Result<(), SuiteError> {
    let e = plot_err(path);
    let (xr, yr) = grid_extent(grid);
    let aspect = (yr.end - yr.start) / (xr.end - xr.start);
    let w = SIZE_PX.0;
    let hgt = ((w as f64 - 90.0) * aspect + 110.0).clamp(300.0, 1400.0) as u32;
    let root = SVGBackend::new(path, (w, hgt)).into_drawing_area();
    root.fill(&WHITE).map_err(|x| e(format!("{x:?}")))?;
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 20))
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(50)
        .build_cartesian_2d(xr, yr)
        .map_err(|x| e(format!("{x:?}")))?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc("x (m)")
        .y_desc("y (m)")
        .draw()
        .map_err(|x| e(format!("{x:?}")))?;
    chart
        .draw_series(
            obstacle_rects(grid)
                .into_iter()
                .map(|r| Rectangle::new(r, RGBColor(60, 60, 60).filled())),
        )
        .map_err(|x| e(format!("{x:?}")))?;
    for (label, c, pts, width) in lines {
        let col = colour(*c);
        let wdt = *width;
        let drawn = chart
            .draw_series(LineSeries::new(pts.iter().copied(), col.stroke_width(wdt)))
            .map_err(|x| e(format!("{x:?}")))?;
        if !label.is_empty() {
            drawn.label(label.as_str()).legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], col.stroke_width(wdt))
            });
        }
    }
    for (s, g) in endpoints {
        chart
            .draw_series([
                Circle::new(*s, 6, GREEN.filled()),
                Circle::new(*g, 6, RED.filled()),
            ])
            .map_err(|x| e(format!("{x:?}")))?;
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()
        .map_err(|x| e(format!("{x:?}")))?;
    root.present().map_err(|x| e(format!("{x:?}")))?;
    Ok(())
}

fn curves_plot(
    path: &Path,
    title: &str,
    x_desc: &str,
    y_desc: &str,
    series: &[Curve],
) -> Result<(), SuiteError> {
    let e = plot_err(path);
    let all = series.iter().flat_map(|s| s.2.iter());
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for &(x, y) in all {
        x0 = x0.min(x);
        x1 = x1.max(x);
        y0 = y0.min(y);
        y1 = y1.max(y);
    }
    if !x0.is_finite() {
        return Err(e("nothing to draw".into()));
    }
    let pad = ((y1 - y0) * 0.05).max(1e-3);
    let (y0, y1) = (y0 - pad, y1 + pad);
    let x1 = if x1 > x0 { x1 } else { x0 + 1.0 };
    let root = SVGBackend::new(path, (SIZE_PX.0, 520)).into_drawing_area();
    root.fill(&WHITE).map_err(|x| e(format!("{x:?}")))?;
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 20))
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(|x| e(format!("{x:?}")))?;
    chart
        .configure_mesh()
        .x_desc(x_desc)
        .y_desc(y_desc)
        .draw()
        .map_err(|x| e(format!("{x:?}")))?;
    for (label, c, pts) in series {
        let col = colour(*c);
        chart
            .draw_series(LineSeries::new(pts.iter().copied(), col.stroke_width(2)))
            .map_err(|x| e(format!("{x:?}")))?
            .label(label.as_str())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], col.stroke_width(2)));
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()
        .map_err(|x| e(format!("{x:?}")))?;
    root.present().map_err(|x| e(format!("{x:?}")))?;
    Ok(())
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
