//! `cargo xtask`: project automation. Builds the release binary and calls it.

fn main() -> anyhow::Result<()> {
    anyhow::bail!("no subcommand yet")
}
