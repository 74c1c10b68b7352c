//! `embody doctor [--json]`: what this machine offers, each item with its reason when missing.

use std::path::PathBuf;

use clap::Args;
use embody::baxter_meshes::shared_dir;

/// `embody doctor`.
#[derive(Args)]
pub struct DoctorArgs {
    /// Print one JSON object instead of lines.
    #[arg(long)]
    json: bool,
    /// Baxter's upstream description [default: $EMBODY_SHARED/baxter, else ../shared/baxter].
    #[arg(long)]
    baxter_dir: Option<PathBuf>,
}

/// Probes and prints.
pub fn run(args: DoctorArgs) -> anyhow::Result<()> {
    let DoctorArgs { json, baxter_dir } = args;
    let baxter_dir =
        baxter_dir.or_else(|| Some(shared_dir().join("baxter")).filter(|d| d.is_dir()));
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
