//! `cargo xtask tour`: every command of `docs/tour.md`, so the tour stays true.
//!
//! The commands are the lines of the file's ```` ```sh ```` blocks (a trailing `\` continues a
//! line, a trailing `# …` is a comment). A command that starts with `antnav` runs with the
//! release binary from the repository root, its `/tmp/…` paths (outputs, and a `> /tmp/…`
//! redirection of its output) moved into a fresh temporary folder; it must exit 0. A command
//! that names a path under `../shared/` which does not exist is skipped and said so (the
//! optional benchmark data), and so is one that records to Rerun when the binary was built
//! without the `rerun` feature (the suite's release binary leaves it out). A `cargo` command (after any `NAME=value` settings) is checked, not
//! run: the package it names with `-p` must exist and have the `--example`, `--bench` or
//! `--test` it names, and a `cargo xtask` subcommand must be one of [`crate::USAGE`].

use std::path::{Path, PathBuf};
use std::process::Command;

use anyhow::{Context, Result, bail};

/// One command of the tour and the line it starts on.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TourCommand {
    /// 1-based line in the file.
    pub line: usize,
    /// The command's words (continuations joined, the comment left out).
    pub words: Vec<String>,
}

/// The commands of the ```` ```sh ```` blocks of `markdown`.
pub fn commands(markdown: &str) -> Vec<TourCommand> {
    let mut out = Vec::new();
    let mut in_block = false;
    let mut pending: Option<TourCommand> = None;
    for (i, raw) in markdown.lines().enumerate() {
        let trimmed = raw.trim();
        if !in_block {
            in_block = trimmed == "```sh";
            continue;
        }
        if trimmed.starts_with("```") {
            in_block = false;
            out.extend(pending.take());
            continue;
        }
        let code = match raw.find(" #") {
            Some(at) => &raw[..at],
            None if trimmed.starts_with('#') => "",
            None => raw,
        };
        let (code, continues) = match code.trim_end().strip_suffix('\\') {
            Some(c) => (c, true),
            None => (code, false),
        };
        let words = code.split_whitespace().map(String::from);
        match pending.as_mut() {
            Some(p) => p.words.extend(words),
            None => {
                let words: Vec<String> = words.collect();
                if !words.is_empty() {
                    pending = Some(TourCommand { line: i + 1, words });
                }
            }
        }
        if !continues {
            out.extend(pending.take());
        }
    }
    out.extend(pending);
    out
}

/// What a tour command is.
#[derive(Debug, Clone, PartialEq, Eq)]
enum Kind<'a> {
    /// `antnav` with these arguments.
    Antnav(&'a [String]),
    /// `cargo` with these arguments (settings before it left out).
    Cargo(&'a [String]),
}

fn kind(words: &[String]) -> Option<Kind<'_>> {
    let start = words.iter().position(|w| !is_setting(w))?;
    match words[start].as_str() {
        "antnav" => Some(Kind::Antnav(&words[start + 1..])),
        "cargo" => Some(Kind::Cargo(&words[start + 1..])),
        _ => None,
    }
}

fn is_setting(word: &str) -> bool {
    word.split_once('=').is_some_and(|(name, _)| {
        !name.is_empty() && name.chars().all(|c| c.is_ascii_uppercase() || c == '_')
    })
}

/// The folder and manifest text of the workspace package called `name`.
fn package(root: &Path, name: &str) -> Option<(PathBuf, String)> {
    let mut dirs: Vec<PathBuf> = std::fs::read_dir(root.join("crates"))
        .ok()?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .collect();
    dirs.extend([root.join("xtask"), root.join("tests")]);
    dirs.into_iter().find_map(|dir| {
        let manifest = std::fs::read_to_string(dir.join("Cargo.toml")).ok()?;
        let declared = manifest
            .lines()
            .find_map(|l| l.trim().strip_prefix("name = "))
            .map(|n| n.trim_matches('"'));
        (declared == Some(name)).then_some((dir, manifest))
    })
}

/// Checks a `cargo` command of the tour against the workspace (see the module docs).
fn check_cargo(root: &Path, args: &[String]) -> Result<()> {
    let flag = |name: &str| {
        args.iter()
            .position(|a| a == name)
            .and_then(|i| args.get(i + 1))
            .map(String::as_str)
    };
    if args.first().map(String::as_str) == Some("xtask") {
        let sub = args.get(1).context("`cargo xtask` without a subcommand")?;
        if !crate::USAGE.iter().any(|u| crate::name_of(u) == sub) {
            bail!("`cargo xtask {sub}`: no such subcommand");
        }
        return Ok(());
    }
    let Some(name) = flag("-p").or_else(|| flag("--package")) else {
        return Ok(());
    };
    let (dir, manifest) =
        package(root, name).with_context(|| format!("no package `{name}` in the workspace"))?;
    if let Some(example) = flag("--example")
        && !dir.join("examples").join(format!("{example}.rs")).is_file()
    {
        bail!("package `{name}` has no example `{example}`");
    }
    for (key, folder) in [("--bench", "benches"), ("--test", "tests")] {
        if let Some(target) = flag(key) {
            let declared = manifest.contains(&format!("name = \"{target}\""));
            if !declared && !dir.join(folder).join(format!("{target}.rs")).is_file() {
                bail!("package `{name}` has no {folder} target `{target}`");
            }
        }
    }
    Ok(())
}

/// Runs `antnav` with `args` from `root`, `/tmp/…` paths moved into `tmp`; `None` when the
/// command needs optional data that is absent.
fn run_antnav(binary: &Path, root: &Path, tmp: &Path, args: &[String]) -> Result<Option<()>> {
    if let Some(missing) = args
        .iter()
        .find(|a| a.starts_with("../shared/") && !root.join(a).exists())
    {
        println!("  skipped: {missing} is absent");
        return Ok(None);
    }
    let moved = |a: &String| match a.strip_prefix("/tmp/") {
        Some(rest) => tmp.join(rest).display().to_string(),
        None => a.clone(),
    };
    let (args, stdout) = match args.iter().position(|a| a == ">") {
        Some(at) => (
            &args[..at],
            Some(PathBuf::from(moved(
                args.get(at + 1).context("`>` without a file")?,
            ))),
        ),
        None => (args, None),
    };
    let mut cmd = Command::new(binary);
    cmd.current_dir(root).args(args.iter().map(moved));
    let output = cmd.output().with_context(|| format!("running {cmd:?}"))?;
    let stderr = String::from_utf8_lossy(&output.stderr);
    if !output.status.success() && stderr.contains("built without the `rerun` feature") {
        // The tour's release binary leaves the Rerun SDK out, as the suite's does.
        println!("  skipped: needs a binary built with `rerun` (cargo build --release -p antnav)");
        return Ok(None);
    }
    if !output.status.success() {
        bail!("{}: {stderr}", output.status);
    }
    if let Some(file) = stdout {
        std::fs::write(&file, &output.stdout)
            .with_context(|| format!("writing {}", file.display()))?;
    }
    Ok(Some(()))
}

/// `cargo xtask tour [FILE]`: every command of the tour (default `docs/tour.md`).
pub fn tour(root: &Path, binary: impl FnOnce() -> Result<PathBuf>, args: &[String]) -> Result<()> {
    let file = args
        .first()
        .map_or_else(|| root.join("docs/tour.md"), PathBuf::from);
    let text =
        std::fs::read_to_string(&file).with_context(|| format!("reading {}", file.display()))?;
    let commands = commands(&text);
    if commands.is_empty() {
        bail!("{}: no ```sh block with commands", file.display());
    }
    let binary = binary()?;
    let tmp = std::env::temp_dir().join(format!("antnav-tour-{}", std::process::id()));
    std::fs::create_dir_all(&tmp)?;
    let (mut ran, mut checked, mut skipped, mut failed) = (0, 0, 0, Vec::new());
    for c in &commands {
        let shown = c.words.join(" ");
        let result = match kind(&c.words) {
            Some(Kind::Antnav(args)) => {
                println!("{}:{}: {shown}", file.display(), c.line);
                run_antnav(&binary, root, &tmp, args).map(|done| match done {
                    Some(()) => ran += 1,
                    None => skipped += 1,
                })
            }
            Some(Kind::Cargo(args)) => check_cargo(root, args).map(|()| checked += 1),
            None => Err(anyhow::anyhow!("neither an antnav nor a cargo command")),
        };
        if let Err(e) = result {
            failed.push(format!("{}:{}: {shown}: {e:#}", file.display(), c.line));
        }
    }
    let _ = std::fs::remove_dir_all(&tmp);
    println!(
        "tour: {ran} antnav commands ran, {checked} cargo commands checked, {skipped} skipped"
    );
    if !failed.is_empty() {
        bail!(
            "{} tour commands failed:\n{}",
            failed.len(),
            failed.join("\n")
        );
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn commands_join_continuations_and_drop_comments() {
        let md = "text\n```sh\n# a comment line\nantnav planners   # every name\nantnav plan --map m.txt \\\n  --planner astar > /tmp/x.json\n\nFOO=bar cargo bench -p antnav-aco --bench aco\n```\n```toml\nnot = \"a command\"\n```\n";
        let c = commands(md);
        assert_eq!(c.len(), 3, "{c:?}");
        assert_eq!(c[0].words, ["antnav", "planners"]);
        assert_eq!(c[0].line, 4);
        assert_eq!(
            c[1].words,
            [
                "antnav",
                "plan",
                "--map",
                "m.txt",
                "--planner",
                "astar",
                ">",
                "/tmp/x.json"
            ]
        );
        assert_eq!(kind(&c[2].words), Some(Kind::Cargo(&c[2].words[2..])));
    }

    #[test]
    fn cargo_commands_are_checked_against_the_workspace() {
        let root = crate::project_root();
        let ok = |line: &str| {
            let w: Vec<String> = line.split_whitespace().map(String::from).collect();
            check_cargo(&root, &w)
        };
        for good in [
            "bench -p antnav-aco --bench aco_table",
            "run --release -p antnav-aco --example colony_trace -- a b",
            "run --release -p antnav-planners --example compare",
            "test -p antnav-aco --test aco_regression",
            "xtask trapmaps --kind maze",
            "test --workspace",
        ] {
            ok(good).unwrap_or_else(|e| panic!("{good}: {e:#}"));
        }
        for bad in [
            "bench -p antnav-plan --bench aco_table",
            "run -p antnav-aco --example compare",
            "bench -p antnav-nothing --bench x",
            "xtask nosuch",
        ] {
            assert!(ok(bad).is_err(), "{bad} passed");
        }
    }

    /// The project's own tour parses, and its cargo commands name what exists.
    #[test]
    fn the_tour_file_checks_out() {
        let root = crate::project_root();
        let text = std::fs::read_to_string(root.join("docs/tour.md")).unwrap();
        let commands = commands(&text);
        assert!(commands.len() >= 15, "{} commands", commands.len());
        for c in &commands {
            match kind(&c.words) {
                Some(Kind::Cargo(args)) => {
                    check_cargo(&root, args).unwrap_or_else(|e| panic!("line {}: {e:#}", c.line))
                }
                Some(Kind::Antnav(_)) => {}
                None => panic!("line {}: {:?} is neither antnav nor cargo", c.line, c.words),
            }
        }
    }
}
