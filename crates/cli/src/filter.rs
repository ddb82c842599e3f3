//! `envsim` subcommands of this module (being built: see its issue).

/// Arguments (being built).
#[derive(Debug, clap::Args)]
pub struct FilterArgs {}

/// Not built yet: this subcommand belongs to an open issue.
pub fn run(_args: FilterArgs) -> anyhow::Result<()> {
    anyhow::bail!("this subcommand is not built yet")
}
