//! The mission's report: the table printed, the numbers as one JSON object, and the report
//! folder (the K table and the trials as Markdown, the JSON, the plots).

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use embody_lbd::{SweepRow, write_atomically};
use serde_json::json;

use super::demo::{DemoError, DemoRun, FailureCause, point_text};
use super::plots;

/// The K table as text: log-likelihood, AIC, BIC, leave-one-out error and fit time per K, the
/// chosen one marked.
pub fn k_table_text(rows: &[SweepRow], chosen: usize) -> String {
    let mut text = format!(
        "{:>3} {:>14} {:>14} {:>14} {:>10} {:>9}\n",
        "K", "loglik", "AIC", "BIC", "LOO [m]", "fit [ms]"
    );
    for r in rows {
        let loo = r.loo.map_or("-".to_owned(), |l| format!("{l:.4}"));
        let mark = if r.k == chosen { " <" } else { "" };
        let _ = writeln!(
            text,
            "{:>3} {:>14.1} {:>14.1} {:>14.1} {:>10} {:>9.1}{mark}",
            r.k, r.log_likelihood, r.aic, r.bic, loo, r.fit_ms
        );
    }
    text
}

/// What `embody demo` prints: the demonstrations, the K table, one line per trial, the rate.
pub fn text(run: &DemoRun) -> String {
    let selection = &run.training.model.selection;
    let samples: usize = run.demos.iter().map(|d| d.samples).sum();
    let mut text = format!(
        "{} demonstrations by the scripted operator through teleoperation ({samples} robot states, \
         recorded as MCAP and CSV), aligned onto `{}` ({} samples)\n\n",
        run.demos.len(),
        run.training.model.provenance.reference,
        run.training.model.aligned_length
    );
    text.push_str(&k_table_text(&selection.table, selection.k));
    let _ = writeln!(
        text,
        "K = {} ({})\n",
        selection.k,
        selection
            .criterion
            .map_or("given".to_owned(), |c| format!("{c:?}"))
    );
    let _ = writeln!(
        text,
        "{:>5}  {:>19}  {:>19}  {:>6}  {:>9}  {:>6}  {:>8}  result",
        "trial", "object p_o [m]", "box p_f [m]", "steps", "near [mm]", "grasps", "releases"
    );
    for t in &run.trials {
        let _ = writeln!(
            text,
            "{:>5}  {:>19}  {:>19}  {:>6}  {:>9.1}  {:>6}  {:>8}  {}",
            t.trial,
            point_text(t.object.into()),
            point_text(t.r#box.into()),
            t.steps,
            t.closest_to_grasp_m * 1e3,
            t.grasps,
            t.releases,
            t.cause.map_or("success".to_owned(), |c| format!(
                "FAILED: {}",
                c.describe()
            ))
        );
    }
    let _ = writeln!(
        text,
        "\n{}/{} reproductions succeeded ({:.0} %)",
        run.successes(),
        run.trials.len(),
        run.success_rate() * 100.0
    );
    let times = &run.times;
    let _ = writeln!(
        text,
        "wall time: demonstrations {:.1} s, training {:.1} s, reproductions {:.1} s; \
         robot time ({}) {:.1} s",
        times.demonstrations_secs,
        times.training_secs,
        times.reproductions_secs,
        // Over ROS the session's clock is the wall clock.
        if run.settings.ros.is_some() {
            "real time over ROS"
        } else {
            "lockstep clock"
        },
        times.robot_secs
    );
    text
}

/// The numbers as one JSON object.
pub fn json(run: &DemoRun) -> serde_json::Value {
    let selection = &run.training.model.selection;
    json!({
        "demos": run.demos,
        "k": selection.k,
        "criterion": selection.criterion,
        "table": selection.table,
        "trials": run.trials,
        "successes": run.successes(),
        "success_rate": run.success_rate(),
        "box": [run.box_bottom.x, run.box_bottom.y, run.box_bottom.z],
        "area": run.settings.area,
        "seed": run.settings.seed,
        "times": run.times,
    })
}

/// Writes the report folder `dir`: `report.md` (the K table, the trials, the plots), `report.json`
/// and the PNG plots. Returns the files written.
pub fn write(run: &DemoRun, dir: &Path) -> Result<Vec<PathBuf>, DemoError> {
    std::fs::create_dir_all(dir).map_err(|e| io_error(dir, &e))?;
    let mut written = plots::write_all(run, dir)?;
    let json_path = dir.join("report.json");
    let json_text = serde_json::to_string_pretty(&json(run)).map_err(|e| DemoError::Io {
        path: json_path.clone(),
        reason: e.to_string(),
    })?;
    write_atomically(&json_path, json_text.as_bytes()).map_err(|e| io_error(&json_path, &e))?;
    written.push(json_path);
    let md_path = dir.join("report.md");
    write_atomically(&md_path, markdown(run, &written).as_bytes())
        .map_err(|e| io_error(&md_path, &e))?;
    written.push(md_path);
    Ok(written)
}

fn markdown(run: &DemoRun, files: &[PathBuf]) -> String {
    let selection = &run.training.model.selection;
    let mut md = format!(
        "# embody demo\n\n{} demonstrations, {} reproductions, seed {}: **{}/{} succeeded ({:.0} %)**, K = {}.\n\n## K table\n\n| K | log-likelihood | AIC | BIC | LOO [m] | fit [ms] |\n|---|---|---|---|---|---|\n",
        run.demos.len(),
        run.trials.len(),
        run.settings.seed,
        run.successes(),
        run.trials.len(),
        run.success_rate() * 100.0,
        selection.k,
    );
    for r in &selection.table {
        let k = if r.k == selection.k {
            format!("**{}**", r.k)
        } else {
            r.k.to_string()
        };
        let _ = writeln!(
            md,
            "| {k} | {:.1} | {:.1} | {:.1} | {} | {:.1} |",
            r.log_likelihood,
            r.aic,
            r.bic,
            r.loo.map_or("-".to_owned(), |l| format!("{l:.4}")),
            r.fit_ms
        );
    }
    md.push_str("\n## Trials\n\n`near`: the hand's closest approach to the grasp spot.\n\n| trial | object p_o [m] | steps | near [mm] | grasps | releases | result |\n|---|---|---|---|---|---|---|\n");
    for t in &run.trials {
        let _ = writeln!(
            md,
            "| {} | {} | {} | {:.1} | {} | {} | {} |",
            t.trial,
            point_text(t.object.into()),
            t.steps,
            t.closest_to_grasp_m * 1e3,
            t.grasps,
            t.releases,
            t.cause.map_or("success", FailureCause::describe)
        );
    }
    md.push_str("\n## Plots\n\n");
    for file in files {
        if let Some(name) = file.file_name().and_then(|n| n.to_str())
            && name.ends_with(".png")
        {
            let _ = writeln!(md, "![{name}]({name})\n");
        }
    }
    md
}

pub(super) fn io_error(path: &Path, e: &dyn std::fmt::Display) -> DemoError {
    DemoError::Io {
        path: path.to_owned(),
        reason: e.to_string(),
    }
}
