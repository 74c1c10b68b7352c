//! The mission's dealings with the session: starting it (the simulator in lockstep, or
//! `embody sim` over ROS), recording what the operator does,
//! reproducing, the operator's returns to the ready spot, and reading a recording back.

use std::path::Path;
use std::time::Duration;

use embody_lbd::{Demonstration, ReadSettings, Task, read_demonstration_for};
use embody_robot::{Recording, Side};
use rand::Rng;

use super::records::DemoError;
use crate::mission::operator::{self, HandActions, HumanStyle};
use crate::workstation::{
    RecordRequest, ReproduceRequest, ReproductionResult, RobotChoice, RosChoice, Session,
    SimChoice, SimTime,
};

/// Longest wait for a result that follows at once (a recording finishing, a reproduction in
/// lockstep), wall time.
pub(crate) const EVENT_WAIT: Duration = Duration::from_secs(300);

/// Longest wait for `embody sim`'s first state over ROS: the node registers, subscribes and
/// connects in the background.
const ROS_STATE_WAIT: Duration = Duration::from_secs(30);

/// A session on the simulator in lockstep, with `sim`'s scene and arms, once its first state
/// has arrived.
pub(crate) fn lockstep_session(sim: SimChoice) -> Result<Session, DemoError> {
    let session = Session::start(&RobotChoice::Sim(SimChoice {
        camera_fps: 0.0,
        time: SimTime::Lockstep,
        ..sim
    }))?;
    session.wait_for_state(Duration::from_secs(10))?;
    Ok(session)
}

/// A session on `embody sim` over ROS as `ros` says, once its first state has arrived.
pub(super) fn ros_session(ros: &RosChoice) -> Result<Session, DemoError> {
    let session = Session::start(&RobotChoice::Ros(ros.clone()))?;
    session.wait_for_state(ROS_STATE_WAIT)?;
    Ok(session)
}

/// The result of `request`, run to its end.
pub(super) fn reproduced(
    session: &Session,
    request: ReproduceRequest,
) -> Result<ReproductionResult, DemoError> {
    Ok(session.reproduce(request)?.wait(EVENT_WAIT)?)
}

/// Records `request` while the operator of `style` does `actions`: recording starts, the
/// operator does them, recording stops.
pub(super) fn record_performed(
    session: &Session,
    request: &RecordRequest,
    style: &HumanStyle,
    actions: impl Into<HandActions>,
) -> Result<Recording, DemoError> {
    let recorded = session.start_recording(request)?;
    let performed = operator::perform(session, style, actions);
    session.stop_recording()?;
    let recording = recorded.wait(EVENT_WAIT)?;
    performed?;
    Ok(recording)
}

/// The operator brings the arms on `sides` back to within `spread_m` of their ready spots, both
/// hands at once.
pub(crate) fn return_to_ready(
    session: &Session,
    rng: &mut impl Rng,
    spread_m: f64,
    sides: &[Side],
) -> Result<(), DemoError> {
    let state = session.wait_for_state(Duration::from_secs(10))?;
    let style = HumanStyle::draw(rng);
    let mut actions = HandActions::default();
    for &side in sides {
        let arm = state.arm(side);
        let endpoint = arm.endpoint_in_base.translation.vector.into();
        *actions.of_mut(side) =
            style.return_to_ready(rng, side, endpoint, arm.gripper.is_closed(), spread_m);
    }
    operator::perform(session, &style, actions)?;
    Ok(())
}

/// The demonstration of `task` recorded to `csv`.
pub(crate) fn read_back(task: &Task, csv: &Path) -> Result<Demonstration, DemoError> {
    read_demonstration_for(task, csv, &ReadSettings::default())
        .map(|read| read.demonstration)
        .map_err(|e| DemoError::Demonstration {
            path: csv.to_owned(),
            reason: e.to_string(),
        })
}
