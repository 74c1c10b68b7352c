//! The command line: thin wrappers over the [`embody::workstation`] session (the robot commands)
//! and the learning tools on files.

mod doctor;
mod export;
mod learning;
mod mission;
mod recover;
mod robot;
mod workstation;

use clap::{Parser, Subcommand};

/// Embody: teach a Baxter by demonstration. With no command it opens the operator workstation on
/// the built-in simulated Baxter (or a real one with `--ros`).
#[derive(Parser)]
#[command(version, about, args_conflicts_with_subcommands = true)]
pub struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
    #[command(flatten)]
    workstation: workstation::WorkstationArgs,
}

#[derive(Subcommand)]
enum Command {
    /// The whole mission on the simulated Baxter: a scripted operator demonstrates through
    /// teleoperation, the session records and trains, reproductions with new object positions
    /// are judged.
    Demo(mission::DemoArgs),
    /// Experiments on the simulated Baxter through the mission's paths, as a Markdown report
    /// with plots: the success rate over randomised trials, the K sweep, reproduction timing.
    Experiments(mission::ExperimentsArgs),
    /// Learning by demonstration: align, train, reproduce, and a synthetic end-to-end demo.
    Lbd(learning::LbdArgs),
    /// The simulated Baxter as a ROS node, with Baxter's topics, types and rates.
    Sim(robot::SimArgs),
    /// Record robot states (MCAP and the demonstration CSV) until Ctrl-C.
    Record(robot::RecordArgs),
    /// Reproduce a learned task on the robot; Ctrl-C stops and the arm holds.
    Reproduce(robot::ReproduceArgs),
    /// Put every detected object into the box, one sub-task after another.
    ClearTable(robot::ClearTableArgs),
    /// What this machine offers: a display, the GPU, the OpenXR runtime and headset (a session
    /// is run for two seconds), Baxter's meshes.
    Doctor(doctor::DoctorArgs),
    /// Make a recording that was cut off whole again (its MCAP summary, index and footer).
    Recover(recover::RecoverArgs),
    /// Export recordings for other tools: `lerobot`, a LeRobot dataset.
    Export(export::ExportArgs),
    /// Open the workstation with a recording (MCAP) to play back in every panel.
    Replay(workstation::ReplayArgs),
}

impl Cli {
    /// Runs the command.
    pub fn run(self) -> anyhow::Result<()> {
        let Some(command) = self.command else {
            return workstation::run(&self.workstation);
        };
        match command {
            Command::Demo(args) => mission::demo(args),
            Command::Experiments(args) => mission::experiments(args),
            Command::Lbd(args) => learning::run(args),
            Command::Sim(args) => robot::sim(args),
            Command::Record(args) => robot::record(args),
            Command::Reproduce(args) => robot::reproduce(args),
            Command::ClearTable(args) => robot::clear_table(args),
            Command::Doctor(args) => doctor::run(args),
            Command::Recover(args) => recover::run(args),
            Command::Export(args) => export::run(args),
            Command::Replay(args) => workstation::replay(&args),
        }
    }
}
