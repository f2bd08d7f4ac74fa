//! ROS map_server maps: a YAML metadata file and a PGM image.
//!
//! YAML keys (<http://wiki.ros.org/map_server>, "YAML format"):
//! - `image` (required): the image file, absolute or relative to the YAML file's folder;
//! - `resolution` (required): m per pixel, > 0;
//! - `origin` (required): `[x, y, yaw]`, the pose of the lower-left pixel (our [`GridOrigin`]);
//! - `occupied_thresh`, `free_thresh` (required): in [0, 1], `free_thresh ≤ occupied_thresh`;
//! - `negate` (0/1 or false/true; optional here, default 0, although ROS 1 requires it);
//! - `mode` (optional): `trinary` (default), `scale` or `raw`.
//!
//! Other keys are ignored, as map_server does. The file must be flat `key: value` lines (the
//! `origin` may also be a block list of three `- value` lines); `#` comments, quoted strings and
//! `---` / `...` markers are accepted; anything nested is an error with its line.
//!
//! Pixel interpretation, following map_server's documentation: for a pixel value x scaled to
//! 0..=255, p = (255 − x) / 255 (or p = x / 255 when `negate` is set);
//! - `trinary`: p > occupied_thresh → Occupied, p < free_thresh → Free, otherwise Unknown;
//! - `scale`: map_server grades the values in between to costs 1..99 and reads transparency as
//!   unknown; this grid has no graded costs and PGM no alpha, so `scale` reads exactly as
//!   `trinary` (values in between are Unknown, i.e. not traversable);
//! - `raw`: map_server outputs x itself as the `nav_msgs/OccupancyGrid` value, so here x ≤ 100 is
//!   read as p = x / 100 with the thresholds above and x > 100 (255 is −1) is Unknown; `negate`
//!   does not apply.
//!
//! Images: binary PGM (P5, 8-bit, and 16-bit big-endian for maxval > 255) and ASCII PGM (P2),
//! `#` comments in the header; values are scaled to 0..=255 by `round(v · 255 / maxval)`. Image
//! row 0 is the top of the map. PNG and other formats are not read.
//!
//! [`write_map_yaml`] writes what map_saver writes: a P5 image with free 254, occupied 0, unknown
//! 205 and a YAML with `negate: 0`, `occupied_thresh: 0.65`, `free_thresh: 0.196` and
//! `mode: trinary`, which reads back to the same grid.

use std::io::Write;
use std::path::{Path, PathBuf};

use super::{MapError, Src, last_line, numbered_lines, read_bytes, read_text, shown};
use crate::{CellState, GridCoord, GridOrigin, OccupancyGrid};

/// How pixel values become cells (the YAML `mode`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum MapMode {
    /// Occupied above `occupied_thresh`, free below `free_thresh`, unknown between.
    #[default]
    Trinary,
    /// As [`MapMode::Trinary`] here (see the module docs).
    Scale,
    /// The pixel value is the occupancy in percent (see the module docs).
    Raw,
}

impl MapMode {
    /// The YAML spelling.
    pub fn name(self) -> &'static str {
        match self {
            MapMode::Trinary => "trinary",
            MapMode::Scale => "scale",
            MapMode::Raw => "raw",
        }
    }
}

/// The contents of a map_server YAML file.
#[derive(Debug, Clone, PartialEq)]
pub struct MapYaml {
    /// The `image` value as written.
    pub image: String,
    /// 1-based line of the `image` key, for errors about the image.
    pub image_line: usize,
    /// Cell side, m.
    pub resolution_m: f64,
    /// `origin: [x, y, yaw]`.
    pub origin: GridOrigin,
    /// `negate`.
    pub negate: bool,
    /// `occupied_thresh`.
    pub occupied_thresh: f64,
    /// `free_thresh`.
    pub free_thresh: f64,
    /// `mode`.
    pub mode: MapMode,
}

/// Parses the text of a map_server YAML file; `source` names it in errors.
pub fn parse_map_yaml(text: &str, source: &str) -> Result<MapYaml, MapError> {
    let src = Src::new(source);
    let mut entries: Vec<(String, usize, Value)> = Vec::new();
    // A key with an empty value, its line, and the `- item` lines read under it so far.
    let mut pending_list: Option<(String, usize, ListItems)> = None;
    for (line, raw) in numbered_lines(text) {
        let content = strip_comment(raw);
        if content.trim().is_empty() {
            continue;
        }
        let trimmed = content.trim();
        if pending_list.is_some() && trimmed.starts_with('-') && trimmed != "---" {
            let item = trimmed[1..].trim();
            if let Some((_, _, items)) = pending_list.as_mut() {
                items.push((line, item.to_owned()));
            }
            continue;
        }
        if let Some((key, key_line, items)) = pending_list.take() {
            entries.push((key, key_line, Value::block(items)));
        }
        if trimmed == "---" || trimmed == "..." {
            continue;
        }
        if content.starts_with(char::is_whitespace) {
            return Err(src.syntax(
                line,
                format!(
                    "indented line {}: only flat `key: value` lines are supported",
                    shown(trimmed)
                ),
            ));
        }
        let Some((key, value)) = content.split_once(':') else {
            return Err(src.syntax(
                line,
                format!("expected `key: value`, found {}", shown(trimmed)),
            ));
        };
        let key = key.trim();
        if key.is_empty() || !key.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
            return Err(src.syntax(line, format!("bad key {}", shown(key))));
        }
        if entries.iter().any(|(k, _, _)| k == key) {
            return Err(src.field(line, key, "given twice"));
        }
        let value = value.trim();
        if value.is_empty() {
            pending_list = Some((key.to_owned(), line, Vec::new()));
        } else if let Some(inner) = value.strip_prefix('[') {
            let Some(inner) = inner.strip_suffix(']') else {
                return Err(src.field(line, key, "unterminated `[` list"));
            };
            let items = if inner.trim().is_empty() {
                Vec::new()
            } else {
                inner
                    .split(',')
                    .map(|s| (line, s.trim().to_owned()))
                    .collect()
            };
            entries.push((key.to_owned(), line, Value::List(items)));
        } else {
            let scalar = unquote(value).ok_or_else(|| {
                src.field(line, key, format!("badly quoted value {}", shown(value)))
            })?;
            entries.push((key.to_owned(), line, Value::Scalar(scalar)));
        }
    }
    if let Some((key, key_line, items)) = pending_list.take() {
        entries.push((key, key_line, Value::block(items)));
    }

    let end = last_line(text);
    let find = |key: &str| entries.iter().find(|(k, _, _)| k == key);
    let scalar = |key: &str| -> Result<Option<(usize, &str)>, MapError> {
        match find(key) {
            None => Ok(None),
            Some((_, line, Value::Scalar(s))) => Ok(Some((*line, s.as_str()))),
            Some((_, line, Value::List(_))) => {
                Err(src.field(*line, key, "expected a single value, found a list"))
            }
        }
    };
    let required = |key: &str| -> Result<(usize, &str), MapError> {
        scalar(key)?.ok_or_else(|| src.field(end, key, "missing"))
    };
    let number = |key: &str, line: usize, s: &str| -> Result<f64, MapError> {
        s.parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(|| src.field(line, key, format!("expected a number, found {}", shown(s))))
    };

    let (image_line, image) = required("image")?;
    if image.is_empty() {
        return Err(src.field(image_line, "image", "empty image path"));
    }

    let (line, s) = required("resolution")?;
    let resolution_m = number("resolution", line, s)?;
    if resolution_m <= 0.0 {
        return Err(src.field(
            line,
            "resolution",
            format!("expected a positive number, found {}", shown(s)),
        ));
    }

    let origin = match find("origin") {
        None => return Err(src.field(end, "origin", "missing")),
        Some((_, line, Value::Scalar(s))) => {
            return Err(src.field(
                *line,
                "origin",
                format!("expected a list [x, y, yaw], found {}", shown(s)),
            ));
        }
        Some((_, line, Value::List(items))) => {
            if items.len() != 3 {
                return Err(src.field(
                    *line,
                    "origin",
                    format!("expected 3 values [x, y, yaw], found {}", items.len()),
                ));
            }
            let mut v = [0.0; 3];
            for (slot, (item_line, item)) in v.iter_mut().zip(items) {
                *slot = number("origin", *item_line, item)?;
            }
            GridOrigin {
                x_m: v[0],
                y_m: v[1],
                yaw_rad: v[2],
            }
        }
    };

    let thresh = |key: &str| -> Result<(usize, f64), MapError> {
        let (line, s) = required(key)?;
        let v = number(key, line, s)?;
        if !(0.0..=1.0).contains(&v) {
            return Err(src.field(line, key, format!("{v} is outside [0, 1]")));
        }
        Ok((line, v))
    };
    let (occ_line, occupied_thresh) = thresh("occupied_thresh")?;
    let (_, free_thresh) = thresh("free_thresh")?;
    if occupied_thresh < free_thresh {
        return Err(src.field(
            occ_line,
            "occupied_thresh",
            format!("{occupied_thresh} is below free_thresh {free_thresh}"),
        ));
    }

    let negate = match scalar("negate")? {
        None => false,
        Some((_, "0" | "false" | "False" | "FALSE")) => false,
        Some((_, "1" | "true" | "True" | "TRUE")) => true,
        Some((line, s)) => {
            return Err(src.field(
                line,
                "negate",
                format!("expected 0, 1, false or true, found {}", shown(s)),
            ));
        }
    };
    let mode = match scalar("mode")? {
        None | Some((_, "trinary")) => MapMode::Trinary,
        Some((_, "scale")) => MapMode::Scale,
        Some((_, "raw")) => MapMode::Raw,
        Some((line, s)) => {
            return Err(src.field(
                line,
                "mode",
                format!("expected trinary, scale or raw, found {}", shown(s)),
            ));
        }
    };
    Ok(MapYaml {
        image: image.to_owned(),
        image_line,
        resolution_m,
        origin,
        negate,
        occupied_thresh,
        free_thresh,
        mode,
    })
}

/// List items with their 1-based lines.
type ListItems = Vec<(usize, String)>;

#[derive(Debug)]
enum Value {
    Scalar(String),
    /// Items with their lines.
    List(ListItems),
}

impl Value {
    /// A key with an empty value and the `- item` lines under it: a list, or an empty scalar
    /// when no item follows.
    fn block(items: ListItems) -> Self {
        if items.is_empty() {
            Value::Scalar(String::new())
        } else {
            Value::List(items)
        }
    }
}

/// `line` without a `#` comment (a `#` at the start or after whitespace, outside quotes; a
/// quote opens a quoted scalar only where a value starts, after `:`, `[`, `,` or `-`).
fn strip_comment(line: &str) -> &str {
    let mut quote = None;
    let mut prev_space = true;
    let mut prev_solid = None;
    for (i, c) in line.char_indices() {
        match quote {
            Some(q) if c == q => quote = None,
            Some(_) => {}
            None if (c == '"' || c == '\'')
                && matches!(prev_solid, None | Some(':' | '[' | ',' | '-')) =>
            {
                quote = Some(c)
            }
            None if c == '#' && prev_space => return &line[..i],
            None => {}
        }
        prev_space = c.is_whitespace();
        if !prev_space {
            prev_solid = Some(c);
        }
    }
    line
}

/// The value of a plain, `'single'` or `"double"` quoted YAML scalar (`\"` and `\\` escapes in
/// double quotes, `''` in single quotes); `None` when a quote is not closed.
fn unquote(value: &str) -> Option<String> {
    if let Some(rest) = value.strip_prefix('"') {
        let inner = rest.strip_suffix('"')?;
        let mut out = String::new();
        let mut chars = inner.chars();
        while let Some(c) = chars.next() {
            if c == '\\' {
                out.push(chars.next()?);
            } else {
                out.push(c);
            }
        }
        Some(out)
    } else if let Some(rest) = value.strip_prefix('\'') {
        Some(rest.strip_suffix('\'')?.replace("''", "'"))
    } else {
        Some(value.to_owned())
    }
}

/// A greyscale PGM image, rows top first.
#[derive(Debug, Clone, PartialEq)]
pub struct PgmImage {
    /// Columns.
    pub width: usize,
    /// Rows.
    pub height: usize,
    /// The header's maxval (1..=65535).
    pub max_value: u16,
    /// Row-major pixel values, row 0 at the top, each ≤ `max_value`.
    pub pixels: Vec<u16>,
}

impl PgmImage {
    /// Pixel `i` scaled to 0..=255.
    pub fn value_255(&self, i: usize) -> u8 {
        let v = u32::from(self.pixels[i]);
        let m = u32::from(self.max_value);
        if m == 255 {
            v as u8
        } else {
            ((v * 255 + m / 2) / m).min(255) as u8
        }
    }
}

/// Parses a PGM image (P5 binary or P2 ASCII); `source` names it in errors.
pub fn parse_pgm(bytes: &[u8], source: &str) -> Result<PgmImage, MapError> {
    let src = Src::new(source);
    let mut r = PgmReader {
        bytes,
        pos: 0,
        line: 1,
        src,
    };
    let magic = match bytes.get(..2) {
        Some(b"P5") => 5,
        Some(b"P2") => 2,
        _ => {
            return Err(src.syntax(
                1,
                "not a PGM image (expected magic P5 or P2; PNG and other formats are not read)",
            ));
        }
    };
    r.pos = 2;
    let (width_line, width) = r.header_number("width")?;
    let (height_line, height) = r.header_number("height")?;
    let (maxval_line, maxval) = r.header_number("maxval")?;
    if width == 0 {
        return Err(src.field(width_line, "width", "must be positive"));
    }
    if height == 0 {
        return Err(src.field(height_line, "height", "must be positive"));
    }
    if !(1..=65535).contains(&maxval) {
        return Err(src.field(
            maxval_line,
            "maxval",
            format!("{maxval} is outside 1..=65535"),
        ));
    }
    let max_value = maxval as u16;
    let count = width
        .checked_mul(height)
        .filter(|&n| n <= isize::MAX as usize / 2)
        .ok_or_else(|| src.syntax(r.line, format!("image size {width}x{height} is too large")))?;
    let pixels = if magic == 5 {
        // Exactly one whitespace byte ends the header.
        match bytes.get(r.pos) {
            Some(b) if b.is_ascii_whitespace() => r.pos += 1,
            _ => {
                return Err(src.syntax(
                    r.line,
                    "expected one whitespace byte between maxval and the pixel data",
                ));
            }
        }
        let bytes_per = if maxval > 255 { 2 } else { 1 };
        let start = r.pos;
        let need = count * bytes_per;
        let data = &bytes[start..];
        if data.len() < need {
            return Err(src.binary(
                start + data.len(),
                format!(
                    "pixel data truncated: {} of {need} bytes for {width}x{height}",
                    data.len()
                ),
            ));
        }
        if data.len() > need {
            return Err(src.binary(
                start + need,
                format!(
                    "{} bytes after the {width}x{height} pixel data",
                    data.len() - need
                ),
            ));
        }
        let pixels: Vec<u16> = if bytes_per == 1 {
            data.iter().map(|&b| u16::from(b)).collect()
        } else {
            data.chunks_exact(2)
                .map(|p| u16::from_be_bytes([p[0], p[1]]))
                .collect()
        };
        if let Some(i) = pixels.iter().position(|&p| p > max_value) {
            return Err(src.binary(
                start + i * bytes_per,
                format!("pixel value {} exceeds maxval {maxval}", pixels[i]),
            ));
        }
        pixels
    } else {
        // Every value takes at least two bytes of the text (a digit and a separator), so no
        // more are reserved than the file can hold, whatever its header claims.
        let mut pixels = Vec::with_capacity(count.min(bytes.len() / 2 + 1));
        while let Some((line, v)) = r.next_number()? {
            if pixels.len() == count {
                return Err(src.syntax(
                    line,
                    format!("more than the {width}x{height} = {count} values the header announces"),
                ));
            }
            if v > maxval {
                return Err(src.syntax(line, format!("pixel value {v} exceeds maxval {maxval}")));
            }
            pixels.push(v as u16);
        }
        if pixels.len() < count {
            return Err(src.syntax(
                r.end_line(),
                format!(
                    "P2 data has {} values, the header announces {width}x{height} = {count}",
                    pixels.len()
                ),
            ));
        }
        pixels
    };
    Ok(PgmImage {
        width,
        height,
        max_value,
        pixels,
    })
}

struct PgmReader<'a> {
    bytes: &'a [u8],
    pos: usize,
    line: usize,
    src: Src<'a>,
}

impl PgmReader<'_> {
    /// The last line of the file (the line count, not counting an empty line after a final
    /// newline).
    fn end_line(&self) -> usize {
        if self.bytes.last() == Some(&b'\n') {
            (self.line - 1).max(1)
        } else {
            self.line
        }
    }

    /// Skips whitespace and `#` comments.
    fn skip_space(&mut self) {
        while let Some(&b) = self.bytes.get(self.pos) {
            if b == b'#' {
                while let Some(&c) = self.bytes.get(self.pos) {
                    if c == b'\n' {
                        break;
                    }
                    self.pos += 1;
                }
            } else if b.is_ascii_whitespace() {
                if b == b'\n' {
                    self.line += 1;
                }
                self.pos += 1;
            } else {
                break;
            }
        }
    }

    /// The next decimal number with its line, or `None` at the end.
    fn next_number(&mut self) -> Result<Option<(usize, usize)>, MapError> {
        self.skip_space();
        let start = self.pos;
        if start >= self.bytes.len() {
            return Ok(None);
        }
        while self
            .bytes
            .get(self.pos)
            .is_some_and(|b| !b.is_ascii_whitespace() && *b != b'#')
        {
            self.pos += 1;
        }
        let token = &self.bytes[start..self.pos];
        let text = String::from_utf8_lossy(token);
        let n = text
            .parse::<usize>()
            .ok()
            .filter(|_| token.iter().all(u8::is_ascii_digit))
            .ok_or_else(|| {
                self.src.syntax(
                    self.line,
                    format!("expected a non-negative integer, found {}", shown(&text)),
                )
            })?;
        Ok(Some((self.line, n)))
    }

    /// A header number: width, height or maxval.
    fn header_number(&mut self, field: &str) -> Result<(usize, usize), MapError> {
        // The magic must be followed by whitespace.
        if self.pos == 2 && !self.bytes.get(2).is_some_and(u8::is_ascii_whitespace) {
            return Err(self
                .src
                .syntax(1, "expected whitespace after the magic number"));
        }
        match self.next_number() {
            Ok(Some(found)) => Ok(found),
            Ok(None) => Err(self
                .src
                .field(self.end_line(), field, "missing (header truncated)")),
            Err(MapError::Syntax { line, message, .. }) => {
                Err(self.src.field(line, field, message))
            }
            Err(e) => Err(e),
        }
    }
}

/// The cell a pixel value (0..=255) stands for under `meta`'s thresholds, negate and mode.
pub fn cell_from_pixel(meta: &MapYaml, value_255: u8) -> CellState {
    let p = match meta.mode {
        MapMode::Raw => {
            if value_255 > 100 {
                return CellState::Unknown;
            }
            f64::from(value_255) / 100.0
        }
        MapMode::Trinary | MapMode::Scale => {
            if meta.negate {
                f64::from(value_255) / 255.0
            } else {
                f64::from(255 - value_255) / 255.0
            }
        }
    };
    if p > meta.occupied_thresh {
        CellState::Occupied
    } else if p < meta.free_thresh {
        CellState::Free
    } else {
        CellState::Unknown
    }
}

/// The grid of `image` read under `meta`; `source` names the image in errors.
pub fn grid_from_image(
    meta: &MapYaml,
    image: &PgmImage,
    source: &str,
) -> Result<OccupancyGrid, MapError> {
    let cells = (0..image.pixels.len())
        .map(|i| cell_from_pixel(meta, image.value_255(i)))
        .collect();
    Ok(
        OccupancyGrid::from_rows_top_first(image.width, image.height, meta.resolution_m, cells)
            .map_err(|e| Src::new(source).grid(e))?
            .with_origin(meta.origin),
    )
}

/// Reads a map_server YAML file and the PGM image it names.
pub fn read_map_yaml(path: &Path) -> Result<OccupancyGrid, MapError> {
    let yaml_name = path.display().to_string();
    let meta = parse_map_yaml(&read_text(path)?, &yaml_name)?;
    let image_path = image_path(path, &meta.image);
    let bytes = read_bytes(&image_path).map_err(|e| match e {
        MapError::Io { error, .. } => Src::new(&yaml_name).field(
            meta.image_line,
            "image",
            format!("cannot read {}: {error}", image_path.display()),
        ),
        other => other,
    })?;
    let image_name = image_path.display().to_string();
    let image = parse_pgm(&bytes, &image_name)?;
    grid_from_image(&meta, &image, &image_name)
}

/// The image path of a YAML at `yaml_path`: `image` itself when absolute, else relative to the
/// YAML's folder.
/// The image file a map_server YAML names (resolved against the YAML's folder), read from
/// the YAML; the image itself is not read.
pub fn image_of(yaml_path: &Path) -> Result<PathBuf, MapError> {
    let meta = parse_map_yaml(&read_text(yaml_path)?, &yaml_path.display().to_string())?;
    Ok(image_path(yaml_path, &meta.image))
}

fn image_path(yaml_path: &Path, image: &str) -> PathBuf {
    let image = Path::new(image);
    if image.is_absolute() {
        image.to_path_buf()
    } else {
        yaml_path
            .parent()
            .unwrap_or_else(|| Path::new(""))
            .join(image)
    }
}

/// PGM value written for free cells (as map_saver).
pub const PGM_FREE: u8 = 254;
/// PGM value written for occupied cells.
pub const PGM_OCCUPIED: u8 = 0;
/// PGM value written for unknown cells.
pub const PGM_UNKNOWN: u8 = 205;

/// The P5 bytes of `grid` (rows top first; free 254, occupied 0, unknown 205).
pub fn pgm_bytes(grid: &OccupancyGrid) -> Vec<u8> {
    let header = format!(
        "P5\n# CREATOR: antnav {} m/pix\n{} {}\n255\n",
        grid.resolution_m(),
        grid.width(),
        grid.height()
    );
    let mut out = Vec::with_capacity(header.len() + grid.len());
    out.extend_from_slice(header.as_bytes());
    for y in (0..grid.height()).rev() {
        for x in 0..grid.width() {
            out.push(match grid.get(GridCoord::new(x, y)) {
                CellState::Free => PGM_FREE,
                CellState::Occupied => PGM_OCCUPIED,
                CellState::Unknown => PGM_UNKNOWN,
            });
        }
    }
    out
}

/// The YAML text describing `grid` with image file `image` (see the module docs).
pub fn yaml_text(grid: &OccupancyGrid, image: &str) -> String {
    let plain = !image.is_empty()
        && !image.starts_with(char::is_whitespace)
        && !image.ends_with(char::is_whitespace)
        && !image.contains([':', '#', '"', '\'', '[', ']', '\\', '\n']);
    let image = if plain {
        image.to_owned()
    } else {
        format!("\"{}\"", image.replace('\\', "\\\\").replace('"', "\\\""))
    };
    let o = grid.origin();
    format!(
        "image: {image}\nresolution: {}\norigin: [{}, {}, {}]\nnegate: 0\n\
         occupied_thresh: 0.65\nfree_thresh: 0.196\nmode: trinary\n",
        grid.resolution_m(),
        o.x_m,
        o.y_m,
        o.yaw_rad
    )
}

/// Writes `grid` as `yaml_path` plus `<stem>.pgm` beside it. Both files are first written to
/// temporary files in the same folder and then renamed over the targets, so a failure leaves no
/// half-written file (temporary files are removed; if only the second rename fails, the new PGM
/// sits beside the old YAML).
pub fn write_map_yaml(grid: &OccupancyGrid, yaml_path: &Path) -> Result<(), MapError> {
    let yaml_name = yaml_path.display().to_string();
    let stem = yaml_path
        .file_stem()
        .and_then(|s| s.to_str())
        .filter(|s| !s.is_empty())
        .ok_or_else(|| MapError::Io {
            file: yaml_name.clone(),
            action: "cannot derive the image name",
            error: std::io::Error::new(
                std::io::ErrorKind::InvalidInput,
                "the YAML path needs a UTF-8 file name",
            ),
        })?;
    let pgm_file = format!("{stem}.pgm");
    let dir = yaml_path.parent().unwrap_or_else(|| Path::new(""));
    let pgm_path = dir.join(&pgm_file);
    let pid = std::process::id();
    let pgm_tmp = dir.join(format!(".{pgm_file}.tmp{pid}"));
    let yaml_tmp = dir.join(format!(".{stem}.yaml.tmp{pid}"));

    let result = (|| {
        write_file(&pgm_tmp, &pgm_bytes(grid))?;
        write_file(&yaml_tmp, yaml_text(grid, &pgm_file).as_bytes())?;
        rename(&pgm_tmp, &pgm_path)?;
        rename(&yaml_tmp, yaml_path)
    })();
    if result.is_err() {
        // Best effort: the temporary files may not exist.
        let _ = std::fs::remove_file(&pgm_tmp);
        let _ = std::fs::remove_file(&yaml_tmp);
    }
    result
}

fn write_file(path: &Path, bytes: &[u8]) -> Result<(), MapError> {
    let io = |error| MapError::Io {
        file: path.display().to_string(),
        action: "cannot write",
        error,
    };
    let mut f = std::fs::File::create(path).map_err(io)?;
    f.write_all(bytes).map_err(io)?;
    f.sync_all().map_err(io)
}

fn rename(from: &Path, to: &Path) -> Result<(), MapError> {
    std::fs::rename(from, to).map_err(|error| MapError::Io {
        file: to.display().to_string(),
        action: "cannot move the finished file into place",
        error,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const GOOD: &str = "image: m.pgm\nresolution: 0.05\norigin: [-1.5, 2.0, 0.1]\n\
                        negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";

    /// Parses YAML `input` and compares the error message with `expected`.
    fn check_yaml_err(input: &str, expected: &str) {
        match parse_map_yaml(input, "m.yaml") {
            Ok(m) => panic!("expected error {expected:?}, parsed {m:?}"),
            Err(e) => assert_eq!(e.to_string(), expected, "input:\n{input}"),
        }
    }

    /// Parses PGM `input` and compares the error message with `expected`.
    fn check_pgm_err(input: &[u8], expected: &str) {
        match parse_pgm(input, "m.pgm") {
            Ok(p) => panic!("expected error {expected:?}, parsed {p:?}"),
            Err(e) => assert_eq!(e.to_string(), expected),
        }
    }

    fn meta(negate: bool, mode: MapMode) -> MapYaml {
        MapYaml {
            image: "m.pgm".into(),
            image_line: 1,
            resolution_m: 1.0,
            origin: GridOrigin::default(),
            negate,
            occupied_thresh: 0.65,
            free_thresh: 0.196,
            mode,
        }
    }

    #[test]
    fn a_complete_yaml_parses() {
        let m = parse_map_yaml(GOOD, "m.yaml").unwrap();
        assert_eq!(m.image, "m.pgm");
        assert_eq!(m.image_line, 1);
        assert_eq!(m.resolution_m, 0.05);
        assert_eq!(
            m.origin,
            GridOrigin {
                x_m: -1.5,
                y_m: 2.0,
                yaw_rad: 0.1
            }
        );
        assert!(!m.negate);
        assert_eq!((m.occupied_thresh, m.free_thresh), (0.65, 0.196));
        assert_eq!(m.mode, MapMode::Trinary);
    }

    #[test]
    fn yaml_comments_quotes_block_lists_and_extra_keys() {
        let text = "---\n# saved map\nimage: \"my map #1.pgm\"  # the image\nresolution: 0.1\n\
                    origin:\n  - 1\n  - -2.5\n  - 0\nnegate: true\noccupied_thresh: 0.9\n\
                    free_thresh: 0.1\nmode: raw\nextra_key: ignored\n...\n";
        let m = parse_map_yaml(text, "m.yaml").unwrap();
        assert_eq!(m.image, "my map #1.pgm");
        assert_eq!(m.image_line, 3);
        assert_eq!(
            m.origin,
            GridOrigin {
                x_m: 1.0,
                y_m: -2.5,
                yaw_rad: 0.0
            }
        );
        assert!(m.negate);
        assert_eq!(m.mode, MapMode::Raw);
        let single = parse_map_yaml(&GOOD.replace("m.pgm", "'it''s.pgm'"), "m.yaml").unwrap();
        assert_eq!(single.image, "it's.pgm");
        // negate may be absent.
        let no_negate = parse_map_yaml(&GOOD.replace("negate: 0\n", ""), "m.yaml").unwrap();
        assert!(!no_negate.negate);
    }

    #[test]
    fn malformed_yaml_is_rejected_with_file_line_and_field() {
        check_yaml_err(
            &GOOD.replace("resolution: 0.05", "resolution: abc"),
            "m.yaml:2: field `resolution`: expected a number, found \"abc\"",
        );
        check_yaml_err(
            &GOOD.replace("resolution: 0.05", "resolution: 0"),
            "m.yaml:2: field `resolution`: expected a positive number, found \"0\"",
        );
        check_yaml_err(
            &GOOD.replace("resolution: 0.05", "resolution: -0.05"),
            "m.yaml:2: field `resolution`: expected a positive number, found \"-0.05\"",
        );
        check_yaml_err(
            &GOOD.replace("occupied_thresh: 0.65", "occupied_thresh: 0.1"),
            "m.yaml:5: field `occupied_thresh`: 0.1 is below free_thresh 0.196",
        );
        check_yaml_err(
            &GOOD.replace("occupied_thresh: 0.65", "occupied_thresh: 1.5"),
            "m.yaml:5: field `occupied_thresh`: 1.5 is outside [0, 1]",
        );
        check_yaml_err(
            &GOOD.replace("free_thresh: 0.196", "free_thresh: -0.1"),
            "m.yaml:6: field `free_thresh`: -0.1 is outside [0, 1]",
        );
        check_yaml_err(
            &GOOD.replace("free_thresh: 0.196\n", ""),
            "m.yaml:5: field `free_thresh`: missing",
        );
        check_yaml_err(
            &GOOD.replace("origin: [-1.5, 2.0, 0.1]", "origin: [-1.5, 2.0]"),
            "m.yaml:3: field `origin`: expected 3 values [x, y, yaw], found 2",
        );
        check_yaml_err(
            &GOOD.replace("origin: [-1.5, 2.0, 0.1]", "origin: [-1.5, 2.0, 0.1"),
            "m.yaml:3: field `origin`: unterminated `[` list",
        );
        check_yaml_err(
            &GOOD.replace("origin: [-1.5, 2.0, 0.1]", "origin: [-1.5, x, 0.1]"),
            "m.yaml:3: field `origin`: expected a number, found \"x\"",
        );
        check_yaml_err(
            &GOOD.replace("origin: [-1.5, 2.0, 0.1]", "origin: 3"),
            "m.yaml:3: field `origin`: expected a list [x, y, yaw], found \"3\"",
        );
        check_yaml_err(
            &GOOD.replace("negate: 0", "negate: 2"),
            "m.yaml:4: field `negate`: expected 0, 1, false or true, found \"2\"",
        );
        check_yaml_err(
            &format!("{GOOD}mode: fancy\n"),
            "m.yaml:7: field `mode`: expected trinary, scale or raw, found \"fancy\"",
        );
        check_yaml_err(
            &format!("{GOOD}resolution: 1\n"),
            "m.yaml:7: field `resolution`: given twice",
        );
        check_yaml_err(
            &format!("{GOOD}  nested: 1\n"),
            "m.yaml:7: indented line \"nested: 1\": only flat `key: value` lines are supported",
        );
        check_yaml_err(
            &format!("{GOOD}just text\n"),
            "m.yaml:7: expected `key: value`, found \"just text\"",
        );
        check_yaml_err(
            &GOOD.replace("image: m.pgm", "image: \"m.pgm"),
            "m.yaml:1: field `image`: badly quoted value \"\\\"m.pgm\"",
        );
        check_yaml_err("", "m.yaml:1: field `image`: missing");
    }

    #[test]
    fn p5_and_p2_with_comments_parse() {
        let p5 = b"P5\n# a comment\n3 # width\n2\n255\n\x00\x01\xfe\xff\xcd\x10";
        let img = parse_pgm(p5, "m.pgm").unwrap();
        assert_eq!((img.width, img.height, img.max_value), (3, 2, 255));
        assert_eq!(img.pixels, vec![0, 1, 254, 255, 205, 16]);
        let p2 = b"P2\n# CREATOR: hand\n3 2\n# maxval next\n255\n0 1 254\n255 205\n16\n";
        assert_eq!(parse_pgm(p2, "m.pgm").unwrap(), img);
    }

    #[test]
    fn sixteen_bit_and_small_maxval_scale_to_255() {
        let p5 = b"P5 2 1 65535 \x00\x00\xff\xff";
        let img = parse_pgm(p5, "m.pgm").unwrap();
        assert_eq!(img.pixels, vec![0, 65535]);
        assert_eq!((img.value_255(0), img.value_255(1)), (0, 255));
        let p2 = parse_pgm(b"P2 3 1 15 0 8 15", "m.pgm").unwrap();
        assert_eq!(
            (p2.value_255(0), p2.value_255(1), p2.value_255(2)),
            (0, 136, 255)
        );
    }

    #[test]
    fn malformed_pgm_is_rejected_with_file_and_line_or_offset() {
        check_pgm_err(
            b"\x89PNG\r\n",
            "m.pgm:1: not a PGM image (expected magic P5 or P2; PNG and other formats are not read)",
        );
        check_pgm_err(
            b"P5\n3 2\n255\n\x00\x01\xfe",
            "m.pgm: byte 14: pixel data truncated: 3 of 6 bytes for 3x2",
        );
        check_pgm_err(
            b"P5\n1 1\n255\n\x00\x00",
            "m.pgm: byte 12: 1 bytes after the 1x1 pixel data",
        );
        check_pgm_err(
            b"P5\n2 1\n255\n",
            "m.pgm: byte 11: pixel data truncated: 0 of 2 bytes for 2x1",
        );
        check_pgm_err(
            b"P5\n2 1\n10\n\x00\x0b",
            "m.pgm: byte 11: pixel value 11 exceeds maxval 10",
        );
        check_pgm_err(
            b"P2\n3 2\n255\n0 1 2\n3 4\n",
            "m.pgm:5: P2 data has 5 values, the header announces 3x2 = 6",
        );
        check_pgm_err(
            b"P2\n2 1\n255\n0 1\n2\n",
            "m.pgm:5: more than the 2x1 = 2 values the header announces",
        );
        check_pgm_err(
            b"P2\n2 1\n255\n0 x\n",
            "m.pgm:4: expected a non-negative integer, found \"x\"",
        );
        check_pgm_err(
            b"P2\n2 1\n9\n0 10\n",
            "m.pgm:4: pixel value 10 exceeds maxval 9",
        );
        check_pgm_err(
            b"P5\n3\n",
            "m.pgm:2: field `height`: missing (header truncated)",
        );
        check_pgm_err(
            b"P5\n3 -2\n255\n",
            "m.pgm:2: field `height`: expected a non-negative integer, found \"-2\"",
        );
        check_pgm_err(
            b"P5\n0 2\n255\n",
            "m.pgm:2: field `width`: must be positive",
        );
        check_pgm_err(
            b"P5\n1 1\n0\n\x00",
            "m.pgm:3: field `maxval`: 0 is outside 1..=65535",
        );
        check_pgm_err(
            b"P5x 1 1 255 \x00",
            "m.pgm:1: expected whitespace after the magic number",
        );
    }

    #[test]
    fn pixels_map_by_thresholds_negate_and_mode() {
        use CellState::{Free as F, Occupied as O, Unknown as U};
        let t = meta(false, MapMode::Trinary);
        // p = (255 - x) / 255: 254 -> 0.004 free, 205 -> 0.196078 unknown, 0 -> 1 occupied,
        // 89 -> 0.651 occupied, 90 -> 0.647 unknown.
        let got: Vec<_> = [254, 255, 205, 0, 89, 90]
            .map(|v| cell_from_pixel(&t, v))
            .to_vec();
        assert_eq!(got, vec![F, F, U, O, O, U]);
        let n = meta(true, MapMode::Trinary);
        assert_eq!(
            [254, 50, 0].map(|v| cell_from_pixel(&n, v)).to_vec(),
            vec![O, U, F]
        );
        let s = meta(false, MapMode::Scale);
        assert_eq!(
            [254, 150, 0].map(|v| cell_from_pixel(&s, v)).to_vec(),
            vec![F, U, O]
        );
        // Raw: x / 100 against the thresholds; above 100 unknown; negate ignored.
        let r = meta(true, MapMode::Raw);
        assert_eq!(
            [0, 19, 20, 65, 66, 100, 101, 255]
                .map(|v| cell_from_pixel(&r, v))
                .to_vec(),
            vec![F, F, U, U, O, O, U, U]
        );
    }

    #[test]
    fn image_row_0_is_the_top_and_metadata_is_applied() {
        let m = parse_map_yaml(GOOD, "m.yaml").unwrap();
        let img = parse_pgm(b"P2 2 2 255 0 254 254 205", "m.pgm").unwrap();
        let g = grid_from_image(&m, &img, "m.pgm").unwrap();
        assert_eq!(g.get(GridCoord::new(0, 1)), CellState::Occupied);
        assert_eq!(g.get(GridCoord::new(1, 1)), CellState::Free);
        assert_eq!(g.get(GridCoord::new(0, 0)), CellState::Free);
        assert_eq!(g.get(GridCoord::new(1, 0)), CellState::Unknown);
        assert_eq!(g.resolution_m(), 0.05);
        assert_eq!(g.origin(), m.origin);
    }

    #[test]
    fn written_yaml_and_pgm_parse_back() {
        let mut g = OccupancyGrid::new(3, 2, 0.05)
            .unwrap()
            .with_origin(GridOrigin {
                x_m: -10.025,
                y_m: 1.0 / 3.0,
                yaw_rad: -0.7,
            });
        g.set(GridCoord::new(0, 0), CellState::Occupied).unwrap();
        g.set(GridCoord::new(2, 1), CellState::Unknown).unwrap();
        let meta = parse_map_yaml(&yaml_text(&g, "odd: name.pgm"), "m.yaml").unwrap();
        assert_eq!(meta.image, "odd: name.pgm");
        let img = parse_pgm(&pgm_bytes(&g), "m.pgm").unwrap();
        assert_eq!(img.pixels, vec![254, 254, 205, 0, 254, 254]);
        assert_eq!(grid_from_image(&meta, &img, "m.pgm").unwrap(), g);
    }
}
