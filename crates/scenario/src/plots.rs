//! The drawing both the suite reports and the command line use (plotters, SVG backend): a map
//! with its obstacles, the cells inflation added, polylines with a legend, start and goal
//! markers and a scale bar in metres; and curves over one axis.
//!
//! Everything is drawn in world metres: a map's cell `(x, y)` covers
//! `[x·h, (x+1)·h) × [y·h, (y+1)·h)` from its origin, row 0 at the bottom, y up.

use std::path::{Path, PathBuf};

use antnav_grid::{CellState, GridCoord, OccupancyGrid};
use antnav_world::{Shape, World};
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

/// A polyline of a plot: over a map (points in world m) or a curve over axes.
#[derive(Debug, Clone, PartialEq)]
pub struct Line {
    /// Legend label; empty: not in the legend.
    pub label: String,
    /// Stroke colour ([`planner_colour`] for a planner's).
    pub colour: RGBColor,
    /// Points, in the axes' units (world m on a map).
    pub points: Vec<Xy>,
    /// Stroke width, px.
    pub width_px: u32,
}

impl Line {
    /// A line of `colour` and `width_px` labelled `label`.
    pub fn new(label: impl Into<String>, colour: RGBColor, points: Vec<Xy>, width_px: u32) -> Self {
        Self {
            label: label.into(),
            colour,
            points,
            width_px,
        }
    }
}

/// What a map plot shows.
#[derive(Debug, Clone, Copy)]
pub struct MapPlot<'a> {
    /// The caption.
    pub title: &'a str,
    /// The map: occupied and unknown cells are drawn dark (unless `world` is given).
    pub grid: &'a OccupancyGrid,
    /// The world `grid` was rasterised from: its obstacles are drawn as their true shapes
    /// instead of `grid`'s cells, so a thin wall looks as thin as it is.
    pub world: Option<&'a World>,
    /// The inflated map of the same size: cells blocked here but free in `grid` are drawn
    /// light (with `world`, every cell blocked here, under the true shapes).
    pub inflated: Option<&'a OccupancyGrid>,
    /// Polylines, drawn in order.
    pub lines: &'a [Line],
    /// Start and goal pairs, world m.
    pub endpoints: &'a [(Xy, Xy)],
    /// The legend's names of the two ends, e.g. `["start", "goal"]` or `["start", "end"]`.
    pub endpoint_labels: [&'a str; 2],
}

/// Width of a map plot's map area, px.
pub const MAP_WIDTH_PX: u32 = 900;

/// Width of the panel right of the map that holds the legend and the scale bar, px: nothing
/// of the panel covers the map.
pub const SIDE_PANEL_PX: u32 = 300;

/// Height of one legend entry, px.
const LEGEND_ROW_PX: i32 = 24;

/// Top of the first legend entry, px.
const LEGEND_TOP_PX: i32 = 40;

/// Colour of obstacles (and unknown cells) on a map.
pub const OBSTACLE: RGBColor = RGBColor(60, 60, 60);

/// Colour of the cells inflation adds.
pub const INFLATED: RGBColor = RGBColor(200, 200, 200);

/// Each planner's colour: Kelly's twenty colours of maximum contrast (K. L. Kelly,
/// "Twenty-two colors of maximum contrast", *Color Engineering* 3(6), 1965; white and black
/// left out), with his medium grey and dark olive green, which read as obstacles, replaced by
/// teal and magenta. Keyed by name so a planner has the same colour in every plot, and no
/// two planners share one (a test checks the table covers the registry).
const PLANNER_COLOURS: [(&str, RGBColor); 20] = [
    ("astar", RGBColor(0x00, 0x67, 0xA5)),
    ("dijkstra", RGBColor(0xA1, 0xCA, 0xF1)),
    ("theta-star", RGBColor(0x00, 0x88, 0x56)),
    ("lazy-theta-star", RGBColor(0x8D, 0xB6, 0x00)),
    ("aco", RGBColor(0x88, 0x2D, 0x17)),
    ("aco-1", RGBColor(0xF3, 0x84, 0x00)),
    ("aco-2", RGBColor(0xC2, 0xB2, 0x80)),
    ("aco-3", RGBColor(0x65, 0x45, 0x22)),
    ("aco-4", RGBColor(0xF6, 0xA6, 0x00)),
    ("ieaco", RGBColor(0xBE, 0x00, 0x32)),
    ("ieaco-r", RGBColor(0xF9, 0x93, 0x79)),
    ("ieaco-asrank", RGBColor(0x60, 0x4E, 0x97)),
    ("ieaco-ls", RGBColor(0xE6, 0x8F, 0xAC)),
    ("ieaco-nav", RGBColor(0xE2, 0x58, 0x22)),
    ("iaco", RGBColor(0x00, 0xA0, 0xA0)),
    ("iaaco", RGBColor(0x87, 0x56, 0x92)),
    ("maaco", RGBColor(0xB3, 0x44, 0x6C)),
    ("hga-aco", RGBColor(0xDC, 0xD3, 0x00)),
    ("ga", RGBColor(0xF3, 0xC3, 0x00)),
    ("pso", RGBColor(0xF0, 0x32, 0xE6)),
];

/// The colour of the planner called `name` (see [`PLANNER_COLOURS`]); a name outside the
/// table gets one of the table's by the name's hash.
pub fn planner_colour(name: &str) -> RGBColor {
    PLANNER_COLOURS
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(_, c)| *c)
        .unwrap_or_else(|| {
            let h = name
                .bytes()
                .fold(0usize, |h, b| h.wrapping_mul(31).wrapping_add(b as usize));
            PLANNER_COLOURS[h % PLANNER_COLOURS.len()].1
        })
}

/// The `i`-th colour of the palette of curves that are not planners (repeats after 8).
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

/// The outline of an obstacle shape as a polygon, world m (a circle as 64 vertices).
pub fn shape_outline(shape: &Shape) -> Vec<Xy> {
    match shape {
        Shape::Rectangle {
            centre_m,
            half_extents_m,
            yaw_rad,
        } => {
            let (s, c) = yaw_rad.sin_cos();
            [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)]
                .into_iter()
                .map(|(u, v)| {
                    let (x, y) = (u * half_extents_m.x, v * half_extents_m.y);
                    (centre_m.x + c * x - s * y, centre_m.y + s * x + c * y)
                })
                .collect()
        }
        Shape::Circle { centre_m, radius_m } => (0..64)
            .map(|k| {
                let a = std::f64::consts::TAU * k as f64 / 64.0;
                (
                    centre_m.x + radius_m * a.cos(),
                    centre_m.y + radius_m * a.sin(),
                )
            })
            .collect(),
        Shape::Polygon { vertices_m } => vertices_m.iter().map(|p| (p.x, p.y)).collect(),
    }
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

/// One entry of a legend.
enum LegendMark {
    /// A filled box of this colour.
    Area(RGBColor),
    /// A stroke of this colour and width.
    Stroke(RGBColor, u32),
    /// A dot of this colour.
    Dot(RGBColor),
}

/// The height a plot needs for a side panel of `entries` legend entries and, below them,
/// `extra_px`.
fn panel_height_px(entries: usize, extra_px: i32) -> u32 {
    (LEGEND_TOP_PX + LEGEND_ROW_PX * entries as i32 + extra_px).max(0) as u32
}

/// Draws `legend` into the panel `side` from the top; returns the y below its last entry.
fn draw_legend(
    side: &DrawingArea<SVGBackend<'_>, plotters::coord::Shift>,
    legend: &[(LegendMark, String)],
    e: &impl Fn(String) -> PlotError,
) -> Result<i32, PlotError> {
    let font = ("sans-serif", 14).into_font();
    let mut y = LEGEND_TOP_PX;
    for (mark, label) in legend {
        let element: DynElement<'static, SVGBackend, (i32, i32)> = match mark {
            LegendMark::Area(c) => {
                Rectangle::new([(12, y - 6), (34, y + 6)], c.filled()).into_dyn()
            }
            LegendMark::Stroke(c, w) => {
                PathElement::new(vec![(12, y), (34, y)], c.stroke_width(*w)).into_dyn()
            }
            LegendMark::Dot(c) => Circle::new((23, y), 6, c.filled()).into_dyn(),
        };
        side.draw(&element).map_err(|x| e(format!("{x:?}")))?;
        side.draw(&Text::new(label.clone(), (42, y - 7), font.clone()))
            .map_err(|x| e(format!("{x:?}")))?;
        y += LEGEND_ROW_PX;
    }
    Ok(y)
}

/// Refuses to draw into a folder that does not exist (plotters would report only an OS
/// error code).
fn check_folder(path: &Path) -> Result<(), PlotError> {
    match path.parent() {
        Some(parent) if !parent.as_os_str().is_empty() && !parent.is_dir() => Err(PlotError {
            path: path.to_path_buf(),
            message: format!("the folder {} does not exist", parent.display()),
        }),
        _ => Ok(()),
    }
}

/// Draws `plot` into the SVG file `path`: the map on the left, and in a panel right of it the
/// legend and the scale bar, so neither covers a path, a start or a goal.
pub fn map_plot(path: &Path, plot: &MapPlot<'_>) -> Result<(), PlotError> {
    let e = err(path);
    let grid = plot.grid;
    if let Some(inf) = plot.inflated
        && (inf.width(), inf.height()) != (grid.width(), grid.height())
    {
        return Err(e("the inflated map differs in size from the map".into()));
    }
    check_folder(path)?;
    let mut legend: Vec<(LegendMark, String)> = Vec::new();
    // Under true shapes, the cells the planner may not enter include the partly covered
    // ones around each shape: all are drawn light, the shapes dark on top.
    let added = plot.inflated.map_or_else(Vec::new, |inf| match plot.world {
        Some(_) => cell_rects(grid, |c| !inf.is_free(c)),
        None => cell_rects(grid, |c| grid.get(c) == CellState::Free && !inf.is_free(c)),
    });
    if !added.is_empty() {
        legend.push((LegendMark::Area(INFLATED), "inflated".into()));
    }
    legend.push((
        LegendMark::Area(OBSTACLE),
        if plot.world.is_some() {
            "obstacle".into()
        } else {
            "obstacle / unknown".into()
        },
    ));
    for line in plot.lines.iter().filter(|l| !l.label.is_empty()) {
        legend.push((
            LegendMark::Stroke(line.colour, line.width_px),
            line.label.clone(),
        ));
    }
    if !plot.endpoints.is_empty() {
        legend.push((LegendMark::Dot(GREEN), plot.endpoint_labels[0].into()));
        legend.push((LegendMark::Dot(RED), plot.endpoint_labels[1].into()));
    }

    let (xr, yr) = grid_extent(grid);
    let (span_x, span_y) = (xr.end - xr.start, yr.end - yr.start);
    let aspect = span_y / span_x;
    let hgt = ((MAP_WIDTH_PX as f64 - 90.0) * aspect + 110.0).clamp(300.0, 1400.0) as u32;
    let hgt = hgt.max(panel_height_px(legend.len(), 60));
    let root = SVGBackend::new(path, (MAP_WIDTH_PX + SIDE_PANEL_PX, hgt)).into_drawing_area();
    root.fill(&WHITE).map_err(|x| e(format!("{x:?}")))?;
    let (map_area, side) = root.split_horizontally(MAP_WIDTH_PX);
    let mut chart = ChartBuilder::on(&map_area)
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
    chart
        .draw_series(
            added
                .into_iter()
                .map(|r| Rectangle::new(r, INFLATED.filled())),
        )
        .map_err(|x| e(format!("{x:?}")))?;
    match plot.world {
        Some(world) => chart
            .draw_series(
                world
                    .obstacles
                    .iter()
                    .map(|shape| Polygon::new(shape_outline(shape), OBSTACLE.filled())),
            )
            .map_err(|x| e(format!("{x:?}")))?,
        None => chart
            .draw_series(
                cell_rects(grid, |c| grid.get(c) != CellState::Free)
                    .into_iter()
                    .map(|r| Rectangle::new(r, OBSTACLE.filled())),
            )
            .map_err(|x| e(format!("{x:?}")))?,
    };
    for line in plot.lines {
        chart
            .draw_series(LineSeries::new(
                line.points.iter().copied(),
                line.colour.stroke_width(line.width_px),
            ))
            .map_err(|x| e(format!("{x:?}")))?;
    }
    for (s, g) in plot.endpoints {
        chart
            .draw_series([
                Circle::new(*s, 6, GREEN.filled()),
                Circle::new(*g, 6, RED.filled()),
            ])
            .map_err(|x| e(format!("{x:?}")))?;
    }
    // The panel: the legend from the top, then the scale bar, at the map's own scale.
    let y = draw_legend(&side, &legend, &e)?;
    let bar = scale_bar_m(span_x);
    let px_per_m = {
        let a = chart.backend_coord(&(xr.start, yr.start));
        let b = chart.backend_coord(&(xr.start + 1.0, yr.start));
        (b.0 - a.0) as f64
    };
    let bar_px = (bar * px_per_m).round() as i32;
    let label = if bar >= 1.0 {
        format!("{bar:.0} m")
    } else {
        format!("{:.0} cm", bar * 100.0)
    };
    let y = y + 20;
    side.draw(&PathElement::new(
        vec![(12, y), (12 + bar_px, y)],
        BLACK.stroke_width(3),
    ))
    .map_err(|x| e(format!("{x:?}")))?;
    side.draw(&Text::new(
        label,
        (12, y + 8),
        ("sans-serif", 14).into_font(),
    ))
    .map_err(|x| e(format!("{x:?}")))?;
    root.present().map_err(|x| e(format!("{x:?}")))?;
    Ok(())
}

/// Draws the curves `series` over labelled axes into the SVG file `path`, the legend in a
/// panel right of the axes.
pub fn curves_plot(
    path: &Path,
    title: &str,
    x_desc: &str,
    y_desc: &str,
    series: &[Line],
) -> Result<(), PlotError> {
    let e = err(path);
    check_folder(path)?;
    let all = series.iter().flat_map(|s| s.points.iter());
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
    let legend: Vec<(LegendMark, String)> = series
        .iter()
        .filter(|s| !s.label.is_empty())
        .map(|s| (LegendMark::Stroke(s.colour, s.width_px), s.label.clone()))
        .collect();
    let hgt = 520.max(panel_height_px(legend.len(), 20));
    let root = SVGBackend::new(path, (MAP_WIDTH_PX + SIDE_PANEL_PX, hgt)).into_drawing_area();
    root.fill(&WHITE).map_err(|x| e(format!("{x:?}")))?;
    let (axes, side) = root.split_horizontally(MAP_WIDTH_PX);
    let mut chart = ChartBuilder::on(&axes)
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
    for s in series {
        chart
            .draw_series(LineSeries::new(
                s.points.iter().copied(),
                s.colour.stroke_width(s.width_px),
            ))
            .map_err(|x| e(format!("{x:?}")))?;
    }
    draw_legend(&side, &legend, &e)?;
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

/// The `(cx, cy)` of every `<circle>` of an SVG file's text, px.
pub fn svg_circles(svg: &str) -> Vec<Xy> {
    svg.split("<circle")
        .skip(1)
        .filter_map(|element| {
            let element = element.split("/>").next()?;
            let attr = |name: &str| -> Option<f64> {
                element
                    .split(&format!(" {name}=\""))
                    .nth(1)?
                    .split('"')
                    .next()?
                    .parse()
                    .ok()
            };
            Some((attr("cx")?, attr("cy")?))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use antnav_world::Bounds;
    use nalgebra::{Point2, Vector2};

    #[test]
    fn scale_bars_are_round_and_near_a_fifth() {
        assert_eq!(scale_bar_m(10.0), 2.0);
        assert_eq!(scale_bar_m(20.0), 2.0);
        assert_eq!(scale_bar_m(30.0), 5.0);
        assert_eq!(scale_bar_m(2.5), 0.5);
        assert_eq!(scale_bar_m(384.0), 50.0);
    }

    #[test]
    fn every_planner_of_the_registry_has_its_own_colour() {
        let names = antnav_planners::planner_names();
        for n in &names {
            assert!(
                PLANNER_COLOURS.iter().any(|(m, _)| m == n),
                "{n} has no colour of its own"
            );
        }
        let colours: std::collections::HashSet<_> = names
            .iter()
            .map(|n| {
                let c = planner_colour(n);
                (c.0, c.1, c.2)
            })
            .collect();
        assert_eq!(colours.len(), names.len(), "two planners share a colour");
        // None reads as an obstacle or as inflation.
        for n in &names {
            let c = planner_colour(n);
            for (what, o) in [("obstacle", OBSTACLE), ("inflated", INFLATED)] {
                let d = (c.0 as i32 - o.0 as i32).abs()
                    + (c.1 as i32 - o.1 as i32).abs()
                    + (c.2 as i32 - o.2 as i32).abs();
                assert!(d > 60, "{n}'s colour is close to the {what} colour");
            }
        }
    }

    fn temp_svg(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("antnav-plots-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap_or_else(|e| panic!("{e}"));
        dir.join(name)
    }

    #[test]
    fn a_drawn_path_is_found_again_in_the_svg() {
        let mut grid = OccupancyGrid::new(10, 8, 0.5).unwrap_or_else(|e| panic!("{e}"));
        grid.set(GridCoord::new(4, 4), CellState::Occupied)
            .unwrap_or_else(|e| panic!("{e}"));
        let pts = vec![(0.25, 0.25), (2.25, 1.25), (4.75, 3.75)];
        let file = temp_svg("map.svg");
        let c = planner_colour("astar");
        map_plot(
            &file,
            &MapPlot {
                title: "t",
                grid: &grid,
                world: None,
                inflated: None,
                lines: &[Line::new("p", c, pts.clone(), 2)],
                endpoints: &[(pts[0], pts[2])],
                endpoint_labels: ["start", "goal"],
            },
        )
        .unwrap_or_else(|e| panic!("{e}"));
        let svg = std::fs::read_to_string(&file).unwrap_or_default();
        let lines = svg_polylines(&svg, c);
        // The series, then its legend sample.
        assert!(!lines.is_empty(), "{svg}");
        assert_eq!(lines[0].len(), 3);
        // x grows to the right, y up (so px y falls).
        assert!(lines[0][0].0 < lines[0][1].0 && lines[0][1].0 < lines[0][2].0);
        assert!(lines[0][0].1 > lines[0][1].1 && lines[0][1].1 > lines[0][2].1);
        assert!(svg.contains("start") && svg.contains("goal") && svg.contains("1 m"));
    }

    /// The `x` of every `<text>` whose content is `label`, px.
    fn text_x(svg: &str, label: &str) -> Vec<f64> {
        svg.split("<text")
            .skip(1)
            .filter(|t| {
                t.split('>')
                    .nth(1)
                    .and_then(|c| c.split('<').next())
                    .is_some_and(|c| c.trim() == label)
            })
            .filter_map(|t| t.split(" x=\"").nth(1)?.split('"').next()?.parse().ok())
            .collect()
    }

    #[test]
    fn no_legend_entry_or_scale_bar_covers_a_path_a_start_or_a_goal() {
        // Paths into every corner of the map, where a legend or a scale bar used to sit.
        let grid = OccupancyGrid::new(100, 80, 0.1).unwrap_or_else(|e| panic!("{e}"));
        let corners = [(0.05, 0.05), (9.95, 0.05), (9.95, 7.95), (0.05, 7.95)];
        let lines: Vec<Line> = corners
            .iter()
            .enumerate()
            .map(|(i, &c)| Line::new(format!("planner {i}"), colour(i), vec![(5.0, 4.0), c], 2))
            .collect();
        let endpoints: Vec<(Xy, Xy)> = corners.iter().map(|&c| ((5.0, 4.0), c)).collect();
        let file = temp_svg("corners.svg");
        map_plot(
            &file,
            &MapPlot {
                title: "corners",
                grid: &grid,
                world: None,
                inflated: None,
                lines: &lines,
                endpoints: &endpoints,
                endpoint_labels: ["start", "goal"],
            },
        )
        .unwrap_or_else(|e| panic!("{e}"));
        let svg = std::fs::read_to_string(&file).unwrap_or_default();
        let map_right = MAP_WIDTH_PX as f64;
        // Every drawn point of every path, and every start and goal marker with its radius,
        // lies left of the panel...
        let mut data_points = 0;
        for (i, _) in corners.iter().enumerate() {
            let drawn = svg_polylines(&svg, colour(i));
            let series = drawn
                .first()
                .unwrap_or_else(|| panic!("path {i} not drawn"));
            for &(x, _) in series {
                assert!(
                    x < map_right,
                    "path {i} point at x {x} px is under the panel"
                );
                data_points += 1;
            }
        }
        let circles = svg_circles(&svg);
        let (map_circles, panel_circles): (Vec<Xy>, Vec<Xy>) =
            circles.into_iter().partition(|c| c.0 < map_right);
        assert_eq!(map_circles.len(), 2 * corners.len(), "{map_circles:?}");
        assert!(map_circles.iter().all(|c| c.0 + 6.0 <= map_right));
        // ...and every legend label, legend sample and the scale bar right of it.
        for label in [
            "planner 0",
            "planner 3",
            "start",
            "goal",
            "obstacle / unknown",
            "2 m",
        ] {
            let xs = text_x(&svg, label);
            assert!(!xs.is_empty(), "no text {label}");
            assert!(
                xs.iter().all(|&x| x >= map_right),
                "{label} at {xs:?} is on the map"
            );
        }
        assert_eq!(panel_circles.len(), 2, "the legend's start and goal dots");
        for (i, _) in corners.iter().enumerate() {
            let drawn = svg_polylines(&svg, colour(i));
            assert_eq!(drawn.len(), 2, "path {i} and its legend sample");
            assert!(drawn[1].iter().all(|&(x, _)| x >= map_right));
        }
        let bar = svg_polylines(&svg, BLACK);
        assert!(
            bar.iter().any(|l| l.iter().all(|&(x, _)| x >= map_right)),
            "no scale bar in the panel"
        );
        assert!(data_points >= 8);
    }

    #[test]
    fn every_obstacle_of_the_world_is_drawn_as_its_true_shape() {
        let world = World {
            name: "w".into(),
            bounds: Bounds {
                min_m: Point2::new(0.0, 0.0),
                max_m: Point2::new(4.0, 3.0),
            },
            resolution_m: 0.05,
            obstacles: vec![
                // A 0.05 m wall, off the 0.1 m grid's cell edges: rasterised it is two cells
                // thick.
                Shape::axis_aligned_box(Point2::new(1.02, 0.0), Point2::new(1.07, 2.0)),
                Shape::Rectangle {
                    centre_m: Point2::new(3.0, 1.0),
                    half_extents_m: Vector2::new(0.3, 0.2),
                    yaw_rad: 0.5,
                },
                Shape::Circle {
                    centre_m: Point2::new(2.0, 2.5),
                    radius_m: 0.3,
                },
                Shape::Polygon {
                    vertices_m: vec![
                        Point2::new(0.2, 2.2),
                        Point2::new(0.8, 2.2),
                        Point2::new(0.5, 2.8),
                    ],
                },
            ],
        };
        let grid = antnav_world::rasterise(&world, 0.1).unwrap_or_else(|e| panic!("{e}"));
        let file = temp_svg("world.svg");
        map_plot(
            &file,
            &MapPlot {
                title: "world",
                grid: &grid,
                world: Some(&world),
                inflated: None,
                lines: &[],
                endpoints: &[],
                endpoint_labels: ["start", "end"],
            },
        )
        .unwrap_or_else(|e| panic!("{e}"));
        let svg = std::fs::read_to_string(&file).unwrap_or_default();
        let hex = format!("#{:02X}{:02X}{:02X}", OBSTACLE.0, OBSTACLE.1, OBSTACLE.2);
        let polygons: Vec<Vec<Xy>> = svg
            .split("<polygon")
            .skip(1)
            .filter_map(|p| p.split("/>").next())
            .filter(|p| p.to_ascii_uppercase().contains(&format!("FILL=\"{hex}\"")))
            .map(|p| {
                p.split("points=\"")
                    .nth(1)
                    .and_then(|q| q.split('"').next())
                    .unwrap_or("")
                    .split_whitespace()
                    .filter_map(|pair| {
                        let (x, y) = pair.split_once(',')?;
                        Some((x.parse().ok()?, y.parse().ok()?))
                    })
                    .collect()
            })
            .collect();
        assert_eq!(polygons.len(), world.obstacles.len(), "{svg}");
        for (shape, drawn) in world.obstacles.iter().zip(&polygons) {
            assert_eq!(drawn.len(), shape_outline(shape).len());
        }
        // The thin wall is drawn 0.05 m wide, not the 0.2 m of its two cells.
        let wall = &polygons[0];
        let w_px = wall.iter().map(|p| p.0).fold(f64::NEG_INFINITY, f64::max)
            - wall.iter().map(|p| p.0).fold(f64::INFINITY, f64::min);
        let h_px = wall.iter().map(|p| p.1).fold(f64::NEG_INFINITY, f64::max)
            - wall.iter().map(|p| p.1).fold(f64::INFINITY, f64::min);
        let px_per_m = h_px / 2.0;
        assert!(
            (w_px / px_per_m - 0.05).abs() < 0.02,
            "the wall is drawn {:.3} m wide",
            w_px / px_per_m
        );
        // No cell of the grid is drawn as an obstacle rectangle.
        let cell_rects_on_map = svg
            .split("<rect")
            .skip(1)
            .filter_map(|r| r.split("/>").next())
            .filter(|r| r.to_ascii_uppercase().contains(&format!("FILL=\"{hex}\"")))
            .filter_map(|r| {
                r.split(" x=\"")
                    .nth(1)?
                    .split('"')
                    .next()?
                    .parse::<f64>()
                    .ok()
            })
            .filter(|&x| x < MAP_WIDTH_PX as f64)
            .count();
        assert_eq!(cell_rects_on_map, 0, "grid cells drawn instead of shapes");
    }

    #[test]
    fn a_missing_folder_is_named() {
        let grid = OccupancyGrid::new(4, 4, 0.5).unwrap_or_else(|e| panic!("{e}"));
        let file = std::env::temp_dir()
            .join(format!("antnav-no-such-folder-{}", std::process::id()))
            .join("map.svg");
        let e = map_plot(
            &file,
            &MapPlot {
                title: "t",
                grid: &grid,
                world: None,
                inflated: None,
                lines: &[],
                endpoints: &[],
                endpoint_labels: ["start", "goal"],
            },
        )
        .err()
        .unwrap_or_else(|| panic!("drew into a missing folder"));
        assert!(e.to_string().contains("does not exist"), "{e}");
        assert!(!e.to_string().contains("BackendError"), "{e}");
    }
}
