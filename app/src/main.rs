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
    /// What this machine offers: a display, the GPU, the OpenXR runtime and headset (a session
    /// is run for two seconds), Baxter's meshes.
    Doctor {
        /// Print one JSON object instead of lines.
        #[arg(long)]
        json: bool,
        /// Baxter's upstream description [default: $EMBODY_SHARED/baxter, else ../shared/baxter].
        #[arg(long)]
        baxter_dir: Option<std::path::PathBuf>,
    },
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
        Command::Doctor { json, baxter_dir } => doctor(json, baxter_dir),
    }
}

fn doctor(json: bool, baxter_dir: Option<std::path::PathBuf>) -> anyhow::Result<()> {
    let baxter_dir = baxter_dir.or_else(|| {
        let shared = std::env::var_os("EMBODY_SHARED").map_or_else(
            || std::path::PathBuf::from("../shared"),
            std::path::PathBuf::from,
        );
        Some(shared.join("baxter")).filter(|d| d.is_dir())
    });
    let report = embody_xr::doctor::probe(&embody_xr::doctor::DoctorOptions {
        baxter_dir,
        ..Default::default()
    });
    if json {
        println!("{}", serde_json::to_string(&report)?);
    } else {
        println!("{}", report.to_text());
    }
    Ok(())
}
