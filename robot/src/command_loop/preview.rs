//! The posture an arm would be commanded if streaming started now, shown before it moves.

use crate::{JointPositions, Pose};

use super::Reach;

/// Where an arm's streaming would start: the target on the grip press, kept inside the
/// workspace box.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PreviewTarget {
    /// The endpoint target, base frame.
    pub endpoint_in_base: Pose,
    /// The hand maps outside the workspace box: the target was moved onto its boundary.
    pub outside_workspace: bool,
}

/// The posture the loop would command for a [`PreviewTarget`], solved as the first streamed
/// cycle solves it (the same IK, seeded the same way), so what is shown is what streaming
/// then commands.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ArmPreview {
    /// What was solved for.
    pub target: PreviewTarget,
    /// The posture IK found (the closest one when out of reach).
    pub joints: JointPositions,
    /// Whether that posture reaches the target, by the loop's reach tolerance.
    pub reach: Reach,
    /// How long the safety filter's velocity limits take to move the arm from where it is to
    /// `joints`, seconds.
    pub travel_secs: f64,
}

impl ArmPreview {
    /// Streaming may start from this posture.
    pub fn reachable(&self) -> bool {
        matches!(self.reach, Reach::Reached { .. })
    }

    /// The operator should be warned: out of reach, or outside the workspace box.
    pub fn limited(&self) -> bool {
        !self.reachable() || self.target.outside_workspace
    }
}
