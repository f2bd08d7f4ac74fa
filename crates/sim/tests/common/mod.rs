//! Fixtures shared by the simulator's tests: the project's Burger and an open 20 m square world.

use std::path::PathBuf;

use antnav_robot::{DiffDriveModel, load_urdf_file};
use antnav_world::{Bounds, Shape, World};
use nalgebra::Point2;

/// The Burger of `robots/`.
pub fn burger() -> DiffDriveModel {
    let path =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../robots/turtlebot3_burger.urdf");
    load_urdf_file(&path).unwrap_or_else(|e| panic!("{e}"))
}

/// A 20 m x 20 m world centred on the origin holding `obstacles`.
pub fn world(obstacles: Vec<Shape>) -> World {
    World {
        name: "test".to_owned(),
        bounds: Bounds {
            min_m: Point2::new(-10.0, -10.0),
            max_m: Point2::new(10.0, 10.0),
        },
        resolution_m: 0.05,
        obstacles,
    }
}
