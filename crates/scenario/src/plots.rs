//! The drawing both the suite reports and the command line use (plotters, SVG backend): a map
//! with its obstacles, the cells inflation added, polylines with a legend, start and goal
//! markers and a scale bar in metres; and curves over one axis.
//!
//! Everything is drawn in world metres: a map's cell `(x, y)` covers
//! `[x·h, (x+1)·h) × [y·h, (y+1)·h)` from its origin, row 0 at the bottom, y up.

use std::path::{Path, PathBuf};

use antnav_grid::{CellState, GridCoord, OccupancyGrid};
use plotters::prelude::*;

/// A point of a plot, in its axes' units.
pub type Xy = (f64, f64);

/// A failed plot: the file and what went wrong.
#[derive(Debug, thiserror::Error)]
#[error("{}: {message}", path.display())]
pub struct PlotError {
    /// The file being drawn.
    pub path: PathBuf,
    /// What failed.
    pub message: String,
}

/// A polyline over a map.
#[derive(Debug, Clone, PartialEq)]
pub struct MapLine {
    /// Legend label; empty: not in the legend.
    pub label: String,
    /// Colour index (see [`colour`]).
    pub colour: usize,
    /// Points, world m.
    pub points_m: Vec<Xy>,
    /// Stroke width, px.
    pub width_px: u32,
}

/// What a map plot shows.
#[derive(Debug, Clone, Copy)]
pub struct MapPlot<'a> {
    /// The caption.
    pub title: &'a str,
    /// The map: occupied and unknown cells are drawn dark.
    pub grid: &'a OccupancyGrid,
    /// The inflated map of the same size: cells blocked here but free in `grid` are drawn light.
    pub inflated: Option<&'a OccupancyGrid>,
    /// Polylines, drawn in order.
    pub lines: &'a [MapLine],
    /// Start and goal pairs, world m.
    pub endpoints: &'a [(Xy, Xy)],
    /// The legend's names of the two ends, e.g. `["start", "goal"]` or `["start", "end"]`.
    pub endpoint_labels: [&'a str; 2],
}

/// Plot width, px.
const WIDTH_PX: u32 = 900;

/// The `i`-th colour of the palette (repeats after 8).
pub fn colour(i: usize) -> RGBColor {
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

/// Cells for which `blocked` holds as rectangles (runs along each row), world m.
fn cell_rects(grid: &OccupancyGrid, blocked: impl Fn(GridCoord) -> bool) -> Vec<[Xy; 2]> {
    let h = grid.resolution_m();
    let mut rects = Vec::new();
    for y in 0..grid.height() {
        let mut x = 0;
        while x < grid.width() {
            if !blocked(GridCoord::new(x, y)) {
                x += 1;
                continue;
            }
            let x0 = x;
            while x < grid.width() && blocked(GridCoord::new(x, y)) {
                x += 1;
            }
            let [cx0, cy] = grid.world_from_cell(GridCoord::new(x0, y));
            let [cx1, _] = grid.world_from_cell(GridCoord::new(x - 1, y));
            rects.push([(cx0 - h / 2.0, cy - h / 2.0), (cx1 + h / 2.0, cy + h / 2.0)]);
        }
    }
    rects
}

/// The world extent of `grid`, m.
pub fn grid_extent(grid: &OccupancyGrid) -> (std::ops::Range<f64>, std::ops::Range<f64>) {
    let h = grid.resolution_m();
    let [x0, y0] = grid.world_from_cell(GridCoord::new(0, 0));
    let [x1, y1] = grid.world_from_cell(GridCoord::new(grid.width() - 1, grid.height() - 1));
    (
        (x0 - h / 2.0)..(x1 + h / 2.0),
        (y0 - h / 2.0)..(y1 + h / 2.0),
    )
}

/// A round scale-bar length (1, 2 or 5 × 10^k m) near a fifth of `span_m`.
pub fn scale_bar_m(span_m: f64) -> f64 {
    let target = (span_m / 5.0).max(1e-9);
    let base = 10f64.powf(target.log10().floor());
    [5.0, 2.0, 1.0]
        .into_iter()
        .map(|k| k * base)
        .find(|&l| l <= target)
        .unwrap_or(base)
}

fn err(path: &Path) -> impl Fn(String) -> PlotError + '_ {
    move |message| PlotError {
        path: path.to_path_buf(),
        message,
    }
}

/// Draws `plot` into the SVG file `path`.
pub fn map_plot(path: &Path, plot: &MapPlot<'_>) -> Result<(), PlotError> {
    let e = err(path);
    let grid = plot.grid;
    if let Some(inf) = plot.inflated
        && (inf.width(), inf.height()) != (grid.width(), grid.height())
    {
        return Err(e("the inflated map differs in size from the map".into()));
    }
    let (xr, yr) = grid_extent(grid);
    let (span_x, span_y) = (xr.end - xr.start, yr.end - yr.start);
    let aspect = span_y / span_x;
    let hgt = ((WIDTH_PX as f64 - 90.0) * aspect + 110.0).clamp(300.0, 1400.0) as u32;
    let root = SVGBackend::new(path, (WIDTH_PX, hgt)).into_drawing_area();
    root.fill(&WHITE).map_err(|x| e(format!("{x:?}")))?;
    let mut chart = ChartBuilder::on(&root)
        .caption(plot.title, ("sans-serif", 20))
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(50)
        .build_cartesian_2d(xr.clone(), yr.clone())
        .map_err(|x| e(format!("{x:?}")))?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc("x (m)")
        .y_desc("y (m)")
        .draw()
        .map_err(|x| e(format!("{x:?}")))?;
    let dark = RGBColor(60, 60, 60);
    chart
        .draw_series(
            cell_rects(grid, |c| grid.get(c) != CellState::Free)
                .into_iter()
                .map(|r| Rectangle::new(r, dark.filled())),
        )
        .map_err(|x| e(format!("{x:?}")))?
        .label("obstacle / unknown")
        .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 20, y + 5)], dark.filled()));
    if let Some(inf) = plot.inflated {
        let light = RGBColor(200, 200, 200);
        let added = cell_rects(grid, |c| grid.get(c) == CellState::Free && !inf.is_free(c));
        if !added.is_empty() {
            chart
                .draw_series(added.into_iter().map(|r| Rectangle::new(r, light.filled())))
                .map_err(|x| e(format!("{x:?}")))?
                .label("inflated")
                .legend(move |(x, y)| {
                    Rectangle::new([(x, y - 5), (x + 20, y + 5)], light.filled())
                });
        }
    }
    for line in plot.lines {
        let col = colour(line.colour);
        let w = line.width_px;
        let drawn = chart
            .draw_series(LineSeries::new(
                line.points_m.iter().copied(),
                col.stroke_width(w),
            ))
            .map_err(|x| e(format!("{x:?}")))?;
        if !line.label.is_empty() {
            drawn.label(line.label.as_str()).legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], col.stroke_width(w))
            });
        }
    }
    for (i, (s, g)) in plot.endpoints.iter().enumerate() {
        let starts = chart
            .draw_series([Circle::new(*s, 6, GREEN.filled())])
            .map_err(|x| e(format!("{x:?}")))?;
        if i == 0 {
            starts
                .label(plot.endpoint_labels[0])
                .legend(|(x, y)| Circle::new((x + 10, y), 6, GREEN.filled()));
        }
        let goals = chart
            .draw_series([Circle::new(*g, 6, RED.filled())])
            .map_err(|x| e(format!("{x:?}")))?;
        if i == 0 {
            goals
                .label(plot.endpoint_labels[1])
                .legend(|(x, y)| Circle::new((x + 10, y), 6, RED.filled()));
        }
    }
    // Scale bar in the lower-left corner, over a white box so it reads on any map.
    let bar = scale_bar_m(span_x);
    let (x0, y0) = (xr.start + 0.03 * span_x, yr.start + 0.04 * span_y);
    let label = if bar >= 1.0 {
        format!("{bar:.0} m")
    } else {
        format!("{:.0} cm", bar * 100.0)
    };
    chart
        .draw_series([
            Rectangle::new(
                [
                    (x0 - 0.01 * span_x, y0 - 0.02 * span_y),
                    (x0 + bar + 0.01 * span_x, y0 + 0.06 * span_y),
                ],
                WHITE.filled(),
            )
            .into_dyn(),
            PathElement::new(vec![(x0, y0), (x0 + bar, y0)], BLACK.stroke_width(3)).into_dyn(),
            Text::new(
                label,
                (x0, y0 + 0.045 * span_y),
                ("sans-serif", 14).into_font(),
            )
            .into_dyn(),
        ])
        .map_err(|x| e(format!("{x:?}")))?;
    chart
        .configure_series_labels()
        .position(legend_corner(&xr, &yr, plot.endpoints))
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()
        .map_err(|x| e(format!("{x:?}")))?;
    root.present().map_err(|x| e(format!("{x:?}")))?;
    Ok(())
}

/// The corner for the legend farthest from every start and goal (the lower left holds the
/// scale bar), so the legend does not hide them.
fn legend_corner(
    xr: &std::ops::Range<f64>,
    yr: &std::ops::Range<f64>,
    endpoints: &[(Xy, Xy)],
) -> SeriesLabelPosition {
    let corners = [
        (SeriesLabelPosition::UpperRight, (1.0, 1.0)),
        (SeriesLabelPosition::UpperLeft, (0.0, 1.0)),
        (SeriesLabelPosition::LowerRight, (1.0, 0.0)),
    ];
    let unit = |p: Xy| {
        (
            (p.0 - xr.start) / (xr.end - xr.start),
            (p.1 - yr.start) / (yr.end - yr.start),
        )
    };
    let nearest = |c: (f64, f64)| {
        endpoints
            .iter()
            .flat_map(|(s, g)| [unit(*s), unit(*g)])
            .map(|p| (p.0 - c.0).hypot(p.1 - c.1))
            .fold(f64::INFINITY, f64::min)
    };
    let mut best = (SeriesLabelPosition::UpperRight, f64::NEG_INFINITY);
    for (pos, c) in corners {
        let d = nearest(c);
        if d > best.1 {
            best = (pos, d);
        }
    }
    best.0
}

/// A curve: legend label, colour index, points.
pub type Curve = (String, usize, Vec<Xy>);

/// Draws `series` over labelled axes into the SVG file `path`.
pub fn curves_plot(
    path: &Path,
    title: &str,
    x_desc: &str,
    y_desc: &str,
    series: &[Curve],
) -> Result<(), PlotError> {
    let e = err(path);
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
    let root = SVGBackend::new(path, (WIDTH_PX, 520)).into_drawing_area();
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

/// The `points` of every `<polyline>` of an SVG file's text with the given stroke colour
/// (`#RRGGBB`), in px: what a test compares with the path it should show.
pub fn svg_polylines(svg: &str, stroke: RGBColor) -> Vec<Vec<Xy>> {
    let hex = format!("#{:02X}{:02X}{:02X}", stroke.0, stroke.1, stroke.2);
    let mut out = Vec::new();
    for element in svg.split("<polyline").skip(1) {
        let element = element.split("/>").next().unwrap_or("");
        if !element
            .to_ascii_uppercase()
            .contains(&format!("STROKE=\"{hex}\""))
        {
            continue;
        }
        let Some(points) = element
            .split("points=\"")
            .nth(1)
            .and_then(|p| p.split('"').next())
        else {
            continue;
        };
        let pts: Vec<Xy> = points
            .split_whitespace()
            .filter_map(|pair| {
                let (x, y) = pair.split_once(',')?;
                Some((x.parse().ok()?, y.parse().ok()?))
            })
            .collect();
        out.push(pts);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scale_bars_are_round_and_near_a_fifth() {
        assert_eq!(scale_bar_m(10.0), 2.0);
        assert_eq!(scale_bar_m(20.0), 2.0);
        assert_eq!(scale_bar_m(30.0), 5.0);
        assert_eq!(scale_bar_m(2.5), 0.5);
        assert_eq!(scale_bar_m(384.0), 50.0);
    }

    #[test]
    fn a_drawn_path_is_found_again_in_the_svg() {
        let mut grid = OccupancyGrid::new(10, 8, 0.5).unwrap_or_else(|e| panic!("{e}"));
        grid.set(GridCoord::new(4, 4), CellState::Occupied)
            .unwrap_or_else(|e| panic!("{e}"));
        let pts = vec![(0.25, 0.25), (2.25, 1.25), (4.75, 3.75)];
        let dir = std::env::temp_dir().join(format!("antnav-plots-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap_or_else(|e| panic!("{e}"));
        let file = dir.join("map.svg");
        map_plot(
            &file,
            &MapPlot {
                title: "t",
                grid: &grid,
                inflated: None,
                lines: &[MapLine {
                    label: "p".into(),
                    colour: 1,
                    points_m: pts.clone(),
                    width_px: 2,
                }],
                endpoints: &[(pts[0], pts[2])],
                endpoint_labels: ["start", "goal"],
            },
        )
        .unwrap_or_else(|e| panic!("{e}"));
        let svg = std::fs::read_to_string(&file).unwrap_or_default();
        let lines = svg_polylines(&svg, colour(1));
        // The series, then its legend sample.
        assert!(!lines.is_empty(), "{svg}");
        assert_eq!(lines[0].len(), 3);
        // x grows to the right, y up (so px y falls).
        assert!(lines[0][0].0 < lines[0][1].0 && lines[0][1].0 < lines[0][2].0);
        assert!(lines[0][0].1 > lines[0][1].1 && lines[0][1].1 > lines[0][2].1);
        assert!(svg.contains("start") && svg.contains("goal") && svg.contains("1 m"));
    }
}
