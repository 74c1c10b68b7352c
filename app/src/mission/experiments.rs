//! `embody experiments`: experiments of the thesis and past it, rerun on the simulated Baxter
//! through the mission's paths ([`super::demo`]), each a section of a Markdown report with its
//! plots: the thesis's (a constant object and box with K = 6, the regression per task frame with
//! the reproductions in 3D, the gripper from time and from space, the K sweep with each K's
//! regression, the reproduction's timing per step, teleoperation's lag, clearing the table) and
//! past it (the success rate over N randomised trials with objects inside the demonstrated area
//! grown by 5 cm and start postures varied, the box moved too, a slow arm with adaptive and with
//! fixed timing at several speed ratios ([`slow_arm`]), the model from the MCAP recordings
//! against the one from the CSVs).

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use embody_lbd::write_atomically;
use plotters::prelude::*;
use serde::Serialize;
use serde_json::json;

use embody_lbd::{KChoice, RegressionOverTime, TrainingSettings, regression_over_time, spread_m};

use super::clear_table::{self, ClearTableRun};
use super::demo::{self, DemoError, DemoRun, DemoSettings, FailureCause, ObjectArea, point_text};
use super::gripper_trials::{self, GripperTrial};
use super::mcap_model::{self, McapAgreement};
use super::plots::{self, DEMO_COLOR, FAILURE_COLOR, SIZE, bounds, err, legend};
use super::regression::{self, BandWidth, GripEvents};
use super::regression_plots::{self, TALL};
use super::report::{self, io_error};
use super::slow_arm::{self, SlowArmRatio};
use super::teleop_lag::{self, TeleopLag};

/// Where the object stands in the constant-object section: the default scene's cube.
pub const CONSTANT_OBJECT_XY: [f64; 2] = [0.65, -0.20];

/// How far the reproductions' area reaches past the demonstrated one, on every side, metres.
pub const AREA_MARGIN_M: f64 = 0.05;

/// How far from the ready spot the start postures are varied, each axis, metres.
pub const START_SPREAD_M: f64 = 0.05;

/// Where the box's bottom centre is drawn when the box moves too: the default box's place
/// (0.55, -0.40) give or take 5 cm, clear of the objects' area.
pub const BOX_AREA: demo::ObjectArea = demo::ObjectArea {
    x_m: [0.50, 0.60],
    y_m: [-0.45, -0.38],
};

/// What to run.
#[derive(Clone, Debug)]
pub struct ExperimentSettings {
    /// Reproductions with the box moved too (demonstrations with the box moved, then new object
    /// and box positions), in the demonstrated areas. Default 20; 0 skips the section.
    pub box_trials: usize,
    /// Randomised reproductions. Default 50.
    pub trials: usize,
    /// Object positions reproduced on the slow arm at each speed ratio, each with adaptive and
    /// with fixed timing. Default 10; 0 skips the section.
    pub slow_trials: usize,
    /// The slow arm's speed ratios. Default [`slow_arm::SPEED_RATIOS`].
    pub slow_ratios: Vec<f64>,
    /// Demonstrations with the object and the box where they stand (the thesis's 7); 0 skips
    /// the section.
    pub constant_demos: usize,
    /// The mixture's K there (the thesis's 6).
    pub constant_k: usize,
    /// Reproductions of that model at the same place. Default 5.
    pub constant_trials: usize,
    /// Object positions reproduced with each gripper control. Default 10; 0 skips the section.
    pub gripper_trials: usize,
    /// Whether to measure teleoperation's lag. Default on.
    pub teleop: bool,
    /// Whether to clear a table of three objects. Default on.
    pub clear_table: bool,
    /// The mission underneath (demonstrations, seed, training, output folder).
    pub mission: DemoSettings,
}

impl ExperimentSettings {
    /// The defaults, writing to `out`.
    pub fn new(out: PathBuf) -> Self {
        Self {
            box_trials: 20,
            trials: 50,
            slow_trials: 10,
            slow_ratios: slow_arm::SPEED_RATIOS.to_vec(),
            constant_demos: 7,
            constant_k: 6,
            constant_trials: 5,
            gripper_trials: 10,
            teleop: true,
            clear_table: true,
            mission: DemoSettings::new(out),
        }
    }
}

/// One part of a step's computation over every step of every trial, milliseconds.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct PartTiming {
    /// Which part.
    pub part: &'static str,
    /// Mean.
    pub mean_ms: f64,
    /// Median.
    pub median_ms: f64,
    /// 99th percentile.
    pub p99_ms: f64,
    /// Largest.
    pub max_ms: f64,
}

/// What the experiments found.
#[derive(Debug)]
pub struct Experiments {
    /// The mission with its randomised trials.
    pub run: DemoRun,
    /// The slow arm's trials, per speed ratio.
    pub slow_arm: Vec<SlowArmRatio>,
    /// The mission with the box moved between tasks too, if run.
    pub box_moved: Option<DemoRun>,
    /// The step timing per part (state read, policy, IK, command, the whole step).
    pub timing: Vec<PartTiming>,
    /// Steps timed.
    pub steps_timed: usize,
    /// The constant object and box, if run, with its regression on time.
    pub constant: Option<(DemoRun, RegressionOverTime)>,
    /// The main run's regression on time, and the demonstrations' mean grasp and release.
    pub regression: RegressionOverTime,
    /// When the main run's demonstrations grasped and released.
    pub events: Option<GripEvents>,
    /// Each task frame's band width there.
    pub bands: Vec<BandWidth>,
    /// The main run's hand regression for each K of its sweep.
    pub per_k: Vec<(usize, RegressionOverTime)>,
    /// The gripper controls' trials.
    pub gripper: Vec<GripperTrial>,
    /// Teleoperation's lag, if measured.
    pub teleop: Option<TeleopLag>,
    /// Clearing the table, if run.
    pub clear_table: Option<ClearTableRun>,
    /// The main run's model from its MCAP recordings against the one from its CSVs.
    pub mcap: McapAgreement,
}

/// Runs the experiments; `progress` hears a line per step.
pub fn run(
    settings: ExperimentSettings,
    progress: &dyn Fn(&str),
) -> Result<Experiments, DemoError> {
    let ExperimentSettings {
        box_trials,
        trials,
        slow_trials,
        slow_ratios,
        constant_demos,
        constant_k,
        constant_trials,
        gripper_trials,
        teleop,
        clear_table,
        mission,
    } = settings;
    let constant = (constant_demos > 0)
        .then(|| {
            progress("a constant object and box");
            let spot = ObjectArea::point(CONSTANT_OBJECT_XY[0], CONSTANT_OBJECT_XY[1]);
            let run = demo::run(
                DemoSettings {
                    demos: constant_demos,
                    trials: constant_trials,
                    area: spot,
                    trial_area: spot,
                    box_area: None,
                    seed: mission.seed.wrapping_add(6),
                    out: mission.out.join("constant"),
                    training: TrainingSettings {
                        k: KChoice::Fixed(constant_k),
                        leave_one_out: false,
                        ..mission.training.clone()
                    },
                    ..mission.clone()
                },
                progress,
            )?;
            let over_time = regression_over_time(&run.training.model, &run.training.model.gmm)?;
            Ok::<_, DemoError>((run, over_time))
        })
        .transpose()?;
    let box_moved = (box_trials > 0)
        .then(|| {
            progress("the box moved too");
            demo::run(
                DemoSettings {
                    trials: box_trials,
                    box_area: Some(BOX_AREA),
                    seed: mission.seed.wrapping_add(2),
                    out: mission.out.join("box_moved"),
                    ..mission.clone()
                },
                progress,
            )
        })
        .transpose()?;
    let mission = DemoSettings {
        trials,
        trial_area: mission.area.grown(AREA_MARGIN_M),
        ready_spread_m: START_SPREAD_M,
        ..mission
    };
    let run = demo::run(mission, progress)?;
    let steps: Vec<_> = run.trials.iter().flat_map(|t| t.timings.iter()).collect();
    let part = |part: &'static str, of: &dyn Fn(&crate::workstation::StepTiming) -> f64| {
        let mut ms: Vec<f64> = steps.iter().map(|t| of(t) * 1e3).collect();
        ms.sort_by(f64::total_cmp);
        let at = |q: f64| {
            ms.get(((ms.len() as f64 - 1.0) * q).round() as usize)
                .copied()
                .unwrap_or(0.0)
        };
        PartTiming {
            part,
            mean_ms: if ms.is_empty() {
                0.0
            } else {
                ms.iter().sum::<f64>() / ms.len() as f64
            },
            median_ms: at(0.5),
            p99_ms: at(0.99),
            max_ms: ms.last().copied().unwrap_or(0.0),
        }
    };
    let timing = vec![
        part("state read", &|t| t.state_read_secs),
        part("policy (GMR, controller, gripper)", &|t| t.policy_secs),
        part("IK", &|t| t.ik_secs),
        part("safety and send", &|t| t.command_secs),
        part("whole step", &|t| t.total_secs()),
    ];
    let slow_arm = slow_arm::run(&run, &slow_ratios, slow_trials, progress)?;
    progress("the model from the MCAP recordings");
    let mcap = mcap_model::compare(&run, &run.settings.out.join("from_mcap"))?;
    let model = &run.training.model;
    let over_time = regression_over_time(model, &model.gmm)?;
    let events = regression::grip_events(&run.training.dataset);
    let bands = events.map_or_else(Vec::new, |e| regression::band_widths(model, &over_time, e));
    let per_k = model
        .selection
        .table
        .iter()
        .zip(&run.training.mixtures)
        .map(|(row, gmm)| Ok((row.k, regression_over_time(model, gmm)?)))
        .collect::<Result<Vec<_>, DemoError>>()?;
    let gripper = gripper_trials::run(&run, gripper_trials, progress)?;
    let teleop = teleop
        .then(|| {
            progress("teleoperation's lag");
            teleop_lag::run(run.settings.seed, run.settings.area)
        })
        .transpose()?;
    let clear_table = clear_table
        .then(|| {
            progress("clear the table");
            clear_table::run(&run)
        })
        .transpose()?;
    Ok(Experiments {
        steps_timed: steps.len(),
        run,
        slow_arm,
        box_moved,
        timing,
        constant,
        regression: over_time,
        events,
        bands,
        per_k,
        gripper,
        teleop,
        clear_table,
        mcap,
    })
}

/// The numbers as one JSON object.
pub fn json(experiments: &Experiments) -> serde_json::Value {
    let run = &experiments.run;
    let mut value = report::json(run);
    value["trial_area"] = json!(run.settings.trial_area);
    value["start_spread_m"] = json!(run.settings.ready_spread_m);
    value["timing"] = json!(experiments.timing);
    value["steps_timed"] = json!(experiments.steps_timed);
    value["box_moved"] = experiments
        .box_moved
        .as_ref()
        .map_or(json!(null), report::json);
    value["constant"] = experiments
        .constant
        .as_ref()
        .map_or(json!(null), |(run, _)| report::json(run));
    value["grip_events"] = json!(experiments.events);
    value["band_widths"] = json!(experiments.bands);
    value["gripper"] = json!({
        "controls": gripper_trials::summaries(&experiments.gripper),
        "trials": experiments.gripper,
    });
    value["teleop"] = json!(experiments.teleop);
    value["mcap_model"] = json!(experiments.mcap);
    value["clear_table"] = json!(experiments.clear_table);
    value["slow_arm"] = slow_arm::json(&experiments.slow_arm);
    value
}

/// Writes the report folder `dir`: `experiments.md`, `experiments.json` and the plots. Returns
/// the files written.
pub fn write(experiments: &Experiments, dir: &Path) -> Result<Vec<PathBuf>, DemoError> {
    std::fs::create_dir_all(dir).map_err(|e| io_error(dir, &e))?;
    let run = &experiments.run;
    let mut written = vec![
        plots::write_plot(run, &dir.join("trials_top.png"), plots::paths_top)?,
        plots::write_plot(run, &dir.join("k_table.png"), plots::k_table)?,
        plots::write_plot(run, &dir.join("k_loo.png"), k_loo)?,
    ];
    if let Some(moved) = &experiments.box_moved {
        written.push(plots::write_plot(
            moved,
            &dir.join("box_moved_top.png"),
            plots::paths_top,
        )?);
    }
    if let Some((constant, over_time)) = &experiments.constant {
        written.push(plots::write_plot_sized(
            &dir.join("constant_gmm.png"),
            TALL,
            &|pixels| regression_plots::components_over_time(constant, pixels),
        )?);
        written.push(plots::write_plot_sized(
            &dir.join("constant_gmr.png"),
            TALL,
            &|pixels| regression_plots::hand_regression(constant, over_time, pixels),
        )?);
        written.push(plots::write_plot_with(
            &dir.join("constant_gripper.png"),
            &|pixels| regression_plots::gripper_regression(constant, over_time, pixels),
        )?);
    }
    written.push(plots::write_plot_sized(
        &dir.join("frames_gmr.png"),
        TALL,
        &|pixels| {
            regression_plots::frames_regression(
                &run.training.model,
                &experiments.regression,
                experiments.events,
                pixels,
            )
        },
    )?);
    written.push(plots::write_plot(
        run,
        &dir.join("reproductions_3d.png"),
        regression_plots::paths_3d,
    )?);
    written.push(plots::write_plot_sized(
        &dir.join("k_gmr.png"),
        TALL,
        &|pixels| regression_plots::hand_regression_per_k(run, &experiments.per_k, pixels),
    )?);
    if let Some(teleop) = &experiments.teleop {
        written.push(plots::write_plot_sized(
            &dir.join("teleop.png"),
            TALL,
            &|pixels| teleop_lag::plot(teleop, pixels),
        )?);
    }
    if let Some(cleared) = &experiments.clear_table {
        written.push(plots::write_plot_with(
            &dir.join("clear_table_top.png"),
            &|pixels| clear_table::plot(cleared, pixels),
        )?);
    }
    let timing_path = dir.join("timing.png");
    plots::write_plot_with(&timing_path, &|pixels| {
        timing_plot(&experiments.timing, pixels)
    })?;
    written.push(timing_path);
    let json_path = dir.join("experiments.json");
    let text =
        serde_json::to_string_pretty(&json(experiments)).map_err(|e| io_error(&json_path, &e))?;
    write_atomically(&json_path, text.as_bytes()).map_err(|e| io_error(&json_path, &e))?;
    written.push(json_path);
    let md_path = dir.join("experiments.md");
    write_atomically(&md_path, markdown(experiments).as_bytes())
        .map_err(|e| io_error(&md_path, &e))?;
    written.push(md_path);
    Ok(written)
}

fn markdown(experiments: &Experiments) -> String {
    let run = &experiments.run;
    let selection = &run.training.model.selection;
    let mut md = format!(
        "# embody experiments\n\n{} demonstrations by the scripted operator, seed {}; the \
         session on a lockstep clock (see the README).\n\n",
        run.demos.len(),
        run.settings.seed
    );
    constant_markdown(experiments, &mut md);
    frames_markdown(experiments, &mut md);
    gripper_trials::markdown(&experiments.gripper, &mut md);
    trials_markdown(experiments, &mut md);
    let _ = write!(
        md,
        "## The K sweep\n\nK = 1..{} fitted to the {} demonstrations; K = {} chosen by {}.\n\n\
         ![K table](k_table.png)\n\n![leave-one-out](k_loo.png)\n\nThe hand path's regression on \
         time for each K (the chosen one drawn thicker):\n\n![GMR per K](k_gmr.png)\n\n```\n{}```\n\n",
        selection.table.len(),
        run.demos.len(),
        selection.k,
        selection
            .criterion
            .map_or("hand".to_owned(), |c| format!("{c:?}")),
        report::k_table_text(&selection.table, selection.k)
    );
    timing_markdown(experiments, &mut md);
    if let Some(teleop) = &experiments.teleop {
        teleop_lag::markdown(teleop, &mut md);
    }
    if let Some(cleared) = &experiments.clear_table {
        clear_table::markdown(cleared, &mut md);
    }
    box_moved_markdown(experiments, &mut md);
    slow_arm::markdown(&experiments.slow_arm, &mut md);
    mcap_model::markdown(&experiments.mcap, &mut md);
    md
}

/// The reproduction timing's section, if any step was timed.
fn timing_markdown(experiments: &Experiments, md: &mut String) {
    if experiments.steps_timed == 0 {
        return;
    }
    let _ = write!(
        md,
        "## Reproduction timing\n\nWall time of each policy step's computation, over the {} \
         steps of all trials (the thesis: 70-80 Hz at best, down to 10 Hz). In lockstep the \
         robot waits for it; on a robot it is what bounds the step rate.\n\n\
         ![timing](timing.png)\n\n| part | mean [ms] | median [ms] | p99 [ms] | max [ms] |\n\
         |---|---|---|---|---|\n",
        experiments.steps_timed
    );
    for p in &experiments.timing {
        let _ = writeln!(
            md,
            "| {} | {:.3} | {:.3} | {:.3} | {:.3} |",
            p.part, p.mean_ms, p.median_ms, p.p99_ms, p.max_ms
        );
    }
    if let Some(whole) = experiments.timing.last()
        && whole.mean_ms > 0.0
    {
        let _ = writeln!(
            md,
            "\nThe mean step's computation alone (in-process, the simulator's state and commands, no \
             network) would allow {:.0} steps per second; the p99 step's {:.0}.",
            1e3 / whole.mean_ms,
            1e3 / whole.p99_ms.max(f64::MIN_POSITIVE)
        );
    }
}

/// The randomised trials' section, if any ran.
fn trials_markdown(experiments: &Experiments, md: &mut String) {
    let run = &experiments.run;
    if run.trials.is_empty() {
        return;
    }
    let area = run.settings.trial_area;
    let _ = write!(
        md,
        "## Success over {} randomised trials\n\nObjects drawn in x {:.2} to {:.2} m, y {:.2} to \
         {:.2} m (the demonstrated area grown by {:.0} cm on every side); each start posture \
         within ±{:.0} cm of the ready spot on each axis. **{}/{} succeeded ({:.1} %)**; the \
         target is at least 95 %.\n\n![trials](trials_top.png)\n\n",
        run.trials.len(),
        area.x_m[0],
        area.x_m[1],
        area.y_m[0],
        area.y_m[1],
        AREA_MARGIN_M * 100.0,
        run.settings.ready_spread_m * 100.0,
        run.successes(),
        run.trials.len(),
        run.success_rate() * 100.0,
    );
    let failures: Vec<_> = run.trials.iter().filter(|t| t.cause.is_some()).collect();
    if failures.is_empty() {
        md.push_str("No failures.\n\n");
    } else {
        md.push_str(
            "`near`: the hand's closest approach to the grasp spot and to the mean release spot; \
             `end above`: how far the last target and the hand were above the release spot.\n\n\
             | trial | object p_o [m] | near grasp [mm] | near release [mm] | end above: target, \
             hand [mm] | cause |\n|---|---|---|---|---|---|\n",
        );
        for t in failures {
            let _ = writeln!(
                md,
                "| {} | {} | {:.1} | {:.1} | {:.1}, {:.1} | {} |",
                t.trial,
                point_text(t.object.into()),
                t.closest_to_grasp_m * 1e3,
                t.closest_to_release_m * 1e3,
                t.end_target_above_release_m * 1e3,
                t.end_hand_above_release_m * 1e3,
                t.cause.map_or("", FailureCause::describe)
            );
        }
        md.push('\n');
    }
}

fn constant_markdown(experiments: &Experiments, md: &mut String) {
    let Some((run, over_time)) = &experiments.constant else {
        return;
    };
    let model = &run.training.model;
    let (x, y) = (CONSTANT_OBJECT_XY[0], CONSTANT_OBJECT_XY[1]);
    let widest = over_time
        .frames
        .first()
        .map(|f| f.iter().map(|(_, c)| spread_m(c)).fold(0.0, f64::max))
        .unwrap_or(0.0);
    let log_likelihood = model
        .selection
        .table
        .iter()
        .find(|r| r.k == model.selection.k)
        .map_or(f64::NAN, |r| r.log_likelihood);
    let _ = write!(
        md,
        "## 1. A constant object and box\n\n{} demonstrations (seed {}) with the object at \
         ({x:.2}, {y:.2}) m and the box where it stands every time, aligned onto {} samples; \
         the mixture fitted with K = {} (log-likelihood {log_likelihood:.1}). The hand's band \
         (√trace Σ of the regression on time) is {:.1} mm at its widest. {} reproductions at the \
         same place: **{}/{} succeeded**.\n\n![components](constant_gmm.png)\n\n\
         ![GMR](constant_gmr.png)\n\n![gripper](constant_gripper.png)\n\n",
        run.demos.len(),
        run.settings.seed,
        model.aligned_length,
        model.selection.k,
        widest * 1e3,
        run.trials.len(),
        run.successes(),
        run.trials.len(),
    );
}

fn frames_markdown(experiments: &Experiments, md: &mut String) {
    let run = &experiments.run;
    let dt = run.training.model.sample_period_s;
    let _ = write!(
        md,
        "## 2. The object moved: the regression per task frame\n\nThe {} demonstrations of the \
         main run (the object put down anew for each, the box where it stands); the regression \
         on time of the hand seen from the hand path's origin (x_s), from the object (x_o) and \
         from the box (x_f).",
        run.demos.len()
    );
    if let Some(events) = experiments.events {
        let _ = write!(
            md,
            " The demonstrations closed at {:.2} s and opened at {:.2} s on average (aligned \
             time). Each band's width, √trace Σ (the RMS distance from the mean):\n\n\
             | frame | at the grasp [mm] | at the release [mm] | narrowest [mm] | at [s] |\n\
             |---|---|---|---|---|\n",
            events.grasp_step * dt,
            events.release_step * dt
        );
        for b in &experiments.bands {
            let _ = writeln!(
                md,
                "| {} | {:.1} | {:.1} | {:.1} | {:.2} |",
                b.frame, b.at_grasp_mm, b.at_release_mm, b.narrowest_mm, b.narrowest_at_secs
            );
        }
    }
    let _ = write!(
        md,
        "\n![frames](frames_gmr.png)\n\nThe reproductions for new object positions (the \
         randomised trials below) in 3D:\n\n![3D](reproductions_3d.png)\n\n"
    );
}

fn box_moved_markdown(experiments: &Experiments, md: &mut String) {
    let Some(moved) = &experiments.box_moved else {
        return;
    };
    let _ = write!(
        md,
        "\n## The box moved too\n\n{} demonstrations (seed {}) with the box's bottom centre \
         drawn in x {:.2} to {:.2} m, y {:.2} to {:.2} m for each, as the object's place; then {} \
         reproductions with new object and box places in the same areas. **{}/{} succeeded \
         ({:.1} %)**, K = {}.\n\n![box moved](box_moved_top.png)\n\n",
        moved.demos.len(),
        moved.settings.seed,
        BOX_AREA.x_m[0],
        BOX_AREA.x_m[1],
        BOX_AREA.y_m[0],
        BOX_AREA.y_m[1],
        moved.trials.len(),
        moved.successes(),
        moved.trials.len(),
        moved.success_rate() * 100.0,
        moved.training.model.selection.k
    );
    let failures: Vec<_> = moved.trials.iter().filter(|t| t.cause.is_some()).collect();
    if !failures.is_empty() {
        md.push_str("| trial | object p_o [m] | box p_f [m] | cause |\n|---|---|---|---|\n");
        for t in failures {
            let _ = writeln!(
                md,
                "| {} | {} | {} | {} |",
                t.trial,
                point_text(t.object.into()),
                point_text(t.r#box.into()),
                t.cause.map_or("", FailureCause::describe)
            );
        }
        md.push('\n');
    }
}

/// The leave-one-out error per K.
fn k_loo(run: &DemoRun, pixels: &mut [u8]) -> Result<(), String> {
    let selection = &run.training.model.selection;
    let points: Vec<(f64, f64)> = selection
        .table
        .iter()
        .filter_map(|r| r.loo.map(|l| (r.k as f64, l * 1e3)))
        .collect();
    let root = BitMapBackend::with_buffer(pixels, SIZE).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let ys: Vec<f64> = points.iter().map(|p| p.1).chain([0.0]).collect();
    let (_, hi) = bounds(&ys);
    let k_max = selection.table.len().max(1) as f64;
    let mut chart = ChartBuilder::on(&root)
        .caption(
            "Leave-one-demonstration-out reproduction error",
            ("sans-serif", 28),
        )
        .margin(20)
        .x_label_area_size(50)
        .y_label_area_size(80)
        .build_cartesian_2d(0.5..k_max + 0.5, 0.0..hi)
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_labels(selection.table.len())
        .x_label_formatter(&|k| format!("{k:.0}"))
        .x_desc("K, components of the mixture")
        .y_desc("mean hand error on the held-out demonstration [mm]")
        .label_style(("sans-serif", 18))
        .axis_desc_style(("sans-serif", 20))
        .draw()
        .map_err(err)?;
    chart
        .draw_series(LineSeries::new(points.clone(), DEMO_COLOR.stroke_width(2)))
        .map_err(err)?
        .label("leave-one-out error")
        .legend(|(x, y)| PathElement::new([(x, y), (x + 20, y)], DEMO_COLOR.stroke_width(2)));
    chart
        .draw_series(
            points
                .iter()
                .map(|&p| Circle::new(p, 4, DEMO_COLOR.filled())),
        )
        .map_err(err)?;
    legend(&mut chart, SeriesLabelPosition::UpperRight)?;
    root.present().map_err(err)
}

/// Median and p99 per part of a step, as bars.
fn timing_plot(timing: &[PartTiming], pixels: &mut [u8]) -> Result<(), String> {
    let root = BitMapBackend::with_buffer(pixels, SIZE).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let hi = timing.iter().map(|p| p.p99_ms).fold(1e-3, f64::max) * 1.25;
    let names: Vec<&str> = timing.iter().map(|p| p.part).collect();
    let mut chart = ChartBuilder::on(&root)
        .caption("Where a reproduction step's time goes", ("sans-serif", 28))
        .margin(20)
        .x_label_area_size(60)
        .y_label_area_size(80)
        .build_cartesian_2d(-0.5..timing.len() as f64 - 0.5, 0.0..hi)
        .map_err(err)?;
    chart
        .configure_mesh()
        .disable_x_mesh()
        .x_labels(timing.len())
        .x_label_formatter(&|x| {
            let i = x.round();
            if (x - i).abs() < 1e-6 && i >= 0.0 {
                names
                    .get(i as usize)
                    .map_or(String::new(), |n| (*n).to_owned())
            } else {
                String::new()
            }
        })
        .x_desc("part of the step")
        .y_desc("wall time [ms]")
        .label_style(("sans-serif", 15))
        .axis_desc_style(("sans-serif", 20))
        .draw()
        .map_err(err)?;
    for (offset, color, label, value) in [
        (
            -0.2,
            DEMO_COLOR,
            "median",
            (|p: &PartTiming| p.median_ms) as fn(&PartTiming) -> f64,
        ),
        (0.2, FAILURE_COLOR, "99th percentile", |p: &PartTiming| {
            p.p99_ms
        }),
    ] {
        chart
            .draw_series(timing.iter().enumerate().map(|(i, p)| {
                let x = i as f64 + offset;
                Rectangle::new([(x - 0.18, 0.0), (x + 0.18, value(p))], color.filled())
            }))
            .map_err(err)?
            .label(label)
            .legend(move |(x, y)| Rectangle::new([(x, y - 6), (x + 20, y + 6)], color.filled()));
    }
    legend(&mut chart, SeriesLabelPosition::UpperLeft)?;
    root.present().map_err(err)
}
