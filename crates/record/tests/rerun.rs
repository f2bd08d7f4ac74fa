//! Reads the synthetic run's `.rrd` back with Rerun's own decoder: rows per entity, which
//! timeline each entity is on, static entities, and the blueprint store beside the recording.

#![cfg(feature = "rerun")]

mod common;

use std::collections::BTreeMap;

use antnav_record::{RecordOptions, Recorder, rerun_recorder};
use rerun::external::re_log_encoding::DecoderApp;
use rerun::log::{Chunk, LogMsg};

#[derive(Default, Debug)]
struct Entity {
    rows: usize,
    is_static: bool,
    timelines: Vec<String>,
}

#[test]
fn entities_timelines_and_blueprint_read_back() {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("run.rrd");
    let mut rec: Box<dyn Recorder> =
        rerun_recorder(&path, &RecordOptions::default()).expect("create");
    common::feed(rec.as_mut());
    rec.finish().expect("finish");

    let file = std::fs::File::open(&path).expect("open");
    let mut entities: BTreeMap<String, Entity> = BTreeMap::new();
    let mut blueprint_chunks = 0;
    for msg in DecoderApp::decode_lazy(std::io::BufReader::new(file)) {
        let msg = msg.expect("decodes");
        if let LogMsg::ArrowMsg(store, arrow) = msg {
            let chunk = Chunk::from_arrow_msg(&arrow).expect("chunk");
            if store.is_blueprint() {
                blueprint_chunks += 1;
                continue;
            }
            let e = entities.entry(chunk.entity_path().to_string()).or_default();
            e.rows += chunk.num_rows();
            e.is_static |= chunk.is_static();
            for t in chunk.timelines().keys() {
                let name = t.to_string();
                if !e.timelines.contains(&name) {
                    e.timelines.push(name);
                }
            }
        }
    }
    assert!(blueprint_chunks > 0, "no blueprint in the file");
    let get = |name: &str| {
        entities
            .get(name)
            .unwrap_or_else(|| panic!("{name} missing: {:?}", entities.keys()))
    };

    // 201 physics steps over 1 s kept at 50 Hz: 51 rows on sim_time only.
    for name in [
        "/world/robot",
        "/plots/speed_mps",
        "/plots/wheel_power_w/left",
        "/plots/energy_j",
    ] {
        let e = get(name);
        assert_eq!(e.rows, 51, "{name}");
        assert_eq!(e.timelines, vec!["sim_time".to_string()], "{name}");
    }
    // 20 commands at 20 Hz.
    assert_eq!(get("/plots/cmd/linear_mps").rows, 20);
    // Contact: start (step 100), kept steps 104 and 108, end (step 111).
    assert_eq!(get("/world/contacts").rows, 4);
    // Colony: 10 iterations on the iteration timeline only; mean length absent at k = 3.
    for (name, rows) in [
        ("/colony/best_length_m", 10),
        ("/colony/mean_length_m", 9),
        ("/world/colony/best_path", 10),
        ("/world/colony/pheromone", 2),
    ] {
        let e = get(name);
        assert_eq!(e.rows, rows, "{name}");
        assert_eq!(e.timelines, vec!["iteration".to_string()], "{name}");
    }
    // Static: the maps, start, goal, the robot's footprint, the run's description.
    for name in [
        "/world/map",
        "/world/map_inflated",
        "/world/start",
        "/world/goal",
        "/world/robot/footprint",
        "/run/meta",
    ] {
        assert!(get(name).is_static, "{name} is not static");
    }
    // Paths on sim_time.
    for name in [
        "/world/plan/planned",
        "/world/plan/smoothed",
        "/world/executed",
        "/run/metrics",
    ] {
        let e = get(name);
        assert_eq!(e.rows, 1, "{name}");
        assert_eq!(e.timelines, vec!["sim_time".to_string()], "{name}");
    }
    // No wall-clock timeline anywhere.
    assert!(
        entities
            .values()
            .all(|e| !e.timelines.iter().any(|t| t == "log_time"))
    );
}
