//! `embody export lerobot RECORDINGS... --out DIR`: session recordings as a LeRobot dataset
//! (v3.0), one episode per recording, appended when `DIR` holds one already.

use std::path::PathBuf;

use clap::{Args, Subcommand};
use embody_robot::{ExportOptions, export_lerobot};

/// `embody export`.
#[derive(Args)]
pub struct ExportArgs {
    #[command(subcommand)]
    format: ExportFormat,
}

#[derive(Subcommand)]
enum ExportFormat {
    /// A LeRobot dataset (v3.0, as `lerobot` 0.6 reads it): Parquet tables, an H.264 MP4 per
    /// camera.
    Lerobot(LerobotArgs),
}

/// `embody export lerobot`.
#[derive(Args)]
struct LerobotArgs {
    /// The session recordings (MCAP), one episode each.
    #[arg(required = true)]
    recordings: Vec<PathBuf>,
    /// The dataset folder: made, or appended to.
    #[arg(long)]
    out: PathBuf,
    /// Frames per second; the recordings must give as many states and images.
    #[arg(long, default_value_t = ExportOptions::default().fps)]
    fps: u32,
    /// The task of every episode; by default each recording's own.
    #[arg(long)]
    task: Option<String>,
}

/// Runs the export and says what the dataset holds now.
pub fn run(args: ExportArgs) -> anyhow::Result<()> {
    let ExportFormat::Lerobot(args) = args.format;
    let options = ExportOptions {
        fps: args.fps,
        task: args.task,
        ..ExportOptions::default()
    };
    let exported = export_lerobot(&args.recordings, &args.out, &options)?;
    for (recording, episode, frames) in &exported.episodes {
        println!(
            "{}: episode {episode}, {frames} frames",
            recording.display()
        );
    }
    println!(
        "{}: {} episodes, {} frames at {} fps",
        exported.dir.display(),
        exported.total_episodes,
        exported.total_frames,
        options.fps
    );
    Ok(())
}
