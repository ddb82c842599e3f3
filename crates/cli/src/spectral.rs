//! `envsim` subcommands of this module (being built: see its issue).

/// Arguments (being built).
#[derive(Debug, clap::Args)]
pub struct PsdArgs {}

/// Not built yet: this subcommand belongs to an open issue.
pub fn run_psd(_args: PsdArgs) -> anyhow::Result<()> {
    anyhow::bail!("this subcommand is not built yet")
}

/// Arguments (being built).
#[derive(Debug, clap::Args)]
pub struct ClassifyArgs {}

/// Not built yet: this subcommand belongs to an open issue.
pub fn run_classify(_args: ClassifyArgs) -> anyhow::Result<()> {
    anyhow::bail!("this subcommand is not built yet")
}
