//! `embody recover FILE.mcap`: a recording that was cut off (the recorder killed, the power
//! gone) made whole: the MCAP gets its summary, index and footer again (seeking readers such
//! as Foxglove's and `mcap info` refuse a file without them), the CSV beside it loses a last
//! line cut short. As `mcap recover` does.

use std::path::PathBuf;

use clap::Args;

/// `embody recover`.
#[derive(Args)]
pub struct RecoverArgs {
    /// The MCAP file (its CSV beside it is trimmed too).
    file: PathBuf,
}

/// Rewrites the file as a finished one.
pub fn run(args: RecoverArgs) -> anyhow::Result<()> {
    let recovered = embody_robot::recover(&args.file)?;
    if recovered.was_finished {
        println!(
            "{} was finished already: {} messages",
            args.file.display(),
            recovered.messages
        );
    } else {
        println!(
            "{}: {} messages kept, summary, index and footer written",
            args.file.display(),
            recovered.messages
        );
    }
    if let Some(cut) = recovered.csv_bytes_cut.filter(|cut| *cut > 0) {
        println!("the CSV's last line was cut short: {cut} bytes removed");
    }
    Ok(())
}
