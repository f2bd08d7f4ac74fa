//! The project's TurtleBot3 Burger loads with the published figures; broken URDFs are rejected
//! with a message that says what is missing.

use std::path::PathBuf;

use antnav_robot::{
    DiffDriveModel, MotorConstants, RobotError, WheelSpeeds, load_urdf_file, motor_sidecar_path,
};

fn burger_path() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../robots/turtlebot3_burger.urdf")
}

fn burger() -> DiffDriveModel {
    match load_urdf_file(&burger_path()) {
        Ok(model) => model,
        Err(e) => panic!("the Burger must load: {e}"),
    }
}

#[test]
fn burger_geometry_matches_the_urdf_facts() {
    let m = burger();
    assert_eq!(m.name, "turtlebot3_burger");
    assert_eq!(m.base_link, "base_link");
    assert_eq!(m.left_wheel.joint, "wheel_left_joint");
    assert_eq!(m.right_wheel.joint, "wheel_right_joint");
    assert_eq!(m.wheel_radius_m, 0.033);
    assert!(
        (m.wheel_separation_m - 0.160).abs() < 1e-12,
        "{}",
        m.wheel_separation_m
    );
    // base_footprint -> base_link 0.010 + joint 0.023 = 0.033 m: the radius cross-check.
    assert!((m.axle_height_m.unwrap_or(f64::NAN) - 0.033).abs() < 1e-12);
    // The wheel link's izz about its own z, the joint axis.
    assert!((m.left_wheel.spin_inertia_kg_m2 - 2.0712558e-5).abs() < 1e-15);
    assert_eq!(m.casters_base_m.len(), 1);
    assert!((m.casters_base_m[0].x + 0.081).abs() < 1e-12);
    assert_eq!(m.wheel_limits.max_speed_rad_s, 5.969);
    assert_eq!(m.wheel_limits.max_torque_n_m, 1.4);
    assert_eq!(m.motor, MotorConstants::xl430_w250_t());
}

#[test]
fn burger_mass_and_yaw_inertia() {
    let m = burger();
    // 0.82573504 + 2 * 0.02849894 + 0.005 + 0.114 (base, wheels, caster, lidar).
    assert!((m.mass_kg - 1.00173292).abs() < 1e-12, "{}", m.mass_kg);
    // Centre of mass: caster (-0.081) and lidar (-0.032) pull it behind the axle.
    assert!(
        (m.com_base_m.x + 0.0040459886).abs() < 1e-9,
        "{}",
        m.com_base_m
    );
    assert!(m.com_base_m.y.abs() < 1e-12);
    // About the axle centre: base 2.0064271e-3; each wheel (rotated by roll -1.57, so its iyy
    // 1.118e-5 becomes the yaw term) + m * 0.08^2; caster 4.0875e-7 + 0.005 * 0.081^2; lidar
    // 1.72425e-4 + 0.114 * 0.032^2. Sum 2.71595e-3 kg m^2; about the COM 2.69955e-3.
    assert!(
        (m.yaw_inertia_about_base_kg_m2 - 2.715948294e-3).abs() < 1e-12,
        "{}",
        m.yaw_inertia_about_base_kg_m2
    );
    assert!(
        (m.yaw_inertia_about_com_kg_m2 - 2.699549902e-3).abs() < 1e-12,
        "{}",
        m.yaw_inertia_about_com_kg_m2
    );
}

#[test]
fn burger_footprint() {
    let m = burger();
    let xs: Vec<f64> = m.footprint.vertices_base_m.iter().map(|p| p.x).collect();
    let ys: Vec<f64> = m.footprint.vertices_base_m.iter().map(|p| p.y).collect();
    let (min_x, max_x) = (
        xs.iter().copied().fold(f64::INFINITY, f64::min),
        xs.iter().copied().fold(f64::NEG_INFINITY, f64::max),
    );
    let max_y = ys.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    // Box x in [-0.102, 0.038]; wheels reach |y| = 0.080 + 0.009 = 0.089.
    assert!((min_x + 0.102).abs() < 1e-9, "{min_x}");
    assert!((max_x - 0.038).abs() < 1e-9, "{max_x}");
    assert!((max_y - 0.089).abs() < 1e-4, "{max_y}");
    // Farthest box corner (-0.102, +-0.070) from the axle centre: 0.1237 m.
    assert!((m.footprint.circumscribed_radius_m - 0.102f64.hypot(0.070)).abs() < 1e-9);
    // Nearest edge: the front face at x = 0.038.
    assert!(
        (m.footprint.inscribed_radius_m - 0.038).abs() < 1e-9,
        "{}",
        m.footprint.inscribed_radius_m
    );
}

#[test]
fn burger_speed_limits_and_unicycle_conversion() {
    let m = burger();
    assert!((m.max_linear_speed_m_s() - 0.033 * 5.969).abs() < 1e-12);
    assert!((m.max_angular_speed_rad_s() - 2.0 * 0.033 * 5.969 / 0.16).abs() < 1e-12);
    let w = m.wheel_speeds_from_unicycle(0.1, 1.0);
    assert!(
        (w.left_rad_s - 0.02 / 0.033).abs() < 1e-12 && (w.right_rad_s - 0.18 / 0.033).abs() < 1e-12
    );
    // Over the limit: both wheels scale together, so the curvature is kept.
    let w = m.wheel_speeds_from_unicycle(0.3, 1.0);
    assert!((w.right_rad_s - 5.969).abs() < 1e-12);
    let (v, omega) = m.unicycle_from_wheel_speeds(w);
    assert!((omega / v - 1.0 / 0.3).abs() < 1e-12);
    assert_eq!(
        m.wheel_speeds_from_unicycle(f64::NAN, 0.0),
        WheelSpeeds {
            left_rad_s: 0.0,
            right_rad_s: 0.0
        }
    );
}

#[test]
fn sidecar_path_sits_next_to_the_urdf() {
    assert_eq!(
        motor_sidecar_path(&PathBuf::from("robots/x.urdf")),
        PathBuf::from("robots/x.motors.toml")
    );
}

fn load(urdf: &str) -> Result<DiffDriveModel, RobotError> {
    DiffDriveModel::from_urdf_str(urdf, "test.urdf", MotorConstants::xl430_w250_t())
}

/// A minimal two-wheel robot; `{left}` and `{right}` are replaced by the wheel joints.
const TEMPLATE: &str = r#"<robot name="t">
  <link name="base_link">
    <collision><geometry><box size="0.2 0.2 0.1"/></geometry></collision>
    <inertial><mass value="{mass}"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0.01"/></inertial>
  </link>
  <link name="l"><collision><geometry><sphere radius="0.05"/></geometry></collision></link>
  <link name="r"><collision><geometry><sphere radius="0.05"/></geometry></collision></link>
  {left}
  {right}
</robot>"#;

const LEFT: &str = r#"<joint name="a" type="continuous"><parent link="base_link"/><child link="l"/><origin xyz="0 0.1 0"/><axis xyz="0 1 0"/></joint>"#;
const RIGHT: &str = r#"<joint name="b" type="continuous"><parent link="base_link"/><child link="r"/><origin xyz="0 -0.1 0"/><axis xyz="0 1 0"/></joint>"#;

fn robot(mass: &str, left: &str, right: &str) -> String {
    TEMPLATE
        .replace("{mass}", mass)
        .replace("{left}", left)
        .replace("{right}", right)
}

#[test]
fn wheels_found_structurally_without_names() {
    let m = load(&robot("2.0", RIGHT, LEFT)).unwrap_or_else(|e| panic!("{e}"));
    // Left is the joint at larger y, whatever the file order.
    assert_eq!(m.left_wheel.joint, "a");
    assert_eq!(m.wheel_radius_m, 0.05);
    assert!((m.wheel_separation_m - 0.2).abs() < 1e-12);
    assert_eq!(m.axle_height_m, None);
    assert!((m.yaw_inertia_about_base_kg_m2 - 0.01).abs() < 1e-15);
}

fn message(result: Result<DiffDriveModel, RobotError>) -> String {
    match result {
        Ok(_) => panic!("expected the URDF to be rejected"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn unparsable_xml_is_rejected() {
    let msg = message(load("<robot name=\"t\"><link name=\"a\"></robot"));
    assert!(msg.starts_with("test.urdf: not a readable URDF: "), "{msg}");
}

#[test]
fn no_wheel_joint_is_rejected() {
    let msg = message(load(&robot("1.0", "", "")));
    assert!(
        msg.starts_with("test.urdf: no wheel joints: expected joints named `wheel_left_joint`"),
        "{msg}"
    );
}

#[test]
fn one_wheel_joint_is_rejected() {
    let msg = message(load(&robot("1.0", LEFT, "")));
    assert!(
        msg.starts_with("test.urdf: only one wheel joint (`a`)"),
        "{msg}"
    );
}

#[test]
fn zero_total_mass_is_rejected() {
    let msg = message(load(&robot("0", LEFT, RIGHT)));
    assert!(msg.starts_with("test.urdf: total mass is zero"), "{msg}");
    // Links without <inertial> read as massless: a robot without any is rejected the same way.
    let no_inertial = robot("1.0", LEFT, RIGHT).replace(
        r#"<inertial><mass value="1.0"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0.01"/></inertial>"#,
        "",
    );
    assert!(message(load(&no_inertial)).contains("total mass is zero"));
}

#[test]
fn wheels_not_sharing_an_axis_are_rejected() {
    // Parallel axes but the right wheel 0.05 m ahead: not one axle line.
    let msg = message(load(&robot(
        "1.0",
        LEFT,
        &RIGHT.replace("0 -0.1 0", "0.05 -0.1 0"),
    )));
    assert!(
        msg.starts_with("test.urdf: wheel joints `a`, `b` do not share an axis: `b`'s origin is"),
        "{msg}"
    );
    // Crossed axes. A joint without <axis> reads as [1, 0, 0].
    let msg = message(load(&robot(
        "1.0",
        LEFT,
        &RIGHT.replace(r#"<axis xyz="0 1 0"/>"#, ""),
    )));
    assert!(
        msg.contains("do not share an axis: their axes differ by 90.00°"),
        "{msg}"
    );
}

#[test]
fn axle_along_x_is_rejected() {
    let along_x = |j: &str| {
        j.replace(r#"<axis xyz="0 1 0"/>"#, r#"<axis xyz="1 0 0"/>"#)
            .replace("0 0.1 0", "0.1 0 0")
            .replace("0 -0.1 0", "-0.1 0 0")
    };
    let msg = message(load(&robot("1.0", &along_x(LEFT), &along_x(RIGHT))));
    assert!(msg.contains("is not along the base link's y axis"), "{msg}");
}

#[test]
fn named_wheel_radius_disagreeing_with_axle_height_is_rejected() {
    let urdf = std::fs::read_to_string(burger_path()).unwrap_or_default();
    assert!(!urdf.is_empty());
    let bad = urdf.replace(
        r#"<cylinder length="0.018" radius="0.033"/>"#,
        r#"<cylinder length="0.018" radius="0.05"/>"#,
    );
    let msg = message(load(&bad));
    assert!(msg.contains("wheel radius of `wheel_left_link`: collision radius 0.05 m disagrees with the axle height 0.0330 m"), "{msg}");
}

#[test]
fn mesh_collision_is_reported() {
    let mesh = robot("1.0", LEFT, RIGHT).replace(
        r#"<box size="0.2 0.2 0.1"/>"#,
        r#"<mesh filename="base.stl"/>"#,
    );
    let msg = message(load(&mesh));
    assert!(
        msg.contains("link `base_link`: mesh collision geometry is not supported"),
        "{msg}"
    );
}

#[test]
fn broken_tree_is_rejected() {
    let dangling = robot(
        "1.0",
        LEFT,
        &RIGHT.replace(r#"<child link="r"/>"#, r#"<child link="nowhere"/>"#),
    );
    let msg = message(load(&dangling));
    assert!(
        msg.contains("broken joint tree: joint `b` names link `nowhere`, which is not defined"),
        "{msg}"
    );
}

#[test]
fn missing_sidecar_and_urdf_files_name_the_path() {
    let dir = std::env::temp_dir().join(format!("antnav-robot-test-{}", std::process::id()));
    let _ = std::fs::create_dir_all(&dir);
    let urdf = dir.join("lonely.urdf");
    let written = std::fs::write(&urdf, robot("1.0", LEFT, RIGHT));
    assert!(written.is_ok());
    let msg = message(load_urdf_file(&urdf));
    assert!(
        msg.contains("no motor constants") && msg.contains("lonely.motors.toml"),
        "{msg}"
    );
    let msg = message(load_urdf_file(&dir.join("absent.urdf")));
    assert!(msg.contains("absent.urdf"), "{msg}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// An Ackermann base: rear wheels on base_link (coaxial, so they alone would pass as a
/// differential drive), front wheels on knuckles that steer about z.
const ACKERMANN: &str = r#"<robot name="car">
  <link name="base_link">
    <collision><geometry><box size="0.4 0.2 0.1"/></geometry></collision>
    <inertial><mass value="3"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0.05"/></inertial>
  </link>
  <link name="rear_left"><collision><geometry><cylinder radius="0.05" length="0.03"/></geometry></collision></link>
  <link name="rear_right"><collision><geometry><cylinder radius="0.05" length="0.03"/></geometry></collision></link>
  <link name="knuckle_left"/>
  <link name="knuckle_right"/>
  <link name="front_left"><collision><geometry><cylinder radius="0.05" length="0.03"/></geometry></collision></link>
  <link name="front_right"><collision><geometry><cylinder radius="0.05" length="0.03"/></geometry></collision></link>
  <joint name="rear_left_wheel" type="continuous"><parent link="base_link"/><child link="rear_left"/><origin xyz="-0.15 0.12 0" rpy="-1.5708 0 0"/><axis xyz="0 0 1"/></joint>
  <joint name="rear_right_wheel" type="continuous"><parent link="base_link"/><child link="rear_right"/><origin xyz="-0.15 -0.12 0" rpy="-1.5708 0 0"/><axis xyz="0 0 1"/></joint>
  <joint name="steer_left" type="revolute"><parent link="base_link"/><child link="knuckle_left"/><origin xyz="0.15 0.12 0"/><axis xyz="0 0 1"/><limit lower="-0.6" upper="0.6" effort="1" velocity="1"/></joint>
  <joint name="steer_right" type="revolute"><parent link="base_link"/><child link="knuckle_right"/><origin xyz="0.15 -0.12 0"/><axis xyz="0 0 1"/><limit lower="-0.6" upper="0.6" effort="1" velocity="1"/></joint>
  <joint name="front_left_wheel" type="continuous"><parent link="knuckle_left"/><child link="front_left"/><origin rpy="-1.5708 0 0"/><axis xyz="0 0 1"/></joint>
  <joint name="front_right_wheel" type="continuous"><parent link="knuckle_right"/><child link="front_right"/><origin rpy="-1.5708 0 0"/><axis xyz="0 0 1"/></joint>
</robot>"#;

/// A steered (Ackermann) robot is refused with the reason, not driven as a differential
/// drive that turns on the spot.
#[test]
fn a_steered_robot_is_refused_with_the_reason() {
    let msg = message(load(ACKERMANN));
    assert!(
        msg.starts_with("test.urdf: not a differential drive"),
        "{msg}"
    );
    assert!(
        msg.contains("`steer_left`") && msg.contains("`steer_right`"),
        "{msg}"
    );
    assert!(msg.contains("Ackermann"), "{msg}");
    // Without its steering joints (front wheels fixed) the same base would pass: the refusal
    // is about the steering.
    let fixed = ACKERMANN
        .replace(
            r#"name="steer_left" type="revolute""#,
            r#"name="steer_left" type="fixed""#,
        )
        .replace(
            r#"name="steer_right" type="revolute""#,
            r#"name="steer_right" type="fixed""#,
        );
    let m = load(&fixed).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(m.left_wheel.joint, "rear_left_wheel");
}

/// Our Waffle Pi (robots/turtlebot3_waffle_pi.urdf with its sidecar): ROBOTIS's geometry, the
/// XM430-W210's motors, and a footprint that reaches the base box's rear corners.
#[test]
fn the_waffle_pi_of_robots_loads_with_its_figures() {
    let path =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../robots/turtlebot3_waffle_pi.urdf");
    let m = load_urdf_file(&path).unwrap_or_else(|e| panic!("{e}"));
    assert!((m.wheel_separation_m - 0.288).abs() < 1e-12);
    assert_eq!(m.wheel_radius_m, 0.033);
    assert_eq!(m.motor, MotorConstants::xm430_w210_t());
    let corner = (0.197f64.powi(2) + 0.133f64.powi(2)).sqrt();
    assert!(
        (m.footprint.circumscribed_radius_m - corner).abs() < 2e-3,
        "{}",
        m.footprint.circumscribed_radius_m
    );
    assert!((m.mass_kg - 1.554).abs() < 0.002, "{}", m.mass_kg);
    // 70 rpm at the 0.033 m wheel, less what the load takes: below the 0.26 m/s spec figure.
    let v = m.max_linear_speed_m_s();
    assert!(v > 0.2 && v < 0.2419, "{v}");
    assert_eq!(m.electronics.parts.len(), 4);
}
