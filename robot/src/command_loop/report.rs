//! What one cycle of the loop did: each arm's reach, the command sent, where the time went.

use crate::{Discontinuity, LinkError, RobotCommand, SafetyReport};

/// How one arm's goal went this cycle.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum Reach {
    /// No endpoint target (holding, or joints given).
    #[default]
    NoTarget,
    /// Solved; the endpoint target is this far (metres, radians) from the commanded posture.
    Reached {
        /// Distance, metres.
        position_error_m: f64,
        /// Angle, radians.
        orientation_error_rad: f64,
    },
    /// Out of reach: the arm holds at its last reachable posture. How far the closest posture
    /// IK found is from the target.
    Unreachable {
        /// Distance, metres.
        position_error_m: f64,
        /// Angle, radians.
        orientation_error_rad: f64,
    },
    /// The target was not a finite number: the arm holds.
    NonFinite,
}

/// Where one cycle's time went, seconds.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct CycleTiming {
    /// Inverse kinematics, both arms.
    pub ik_secs: f64,
    /// The safety filter and sending to the link.
    pub command_secs: f64,
}

/// What one cycle did.
#[derive(Clone, Debug, PartialEq)]
pub struct CycleReport {
    /// The command sent, after the safety filter; `None` when there was no robot state yet.
    pub sent: Option<RobotCommand>,
    /// Per arm, left then right.
    pub reach: [Reach; 2],
    /// What the safety filter changed.
    pub safety: SafetyReport,
    /// The goal was stale (its source stalled) and the arms hold.
    pub stale_goal: bool,
    /// The link refused or could not deliver.
    pub link_error: Option<LinkError>,
    /// The robot's continuity broke (this cycle or before, until [`super::CommandLoop::resume`]): the
    /// arms hold and the goal was not followed.
    pub discontinuity: Option<Discontinuity>,
    /// Where the time went.
    pub timing: CycleTiming,
}
