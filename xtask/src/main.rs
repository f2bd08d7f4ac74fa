//! `cargo xtask`: project automation. Builds the release binary once and calls it.
//!
//! Subcommands:
//! - `movingai [DIR]`: `antnav movingai` on every `.scen` in DIR (default
//!   `../shared/bench-data/movingai`); fails unless every scenario matches its optimal length.
//! - `bench`: the criterion benchmarks of every crate that has them.

use std::path::{Path, PathBuf};
use std::process::Command;

use anyhow::{Context, Result, bail};

fn main() -> Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args.first().map(String::as_str) {
        Some("movingai") => movingai(args.get(1).map(PathBuf::from)),
        Some("bench") => bench(&args[1..]),
        Some(other) => bail!("unknown xtask `{other}` (expected: movingai, bench)"),
        None => bail!("usage: cargo xtask <movingai [DIR] | bench [CRATE...]>"),
    }
}

fn project_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .map(Path::to_path_buf)
        .unwrap_or_else(|| PathBuf::from("."))
}

fn cargo() -> Command {
    let mut cmd = Command::new(std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into()));
    cmd.current_dir(project_root());
    cmd
}

fn run(cmd: &mut Command) -> Result<()> {
    let status = cmd.status().with_context(|| format!("running {cmd:?}"))?;
    if !status.success() {
        bail!("{cmd:?} failed with {status}");
    }
    Ok(())
}

/// Builds `antnav` in release once and returns the binary's path.
fn release_binary() -> Result<PathBuf> {
    run(cargo().args(["build", "--release", "--package", "antnav"]))?;
    let target = std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| project_root().join("target"));
    Ok(target.join("release").join("antnav"))
}

fn movingai(dir: Option<PathBuf>) -> Result<()> {
    let dir = dir.unwrap_or_else(|| project_root().join("../shared/bench-data/movingai"));
    let mut scens: Vec<PathBuf> = std::fs::read_dir(&dir)
        .with_context(|| format!("reading {}", dir.display()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "scen"))
        .collect();
    scens.sort();
    if scens.is_empty() {
        bail!("no .scen files in {}", dir.display());
    }
    let antnav = release_binary()?;
    let mut failed = Vec::new();
    for scen in &scens {
        for planner in ["astar", "dijkstra"] {
            let status = Command::new(&antnav)
                .arg("movingai")
                .arg("--scen")
                .arg(scen)
                .args(["--planner", planner])
                .status()
                .with_context(|| format!("running {}", antnav.display()))?;
            if !status.success() {
                failed.push(format!("{} ({planner})", scen.display()));
            }
        }
    }
    if !failed.is_empty() {
        bail!(
            "MovingAI scenarios did not all match: {}",
            failed.join(", ")
        );
    }
    println!(
        "MovingAI: every scenario of {} files matched with astar and dijkstra",
        scens.len()
    );
    Ok(())
}

fn bench(crates: &[String]) -> Result<()> {
    let default = ["antnav-plan", "antnav-world", "antnav-sim"].map(String::from);
    let crates = if crates.is_empty() {
        &default[..]
    } else {
        crates
    };
    for krate in crates {
        run(cargo().args(["bench", "--package", krate]))?;
    }
    Ok(())
}
