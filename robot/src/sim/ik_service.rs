//! The simulator's answer to Baxter's IK service: Embody's own solver, with the budget of a
//! service call rather than of a 100 Hz cycle.

use std::time::Duration;

use parking_lot::Mutex;

use crate::{
    ArmIk, Baxter, IkConfig, IkSolution, IkTarget, JointPositions, Pose, RobotIkError, Side,
};

/// One solver per arm, shared by the in-process simulator and the sim's ROS service.
#[derive(Debug)]
pub(crate) struct SimIkService {
    arms: [Mutex<ArmIk>; 2],
}

impl SimIkService {
    pub(crate) fn new(baxter: &Baxter) -> Self {
        // A service call is not a hot loop: let the solver use its restarts even on a loaded
        // machine, where the default 5 ms budget can run out before a reachable pose is found.
        let config = IkConfig {
            time_budget: Duration::from_millis(100),
            ..IkConfig::default()
        };
        Self {
            arms: Side::BOTH.map(|side| Mutex::new(ArmIk::new(baxter.arm(side).clone(), config))),
        }
    }

    /// Solves for the endpoint pose `target` (base frame) from `seed`, pulled toward neutral.
    pub(crate) fn solve(
        &self,
        side: Side,
        target: &Pose,
        seed: &JointPositions,
    ) -> Result<IkSolution, RobotIkError> {
        self.arms[side as usize]
            .lock()
            .solve(&IkTarget::Pose(*target), seed, &Baxter::neutral(side))
            .map_err(|_| RobotIkError::NoSolution)
    }
}
