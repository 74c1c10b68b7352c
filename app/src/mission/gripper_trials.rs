//! The thesis's gripper experiment: the gripper's target regressed on time, on the hand's
//! relations to the object and the box, and on those with the gripper's current state, each
//! reproduced at the same object positions; the drops counted.

use std::fmt::Write as _;
use std::sync::Arc;

use embody_lbd::GripperControl;
use serde::Serialize;

use super::demo::{DemoError, DemoRun, FailureCause, TrialRecord, point_text};
use super::trial_session::TrialSession;
use crate::workstation::ReproduceRequest;

/// The controls compared, in the report's order.
pub const CONTROLS: [GripperControl; 3] = [
    GripperControl::Time,
    GripperControl::Relations,
    GripperControl::RelationsAndState,
];

/// One object position reproduced with one gripper control.
#[derive(Clone, Debug, Serialize)]
pub struct GripperTrial {
    /// The control.
    pub control: GripperControl,
    /// The reproduction.
    pub trial: TrialRecord,
}

/// One control over all positions.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct ControlSummary {
    /// The control.
    pub control: GripperControl,
    /// Positions reproduced.
    pub trials: usize,
    /// Reproductions that succeeded.
    pub successes: usize,
    /// Reproductions in which the object was let go of outside the box.
    pub drops: usize,
    /// Grasps over all reproductions.
    pub grasps: usize,
    /// Releases over all reproductions.
    pub releases: usize,
}

/// `trials` object positions placed as the demonstrations of `run` were, each reproduced by its model
/// with every control in [`CONTROLS`], on a session of its own.
pub fn run(
    run: &DemoRun,
    trials: usize,
    progress: &dyn Fn(&str),
) -> Result<Vec<GripperTrial>, DemoError> {
    if trials == 0 {
        return Ok(Vec::new());
    }
    let mut trials_on = TrialSession::start(
        run.settings.sim_choice(),
        &run.settings.task,
        run.settings.seed.wrapping_add(3),
        run.settings.ready_spread_m,
    )?;
    let base = ReproduceRequest::new(Arc::new(run.training.model.clone()));
    let mut found = Vec::new();
    for trial in 1..=trials {
        let spots = trials_on.draw(&run.settings.placing)?;
        for control in CONTROLS {
            let request = ReproduceRequest {
                gripper: control,
                ..base.clone()
            };
            let record = trials_on.trial(&request, &spots, run.box_bottom, trial)?;
            progress(&format!(
                "gripper {trial}, {control:?}: {}",
                record.cause.map_or("success", FailureCause::describe)
            ));
            found.push(GripperTrial {
                control,
                trial: record,
            });
        }
    }
    Ok(found)
}

/// Each control's counts, in [`CONTROLS`]'s order.
pub fn summaries(trials: &[GripperTrial]) -> Vec<ControlSummary> {
    CONTROLS
        .iter()
        .map(|&control| {
            let of: Vec<&TrialRecord> = trials
                .iter()
                .filter(|t| t.control == control)
                .map(|t| &t.trial)
                .collect();
            ControlSummary {
                control,
                trials: of.len(),
                successes: of.iter().filter(|t| t.cause.is_none()).count(),
                drops: of.iter().filter(|t| t.dropped).count(),
                grasps: of.iter().map(|t| t.grasps).sum(),
                releases: of.iter().map(|t| t.releases).sum(),
            }
        })
        .collect()
}

/// What each control is, in the report's words.
pub fn describe(control: GripperControl) -> &'static str {
    match control {
        GripperControl::Time => "from time (GMR of x_g on t)",
        GripperControl::Relations => "from space (GMR of x_g on x_o, x_f)",
        GripperControl::RelationsAndState => "from space and the gripper's state",
    }
}

/// The section of the report.
pub fn markdown(trials: &[GripperTrial], md: &mut String) {
    if trials.is_empty() {
        return;
    }
    let positions = trials.iter().map(|t| t.trial.trial).max().unwrap_or(0);
    let _ = write!(
        md,
        "\n## The gripper from time and from space\n\nThe same model at {positions} object \
         positions drawn in the demonstrated area, each reproduced with the gripper's target \
         regressed on time, on the hand's relations to the object and the box (the thesis's), \
         and on the relations with the gripper's current state (Embody's default, which says \
         whether a grasp or a release is awaited). A drop: the object let go of outside the \
         box.\n\n| gripper | succeeded | drops | grasps | releases |\n|---|---|---|---|---|\n"
    );
    for s in summaries(trials) {
        let _ = writeln!(
            md,
            "| {} | {}/{} | {} | {} | {} |",
            describe(s.control),
            s.successes,
            s.trials,
            s.drops,
            s.grasps,
            s.releases
        );
    }
    let failures: Vec<_> = trials.iter().filter(|t| t.trial.cause.is_some()).collect();
    if !failures.is_empty() {
        md.push_str("\n| position | object p_o [m] | gripper | cause |\n|---|---|---|---|\n");
        for t in failures {
            let _ = writeln!(
                md,
                "| {} | {} | {} | {} |",
                t.trial.trial,
                point_text(t.trial.object.into()),
                describe(t.control),
                t.trial.cause.map_or("", FailureCause::describe)
            );
        }
    }
    md.push('\n');
}
