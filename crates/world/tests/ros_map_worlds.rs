//! `[ros_map]` worlds: a map that cannot be read is an error naming the world file, the line
//! and the field, and wrapping the map's own error; a rotated map origin places the obstacles
//! and the bounds where the rotation puts them (expected values worked out by hand).

// Test code: a failed unwrap is a failed test, with its message.
#![allow(clippy::unwrap_used)]

use std::f64::consts::FRAC_PI_2;
use std::path::PathBuf;

use antnav_grid::CellState::{Free as F, Occupied as O};
use antnav_grid::io::ros::write_map_yaml;
use antnav_grid::{GridOrigin, OccupancyGrid};
use antnav_world::{Shape, World, WorldError};

/// A fresh folder under the system's temporary folder, for one test.
fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("antnav-world-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn world_text(yaml: &str) -> String {
    format!("name = \"r\"\nresolution_m = 0.05\n\n[ros_map]\nyaml = \"{yaml}\"\n")
}

#[test]
fn a_missing_map_names_the_world_file_line_and_field() {
    let e = World::from_toml_str(&world_text("maps/no_such_map.yaml"), "worlds/w.toml")
        .expect_err("a missing map must be an error");
    assert!(matches!(e, WorldError::MapFile { .. }), "{e:?}");
    assert_eq!(e.line(), Some(5));
    assert_eq!(e.field(), Some("ros_map.yaml"));
    let shown = e.to_string();
    assert!(
        shown.starts_with("worlds/w.toml:5: field `ros_map.yaml`"),
        "{shown}"
    );
    assert!(shown.contains("no_such_map.yaml"), "{shown}");
}

#[test]
fn a_bad_map_wraps_the_map_readers_error() {
    let dir = scratch("bad-map");
    let yaml = dir.join("m.yaml");
    std::fs::write(
        &yaml,
        "image: m.pgm\nresolution: -0.05\norigin: [0, 0, 0]\nnegate: 0\n\
         occupied_thresh: 0.65\nfree_thresh: 0.196\n",
    )
    .unwrap();
    let e = World::from_toml_str(&world_text(&yaml.display().to_string()), "w.toml")
        .expect_err("a negative resolution must be an error");
    let shown = e.to_string();
    assert!(
        shown.starts_with("w.toml:5: field `ros_map.yaml`"),
        "{shown}"
    );
    // The map's own error names the YAML and its field.
    assert!(
        shown.contains("m.yaml") && shown.contains("resolution"),
        "{shown}"
    );
    // A map whose image is missing: the YAML's `image` field is named.
    std::fs::write(
        &yaml,
        "image: gone.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\n\
         occupied_thresh: 0.65\nfree_thresh: 0.196\n",
    )
    .unwrap();
    let e = World::from_toml_str(&world_text(&yaml.display().to_string()), "w.toml")
        .expect_err("a missing image must be an error");
    let shown = e.to_string();
    assert!(shown.contains("gone.pgm"), "{shown}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_rotated_map_origin_rotates_obstacles_and_bounds() {
    // A 2x1 map of 1 m cells, left cell occupied, its lower-left corner at (1, 2) and turned a
    // quarter turn counter-clockwise. By hand: the occupied cell's centre is (0.5, 0.5) in the
    // grid frame, (-0.5, 0.5) after the turn, (0.5, 2.5) in the world. The map's corners (0,0),
    // (2,0), (0,1), (2,1) turn to (0,0), (0,2), (-1,0), (-1,2) and land on x in [0, 1], y in
    // [2, 4].
    let dir = scratch("rotated");
    let grid = OccupancyGrid::from_rows_top_first(2, 1, 1.0, vec![O, F])
        .unwrap()
        .with_origin(GridOrigin {
            x_m: 1.0,
            y_m: 2.0,
            yaw_rad: FRAC_PI_2,
        });
    let yaml = dir.join("turned.yaml");
    write_map_yaml(&grid, &yaml).unwrap();
    let w = World::from_toml_str(&world_text(&yaml.display().to_string()), "w.toml").unwrap();
    let close = |a: f64, b: f64| (a - b).abs() < 1e-9;
    assert!(
        close(w.bounds.min_m.x, 0.0) && close(w.bounds.min_m.y, 2.0),
        "{:?}",
        w.bounds
    );
    assert!(
        close(w.bounds.max_m.x, 1.0) && close(w.bounds.max_m.y, 4.0),
        "{:?}",
        w.bounds
    );
    assert_eq!(w.obstacles.len(), 1, "{:?}", w.obstacles);
    match &w.obstacles[0] {
        Shape::Rectangle {
            centre_m,
            half_extents_m,
            yaw_rad,
        } => {
            assert!(
                close(centre_m.x, 0.5) && close(centre_m.y, 2.5),
                "{centre_m:?}"
            );
            assert!(close(half_extents_m.x, 0.5) && close(half_extents_m.y, 0.5));
            assert!(close(*yaw_rad, FRAC_PI_2), "{yaw_rad}");
        }
        other => panic!("expected a rectangle, found {other:?}"),
    }
    // The raster agrees: the world point (0.5, 2.5) is in an occupied cell, (0.5, 3.5) (the
    // free map cell) is not.
    let g = antnav_world::rasterise(&w, 0.05).unwrap();
    let occupied = |x: f64, y: f64| !g.is_free(g.cell_from_world(x, y).unwrap());
    assert!(occupied(0.5, 2.5));
    assert!(!occupied(0.5, 3.5));
    let _ = std::fs::remove_dir_all(&dir);
}
