//! `embody lbd …`: the learning-by-demonstration tools on files.

mod align;
pub(crate) mod args;
mod demo;
mod reproduce;
mod train;

use clap::{Args, Subcommand};

/// Arguments of `embody lbd`.
#[derive(Args)]
pub struct LbdArgs {
    /// Print one JSON object instead of text.
    #[arg(long, global = true)]
    json: bool,
    #[command(subcommand)]
    command: LbdCommand,
}

#[derive(Subcommand)]
enum LbdCommand {
    /// Align a folder of demonstrations in time and write them in the same CSV layout.
    Align(align::AlignArgs),
    /// Train a model on a folder of demonstrations and write it as JSON.
    Train(train::TrainArgs),
    /// Reproduce a model for new object and box positions against an ideal follower.
    Reproduce(reproduce::ReproduceArgs),
    /// Generate synthetic demonstrations, train, and reproduce for new positions.
    Demo(demo::DemoArgs),
}

/// Runs an `embody lbd` command.
pub fn run(args: LbdArgs) -> anyhow::Result<()> {
    let LbdArgs { json, command } = args;
    let output = match command {
        LbdCommand::Align(args) => align::run(args)?,
        LbdCommand::Train(args) => train::run(args)?,
        LbdCommand::Reproduce(args) => reproduce::run(args)?,
        LbdCommand::Demo(args) => demo::run(args)?,
    };
    output.print(json)
}

/// What a command prints: text for people, or one JSON object.
pub struct Output {
    text: String,
    json: serde_json::Value,
    /// Set when the command ran but its outcome failed: printed as the error, so the exit code
    /// is not 0.
    failure: Option<String>,
}

impl Output {
    fn print(self, json: bool) -> anyhow::Result<()> {
        if json {
            println!("{}", serde_json::to_string(&self.json)?);
        } else {
            print!("{}", self.text);
        }
        match self.failure {
            Some(failure) => Err(anyhow::anyhow!(failure)),
            None => Ok(()),
        }
    }
}
