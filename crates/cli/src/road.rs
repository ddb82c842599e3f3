//! `envsim` subcommands of this module (being built: see its issue).

/// Arguments (being built).
#[derive(Debug, clap::Args)]
pub struct RoadArgs {}

/// Not built yet: this subcommand belongs to an open issue.
pub fn run_road(_args: RoadArgs) -> anyhow::Result<()> {
    anyhow::bail!("this subcommand is not built yet")
}
