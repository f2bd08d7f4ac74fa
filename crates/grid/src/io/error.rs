//! The one error type of every map reader and writer.

use crate::GridError;

/// An error reading or writing a map file. Every message names the file (a path, or the `source`
/// name given to a `parse_*` function), and, for text formats, the 1-based line and, where one
/// applies, the field, e.g. ``maps/x.map:3: field `height`: expected a positive integer, found "abc"``.
#[derive(Debug, thiserror::Error)]
pub enum MapError {
    /// The file could not be opened, read, written or renamed.
    #[error("{file}: {action}: {error}")]
    Io {
        /// The file.
        file: String,
        /// What was being done ("cannot read", "cannot write", ...).
        action: &'static str,
        /// The operating system's error.
        // In the message, not repeated as a `source()`: printing the chain would say it twice.
        error: std::io::Error,
    },
    /// A malformed line, not tied to one named field.
    #[error("{file}:{line}: {message}")]
    Syntax {
        /// The file.
        file: String,
        /// 1-based line.
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// A named field (header key, column, YAML key) with a bad or missing value.
    #[error("{file}:{line}: field `{field}`: {message}")]
    Field {
        /// The file.
        file: String,
        /// 1-based line (the last line of the file when the field is missing).
        line: usize,
        /// The field's name.
        field: String,
        /// What is wrong.
        message: String,
    },
    /// Malformed binary data (a PGM P5 raster), located by byte offset instead of line.
    #[error("{file}: byte {offset}: {message}")]
    Binary {
        /// The file.
        file: String,
        /// 0-based byte offset where the problem starts.
        offset: usize,
        /// What is wrong.
        message: String,
    },
    /// The parsed values do not make a valid grid.
    #[error("{file}: {error}")]
    Grid {
        /// The file.
        file: String,
        /// Why the grid was rejected.
        // In the message, not repeated as a `source()`: printing the chain would say it twice.
        error: GridError,
    },
}

impl MapError {
    /// The file the error is about.
    pub fn file(&self) -> &str {
        match self {
            MapError::Io { file, .. }
            | MapError::Syntax { file, .. }
            | MapError::Field { file, .. }
            | MapError::Binary { file, .. }
            | MapError::Grid { file, .. } => file,
        }
    }

    /// The 1-based line the error is on, for text formats.
    pub fn line(&self) -> Option<usize> {
        match self {
            MapError::Syntax { line, .. } | MapError::Field { line, .. } => Some(*line),
            _ => None,
        }
    }
}

/// Builds errors for one named input.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Src<'a> {
    pub(crate) name: &'a str,
}

impl<'a> Src<'a> {
    pub(crate) fn new(name: &'a str) -> Self {
        Self { name }
    }

    pub(crate) fn syntax(self, line: usize, message: impl Into<String>) -> MapError {
        MapError::Syntax {
            file: self.name.to_owned(),
            line,
            message: message.into(),
        }
    }

    pub(crate) fn field(
        self,
        line: usize,
        field: impl Into<String>,
        message: impl Into<String>,
    ) -> MapError {
        MapError::Field {
            file: self.name.to_owned(),
            line,
            field: field.into(),
            message: message.into(),
        }
    }

    pub(crate) fn binary(self, offset: usize, message: impl Into<String>) -> MapError {
        MapError::Binary {
            file: self.name.to_owned(),
            offset,
            message: message.into(),
        }
    }

    pub(crate) fn grid(self, error: GridError) -> MapError {
        MapError::Grid {
            file: self.name.to_owned(),
            error,
        }
    }
}

/// Reads a whole text file, naming it in the error.
pub(crate) fn read_text(path: &std::path::Path) -> Result<String, MapError> {
    std::fs::read_to_string(path).map_err(|error| MapError::Io {
        file: path.display().to_string(),
        action: "cannot read",
        error,
    })
}

/// Reads a whole binary file, naming it in the error.
pub(crate) fn read_bytes(path: &std::path::Path) -> Result<Vec<u8>, MapError> {
    std::fs::read(path).map_err(|error| MapError::Io {
        file: path.display().to_string(),
        action: "cannot read",
        error,
    })
}

/// Lines of `text` numbered from 1, with a trailing `\r` (CRLF files) removed.
pub(crate) fn numbered_lines(text: &str) -> impl Iterator<Item = (usize, &str)> {
    text.lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.strip_suffix('\r').unwrap_or(l)))
}

/// The number of the last line of `text` (1 for an empty text), for "missing" errors.
pub(crate) fn last_line(text: &str) -> usize {
    text.lines().count().max(1)
}

/// `s` shortened for an error message.
pub(crate) fn shown(s: &str) -> String {
    const MAX: usize = 40;
    if s.chars().count() <= MAX {
        format!("{s:?}")
    } else {
        let head: String = s.chars().take(MAX).collect();
        format!("{head:?}...")
    }
}
