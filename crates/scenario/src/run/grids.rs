//! The grids stage: the world rasterised at its resolution, start and goal checked against it,
//! the planning grid inflated by the robot's radius, and the distance field of the raw raster
//! (clearances and the safety index are measured to the obstacles, not to the inflated cells).

use antnav_grid::distance::distance_transform;
use antnav_grid::{CellState, DistanceField, GridCoord, OccupancyGrid, inflate};
use antnav_world::World;
use nalgebra::Point2;

use crate::ScenarioError;

use super::RunSpec;

/// What the grids stage hands on.
#[derive(Debug, Clone)]
pub struct Grids {
    /// The world rasterised at its resolution: a cell is occupied iff an obstacle meets it.
    pub raw: OccupancyGrid,
    /// The planning grid: `raw` inflated by `inflation_m`.
    pub inflated: OccupancyGrid,
    /// The distance field of `raw`.
    pub field: DistanceField,
    /// The start's cell.
    pub start_cell: GridCoord,
    /// The goal's cell.
    pub goal_cell: GridCoord,
    /// The inflation radius used, m.
    pub inflation_m: f64,
}

/// Rasterises `spec`'s world, checks start and goal on the raw raster and on the inflated one,
/// and inflates.
pub fn build(spec: &RunSpec) -> Result<Grids, ScenarioError> {
    let inflation_m = spec.inflation_m();
    let raw = spec.world.rasterise()?;
    let start_cell = check_position("start", spec.start_m, &spec.world, &raw)?;
    let goal_cell = check_position("goal", spec.goal_m, &spec.world, &raw)?;
    let inflated = inflate::inflate(&raw, inflation_m)?;
    let field = distance_transform(&raw);
    for (input, p, c) in [
        ("start", spec.start_m, start_cell),
        ("goal", spec.goal_m, goal_cell),
    ] {
        if !inflated.is_free(c) {
            return Err(ScenarioError::bad_input(
                input,
                format!(
                    "{} is within the inflation radius {inflation_m:.3} m of an obstacle: the planning grid marks its cell occupied",
                    point_text(p)
                ),
            ));
        }
    }
    Ok(Grids {
        raw,
        inflated,
        field,
        start_cell,
        goal_cell,
        inflation_m,
    })
}

/// A world point as text, mm precision.
pub(crate) fn point_text(p: [f64; 2]) -> String {
    format!("({:.3}, {:.3}) m", p[0], p[1])
}

/// Checks that a position is inside the world's bounds and not inside an obstacle.
fn check_position(
    input: &str,
    p: [f64; 2],
    world: &World,
    raw: &OccupancyGrid,
) -> Result<GridCoord, ScenarioError> {
    if !(p[0].is_finite() && p[1].is_finite()) {
        return Err(ScenarioError::bad_input(
            input,
            "coordinates must be finite",
        ));
    }
    let b = &world.bounds;
    let cell = raw
        .cell_from_world(p[0], p[1])
        .filter(|_| b.contains(Point2::new(p[0], p[1])))
        .ok_or_else(|| {
            ScenarioError::bad_input(
                input,
                format!(
                    "{} is outside the world `{}` (x {}..{} m, y {}..{} m)",
                    point_text(p),
                    world.name,
                    b.min_m.x,
                    b.max_m.x,
                    b.min_m.y,
                    b.max_m.y
                ),
            )
        })?;
    if raw.get(cell) != CellState::Free {
        return Err(ScenarioError::bad_input(
            input,
            format!(
                "{} is inside an obstacle of `{}`",
                point_text(p),
                world.name
            ),
        ));
    }
    Ok(cell)
}
