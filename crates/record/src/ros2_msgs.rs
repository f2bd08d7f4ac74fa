//! The ROS 2 messages of the `ros2` MCAP profile: each type's fields in the order of its `.msg`
//! definition (so serde's field order is the CDR order), its `ros2msg` schema text (the
//! definition followed by those of the types it uses, as rosbag2 writes them), and the CDR
//! encoding (little-endian, plain CDR, with its 4-byte encapsulation header).
//!
//! The definitions are those of ROS 2's `builtin_interfaces`, `std_msgs`, `geometry_msgs`,
//! `nav_msgs`, `sensor_msgs` and `tf2_msgs` (Humble to Jazzy: unchanged), comments and default
//! values left out; types are written fully qualified.

use serde::Serialize;
use serde::ser::SerializeTuple;

/// `builtin_interfaces/msg/Time`.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct Time {
    pub sec: i32,
    pub nanosec: u32,
}

impl Time {
    /// The time `ns` nanoseconds after the epoch (seconds saturate at `i32::MAX`).
    pub fn from_ns(ns: u64) -> Self {
        Self {
            sec: i32::try_from(ns / 1_000_000_000).unwrap_or(i32::MAX),
            nanosec: (ns % 1_000_000_000) as u32,
        }
    }
}

/// `std_msgs/msg/Header`.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct Header {
    pub stamp: Time,
    pub frame_id: String,
}

/// `geometry_msgs/msg/Vector3` (also `Point`: the same fields).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct Vector3 {
    pub x: f64,
    pub y: f64,
    pub z: f64,
}

/// `geometry_msgs/msg/Quaternion`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Quaternion {
    pub x: f64,
    pub y: f64,
    pub z: f64,
    pub w: f64,
}

impl Quaternion {
    /// From `[x, y, z, w]`.
    pub fn from_xyzw(q: [f64; 4]) -> Self {
        Self {
            x: q[0],
            y: q[1],
            z: q[2],
            w: q[3],
        }
    }
}

/// `geometry_msgs/msg/Pose`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Pose {
    pub position: Vector3,
    pub orientation: Quaternion,
}

/// `geometry_msgs/msg/Transform`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Transform {
    pub translation: Vector3,
    pub rotation: Quaternion,
}

/// `geometry_msgs/msg/TransformStamped`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TransformStamped {
    pub header: Header,
    pub child_frame_id: String,
    pub transform: Transform,
}

/// `tf2_msgs/msg/TFMessage`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TfMessage {
    pub transforms: Vec<TransformStamped>,
}

/// A `float64[36]` covariance (serde implements arrays up to 32 only).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Covariance(pub [f64; 36]);

impl Serialize for Covariance {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut t = s.serialize_tuple(36)?;
        for v in &self.0 {
            t.serialize_element(v)?;
        }
        t.end()
    }
}

/// `geometry_msgs/msg/PoseWithCovariance`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PoseWithCovariance {
    pub pose: Pose,
    pub covariance: Covariance,
}

/// `geometry_msgs/msg/Twist`.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct Twist {
    pub linear: Vector3,
    pub angular: Vector3,
}

/// `geometry_msgs/msg/TwistWithCovariance`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TwistWithCovariance {
    pub twist: Twist,
    pub covariance: Covariance,
}

/// `nav_msgs/msg/Odometry`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Odometry {
    pub header: Header,
    pub child_frame_id: String,
    pub pose: PoseWithCovariance,
    pub twist: TwistWithCovariance,
}

/// `nav_msgs/msg/MapMetaData`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct MapMetaData {
    pub map_load_time: Time,
    pub resolution: f32,
    pub width: u32,
    pub height: u32,
    pub origin: Pose,
}

/// `nav_msgs/msg/OccupancyGrid`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OccupancyGrid {
    pub header: Header,
    pub info: MapMetaData,
    pub data: Vec<i8>,
}

/// `geometry_msgs/msg/PoseStamped`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PoseStamped {
    pub header: Header,
    pub pose: Pose,
}

/// `nav_msgs/msg/Path`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Path {
    pub header: Header,
    pub poses: Vec<PoseStamped>,
}

/// `sensor_msgs/msg/JointState`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct JointState {
    pub header: Header,
    pub name: Vec<String>,
    pub position: Vec<f64>,
    pub velocity: Vec<f64>,
    pub effort: Vec<f64>,
}

/// `std_msgs/msg/String`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StringMsg {
    pub data: String,
}

/// `std_msgs/msg/Float64`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Float64 {
    pub data: f64,
}

/// The `.msg` definitions, by `package/Type`, fully qualified.
const DEFINITIONS: &[(&str, &str)] = &[
    ("builtin_interfaces/Time", "int32 sec\nuint32 nanosec\n"),
    (
        "std_msgs/Header",
        "builtin_interfaces/Time stamp\nstring frame_id\n",
    ),
    ("geometry_msgs/Vector3", "float64 x\nfloat64 y\nfloat64 z\n"),
    ("geometry_msgs/Point", "float64 x\nfloat64 y\nfloat64 z\n"),
    (
        "geometry_msgs/Quaternion",
        "float64 x\nfloat64 y\nfloat64 z\nfloat64 w\n",
    ),
    (
        "geometry_msgs/Pose",
        "geometry_msgs/Point position\ngeometry_msgs/Quaternion orientation\n",
    ),
    (
        "geometry_msgs/Transform",
        "geometry_msgs/Vector3 translation\ngeometry_msgs/Quaternion rotation\n",
    ),
    (
        "geometry_msgs/TransformStamped",
        "std_msgs/Header header\nstring child_frame_id\ngeometry_msgs/Transform transform\n",
    ),
    (
        "tf2_msgs/TFMessage",
        "geometry_msgs/TransformStamped[] transforms\n",
    ),
    (
        "geometry_msgs/PoseWithCovariance",
        "geometry_msgs/Pose pose\nfloat64[36] covariance\n",
    ),
    (
        "geometry_msgs/Twist",
        "geometry_msgs/Vector3 linear\ngeometry_msgs/Vector3 angular\n",
    ),
    (
        "geometry_msgs/TwistWithCovariance",
        "geometry_msgs/Twist twist\nfloat64[36] covariance\n",
    ),
    (
        "nav_msgs/Odometry",
        "std_msgs/Header header\nstring child_frame_id\ngeometry_msgs/PoseWithCovariance pose\ngeometry_msgs/TwistWithCovariance twist\n",
    ),
    (
        "nav_msgs/MapMetaData",
        "builtin_interfaces/Time map_load_time\nfloat32 resolution\nuint32 width\nuint32 height\ngeometry_msgs/Pose origin\n",
    ),
    (
        "nav_msgs/OccupancyGrid",
        "std_msgs/Header header\nnav_msgs/MapMetaData info\nint8[] data\n",
    ),
    (
        "geometry_msgs/PoseStamped",
        "std_msgs/Header header\ngeometry_msgs/Pose pose\n",
    ),
    (
        "nav_msgs/Path",
        "std_msgs/Header header\ngeometry_msgs/PoseStamped[] poses\n",
    ),
    (
        "sensor_msgs/JointState",
        "std_msgs/Header header\nstring[] name\nfloat64[] position\nfloat64[] velocity\nfloat64[] effort\n",
    ),
    ("std_msgs/String", "string data\n"),
    ("std_msgs/Float64", "float64 data\n"),
];

/// The definition of `package/Type`.
fn definition(ty: &str) -> &'static str {
    DEFINITIONS
        .iter()
        .find(|(n, _)| *n == ty)
        .map_or("", |(_, d)| d)
}

/// The non-primitive types a definition's fields use, in order of first use.
fn field_types(def: &str) -> Vec<&str> {
    def.lines()
        .filter_map(|l| l.split_whitespace().next())
        .map(|t| t.split('[').next().unwrap_or(t))
        .filter(|t| t.contains('/'))
        .collect()
}

/// The `ros2msg` schema of `package/Type`: its definition, then every type it uses (depth
/// first, each once) after a line of 80 `=` and `MSG: package/Type`.
pub fn schema_text(ty: &str) -> String {
    let mut out = definition(ty).to_string();
    let mut seen = vec![ty.to_string()];
    let mut stack: Vec<String> = field_types(definition(ty))
        .into_iter()
        .rev()
        .map(str::to_string)
        .collect();
    while let Some(t) = stack.pop() {
        if seen.contains(&t) {
            continue;
        }
        out.push_str(&"=".repeat(80));
        out.push_str("\nMSG: ");
        out.push_str(&t);
        out.push('\n');
        out.push_str(definition(&t));
        stack.extend(
            field_types(definition(&t))
                .into_iter()
                .rev()
                .map(str::to_string),
        );
        seen.push(t);
    }
    out
}

/// A ROS 2 message this profile writes.
pub trait Ros2Message: Serialize {
    /// `package/Type` (the schema name adds `/msg/`).
    const TYPE: &'static str;

    /// The schema name as rosbag2 writes it: `package/msg/Type`.
    fn schema_name() -> String {
        let (package, name) = Self::TYPE.split_once('/').unwrap_or(("", Self::TYPE));
        format!("{package}/msg/{name}")
    }
}

macro_rules! ros2_message {
    ($($t:ty => $name:literal),* $(,)?) => {
        $(impl Ros2Message for $t {
            const TYPE: &'static str = $name;
        })*
    };
}

ros2_message! {
    TfMessage => "tf2_msgs/TFMessage",
    Odometry => "nav_msgs/Odometry",
    OccupancyGrid => "nav_msgs/OccupancyGrid",
    Path => "nav_msgs/Path",
    PoseStamped => "geometry_msgs/PoseStamped",
    Twist => "geometry_msgs/Twist",
    JointState => "sensor_msgs/JointState",
    StringMsg => "std_msgs/String",
    Float64 => "std_msgs/Float64",
}

/// `message` in CDR, little-endian, after its encapsulation header (`00 01 00 00`); alignment
/// counts from the end of the header, as ROS 2's serializers do.
pub fn to_cdr<M: Serialize>(message: &M) -> Result<Vec<u8>, String> {
    let body = re_cdr::to_vec::<M, re_cdr::LittleEndian>(message).map_err(|e| e.to_string())?;
    let mut out = Vec::with_capacity(body.len() + 4);
    out.extend_from_slice(&[0x00, 0x01, 0x00, 0x00]);
    out.extend_from_slice(&body);
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_used_type_has_a_definition() {
        for (name, def) in DEFINITIONS {
            for t in field_types(def) {
                assert!(!definition(t).is_empty(), "{name} uses {t}, which has none");
            }
        }
    }

    #[test]
    fn schemas_list_each_dependency_once_after_the_main_definition() {
        let s = schema_text("nav_msgs/Odometry");
        assert!(s.starts_with("std_msgs/Header header\nstring child_frame_id\n"));
        for t in [
            "std_msgs/Header",
            "builtin_interfaces/Time",
            "geometry_msgs/PoseWithCovariance",
            "geometry_msgs/Pose",
            "geometry_msgs/Point",
            "geometry_msgs/Quaternion",
            "geometry_msgs/TwistWithCovariance",
            "geometry_msgs/Twist",
            "geometry_msgs/Vector3",
        ] {
            assert_eq!(
                s.matches(&format!("\nMSG: {t}\n")).count(),
                1,
                "{t} in\n{s}"
            );
        }
        assert_eq!(Odometry::schema_name(), "nav_msgs/msg/Odometry");
    }

    #[test]
    fn cdr_is_aligned_after_the_encapsulation_header() {
        // Header { stamp: 1 s 2 ns, frame_id "map" }, then a float64 that aligns to 8.
        #[derive(Serialize)]
        struct T {
            header: Header,
            x: f64,
        }
        let bytes = to_cdr(&T {
            header: Header {
                stamp: Time { sec: 1, nanosec: 2 },
                frame_id: "map".into(),
            },
            x: 1.0,
        })
        .unwrap_or_default();
        let expected: Vec<u8> = [
            &[0u8, 1, 0, 0][..],
            &1i32.to_le_bytes(),
            &2u32.to_le_bytes(),
            &4u32.to_le_bytes(),
            b"map\0",
            // 16 bytes so far after the header: the float64 needs no padding.
            &1.0f64.to_le_bytes(),
        ]
        .concat();
        assert_eq!(bytes, expected);
        // A float64[36] is 36 values without a length.
        let c = to_cdr(&Covariance([0.5; 36])).unwrap_or_default();
        assert_eq!(c.len(), 4 + 36 * 8);
    }
}
