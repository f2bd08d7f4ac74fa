//! World geometry in metres: bounds and static obstacle shapes.

mod shape;

pub use shape::{Bounds, Shape, World};
