//! Tidy checks that keep the architecture's invariants true (ARCHITECTURE.md): the crate graph
//! ARCHITECTURE.md states, with every arrow pointing down, and which crate may depend on the
//! heavy libraries (both read from `cargo metadata`, so every workspace crate is checked and a
//! renamed dependency counts as the package it renames), no clocks in algorithm crates, no
//! global RNG anywhere in the workspace (`thread_rng`, `ThreadRng`, `rand::random`,
//! `rand::rng()`, imported or not), no file IO in the algorithm crates, a `//!` line on every
//! module, no stray `todo!`/`unimplemented!`/`dbg!`. Each checker is a function of the text, tested on planted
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

/// Every package of the workspace at `metadata`: its name, its folder and every dependency it
/// declares (of any kind and target, registry crates included) by package name.
fn packages_of(metadata: &serde_json::Value) -> Vec<(String, PathBuf, Vec<String>)> {
    metadata["packages"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| {
            let manifest = PathBuf::from(p["manifest_path"].as_str().unwrap());
            let deps = p["dependencies"]
                .as_array()
                .unwrap()
                .iter()
                .filter_map(|d| d["name"].as_str().map(String::from))
                .collect();
            (
                p["name"].as_str().unwrap().to_string(),
                manifest.parent().unwrap().to_path_buf(),
                deps,
            )
        })
        .collect()
}

/// The workspace's packages ([`packages_of`] of `cargo metadata`, asked once per test process),
/// so a crate added later and a dependency renamed in its manifest are covered.
fn packages() -> Vec<(String, PathBuf, Vec<String>)> {
    packages_of(repo_metadata())
}

/// `cargo metadata` of the repository, asked once per test process.
fn repo_metadata() -> &'static serde_json::Value {
    static METADATA: std::sync::OnceLock<serde_json::Value> = std::sync::OnceLock::new();
    METADATA.get_or_init(|| cargo_metadata(&repo_root()))
}

/// The crates whose invariants say they read no clock and do no file IO (ARCHITECTURE.md):
/// every library below `antnav-scenario` except `antnav-grid` (its `io` readers),
/// `antnav-world` (world files), `antnav-robot` (URDF files) and `antnav-record` (recordings),
/// which read or write files but read no clock.
const ALGORITHM_CRATES: [&str; 10] = [
    "antnav-math",
    "antnav-params",
    "antnav-plan",
    "antnav-metrics",
    "antnav-postprocess",
    "antnav-aco",
    "antnav-evolve",
    "antnav-planners",
    "antnav-sim",
    "antnav-track",
];

/// The sources of the workspace package called `name`: its `src/` folder, or the root files of
/// its library and binaries where it has none (`tests/lib.rs`).
fn package_sources(name: &str) -> Vec<(PathBuf, String)> {
    let package = repo_metadata()["packages"]
        .as_array()
        .unwrap()
        .iter()
        .find(|p| p["name"] == name)
        .unwrap_or_else(|| panic!("no package {name}"));
    let dir = PathBuf::from(package["manifest_path"].as_str().unwrap());
    let src = dir.parent().unwrap().join("src");
    let mut files = Vec::new();
    if src.is_dir() {
        rust_files(&src, &mut files);
    } else {
        for target in package["targets"].as_array().unwrap() {
            let kinds = target["kind"].as_array().unwrap();
            if kinds.iter().any(|k| k == "lib" || k == "bin") {
                files.push(PathBuf::from(target["src_path"].as_str().unwrap()));
            }
        }
    }
    files.sort();
    files
        .into_iter()
        .map(|p| {
            let text = std::fs::read_to_string(&p).unwrap();
            (p, text)
        })
        .collect()
}

/// The heavy dependencies and the only crates that may have them (ARCHITECTURE.md).
const HEAVY: [(&str, &[&str]); 6] = [
    ("rapier2d", &["antnav-sim"]),
    ("parry2d", &["antnav-world", "antnav-sim"]),
    ("urdf-rs", &["antnav-robot"]),
    ("mcap", &["antnav-record"]),
    ("foxglove", &["antnav-record"]),
    ("rerun", &["antnav-record"]),
];

/// Every package of `packages` that depends on a heavy crate it may not have.
fn heavy_violations(packages: &[(String, PathBuf, Vec<String>)]) -> Vec<String> {
    let mut out = Vec::new();
    for (name, _, deps) in packages {
        for (dep, owners) in HEAVY {
            if deps.iter().any(|d| d == dep) && !owners.contains(&name.as_str()) {
                out.push(format!(
                    "{name} depends on {dep}, which only {owners:?} may"
                ));
            }
        }
    }
    out
}

#[test]
fn heavy_dependencies_stay_in_their_crates() {
    let packages = packages();
    assert!(packages.len() >= 20, "only {} packages", packages.len());
    let violations = heavy_violations(&packages);
    assert!(violations.is_empty(), "{violations:#?}");
}

#[test]
fn algorithm_crates_read_no_clock() {
    let mut crates = ALGORITHM_CRATES.to_vec();
    crates.extend([
        "antnav-grid",
        "antnav-world",
        "antnav-robot",
        "antnav-record",
    ]);
    for krate in crates {
        for (path, text) in package_sources(krate) {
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

/// The file-IO tokens no algorithm crate's source may hold (ARCHITECTURE.md: no file IO).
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
fn algorithm_crates_do_no_file_io() {
    for krate in ALGORITHM_CRATES {
        let sources = package_sources(krate);
        assert!(!sources.is_empty(), "no sources in {krate}");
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
fn every_module_has_a_doc_line_and_no_placeholders() {
    for (krate, _, _) in packages() {
        for (path, text) in package_sources(&krate) {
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

// ---------------------------------------------------------------------------------------------
// The crate graph: ARCHITECTURE.md states every crate of the workspace with its floor and the
// crates of ours it depends on; `cargo metadata` says what the manifests declare. Every arrow
// (normal, build or dev dependency) must point to a lower floor, every workspace crate must be
// stated (a crate added later too), and each crate's normal dependencies must be the stated ones.
// Dependencies are named by their package, so `x = { package = "antnav-…" }` is the crate it
// renames.

/// One crate as ARCHITECTURE.md states it.
#[derive(Debug, Clone, PartialEq)]
struct StatedCrate {
    floor: u32,
    name: String,
    deps: Vec<String>,
}

/// The kind of a manifest dependency.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum DepKind {
    Normal,
    Build,
    Dev,
}

/// A workspace package and its dependencies by package name.
#[derive(Debug, Clone, PartialEq)]
struct Package {
    name: String,
    deps: Vec<(String, DepKind)>,
}

/// The rows of the ```` ```crates ```` block of ARCHITECTURE.md: `FLOOR NAME DEP...` (`-` for
/// none), one crate a line.
fn stated_graph(architecture: &str) -> Result<Vec<StatedCrate>, String> {
    let start = architecture
        .find("```crates\n")
        .ok_or("ARCHITECTURE.md has no ```crates block")?;
    let body = &architecture[start + "```crates\n".len()..];
    let end = body
        .find("```")
        .ok_or("the ```crates block is not closed")?;
    let mut out = Vec::new();
    for line in body[..end].lines().filter(|l| !l.trim().is_empty()) {
        let mut words = line.split_whitespace();
        let floor = words
            .next()
            .and_then(|w| w.parse().ok())
            .ok_or_else(|| format!("no floor number: {line}"))?;
        let name = words.next().ok_or_else(|| format!("no crate: {line}"))?;
        let deps: Vec<String> = words.filter(|w| *w != "-").map(String::from).collect();
        out.push(StatedCrate {
            floor,
            name: name.to_string(),
            deps,
        });
    }
    Ok(out)
}

/// The workspace's packages from `cargo metadata --no-deps` JSON, each dependency by its
/// package name (`name`, not the `rename` a manifest gives it), only dependencies on
/// workspace packages.
fn workspace_packages(metadata: &serde_json::Value) -> Vec<Package> {
    let packages = metadata["packages"].as_array().cloned().unwrap_or_default();
    let names: Vec<String> = packages
        .iter()
        .filter_map(|p| p["name"].as_str().map(String::from))
        .collect();
    packages
        .iter()
        .map(|p| Package {
            name: p["name"].as_str().unwrap_or_default().to_string(),
            deps: p["dependencies"]
                .as_array()
                .cloned()
                .unwrap_or_default()
                .iter()
                .filter_map(|d| {
                    let name = d["name"].as_str()?.to_string();
                    let kind = match d["kind"].as_str() {
                        Some("dev") => DepKind::Dev,
                        Some("build") => DepKind::Build,
                        _ => DepKind::Normal,
                    };
                    names.contains(&name).then_some((name, kind))
                })
                .collect(),
        })
        .collect()
}

/// Every way `actual` departs from `stated`.
fn graph_violations(stated: &[StatedCrate], actual: &[Package]) -> Vec<String> {
    let mut out = Vec::new();
    let floor = |name: &str| stated.iter().find(|s| s.name == name).map(|s| s.floor);
    for s in stated {
        if !actual.iter().any(|p| p.name == s.name) {
            out.push(format!(
                "ARCHITECTURE.md states `{}`, no such crate",
                s.name
            ));
        }
    }
    for p in actual {
        let Some(mine) = stated.iter().find(|s| s.name == p.name) else {
            out.push(format!(
                "`{}` is missing from ARCHITECTURE.md's crate graph",
                p.name
            ));
            continue;
        };
        for (dep, kind) in &p.deps {
            match floor(dep) {
                Some(f) if f < mine.floor => {}
                Some(f) => out.push(format!(
                    "`{}` (floor {}) depends on `{dep}` (floor {f}, {kind:?}): arrows point down",
                    p.name, mine.floor
                )),
                None => out.push(format!("`{}` depends on unstated `{dep}`", p.name)),
            }
        }
        let mut normal: Vec<&str> = p
            .deps
            .iter()
            .filter(|(_, k)| *k != DepKind::Dev)
            .map(|(d, _)| d.as_str())
            .collect();
        normal.sort_unstable();
        normal.dedup();
        let mut said: Vec<&str> = mine.deps.iter().map(String::as_str).collect();
        said.sort_unstable();
        if normal != said {
            out.push(format!(
                "`{}` depends on {normal:?}; ARCHITECTURE.md says {said:?}",
                p.name
            ));
        }
    }
    out
}

/// `cargo metadata --no-deps` of the workspace at `dir`.
fn cargo_metadata(dir: &Path) -> serde_json::Value {
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let out = std::process::Command::new(cargo)
        .args([
            "metadata",
            "--format-version",
            "1",
            "--no-deps",
            "--offline",
        ])
        .current_dir(dir)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "cargo metadata: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

#[test]
fn the_crate_graph_is_the_one_architecture_md_states() {
    let architecture = std::fs::read_to_string(repo_root().join("ARCHITECTURE.md")).unwrap();
    let stated = stated_graph(&architecture).unwrap();
    let actual = workspace_packages(repo_metadata());
    assert!(actual.len() >= 20, "only {} packages", actual.len());
    let violations = graph_violations(&stated, &actual);
    assert!(violations.is_empty(), "{violations:#?}");
}

#[test]
fn the_graph_check_finds_planted_violations() {
    let stated = stated_graph("x\n```crates\n0 low -\n1 mid low\n2 top mid low\n```\n").unwrap();
    assert_eq!(stated[2].deps, ["mid", "low"]);
    let pkg = |name: &str, deps: &[(&str, DepKind)]| Package {
        name: name.into(),
        deps: deps.iter().map(|(d, k)| (d.to_string(), *k)).collect(),
    };
    let good = vec![
        pkg("low", &[]),
        pkg("mid", &[("low", DepKind::Normal)]),
        pkg("top", &[("mid", DepKind::Normal), ("low", DepKind::Build)]),
    ];
    assert_eq!(graph_violations(&stated, &good), Vec::<String>::new());
    // An upward arrow, of any kind.
    for kind in [DepKind::Normal, DepKind::Dev] {
        let mut up = good.clone();
        up[0].deps.push(("top".into(), kind));
        let v = graph_violations(&stated, &up);
        assert!(v.iter().any(|m| m.contains("arrows point down")), "{v:?}");
    }
    // A sideways arrow (same floor) is not down either.
    let flat = stated_graph("```crates\n0 a -\n0 b a\n```").unwrap();
    let v = graph_violations(&flat, &[pkg("a", &[]), pkg("b", &[("a", DepKind::Normal)])]);
    assert!(v.iter().any(|m| m.contains("arrows point down")), "{v:?}");
    // A crate nobody stated, and a stated crate that does not exist.
    let mut more = good.clone();
    more.push(pkg("new", &[]));
    assert!(
        graph_violations(&stated, &more)
            .iter()
            .any(|m| m.contains("`new` is missing"))
    );
    assert!(
        graph_violations(&stated, &good[..2])
            .iter()
            .any(|m| m.contains("states `top`"))
    );
    // A dependency the document does not list (or lists but the manifest lacks).
    let mut extra = good.clone();
    extra[2].deps.retain(|(d, _)| d != "low");
    assert!(
        graph_violations(&stated, &extra)
            .iter()
            .any(|m| m.contains("ARCHITECTURE.md says"))
    );
    // A renamed dependency counts as the package it renames.
    let metadata = serde_json::json!({"packages": [
        {"name": "low", "dependencies": [
            {"name": "top", "rename": "innocent", "kind": null}
        ]},
        {"name": "mid", "dependencies": [{"name": "low", "rename": null, "kind": null}]},
        {"name": "top", "dependencies": [
            {"name": "mid", "kind": null}, {"name": "low", "kind": "build"},
            {"name": "serde", "kind": null}
        ]}
    ]});
    let renamed = workspace_packages(&metadata);
    assert_eq!(renamed[0].deps, [("top".to_string(), DepKind::Normal)]);
    assert_eq!(renamed[2].deps.len(), 2, "registry crates are not ours");
    assert!(
        graph_violations(&stated, &renamed)
            .iter()
            .any(|m| m.contains("`low` (floor 0) depends on `top`"))
    );
}

/// A real workspace with a renamed upward dependency and a renamed heavy one: cargo metadata
/// resolves each alias to its package, and the checks refuse both.
#[test]
fn a_renamed_upward_dependency_in_a_real_manifest_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let root = dir.path();
    std::fs::write(
        root.join("Cargo.toml"),
        "[workspace]\nmembers = [\"low\", \"top\"]\nresolver = \"3\"\n",
    )
    .unwrap();
    for (name, manifest) in [
        (
            "low",
            "[package]\nname = \"low\"\nversion = \"0.1.0\"\nedition = \"2024\"\n\n\
             [dependencies]\nharmless = { package = \"top\", path = \"../top\" }\n\n\
             [target.'cfg(unix)'.dev-dependencies]\n\
             physics = { package = \"rapier2d\", version = \"0.36\" }\n",
        ),
        (
            "top",
            "[package]\nname = \"top\"\nversion = \"0.1.0\"\nedition = \"2024\"\n",
        ),
    ] {
        std::fs::create_dir_all(root.join(name).join("src")).unwrap();
        std::fs::write(root.join(name).join("Cargo.toml"), manifest).unwrap();
        std::fs::write(root.join(name).join("src/lib.rs"), "//! x\n").unwrap();
    }
    let metadata = cargo_metadata(root);
    // The heavy-dependency rule sees a renamed dev-dependency of one target too.
    let heavy = heavy_violations(&packages_of(&metadata));
    assert_eq!(heavy.len(), 1, "{heavy:?}");
    assert!(heavy[0].starts_with("low depends on rapier2d"), "{heavy:?}");
    let actual = workspace_packages(&metadata);
    let low = actual.iter().find(|p| p.name == "low").unwrap();
    assert_eq!(low.deps, [("top".to_string(), DepKind::Normal)]);
    let stated = stated_graph("```crates\n0 low -\n1 top -\n```").unwrap();
    let v = graph_violations(&stated, &actual);
    assert!(
        v.iter()
            .any(|m| m.contains("`low` (floor 0) depends on `top`")),
        "{v:?}"
    );
}
