//! `embody record FILE [--task FILE] [--p-o X,Y,Z] [--p-f X,Y,Z] [--frame NAME=X,Y,Z …]
//! [--rate 100] [--note TEXT] [--cameras head,right_hand]`: robot states to MCAP and the demonstration CSV until Ctrl-C (the arms are not
//! commanded, so Baxter's zero-gravity kinesthetic demonstrations count). The task's frames (the
//! object and the box by default) default to what the robot detects or knows.

use std::path::PathBuf;
use std::sync::atomic::Ordering;
use std::time::Duration;

use clap::Args;
use embody::workstation::RecordRequest;
use embody_robot::StreamedCameras;

use super::RobotTarget;
use crate::cli::learning::args::{FrameArg, PositionArg, TaskOption};

/// `embody record`.
#[derive(Args)]
pub struct RecordArgs {
    /// The MCAP file to write (the CSV goes beside it).
    file: PathBuf,
    /// The object's initial position (default: the first object the robot detects).
    #[arg(long = "p-o", allow_hyphen_values = true)]
    object: Option<PositionArg>,
    /// The box's position (default: where the robot knows it, in the simulator).
    #[arg(long = "p-f", allow_hyphen_values = true)]
    goal: Option<PositionArg>,
    /// A task frame's position, `NAME=X,Y,Z` (repeat for each frame to give).
    #[arg(long = "frame", value_name = "NAME=X,Y,Z", allow_hyphen_values = true)]
    frames: Vec<FrameArg>,
    #[command(flatten)]
    task: TaskOption,
    /// Samples per second.
    #[arg(long, default_value_t = 100.0)]
    rate: f64,
    /// The operator's note, kept in the recording's label (and exported with it).
    #[arg(long, default_value = "")]
    note: String,
    /// Which of Baxter's cameras to record, one or two of `head`, `left_hand` and `right_hand`
    /// (default: every camera the robot streams; with `--sim`, none but these are rendered).
    #[arg(long, value_name = "LIST")]
    cameras: Option<StreamedCameras>,
    #[command(flatten)]
    target: RobotTarget,
}

/// Records until Ctrl-C.
pub fn run(args: RecordArgs) -> anyhow::Result<()> {
    let RecordArgs {
        file,
        object,
        goal,
        frames,
        task,
        rate,
        note,
        cameras,
        target,
    } = args;
    let task = task.task()?;
    let stop = super::stop_on_ctrl_c()?;
    let session = target.session("/embody_record", false, cameras.as_ref())?;
    let recorded = session.start_recording(&RecordRequest {
        file,
        object: object.map(|p| p.0),
        goal: goal.map(|p| p.0),
        rate_hz: rate,
        task,
        frames: frames.into_iter().map(|f| (f.name, f.position)).collect(),
        note,
        cameras,
    })?;
    tracing::info!("recording; Ctrl-C stops");
    while !stop.load(Ordering::Relaxed) {
        std::thread::sleep(Duration::from_millis(50));
    }
    session.stop_recording()?;
    let recording = super::wait_for(&session, &stop, &recorded)?;
    println!(
        "{} samples (every state the robot sent), {} CSV rows at {rate} Hz: {} and {}",
        recording.samples,
        recording.rows,
        recording.mcap.display(),
        recording.csv.display()
    );
    let state_rate = if recording.duration_secs > 0.0 {
        (recording.samples.saturating_sub(1)) as f64 / recording.duration_secs
    } else {
        0.0
    };
    println!(
        "robot states over {:.1} s: {state_rate:.2} Hz, longest pause {:.1} ms, {} dropped",
        recording.duration_secs,
        recording.longest_pause_secs * 1e3,
        recording.dropped
    );
    for gap in &recording.gaps {
        println!("gap: {gap}");
    }
    // A demonstration with a hole must not be used unknowingly: say so, and fail.
    let mut faults = Vec::new();
    if !recording.gaps.is_empty() {
        faults.push(format!(
            "{} gap(s) in the robot's states",
            recording.gaps.len()
        ));
    }
    if recording.dropped > 0 {
        faults.push(format!("{} robot states dropped", recording.dropped));
    }
    if !faults.is_empty() {
        anyhow::bail!("the recording is incomplete: {}", faults.join(", "));
    }
    Ok(())
}
