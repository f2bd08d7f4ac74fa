//! The one error type of world loading, validation and rasterisation.

use antnav_grid::GridError;
use antnav_grid::io::MapError;

/// An error loading, validating or rasterising a world.
///
/// Errors about a world file name the file, the 1-based line and the field, e.g.
/// ``worlds/office.toml:12: field `obstacle[3].radius_m`: must be positive, found -0.2``.
/// Obstacle indices count the `[[obstacle]]` tables of the file from 0.
#[derive(Debug, thiserror::Error)]
pub enum WorldError {
    /// The world file could not be read.
    #[error("{file}: cannot read: {error}")]
    Io {
        /// The file.
        file: String,
        /// The operating system's error.
        // In the message, not repeated as a `source()`: printing the chain would say it twice.
        error: std::io::Error,
    },
    /// Malformed TOML, not tied to one field.
    #[error("{file}:{line}: {message}")]
    Syntax {
        /// The file.
        file: String,
        /// 1-based line.
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// A field with a missing, mistyped or invalid value.
    #[error("{file}:{line}: field `{field}`: {message}")]
    Field {
        /// The file.
        file: String,
        /// 1-based line.
        line: usize,
        /// The field's path, e.g. `obstacle[3].radius_m` or `bounds.max_m`.
        field: String,
        /// What is wrong.
        message: String,
    },
    /// A map file named by a field (a block matrix or a ROS map) could not be read.
    #[error("{file}:{line}: field `{field}`: {error}")]
    MapFile {
        /// The world file.
        file: String,
        /// 1-based line of the field.
        line: usize,
        /// The field naming the map file.
        field: String,
        /// The map reader's error, which names the map file.
        // In the message, not repeated as a `source()`: printing the chain would say it twice.
        error: Box<MapError>,
    },
    /// An obstacle of a world built in code is invalid.
    #[error("obstacle {index}: {message}")]
    Obstacle {
        /// Index into [`crate::World::obstacles`].
        index: usize,
        /// What is wrong.
        message: String,
    },
    /// The bounds of a world built in code are invalid.
    #[error("bounds: {message}")]
    Bounds {
        /// What is wrong.
        message: String,
    },
    /// A rasterisation or cell size that is not a finite positive number.
    #[error("{what} {value_m} m is not a finite positive number")]
    BadLength {
        /// Which length ("resolution", "cell size", "robot radius").
        what: &'static str,
        /// The rejected value.
        value_m: f64,
    },
    /// The grid could not be built.
    #[error(transparent)]
    Grid(#[from] GridError),
}

impl WorldError {
    /// The 1-based line of a world file the error is about, when it is about one.
    pub fn line(&self) -> Option<usize> {
        match self {
            WorldError::Syntax { line, .. }
            | WorldError::Field { line, .. }
            | WorldError::MapFile { line, .. } => Some(*line),
            _ => None,
        }
    }

    /// The field path the error is about, when it is about one.
    pub fn field(&self) -> Option<&str> {
        match self {
            WorldError::Field { field, .. } | WorldError::MapFile { field, .. } => Some(field),
            _ => None,
        }
    }
}
