//! Reads the synthetic run's MCAP file back with the `mcap` crate: every channel's count, schema
//! and time order, the decoded content of the well-known messages, metadata and attachments,
//! and byte-identical output for the same input.

mod common;

use std::collections::BTreeMap;
use std::path::Path;

use antnav_record::{McapRecorder, RecordOptions, Recorder, topics};
use foxglove::Decode;
use foxglove::messages::{FrameTransforms, Grid, Odometry, PosesInFrame, SceneUpdate};

fn record(path: &Path, options: &RecordOptions) {
    let mut rec: Box<dyn Recorder> = Box::new(McapRecorder::create(path, options).expect("create"));
    common::feed(rec.as_mut());
    rec.finish().expect("finish");
}

struct Read {
    /// topic -> (schema name, schema encoding, message encoding)
    channels: BTreeMap<String, (String, String, String)>,
    /// topic -> messages (log time, data) in file order
    messages: BTreeMap<String, Vec<(u64, Vec<u8>)>>,
    /// all log times in file order
    log_times: Vec<u64>,
    summary: mcap::Summary,
    bytes: Vec<u8>,
}

fn read(path: &Path) -> Read {
    let bytes = std::fs::read(path).expect("read file");
    let mut channels = BTreeMap::new();
    let mut messages: BTreeMap<String, Vec<(u64, Vec<u8>)>> = BTreeMap::new();
    let mut log_times = Vec::new();
    for m in mcap::MessageStream::new(&bytes).expect("stream") {
        let m = m.expect("message");
        let schema = m
            .channel
            .schema
            .as_ref()
            .expect("every channel has a schema");
        channels.insert(
            m.channel.topic.clone(),
            (
                schema.name.clone(),
                schema.encoding.clone(),
                m.channel.message_encoding.clone(),
            ),
        );
        log_times.push(m.log_time);
        messages
            .entry(m.channel.topic.clone())
            .or_default()
            .push((m.log_time, m.data.into_owned()));
    }
    let summary = mcap::Summary::read(&bytes)
        .expect("summary")
        .expect("file has a summary");
    Read {
        channels,
        messages,
        log_times,
        summary,
        bytes,
    }
}

fn options() -> RecordOptions {
    RecordOptions {
        pheromone_every: 5,
        robot_rate_hz: 50.0,
        ..RecordOptions::default()
    }
}

const MS: u64 = 1_000_000;
const S: u64 = 1_000_000_000;

#[test]
fn every_channel_has_its_count_schema_and_time_order() {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("run.mcap");
    record(&path, &options());
    let r = read(&path);

    // Counts worked out from the synthetic run (tests/common): 201 physics steps over 1 s kept
    // at 50 Hz -> t = 0, 0.02, ..., 1.0 = 51 samples; the contact (steps 100..=110) gives
    // messages at its start (step 100, also a kept step), at kept steps 104 and 108 and at its
    // end (step 111, empty); pheromone every 5th of 10 iterations -> 0 and 5; the scene has the
    // robot, start, goal and three path strips.
    let expected: BTreeMap<&str, (usize, &str)> = [
        (topics::MAP, (1, "foxglove.Grid")),
        (topics::MAP_INFLATED, (1, "foxglove.Grid")),
        (topics::SCENE, (6, "foxglove.SceneUpdate")),
        (topics::COLONY_STATS, (10, "colonystats.ColonyStats")),
        (topics::COLONY_BEST_PATH, (10, "foxglove.PosesInFrame")),
        (topics::COLONY_PHEROMONE, (2, "foxglove.Grid")),
        (topics::PLAN_PATH, (1, "foxglove.PosesInFrame")),
        (topics::PLAN_SMOOTHED, (1, "foxglove.PosesInFrame")),
        (topics::EXECUTED_PATH, (1, "foxglove.PosesInFrame")),
        (topics::CMD_VEL, (20, "cmdvel.CmdVel")),
        (topics::TF, (51, "foxglove.FrameTransforms")),
        (topics::ODOM, (51, "foxglove.Odometry")),
        (topics::WHEEL_LEFT, (51, "wheelstate.WheelState")),
        (topics::WHEEL_RIGHT, (51, "wheelstate.WheelState")),
        (topics::POWER, (51, "robotpower.RobotPower")),
        (topics::CONTACTS, (4, "contacts.Contacts")),
        (topics::METRICS, (1, "runmetrics.RunMetrics")),
    ]
    .into_iter()
    .collect();
    let got_topics: Vec<&str> = r.channels.keys().map(String::as_str).collect();
    let want_topics: Vec<&str> = expected.keys().copied().collect();
    assert_eq!(got_topics, want_topics);
    for (topic, (count, schema)) in &expected {
        let (schema_name, schema_encoding, message_encoding) = &r.channels[*topic];
        assert_eq!(schema_name, schema, "{topic}");
        assert_eq!(schema_encoding, "protobuf", "{topic}");
        assert_eq!(message_encoding, "protobuf", "{topic}");
        let msgs = &r.messages[*topic];
        assert_eq!(msgs.len(), *count, "{topic}");
        assert!(
            msgs.windows(2).all(|w| w[0].0 <= w[1].0),
            "{topic} out of time order"
        );
    }
    // The whole file is in time order too: static at 0, iterations at k ms, driving after.
    assert!(r.log_times.windows(2).all(|w| w[0] <= w[1]));

    // Time bases: iteration k at k ms; driving offset by the 10 ms planning phase.
    let stats_times: Vec<u64> = r.messages[topics::COLONY_STATS]
        .iter()
        .map(|m| m.0)
        .collect();
    assert_eq!(stats_times, (0..10).map(|k| k * MS).collect::<Vec<_>>());
    assert_eq!(r.messages[topics::PLAN_PATH][0].0, 10 * MS);
    assert_eq!(r.messages[topics::TF][0].0, 10 * MS);
    assert_eq!(r.messages[topics::TF][50].0, 10 * MS + S);
    assert_eq!(r.messages[topics::TF][1].0, 10 * MS + 20 * MS);
    let contact_times: Vec<u64> = r.messages[topics::CONTACTS].iter().map(|m| m.0).collect();
    assert_eq!(
        contact_times,
        vec![
            10 * MS + 500 * MS,
            10 * MS + 520 * MS,
            10 * MS + 540 * MS,
            10 * MS + 555 * MS
        ]
    );
    assert_eq!(r.messages[topics::MAP][0].0, 0);

    // Summary, statistics and index, so readers can seek.
    let stats = r.summary.stats.as_ref().expect("statistics");
    let total: usize = expected.values().map(|(c, _)| c).sum();
    assert_eq!(stats.message_count, total as u64);
    assert_eq!(stats.message_start_time, 0);
    assert_eq!(stats.message_end_time, 10 * MS + S);
    assert_eq!(stats.attachment_count, 2);
    assert!(!r.summary.chunk_indexes.is_empty());
    assert!(
        r.summary
            .chunk_indexes
            .iter()
            .all(|c| c.compression == "zstd")
    );
    assert_eq!(r.summary.channels.len(), expected.len());
}

#[test]
fn well_known_messages_decode_to_the_input() {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("run.mcap");
    record(&path, &options());
    let r = read(&path);

    let map = Grid::decode(&r.messages[topics::MAP][0].1[..]).expect("grid");
    assert_eq!(map.frame_id, "map");
    assert_eq!(map.column_count, 10);
    assert_eq!((map.row_stride, map.cell_stride), (10, 1));
    assert_eq!(map.data.len(), 80);
    let origin = map.pose.and_then(|p| p.position).expect("origin");
    assert_eq!((origin.x, origin.y), (-1.0, -2.0));
    assert_eq!(map.cell_size.map(|c| (c.x, c.y)), Some((0.5, 0.5)));
    // Occupied column x = 5 in rows 2..6 (row 0 at the bottom), unknown (0, 7) as int8 -1.
    assert_eq!(map.data[2 * 10 + 5], 100);
    assert_eq!(map.data[5 * 10 + 5], 100);
    assert_eq!(map.data[6 * 10 + 5], 0);
    assert_eq!(map.data[70] as i8, -1);
    assert_eq!(map.data.iter().filter(|&&v| v == 100).count(), 4);

    // Pheromone at iteration 5: value (i + 5) * 0.01 at cell i, as little-endian f32.
    let ph = Grid::decode(&r.messages[topics::COLONY_PHEROMONE][1].1[..]).expect("pheromone");
    assert_eq!((ph.row_stride, ph.cell_stride), (40, 4));
    let cell =
        |i: usize| f32::from_le_bytes(ph.data[4 * i..4 * i + 4].try_into().expect("4 bytes"));
    assert_eq!(cell(17), (22.0 * 0.01) as f32);
    assert_eq!(cell(0), (5.0 * 0.01) as f32);

    // /tf at t = 1 s. odom_from_robot = S * world_from_robot with S = (0.1, 0.05; 0.1 rad), so
    // world_from_odom = S^-1: rotation -0.1 rad, translation -R(-0.1) (0.1, 0.05).
    let tf = FrameTransforms::decode(&r.messages[topics::TF][50].1[..]).expect("tf");
    let names: Vec<(&str, &str)> = tf
        .transforms
        .iter()
        .map(|t| (t.parent_frame_id.as_str(), t.child_frame_id.as_str()))
        .collect();
    assert_eq!(
        names,
        vec![
            ("map", "odom"),
            ("odom", "base_link"),
            ("base_link", "wheel_left_link"),
            ("base_link", "wheel_right_link")
        ]
    );
    let (c, s) = (0.1f64.cos(), 0.1f64.sin());
    let t0 = tf.transforms[0].translation.expect("translation");
    assert!((t0.x - -(c * 0.1 + s * 0.05)).abs() < 1e-12);
    assert!((t0.y - -(-s * 0.1 + c * 0.05)).abs() < 1e-12);
    let q0 = tf.transforms[0].rotation.expect("rotation");
    assert!((q0.z - (-0.05f64).sin()).abs() < 1e-12 && (q0.w - 0.05f64.cos()).abs() < 1e-12);
    // odom -> base_link = S * (0.2, 0): (0.1 + 0.2 cos 0.1, 0.05 + 0.2 sin 0.1), yaw 0.1.
    let t1 = tf.transforms[1].translation.expect("translation");
    assert!((t1.x - (0.1 + 0.2 * c)).abs() < 1e-12 && (t1.y - (0.05 + 0.2 * s)).abs() < 1e-12);
    // Left wheel: at y = +separation / 2, axle height = radius; turned by (0.2 / 0.033) rad/s * 1 s.
    let wl = &tf.transforms[2];
    let wt = wl.translation.expect("translation");
    assert_eq!((wt.x, wt.y, wt.z), (0.0, 0.08, 0.033));
    let angle = 0.2 / 0.033;
    let wq = wl.rotation.expect("rotation");
    assert!(
        (wq.y - (angle / 2.0f64).sin()).abs() < 1e-9
            && (wq.w - (angle / 2.0f64).cos()).abs() < 1e-9
    );

    let odom = Odometry::decode(&r.messages[topics::ODOM][50].1[..]).expect("odom");
    assert_eq!(
        (odom.frame_id.as_str(), odom.body_frame_id.as_str()),
        ("odom", "base_link")
    );
    assert_eq!(odom.linear_velocity.map(|v| v.x), Some(0.2));

    let executed = PosesInFrame::decode(&r.messages[topics::EXECUTED_PATH][0].1[..]).expect("path");
    assert_eq!(executed.poses.len(), 201);
    let last = executed.poses[200].position.expect("position");
    assert!((last.x - 0.2).abs() < 1e-12);

    let ids: Vec<String> = r.messages[topics::SCENE]
        .iter()
        .flat_map(|m| SceneUpdate::decode(&m.1[..]).expect("scene").entities)
        .map(|e| format!("{}@{}", e.id, e.frame_id))
        .collect();
    assert_eq!(
        ids,
        vec![
            "robot@base_link",
            "start@map",
            "goal@map",
            "path/planned@map",
            "path/smoothed@map",
            "path/executed@map"
        ]
    );
}

/// `/cmd_vel` decoded with a message written here from the field order of `schemas::CmdVel`
/// (the derive numbers fields 1, 2, 3, ... in order), and its schema's descriptor checked.
#[test]
fn own_messages_decode_through_their_descriptor() {
    use prost::Message as _;

    #[derive(Clone, PartialEq, prost::Message)]
    struct CmdVelWire {
        #[prost(message, optional, tag = "1")]
        timestamp: Option<prost_types::Timestamp>,
        #[prost(double, tag = "2")]
        time_s: f64,
        #[prost(double, tag = "3")]
        linear_mps: f64,
        #[prost(double, tag = "4")]
        angular_radps: f64,
    }

    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("run.mcap");
    record(&path, &options());
    let r = read(&path);
    let third = CmdVelWire::decode(&r.messages[topics::CMD_VEL][2].1[..]).expect("cmd_vel");
    // The third command is at t = 0.10 s, stamped 10 ms + 100 ms.
    assert_eq!(third.time_s, 0.1);
    assert_eq!(third.linear_mps, 0.2);
    assert_eq!(
        third.timestamp.map(|t| (t.seconds, t.nanos)),
        Some((0, 110_000_000))
    );

    let schema = r
        .summary
        .schemas
        .values()
        .find(|s| s.name == "cmdvel.CmdVel")
        .expect("schema");
    let fds = prost_types::FileDescriptorSet::decode(&schema.data[..]).expect("descriptor set");
    let message = fds
        .file
        .iter()
        .flat_map(|f| f.message_type.iter())
        .find(|m| m.name() == "CmdVel")
        .expect("CmdVel in its descriptor");
    let fields: Vec<(&str, i32)> = message
        .field
        .iter()
        .map(|f| (f.name(), f.number()))
        .collect();
    assert_eq!(
        fields,
        vec![
            ("timestamp", 1),
            ("time_s", 2),
            ("linear_mps", 3),
            ("angular_radps", 4)
        ]
    );
}

#[test]
fn metadata_and_attachments_are_recorded() {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("run.mcap");
    record(&path, &options());
    let r = read(&path);
    let mut meta = BTreeMap::new();
    for index in &r.summary.metadata_indexes {
        let m = mcap::read::metadata(&r.bytes, index).expect("metadata");
        meta.insert(m.name.clone(), m.metadata);
    }
    let antnav = &meta["antnav"];
    assert_eq!(antnav["seed"], "42");
    assert_eq!(antnav["antnav_version"], "0.1.0");
    assert!(antnav["command_line"].contains("--record out.mcap"));
    let time = &meta["antnav.time"];
    assert_eq!(time["drive_offset_ns"], "10000000");
    assert_eq!(time["iteration_step_ns"], "1000000");
    let mut names = Vec::new();
    for index in &r.summary.attachment_indexes {
        let a = mcap::read::attachment(&r.bytes, index).expect("attachment");
        names.push((a.name.clone(), a.media_type.clone(), a.data.len()));
    }
    assert_eq!(
        names,
        vec![
            (
                "office_10x8.toml".to_string(),
                "application/toml".to_string(),
                24
            ),
            (
                "turtlebot3_burger.urdf".to_string(),
                "application/xml".to_string(),
                22
            )
        ]
    );
}

#[test]
fn the_same_input_gives_byte_identical_files() {
    let dir = tempfile::tempdir().expect("tempdir");
    let a = dir.path().join("a.mcap");
    let b = dir.path().join("b.mcap");
    record(&a, &options());
    record(&b, &options());
    let (a, b) = (std::fs::read(a).expect("a"), std::fs::read(b).expect("b"));
    assert!(a.len() > 1000);
    assert!(a == b, "two recordings of the same run differ");
}

#[test]
fn pheromone_every_and_robot_rate_change_the_counts() {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("run.mcap");
    let opts = RecordOptions {
        pheromone_every: 3,
        robot_rate_hz: 10.0,
        pheromone_encoding: antnav_record::PheromoneEncoding::Normalized8,
        ..RecordOptions::default()
    };
    record(&path, &opts);
    let r = read(&path);
    // Iterations 0, 3, 6, 9 of 0..10; 10 Hz over [0, 1] s -> t = 0, 0.1, ..., 1.0 = 11.
    assert_eq!(r.messages[topics::COLONY_PHEROMONE].len(), 4);
    assert_eq!(r.messages[topics::TF].len(), 11);
    assert_eq!(r.messages[topics::WHEEL_LEFT].len(), 11);
    // Normalized8: iteration 9's field is (i + 9) * 0.01, max at i = 79: cell 0 -> 9/88 * 255.
    let ph = Grid::decode(&r.messages[topics::COLONY_PHEROMONE][3].1[..]).expect("pheromone");
    assert_eq!(ph.cell_stride, 1);
    assert_eq!(ph.data[79], 255);
    assert_eq!(ph.data[0], (9.0f64 / 88.0 * 255.0).round() as u8);
}
