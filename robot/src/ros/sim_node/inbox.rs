//! The commands the node's subscribers received, taken as one [`RobotCommand`] each tick, and
//! the robot's state that those commands change (enable, the grippers as the SDK sees them, the
//! head's pan enable, the arms' command timeouts).

use std::time::{Duration, Instant};

use super::assembly::Assembly;
use super::digital_io::DigitalIo;
use super::end_effector::EndEffector;
use crate::ros::convert::GripperRequest;
use crate::{HeadCommand, JointCommand, JointPositions, RobotCommand, Side};

/// Commands received since the last tick, and the state they set.
#[derive(Debug)]
pub(super) struct Inbox {
    pub(super) arms: [Option<(JointPositions, Instant)>; 2],
    pub(super) head: Option<HeadCommand>,
    pub(super) grippers: Vec<(Side, GripperRequest)>,
    pub(super) end_effectors: [EndEffector; 2],
    pub(super) assembly: Assembly,
    /// Baxter's `enable_pan_request`: 0 disables the head's pan, 1 enables it.
    pub(super) pan_enabled: bool,
    /// Per arm: without a joint command for this long it holds (`joint_command_timeout`).
    pub(super) command_timeouts: [Duration; 2],
    pub(super) digital_io: DigitalIo,
}

impl Inbox {
    /// An inbox with nothing received, the robot enabled, arms timing out after `timeout`.
    pub(super) fn new(timeout: Duration) -> Self {
        Self {
            arms: [None, None],
            head: None,
            grippers: Vec::new(),
            end_effectors: Default::default(),
            assembly: Assembly::default(),
            pan_enabled: true,
            command_timeouts: [timeout; 2],
            digital_io: DigitalIo::default(),
        }
    }

    /// This tick's command: arms commanded within their timeout move, others hold; a disabled
    /// robot holds its arms and head.
    pub(super) fn take_command(&mut self) -> (RobotCommand, Vec<Side>) {
        let mut command = RobotCommand::HOLD;
        let mut calibrate = Vec::new();
        let enabled = self.assembly.is_enabled();
        for side in Side::BOTH {
            if let Some((target, at)) = self.arms[side as usize]
                && at.elapsed() <= self.command_timeouts[side as usize]
                && enabled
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
        command.head = self.head.take().filter(|_| enabled);
        (command, calibrate)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{ArmCommand, GripperCommand};

    #[test]
    fn stale_arm_commands_hold_and_a_disabled_robot_holds() {
        let q = JointPositions::from_array([0.1; 7]);
        let mut inbox = Inbox::new(Duration::from_millis(200));
        inbox.arms = [Some((q, Instant::now())), None];
        inbox.grippers = vec![(Side::Right, GripperRequest::Go(GripperCommand::CLOSE))];
        let (command, calibrate) = inbox.take_command();
        assert_eq!(command.left.joints, JointCommand::Position(q));
        assert_eq!(command.right.joints, JointCommand::Hold);
        assert_eq!(command.right.gripper, Some(GripperCommand::CLOSE));
        assert!(calibrate.is_empty());
        inbox.command_timeouts[0] = Duration::ZERO;
        let (command, _) = inbox.take_command();
        assert_eq!(command.left, ArmCommand::HOLD);
        inbox.command_timeouts[0] = Duration::from_secs(1);
        assert_eq!(inbox.assembly.set_enabled(false), Ok(()));
        let (command, _) = inbox.take_command();
        assert_eq!(command.left, ArmCommand::HOLD);
    }
}
