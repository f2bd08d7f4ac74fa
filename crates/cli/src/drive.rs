//! `antnav drive`: drive the simulated robot with a constant command.

use std::process::ExitCode;

/// Flags of `antnav drive`.
#[derive(Debug, clap::Args)]
pub struct DriveArgs {}

/// Runs `antnav drive`.
pub fn run(_args: &DriveArgs) -> anyhow::Result<ExitCode> {
    anyhow::bail!("the simulator is not part of this build yet")
}
