//! Loading a map file of any supported format into an occupancy grid.

use std::path::Path;

use antnav_grid::OccupancyGrid;
use antnav_grid::io::{matrix, movingai, ros};
use anyhow::Result;

/// The side of a unit-grid cell (0/1 matrix, MovingAI `.map`), m, for every command: `plan`
/// reads such maps with 1 m cells (the paper's coordinates), and `run` and `drive` build their
/// worlds with the same cells by default, so one X,Y names one place in all three.
pub const UNIT_CELL_M: f64 = matrix::MATRIX_RESOLUTION_M;

/// What kind of map a file is, by its extension.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MapKind {
    /// The 0/1 matrix text of the ACO literature: unit cells, 1 m each.
    Matrix,
    /// A MovingAI `.map`: unit cells, 1 m each.
    MovingAi,
    /// A ROS map_server `.yaml` with its image: metric.
    RosMap,
    /// An antnav world file `.toml`: metric.
    World,
}

impl MapKind {
    /// The kind of `path`, by its extension.
    pub fn of(path: &Path) -> Self {
        match extension(path).as_str() {
            "map" => Self::MovingAi,
            "yaml" | "yml" => Self::RosMap,
            "toml" => Self::World,
            _ => Self::Matrix,
        }
    }

    /// Whether cells have a real size in metres (a robot's radius means something on them).
    pub fn is_metric(self) -> bool {
        matches!(self, Self::RosMap | Self::World)
    }

    /// The name reports use.
    pub fn name(self) -> &'static str {
        match self {
            Self::Matrix => "0/1 matrix",
            Self::MovingAi => "MovingAI map",
            Self::RosMap => "ROS map_server map",
            Self::World => "antnav world",
        }
    }
}

/// Reads `path` by its extension: `.map` MovingAI, `.yaml`/`.yml` ROS map_server, `.toml` an
/// antnav world file (rasterised at its resolution, not inflated), anything else (`.txt`, `.m`,
/// ...) the 0/1 matrix text of the ACO literature. Reader errors already name the file and line.
/// An image (`.pgm`, `.png`) is refused with a pointer to the map_server YAML that describes it.
pub fn load_grid(path: &Path) -> Result<OccupancyGrid> {
    let ext = extension(path);
    if matches!(ext.as_str(), "pgm" | "png" | "bmp" | "jpg" | "jpeg") {
        anyhow::bail!(
            "{}: an image alone is not a map (its resolution and origin are in the ROS \
             map_server YAML that names it); pass that .yaml",
            path.display()
        );
    }
    refuse_non_maps(path, &ext)?;
    Ok(match ext.as_str() {
        "map" => movingai::read_map(path)?,
        "yaml" | "yml" => ros::read_map_yaml(path)?,
        "toml" => antnav_world::World::from_file(path)?.rasterise()?,
        _ => matrix::read_matrix(path)?,
    })
}

/// Reads a world to drive in by its extension: `.toml` an antnav world file; `.yaml`/`.yml` a
/// ROS map_server map whose occupied and unknown cells become obstacles of its own resolution;
/// any other grid map (`.map`, 0/1 matrix) becomes blocks of `cell_size_m` (the way the
/// `worlds/*_blocks.toml` worlds are built from the paper's unit grids).
pub fn load_world(path: &Path, cell_size_m: f64) -> Result<antnav_world::World> {
    let ext = extension(path);
    refuse_non_maps(path, &ext)?;
    Ok(match ext.as_str() {
        "toml" => antnav_world::World::from_file(path)?,
        "yaml" | "yml" => {
            let grid = ros::read_map_yaml(path)?;
            let resolution_m = grid.resolution_m();
            antnav_world::World::from_grid(&grid, resolution_m)?
        }
        _ => {
            let grid = load_grid(path)?;
            antnav_world::World::from_grid(&grid, cell_size_m)?
        }
    })
}

/// The files of the map or world at `path` with their media types, for a recording's
/// attachments: a ROS map's YAML and its image; a world file and, when it has a `[ros_map]`,
/// that map's YAML and image; a grid map's text.
pub fn input_files(path: &Path) -> Result<Vec<(std::path::PathBuf, &'static str)>> {
    let image_type = |p: &Path| match extension(p).as_str() {
        "pgm" => "image/x-portable-graymap",
        "png" => "image/png",
        _ => "application/octet-stream",
    };
    Ok(match extension(path).as_str() {
        "yaml" | "yml" => {
            let image = ros::image_of(path)?;
            let t = image_type(&image);
            vec![(path.to_path_buf(), "application/yaml"), (image, t)]
        }
        "toml" => {
            let mut files = vec![(path.to_path_buf(), "application/toml")];
            let more = antnav_world::World::referenced_files(path)?;
            if let [yaml, image] = more.as_slice() {
                files.push((yaml.clone(), "application/yaml"));
                files.push((image.clone(), image_type(image)));
            }
            files
        }
        _ => vec![(path.to_path_buf(), "text/plain")],
    })
}

/// Refuses files that are no map before a map reader misreads them: robot descriptions by
/// their extension, and XML by its first character (the 0/1 matrix reader would report
/// `expected 0 or 1, found "<?xml"`).
fn refuse_non_maps(path: &Path, ext: &str) -> Result<()> {
    if matches!(ext, "urdf" | "xacro" | "sdf") {
        anyhow::bail!(
            "{}: a robot description, not a map; a robot goes to --robot, a map or world to --map/--world (.toml world, ROS map_server .yaml, MovingAI .map, 0/1 matrix .txt)",
            path.display()
        );
    }
    if !matches!(ext, "toml" | "yaml" | "yml" | "map")
        && let Ok(bytes) = std::fs::read(path)
        && bytes.iter().find(|b| !b.is_ascii_whitespace()) == Some(&b'<')
    {
        anyhow::bail!(
            "{}: XML, not a map (a 0/1 matrix has rows of 0 and 1); a URDF goes to --robot",
            path.display()
        );
    }
    Ok(())
}

/// The lower-case extension of `path` (empty when it has none).
fn extension(path: &Path) -> String {
    path.extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase)
        .unwrap_or_default()
}
