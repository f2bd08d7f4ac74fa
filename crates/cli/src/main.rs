//! The `antnav` binary: thin glue that parses flags, calls a library, prints and exits.
//!
//! Exit codes: 0 success, 1 no path (or a check that did not match), 2 bad input.

use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// `println!` that returns the error instead of panicking: a closed stdout (`antnav plan | head
/// -1`) ends the command quietly (see [`is_broken_pipe`]) rather than with a panic.
macro_rules! outln {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        writeln!(std::io::stdout(), $($arg)*)?
    }};
}

/// `print!` that returns the error instead of panicking (see [`outln!`]).
#[allow(unused_macros)]
macro_rules! out {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        write!(std::io::stdout(), $($arg)*)?
    }};
}

mod args;
mod drive;
mod maps;

mod movingai;
mod overrides;
mod pictures;
mod plan;
mod progress;
mod record;
mod robot;
mod run;
mod suite;

/// antnav: IEACO global planning, tracking and simulation for mobile robots.
#[derive(Debug, Parser)]
#[command(name = "antnav", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Plan on a map with one or more planners, once or over seeded runs.
    Plan(plan::PlanArgs),
    /// List the planner names `--planner` accepts, each with a one-line description; with a
    /// name, that planner's parameters (`--set` keys) with their values, types and doc lines.
    Planners(PlannersArgs),
    /// Check a planner against every scenario of a MovingAI `.scen` file.
    Movingai(movingai::MovingAiArgs),
    /// Drive the simulated robot with a constant command or a script: end pose, contacts and
    /// energy, with the 10 Hz trajectory in --format json and --csv (--svg draws it).
    Drive(drive::DriveArgs),
    /// Plan on a world, drive the plan with regulated pure pursuit in the simulator, and report
    /// planned versus executed with measured energy and R.
    Run(run::RunArgs),
    /// Run a scenario suite in parallel and write results.json, results.csv, report.md and
    /// SVG plots (or merge shard outputs with --merge).
    Suite(suite::SuiteArgs),
}

/// Whether `e` is a write to a closed pipe.
fn is_broken_pipe(e: &anyhow::Error) -> bool {
    e.chain().any(|c| {
        c.downcast_ref::<std::io::Error>()
            .is_some_and(|io| io.kind() == std::io::ErrorKind::BrokenPipe)
    })
}

/// Flags of `antnav planners`.
#[derive(Debug, clap::Args)]
struct PlannersArgs {
    /// A planner whose parameters to list.
    name: Option<String>,
}

/// `antnav planners [NAME]`.
fn planners(args: &PlannersArgs) -> anyhow::Result<ExitCode> {
    let Some(name) = &args.name else {
        for row in antnav_planners::PLANNERS {
            outln!("{:<16} {}", row.name, row.description);
        }
        return Ok(ExitCode::SUCCESS);
    };
    let row = antnav_planners::planner(name)?;
    outln!("{}: {}", row.name, row.description);
    outln!(
        "seeded: {}; ranks by the objective R (needs the robot's energy constants): {}",
        if row.seeded { "yes" } else { "no" },
        if row.needs_objective { "yes" } else { "no" }
    );
    let params = row.parameters();
    if params.is_empty() {
        outln!("no parameters");
        return Ok(ExitCode::SUCCESS);
    }
    outln!("parameters (--set KEY=VALUE; the values are this planner's defaults):");
    let w = params.iter().map(|p| p.name.len()).max().unwrap_or(0);
    let v = params.iter().map(|p| p.value.len()).max().unwrap_or(0);
    for p in &params {
        outln!("  {:w$}  {:v$}  {} ({})", p.name, p.value, p.doc, p.kind);
    }
    Ok(ExitCode::SUCCESS)
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            let _ = e.print();
            return if e.use_stderr() {
                ExitCode::from(2)
            } else {
                ExitCode::SUCCESS
            };
        }
    };
    let result = match &cli.command {
        Command::Plan(args) => plan::run(args),
        Command::Planners(args) => planners(args),
        Command::Drive(args) => drive::run(args),
        Command::Movingai(args) => movingai::run(args),
        Command::Run(args) => run::run(args),
        Command::Suite(args) => suite::run(args),
    };
    match result {
        Ok(code) => code,
        // The reader went away (`| head`): what it wanted, it has; nothing to report.
        Err(e) if is_broken_pipe(&e) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::from(2)
        }
    }
}
