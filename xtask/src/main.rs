//! `cargo xtask`: project automation. Builds the release binary once and calls it.
//!
//! Subcommands:
//! - `movingai [DIR]`: `antnav movingai` on every `.scen` in DIR (default
//!   `../shared/bench-data/movingai`); fails unless every scenario matches its optimal length.
//! - `bench [CRATE...]`: the criterion benchmarks of the planners (exact, colony,
//!   post-processing), the rasteriser and the simulator, or of the crates named.
//! - `suite [NAME|PATH] [--runs N] [--jobs N] [--shard k/n] [--record]`: `antnav suite` on
//!   `scenarios/NAME.toml` (default `default`), output under `target/antnav/<suite>/` (a shard
//!   under `target/antnav/<suite>/shard-k-of-n/`).
//! - `merge DIR... [--out DIR]`: joins shard outputs into one results set, report and plots
//!   (default output: the first shard folder's parent).
//! - `trapmaps [--out DIR] [--seeds A..B] [--kind KIND]`: the seeded trap maps (tuning and
//!   test sets) under `target/trapmaps/`, or maps of another family (see [`trapmaps`] and
//!   [`mapkinds`]).
//! - `fuzz [--inputs N] [--seed S] [--reader NAME,...]`: the seeded fuzzing of every file reader
//!   (`crates/fuzz`, release build), 100,000 inputs per reader by default; fails on any panic,
//!   slow input or input over the memory bound, and saves those under `target/fuzz-failures/`.
//! - `tour [FILE]`: every `antnav` command of `docs/tour.md` run with the release binary (must
//!   exit 0), every `cargo` command checked against the workspace ([`tour`]).

use std::path::{Path, PathBuf};
use std::process::Command;

use anyhow::{Context, Result, bail};

mod mapkinds;
mod tour;
mod trapmaps;

/// One usage line per subcommand, its name first, printed by `cargo xtask --help` (all) and
/// by `cargo xtask NAME --help` (its own).
const USAGE: &[&str] = &[
    "movingai [DIR]",
    "bench [CRATE...]",
    "suite [NAME|PATH] [--runs N] [--jobs N] [--shard k/n] [--record]",
    "merge DIR... [--out DIR]",
    "trapmaps [--out DIR] [--seeds A..B] [--kind trap|random|maze|rooms]",
    "fuzz [--inputs N] [--seed S] [--reader NAME,...]",
    "tour [FILE]",
];

/// The subcommand a usage line is for.
fn name_of(line: &str) -> &str {
    line.split(' ').next().unwrap_or(line)
}

/// The usage text of every subcommand, or of `only`.
fn usage(only: Option<&str>) -> String {
    let lines: Vec<String> = USAGE
        .iter()
        .filter(|line| only.is_none_or(|o| o == name_of(line)))
        .map(|line| format!("  cargo xtask {line}"))
        .collect();
    format!("usage:\n{}", lines.join("\n"))
}

fn is_help(arg: &str) -> bool {
    matches!(arg, "--help" | "-h" | "help")
}

fn main() -> Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let command = args.first().map(String::as_str);
    if command.is_some_and(is_help) {
        println!("{}", usage(None));
        return Ok(());
    }
    // `fuzz` passes its flags on to a binary with its own `--help`.
    let asks_help = args.iter().skip(1).any(|a| a == "--help" || a == "-h");
    if let Some(c) = command
        && c != "fuzz"
        && asks_help
        && USAGE.iter().any(|line| name_of(line) == c)
    {
        println!("{}", usage(Some(c)));
        return Ok(());
    }
    match command {
        Some("movingai") => movingai(args.get(1).map(PathBuf::from)),
        Some("bench") => bench(&args[1..]),
        Some("suite") => suite(&args[1..]),
        Some("merge") => merge(&args[1..]),
        Some("trapmaps") => trapmaps::trapmaps(&project_root(), &args[1..]),
        Some("fuzz") => fuzz(&args[1..]),
        Some("tour") => tour::tour(&project_root(), release_binary, &args[1..]),
        Some(other) => {
            bail!("unknown xtask `{other}`\n{}", usage(None))
        }
        None => bail!("{}", usage(None)),
    }
}

/// `antnav-fuzz` in release with the given flags; the failing inputs go under the target folder.
fn fuzz(flags: &[String]) -> Result<()> {
    let target = std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| project_root().join("target"));
    let mut cmd = cargo();
    cmd.args([
        "run",
        "--release",
        "--quiet",
        "--package",
        "antnav-fuzz",
        "--",
    ])
    .arg("--save")
    .arg(target.join("fuzz-failures"))
    .args(flags);
    run(&mut cmd)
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

/// Builds `antnav` in release once and returns the binary's path. Without the default `rerun`
/// feature: suites record MCAP and the MovingAI check records nothing, and leaving out the Rerun
/// SDK (~350 crates) cuts a cold build by several minutes. `cargo build --release -p antnav`
/// builds the binary with `--rerun` again.
fn release_binary() -> Result<PathBuf> {
    run(cargo().args([
        "build",
        "--release",
        "--package",
        "antnav",
        "--no-default-features",
    ]))?;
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
    // The benchmarks of the planners (exact, colony, post-processing), the rasteriser and the
    // simulator; `antnav-scenario`'s (every registered planner, a whole office run) on request.
    let default = [
        "antnav-plan",
        "antnav-aco",
        "antnav-postprocess",
        "antnav-world",
        "antnav-sim",
    ]
    .map(String::from);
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

/// The suite file for `name`: a path when it names an existing file or ends in `.toml`,
/// otherwise `scenarios/<name>.toml`.
fn suite_file(name: &str) -> PathBuf {
    let as_path = PathBuf::from(name);
    if as_path.is_file() || name.ends_with(".toml") {
        std::env::current_dir()
            .map(|d| d.join(&as_path))
            .unwrap_or(as_path)
    } else {
        project_root()
            .join("scenarios")
            .join(format!("{name}.toml"))
    }
}

fn suite(args: &[String]) -> Result<()> {
    let mut name = "default".to_string();
    let mut pass = Vec::new();
    let mut i = 0;
    while i < args.len() {
        match args[i].as_str() {
            flag @ ("--runs" | "--jobs" | "--shard") => {
                let value = args
                    .get(i + 1)
                    .with_context(|| format!("{flag} needs a value"))?;
                pass.push(flag.to_string());
                pass.push(value.clone());
                i += 2;
            }
            "--record" => {
                pass.push("--record".into());
                i += 1;
            }
            other if other.starts_with("--") => {
                bail!("suite: unknown flag `{other}`\n{}", usage(Some("suite")))
            }
            other => {
                name = other.to_string();
                i += 1;
            }
        }
    }
    let file = suite_file(&name);
    let antnav = release_binary()?;
    let t0 = std::time::Instant::now();
    run(Command::new(&antnav)
        .current_dir(project_root())
        .arg("suite")
        .arg(&file)
        .args(&pass))?;
    println!(
        "suite wall time after the build: {:.1} s",
        t0.elapsed().as_secs_f64()
    );
    Ok(())
}

fn merge(args: &[String]) -> Result<()> {
    let mut dirs = Vec::new();
    let mut out = None;
    let mut i = 0;
    while i < args.len() {
        if args[i] == "--out" {
            out = Some(PathBuf::from(
                args.get(i + 1).context("--out needs a folder")?,
            ));
            i += 2;
        } else {
            dirs.push(PathBuf::from(&args[i]));
            i += 1;
        }
    }
    let Some(first) = dirs.first() else {
        bail!("{}", usage(Some("merge")));
    };
    let out = match out {
        Some(o) => o,
        None => first
            .canonicalize()
            .with_context(|| format!("{}", first.display()))?
            .parent()
            .map(Path::to_path_buf)
            .context("the shard folder has no parent; give --out")?,
    };
    let antnav = release_binary()?;
    run(Command::new(&antnav)
        .current_dir(project_root())
        .arg("suite")
        .arg("--out")
        .arg(&out)
        .arg("--merge")
        .args(dirs.iter().map(|d| {
            std::env::current_dir()
                .map(|c| c.join(d))
                .unwrap_or_else(|_| d.clone())
        })))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn help_lists_every_subcommand_or_one() {
        let all = usage(None);
        for line in USAGE {
            assert!(all.contains(&format!("cargo xtask {line}")), "{all}");
            let one = usage(Some(name_of(line)));
            assert_eq!(one.lines().count(), 2, "{one}");
            assert!(one.ends_with(line), "{one}");
        }
        assert_eq!(all.lines().count(), USAGE.len() + 1);
        assert!(["--help", "-h", "help"].iter().all(|a| is_help(a)));
        assert!(!is_help("suite"));
    }
}
