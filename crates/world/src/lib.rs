//! World geometry in metres: bounds and static obstacle shapes, world files, and the
//! rasteriser that turns a world into an occupancy grid.
//!
//! - [`World`] holds every static obstacle (walls included) as a [`Shape`] in metres, so a
//!   simulator can build colliders from the true shapes.
//! - [`World::from_file`] reads the TOML world files of `worlds/` (format in [`mod@file`]),
//!   including block worlds from 0/1 matrices and ROS map_server maps.
//! - [`rasterise`] marks a cell occupied when a shape intersects its closed square (exact
//!   parry2d tests); [`World::planning_grid`] adds the inflation by the robot radius.
//!
//! - [`ClearanceQuery`] measures the exact distance from a robot footprint to the nearest
//!   obstacle shape (what a driven run reports as the clearance it kept).
//!
//! parry2d appears only inside this crate's implementation; its API speaks nalgebra.

mod clearance;
mod error;
pub mod file;
mod merge;
mod polygon;
mod raster;
mod shape;

pub use clearance::ClearanceQuery;
pub use error::WorldError;
pub use merge::{CellRect, is_obstacle_cell, merge_obstacle_cells, obstacles_from_grid};
pub use raster::{Contact, TOUCH_TOLERANCE_M, rasterise, rasterise_with};
pub use shape::{Bounds, DEFAULT_RESOLUTION_M, Shape, World};
