//! Malformed world files: each error names the file, the line and the field.

use antnav_world::{World, WorldError};

const GOOD: &str = r#"name = "t"
resolution_m = 0.1

[bounds]
min_m = [0.0, 0.0]
max_m = [4.0, 3.0]

[[obstacle]]
kind = "circle"
centre_m = [1.0, 1.0]
radius_m = 0.5

[[obstacle]]
kind = "rectangle"
centre_m = [2.0, 2.0]
size_m = [1.0, 0.5]
yaw_deg = 30
"#;

/// Loads `text`, expects an error, and returns (line, field, display).
fn err(text: &str) -> (Option<usize>, Option<String>, String) {
    let e = World::from_toml_str(text, "worlds/bad.toml").expect_err("should be rejected");
    let shown = e.to_string();
    assert!(shown.starts_with("worlds/bad.toml:"), "{shown}");
    (e.line(), e.field().map(str::to_owned), shown)
}

#[test]
fn the_good_file_loads() {
    let w = World::from_toml_str(GOOD, "worlds/good.toml").unwrap();
    assert_eq!(w.obstacles.len(), 2);
    assert_eq!(w.resolution_m, 0.1);
}

#[test]
fn negative_radius_names_line_and_field() {
    let (line, field, shown) = err(&GOOD.replace("radius_m = 0.5", "radius_m = -0.2"));
    assert_eq!(line, Some(11));
    assert_eq!(field.as_deref(), Some("obstacle[0].radius_m"));
    assert_eq!(
        shown,
        "worlds/bad.toml:11: field `obstacle[0].radius_m`: must be positive, found -0.2"
    );
}

#[test]
fn wrong_type_names_line_and_field() {
    let (line, field, shown) = err(&GOOD.replace("radius_m = 0.5", "radius_m = \"big\""));
    assert_eq!(line, Some(11), "{shown}");
    assert_eq!(field.as_deref(), Some("obstacle[0].radius_m"), "{shown}");
}

#[test]
fn missing_field_names_line_and_field() {
    let (line, field, shown) = err(&GOOD.replace("radius_m = 0.5\n", ""));
    assert_eq!(field.as_deref(), Some("obstacle[0].radius_m"), "{shown}");
    assert_eq!(line, Some(8), "{shown}");
    let (line, field, shown) = err(&GOOD.replace("kind = \"circle\"\n", ""));
    assert_eq!(field.as_deref(), Some("obstacle[0].kind"), "{shown}");
    assert_eq!(line, Some(8), "{shown}");
    let (_, field, shown) = err(&GOOD.replace("max_m = [4.0, 3.0]\n", ""));
    assert_eq!(field.as_deref(), Some("bounds.max_m"), "{shown}");
    let (_, field, shown) = err(&GOOD.replace("name = \"t\"\n", ""));
    assert_eq!(field.as_deref(), Some("name"), "{shown}");
}

#[test]
fn polygon_with_two_vertices_is_rejected() {
    let text = format!("{GOOD}\n[[obstacle]]\nkind = \"polygon\"\nvertices_m = [[0, 0], [1, 1]]\n");
    let (line, field, shown) = err(&text);
    assert_eq!(line, Some(21), "{shown}");
    assert_eq!(field.as_deref(), Some("obstacle[2].vertices_m"), "{shown}");
    assert!(shown.contains("at least 3 vertices, found 2"), "{shown}");
}

#[test]
fn self_crossing_polygon_is_rejected() {
    let text = format!(
        "{GOOD}\n[[obstacle]]\nkind = \"polygon\"\nvertices_m = [[0, 0], [1, 1], [1, 0], [0, 1]]\n"
    );
    let (_, field, shown) = err(&text);
    assert_eq!(field.as_deref(), Some("obstacle[2].vertices_m"), "{shown}");
    assert!(shown.contains("not simple"), "{shown}");
}

#[test]
fn inverted_bounds_are_rejected() {
    let (line, field, shown) = err(&GOOD.replace("max_m = [4.0, 3.0]", "max_m = [-4.0, 3.0]"));
    assert_eq!(line, Some(6), "{shown}");
    assert_eq!(field.as_deref(), Some("bounds.max_m"), "{shown}");
}

#[test]
fn unknown_kind_is_rejected() {
    let (line, field, shown) = err(&GOOD.replace("kind = \"circle\"", "kind = \"hexagon\""));
    assert_eq!(line, Some(9), "{shown}");
    assert_eq!(field.as_deref(), Some("obstacle[0].kind"), "{shown}");
    assert!(shown.contains("hexagon"), "{shown}");
}

#[test]
fn unknown_and_misplaced_fields_are_rejected() {
    let (line, field, shown) = err(&GOOD.replace("radius_m = 0.5", "radius_m = 0.5\ncolour = 3"));
    assert_eq!(line, Some(12), "{shown}");
    assert_eq!(field.as_deref(), Some("obstacle[0].colour"), "{shown}");
    let (line, field, shown) =
        err(&GOOD.replace("radius_m = 0.5", "radius_m = 0.5\nsize_m = [1, 1]"));
    assert_eq!(line, Some(12), "{shown}");
    assert_eq!(field.as_deref(), Some("obstacle[0].size_m"), "{shown}");
    let (line, field, shown) = err(&GOOD.replace("yaw_deg = 30", "yaw_deg = 30\nyaw_rad = 0.5"));
    assert_eq!(line, Some(18), "{shown}");
    assert_eq!(field.as_deref(), Some("obstacle[1].yaw_rad"), "{shown}");
}

#[test]
fn missing_matrix_file_names_the_field() {
    let text = format!("{GOOD}\n[blocks]\nmatrix = \"no_such_matrix.txt\"\ncell_size_m = 0.5\n");
    let e = World::from_toml_str(&text, "worlds/bad.toml").unwrap_err();
    let shown = e.to_string();
    assert!(matches!(e, WorldError::MapFile { .. }), "{shown}");
    assert_eq!(e.field(), Some("blocks.matrix"), "{shown}");
    assert!(shown.starts_with("worlds/bad.toml:"), "{shown}");
    assert!(shown.contains("worlds/no_such_matrix.txt"), "{shown}");
}

#[test]
fn toml_syntax_errors_name_the_line() {
    let e = World::from_toml_str("name = \"t\"\n[bounds\n", "worlds/bad.toml").unwrap_err();
    assert_eq!(e.line(), Some(2), "{e}");
    assert!(e.to_string().starts_with("worlds/bad.toml:2:"), "{e}");
}

#[test]
fn missing_world_file_names_it() {
    let e = World::from_file(std::path::Path::new("worlds/does_not_exist.toml")).unwrap_err();
    assert!(matches!(e, WorldError::Io { .. }));
    assert!(
        e.to_string()
            .starts_with("worlds/does_not_exist.toml: cannot read"),
        "{e}"
    );
}
