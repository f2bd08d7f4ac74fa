//! Occupancy grids for antnav: cells, frames, neighbourhoods and the paper's cell numbering.
//!
//! Storage is row-major with row 0 at the bottom and y up, as ROS `nav_msgs/OccupancyGrid`.
//! Top-left numberings (the paper's Eq. 1, MovingAI files, images) are converted at the IO
//! boundary only, by the functions in [`numbering`]. [`path`] holds the geometry of paths on a
//! grid (length, turns, line of sight), below every planner.

pub mod distance;
mod error;
mod grid;
pub mod inflate;
pub mod io;
pub mod neighbourhood;
pub mod numbering;
pub mod path;
pub mod reach;

pub use distance::{DistanceField, distance_transform};
pub use error::GridError;
pub use grid::{CellState, GridCoord, GridOrigin, OccupancyGrid};
pub use neighbourhood::{DiagonalRule, MOVES, Move};
