//! Regulated pure pursuit path tracking for differential-drive robots, after Nav2's
//! `nav2_regulated_pure_pursuit_controller` (Macenski, Singh, Martín & Ginés, "Regulated pure
//! pursuit for robot path tracking", Autonomous Robots 2023), with Nav2's stateful goal checker.
//!
//! The rules are small pure functions in [`regulate`] and [`collision`]; [`Tracker`] holds the
//! little state they need (path, progress, goal latch, last command). The crate knows only
//! numbers: the caller supplies the robot's limits as [`RobotLimits`] and obstacles through the
//! [`CollisionChecker`] trait. No clock, no IO, no global state.

pub mod collision;
mod error;
mod params;
pub mod path;
pub mod regulate;
mod tracker;

pub use collision::{CollisionChecker, NoObstacles};
pub use error::TrackError;
pub use nalgebra::{Isometry2, Point2};
pub use params::{RobotLimits, TrackerParams};
pub use path::TrackPath;
pub use regulate::VelocityCommand;
pub use tracker::{
    GOAL_ON_PATH_END_M, Goal, SHORTENED_LOOKAHEAD_FRACTIONS, TrackOutput, TrackStatus, Tracker,
};
