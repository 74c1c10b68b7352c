//! The commands the node's subscribers received, taken as one [`RobotCommand`] each tick.

use std::time::{Duration, Instant};

use crate::ros::convert::GripperRequest;
use crate::{HeadCommand, JointCommand, JointPositions, RobotCommand, Side};

/// Commands received since the last tick.
#[derive(Debug)]
pub(super) struct Inbox {
    pub(super) arms: [Option<(JointPositions, Instant)>; 2],
    pub(super) head: Option<HeadCommand>,
    pub(super) grippers: Vec<(Side, GripperRequest)>,
    pub(super) enabled: bool,
}

impl Inbox {
    /// This tick's command: arms commanded within `timeout` move, others hold.
    pub(super) fn take_command(&mut self, timeout: Duration) -> (RobotCommand, Vec<Side>) {
        let mut command = RobotCommand::HOLD;
        let mut calibrate = Vec::new();
        for side in Side::BOTH {
            if let Some((target, at)) = self.arms[side as usize]
                && at.elapsed() <= timeout
                && self.enabled
            {
                command.arm_mut(side).joints = JointCommand::Position(target);
            }
        }
        for (side, request) in self.grippers.drain(..) {
            match request {
                GripperRequest::Calibrate => calibrate.push(side),
                GripperRequest::Go(go) => command.arm_mut(side).gripper = Some(go),
            }
        }
        command.head = self.head.take();
        (command, calibrate)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{ArmCommand, GripperCommand};

    #[test]
    fn stale_arm_commands_hold() {
        let q = JointPositions::from_array([0.1; 7]);
        let mut inbox = Inbox {
            arms: [Some((q, Instant::now())), None],
            head: None,
            grippers: vec![(Side::Right, GripperRequest::Go(GripperCommand::CLOSE))],
            enabled: true,
        };
        let (command, calibrate) = inbox.take_command(Duration::from_millis(200));
        assert_eq!(command.left.joints, JointCommand::Position(q));
        assert_eq!(command.right.joints, JointCommand::Hold);
        assert_eq!(command.right.gripper, Some(GripperCommand::CLOSE));
        assert!(calibrate.is_empty());
        let (command, _) = inbox.take_command(Duration::ZERO);
        assert_eq!(command.left, ArmCommand::HOLD);
    }
}
