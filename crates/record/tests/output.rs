//! Output files: bad paths fail at creation with a typed error and leave nothing behind; the
//! temporary name is renamed on finish and removed when a recorder is dropped unfinished or
//! fails.

mod common;

use std::path::Path;

use antnav_record::{
    ColonyIteration, Fanout, RecordError, RecordOptions, Recorder, mcap_recorder, noop_recorder,
};

fn entries(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .expect("read dir")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

type Create = fn(&Path, &RecordOptions) -> Result<Box<dyn Recorder>, RecordError>;

fn creators() -> Vec<(&'static str, Create)> {
    vec![
        ("mcap", mcap_recorder as Create),
        #[cfg(feature = "rerun")]
        ("rerun", antnav_record::rerun_recorder as Create),
    ]
}

#[test]
fn an_existing_directory_fails_at_creation() {
    let dir = tempfile::tempdir().expect("tempdir");
    let target = dir.path().join("out.mcap");
    std::fs::create_dir(&target).expect("mkdir");
    for (name, create) in creators() {
        let err = create(&target, &RecordOptions::default())
            .err()
            .expect(name);
        assert!(
            matches!(err, RecordError::OutputIsDirectory { .. }),
            "{name}: {err}"
        );
        assert!(err.to_string().contains("out.mcap"), "{name}: {err}");
    }
    assert_eq!(entries(dir.path()), vec!["out.mcap"]);
}

#[test]
fn a_missing_or_non_directory_parent_fails_at_creation() {
    let dir = tempfile::tempdir().expect("tempdir");
    let file = dir.path().join("plain.txt");
    std::fs::write(&file, b"x").expect("write");
    for (name, create) in creators() {
        let missing = dir.path().join("no/such/dir/out.rec");
        let err = create(&missing, &RecordOptions::default())
            .err()
            .expect(name);
        assert!(
            matches!(err, RecordError::MissingDirectory { .. }),
            "{name}: {err}"
        );
        let under_file = file.join("out.rec");
        let err = create(&under_file, &RecordOptions::default())
            .err()
            .expect(name);
        assert!(
            matches!(err, RecordError::MissingDirectory { .. }),
            "{name}: {err}"
        );
    }
    assert_eq!(entries(dir.path()), vec!["plain.txt"]);
}

#[test]
fn an_unwritable_directory_fails_at_creation() {
    use std::os::unix::fs::PermissionsExt;
    let dir = tempfile::tempdir().expect("tempdir");
    let ro = dir.path().join("ro");
    std::fs::create_dir(&ro).expect("mkdir");
    std::fs::set_permissions(&ro, std::fs::Permissions::from_mode(0o555)).expect("chmod");
    // The superuser writes into read-only directories; then there is nothing to test here.
    let probe = ro.join("probe");
    if std::fs::write(&probe, b"x").is_ok() {
        let _ = std::fs::remove_file(&probe);
        eprintln!("note: running with permission to write into a 0555 directory; skipped");
        return;
    }
    for (name, create) in creators() {
        let err = create(&ro.join("out.rec"), &RecordOptions::default())
            .err()
            .expect(name);
        assert!(matches!(err, RecordError::Io { .. }), "{name}: {err}");
    }
    assert!(entries(&ro).is_empty());
}

#[cfg(target_os = "linux")]
#[test]
fn a_path_the_kernel_refuses_fails_at_creation() {
    // /proc accepts no new files, not even from the superuser.
    for (name, create) in creators() {
        let err = create(
            Path::new("/proc/antnav-record-test.rec"),
            &RecordOptions::default(),
        )
        .err()
        .expect(name);
        assert!(matches!(err, RecordError::Io { .. }), "{name}: {err}");
        assert!(
            err.to_string().contains("antnav-record-test.rec"),
            "{name}: {err}"
        );
    }
}

#[test]
fn bad_options_name_the_option() {
    let dir = tempfile::tempdir().expect("tempdir");
    let bad = RecordOptions {
        robot_rate_hz: 0.0,
        ..RecordOptions::default()
    };
    let err = mcap_recorder(&dir.path().join("a.mcap"), &bad)
        .err()
        .expect("error");
    assert!(err.to_string().contains("robot_rate_hz"), "{err}");
    let bad = RecordOptions {
        zstd_level: 0,
        ..RecordOptions::default()
    };
    let err = mcap_recorder(&dir.path().join("a.mcap"), &bad)
        .err()
        .expect("error");
    assert!(err.to_string().contains("zstd_level"), "{err}");
    assert!(entries(dir.path()).is_empty());
}

#[test]
fn the_file_appears_under_its_final_name_only_when_finished() {
    for (name, create) in creators() {
        let dir = tempfile::tempdir().expect("tempdir");
        let path = dir.path().join("run.rec");
        let mut rec = create(&path, &RecordOptions::default()).expect(name);
        common::feed(rec.as_mut());
        // While recording, only the temporary file exists.
        assert_eq!(entries(dir.path()), vec![".run.rec.partial"], "{name}");
        rec.finish().expect(name);
        assert_eq!(entries(dir.path()), vec!["run.rec"], "{name}");
        assert!(
            std::fs::metadata(&path).expect("final file").len() > 0,
            "{name}"
        );
    }
}

#[test]
fn an_unfinished_recorder_leaves_nothing_behind() {
    for (name, create) in creators() {
        let dir = tempfile::tempdir().expect("tempdir");
        let mut rec = create(&dir.path().join("run.rec"), &RecordOptions::default()).expect(name);
        common::feed(rec.as_mut());
        drop(rec);
        assert!(
            entries(dir.path()).is_empty(),
            "{name}: {:?}",
            entries(dir.path())
        );
    }
}

#[test]
fn an_existing_file_is_kept_until_the_new_one_is_complete() {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("run.mcap");
    std::fs::write(&path, b"old").expect("write");
    let mut rec = mcap_recorder(&path, &RecordOptions::default()).expect("create");
    common::feed(rec.as_mut());
    assert_eq!(std::fs::read(&path).expect("old file"), b"old");
    rec.finish().expect("finish");
    assert!(
        std::fs::read(&path)
            .expect("new file")
            .starts_with(b"\x89MCAP0\r\n")
    );
}

#[test]
fn a_wrong_sized_pheromone_field_is_an_error_and_poisons_the_recorder() {
    for (name, create) in creators() {
        let dir = tempfile::tempdir().expect("tempdir");
        let mut rec = create(&dir.path().join("run.rec"), &RecordOptions::default()).expect(name);
        rec.map(antnav_record::MapLayer::Raw, &common::map())
            .expect(name);
        let short = vec![1.0; 7];
        let err = rec
            .colony_iteration(&ColonyIteration {
                iteration: 0,
                pheromone_per_cell: Some(&short),
                ..ColonyIteration::default()
            })
            .expect_err(name);
        assert!(
            matches!(
                err,
                RecordError::InvalidInput {
                    parameter: "ColonyIteration::pheromone_per_cell",
                    ..
                }
            ),
            "{name}: {err}"
        );
        assert!(
            err.to_string().contains("7 values for a 10 x 8 map"),
            "{name}: {err}"
        );
        let later = rec.cmd_vel(0.0, 0.1, 0.0).expect_err(name);
        assert!(
            matches!(later, RecordError::Poisoned { .. }),
            "{name}: {later}"
        );
        assert!(rec.finish().is_err(), "{name}");
        assert!(
            entries(dir.path()).is_empty(),
            "{name}: {:?}",
            entries(dir.path())
        );
    }
}

#[test]
fn fanout_feeds_every_recorder_and_each_keeps_its_own_pheromone_rate() {
    let dir = tempfile::tempdir().expect("tempdir");
    let every_5 = RecordOptions::default();
    let every_2 = RecordOptions {
        pheromone_every: 2,
        ..RecordOptions::default()
    };
    let mut fan: Box<dyn Recorder> = Box::new(Fanout(vec![
        mcap_recorder(&dir.path().join("a.mcap"), &every_5).expect("a"),
        mcap_recorder(&dir.path().join("b.mcap"), &every_2).expect("b"),
        noop_recorder(),
    ]));
    // Any recorder wanting it decides: 0, 2, 4, 5, 6, 8 of 0..10.
    let wanted: Vec<usize> = (0..10).filter(|&k| fan.wants_pheromone(k)).collect();
    assert_eq!(wanted, vec![0, 2, 4, 5, 6, 8]);
    common::feed(fan.as_mut());
    fan.finish().expect("finish");
    let count = |file: &str| {
        let bytes = std::fs::read(dir.path().join(file)).expect("file");
        mcap::MessageStream::new(&bytes)
            .expect("stream")
            .filter(|m| m.as_ref().expect("message").channel.topic == "/colony/pheromone")
            .count()
    };
    assert_eq!(count("a.mcap"), 2); // 0, 5
    assert_eq!(count("b.mcap"), 5); // 0, 2, 4, 6, 8
}

#[test]
fn the_noop_recorder_wants_nothing_and_accepts_everything() {
    let mut rec = noop_recorder();
    assert!(!(0..100).any(|k| rec.wants_pheromone(k)));
    common::feed(rec.as_mut());
    rec.finish().expect("finish");
}
