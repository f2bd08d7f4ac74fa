//! Errors of simulation set-up.

/// Why a simulation could not be set up.
#[derive(Debug, thiserror::Error)]
pub enum SimError {
    /// A configuration value is out of range.
    #[error("simulation setting `{field}` = {value} is out of range")]
    InvalidConfig {
        /// The field.
        field: &'static str,
        /// Its value.
        value: f64,
    },
    /// An obstacle cannot be turned into a collider.
    #[error("obstacle {index}: {message}")]
    BadObstacle {
        /// Index in `World::obstacles`.
        index: usize,
        /// What is wrong.
        message: String,
    },
    /// The robot's footprint is not a usable polygon.
    #[error("robot footprint: {0}")]
    BadFootprint(String),
    /// The start pose is not finite.
    #[error("start pose ({x_m}, {y_m}, {yaw_rad}) is not finite")]
    BadStart {
        /// x, m.
        x_m: f64,
        /// y, m.
        y_m: f64,
        /// yaw, rad.
        yaw_rad: f64,
    },
    /// The robot starts overlapping an obstacle.
    #[error("the robot's footprint at the start pose overlaps obstacle {index}")]
    StartInCollision {
        /// Index in `World::obstacles`.
        index: usize,
    },
}
