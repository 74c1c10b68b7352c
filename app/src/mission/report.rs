//! The mission's report: the table printed, the numbers as one JSON object, and the report
//! folder. The thesis's grab-and-place gets the thesis's report (the K table, the trials with
//! the object's and the box's places, the plots); another task one line per trial with every
//! frame's place.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use embody_lbd::{SweepRow, Task, write_atomically};
use serde::Serialize;
use serde_json::json;

use super::demo::{DemoError, DemoRun, FailureCause, FramePosition, point_text};
use super::plots;

/// Whether `run` is of the thesis's task, which gets the thesis's report.
fn is_thesis(run: &DemoRun) -> bool {
    run.settings.task == Task::grab_and_place()
}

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

/// What `embody demo` prints: for the thesis's task the demonstrations, the K table, one line
/// per trial and the rate; for another, one line per trial.
pub fn text(run: &DemoRun) -> String {
    if is_thesis(run) {
        thesis_text(run)
    } else {
        task_text(run)
    }
}

fn thesis_text(run: &DemoRun) -> String {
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
            t.closest_to_first_grasp_m() * 1e3,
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

/// The run as a table for the terminal: a task other than the thesis's.
fn task_text(run: &DemoRun) -> String {
    let mut out = format!(
        "task {}: {} demonstrations, K = {}, {}/{} reproductions succeeded\n",
        run.settings.task.name(),
        run.demos.len(),
        run.training.model.selection.k,
        run.successes(),
        run.trials.len()
    );
    for t in &run.trials {
        let frames: Vec<String> = t
            .frames
            .iter()
            .map(|f| format!("{} {}", f.name, point_text(f.position.into())))
            .collect();
        let closest: Vec<String> = t
            .closest_to_grasp_m
            .iter()
            .map(|m| format!("{:.1}", m * 1e3))
            .collect();
        let _ = writeln!(
            out,
            "trial {:>2}  {}  closest to each grasp {} mm  {}",
            t.trial,
            frames.join("  "),
            closest.join("/"),
            t.failure.as_deref().unwrap_or("success")
        );
    }
    let _ = writeln!(
        out,
        "wall time: demonstrations {:.1} s, training {:.1} s, reproductions {:.1} s; robot time {:.1} s",
        run.times.demonstrations_secs,
        run.times.training_secs,
        run.times.reproductions_secs,
        run.times.robot_secs
    );
    out
}

/// A demonstration in the thesis's JSON.
#[derive(Serialize)]
struct ThesisDemo<'a> {
    demo: usize,
    object: [f64; 3],
    r#box: [f64; 3],
    mcap: &'a Path,
    csv: &'a Path,
    samples: usize,
    duration_secs: f64,
    attempts: usize,
}

/// A demonstration in another task's JSON.
#[derive(Serialize)]
struct TaskDemo<'a> {
    demo: usize,
    frames: &'a [FramePosition],
    csv: &'a Path,
    samples: usize,
    duration_secs: f64,
    attempts: usize,
}

/// A reproduction in another task's JSON.
#[derive(Serialize)]
struct TaskTrial<'a> {
    trial: usize,
    frames: &'a [FramePosition],
    failure: Option<&'a str>,
    steps: usize,
    grasps: usize,
    releases: usize,
    closest_to_grasp_m: &'a [f64],
    secs: f64,
}

/// The numbers as one JSON object: for the thesis's task with the K table, the box and the
/// area; for another with the task's name and every frame's place.
pub fn json(run: &DemoRun) -> serde_json::Value {
    if is_thesis(run) {
        thesis_json(run)
    } else {
        task_json(run)
    }
}

fn task_json(run: &DemoRun) -> serde_json::Value {
    let demos: Vec<TaskDemo<'_>> = run
        .demos
        .iter()
        .map(|d| TaskDemo {
            demo: d.demo,
            frames: &d.frames,
            csv: &d.csv,
            samples: d.samples,
            duration_secs: d.duration_secs,
            attempts: d.attempts,
        })
        .collect();
    let trials: Vec<TaskTrial<'_>> = run
        .trials
        .iter()
        .map(|t| TaskTrial {
            trial: t.trial,
            frames: &t.frames,
            failure: t.failure.as_deref(),
            steps: t.steps,
            grasps: t.grasps,
            releases: t.releases,
            closest_to_grasp_m: &t.closest_to_grasp_m,
            secs: t.secs,
        })
        .collect();
    json!({
        "task": run.settings.task.name(),
        "seed": run.settings.seed,
        "k": run.training.model.selection.k,
        "demos": demos,
        "trials": trials,
        "successes": run.successes(),
        "times": run.times,
    })
}

fn thesis_json(run: &DemoRun) -> serde_json::Value {
    let selection = &run.training.model.selection;
    let demos: Vec<ThesisDemo<'_>> = run
        .demos
        .iter()
        .map(|d| ThesisDemo {
            demo: d.demo,
            object: d.object,
            r#box: d.r#box,
            mcap: &d.mcap,
            csv: &d.csv,
            samples: d.samples,
            duration_secs: d.duration_secs,
            attempts: d.attempts,
        })
        .collect();
    json!({
        "demos": demos,
        "k": selection.k,
        "criterion": selection.criterion,
        "table": selection.table,
        "trials": run.trials,
        "successes": run.successes(),
        "success_rate": run.success_rate(),
        "box": [run.box_bottom.x, run.box_bottom.y, run.box_bottom.z],
        "area": run.settings.placing,
        "seed": run.settings.seed,
        "times": run.times,
    })
}

/// Writes the report folder `dir`: `report.json` and `report.md`; for the thesis's task the PNG
/// plots too, and `report.md` has the K table, the trials and the plots (for another, the
/// table). Returns the files written.
pub fn write(run: &DemoRun, dir: &Path) -> Result<Vec<PathBuf>, DemoError> {
    std::fs::create_dir_all(dir).map_err(|e| DemoError::io(dir, &e))?;
    let mut written = if is_thesis(run) {
        plots::write_all(run, dir)?
    } else {
        Vec::new()
    };
    let json_path = dir.join("report.json");
    let json_text =
        serde_json::to_string_pretty(&json(run)).map_err(|e| DemoError::io(&json_path, &e))?;
    write_atomically(&json_path, json_text.as_bytes())
        .map_err(|e| DemoError::io(&json_path, &e))?;
    written.push(json_path);
    let md_path = dir.join("report.md");
    let md = if is_thesis(run) {
        markdown(run, &written)
    } else {
        format!("```\n{}```\n", task_text(run))
    };
    write_atomically(&md_path, md.as_bytes()).map_err(|e| DemoError::io(&md_path, &e))?;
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
            t.closest_to_first_grasp_m() * 1e3,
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
