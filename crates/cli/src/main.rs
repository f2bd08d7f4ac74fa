//! The `antnav` binary: thin glue that parses flags, calls a library, prints and exits.
//!
//! Exit codes: 0 success, 1 no path (or a check that did not match), 2 bad input.

use std::process::ExitCode;

use clap::{Parser, Subcommand};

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
    /// List the planner names `--planner` accepts, each with a one-line description.
    Planners,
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
        Command::Planners => {
            for name in antnav_planners::planner_names() {
                let about = antnav_planners::describe(name).unwrap_or("");
                println!("{name:<16} {about}");
            }
            Ok(ExitCode::SUCCESS)
        }
        Command::Drive(args) => drive::run(args),
        Command::Movingai(args) => movingai::run(args),
        Command::Run(args) => run::run(args),
        Command::Suite(args) => suite::run(args),
    };
    match result {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::from(2)
        }
    }
}
