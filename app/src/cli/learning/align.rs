//! `embody lbd align`.

use std::fmt::Write as _;
use std::path::PathBuf;

use anyhow::Context as _;
use clap::{Args, ValueEnum};
use embody_lbd::{AlignmentMethod, Task, write_demonstration_folder};
use serde_json::json;

use super::Output;
use super::args::ReadOptions;

/// How to align (`--method`).
#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum MethodArg {
    /// Dynamic time warping on hand position and gripper.
    Dtw,
    /// Dynamic time warping on the hand seen from where it next closes or opens, and gripper.
    DtwToNextEvent,
    /// Segmentation at every gripper event (each close and open, every arm, in order).
    Events,
}

/// The alignment options shared by `align` and `train`.
#[derive(Args, Clone, Debug)]
pub struct AlignmentOptions {
    /// Alignment method; default the task's (its file's `alignment`, else `dtw`).
    #[arg(long, value_enum)]
    pub method: Option<MethodArg>,
    /// Sakoe-Chiba band for DTW, as a fraction of the longer demonstration (e.g. 0.1).
    #[arg(long)]
    pub band: Option<f64>,
    /// Name of the reference demonstration (file stem); default the one of median length.
    #[arg(long)]
    pub reference: Option<String>,
}

impl AlignmentOptions {
    /// The method these options name, `task`'s where they name none.
    pub fn method(&self, task: &Task) -> anyhow::Result<AlignmentMethod> {
        if let Some(b) = self.band
            && !(b.is_finite() && b >= 0.0)
        {
            anyhow::bail!("--band must be a non-negative fraction, got {b}");
        }
        let named = match self.method {
            Some(MethodArg::Dtw) => AlignmentMethod::Dtw { band: None },
            Some(MethodArg::DtwToNextEvent) => AlignmentMethod::DtwToNextEvent { band: None },
            Some(MethodArg::Events) => AlignmentMethod::GripperEvents,
            None => task.alignment(),
        };
        match (named, self.band) {
            (method, None) => Ok(method),
            (AlignmentMethod::Dtw { .. }, band) => Ok(AlignmentMethod::Dtw { band }),
            (AlignmentMethod::DtwToNextEvent { .. }, band) => {
                Ok(AlignmentMethod::DtwToNextEvent { band })
            }
            (AlignmentMethod::GripperEvents, Some(_)) => {
                anyhow::bail!("--band applies to DTW only")
            }
        }
    }

    /// Index of the reference among `names`, when one is named.
    pub fn reference_index(&self, names: &[&str]) -> anyhow::Result<Option<usize>> {
        self.reference
            .as_deref()
            .map(|r| {
                names
                    .iter()
                    .position(|n| *n == r)
                    .with_context(|| format!("no demonstration named `{r}`"))
            })
            .transpose()
    }
}

/// `embody lbd align DIR [--method dtw|dtw-to-next-event|events] [--band F] --out DIR`.
#[derive(Args)]
pub struct AlignArgs {
    /// Folder of demonstration CSV files.
    dir: PathBuf,
    #[command(flatten)]
    read: ReadOptions,
    #[command(flatten)]
    alignment: AlignmentOptions,
    /// Folder to write the aligned demonstrations to (same file names).
    #[arg(long)]
    out: PathBuf,
}

pub fn run(args: AlignArgs) -> anyhow::Result<Output> {
    let AlignArgs {
        dir,
        read,
        alignment,
        out,
    } = args;
    let task = read.task.task()?;
    let demos = read.read_folder(&task, &dir)?;
    let names: Vec<&str> = demos.iter().map(|d| d.name()).collect();
    let reference = alignment.reference_index(&names)?;
    let aligned = embody_lbd::align(&demos, alignment.method(&task)?, reference)?;
    write_demonstration_folder(&out, &aligned.demonstrations)?;

    let reference_name = names[aligned.reference];
    let mut text = format!(
        "aligned {} demonstrations onto `{reference_name}` ({} samples), written to {}\n",
        demos.len(),
        aligned.demonstrations[aligned.reference].len(),
        out.display()
    );
    let mut rows = Vec::new();
    for (demo, cost) in demos.iter().zip(&aligned.costs) {
        let _ = writeln!(
            text,
            "  {:>12}  {:>6} samples  cost {cost:.3}",
            demo.name(),
            demo.len()
        );
        rows.push(json!({"name": demo.name(), "samples": demo.len(), "cost": cost}));
    }
    Ok(Output {
        text,
        failure: None,
        json: json!({
            "reference": reference_name,
            "length": aligned.demonstrations[aligned.reference].len(),
            "out": out,
            "demonstrations": rows,
        }),
    })
}
