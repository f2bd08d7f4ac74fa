//! The errors of a run: bad input (naming the file, field or flag) and failures of the parts.

use std::path::PathBuf;

/// What can stop a run before it has a result. A run that times out, stalls or collides is not
/// an error: it is a [`crate::RunResult`] with its [`crate::Outcome`].
#[derive(Debug, thiserror::Error)]
pub enum ScenarioError {
    /// A file could not be read.
    #[error("cannot read {path}: {error}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The OS error.
        error: std::io::Error,
    },
    /// A pairs file is malformed.
    #[error("{file}:{line}: {field}: {message}")]
    Pairs {
        /// The file.
        file: String,
        /// 1-based line (0 when unknown).
        line: usize,
        /// The key at fault.
        field: String,
        /// What is wrong.
        message: String,
    },
    /// An input of the run is out of range or inconsistent (names the input).
    #[error("{input}: {message}")]
    BadInput {
        /// The input, as the user named it (`start`, `goal`, `stall_time_s`, ...).
        input: String,
        /// What is wrong.
        message: String,
    },
    /// The world failed to load or rasterise.
    #[error(transparent)]
    World(#[from] antnav_world::WorldError),
    /// The robot failed to load.
    #[error(transparent)]
    Robot(#[from] antnav_robot::RobotError),
    /// The simulator refused its settings.
    #[error(transparent)]
    Sim(#[from] antnav_sim::SimError),
    /// A planner, its parameters or the post-processing refused the request.
    #[error(transparent)]
    Plan(#[from] antnav_planners::PlanError),
    /// A parameter of the metrics, the smoother or a table is out of range.
    #[error(transparent)]
    Parameter(#[from] antnav_planners::ParamError),
    /// The tracker refused its parameters.
    #[error(transparent)]
    Track(#[from] antnav_track::TrackError),
    /// A grid operation failed.
    #[error(transparent)]
    Grid(#[from] antnav_grid::GridError),
}

impl ScenarioError {
    /// A [`ScenarioError::BadInput`].
    pub fn bad_input(input: impl Into<String>, message: impl Into<String>) -> Self {
        Self::BadInput {
            input: input.into(),
            message: message.into(),
        }
    }
}
