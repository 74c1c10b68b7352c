//! `embody`: the operator workstation and its command-line tools.

mod lbd;
mod robot_cli;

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
    /// The simulated Baxter as a ROS node, with Baxter's topics, types and rates.
    Sim(robot_cli::SimArgs),
    /// Record robot states (MCAP and the demonstration CSV) until Ctrl-C.
    Record(robot_cli::RecordArgs),
    /// Reproduce a learned task on the robot; Ctrl-C stops and the arm holds.
    Reproduce(robot_cli::ReproduceArgs),
    /// Put every detected object into the box, one sub-task after another.
    ClearTable(robot_cli::ClearTableArgs),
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
        Command::Sim(args) => robot_cli::sim(args),
        Command::Record(args) => robot_cli::record(args),
        Command::Reproduce(args) => robot_cli::reproduce(args),
        Command::ClearTable(args) => robot_cli::clear_table(args),
    }
}
