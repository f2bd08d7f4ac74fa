//! Tidy checks that keep the architecture's invariants true (ARCHITECTURE.md): which crate may
//! depend on what, no clocks or global RNGs in algorithm crates, a `//!` line on every module, no
//! stray `todo!`/`unimplemented!`/`dbg!`.

// Test code: a failed unwrap is a failed test, with its message.
#![allow(clippy::unwrap_used)]

use std::path::{Path, PathBuf};

use antnav_e2e::repo_root;

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            if path.file_name().is_some_and(|n| n == "target") {
                continue;
            }
            rust_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

fn crate_sources(krate: &str) -> Vec<(PathBuf, String)> {
    let mut files = Vec::new();
    rust_files(
        &repo_root().join("crates").join(krate).join("src"),
        &mut files,
    );
    files.sort();
    files
        .into_iter()
        .map(|p| {
            let text = std::fs::read_to_string(&p).unwrap();
            (p, text)
        })
        .collect()
}

const CRATES: [&str; 9] = [
    "grid", "plan", "world", "robot", "sim", "track", "scenario", "record", "cli",
];

#[test]
fn heavy_dependencies_stay_in_their_crates() {
    let allowed: [(&str, &[&str]); 6] = [
        ("rapier2d", &["sim"]),
        ("parry2d", &["world", "sim"]),
        ("urdf-rs", &["robot"]),
        ("mcap", &["record"]),
        ("foxglove", &["record"]),
        ("rerun", &["record"]),
    ];
    for krate in CRATES {
        let path = repo_root().join("crates").join(krate).join("Cargo.toml");
        let manifest: toml::Table = std::fs::read_to_string(&path).unwrap().parse().unwrap();
        let deps = dependency_names(&manifest);
        for (dep, owners) in allowed {
            assert!(
                !deps.iter().any(|d| d == dep) || owners.contains(&krate),
                "crates/{krate} depends on {dep}, which only {owners:?} may"
            );
        }
    }
}

/// Every dependency a manifest names, in `[dependencies]`, `[dev-dependencies]`,
/// `[build-dependencies]` and their `[target.*]` forms (so `[dependencies.x]` counts too;
/// feature names do not).
fn dependency_names(manifest: &toml::Table) -> Vec<String> {
    let kinds = ["dependencies", "dev-dependencies", "build-dependencies"];
    let mut tables: Vec<&toml::Table> = kinds
        .iter()
        .filter_map(|k| manifest.get(*k).and_then(toml::Value::as_table))
        .collect();
    if let Some(targets) = manifest.get("target").and_then(toml::Value::as_table) {
        for t in targets.values().filter_map(toml::Value::as_table) {
            tables.extend(
                kinds
                    .iter()
                    .filter_map(|k| t.get(*k).and_then(toml::Value::as_table)),
            );
        }
    }
    tables.iter().flat_map(|t| t.keys().cloned()).collect()
}

#[test]
fn dependency_names_come_from_the_manifest_tables() {
    let manifest: toml::Table = "[dependencies]\na = \"1\"\n[dependencies.b]\nversion = \"1\"\n\
         [dev-dependencies]\nc.workspace = true\n[target.'cfg(unix)'.dependencies]\nd = \"1\"\n\
         [features]\nrerun = [\"a/rerun\"]\n"
        .parse()
        .unwrap();
    let mut names = dependency_names(&manifest);
    names.sort();
    assert_eq!(names, ["a", "b", "c", "d"]);
}

#[test]
fn algorithm_crates_read_no_clock_and_use_no_global_rng() {
    for krate in ["grid", "plan", "world", "robot", "sim", "track"] {
        for (path, text) in crate_sources(krate) {
            for banned in ["Instant::now", "SystemTime", "thread_rng", "rand::rng()"] {
                assert!(!text.contains(banned), "{} uses {banned}", path.display());
            }
        }
    }
}

#[test]
fn every_module_has_a_doc_line_and_no_placeholders() {
    for krate in CRATES {
        for (path, text) in crate_sources(krate) {
            assert!(
                text.trim_start().starts_with("//!"),
                "{} has no `//!` module doc",
                path.display()
            );
            for banned in ["todo!(", "unimplemented!(", "dbg!("] {
                assert!(
                    !text.contains(banned),
                    "{} contains {banned}",
                    path.display()
                );
            }
        }
    }
}
