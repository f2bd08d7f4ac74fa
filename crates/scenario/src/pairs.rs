//! Start/goal pairs files: named start and goal poses in a world, kept in the repository so
//! runs and suites drive the same queries.
//!
//! ```toml
//! world = "../../worlds/office_10x8.toml"   # optional, relative to this file
//!
//! [[pair]]
//! name = "sw-room-to-ne-room"
//! start_m = [1.0, 1.5]          # world frame, m
//! start_yaw_deg = 90.0          # optional (default: face the path)
//! goal_m = [8.5, 6.5]
//! goal_yaw_deg = 0.0            # optional (default: no final heading)
//! ```
//! Unknown keys and bad values are errors naming the file, line and key.

use std::ops::Range;
use std::path::{Path, PathBuf};

use serde::Deserialize;
use toml::Spanned;

use crate::ScenarioError;

/// A named query: start pose and goal (yaw optional on both).
#[derive(Debug, Clone, PartialEq)]
pub struct Pair {
    /// Name, unique in its file.
    pub name: String,
    /// Start position, world frame, m.
    pub start_m: [f64; 2],
    /// Start heading, rad (`None`: face the first segment of the path).
    pub start_yaw_rad: Option<f64>,
    /// Goal position, world frame, m.
    pub goal_m: [f64; 2],
    /// Goal heading, rad (`None`: no final heading is required).
    pub goal_yaw_rad: Option<f64>,
}

/// A pairs file.
#[derive(Debug, Clone, PartialEq)]
pub struct PairsFile {
    /// The world the pairs belong to, resolved against the file's folder, if named.
    pub world: Option<PathBuf>,
    /// The pairs, in file order.
    pub pairs: Vec<Pair>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawFile {
    world: Option<Spanned<String>>,
    #[serde(default)]
    pair: Vec<Spanned<RawPair>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawPair {
    name: Spanned<String>,
    start_m: Spanned<[f64; 2]>,
    start_yaw_deg: Option<Spanned<f64>>,
    goal_m: Spanned<[f64; 2]>,
    goal_yaw_deg: Option<Spanned<f64>>,
}

fn line_of(text: &str, offset: usize) -> usize {
    text[..offset.min(text.len())].matches('\n').count() + 1
}

impl PairsFile {
    /// Reads and checks a pairs file.
    pub fn from_file(path: &Path) -> Result<Self, ScenarioError> {
        let text = std::fs::read_to_string(path).map_err(|error| ScenarioError::Io {
            path: path.to_path_buf(),
            error,
        })?;
        let mut file = Self::from_toml_str(&text, &path.display().to_string())?;
        if let Some(w) = &file.world {
            let dir = path.parent().unwrap_or(Path::new("."));
            file.world = Some(dir.join(w));
        }
        Ok(file)
    }

    /// Parses a pairs file's text; `source` names it in errors. A `world` stays as written.
    pub fn from_toml_str(text: &str, source: &str) -> Result<Self, ScenarioError> {
        let err = |span: Range<usize>, field: &str, message: String| ScenarioError::Pairs {
            file: source.to_string(),
            line: line_of(text, span.start),
            field: field.to_string(),
            message,
        };
        let raw: RawFile = toml::from_str(text).map_err(|e| {
            let line = e.span().map_or(0, |s| line_of(text, s.start));
            let message = e.message().to_string();
            let field = message
                .split('`')
                .nth(1)
                .filter(|_| message.starts_with("unknown field"))
                .unwrap_or("toml")
                .to_string();
            ScenarioError::Pairs {
                file: source.to_string(),
                line,
                field,
                message,
            }
        })?;
        if raw.pair.is_empty() {
            return Err(err(0..0, "pair", "the file has no [[pair]]".into()));
        }
        let mut pairs: Vec<Pair> = Vec::with_capacity(raw.pair.len());
        for p in raw.pair {
            let p = p.into_inner();
            let name = p.name.get_ref().trim().to_string();
            if name.is_empty() {
                return Err(err(p.name.span(), "name", "a pair needs a name".into()));
            }
            if pairs.iter().any(|q| q.name == name) {
                return Err(err(
                    p.name.span(),
                    "name",
                    format!("pair `{name}` appears twice"),
                ));
            }
            for (key, value) in [("start_m", &p.start_m), ("goal_m", &p.goal_m)] {
                if !value.get_ref().iter().all(|v| v.is_finite()) {
                    return Err(err(value.span(), key, "coordinates must be finite".into()));
                }
            }
            let yaw = |v: &Option<Spanned<f64>>, key: &str| match v {
                Some(s) if !s.get_ref().is_finite() => {
                    Err(err(s.span(), key, "the heading must be finite".into()))
                }
                Some(s) => Ok(Some(s.get_ref().to_radians())),
                None => Ok(None),
            };
            pairs.push(Pair {
                start_yaw_rad: yaw(&p.start_yaw_deg, "start_yaw_deg")?,
                goal_yaw_rad: yaw(&p.goal_yaw_deg, "goal_yaw_deg")?,
                name,
                start_m: *p.start_m.get_ref(),
                goal_m: *p.goal_m.get_ref(),
            });
        }
        Ok(Self {
            world: raw.world.map(|w| PathBuf::from(w.into_inner())),
            pairs,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_pairs_with_and_without_headings() {
        let text = "world = \"w.toml\"\n[[pair]]\nname = \"a\"\nstart_m = [1, 2]\ngoal_m = [3.5, 4]\ngoal_yaw_deg = 90\n";
        let f = PairsFile::from_toml_str(text, "p.toml").unwrap();
        assert_eq!(f.world, Some(PathBuf::from("w.toml")));
        assert_eq!(f.pairs.len(), 1);
        let p = &f.pairs[0];
        assert_eq!((p.start_m, p.goal_m), ([1.0, 2.0], [3.5, 4.0]));
        assert_eq!(p.start_yaw_rad, None);
        assert!((p.goal_yaw_rad.unwrap() - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
    }

    #[test]
    fn errors_name_file_line_and_key() {
        let cases = [
            (
                "[[pair]]\nname = \"a\"\nstart_m = [1, 2]\ngoal_m = [3, 4]\ngoal_yaw = 1\n",
                5,
                "goal_yaw",
            ),
            (
                "[[pair]]\nname = \"a\"\nstart_m = [1, 2]\ngoal_m = [3, 4]\n[[pair]]\nname = \"a\"\nstart_m = [1, 2]\ngoal_m = [3, 4]\n",
                6,
                "name",
            ),
            (
                "[[pair]]\nname = \"a\"\nstart_m = [1]\ngoal_m = [3, 4]\n",
                3,
                "toml",
            ),
            (
                "[[pair]]\nname = \"a\"\nstart_m = [1, nan]\ngoal_m = [3, 4]\n",
                3,
                "start_m",
            ),
            ("world = \"x\"\n", 1, "pair"),
        ];
        for (text, line, field) in cases {
            let Err(ScenarioError::Pairs {
                file,
                line: l,
                field: f,
                message,
            }) = PairsFile::from_toml_str(text, "p.toml")
            else {
                panic!("{text:?} must fail");
            };
            assert_eq!(file, "p.toml");
            assert_eq!((l, f.as_str()), (line, field), "{text:?}: {message}");
        }
    }
}
