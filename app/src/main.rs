//! `embody`: the operator workstation and its command-line tools.

mod lbd;

use clap::{Parser, Subcommand};

/// Embody: teach a Baxter by demonstration.
#[derive(Parser)]
#[command(version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Learning by demonstration: align, train, reproduce, and a synthetic end-to-end demo.
    Lbd(lbd::LbdArgs),
}

fn main() -> anyhow::Result<()> {
    tracing_subscriber::fmt()
        .with_env_filter(
            tracing_subscriber::EnvFilter::try_from_default_env()
                .unwrap_or_else(|_| tracing_subscriber::EnvFilter::new("info")),
        )
        .with_writer(std::io::stderr)
        .init();
    let Cli { command } = Cli::parse();
    match command {
        Command::Lbd(args) => lbd::run(args),
    }
}
