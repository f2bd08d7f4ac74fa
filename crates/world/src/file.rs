//! World files: TOML in metres, read with serde + toml.
//!
//! # Format
//!
//! ```toml
//! name = "lab_2p5m"                 # required, for reports
//! resolution_m = 0.05               # rasterisation resolution, optional, default 0.05
//!
//! [bounds]                          # the world's extent; required unless [blocks] or
//! min_m = [0.0, 0.0]                # [ros_map] is given, whose extent is then used
//! max_m = [2.5, 2.5]
//!
//! [walls]                           # optional: four walls enclosing the bounds, inside them
//! thickness_m = 0.05
//!
//! [blocks]                          # optional: a block world from a 0/1 matrix file
//! matrix = "sim2_simple_20x20.txt"  # path relative to this file (antnav_grid::io::matrix)
//! cell_size_m = 0.5                 # side of one matrix cell
//! origin_m = [0.0, 0.0]             # lower-left corner of the matrix, optional, default
//!                                   # bounds.min_m (or [0, 0] without bounds)
//!
//! [ros_map]                         # optional: a ROS map_server map (YAML + PGM)
//! yaml = "maps/lab.yaml"            # path relative to this file; the map's own resolution
//!                                   # and origin place it (antnav_grid::io::ros)
//!
//! [[obstacle]]                      # any number of these, in metres, world frame
//! kind = "rectangle"
//! centre_m = [1.0, 1.2]
//! size_m = [0.4, 0.3]               # full side lengths along the rectangle's own axes
//! yaw_deg = 30.0                    # or yaw_rad; optional, default 0 (counter-clockwise)
//!
//! [[obstacle]]
//! kind = "rectangle"                # an axis-aligned rectangle may give corners instead
//! min_m = [0.0, 1.0]
//! max_m = [1.2, 1.1]
//!
//! [[obstacle]]
//! kind = "circle"
//! centre_m = [2.0, 2.0]
//! radius_m = 0.2
//!
//! [[obstacle]]
//! kind = "polygon"                  # simple: at least 3 vertices, non-zero area, no edge
//! vertices_m = [[0, 0], [1, 0], [0.5, 0.8]]  # touching or crossing another; concave is fine
//! ```
//!
//! Block and map worlds have one rectangle obstacle per greedily merged rectangle of obstacle
//! cells (occupied or unknown), see [`crate::merge_obstacle_cells`]. [`World::obstacles`] holds,
//! in this order: the four walls, the block rectangles, the map rectangles, then the
//! `[[obstacle]]` tables in file order.
//!
//! Every error names the file, the 1-based line and the field, e.g.
//! ``worlds/office.toml:12: field `obstacle[3].radius_m`: must be positive, found -0.2``
//! (obstacle indices count the `[[obstacle]]` tables from 0). Unknown fields are errors.

use std::ops::Range;
use std::path::{Path, PathBuf};

use antnav_grid::GridOrigin;
use antnav_grid::io::MapError;
use nalgebra::{Point2, Vector2};
use serde::Deserialize;
use toml::Spanned;
use toml::de::{DeTable, DeValue};

use crate::merge::{grid_extent, obstacles_from_grid};
use crate::{Bounds, DEFAULT_RESOLUTION_M, Shape, World, WorldError};

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawWorld {
    name: Spanned<String>,
    resolution_m: Option<Spanned<f64>>,
    bounds: Option<Spanned<RawBounds>>,
    walls: Option<Spanned<RawWalls>>,
    blocks: Option<Spanned<RawBlocks>>,
    ros_map: Option<Spanned<RawRosMap>>,
    #[serde(default)]
    obstacle: Vec<Spanned<RawObstacle>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawBounds {
    min_m: Spanned<[f64; 2]>,
    max_m: Spanned<[f64; 2]>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawWalls {
    thickness_m: Spanned<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawBlocks {
    matrix: Spanned<String>,
    cell_size_m: Spanned<f64>,
    origin_m: Option<Spanned<[f64; 2]>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawRosMap {
    yaml: Spanned<String>,
}

/// One `[[obstacle]]` table: every field any kind uses; [`Loader::obstacle`] checks which
/// belong to the given kind.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawObstacle {
    kind: Spanned<String>,
    centre_m: Option<Spanned<[f64; 2]>>,
    size_m: Option<Spanned<[f64; 2]>>,
    min_m: Option<Spanned<[f64; 2]>>,
    max_m: Option<Spanned<[f64; 2]>>,
    yaw_deg: Option<Spanned<f64>>,
    yaw_rad: Option<Spanned<f64>>,
    radius_m: Option<Spanned<f64>>,
    vertices_m: Option<Spanned<Vec<[f64; 2]>>>,
}

impl RawObstacle {
    /// The fields given, by name, with their spans.
    fn given(&self) -> Vec<(&'static str, Range<usize>)> {
        let mut v = Vec::new();
        let mut add = |name, span: Option<Range<usize>>| {
            if let Some(s) = span {
                v.push((name, s));
            }
        };
        add("centre_m", self.centre_m.as_ref().map(Spanned::span));
        add("size_m", self.size_m.as_ref().map(Spanned::span));
        add("min_m", self.min_m.as_ref().map(Spanned::span));
        add("max_m", self.max_m.as_ref().map(Spanned::span));
        add("yaw_deg", self.yaw_deg.as_ref().map(Spanned::span));
        add("yaw_rad", self.yaw_rad.as_ref().map(Spanned::span));
        add("radius_m", self.radius_m.as_ref().map(Spanned::span));
        add("vertices_m", self.vertices_m.as_ref().map(Spanned::span));
        v
    }
}

/// The 1-based line holding byte `offset` of `text`.
fn line_of(text: &str, offset: usize) -> usize {
    let end = offset.min(text.len());
    text.as_bytes()[..end]
        .iter()
        .filter(|&&b| b == b'\n')
        .count()
        + 1
}

fn holds(outer: &Range<usize>, inner: &Range<usize>) -> bool {
    outer.start <= inner.start && inner.end <= outer.end
}

/// True when `value` or anything inside it spans `span`. (The span toml gives an element of an
/// array of tables is its `[[header]]` only, so the entries are searched too.)
fn value_holds(value: &Spanned<DeValue<'_>>, span: &Range<usize>) -> bool {
    holds(&value.span(), span)
        || match value.get_ref() {
            DeValue::Table(t) => t
                .iter()
                .any(|(k, v)| holds(&k.span(), span) || value_holds(v, span)),
            DeValue::Array(items) => items.iter().any(|v| value_holds(v, span)),
            _ => false,
        }
}

/// Appends to `path` the path (`obstacle[3].radius_m`) of the innermost key or value of
/// `table` that spans `span`.
fn path_at(table: &DeTable<'_>, span: &Range<usize>, path: &mut String) {
    for (key, value) in table {
        if holds(&key.span(), span) || value_holds(value, span) {
            if !path.is_empty() {
                path.push('.');
            }
            path.push_str(key.get_ref());
            value_path_at(value.get_ref(), span, path);
            return;
        }
    }
}

fn value_path_at(value: &DeValue<'_>, span: &Range<usize>, path: &mut String) {
    match value {
        DeValue::Table(t) => path_at(t, span, path),
        DeValue::Array(items) => {
            if let Some(i) = items.iter().position(|item| value_holds(item, span)) {
                path.push_str(&format!("[{i}]"));
                value_path_at(items[i].get_ref(), span, path);
            }
        }
        _ => {}
    }
}

/// Builds located errors for one file.
struct Loader<'a> {
    file: &'a str,
    text: &'a str,
    base_dir: PathBuf,
}

impl Loader<'_> {
    fn field(
        &self,
        span: Range<usize>,
        field: impl Into<String>,
        message: impl Into<String>,
    ) -> WorldError {
        WorldError::Field {
            file: self.file.to_owned(),
            line: line_of(self.text, span.start),
            field: field.into(),
            message: message.into(),
        }
    }

    /// A field missing from the top level: reported on the file's last line.
    fn missing_top(&self, field: &str, message: impl Into<String>) -> WorldError {
        WorldError::Field {
            file: self.file.to_owned(),
            line: self.text.lines().count().max(1),
            field: field.to_owned(),
            message: message.into(),
        }
    }

    /// A located error from toml's parse or deserialisation error.
    fn toml_error(&self, error: &toml::de::Error) -> WorldError {
        let message = error.message().trim().to_owned();
        let Some(span) = error.span() else {
            return WorldError::Syntax {
                file: self.file.to_owned(),
                line: 1,
                message,
            };
        };
        let line = line_of(self.text, span.start);
        let Ok(doc) = DeTable::parse(self.text) else {
            return WorldError::Syntax {
                file: self.file.to_owned(),
                line,
                message,
            };
        };
        let mut path = String::new();
        // An empty span (a field missing from the top level) lies in no table.
        if !span.is_empty() {
            path_at(doc.get_ref(), &span, &mut path);
        }
        // "missing field `x`" points at the table that lacks `x`: name the field itself.
        let missing = message
            .strip_prefix("missing field `")
            .and_then(|rest| rest.strip_suffix('`'));
        if let Some(name) = missing {
            if !path.is_empty() {
                path.push('.');
            }
            path.push_str(name);
            return WorldError::Field {
                file: self.file.to_owned(),
                line: if span.is_empty() {
                    self.text.lines().count().max(1)
                } else {
                    line
                },
                field: path,
                message: "missing".to_owned(),
            };
        }
        if path.is_empty() {
            WorldError::Syntax {
                file: self.file.to_owned(),
                line,
                message,
            }
        } else {
            WorldError::Field {
                file: self.file.to_owned(),
                line,
                field: path,
                message,
            }
        }
    }

    fn positive(&self, v: &Spanned<f64>, field: &str) -> Result<f64, WorldError> {
        let x = *v.get_ref();
        if x.is_finite() && x > 0.0 {
            Ok(x)
        } else {
            Err(self.field(v.span(), field, format!("must be positive, found {x}")))
        }
    }

    fn point(&self, v: &Spanned<[f64; 2]>, field: &str) -> Result<Point2<f64>, WorldError> {
        let [x, y] = *v.get_ref();
        if x.is_finite() && y.is_finite() {
            Ok(Point2::new(x, y))
        } else {
            Err(self.field(v.span(), field, format!("must be finite, found [{x}, {y}]")))
        }
    }

    fn map_file(&self, v: &Spanned<String>, field: &str, error: MapError) -> WorldError {
        WorldError::MapFile {
            file: self.file.to_owned(),
            line: line_of(self.text, v.span().start),
            field: field.to_owned(),
            error: Box::new(error),
        }
    }

    fn resolve(&self, relative: &str) -> PathBuf {
        self.base_dir.join(relative)
    }

    fn world(&self, raw: RawWorld) -> Result<World, WorldError> {
        let resolution_m = match &raw.resolution_m {
            Some(r) => self.positive(r, "resolution_m")?,
            None => DEFAULT_RESOLUTION_M,
        };
        let given_bounds = match &raw.bounds {
            Some(b) => Some(self.bounds(b.get_ref())?),
            None => None,
        };

        let mut obstacles = Vec::new();
        let mut extent: Option<Bounds> = None;
        let mut grow = |b: Bounds| {
            extent = Some(match extent {
                Some(e) => e.union(&b),
                None => b,
            });
        };
        let mut block_shapes = Vec::new();
        if let Some(blocks) = &raw.blocks {
            let blocks = blocks.get_ref();
            let cell_size_m = self.positive(&blocks.cell_size_m, "blocks.cell_size_m")?;
            let origin_m = match &blocks.origin_m {
                Some(o) => self.point(o, "blocks.origin_m")?,
                None => given_bounds.map_or(Point2::origin(), |b| b.min_m),
            };
            let path = self.resolve(blocks.matrix.get_ref());
            let grid = antnav_grid::io::matrix::read_matrix(&path)
                .map_err(|e| self.map_file(&blocks.matrix, "blocks.matrix", e))?;
            let origin = GridOrigin {
                x_m: origin_m.x,
                y_m: origin_m.y,
                yaw_rad: 0.0,
            };
            grow(grid_extent(&grid, cell_size_m, origin));
            block_shapes = obstacles_from_grid(&grid, cell_size_m, origin);
        }
        let mut map_shapes = Vec::new();
        if let Some(map) = &raw.ros_map {
            let map = map.get_ref();
            let path = self.resolve(map.yaml.get_ref());
            let grid = antnav_grid::io::ros::read_map_yaml(&path)
                .map_err(|e| self.map_file(&map.yaml, "ros_map.yaml", e))?;
            let origin = grid.origin();
            grow(grid_extent(&grid, grid.resolution_m(), origin));
            map_shapes = obstacles_from_grid(&grid, grid.resolution_m(), origin);
        }
        let bounds = match (given_bounds, extent) {
            (Some(b), _) => b,
            (None, Some(e)) => e,
            (None, None) => {
                return Err(self.missing_top(
                    "bounds",
                    "missing (required unless [blocks] or [ros_map] gives the extent)",
                ));
            }
        };
        if resolution_m > bounds.width_m().min(bounds.height_m()) {
            let span = raw.resolution_m.as_ref().map_or(0..0, Spanned::span);
            return Err(self.field(
                span,
                "resolution_m",
                format!(
                    "{resolution_m} m is larger than the world ({} m x {} m)",
                    bounds.width_m(),
                    bounds.height_m()
                ),
            ));
        }
        if let Some(walls) = &raw.walls {
            let t = &walls.get_ref().thickness_m;
            let thickness_m = self.positive(t, "walls.thickness_m")?;
            if 2.0 * thickness_m >= bounds.width_m().min(bounds.height_m()) {
                return Err(self.field(
                    t.span(),
                    "walls.thickness_m",
                    format!("{thickness_m} m walls leave no room inside the bounds"),
                ));
            }
            obstacles.extend(World::boundary_walls(&bounds, thickness_m));
        }
        obstacles.append(&mut block_shapes);
        obstacles.append(&mut map_shapes);
        for (i, o) in raw.obstacle.iter().enumerate() {
            obstacles.push(self.obstacle(i, o)?);
        }
        Ok(World {
            name: raw.name.into_inner(),
            bounds,
            resolution_m,
            obstacles,
        })
    }

    fn bounds(&self, raw: &RawBounds) -> Result<Bounds, WorldError> {
        let min_m = self.point(&raw.min_m, "bounds.min_m")?;
        let max_m = self.point(&raw.max_m, "bounds.max_m")?;
        if !(min_m.x < max_m.x && min_m.y < max_m.y) {
            return Err(self.field(
                raw.max_m.span(),
                "bounds.max_m",
                format!(
                    "[{}, {}] must lie above and right of min_m [{}, {}]",
                    max_m.x, max_m.y, min_m.x, min_m.y
                ),
            ));
        }
        Ok(Bounds { min_m, max_m })
    }

    fn obstacle(&self, index: usize, raw: &Spanned<RawObstacle>) -> Result<Shape, WorldError> {
        let table_span = raw.span();
        let o = raw.get_ref();
        let name = |field: &str| format!("obstacle[{index}].{field}");
        let kind = o.kind.get_ref().as_str();
        let (allowed, required): (&[&str], &[&str]) = match kind {
            "rectangle" => {
                if o.min_m.is_some() || o.max_m.is_some() {
                    (&["min_m", "max_m"], &["min_m", "max_m"])
                } else {
                    (
                        &["centre_m", "size_m", "yaw_deg", "yaw_rad"],
                        &["centre_m", "size_m"],
                    )
                }
            }
            "circle" => (&["centre_m", "radius_m"], &["centre_m", "radius_m"]),
            "polygon" => (&["vertices_m"], &["vertices_m"]),
            other => {
                return Err(self.field(
                    o.kind.span(),
                    name("kind"),
                    format!(
                        "unknown kind {other:?}: expected \"rectangle\", \"circle\" or \"polygon\""
                    ),
                ));
            }
        };
        let given = o.given();
        for (field, span) in &given {
            if !allowed.contains(field) {
                let hint = if kind == "rectangle" {
                    " (a rectangle has centre_m, size_m and yaw_deg or yaw_rad, or min_m and max_m)"
                } else {
                    ""
                };
                return Err(self.field(
                    span.clone(),
                    name(field),
                    format!("not a field of a {kind}{hint}"),
                ));
            }
        }
        for field in required {
            if !given.iter().any(|(g, _)| g == field) {
                return Err(self.field(
                    table_span.clone(),
                    name(field),
                    format!("missing (a {kind} needs {})", required.join(" and ")),
                ));
            }
        }
        // Every required field is present here, so the `ok_or` branches cannot be taken; they
        // keep the code free of unwraps.
        let need = |field: &str| self.field(table_span.clone(), name(field), "missing");
        match kind {
            "rectangle" if o.min_m.is_some() => {
                let lo = o.min_m.as_ref().ok_or_else(|| need("min_m"))?;
                let hi = o.max_m.as_ref().ok_or_else(|| need("max_m"))?;
                let min_m = self.point(lo, &name("min_m"))?;
                let max_m = self.point(hi, &name("max_m"))?;
                if !(min_m.x < max_m.x && min_m.y < max_m.y) {
                    return Err(self.field(
                        hi.span(),
                        name("max_m"),
                        format!(
                            "[{}, {}] must lie above and right of min_m [{}, {}]",
                            max_m.x, max_m.y, min_m.x, min_m.y
                        ),
                    ));
                }
                Ok(Shape::axis_aligned_box(min_m, max_m))
            }
            "rectangle" => {
                let c = o.centre_m.as_ref().ok_or_else(|| need("centre_m"))?;
                let s = o.size_m.as_ref().ok_or_else(|| need("size_m"))?;
                let centre_m = self.point(c, &name("centre_m"))?;
                let [sx, sy] = *s.get_ref();
                if !(sx.is_finite() && sy.is_finite() && sx > 0.0 && sy > 0.0) {
                    return Err(self.field(
                        s.span(),
                        name("size_m"),
                        format!("both sides must be positive, found [{sx}, {sy}]"),
                    ));
                }
                let yaw_rad = match (&o.yaw_deg, &o.yaw_rad) {
                    (Some(_), Some(r)) => {
                        return Err(self.field(
                            r.span(),
                            name("yaw_rad"),
                            "give yaw_deg or yaw_rad, not both",
                        ));
                    }
                    (Some(d), None) => finite(self, d, &name("yaw_deg"))?.to_radians(),
                    (None, Some(r)) => finite(self, r, &name("yaw_rad"))?,
                    (None, None) => 0.0,
                };
                Ok(Shape::Rectangle {
                    centre_m,
                    half_extents_m: Vector2::new(sx / 2.0, sy / 2.0),
                    yaw_rad,
                })
            }
            "circle" => {
                let c = o.centre_m.as_ref().ok_or_else(|| need("centre_m"))?;
                let r = o.radius_m.as_ref().ok_or_else(|| need("radius_m"))?;
                Ok(Shape::Circle {
                    centre_m: self.point(c, &name("centre_m"))?,
                    radius_m: self.positive(r, &name("radius_m"))?,
                })
            }
            _ => {
                let v = o.vertices_m.as_ref().ok_or_else(|| need("vertices_m"))?;
                let vertices_m: Vec<Point2<f64>> = v
                    .get_ref()
                    .iter()
                    .map(|&[x, y]| Point2::new(x, y))
                    .collect();
                // Triangulating checks that the polygon is simple and that the rasteriser
                // will be able to use it.
                crate::polygon::triangulate(&vertices_m)
                    .map_err(|m| self.field(v.span(), name("vertices_m"), m))?;
                Ok(Shape::Polygon { vertices_m })
            }
        }
    }
}

fn finite(loader: &Loader<'_>, v: &Spanned<f64>, field: &str) -> Result<f64, WorldError> {
    let x = *v.get_ref();
    if x.is_finite() {
        Ok(x)
    } else {
        Err(loader.field(v.span(), field, format!("must be finite, found {x}")))
    }
}

impl World {
    /// Reads a world file (format in the [module docs](mod@crate::file)). Relative map paths in
    /// it are resolved against the file's directory; errors name the file as `path` shows.
    pub fn from_file(path: &Path) -> Result<World, WorldError> {
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|error| WorldError::Io {
            file: file.clone(),
            error,
        })?;
        World::from_toml_str(&text, &file)
    }

    /// The files a world file reads besides itself: the YAML and the image of its `[ros_map]`,
    /// if it has one (for a recording's attachments). The file is parsed as by
    /// [`World::from_file`], so the same errors name the same fields.
    pub fn referenced_files(path: &Path) -> Result<Vec<PathBuf>, WorldError> {
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|error| WorldError::Io {
            file: file.clone(),
            error,
        })?;
        let loader = Loader {
            file: &file,
            text: &text,
            base_dir: path.parent().map(Path::to_path_buf).unwrap_or_default(),
        };
        let raw: RawWorld = toml::from_str(&text).map_err(|e| loader.toml_error(&e))?;
        let Some(map) = &raw.ros_map else {
            return Ok(Vec::new());
        };
        let yaml = loader.resolve(map.get_ref().yaml.get_ref());
        let image = antnav_grid::io::ros::image_of(&yaml)
            .map_err(|e| loader.map_file(&map.get_ref().yaml, "ros_map.yaml", e))?;
        Ok(vec![yaml, image])
    }

    /// Parses world-file text; `source_name` names it in errors, and relative map paths are
    /// resolved against `source_name`'s directory when it is read as a path (the current
    /// directory when it has none).
    pub fn from_toml_str(text: &str, source_name: &str) -> Result<World, WorldError> {
        let loader = Loader {
            file: source_name,
            text,
            base_dir: Path::new(source_name)
                .parent()
                .map(Path::to_path_buf)
                .unwrap_or_default(),
        };
        let raw: RawWorld = toml::from_str(text).map_err(|e| loader.toml_error(&e))?;
        loader.world(raw)
    }
}
