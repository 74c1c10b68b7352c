//! `embody lbd demo`: the whole method on a seeded synthetic set, end to end.

use std::fmt::Write as _;
use std::path::PathBuf;

use anyhow::Context as _;
use clap::Args;
use embody_lbd::{
    IdealReproduction, SyntheticSettings, Task, write_atomically, write_demonstration_folder,
};
use rand::SeedableRng;
use serde_json::json;

use super::Output;
use super::align::AlignmentOptions;
use super::args::ModelOptions;
use super::reproduce::{ReproductionOptions, distance_text};
use super::train::train_with;
use embody::mission::report::k_table_text;

/// `embody lbd demo [--seed 1] [--demos 8] [--trials 3] [--out DIR]`.
#[derive(Args)]
pub struct DemoArgs {
    /// Seed of the synthetic demonstrations and of the new object and box positions.
    #[arg(long, default_value_t = 1)]
    demo_seed: u64,
    /// Number of demonstrations.
    #[arg(long, default_value_t = 8)]
    demos: usize,
    /// Reproductions for new object and box positions.
    #[arg(long, default_value_t = 3)]
    trials: usize,
    #[command(flatten)]
    alignment: AlignmentOptions,
    #[command(flatten)]
    model: ModelOptions,
    #[command(flatten)]
    reproduction: ReproductionOptions,
    /// Folder to write everything to: demos/, aligned/, dataset.csv, model.json, trials/.
    #[arg(long)]
    out: Option<PathBuf>,
}

pub fn run(args: DemoArgs) -> anyhow::Result<Output> {
    let DemoArgs {
        demo_seed,
        demos: count,
        trials,
        alignment,
        model: model_options,
        reproduction,
        out,
    } = args;
    let synthetic = SyntheticSettings {
        demonstrations: count,
        seed: demo_seed,
        ..SyntheticSettings::default()
    };
    let demos = synthetic.demonstrations()?;
    let samples: usize = demos.iter().map(|d| d.len()).sum();
    let training = train_with(Task::grab_and_place(), &demos, &alignment, &model_options)?;
    let model = &training.model;
    let selection = &model.selection;

    let mut text = format!(
        "{count} synthetic demonstrations ({samples} samples at 100 Hz), aligned onto `{}` ({} samples)\n\n",
        model.provenance.reference, model.aligned_length
    );
    text.push_str(&k_table_text(&selection.table, selection.k));
    let _ = writeln!(text, "K = {}\n", selection.k);
    let _ = writeln!(
        text,
        "{:>5}  {:>22}  {:>22}  {:>10}  {:>10}  result",
        "trial", "object p_o", "box p_f", "grasp", "release"
    );

    if let Some(dir) = &out {
        write_demonstration_folder(&dir.join("demos"), &demos)?;
        write_demonstration_folder(&dir.join("aligned"), &training.alignment.demonstrations)?;
        write_atomically(
            &dir.join("dataset.csv"),
            training.dataset.to_csv().as_bytes(),
        )?;
        model.write(&dir.join("model.json"))?;
        std::fs::create_dir_all(dir.join("trials"))?;
    }

    // New positions, drawn from the same regions but not from the demonstrations' seed.
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(demo_seed.wrapping_add(1000));
    let mut results = Vec::new();
    for trial in 1..=trials {
        let setup = synthetic.random_setup(&mut rng);
        let run = IdealReproduction::run(
            model,
            &[setup.object, setup.goal],
            Some(setup.start),
            reproduction.settings(),
        )?;
        if let Some(dir) = &out {
            let file = dir.join("trials").join(format!("{trial}.csv"));
            run.write_csv(model, &file)
                .with_context(|| format!("writing {}", file.display()))?;
        }
        // Grab-and-place's two events: the grasp, then the release.
        let o = &run.outcome(model);
        let error = |event: usize| distance_text(o.event_errors_m.get(event).copied().flatten());
        let point = |p: nalgebra::Point3<f64>| format!("{:.3},{:.3},{:.3}", p.x, p.y, p.z);
        let _ = writeln!(
            text,
            "{trial:>5}  {:>22}  {:>22}  {:>10}  {:>10}  {}",
            point(setup.object),
            point(setup.goal),
            error(0),
            error(1),
            if o.success { "success" } else { "FAILED" }
        );
        results.push(json!({
            "trial": trial,
            "p_o": [setup.object.x, setup.object.y, setup.object.z],
            "p_f": [setup.goal.x, setup.goal.y, setup.goal.z],
            "outcome": o,
        }));
    }
    let successes = results
        .iter()
        .filter(|r| r["outcome"]["success"] == true)
        .count();
    let _ = writeln!(text, "\n{successes}/{trials} reproductions succeeded");
    if let Some(dir) = &out {
        let _ = writeln!(text, "written to {}", dir.display());
    }
    Ok(Output {
        text,
        failure: None,
        json: json!({
            "k": selection.k,
            "criterion": selection.criterion,
            "table": selection.table,
            "trials": results,
            "successes": successes,
        }),
    })
}
