//! `embody record FILE --p-o X,Y,Z --p-f X,Y,Z [--rate 100]`: robot states to MCAP and the
//! demonstration CSV until Ctrl-C (the arms are not commanded, so Baxter's zero-gravity
//! kinesthetic demonstrations count).

use std::path::PathBuf;
use std::sync::atomic::Ordering;
use std::time::Duration;

use anyhow::Context as _;
use clap::Args;
use embody::pacer::Pacer;
use embody_robot::{Recorder, RecorderConfig};

use super::RobotTarget;
use crate::lbd::args::PositionArg;

/// `embody record`.
#[derive(Args)]
pub struct RecordArgs {
    /// The MCAP file to write (the CSV goes beside it).
    file: PathBuf,
    /// The object's initial position.
    #[arg(long = "p-o", allow_hyphen_values = true)]
    object: PositionArg,
    /// The box's position.
    #[arg(long = "p-f", allow_hyphen_values = true)]
    goal: PositionArg,
    /// Samples per second.
    #[arg(long, default_value_t = 100.0)]
    rate: f64,
    #[command(flatten)]
    target: RobotTarget,
}

/// Records until Ctrl-C.
pub fn run(args: RecordArgs) -> anyhow::Result<()> {
    let RecordArgs {
        file,
        object,
        goal,
        rate,
        target,
    } = args;
    let stop = super::stop_on_ctrl_c()?;
    let robot = super::connect(&target, "/embody_record", false)?;
    let recorder = Recorder::create(&file, RecorderConfig::new(object.0, goal.0))?;
    let period = Duration::try_from_secs_f64(1.0 / rate)
        .ok()
        .filter(|p| !p.is_zero())
        .context("--rate must be a positive number")?;
    tracing::info!(file = %file.display(), "recording; Ctrl-C stops");
    let mut pacer = Pacer::new(period);
    let mut last_stamp = None;
    while !stop.load(Ordering::Relaxed) {
        pacer.wait();
        if let Some(state) = robot.link.latest_state()
            && last_stamp != Some(state.stamp_secs)
        {
            last_stamp = Some(state.stamp_secs);
            recorder.record(&state)?;
        }
    }
    let recording = recorder.finish()?;
    println!(
        "{} samples: {} and {}",
        recording.samples,
        recording.mcap.display(),
        recording.csv.display()
    );
    Ok(())
}
