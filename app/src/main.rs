//! `embody`: the operator workstation and its command-line tools.

use clap::Parser;

/// Embody: teach a Baxter by demonstration.
#[derive(Parser)]
#[command(version, about)]
struct Cli {}

fn main() -> anyhow::Result<()> {
    let Cli {} = Cli::parse();
    Ok(())
}
