//! Pictures of the command line: `antnav plan --svg` and `antnav drive --svg`, drawn by the
//! same module as the suite reports ([`antnav_scenario::plots`]).
//!
//! PNG: convert the SVG, e.g. `rsvg-convert -o out.png out.svg` (Debian `librsvg2-bin`).

use std::path::Path;

use antnav_grid::{GridCoord, OccupancyGrid};
use antnav_scenario::plots::{Line, MapPlot, Xy, map_plot, planner_colour};
use antnav_world::World;
use anyhow::{Context, Result};

/// One planner's best path.
#[derive(Debug, Clone)]
pub struct PlannedPath {
    /// The planner.
    pub planner: String,
    /// Its length, m.
    pub length_m: f64,
    /// Its turns.
    pub turns: usize,
    /// Its cells.
    pub cells: Vec<GridCoord>,
}

/// The world points (cell centres, m) of `cells`: what the JSON's `path_world_m` holds.
pub fn world_points(grid: &OccupancyGrid, cells: &[GridCoord]) -> Vec<Xy> {
    cells
        .iter()
        .map(|&c| {
            let [x, y] = grid.world_from_cell(c);
            (x, y)
        })
        .collect()
}

/// Draws `map` (the true shapes of `world` when the map is one), the cells `inflated` adds,
/// and each planner's best path in its colour ([`planner_colour`]) with start and goal into
/// `svg`.
#[allow(clippy::too_many_arguments)]
pub fn draw_plan(
    svg: &Path,
    map_name: &str,
    map: &OccupancyGrid,
    world: Option<&World>,
    inflated: &OccupancyGrid,
    paths: &[PlannedPath],
    start: GridCoord,
    goal: GridCoord,
) -> Result<()> {
    let lines: Vec<Line> = paths
        .iter()
        .map(|p| {
            Line::new(
                format!("{} ({:.3} m, {} turns)", p.planner, p.length_m, p.turns),
                planner_colour(&p.planner),
                world_points(inflated, &p.cells),
                2,
            )
        })
        .collect();
    let ends = world_points(inflated, &[start, goal]);
    let title = format!("{map_name}: best path per planner");
    map_plot(
        svg,
        &MapPlot {
            title: &title,
            grid: map,
            world,
            inflated: Some(inflated),
            lines: &lines,
            endpoints: &[(ends[0], ends[1])],
            endpoint_labels: ["start", "goal"],
        },
    )
    .with_context(|| format!("drawing {}", svg.display()))
}
