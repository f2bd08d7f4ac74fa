//! Loading a map file of any supported format into an occupancy grid.

use std::path::Path;

use antnav_grid::OccupancyGrid;
use antnav_grid::io::{matrix, movingai, ros};
use anyhow::Result;

/// Reads `path` by its extension: `.map` MovingAI, `.yaml`/`.yml` ROS map_server, `.toml` an
/// antnav world file (rasterised at its resolution, not inflated), anything else (`.txt`, `.m`,
/// ...) the 0/1 matrix text of the ACO literature. Reader errors already name the file and line.
pub fn load_grid(path: &Path) -> Result<OccupancyGrid> {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase)
        .unwrap_or_default();
    Ok(match ext.as_str() {
        "map" => movingai::read_map(path)?,
        "yaml" | "yml" => ros::read_map_yaml(path)?,
        "toml" => antnav_world::World::from_file(path)?.rasterise()?,
        _ => matrix::read_matrix(path)?,
    })
}
