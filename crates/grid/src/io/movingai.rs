//! MovingAI grid benchmark files: `.map` maps and `.scen` scenario lists.
//!
//! Format: <https://movingai.com/benchmarks/formats.html> (N. Sturtevant, "Benchmarks for
//! Grid-Based Pathfinding", IEEE TCIAIG 4(2), 2012). A map starts with `type octile`, `height H`,
//! `width W` (in either order) and `map`, followed by H rows of W characters, top row first.
//! Characters map to cells as follows (octile semantics, 1.0 m per cell):
//!
//! | char | meaning in MovingAI | cell |
//! |---|---|---|
//! | `.` | passable terrain | [`CellState::Free`] |
//! | `G` | passable terrain | [`CellState::Free`] |
//! | `S` | swamp, passable from regular terrain | [`CellState::Free`] |
//! | `@` | out of bounds | [`CellState::Occupied`] |
//! | `O` | out of bounds | [`CellState::Occupied`] |
//! | `T` | trees, unpassable | [`CellState::Occupied`] |
//! | `W` | water, not passable from terrain | [`CellState::Occupied`] |
//!
//! Any other character is an error. CRLF line ends are accepted.
//!
//! Scenario files: a `version 1` / `version 1.0` header, then one query per line with nine
//! fields `bucket map map-width map-height start-x start-y goal-x goal-y optimal-length`,
//! separated by tabs (then map names may contain spaces) or by spaces. The older headerless form
//! is accepted with the same nine fields; HOG2's version-0 lines with seven fields (no map size)
//! need the map size from the caller: [`parse_scen_with_map_size`]. Coordinates are MovingAI's
//! top-left ones (x = column, y = row from the top) and are converted to bottom-origin
//! [`GridCoord`]s with the map height of the line. Optimal lengths assume cost 1 for straight and
//! √2 for diagonal steps with no corner cutting. A map size in the scenario that differs from the
//! map file's means "scale the map" in MovingAI's convention; nothing is scaled here, callers
//! compare [`MovingAiScenario::map_width`]/`map_height` with the map they loaded.

use std::path::Path;

use super::{MapError, Src, last_line, numbered_lines, read_text, shown};
use crate::numbering::coord_from_top_left;
use crate::{CellState, GridCoord, OccupancyGrid};

/// Cell side of MovingAI maps, m.
pub const MOVINGAI_RESOLUTION_M: f64 = 1.0;

/// The cell a MovingAI map character stands for, or `None` for a character that is not in the
/// format.
pub fn cell_from_char(c: char) -> Option<CellState> {
    match c {
        '.' | 'G' | 'S' => Some(CellState::Free),
        '@' | 'O' | 'T' | 'W' => Some(CellState::Occupied),
        _ => None,
    }
}

/// Parses the text of a MovingAI `.map`; `source` names it in errors.
pub fn parse_map(text: &str, source: &str) -> Result<OccupancyGrid, MapError> {
    let src = Src::new(source);
    let mut lines = numbered_lines(text);
    let mut next_header = |what: &str| {
        lines
            .next()
            .ok_or_else(|| src.syntax(last_line(text), format!("missing `{what}` header line")))
    };

    let (line, l) = next_header("type")?;
    let (key, value) = split_key(l);
    if key != "type" {
        return Err(src.syntax(
            line,
            format!("expected `type octile`, found {}", shown(l.trim())),
        ));
    }
    if value != "octile" {
        return Err(src.field(
            line,
            "type",
            format!("unsupported map type {} (only octile)", shown(value)),
        ));
    }

    let mut height = None;
    let mut width = None;
    for _ in 0..2 {
        let (line, l) = next_header("height/width")?;
        let (key, value) = split_key(l);
        let slot = match key {
            "height" => &mut height,
            "width" => &mut width,
            _ => {
                return Err(src.syntax(
                    line,
                    format!(
                        "expected `height H` or `width W`, found {}",
                        shown(l.trim())
                    ),
                ));
            }
        };
        if slot.is_some() {
            return Err(src.field(line, key, "given twice"));
        }
        *slot = Some(positive_int(src, line, key, value)?);
    }
    let (Some(height), Some(width)) = (height, width) else {
        return Err(src.syntax(1, "header needs both `height` and `width`"));
    };

    let (line, l) = next_header("map")?;
    if l.trim() != "map" {
        return Err(src.syntax(line, format!("expected `map`, found {}", shown(l.trim()))));
    }

    let cell_count = width
        .checked_mul(height)
        .ok_or_else(|| src.syntax(line, format!("map size {width}x{height} is too large")))?;
    // Every cell takes a byte of the text, so no more are reserved than the file can hold,
    // whatever its header claims (a header of 10^9 cells over a short file is an error below,
    // not an allocation).
    let mut cells = Vec::with_capacity(cell_count.min(text.len()));
    let mut rows = 0;
    let mut last = line;
    for (line, l) in lines.by_ref() {
        last = line;
        let row = l.trim_end();
        if rows == height {
            if row.is_empty() {
                continue;
            }
            return Err(src.syntax(
                line,
                format!("text after the {height} rows the header announces"),
            ));
        }
        let mut count = 0;
        for (col, ch) in row.chars().enumerate() {
            let cell = cell_from_char(ch).ok_or_else(|| {
                src.syntax(
                    line,
                    format!(
                        "column {}: unknown map character {ch:?} (expected one of . G S @ O T W)",
                        col + 1
                    ),
                )
            })?;
            cells.push(cell);
            count += 1;
        }
        if count != width {
            return Err(src.syntax(
                line,
                format!(
                    "row {} has {count} cells, the header says width {width}",
                    rows + 1
                ),
            ));
        }
        rows += 1;
    }
    if rows != height {
        return Err(src.syntax(
            last,
            format!("map body has {rows} rows, the header says height {height}"),
        ));
    }
    OccupancyGrid::from_rows_top_first(width, height, MOVINGAI_RESOLUTION_M, cells)
        .map_err(|e| src.grid(e))
}

/// Reads a MovingAI `.map` file.
pub fn read_map(path: &Path) -> Result<OccupancyGrid, MapError> {
    parse_map(&read_text(path)?, &path.display().to_string())
}

/// One query of a MovingAI scenario file.
#[derive(Debug, Clone, PartialEq)]
pub struct MovingAiScenario {
    /// Bucket (MovingAI groups queries by optimal length / 4).
    pub bucket: u32,
    /// The map as the file names it, possibly with folders (`maps/dao/arena.map`); see
    /// [`MovingAiScenario::map_file_name`].
    pub map_name: String,
    /// Map width the query was made for, cells.
    pub map_width: usize,
    /// Map height the query was made for, cells.
    pub map_height: usize,
    /// Start cell (bottom-origin; converted from MovingAI's top-left x, y).
    pub start: GridCoord,
    /// Goal cell (bottom-origin).
    pub goal: GridCoord,
    /// Optimal octile length without corner cutting, as printed, cells.
    pub optimal_length: f64,
    /// Digits printed after the decimal point of `optimal_length` (0 when none), so callers can
    /// choose a tolerance: 1e-4 for 5 or more, 0.005 for 2.
    pub optimal_decimals: usize,
}

impl MovingAiScenario {
    /// The last component of [`MovingAiScenario::map_name`], to find the map beside the `.scen`.
    pub fn map_file_name(&self) -> &str {
        self.map_name
            .rsplit(['/', '\\'])
            .next()
            .unwrap_or(&self.map_name)
    }
}

/// The precision of a scenario file: the most digits printed after the point on any of its
/// lines (a file prints every optimum alike but drops trailing zeros on some lines).
pub fn file_decimals(scenarios: &[MovingAiScenario]) -> usize {
    scenarios
        .iter()
        .map(|s| s.optimal_decimals)
        .max()
        .unwrap_or(0)
}

/// How far a computed length may be from an optimum `optimal` printed by a file of precision
/// `file_decimals` ([`file_decimals`]) and still match it: the largest of
/// - half a unit of the last printed decimal, for files printing two decimals or fewer (fixed
///   point, rounded: `244.95`);
/// - one unit of the sixth significant digit: many files print C's `%g` (six significant
///   digits: `3.41421`, `776.784` for 460 + 224·√2 = 776.78384), and their generator sometimes
///   truncates the sixth digit rather than rounding it (`294.764` for 294.76450199), hence a
///   whole unit, not a half;
/// - 1e-4,
///
/// times (1 + 1e-9) so a difference of exactly one unit matches. `antnav movingai`, `cargo
/// xtask movingai` and the tests use this one definition.
pub fn length_tolerance(file_decimals: usize, optimal: f64) -> f64 {
    let fixed_point = if file_decimals <= 2 {
        0.5 * 10f64.powi(-(file_decimals as i32))
    } else {
        0.0
    };
    let magnitude = optimal.abs().max(1.0).log10().floor() as i32;
    let sixth_digit = 10f64.powi(magnitude - 5);
    fixed_point.max(sixth_digit).max(1e-4) * (1.0 + 1e-9)
}

/// Parses the text of a MovingAI `.scen`; `source` names it in errors. Seven-field version-0
/// lines are rejected (they carry no map size); use [`parse_scen_with_map_size`] for those.
pub fn parse_scen(text: &str, source: &str) -> Result<Vec<MovingAiScenario>, MapError> {
    parse_scen_impl(text, Src::new(source), None)
}

/// Like [`parse_scen`], and also accepts HOG2's headerless version-0 lines of seven fields
/// (`bucket map start-x start-y goal-x goal-y optimal-length`), taking `map_width` ×
/// `map_height` as their map size.
pub fn parse_scen_with_map_size(
    text: &str,
    source: &str,
    map_width: usize,
    map_height: usize,
) -> Result<Vec<MovingAiScenario>, MapError> {
    parse_scen_impl(text, Src::new(source), Some((map_width, map_height)))
}

/// Reads a MovingAI `.scen` file (see [`parse_scen`]).
pub fn read_scen(path: &Path) -> Result<Vec<MovingAiScenario>, MapError> {
    parse_scen(&read_text(path)?, &path.display().to_string())
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum ScenVersion {
    /// No header (or `version 0`): nine fields, or seven with a caller-given map size.
    Headerless,
    /// `version 1` / `version 1.0`: nine fields.
    V1,
}

fn parse_scen_impl(
    text: &str,
    src: Src<'_>,
    map_size: Option<(usize, usize)>,
) -> Result<Vec<MovingAiScenario>, MapError> {
    let mut out = Vec::new();
    let mut version = None;
    for (line, l) in numbered_lines(text) {
        if l.trim().is_empty() {
            continue;
        }
        let v = match version {
            Some(v) => v,
            None => {
                let (key, value) = split_key(l);
                let v = if key == "version" {
                    match value.parse::<f64>() {
                        Ok(1.0) => ScenVersion::V1,
                        Ok(0.0) => ScenVersion::Headerless,
                        _ => {
                            return Err(src.field(
                                line,
                                "version",
                                format!("unsupported scenario version {}", shown(value)),
                            ));
                        }
                    }
                } else {
                    ScenVersion::Headerless
                };
                version = Some(v);
                if key == "version" {
                    continue;
                }
                v
            }
        };
        out.push(parse_scen_line(src, line, l, v, map_size)?);
    }
    Ok(out)
}

const SCEN_FIELDS: [&str; 9] = [
    "bucket",
    "map",
    "map width",
    "map height",
    "start x",
    "start y",
    "goal x",
    "goal y",
    "optimal length",
];

fn parse_scen_line(
    src: Src<'_>,
    line: usize,
    l: &str,
    version: ScenVersion,
    map_size: Option<(usize, usize)>,
) -> Result<MovingAiScenario, MapError> {
    let fields: Vec<&str> = if l.contains('\t') {
        l.split('\t').map(str::trim).collect()
    } else {
        l.split_whitespace().collect()
    };
    // Field names in file order for this line, and the map size source.
    let (names, size): (Vec<&str>, Option<(usize, usize)>) = match (fields.len(), version) {
        (9, _) => (SCEN_FIELDS.to_vec(), None),
        (7, ScenVersion::Headerless) => match map_size {
            Some(size) => ([&SCEN_FIELDS[..2], &SCEN_FIELDS[4..]].concat(), Some(size)),
            None => {
                return Err(src.syntax(
                    line,
                    "version-0 scenario line (7 fields) gives no map size; \
                     parse it with the map's size",
                ));
            }
        },
        (n, _) => {
            return Err(src.syntax(
                line,
                format!("expected 9 fields ({}), found {n}", SCEN_FIELDS.join(", ")),
            ));
        }
    };
    let get = |name: &str| {
        let i = names.iter().position(|n| *n == name).unwrap_or(0);
        fields[i]
    };
    let uint = |name: &str| -> Result<usize, MapError> {
        let s = get(name);
        s.parse::<usize>().map_err(|_| {
            src.field(
                line,
                name,
                format!("expected a non-negative integer, found {}", shown(s)),
            )
        })
    };

    let bucket_s = get("bucket");
    let bucket = bucket_s.parse::<u32>().map_err(|_| {
        src.field(
            line,
            "bucket",
            format!("expected a non-negative integer, found {}", shown(bucket_s)),
        )
    })?;
    let map_name = get("map").to_owned();
    if map_name.is_empty() {
        return Err(src.field(line, "map", "empty map name"));
    }
    let (map_width, map_height) = match size {
        Some(size) => size,
        None => {
            let w = uint("map width")?;
            let h = uint("map height")?;
            for (name, v) in [("map width", w), ("map height", h)] {
                if v == 0 {
                    return Err(src.field(line, name, "expected a positive integer, found \"0\""));
                }
            }
            (w, h)
        }
    };
    let cell = |xname: &str, yname: &str| -> Result<GridCoord, MapError> {
        let x = uint(xname)?;
        let y = uint(yname)?;
        coord_from_top_left(map_width, map_height, y, x).map_err(|_| {
            src.field(
                line,
                xname,
                format!("({x}, {y}) lies outside the {map_width}x{map_height} map"),
            )
        })
    };
    let start = cell("start x", "start y")?;
    let goal = cell("goal x", "goal y")?;
    let len_s = get("optimal length");
    let optimal_length = len_s
        .parse::<f64>()
        .ok()
        .filter(|v| v.is_finite() && *v >= 0.0)
        .ok_or_else(|| {
            src.field(
                line,
                "optimal length",
                format!("expected a non-negative number, found {}", shown(len_s)),
            )
        })?;
    let optimal_decimals = len_s.split_once('.').map_or(0, |(_, frac)| {
        frac.chars().take_while(char::is_ascii_digit).count()
    });
    Ok(MovingAiScenario {
        bucket,
        map_name,
        map_width,
        map_height,
        start,
        goal,
        optimal_length,
        optimal_decimals,
    })
}

/// Splits `key value` at the first run of whitespace.
fn split_key(l: &str) -> (&str, &str) {
    let l = l.trim();
    match l.split_once(char::is_whitespace) {
        Some((k, v)) => (k, v.trim()),
        None => (l, ""),
    }
}

fn positive_int(src: Src<'_>, line: usize, field: &str, value: &str) -> Result<usize, MapError> {
    match value.parse::<usize>() {
        Ok(v) if v > 0 => Ok(v),
        _ => Err(src.field(
            line,
            field,
            format!("expected a positive integer, found {}", shown(value)),
        )),
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn length_tolerance_follows_the_printed_precision() {
        // Two-decimal files: half a unit of the second decimal, up to 99,999.99.
        assert_eq!(length_tolerance(2, 244.95), 0.005 * (1.0 + 1e-9));
        assert_eq!(length_tolerance(2, 1002.43), 0.01 * (1.0 + 1e-9));
        // Whole-number files: half a unit, also for lengths of 1000 and more.
        assert_eq!(length_tolerance(0, 12.0), 0.5 * (1.0 + 1e-9));
        assert_eq!(length_tolerance(0, 1500.0), 0.5 * (1.0 + 1e-9));
        assert_eq!(length_tolerance(0, 123_456.0), 1.0 * (1.0 + 1e-9));
        // `%g` files: one unit of the sixth significant digit, never below 1e-4.
        assert_eq!(length_tolerance(5, 5.65685), 1e-4 * (1.0 + 1e-9));
        assert_eq!(length_tolerance(8, 31.3137085), 1e-4 * (1.0 + 1e-9));
        assert!((length_tolerance(5, 102.426) - 1e-3).abs() < 1e-10);
        assert!((length_tolerance(3, 776.784) - 1e-3).abs() < 1e-10);
        assert!((length_tolerance(5, 1002.43) - 1e-2).abs() < 1e-10);
        // The truncated sixth digit matches; two units off does not.
        assert!((294.76450199f64 - 294.764).abs() <= length_tolerance(5, 294.764));
        assert!((294.766f64 - 294.764).abs() > length_tolerance(5, 294.764));
        assert!((776.78384f64 - 776.784).abs() <= length_tolerance(5, 776.784));
    }

    #[test]
    fn file_decimals_is_the_most_printed_on_any_line() {
        let text = "version 1\n0 m.map 4 4 0 0 1 0 1\n0 m.map 4 4 0 0 1 1 1.41421\n\
                    0 m.map 4 4 0 0 2 0 2.0\n";
        let s = parse_scen(text, "t.scen").unwrap();
        assert_eq!(file_decimals(&s), 5);
        assert_eq!(file_decimals(&s[..1]), 0);
        assert_eq!(file_decimals(&[]), 0);
    }

    use super::*;

    /// Parses `input` as a map and compares the result, or the error message, with `expected`:
    /// rows top first as `.`/`#`, or `"error: <message>"`.
    fn check_map(input: &str, expected: &str) {
        let got = match parse_map(input, "t.map") {
            Ok(g) => {
                let mut s = String::new();
                for y in (0..g.height()).rev() {
                    for x in 0..g.width() {
                        s.push(if g.is_free(GridCoord::new(x, y)) {
                            '.'
                        } else {
                            '#'
                        });
                    }
                    s.push('\n');
                }
                s
            }
            Err(e) => format!("error: {e}"),
        };
        assert_eq!(got.trim_end(), expected.trim_end(), "input:\n{input}");
    }

    fn check_scen_err(input: &str, expected: &str) {
        match parse_scen(input, "t.scen") {
            Ok(s) => panic!("expected error {expected:?}, parsed {s:?}"),
            Err(e) => assert_eq!(e.to_string(), expected),
        }
    }

    #[test]
    fn every_character_maps_as_documented() {
        check_map(
            "type octile\nheight 2\nwidth 4\nmap\n.GS@\nOTW.\n",
            "...#\n###.",
        );
    }

    #[test]
    fn crlf_and_width_before_height() {
        check_map(
            "type octile\r\nwidth 3\r\nheight 1\r\nmap\r\n.@.\r\n\r\n",
            ".#.",
        );
    }

    #[test]
    fn first_row_is_the_top() {
        let g = parse_map("type octile\nheight 2\nwidth 2\nmap\n@.\n..\n", "t.map").unwrap();
        assert_eq!(g.get(GridCoord::new(0, 1)), CellState::Occupied);
        assert_eq!(g.get(GridCoord::new(0, 0)), CellState::Free);
        assert_eq!(g.resolution_m(), 1.0);
    }

    #[test]
    fn malformed_maps_are_rejected_with_file_and_line() {
        check_map(
            "type octile\nheight abc\nwidth 2\nmap\n..\n",
            "error: t.map:2: field `height`: expected a positive integer, found \"abc\"",
        );
        check_map(
            "type octile\nheight 0\nwidth 2\nmap\n",
            "error: t.map:2: field `height`: expected a positive integer, found \"0\"",
        );
        check_map(
            "type tile\nheight 1\nwidth 2\nmap\n..\n",
            "error: t.map:1: field `type`: unsupported map type \"tile\" (only octile)",
        );
        check_map(
            "height 1\nwidth 2\nmap\n..\n",
            "error: t.map:1: expected `type octile`, found \"height 1\"",
        );
        check_map(
            "type octile\nheight 1\nheight 2\nmap\n..\n",
            "error: t.map:3: field `height`: given twice",
        );
        check_map(
            "type octile\nheight 1\nwidth 2\n..\n",
            "error: t.map:4: expected `map`, found \"..\"",
        );
        check_map(
            "type octile\nheight 1\n",
            "error: t.map:2: missing `height/width` header line",
        );
        check_map(
            "type octile\nheight 2\nwidth 2\nmap\n..\n.\n",
            "error: t.map:6: row 2 has 1 cells, the header says width 2",
        );
        check_map(
            "type octile\nheight 2\nwidth 2\nmap\n..\n.x\n",
            "error: t.map:6: column 2: unknown map character 'x' (expected one of . G S @ O T W)",
        );
        check_map(
            "type octile\nheight 3\nwidth 2\nmap\n..\n..\n",
            "error: t.map:6: map body has 2 rows, the header says height 3",
        );
        check_map(
            "type octile\nheight 1\nwidth 2\nmap\n..\n..\n",
            "error: t.map:6: text after the 1 rows the header announces",
        );
        check_map("", "error: t.map:1: missing `type` header line");
    }

    #[test]
    fn scen_version_1_with_tabs_and_folders() {
        let s = parse_scen(
            "version 1\n0\tmaps/dao/arena.map\t49\t49\t1\t11\t1\t12\t1\n\
             3\tmaps/dao/arena.map\t49\t49\t1\t13\t4\t12\t3.41421\n",
            "t.scen",
        )
        .unwrap();
        assert_eq!(s.len(), 2);
        assert_eq!(s[0].bucket, 0);
        assert_eq!(s[0].map_name, "maps/dao/arena.map");
        assert_eq!(s[0].map_file_name(), "arena.map");
        assert_eq!((s[0].map_width, s[0].map_height), (49, 49));
        // Top-left (x 1, y 11) on 49 rows is bottom-origin (1, 37).
        assert_eq!(s[0].start, GridCoord::new(1, 37));
        assert_eq!(s[0].goal, GridCoord::new(1, 36));
        assert_eq!(s[0].optimal_length, 1.0);
        assert_eq!(s[0].optimal_decimals, 0);
        assert_eq!(s[1].bucket, 3);
        assert_eq!(s[1].goal, GridCoord::new(4, 36));
        assert_eq!(s[1].optimal_length, 3.41421);
        assert_eq!(s[1].optimal_decimals, 5);
    }

    #[test]
    fn scen_version_1_0_with_spaces_and_crlf() {
        let s = parse_scen(
            "version 1.0\r\n61 maps/bgmaps/AR0011SR.map 512 512 210 395 87 201 244.95\r\n",
            "t.scen",
        )
        .unwrap();
        assert_eq!(s.len(), 1);
        assert_eq!(s[0].start, GridCoord::new(210, 511 - 395));
        assert_eq!(s[0].goal, GridCoord::new(87, 511 - 201));
        assert_eq!(s[0].optimal_decimals, 2);
    }

    #[test]
    fn tab_separated_map_names_may_hold_spaces() {
        let s = parse_scen(
            "version 1\n0\tmy maps/a b.map\t4\t3\t0\t0\t3\t2\t3.5\n",
            "t.scen",
        )
        .unwrap();
        assert_eq!(s[0].map_file_name(), "a b.map");
        assert_eq!(s[0].start, GridCoord::new(0, 2));
        assert_eq!(s[0].goal, GridCoord::new(3, 0));
    }

    #[test]
    fn headerless_scen_with_nine_or_seven_fields() {
        let nine = "0 a.map 4 3 0 0 3 2 3.82843\n";
        let s = parse_scen(nine, "t.scen").unwrap();
        assert_eq!(s[0].goal, GridCoord::new(3, 0));
        let seven = "2 a.map 0 0 3 2 3.82843\n";
        check_scen_err(
            seven,
            "t.scen:1: version-0 scenario line (7 fields) gives no map size; \
             parse it with the map's size",
        );
        let s = parse_scen_with_map_size(seven, "t.scen", 4, 3).unwrap();
        assert_eq!(s[0].bucket, 2);
        assert_eq!((s[0].map_width, s[0].map_height), (4, 3));
        assert_eq!(s[0].start, GridCoord::new(0, 2));
        assert_eq!(s[0].goal, GridCoord::new(3, 0));
        assert_eq!(s[0].optimal_length, 3.82843);
    }

    #[test]
    fn malformed_scens_are_rejected_with_file_line_and_field() {
        check_scen_err(
            "version 2\n",
            "t.scen:1: field `version`: unsupported scenario version \"2\"",
        );
        check_scen_err(
            "version 1\n0\ta.map\t4\t3\t0\t0\t3\n",
            "t.scen:2: expected 9 fields (bucket, map, map width, map height, start x, start y, \
             goal x, goal y, optimal length), found 7",
        );
        check_scen_err(
            "version 1\n0\ta.map\t4\tabc\t0\t0\t3\t2\t1\n",
            "t.scen:2: field `map height`: expected a non-negative integer, found \"abc\"",
        );
        check_scen_err(
            "version 1\n\n0\ta.map\t4\t3\t0\t0\t4\t2\t1\n",
            "t.scen:3: field `goal x`: (4, 2) lies outside the 4x3 map",
        );
        check_scen_err(
            "version 1\n0\ta.map\t4\t3\t0\t0\t3\t2\tnan\n",
            "t.scen:2: field `optimal length`: expected a non-negative number, found \"nan\"",
        );
        check_scen_err(
            "version 1\n-1\ta.map\t4\t3\t0\t0\t3\t2\t1\n",
            "t.scen:2: field `bucket`: expected a non-negative integer, found \"-1\"",
        );
        check_scen_err(
            "version 1\n0\ta.map\t0\t3\t0\t0\t3\t2\t1\n",
            "t.scen:2: field `map width`: expected a positive integer, found \"0\"",
        );
    }
}
