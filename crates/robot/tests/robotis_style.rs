//! ROBOTIS's TurtleBot3 URDFs (turtlebot3_description: burger, waffle, waffle_pi) load unedited.
//! The files here are written for these tests to match theirs in everything a loader meets:
//! the `xmlns:xacro` attribute and the `namespace` xacro argument of the newer files
//! (`${namespace}base_link`), colour materials, mesh visuals with `package://` URIs, fixed
//! caster, IMU, lidar and camera links, links without `<inertial>`, off-diagonal inertia terms
//! and their geometry and masses (ROBOTIS turtlebot3_description/urdf; TurtleBot3 e-manual).

// Test code: a failed unwrap is a failed test, with its message.
#![allow(clippy::unwrap_used)]

use std::path::PathBuf;

use antnav_robot::{MotorConstants, Motors, RobotError, load_robot};

/// One model's figures.
struct Model {
    name: &'static str,
    /// base_link collision box: centre x, z and size x, y, z.
    base_box: [f64; 5],
    base_mass_kg: f64,
    wheel_y_m: f64,
    /// Caster joints: (name, x, y).
    casters: &'static [(&'static str, f64, f64)],
    /// Lidar joint origin x, z.
    scan: [f64; 2],
    /// Camera joint origin, if the model has one.
    camera: Option<[f64; 3]>,
}

const BURGER: Model = Model {
    name: "turtlebot3_burger",
    base_box: [-0.032, 0.070, 0.140, 0.140, 0.143],
    base_mass_kg: 8.2573504e-01,
    wheel_y_m: 0.08,
    casters: &[("caster_back_joint", -0.081, 0.0)],
    scan: [-0.032, 0.172],
    camera: None,
};

const WAFFLE: Model = Model {
    name: "turtlebot3_waffle",
    base_box: [-0.064, 0.047, 0.266, 0.266, 0.094],
    base_mass_kg: 1.3729096e+00,
    wheel_y_m: 0.144,
    casters: &[
        ("caster_back_right_joint", -0.177, -0.064),
        ("caster_back_left_joint", -0.177, 0.064),
    ],
    scan: [-0.064, 0.122],
    camera: Some([0.064, -0.065, 0.094]),
};

const WAFFLE_PI: Model = Model {
    name: "turtlebot3_waffle_pi",
    camera: Some([0.073, -0.011, 0.084]),
    ..WAFFLE
};

/// The URDF text of `m` in ROBOTIS's layout; `ns` gives the newer files' `${namespace}`
/// prefix and xacro argument.
fn urdf(m: &Model, ns: bool) -> String {
    let p = if ns { "${namespace}" } else { "" };
    let mut t = format!(
        "<?xml version=\"1.0\" ?>\n<robot name=\"{}\" xmlns:xacro=\"http://ros.org/wiki/xacro\">\n",
        m.name
    );
    t += "  <!-- <xacro:include filename=\"$(find turtlebot3_description)/urdf/common_properties.urdf\"/> -->\n";
    if ns {
        t += "  <xacro:arg name=\"namespace\" default=\"\"/>\n  <xacro:property name=\"namespace\" value=\"$(arg namespace)\"/>\n";
    }
    for (name, rgba) in [
        ("black", "0.0 0.0 0.0 1.0"),
        ("dark", "0.3 0.3 0.3 1.0"),
        ("light_black", "0.4 0.4 0.4 1.0"),
    ] {
        t +=
            &format!("  <material name=\"{name}\">\n    <color rgba=\"{rgba}\"/>\n  </material>\n");
    }
    let [bx, bz, sx, sy, sz] = m.base_box;
    t += &format!(
        r#"  <link name="{p}base_footprint"/>
  <joint name="{p}base_joint" type="fixed">
    <parent link="{p}base_footprint"/>
    <child link="{p}base_link" />
    <origin xyz="0 0 0.010" rpy="0 0 0"/>
  </joint>
  <link name="{p}base_link">
    <visual>
      <origin xyz="{bx} 0 0.0" rpy="0 0 0"/>
      <geometry><mesh filename="package://turtlebot3_description/meshes/bases/{name}_base.stl" scale="0.001 0.001 0.001"/></geometry>
      <material name="light_black"/>
    </visual>
    <collision>
      <origin xyz="{bx} 0 {bz}" rpy="0 0 0"/>
      <geometry><box size="{sx} {sy} {sz}"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="{mass}"/>
      <inertia ixx="8.7002718e-03" ixy="-4.7576583e-05" ixz="1.1160499e-04" iyy="8.6195418e-03" iyz="-3.5422299e-06" izz="1.4612727e-02" />
    </inertial>
  </link>
"#,
        name = m.name.trim_start_matches("turtlebot3_"),
        mass = m.base_mass_kg,
    );
    for (side, y) in [("left", m.wheel_y_m), ("right", -m.wheel_y_m)] {
        t += &format!(
            r#"  <joint name="{p}wheel_{side}_joint" type="continuous">
    <parent link="{p}base_link"/>
    <child link="{p}wheel_{side}_link"/>
    <origin xyz="0.0 {y} 0.023" rpy="-1.57 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="{p}wheel_{side}_link">
    <visual>
      <origin xyz="0 0 0" rpy="1.57 0 0"/>
      <geometry><mesh filename="package://turtlebot3_description/meshes/wheels/{side}_tire.stl" scale="0.001 0.001 0.001"/></geometry>
      <material name="dark"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder length="0.018" radius="0.033"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0" />
      <mass value="2.8498940e-02" />
      <inertia ixx="1.1175580e-05" ixy="-4.2369783e-11" ixz="-5.9381719e-09" iyy="1.1192413e-05" iyz="-1.4400107e-11" izz="2.0712558e-05" />
    </inertial>
  </link>
"#
        );
    }
    for (joint, x, y) in m.casters {
        let link = joint.replace("_joint", "_link");
        t += &format!(
            r#"  <joint name="{p}{joint}" type="fixed">
    <parent link="{p}base_link"/>
    <child link="{p}{link}"/>
    <origin xyz="{x} {y} -0.004" rpy="-1.57 0 0"/>
  </joint>
  <link name="{p}{link}">
    <collision>
      <origin xyz="0 0.001 0" rpy="0 0 0"/>
      <geometry><box size="0.030 0.009 0.020"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0" />
      <mass value="0.005" />
      <inertia ixx="0.001" ixy="0.0" ixz="0.0" iyy="0.001" iyz="0.0" izz="0.001" />
    </inertial>
  </link>
"#
        );
    }
    let [lx, lz] = m.scan;
    t += &format!(
        r#"  <joint name="{p}imu_joint" type="fixed">
    <parent link="{p}base_link"/>
    <child link="{p}imu_link"/>
    <origin xyz="0.0 0 0.068" rpy="0 0 0"/>
  </joint>
  <link name="{p}imu_link"/>
  <joint name="{p}scan_joint" type="fixed">
    <parent link="{p}base_link"/>
    <child link="{p}base_scan"/>
    <origin xyz="{lx} 0 {lz}" rpy="0 0 0"/>
  </joint>
  <link name="{p}base_scan">
    <visual>
      <origin xyz="0 0 0.0" rpy="0 0 0"/>
      <geometry><mesh filename="package://turtlebot3_description/meshes/sensors/lds.stl" scale="0.001 0.001 0.001"/></geometry>
      <material name="dark"/>
    </visual>
    <collision>
      <origin xyz="0.015 0 -0.0065" rpy="0 0 0"/>
      <geometry><cylinder length="0.0315" radius="0.055"/></geometry>
    </collision>
    <inertial>
      <mass value="0.114" />
      <origin xyz="0 0 0" />
      <inertia ixx="0.001" ixy="0.0" ixz="0.0" iyy="0.001" iyz="0.0" izz="0.001" />
    </inertial>
  </link>
"#
    );
    if let Some([cx, cy, cz]) = m.camera {
        t += &format!(
            r#"  <joint name="{p}camera_joint" type="fixed">
    <origin xyz="{cx} {cy} {cz}" rpy="0 0 0"/>
    <parent link="{p}base_link"/>
    <child link="{p}camera_link"/>
  </joint>
  <link name="{p}camera_link">
    <collision>
      <origin xyz="0.005 0.011 0.013" rpy="0 0 0"/>
      <geometry><box size="0.015 0.030 0.027"/></geometry>
    </collision>
    <!-- <inertial><mass value="0.564" /></inertial> -->
  </link>
  <joint name="{p}camera_rgb_joint" type="fixed">
    <origin xyz="0.003 0.011 0.009" rpy="0 0 0"/>
    <!-- <origin xyz="${{r200_cam_rgb_px}} ${{r200_cam_rgb_py}} ${{r200_cam_rgb_pz}}" rpy="0 0 0"/> -->
    <parent link="{p}camera_link"/>
    <child link="{p}camera_rgb_frame"/>
  </joint>
  <link name="{p}camera_rgb_frame"/>
"#
        );
    }
    t += "</robot>\n";
    t
}

/// Writes `text` as `name` in a fresh folder and returns its path.
fn write(test: &str, name: &str, text: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("antnav-robotis-{}-{test}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn robotis_burger_waffle_and_waffle_pi_load_unedited_in_both_layouts() {
    for (m, motors) in [
        (&BURGER, "xl430-w250"),
        (&WAFFLE, "xm430-w210"),
        (&WAFFLE_PI, "xm430-w210"),
    ] {
        for ns in [false, true] {
            let path = write("load", &format!("{}-{ns}.urdf", m.name), &urdf(m, ns));
            let model = load_robot(&path, Motors::named(motors))
                .unwrap_or_else(|e| panic!("{} (namespace {ns}): {e}", m.name));
            assert!(
                (model.wheel_separation_m - 2.0 * m.wheel_y_m).abs() < 1e-9,
                "{}",
                m.name
            );
            assert!((model.wheel_radius_m - 0.033).abs() < 1e-9, "{}", m.name);
            assert_eq!(
                model.motor,
                MotorConstants::preset(motors).unwrap(),
                "{}",
                m.name
            );
            // The footprint reaches the base box's far corner behind the axle.
            let [bx, _, sx, sy, _] = m.base_box;
            let corner = ((bx - sx / 2.0).powi(2) + (sy / 2.0).powi(2)).sqrt();
            assert!(
                model.footprint.circumscribed_radius_m >= corner - 1e-9,
                "{}: {} < {corner}",
                m.name,
                model.footprint.circumscribed_radius_m
            );
        }
    }
}

#[test]
fn without_a_sidecar_the_error_says_what_to_do_in_one_step() {
    let path = write(
        "nosidecar",
        "turtlebot3_waffle_pi.urdf",
        &urdf(&WAFFLE_PI, true),
    );
    let e = load_robot(&path, Motors::Sidecar).err().unwrap();
    assert!(matches!(e, RobotError::NoMotors { .. }), "{e}");
    let text = e.to_string();
    for needed in [
        "turtlebot3_waffle_pi.motors.toml",
        "--motors xm430-w210",
        "--motors xl430-w250",
        "--motors FILE",
        "[motor]",
        "stall_torque_n_m",
        "[velocity_controller]",
    ] {
        assert!(text.contains(needed), "{needed} missing from: {text}");
    }
    // The template it prints is a sidecar the loader reads.
    let template = text.split("edit it to your servos:\n\n").nth(1).unwrap();
    let sidecar = path.with_file_name("turtlebot3_waffle_pi.motors.toml");
    std::fs::write(&sidecar, template).unwrap();
    assert!(load_robot(&path, Motors::Sidecar).is_ok());
}

#[test]
fn a_file_that_is_no_urdf_is_named_as_such_before_any_sidecar() {
    let nav2 = write(
        "nav2",
        "burger.yaml",
        "controller_server:\n  ros__parameters:\n    controller_frequency: 20.0\n",
    );
    let e = load_robot(&nav2, Motors::Sidecar)
        .err()
        .unwrap()
        .to_string();
    assert!(
        e.contains("not a URDF") && e.contains("ROS 2 parameter YAML"),
        "{e}"
    );
    assert!(!e.contains("motors"), "{e}");
    let other_xacro = write(
        "xacro",
        "robot.urdf.xacro",
        &urdf(&BURGER, false).replace("0.14 0.14 0.143", "${base_size}"),
    );
    let e = load_robot(&other_xacro, Motors::Preset("xl430-w250"))
        .err()
        .unwrap()
        .to_string();
    assert!(e.contains("`${base_size}`") && e.contains("xacro "), "{e}");
}

#[test]
fn an_unknown_motors_name_lists_the_presets() {
    let path = write("unknown", "turtlebot3_burger.urdf", &urdf(&BURGER, false));
    let e = load_robot(&path, Motors::named("xl430"))
        .err()
        .unwrap()
        .to_string();
    assert!(e.contains("xl430-w250, xm430-w210"), "{e}");
}
