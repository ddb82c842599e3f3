//! `envsim` subcommands of this module (being built: see its issue).

/// Arguments (being built).
#[derive(Debug, clap::Args)]
pub struct SimulateArgs {}

/// Not built yet: this subcommand belongs to an open issue.
pub fn run_simulate(_args: SimulateArgs) -> anyhow::Result<()> {
    anyhow::bail!("this subcommand is not built yet")
}

/// Arguments (being built).
#[derive(Debug, clap::Args)]
pub struct ModesArgs {}

/// Not built yet: this subcommand belongs to an open issue.
pub fn run_modes(_args: ModesArgs) -> anyhow::Result<()> {
    anyhow::bail!("this subcommand is not built yet")
}

/// Arguments (being built).
#[derive(Debug, clap::Args)]
pub struct ParamsArgs {}

/// Not built yet: this subcommand belongs to an open issue.
pub fn run_params(_args: ParamsArgs) -> anyhow::Result<()> {
    anyhow::bail!("this subcommand is not built yet")
}
