//! What a session shows: one snapshot of everything, taken from latest-value slots.

use std::path::PathBuf;
use std::sync::Arc;

use embody_lbd::{Grip, TrainingStep};
use embody_robot::{ArmPreview, ArmTeleopStatus, LinkStatus, Reach, RobotState};
use nalgebra::{Point3, UnitQuaternion};
use parking_lot::Mutex;

use super::SessionError;
use super::demonstrator::DemonstratingStatus;
use super::latency::LatencyFigures;

/// Everything a front end draws, at one instant.
#[derive(Clone, Debug, PartialEq)]
pub struct SessionStatus {
    /// The connection's health.
    pub link: LinkStatus,
    /// The newest robot state.
    pub state: Option<RobotState>,
    /// What the robot is doing.
    pub activity: Activity,
    /// A training in progress.
    pub training: Option<TrainingStep>,
    /// A recording in progress.
    pub recording: Option<RecordingStatus>,
    /// The last error, until the next one.
    pub last_error: Option<SessionError>,
    /// The scripted operator's demonstrations in progress.
    pub demonstrating: Option<DemonstratingStatus>,
    /// Each stage of the operator's path over the last 10 s.
    pub latency: LatencyFigures,
}

/// What the command loop is doing.
#[derive(Clone, Debug, Default, PartialEq)]
pub enum Activity {
    /// Nothing: the arms are not commanded.
    #[default]
    Idle,
    /// Teleoperation from operator frames.
    Teleoperating(TeleopStatus),
    /// Reproducing a learned task.
    Reproducing(ReproductionProgress),
    /// Clearing the table: objects done so far, and the current reproduction.
    ClearingTable {
        /// Objects put in the box so far.
        done: usize,
        /// The object being moved now, and how far its reproduction is.
        current: Option<ReproductionProgress>,
    },
}

impl Activity {
    /// A name for messages.
    pub fn name(&self) -> &'static str {
        match self {
            Self::Idle => "nothing",
            Self::Teleoperating(_) => "teleoperation",
            Self::Reproducing(_) => "a reproduction",
            Self::ClearingTable { .. } => "clearing the table",
        }
    }
}

/// Teleoperation, per arm (left then right).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TeleopStatus {
    /// Streaming, fixed orientation, clamped to the workspace.
    pub arms: [ArmTeleopStatus; 2],
    /// Whether each arm's target was in reach.
    pub reach: [Reach; 2],
    /// Each streaming arm's endpoint target, base frame.
    pub targets: [Option<Point3<f64>>; 2],
    /// Each arm not streaming whose hand is tracked: the posture a grip press would stream.
    pub previews: [Option<ArmPreview>; 2],
    /// Commands sent per second.
    pub command_rate_hz: f64,
    /// Age of the operator frame the last command came from, seconds.
    pub input_age_secs: f64,
    /// The operator's head yaw, whichever input drives (headset, desktop, trace), radians.
    pub operator_yaw: f64,
}

/// Where one reproduction step's time went, seconds (the thesis's timing figure).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StepTiming {
    /// Reading the robot's state.
    pub state_read_secs: f64,
    /// The policy: GMR, the controller's fusion of the frames, the gripper target.
    pub policy_secs: f64,
    /// Inverse kinematics (Embody's, or the robot's service).
    pub ik_secs: f64,
    /// The safety filter and the send.
    pub command_secs: f64,
}

impl StepTiming {
    /// The whole step.
    pub fn total_secs(&self) -> f64 {
        self.state_read_secs + self.policy_secs + self.ik_secs + self.command_secs
    }
}

/// One arm's part of a reproduction step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ArmProgress {
    /// The gripper's phase: open while looking for the grasp, closed while carrying.
    pub grip: Grip,
    /// The hand, base frame.
    pub hand: Point3<f64>,
    /// The step's hand target, base frame.
    pub target: Point3<f64>,
    /// Where the posture commanded this step puts the hand (forward kinematics), base frame;
    /// `None` while the arm holds.
    pub commanded: Option<Point3<f64>>,
    /// Whether the target was in reach.
    pub reach: Reach,
    /// The hand orientation commanded, base frame, when the task records one (else the gripper
    /// points down).
    pub orientation: Option<UnitQuaternion<f64>>,
}

/// How far a reproduction is.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ReproductionProgress {
    /// Steps run.
    pub step: usize,
    /// The time input, as a fraction of the demonstrations' length.
    pub fraction: f64,
    /// Per arm, indexed by [`Side`](embody_robot::Side); `None` for an arm the task does not
    /// use.
    pub arms: [Option<ArmProgress>; 2],
    /// The last step's timing.
    pub timing: StepTiming,
}

/// A recording in progress.
#[derive(Clone, Debug, PartialEq)]
pub struct RecordingStatus {
    /// The MCAP file.
    pub file: PathBuf,
    /// Samples so far.
    pub samples: u64,
    /// Seconds recorded.
    pub secs: f64,
}

/// Called when something a front end draws has changed.
pub type Waker = Arc<dyn Fn() + Send + Sync>;

/// The slots the session's threads write and front ends read; each write wakes the front end.
#[derive(Default)]
pub(super) struct StatusBoard {
    activity: Mutex<Activity>,
    training: Mutex<Option<TrainingStep>>,
    recording: Mutex<Option<RecordingStatus>>,
    last_error: Mutex<Option<SessionError>>,
    demonstrating: Mutex<Option<DemonstratingStatus>>,
    waker: Mutex<Option<Waker>>,
}

impl std::fmt::Debug for StatusBoard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("StatusBoard")
            .field("activity", &*self.activity.lock())
            .finish_non_exhaustive()
    }
}

impl StatusBoard {
    pub(super) fn activity(&self) -> Activity {
        self.activity.lock().clone()
    }

    pub(super) fn training(&self) -> Option<TrainingStep> {
        *self.training.lock()
    }

    pub(super) fn recording(&self) -> Option<RecordingStatus> {
        self.recording.lock().clone()
    }

    pub(super) fn last_error(&self) -> Option<SessionError> {
        self.last_error.lock().clone()
    }

    pub(super) fn demonstrating(&self) -> Option<DemonstratingStatus> {
        *self.demonstrating.lock()
    }

    pub(super) fn set_demonstrating(&self, status: Option<DemonstratingStatus>) {
        *self.demonstrating.lock() = status;
        self.changed();
    }

    pub(super) fn set_activity(&self, activity: Activity) {
        *self.activity.lock() = activity;
        self.changed();
    }

    pub(super) fn set_training(&self, step: Option<TrainingStep>) {
        *self.training.lock() = step;
        self.changed();
    }

    pub(super) fn set_recording(&self, recording: Option<RecordingStatus>) {
        *self.recording.lock() = recording;
        self.changed();
    }

    /// Records `error` as the last one and logs it.
    pub(super) fn report(&self, error: SessionError) {
        tracing::warn!("{error}");
        self.set_error(error);
    }

    /// Records `error` as the last one; the caller has logged it.
    pub(super) fn set_error(&self, error: SessionError) {
        *self.last_error.lock() = Some(error);
        self.changed();
    }

    pub(super) fn set_waker(&self, waker: Waker) {
        *self.waker.lock() = Some(waker);
    }

    /// Wakes the front end, if one listens.
    pub(super) fn changed(&self) {
        let waker = self.waker.lock().clone();
        if let Some(waker) = waker {
            waker();
        }
    }
}
