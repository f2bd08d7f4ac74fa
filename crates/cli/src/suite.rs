//! `antnav suite`: run a scenario suite (or merge shard outputs) and write `results.json`,
//! `results.csv`, `report.md` and the SVG plots into one folder.
//!
//! Every scenario is loaded and checked before any job runs (bad input exits 2 naming file,
//! line and key). Jobs run in parallel on `--jobs` threads with a progress bar on stderr; a
//! failed run is a row with its reason, and the command exits 0 once every job has a row.

use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::Mutex;

use antnav_scenario::suite::{self, Prepared, ResultsSet, Shard, SuiteFile, prepare, run_jobs};
use anyhow::{Context, Result, bail};
use indicatif::{ProgressBar, ProgressStyle};

/// Flags of `antnav suite`.
#[derive(Debug, clap::Args)]
pub struct SuiteArgs {
    /// The suite file (`scenarios/*.toml`); not with `--merge`.
    #[arg(required_unless_present = "merge")]
    file: Option<PathBuf>,
    /// Runs per planner and query, replacing every scenario's `runs`.
    #[arg(long)]
    runs: Option<usize>,
    /// Worker threads (default: the number of cores).
    #[arg(long)]
    jobs: Option<usize>,
    /// Run only shard k of n (`k/n`): job i belongs to shard (i mod n) + 1.
    #[arg(long, value_name = "K/N")]
    shard: Option<String>,
    /// Output folder (default `target/antnav/<suite name>` under the current folder).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Mark every scenario's runs for recording (carried in the results).
    #[arg(long)]
    record: bool,
    /// Instead of running, merge these shard output folders into `--out`.
    #[arg(long, value_name = "DIR", num_args = 1..)]
    merge: Vec<PathBuf>,
}

fn prepared(file: &std::path::Path, runs: Option<usize>, record: bool) -> Result<Prepared> {
    let mut suite = SuiteFile::from_file(file)?;
    if record {
        for s in &mut suite.scenarios {
            s.record = true;
        }
    }
    let robot = crate::robot::load_robot(None, None)?;
    Ok(prepare(suite, &robot, runs)?)
}

/// Runs `antnav suite`.
pub fn run(args: &SuiteArgs) -> Result<ExitCode> {
    if !args.merge.is_empty() {
        let merged = suite::merge(&args.merge)?;
        let out = args.out.clone().context("--merge needs --out")?;
        let p =
            prepared(std::path::Path::new(&merged.suite_file), None, false).with_context(|| {
                format!(
                    "re-reading the suite file {} for the plots",
                    merged.suite_file
                )
            })?;
        write(&merged, &p, &out)?;
        return Ok(ExitCode::SUCCESS);
    }
    let shard = args.shard.as_deref().map(str::parse::<Shard>).transpose()?;
    let threads = match args.jobs {
        Some(0) => bail!("--jobs must be at least 1"),
        Some(n) => n,
        None => std::thread::available_parallelism().map_or(1, |n| n.get()),
    };
    let file = args.file.as_deref().context("a suite file is required")?;
    let mut prepared = prepared(file, args.runs, args.record)?;
    let out = args.out.clone().unwrap_or_else(|| {
        let mut p = PathBuf::from("target/antnav").join(&prepared.suite.name);
        if let Some(s) = shard {
            p = p.join(format!("shard-{}-of-{}", s.k, s.n));
        }
        p
    });
    if prepared.scenarios.iter().any(|s| s.def.record) {
        let dir = out.join("recordings");
        std::fs::create_dir_all(&dir).with_context(|| format!("creating {}", dir.display()))?;
        prepared.record_dir = Some(dir);
    }
    let total = prepared
        .jobs
        .iter()
        .filter(|j| shard.is_none_or(|s| s.owns(j.index)))
        .count();
    let bar = ProgressBar::new(total as u64);
    bar.set_style(
        ProgressStyle::with_template("{prefix} [{elapsed_precise}] {bar:30} {pos}/{len} {msg}")
            .context("progress bar template")?,
    );
    bar.set_prefix(prepared.suite.name.clone());
    let failed = Mutex::new(0usize);
    let results = run_jobs(&prepared, threads, shard, &|row| {
        if !row.ok
            && let Ok(mut n) = failed.lock()
        {
            *n += 1;
            bar.set_message(format!("{n} failed"));
        }
        bar.inc(1);
    })?;
    bar.finish();
    write(&results, &prepared, &out)?;
    Ok(ExitCode::SUCCESS)
}

fn write(results: &ResultsSet, prepared: &Prepared, out: &std::path::Path) -> Result<()> {
    let written = suite::write_outputs(results, prepared, out)?;
    let ok = results.rows.iter().filter(|r| r.ok).count();
    outln!(
        "{}: {} of {} runs succeeded ({} failed) in {:.1} s; wrote {} files to {}",
        results.suite,
        ok,
        results.rows.len(),
        results.rows.len() - ok,
        results.wall_time_s,
        written.len(),
        out.display()
    );
    outln!("report: {}", out.join("report.md").display());
    Ok(())
}
