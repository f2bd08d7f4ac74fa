//! ROS map_server YAML + PGM files on disk: fixtures, the round trip, and failures.

use std::path::{Path, PathBuf};

use antnav_grid::io::MapError;
use antnav_grid::io::ros::{read_map_yaml, write_map_yaml};
use antnav_grid::{CellState, GridCoord, GridOrigin, OccupancyGrid};

fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures/ros")
        .join(name)
}

/// A fresh empty folder under cargo's per-target temporary folder.
fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("ros_map-{name}"));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("scratch folder");
    dir
}

fn entries(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .expect("readable")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

#[test]
fn hand_written_p2_fixture_reads_with_its_metadata() {
    let g = read_map_yaml(&fixture("small.yaml")).unwrap();
    assert_eq!((g.width(), g.height()), (4, 3));
    assert_eq!(g.resolution_m(), 0.5);
    assert_eq!(
        g.origin(),
        GridOrigin {
            x_m: -1.0,
            y_m: 2.0,
            yaw_rad: 0.0
        }
    );
    // Image row 0 is the top: pixel (0, 0) = 0 is occupied, at grid (0, 2).
    assert_eq!(g.get(GridCoord::new(0, 2)), CellState::Occupied);
    assert_eq!(g.get(GridCoord::new(1, 1)), CellState::Unknown);
    assert_eq!(g.get(GridCoord::new(3, 1)), CellState::Occupied);
    assert_eq!(g.count_free(), 9);
    // World position of the top-left cell centre: origin + (0.25, 2.5 - 0.25).
    assert_eq!(g.world_from_cell(GridCoord::new(0, 2)), [-0.75, 3.25]);
}

#[test]
fn missing_image_names_the_yaml_line_and_the_image() {
    let err = read_map_yaml(&fixture("missing_image.yaml")).unwrap_err();
    let msg = err.to_string();
    assert!(matches!(err, MapError::Field { line: 1, .. }), "{msg}");
    assert!(
        msg.contains("missing_image.yaml:1: field `image`: cannot read"),
        "{msg}"
    );
    assert!(msg.contains("nope.pgm"), "{msg}");
}

#[test]
fn missing_yaml_is_an_io_error_naming_it() {
    let err = read_map_yaml(&fixture("absent.yaml")).unwrap_err();
    assert!(matches!(err, MapError::Io { .. }));
    assert!(
        err.to_string().contains("absent.yaml: cannot read"),
        "{err}"
    );
}

#[test]
fn truncated_p5_on_disk_is_reported_with_the_image_name() {
    let dir = scratch("truncated");
    std::fs::write(
        dir.join("t.yaml"),
        "image: sub/t.pgm\nresolution: 1\norigin: [0, 0, 0]\nnegate: 0\n\
         occupied_thresh: 0.65\nfree_thresh: 0.196\n",
    )
    .unwrap();
    std::fs::create_dir_all(dir.join("sub")).unwrap();
    std::fs::write(dir.join("sub/t.pgm"), b"P5\n4 4\n255\n\x00\x00\x00").unwrap();
    let err = read_map_yaml(&dir.join("t.yaml")).unwrap_err();
    let msg = err.to_string();
    assert!(
        msg.ends_with("t.pgm: byte 14: pixel data truncated: 3 of 16 bytes for 4x4"),
        "{msg}"
    );
    assert_eq!(err.file(), dir.join("sub/t.pgm").display().to_string());
}

fn sample_grid() -> OccupancyGrid {
    let mut g = OccupancyGrid::new(7, 5, 0.05)
        .expect("valid size")
        .with_origin(GridOrigin {
            x_m: -3.175,
            y_m: 0.1 + 0.2,
            yaw_rad: 0.123_456_789,
        });
    for i in 0..g.len() {
        let state = match (i * 7 + i / 3) % 5 {
            0 | 1 => CellState::Occupied,
            2 => CellState::Unknown,
            _ => CellState::Free,
        };
        let c = g.coord(i);
        g.set(c, state).expect("cell in the grid");
    }
    g
}

#[test]
fn yaml_and_pgm_round_trip_exactly_and_leave_no_temporary_files() {
    let dir = scratch("round_trip");
    let g = sample_grid();
    let yaml = dir.join("room.yaml");
    write_map_yaml(&g, &yaml).unwrap();
    assert_eq!(entries(&dir), vec!["room.pgm", "room.yaml"]);
    let back = read_map_yaml(&yaml).unwrap();
    assert_eq!(back, g);
    assert_eq!(back.origin(), g.origin());
    assert_eq!(back.resolution_m(), 0.05);
    let pgm = std::fs::read(dir.join("room.pgm")).unwrap();
    let header = b"P5\n# CREATOR: antnav 0.05 m/pix\n7 5\n255\n";
    assert!(pgm.starts_with(header));
    assert_eq!(pgm.len(), header.len() + 35);
    // Free 254, occupied 0, unknown 205, as map_saver writes.
    let mut values = pgm[header.len()..].to_vec();
    values.sort_unstable();
    values.dedup();
    assert_eq!(values, vec![0, 205, 254]);
    let text = std::fs::read_to_string(&yaml).unwrap();
    assert!(
        text.starts_with("image: room.pgm\nresolution: 0.05\n"),
        "{text}"
    );

    // Overwriting replaces both files.
    let mut h = g.clone();
    h.set(GridCoord::new(0, 0), CellState::Free).unwrap();
    h.set(GridCoord::new(6, 4), CellState::Occupied).unwrap();
    write_map_yaml(&h, &yaml).unwrap();
    assert_eq!(read_map_yaml(&yaml).unwrap(), h);
    assert_eq!(entries(&dir), vec!["room.pgm", "room.yaml"]);
}

#[test]
fn failed_writes_leave_nothing_behind() {
    // A folder that does not exist: nothing can be created.
    let dir = scratch("fail");
    let err = write_map_yaml(&sample_grid(), &dir.join("no/such/m.yaml")).unwrap_err();
    assert!(matches!(err, MapError::Io { .. }), "{err}");
    assert!(err.to_string().contains("cannot write"), "{err}");
    assert!(entries(&dir).is_empty());

    // The image's place is taken by a non-empty folder: the rename fails, no YAML is written and
    // the temporary files are gone.
    std::fs::create_dir_all(dir.join("m.pgm/inside")).unwrap();
    let err = write_map_yaml(&sample_grid(), &dir.join("m.yaml")).unwrap_err();
    assert!(
        err.to_string()
            .contains("cannot move the finished file into place"),
        "{err}"
    );
    assert_eq!(entries(&dir), vec!["m.pgm"]);
}
