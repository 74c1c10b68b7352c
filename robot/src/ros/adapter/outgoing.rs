//! The outgoing queue: what the caller last asked for, waiting for the stream task's next tick.

use std::time::Instant;

use crate::ros::GripperRequest;
use crate::{HeadCommand, JointPositions, Side, SubtaskEvent};

/// What the caller last asked for.
#[derive(Debug, Default)]
pub(super) struct Outgoing {
    pub(super) arms: [Option<JointPositions>; 2],
    pub(super) sent_at: Option<Instant>,
    pub(super) head: Option<HeadCommand>,
    pub(super) grippers: Vec<(Side, GripperRequest)>,
    pub(super) subtasks: Vec<SubtaskEvent>,
}

/// Grippers commands kept between two stream ticks at most (more is a caller bug; dropped).
const MAX_PENDING_GRIPPER_COMMANDS: usize = 8;

pub(super) fn push_gripper(outgoing: &mut Outgoing, side: Side, request: GripperRequest) {
    if outgoing.grippers.len() < MAX_PENDING_GRIPPER_COMMANDS {
        outgoing.grippers.push((side, request));
    } else {
        tracing::warn!(
            ?side,
            "gripper commands arrive faster than 100 Hz; dropped one"
        );
    }
}
