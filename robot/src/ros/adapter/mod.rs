//! [`RobotLink`] over ROS 1: Baxter's real interface (robot software 1.2.0), the same code for
//! the robot and for `embody sim`; with it, Baxter's cameras, `find_object_2d`'s detections, the
//! sub-task protocol, Baxter's IK service, and `embody sim`'s scene-setup services.
//!
//! Threads: a small tokio runtime owns the node. Subscribers overwrite latest-value slots
//! ([`receiving`]); [`RobotLink::send`] only writes the command slot and returns; a 100 Hz task
//! publishes the `JointCommand`s from the outgoing queue ([`outgoing`]) while an arm streams
//! ([`streaming`]); [`driver`] runs one session on the master at a time. Streaming stops (Baxter
//! then holds the arm within 0.2 s) on `Hold`, when `send` has not been called for
//! [`RosLinkConfig::send_timeout`], when the joint state is older than
//! [`RosLinkConfig::stale_after`], or while the master is gone (the node and its connections
//! stay, and are registered again when a master answers).

mod cameras;
mod driver;
mod ik_client;
mod outgoing;
mod receiving;
mod scene_client;
mod streaming;

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::time::{Duration, Instant};

use parking_lot::Mutex;
use roslibrust::ros1::{NodeHandle, ServiceClient};

use crate::ros::session::ConnectionSlot;

use self::cameras::Cameras;
use self::outgoing::{Outgoing, push_gripper};
use self::receiving::{Rates, Received};
use crate::ros::msg::baxter_core_msgs;
use crate::ros::objects::CameraMount;
use crate::ros::{GripperRequest, RosConfig, names};
use crate::{
    CameraFrame, CameraSource, Connection, DetectedObject, JointCommand, LinkError, LinkStatus,
    MessageRate, ObjectDetector, Robot, RobotCommand, RobotLink, RobotState, Side, StateFanout,
    StateReceiver, StateStream, StatusSource, SubtaskEvent, SubtaskProtocol,
};

/// Settings of [`RosLink`].
#[derive(Clone, Debug, PartialEq)]
pub struct RosLinkConfig {
    /// Master and node name. Default: `ROS_MASTER_URI`, node `/embody`.
    pub ros: RosConfig,
    /// Period of the `JointCommand` stream. Default 10 ms (100 Hz, as Baxter expects).
    pub stream_period: Duration,
    /// A joint state older than this stops streaming. Default 250 ms.
    pub stale_after: Duration,
    /// Without a [`RobotLink::send`] for this long streaming stops. Default 500 ms (callers
    /// send at 10 Hz or more).
    pub send_timeout: Duration,
    /// The camera `find_object_2d` reports in. Default: the thesis's mount.
    pub camera: CameraMount,
    /// Longest wait for Baxter's IK service. Default 1 s.
    pub ik_timeout: Duration,
    /// The camera's image topic at the start (e.g. `/cameras/head_camera/image`); `None`
    /// subscribes to none until one is chosen ([`CameraSource::choose_camera`]). Default `None`.
    pub camera_topic: Option<String>,
    /// Calibrate grippers that report uncalibrated (Baxter refuses `go` until then). Default
    /// true; the recorder turns it off, as it sends nothing.
    pub calibrate_grippers: bool,
}

impl Default for RosLinkConfig {
    fn default() -> Self {
        Self {
            ros: RosConfig::from_env("/embody"),
            stream_period: Duration::from_millis(10),
            stale_after: Duration::from_millis(250),
            send_timeout: Duration::from_millis(500),
            camera: CameraMount::thesis(),
            ik_timeout: Duration::from_secs(1),
            calibrate_grippers: true,
            camera_topic: None,
        }
    }
}

struct Shared {
    config: RosLinkConfig,
    /// The session's view of the master (streaming holds while it is down).
    connection: ConnectionSlot,
    rates: Rates,
    received: Mutex<Received>,
    cameras: Cameras,
    /// Every arm state, for recorders.
    states: StateFanout,
    /// `/robot/joint_states` messages the subscriber's queue lost.
    joint_states_dropped: Arc<AtomicU64>,
    outgoing: Mutex<Outgoing>,
    streaming: [AtomicBool; 2],
    node: Mutex<Option<NodeHandle>>,
    /// Baxter's IK service per arm, connected on first use (one TCP connection, persistent).
    ik_clients: Mutex<[Option<Arc<ServiceClient<baxter_core_msgs::SolvePositionIK>>>; 2]>,
    /// Wakes the stream task when a new command arrives, so it leaves at once rather than on
    /// the next 100 Hz tick.
    wake: tokio::sync::Notify,
}

/// Baxter over ROS 1. Dropping it stops streaming and leaves the master.
pub struct RosLink {
    shared: Arc<Shared>,
    connection: ConnectionSlot,
    runtime: Option<tokio::runtime::Runtime>,
}

impl std::fmt::Debug for RosLink {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("RosLink")
            .field("connection", &*self.connection.lock())
            .finish_non_exhaustive()
    }
}

impl RosLink {
    /// Whether the link is on the master.
    pub fn connection(&self) -> Connection {
        self.connection.lock().clone()
    }

    /// Whether `side`'s `JointCommand`s are being published now.
    pub fn is_streaming(&self, side: Side) -> bool {
        self.shared.streaming[side as usize].load(Ordering::Relaxed)
    }

    /// How old the newest joint state is; `None` before the first.
    pub fn joint_state_age(&self) -> Option<Duration> {
        self.shared
            .received
            .lock()
            .joint_states_at
            .map(|at| at.elapsed())
    }

    fn down(&self) -> Option<LinkError> {
        match &*self.connection.lock() {
            Connection::Connected | Connection::Stale { .. } => None,
            Connection::Connecting => Some(LinkError::Down {
                reason: format!("connecting to {}", self.shared.config.ros.master_uri),
            }),
            Connection::Down { reason } => Some(LinkError::Down {
                reason: reason.clone(),
            }),
        }
    }
}

impl Drop for RosLink {
    fn drop(&mut self) {
        if let Some(runtime) = self.runtime.take() {
            runtime.shutdown_timeout(Duration::from_secs(1));
        }
    }
}

impl RobotLink for RosLink {
    fn send(&self, command: &RobotCommand) -> Result<(), LinkError> {
        let fresh = self
            .joint_state_age()
            .is_some_and(|age| age <= self.shared.config.stale_after);
        let refused = self.down().or_else(|| {
            (!fresh).then(|| LinkError::Down {
                reason: match self.joint_state_age() {
                    Some(age) => format!("the joint state is {:.2} s old", age.as_secs_f64()),
                    None => "no joint state from the robot yet".to_owned(),
                },
            })
        });
        let mut outgoing = self.shared.outgoing.lock();
        if let Some(error) = refused {
            outgoing.arms = [None, None];
            return Err(error);
        }
        outgoing.sent_at = Some(Instant::now());
        let mut not_calibrated = None;
        let received = self.shared.received.lock();
        for side in Side::BOTH {
            let part = command.arm(side);
            outgoing.arms[side as usize] = match part.joints {
                JointCommand::Position(q) if q.is_finite() => Some(q),
                JointCommand::Position(_) | JointCommand::Hold => None,
            };
            if let Some(go) = part.gripper {
                if received.state.arm(side).gripper.calibrated {
                    push_gripper(&mut outgoing, side, GripperRequest::Go(go));
                } else {
                    not_calibrated = Some(side);
                }
            }
        }
        if let Some(head) = command.head {
            outgoing.head = Some(head);
        }
        drop(received);
        drop(outgoing);
        self.shared.wake.notify_one();
        match not_calibrated {
            Some(side) => Err(LinkError::GripperNotCalibrated { side }),
            None => Ok(()),
        }
    }

    fn latest_state(&self) -> Option<RobotState> {
        let received = self.shared.received.lock();
        received.joint_states_at.map(|_| received.state)
    }

    fn calibrate_gripper(&self, side: Side) -> Result<(), LinkError> {
        if let Some(error) = self.down() {
            return Err(error);
        }
        push_gripper(
            &mut self.shared.outgoing.lock(),
            side,
            GripperRequest::Calibrate,
        );
        Ok(())
    }
}

impl StateStream for RosLink {
    /// Every `/robot/joint_states` message with the arms' joints, stamped with its header time,
    /// with the endpoints, grippers and head as last received.
    fn stream_states(&self, capacity: usize) -> StateReceiver {
        self.shared.states.receiver(capacity)
    }
}

impl CameraSource for RosLink {
    /// The chosen image topic first, then the master's other image topics.
    fn camera_names(&self) -> Vec<String> {
        self.shared.cameras.names()
    }

    /// Subscribes to `camera`'s topics instead of the last choice's.
    fn choose_camera(&self, camera: &str) {
        self.shared.cameras.choose(camera);
    }

    /// Subscribes to `cameras`' topics too, beside the chosen one.
    fn deliver_also(&self, cameras: &[String]) {
        self.shared.cameras.deliver_also(cameras);
    }

    fn latest_frame(&self, camera: &str) -> Option<CameraFrame> {
        if !self.shared.cameras.delivers(camera) {
            return None;
        }
        self.shared.received.lock().cameras.frame(camera)
    }
}

impl ObjectDetector for RosLink {
    /// The objects in the latest `/objectsStamped` whose pose `/tf` gave, in the base frame.
    fn detected_objects(&self) -> Vec<DetectedObject> {
        let received = self.shared.received.lock();
        received
            .object_ids
            .iter()
            .filter_map(|id| {
                let pose = received.object_poses.get(id)?;
                Some(DetectedObject {
                    id: *id,
                    position_in_base: pose.translation.vector.into(),
                })
            })
            .collect()
    }
}

impl SubtaskProtocol for RosLink {
    /// Queued; published on the next stream tick.
    fn announce_subtask(&self, event: SubtaskEvent) -> Result<(), LinkError> {
        if let Some(error) = self.down() {
            return Err(error);
        }
        self.shared.outgoing.lock().subtasks.push(event);
        Ok(())
    }
}

impl StatusSource for RosLink {
    fn link_status(&self) -> LinkStatus {
        let connection = match self.connection() {
            Connection::Connected => match self.joint_state_age() {
                Some(age) if age <= self.shared.config.stale_after => Connection::Connected,
                Some(age) => Connection::Stale {
                    age_secs: age.as_secs_f64(),
                },
                None => Connection::Connecting,
            },
            other => other,
        };
        let rates = &self.shared.rates;
        let mut rates = vec![
            MessageRate {
                name: names::JOINT_STATES.to_owned(),
                per_sec: rates.joint_states.per_sec(),
            },
            MessageRate {
                name: names::OBJECTS_STAMPED.to_owned(),
                per_sec: rates.objects.per_sec(),
            },
        ];
        if let Some(topic) = self.shared.cameras.chosen() {
            rates.push(MessageRate {
                name: topic,
                per_sec: self.shared.rates.camera.per_sec(),
            });
        }
        LinkStatus {
            endpoint: self.shared.config.ros.master_uri.clone(),
            connection,
            rates,
        }
    }
}

impl RosLink {
    /// The robot behind `link`, with every capability the ROS adapter has (the scene setup
    /// answers only where the robot is `embody sim`).
    pub fn into_robot(link: Arc<Self>) -> Robot {
        Robot::new(link.clone(), link.clone())
            .with_cameras(link.clone())
            .with_detector(link.clone())
            .with_subtasks(link.clone())
            .with_ik_service(link.clone())
            .with_scene_setup(link.clone())
            .with_state_stream(link)
    }
}
