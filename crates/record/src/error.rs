//! The recorder's typed errors; each names the file it concerns.

use std::path::PathBuf;

/// Why a recording could not be made.
#[derive(Debug, thiserror::Error)]
pub enum RecordError {
    /// The output path names an existing directory.
    #[error("recording output {path}: is a directory")]
    OutputIsDirectory {
        /// The path as given.
        path: PathBuf,
    },
    /// The output path has no file name (for example it ends in `..`).
    #[error("recording output {path}: has no file name")]
    NoFileName {
        /// The path as given.
        path: PathBuf,
    },
    /// The output's directory does not exist.
    #[error("recording output {path}: directory {dir} does not exist")]
    MissingDirectory {
        /// The path as given.
        path: PathBuf,
        /// The directory that is missing.
        dir: PathBuf,
    },
    /// Creating, writing or renaming a file failed.
    #[error("recording output {path}: {action}: {source}")]
    Io {
        /// The file concerned (the final or the temporary name).
        path: PathBuf,
        /// What was being done.
        action: &'static str,
        /// The operating system's error.
        source: std::io::Error,
    },
    /// The MCAP writer failed.
    #[error("MCAP recording {path}: {source}")]
    Mcap {
        /// The final file name.
        path: PathBuf,
        /// The writer's error.
        source: mcap::McapError,
    },
    /// Encoding a message failed.
    #[error("recording {path}: encoding a message for {topic}: {message}")]
    Encode {
        /// The final file name.
        path: PathBuf,
        /// The channel or entity.
        topic: String,
        /// The encoder's message.
        message: String,
    },
    /// The Rerun SDK failed.
    #[cfg(feature = "rerun")]
    #[error("Rerun recording {path}: {message}")]
    Rerun {
        /// The final file name.
        path: PathBuf,
        /// The SDK's message.
        message: String,
    },
    /// A recording option is out of range.
    #[error("record option {parameter} = {value}: {reason}")]
    InvalidOption {
        /// The option's field name in `RecordOptions`.
        parameter: &'static str,
        /// The value given, printed.
        value: String,
        /// What it must be.
        reason: &'static str,
    },
    /// An input does not fit what the recorder was told before (for example a pheromone field
    /// whose size is not that of the map).
    #[error("recording {path}: {parameter}: {reason}")]
    InvalidInput {
        /// The final file name.
        path: PathBuf,
        /// The argument or field.
        parameter: &'static str,
        /// What is wrong.
        reason: String,
    },
    /// The recorder was used after an earlier error or after it finished.
    #[error("recording {path}: not usable after an earlier error")]
    Poisoned {
        /// The final file name.
        path: PathBuf,
    },
    /// One or more recorders of a [`crate::Fanout`] failed.
    #[error("{}", .0.iter().map(ToString::to_string).collect::<Vec<_>>().join("; "))]
    Several(Vec<RecordError>),
}
