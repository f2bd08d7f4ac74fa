//! The `ros2` profile read back: the MCAP profile, every channel a `ros2msg` schema with CDR
//! messages, and the messages decoded with structures written here from the ROS 2 `.msg`
//! definitions (independently of the recorder's own), checked against the synthetic run.

// The structures mirror the ROS definitions field by field (CDR has no field names, so every
// field must be there to decode); not every field is checked.
#![allow(dead_code)]

mod common;

use std::collections::BTreeMap;
use std::path::Path;

use antnav_record::{McapProfile, RecordOptions, Recorder, Ros2Recorder, ros2_topics as topics};
use serde::Deserialize;

fn record(path: &Path) {
    let options = RecordOptions {
        mcap_profile: McapProfile::Ros2,
        ..RecordOptions::default()
    };
    let mut rec: Box<dyn Recorder> =
        Box::new(Ros2Recorder::create(path, &options).expect("create"));
    common::feed(rec.as_mut());
    rec.finish().expect("finish");
}

#[derive(Debug, Deserialize)]
struct Time {
    sec: i32,
    nanosec: u32,
}
#[derive(Debug, Deserialize)]
struct Header {
    stamp: Time,
    frame_id: String,
}
#[derive(Debug, Deserialize)]
struct V3 {
    x: f64,
    y: f64,
    z: f64,
}
#[derive(Debug, Deserialize)]
struct Quat {
    x: f64,
    y: f64,
    z: f64,
    w: f64,
}
#[derive(Debug, Deserialize)]
struct Pose {
    position: V3,
    orientation: Quat,
}
#[derive(Debug, Deserialize)]
struct TransformStamped {
    header: Header,
    child_frame_id: String,
    translation: V3,
    rotation: Quat,
}
#[derive(Debug, Deserialize)]
struct TfMessage {
    transforms: Vec<TransformStamped>,
}
#[derive(Debug, Deserialize)]
struct Odometry {
    header: Header,
    child_frame_id: String,
    pose: Pose,
    pose_covariance: [[f64; 6]; 6],
    linear: V3,
    angular: V3,
    twist_covariance: [[f64; 6]; 6],
}
#[derive(Debug, Deserialize)]
struct MapMetaData {
    map_load_time: Time,
    resolution: f32,
    width: u32,
    height: u32,
    origin: Pose,
}
#[derive(Debug, Deserialize)]
struct OccupancyGrid {
    header: Header,
    info: MapMetaData,
    data: Vec<i8>,
}
#[derive(Debug, Deserialize)]
struct PoseStamped {
    header: Header,
    pose: Pose,
}
#[derive(Debug, Deserialize)]
struct PathMsg {
    header: Header,
    poses: Vec<PoseStamped>,
}
#[derive(Debug, Deserialize)]
struct Twist {
    linear: V3,
    angular: V3,
}
#[derive(Debug, Deserialize)]
struct JointState {
    header: Header,
    name: Vec<String>,
    position: Vec<f64>,
    velocity: Vec<f64>,
    effort: Vec<f64>,
}

/// Decodes CDR `data` (encapsulation header `00 01 00 00`, little-endian) as `T`, all of it.
fn decode<T: for<'de> Deserialize<'de>>(data: &[u8]) -> T {
    assert_eq!(&data[..4], &[0, 1, 0, 0], "CDR little-endian encapsulation");
    let (v, used) = re_cdr::from_bytes::<T, re_cdr::LittleEndian>(&data[4..]).expect("decodes");
    assert_eq!(used, data.len() - 4, "every byte read");
    v
}

#[test]
fn a_ros2_recording_holds_ros2_messages_in_cdr() {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("run.mcap");
    record(&path);
    let bytes = std::fs::read(&path).expect("read");
    let mut channels = BTreeMap::new();
    let mut messages: BTreeMap<String, Vec<(u64, Vec<u8>)>> = BTreeMap::new();
    for m in mcap::MessageStream::new(&bytes).expect("stream") {
        let m = m.expect("message");
        let schema = m.channel.schema.as_ref().expect("schema");
        channels.insert(
            m.channel.topic.clone(),
            (
                schema.name.clone(),
                schema.encoding.clone(),
                m.channel.message_encoding.clone(),
                String::from_utf8_lossy(&schema.data).into_owned(),
            ),
        );
        messages
            .entry(m.channel.topic.clone())
            .or_default()
            .push((m.log_time, m.data.into_owned()));
    }
    // The header's profile is ros2.
    let header_profile = {
        let p = b"ros2";
        bytes[..64].windows(p.len()).any(|w| w == p)
    };
    assert!(header_profile, "the MCAP header names the ros2 profile");
    for (topic, (name, schema_encoding, message_encoding, text)) in &channels {
        assert_eq!(schema_encoding, "ros2msg", "{topic}");
        assert_eq!(message_encoding, "cdr", "{topic}");
        assert!(name.contains("/msg/"), "{topic}: {name}");
        assert!(!text.is_empty(), "{topic}");
    }
    let schema = |t: &str| channels[t].0.as_str();
    assert_eq!(schema(topics::TF), "tf2_msgs/msg/TFMessage");
    assert_eq!(schema(topics::ODOM), "nav_msgs/msg/Odometry");
    assert_eq!(schema(topics::MAP), "nav_msgs/msg/OccupancyGrid");
    assert_eq!(schema(topics::PLAN), "nav_msgs/msg/Path");
    assert_eq!(schema(topics::CMD_VEL), "geometry_msgs/msg/Twist");
    assert_eq!(schema(topics::JOINT_STATES), "sensor_msgs/msg/JointState");
    assert!(
        channels[topics::ODOM]
            .3
            .contains("\nMSG: geometry_msgs/PoseWithCovariance\n")
    );

    // The map: REP 105's `map` frame, its size, origin and cells.
    let map: OccupancyGrid = decode(&messages[topics::MAP][0].1);
    assert_eq!(map.header.frame_id, "map");
    assert_eq!((map.info.width, map.info.height), (10, 8));
    assert_eq!(map.info.resolution, 0.5);
    assert_eq!(
        (map.info.origin.position.x, map.info.origin.position.y),
        (-1.0, -2.0)
    );
    assert_eq!(map.data.len(), 80);
    assert_eq!(map.data[2 * 10 + 5], 100);
    assert_eq!(map.data[7 * 10], -1);
    assert_eq!(map.data[0], 0);
    assert_eq!(map.info.map_load_time.sec, 0);
    assert_eq!(map.header.stamp.nanosec, 0);

    // TF: map -> odom (the fixed drift) and odom -> base_link.
    let tf: TfMessage = decode(&messages[topics::TF][10].1);
    let pairs: Vec<(&str, &str)> = tf
        .transforms
        .iter()
        .map(|t| (t.header.frame_id.as_str(), t.child_frame_id.as_str()))
        .collect();
    assert_eq!(pairs, vec![("map", "odom"), ("odom", "base_link")]);
    let (dx, dy, dyaw) = common::ODOM_SHIFT;
    let map_odom = &tf.transforms[0];
    // world_from_odom is the inverse of the shift.
    let yaw = 2.0 * map_odom.rotation.z.atan2(map_odom.rotation.w);
    assert!((yaw + dyaw).abs() < 1e-12, "{yaw}");
    let (c, s) = (dyaw.cos(), dyaw.sin());
    assert!((map_odom.translation.x - (-(c * dx + s * dy))).abs() < 1e-12);
    assert!((map_odom.translation.y - (s * dx - c * dy)).abs() < 1e-12);
    assert_eq!((map_odom.rotation.x, map_odom.rotation.y), (0.0, 0.0));
    assert_eq!(map_odom.translation.z, 0.0);

    // Odometry in odom with the robot's speed; zero covariance.
    let odom: Odometry = decode(&messages[topics::ODOM][25].1);
    assert_eq!(odom.header.frame_id, "odom");
    assert_eq!(odom.child_frame_id, "base_link");
    assert!((odom.linear.x - common::SPEED_MPS).abs() < 1e-12);
    assert_eq!(odom.angular.z, 0.0);
    assert!(odom.pose.orientation.w > 0.99);
    assert!(odom.pose_covariance.iter().flatten().all(|v| *v == 0.0));
    assert!(odom.twist_covariance.iter().flatten().all(|v| *v == 0.0));
    let t = odom.header.stamp.sec as f64 + odom.header.stamp.nanosec as f64 * 1e-9;
    assert!(t > 0.0);

    // Every command, as a Twist.
    assert_eq!(messages[topics::CMD_VEL].len(), common::COMMANDS);
    let cmd: Twist = decode(&messages[topics::CMD_VEL][3].1);
    assert!((cmd.linear.x - common::SPEED_MPS).abs() < 1e-12);
    assert_eq!(
        (cmd.linear.y, cmd.angular.x, cmd.angular.z),
        (0.0, 0.0, 0.0)
    );

    // Wheel joints: TurtleBot3's names, the wheels' speed.
    let joints: JointState = decode(&messages[topics::JOINT_STATES][20].1);
    assert_eq!(joints.name, vec!["wheel_left_joint", "wheel_right_joint"]);
    let w = common::SPEED_MPS / common::WHEEL_RADIUS_M;
    assert!(
        joints.velocity.iter().all(|v| (v - w).abs() < 1e-9),
        "{:?}",
        joints.velocity
    );
    assert!(joints.position[0] > 0.0 && joints.effort.len() == 2);
    assert_eq!(joints.header.frame_id, "base_link");

    // Paths in map, the goal, and the colony's best path per iteration.
    let plan: PathMsg = decode(&messages[topics::PLAN][0].1);
    assert_eq!(plan.header.frame_id, "map");
    assert_eq!(plan.poses.len(), 3);
    assert_eq!(plan.poses[2].pose.position.x, 0.2);
    let goal: PoseStamped = decode(&messages[topics::GOAL_POSE][0].1);
    assert!((goal.pose.position.x - common::SPEED_MPS).abs() < 1e-12);
    assert_eq!(messages[topics::COLONY_BEST_PATH].len(), common::ITERATIONS);
    // The pheromone every 5th iteration, scaled to 0..100.
    assert_eq!(messages[topics::COLONY_PHEROMONE].len(), 2);
    let ph: OccupancyGrid = decode(&messages[topics::COLONY_PHEROMONE][1].1);
    assert_eq!(ph.data.iter().copied().max(), Some(100));
    assert!(ph.data.iter().all(|v| (0..=100).contains(v)));
    let metrics = &messages[topics::METRICS][0].1;
    #[derive(Deserialize)]
    struct Str {
        data: String,
    }
    let m: Str = decode(metrics);
    assert!(m.data.starts_with('{'));
    // Log times never run backwards within a topic.
    for (topic, list) in &messages {
        assert!(list.windows(2).all(|w| w[0].0 <= w[1].0), "{topic}");
    }
}

#[test]
fn the_same_run_gives_the_same_ros2_file() {
    let dir = tempfile::tempdir().expect("tempdir");
    let (a, b) = (dir.path().join("a.mcap"), dir.path().join("b.mcap"));
    record(&a);
    record(&b);
    assert_eq!(std::fs::read(a).expect("a"), std::fs::read(b).expect("b"));
}
