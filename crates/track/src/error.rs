//! Errors of the tracker: bad parameters and bad paths, each naming what was wrong.

/// An error building a tracker, its parameters or its path.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TrackError {
    /// A parameter (of [`crate::TrackerParams`] or [`crate::RobotLimits`]) is out of range or unparsable.
    #[error("invalid parameter `{name}`: {reason}")]
    InvalidParameter {
        /// The parameter's name (Nav2's name for tracker parameters).
        name: String,
        /// What is wrong with its value.
        reason: String,
    },
    /// [`crate::TrackerParams::set`] was given a name it does not know.
    #[error("unknown parameter `{name}`; known parameters: {known}")]
    UnknownParameter {
        /// The name given.
        name: String,
        /// Every known name, comma-separated.
        known: String,
    },
    /// A path needs at least one point.
    #[error("the path has no points")]
    EmptyPath,
    /// A path point has a NaN or infinite coordinate.
    #[error("path point {index} is not finite")]
    NonFinitePoint {
        /// Index of the point in the vector given.
        index: usize,
    },
}
