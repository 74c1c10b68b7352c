//! `embody lbd train`.

use std::fmt::Write as _;
use std::path::PathBuf;

use clap::Args;
use embody::mission::report::k_table_text;
use embody_lbd::{Task, Training, TrainingSettings, train};
use serde_json::json;

use super::Output;
use super::align::AlignmentOptions;
use super::args::{ModelOptions, ReadOptions};

/// `embody lbd train DIR [--task FILE] [--k N | --k auto --criterion aic|bic|loo] [--k-max 10]
/// --out model.json`.
#[derive(Args)]
pub struct TrainArgs {
    /// Folder of demonstration CSV files (raw: they are aligned first).
    dir: PathBuf,
    #[command(flatten)]
    read: ReadOptions,
    #[command(flatten)]
    alignment: AlignmentOptions,
    #[command(flatten)]
    model: ModelOptions,
    /// The model file to write.
    #[arg(long)]
    out: PathBuf,
}

/// Trains on `demos` of `task` with the command-line options.
pub fn train_with(
    task: Task,
    demos: &[embody_lbd::Demonstration],
    alignment: &AlignmentOptions,
    model: &ModelOptions,
) -> anyhow::Result<Training> {
    let names: Vec<&str> = demos.iter().map(|d| d.name()).collect();
    let settings = TrainingSettings {
        alignment: alignment.method(&task)?,
        task,
        reference: alignment.reference_index(&names)?,
        k: model.k_choice(),
        em: model.em(),
        leave_one_out: !model.no_loo,
        folds: model.folds,
        fold_start: model.fold_start.into(),
        k_cap: model.k_cap,
        sweep_rows: model.sweep_rows.budget(),
        reduction: model.reduction(),
        ..TrainingSettings::default()
    };
    let training = train(demos, &settings)?;
    Ok(training)
}

pub fn run(args: TrainArgs) -> anyhow::Result<Output> {
    let TrainArgs {
        dir,
        read,
        alignment,
        model,
        out,
    } = args;
    let task = read.task.task()?;
    let demos = read.read_folder(&task, &dir)?;
    let training = train_with(task, &demos, &alignment, &model)?;
    training.model.write(&out)?;
    let selection = &training.model.selection;
    let criterion = selection.criterion;
    let mut text = k_table_text(&selection.table, selection.k);
    let reduction = training.model.reduction.as_ref().map(|r| &r.pca);
    if let Some(pca) = reduction {
        let _ = writeln!(
            text,
            "fitted in a reduced space: {} of {} spatial axes, {:.5} of their variance",
            pca.kept(),
            pca.columns().len(),
            pca.explained()
        );
    }
    let validation = training.model.provenance.validation;
    if let Some(validation) = validation {
        let _ = writeln!(text, "LOO column: {validation}");
    }
    let sweep_rows = training.model.provenance.sweep_rows;
    if let Some(rows) = sweep_rows {
        let _ = writeln!(text, "{}", rows.describe(selection.k));
    }
    if let (Some(edge), Some(criterion)) = (selection.edge, criterion) {
        let _ = writeln!(
            text,
            "{} was lowest at the largest K of 1..={}: {}",
            criterion.name(),
            model.k_max,
            edge.describe(criterion)
        );
    }
    let _ = writeln!(
        text,
        "K = {} ({}), {} demonstrations of {} aligned samples; model written to {}",
        selection.k,
        criterion.map_or("given".to_owned(), |c| format!("{c:?}")),
        demos.len(),
        training.model.aligned_length,
        out.display()
    );
    Ok(Output {
        text,
        failure: None,
        json: json!({
            "k": selection.k,
            "criterion": criterion,
            "table": selection.table,
            "reduced_axes": reduction.map(|pca| pca.kept()),
            "validation": validation,
            "sweep_rows": sweep_rows,
            "edge": selection.edge,
            "out": out,
        }),
    })
}
