//! Errors of the tracker: bad parameters and bad paths, each naming what was wrong.

/// An error building a tracker, its parameters or its path.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TrackError {
    /// A parameter (of [`crate::TrackerParams`] or [`crate::RobotLimits`]) is unknown, out of
    /// range or unparsable.
    #[error(transparent)]
    Parameter(#[from] antnav_params::ParamError),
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
