//! Tidy checks that keep the architecture's invariants true (ARCHITECTURE.md): which crate may
//! depend on what (manifests read with `toml`), no clocks in algorithm crates, no global RNG
//! anywhere in the workspace (`thread_rng`, `ThreadRng`, `rand::random`, `rand::rng()`, imported
//! or not), no file IO in `plan` and `sim`, a `//!` line on every module, no stray
//! `todo!`/`unimplemented!`/`dbg!`. Each checker is a function of the text, tested on planted
//! violations, so a rule that cannot fail is itself a failure.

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
fn algorithm_crates_read_no_clock() {
    for krate in ["grid", "plan", "world", "robot", "sim", "track"] {
        for (path, text) in crate_sources(krate) {
            let found = banned_tokens(&text, &["Instant::now", "SystemTime"]);
            assert!(
                found.is_empty(),
                "{} reads a clock: {found:?}",
                path.display()
            );
        }
    }
}

/// Every `.rs` file of the workspace (crates' sources, tests, benches and examples, `tests/`,
/// `xtask/`), except this file, whose test strings hold the banned words.
fn workspace_sources() -> Vec<(PathBuf, String)> {
    let root = repo_root();
    let mut files = Vec::new();
    for dir in ["crates", "tests", "xtask"] {
        rust_files(&root.join(dir), &mut files);
    }
    files.sort();
    let me = root.join("tests").join("tidy.rs");
    files
        .into_iter()
        .filter(|p| *p != me)
        .map(|p| {
            let text = std::fs::read_to_string(&p).unwrap();
            (p, text)
        })
        .collect()
}

/// The code of `text` with `//` comments removed, line by line (1-based line numbers).
fn code_lines(text: &str) -> impl Iterator<Item = (usize, &str)> {
    text.lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.split_once("//").map_or(l, |(code, _)| code)))
}

/// `(line, token)` for every banned token in the code (not the comments) of `text`.
fn banned_tokens(text: &str, banned: &[&str]) -> Vec<(usize, String)> {
    let mut found = Vec::new();
    for (n, code) in code_lines(text) {
        for b in banned {
            if code.contains(b) {
                found.push((n, (*b).to_string()));
            }
        }
    }
    found
}

/// `(line, what)` for every use of a global (unseeded) RNG in `text`: `thread_rng`,
/// `ThreadRng`, `rand::random`, `rand::rng()`, and `use rand::...` statements (over one line
/// or several) that import `rng`, `random` or `thread_rng`, renamed or not.
fn global_rng_uses(text: &str) -> Vec<(usize, String)> {
    let mut found = banned_tokens(
        text,
        &["thread_rng", "ThreadRng", "rand::random", "rand::rng("],
    );
    // `use rand::{...};` statements, joined over their lines.
    let mut statement: Option<(usize, String)> = None;
    for (n, code) in code_lines(text) {
        let trimmed = code.trim_start();
        if statement.is_none()
            && (trimmed.starts_with("use rand::") || trimmed.starts_with("pub use rand::"))
        {
            statement = Some((n, String::new()));
        }
        if let Some((start, body)) = statement.as_mut() {
            body.push_str(code);
            body.push(' ');
            if code.contains(';') {
                let imported = body
                    .split(|c: char| !(c.is_alphanumeric() || c == '_'))
                    .any(|word| matches!(word, "rng" | "random" | "thread_rng"));
                if imported {
                    found.push((*start, format!("imports a global RNG: {}", body.trim())));
                }
                statement = None;
            }
        }
    }
    found
}

#[test]
fn no_global_rng_anywhere_in_the_workspace() {
    let sources = workspace_sources();
    assert!(sources.len() > 50, "only {} files scanned", sources.len());
    for (path, text) in sources {
        let found = global_rng_uses(&text);
        assert!(
            found.is_empty(),
            "{} uses a global RNG: {found:?}",
            path.display()
        );
    }
}

#[test]
fn the_global_rng_check_finds_planted_uses() {
    let clean = "use rand::{Rng, SeedableRng};\nuse rand::rngs::ChaCha8Rng;\n\
                 // thread_rng is banned\nlet x: f64 = rng.random();\nlet r = my_rng();\n";
    assert_eq!(global_rng_uses(clean), []);
    for planted in [
        "let mut r = rand::thread_rng();",
        "let mut r = thread_rng();",
        "let x: f64 = rand::random();",
        "let v = rand::random::<u8>();",
        "let mut r = rand::rng();",
        "use rand::rng;",
        "use rand::random;",
        "use rand::{Rng, rng};",
        "use rand::{\n    Rng,\n    rng as global,\n};",
        "pub use rand::thread_rng;",
        "fn f(r: &mut rand::rngs::ThreadRng) {}",
    ] {
        assert!(!global_rng_uses(planted).is_empty(), "missed: {planted}");
    }
    // The line of a multi-line import is its first.
    assert_eq!(
        global_rng_uses("fn a() {}\nuse rand::{\n    rng,\n};")[0].0,
        2
    );
}

/// The file-IO tokens no `plan` or `sim` source may hold (ARCHITECTURE.md: no file IO).
const FILE_IO: [&str; 10] = [
    "std::fs",
    "fs::",
    "File::",
    "OpenOptions",
    "read_to_string",
    "read_dir",
    "BufReader",
    "BufWriter",
    "use std::io::Read",
    "use std::io::Write",
];

#[test]
fn plan_and_sim_do_no_file_io() {
    for krate in ["plan", "sim"] {
        let sources = crate_sources(krate);
        assert!(!sources.is_empty(), "no sources in crates/{krate}/src");
        for (path, text) in sources {
            let found = banned_tokens(&text, &FILE_IO);
            assert!(
                found.is_empty(),
                "{} does file IO: {found:?}",
                path.display()
            );
        }
    }
}

#[test]
fn the_file_io_check_finds_planted_uses() {
    let clean = "//! Reads no files (std::fs is banned).\nlet s = format!(\"{x}\");\n\
                 let buf: Vec<u8> = Vec::new();\n";
    assert_eq!(banned_tokens(clean, &FILE_IO), []);
    for planted in [
        "let t = std::fs::read_to_string(p)?;",
        "use std::fs;",
        "use std::fs::File;\nlet f = File::open(p)?;",
        "let f = OpenOptions::new().write(true).open(p)?;",
        "let t = fs::read(p)?;",
        "for e in std::fs::read_dir(d)? {}",
        "let r = BufReader::new(f);",
        "use std::io::Write;",
    ] {
        assert!(
            !banned_tokens(planted, &FILE_IO).is_empty(),
            "missed: {planted}"
        );
    }
    assert_eq!(
        banned_tokens("a\nb\nlet f = File::create(p);", &FILE_IO),
        [(3, "File::".to_string())]
    );
}

#[test]
fn the_clock_check_finds_planted_uses() {
    let banned = ["Instant::now", "SystemTime"];
    assert_eq!(banned_tokens("// Instant::now is banned\n", &banned), []);
    assert_eq!(
        banned_tokens("let t = std::time::Instant::now();", &banned).len(),
        1
    );
    assert_eq!(
        banned_tokens("let t = SystemTime::now();", &banned).len(),
        1
    );
}

#[test]
fn dependency_rules_catch_every_manifest_form() {
    // The `[dependencies.x]` and `[target.*.dependencies]` forms name the dependency too.
    for manifest in [
        "[dependencies.rapier2d]\nversion = \"0.36\"\n",
        "[dependencies]\nrapier2d = { workspace = true }\n",
        "[dev-dependencies]\nrapier2d.workspace = true\n",
        "[target.'cfg(unix)'.dependencies.rapier2d]\nversion = \"0.36\"\n",
    ] {
        let table: toml::Table = manifest.parse().unwrap();
        assert_eq!(dependency_names(&table), ["rapier2d"], "{manifest}");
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
