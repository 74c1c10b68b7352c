//! [`RobotLink`] over ROS 1: Baxter's real interface (robot software 1.2.0), the same code for
//! the robot and for `embody sim`.
//!
//! Threads: a small tokio runtime owns the node. Subscribers overwrite latest-value slots;
//! [`RobotLink::send`] only writes the command slot and returns; a 100 Hz task publishes the
//! `JointCommand`s while an arm streams. Streaming stops (Baxter then holds the arm within
//! 0.2 s) on `Hold`, when `send` has not been called for [`RosLinkConfig::send_timeout`], when
//! the joint state is older than [`RosLinkConfig::stale_after`], or when the master is gone.

use std::collections::BTreeMap;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use parking_lot::Mutex;
use roslibrust::ros1::{NodeHandle, Publisher, ServiceClient};
use tokio::task::JoinSet;

use crate::ros::camera::{self, CameraFrame, CameraIntrinsics};
use crate::ros::msg::{
    baxter_core_msgs, find_object_2d, geometry_msgs, sensor_msgs, std_msgs, tf2_msgs,
};
use crate::ros::{
    CameraMount, Connection, DetectedObject, GripperRequest, RosConfig, convert, names, objects,
};
use crate::ros::{receive, session};
use crate::{
    Baxter, GripperCommand, HeadCommand, IkSolution, JointCommand, JointPositions, LinkError, Pose,
    RobotCommand, RobotLink, RobotState, SceneState, Side,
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
    /// The camera's image topic (e.g. `/cameras/head_camera/image`); `None` subscribes to no
    /// camera. Default `None`.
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

/// Why Baxter's IK service gave no answer.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum RobotIkError {
    /// Not connected to the master.
    #[error("not connected to the ROS master")]
    NotConnected,
    /// The call failed or took longer than the timeout.
    #[error("IK service {service}: {reason}")]
    Call {
        /// The service name.
        service: String,
        /// What went wrong.
        reason: String,
    },
    /// The service found no solution.
    #[error("IK service found no solution")]
    NoSolution,
}

/// What the subscribers last received.
#[derive(Debug)]
struct Received {
    state: RobotState,
    joint_states_at: Option<Instant>,
    gripper_ids: [Option<u32>; 2],
    /// When `calibrate` was last sent (a message published before the robot's subscriber
    /// connected is lost, so it is repeated until the state says calibrated).
    calibrate_requested_at: [Option<Instant>; 2],
    /// Ids in the latest `/objectsStamped`.
    object_ids: Vec<u32>,
    /// Each object's latest pose in the base frame, from `/tf`.
    object_poses: BTreeMap<u32, Pose>,
    camera_frame: Option<CameraFrame>,
    camera_intrinsics: Option<CameraIntrinsics>,
}

/// What the caller last asked for.
#[derive(Debug, Default)]
struct Outgoing {
    arms: [Option<JointPositions>; 2],
    sent_at: Option<Instant>,
    head: Option<HeadCommand>,
    grippers: Vec<(Side, GripperRequest)>,
    subtasks: Vec<SubtaskEvent>,
}

/// The thesis's sub-task protocol, so that "clear the table" runs object after object.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SubtaskEvent {
    /// The next object to move is here (base frame), published on `/initial_position`.
    Start(nalgebra::Point3<f64>),
    /// The current object is in the box, published on `/subtask_done`.
    Done,
}

/// How long a `calibrate` may take before it is sent again.
const CALIBRATE_RETRY: Duration = Duration::from_secs(1);

/// Grippers commands kept between two stream ticks at most (more is a caller bug; dropped).
const MAX_PENDING_GRIPPER_COMMANDS: usize = 8;

struct Shared {
    config: RosLinkConfig,
    received: Mutex<Received>,
    outgoing: Mutex<Outgoing>,
    streaming: [AtomicBool; 2],
    node: Mutex<Option<NodeHandle>>,
    /// Baxter's IK service per arm, connected on first use (one TCP connection, persistent).
    ik_clients: Mutex<[Option<Arc<ServiceClient<baxter_core_msgs::SolvePositionIK>>>; 2]>,
    /// Wakes the stream task when a new command arrives, so it leaves at once rather than on
    /// the next 100 Hz tick.
    wake: tokio::sync::Notify,
    origin: Instant,
}

/// Baxter over ROS 1. Dropping it stops streaming and leaves the master.
pub struct RosLink {
    shared: Arc<Shared>,
    connection: Arc<Mutex<Connection>>,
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
    /// Starts connecting as `config` says and returns at once; the link retries with backoff
    /// until the master answers ([`Self::connection`] tells).
    pub fn connect(config: RosLinkConfig) -> std::io::Result<Self> {
        let baxter = Baxter::embedded()
            .map_err(|e| std::io::Error::other(format!("Embody's Baxter description: {e}")))?;
        let runtime = session::runtime("embody-ros")?;
        let connection = Arc::new(Mutex::new(Connection::Connecting));
        let shared = Arc::new(Shared {
            config: config.clone(),
            received: Mutex::new(Received {
                state: RobotState::at_rest(&baxter, 0.0),
                joint_states_at: None,
                gripper_ids: [None, None],
                calibrate_requested_at: [None, None],
                object_ids: Vec::new(),
                object_poses: BTreeMap::new(),
                camera_frame: None,
                camera_intrinsics: None,
            }),
            outgoing: Mutex::new(Outgoing::default()),
            streaming: [AtomicBool::new(false), AtomicBool::new(false)],
            node: Mutex::new(None),
            ik_clients: Mutex::new([None, None]),
            wake: tokio::sync::Notify::new(),
            origin: Instant::now(),
        });
        let session_shared = Arc::clone(&shared);
        runtime.spawn(session::supervise(
            config.ros.clone(),
            Arc::clone(&connection),
            move |node| run_session(node, Arc::clone(&session_shared)),
        ));
        Ok(Self {
            shared,
            connection,
            runtime: Some(runtime),
        })
    }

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

    /// The newest camera frame (compressed or raw), if a camera topic is set and one arrived.
    pub fn latest_camera_frame(&self) -> Option<CameraFrame> {
        self.shared.received.lock().camera_frame.clone()
    }

    /// The camera's intrinsics from its `camera_info`, once one arrived.
    pub fn camera_intrinsics(&self) -> Option<CameraIntrinsics> {
        self.shared.received.lock().camera_intrinsics.clone()
    }

    /// The objects in the latest `/objectsStamped` whose pose `/tf` gave, in the base frame.
    pub fn detected_objects(&self) -> Vec<DetectedObject> {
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

    /// Publishes a sub-task event (queued; sent on the next stream tick).
    pub fn announce_subtask(&self, event: SubtaskEvent) -> Result<(), LinkError> {
        if let Some(error) = self.down() {
            return Err(error);
        }
        self.shared.outgoing.lock().subtasks.push(event);
        Ok(())
    }

    /// Solves IK with Baxter's own service (`--ik robot`, as the thesis did). Blocks for at
    /// most [`RosLinkConfig::ik_timeout`]; call it off the 100 Hz loop.
    pub fn solve_ik_on_robot(
        &self,
        side: Side,
        target: &Pose,
        seed: &JointPositions,
    ) -> Result<IkSolution, RobotIkError> {
        let node = self
            .shared
            .node
            .lock()
            .clone()
            .ok_or(RobotIkError::NotConnected)?;
        let runtime = self.runtime.as_ref().ok_or(RobotIkError::NotConnected)?;
        let service = names::ik_service(side);
        let request = ik_request(side, target, seed);
        let cached = self.shared.ik_clients.lock()[side as usize].clone();
        let call = async {
            let client = match cached {
                Some(client) => client,
                None => {
                    let client = Arc::new(
                        node.service_client::<baxter_core_msgs::SolvePositionIK>(&service)
                            .await
                            .map_err(|e| e.to_string())?,
                    );
                    self.shared.ik_clients.lock()[side as usize] = Some(Arc::clone(&client));
                    client
                }
            };
            client.call(&request).await.map_err(|e| e.to_string())
        };
        let call_error = |reason: String| RobotIkError::Call {
            service: service.clone(),
            reason,
        };
        let response = runtime
            .block_on(async { tokio::time::timeout(self.shared.config.ik_timeout, call).await })
            .map_err(|_| call_error("timed out".to_owned()))?
            .map_err(|e| {
                // A failed call may mean the service moved: reconnect next time.
                self.shared.ik_clients.lock()[side as usize] = None;
                call_error(e)
            })?;
        let valid = response.isValid.first().copied().unwrap_or(false);
        let joints = response.joints.first().filter(|_| valid);
        let Some(joints) = joints else {
            return Err(RobotIkError::NoSolution);
        };
        let mut state = self.shared.received.lock().state;
        convert::apply_joint_state(joints, &mut state)
            .map_err(|e| call_error(format!("malformed answer: {e}")))?;
        Ok(IkSolution {
            joints: state.arm(side).joints,
            position_error_m: 0.0,
            orientation_error_rad: 0.0,
            iterations: 0,
        })
    }

    fn down(&self) -> Option<LinkError> {
        match &*self.connection.lock() {
            Connection::Connected => None,
            Connection::Connecting => Some(LinkError::Down {
                reason: format!("connecting to {}", self.shared.config.ros.master_uri),
            }),
            Connection::Down { reason } => Some(LinkError::Down {
                reason: reason.clone(),
            }),
        }
    }
}

fn ik_request(
    side: Side,
    target: &Pose,
    seed: &JointPositions,
) -> baxter_core_msgs::SolvePositionIKRequest {
    baxter_core_msgs::SolvePositionIKRequest {
        pose_stamp: vec![geometry_msgs::PoseStamped {
            header: convert::header("base"),
            pose: convert::pose_to_msg(target),
        }],
        seed_angles: vec![sensor_msgs::JointState {
            header: convert::header("base"),
            name: side.joint_names().iter().map(|n| (*n).to_owned()).collect(),
            position: seed.to_array().to_vec(),
            ..Default::default()
        }],
        seed_mode: baxter_core_msgs::SolvePositionIKRequest::SEED_AUTO,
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

    fn scene(&self) -> Option<SceneState> {
        None
    }
}

fn push_gripper(outgoing: &mut Outgoing, side: Side, request: GripperRequest) {
    if outgoing.grippers.len() < MAX_PENDING_GRIPPER_COMMANDS {
        outgoing.grippers.push((side, request));
    } else {
        tracing::warn!(
            ?side,
            "gripper commands arrive faster than 100 Hz; dropped one"
        );
    }
}

/// One session on the master: subscribe to Baxter's state, advertise its commands, stream.
async fn run_session(node: NodeHandle, shared: Arc<Shared>) -> Result<(), String> {
    let mut tasks = JoinSet::new();
    subscribe_state(&node, &shared, &mut tasks).await?;
    let publishers = CommandPublishers::advertise(&node).await?;
    {
        let mut received = shared.received.lock();
        received.calibrate_requested_at = [None, None];
    }
    *shared.node.lock() = Some(node.clone());
    let _ended = SessionEnd(Arc::clone(&shared));
    tasks.spawn(stream_loop(Arc::clone(&shared), publishers));
    let reason = tasks
        .join_next()
        .await
        .map(|done| done.unwrap_or_else(|e| format!("a ROS link task failed: {e}")))
        .unwrap_or_default();
    Err(reason)
}

/// However a session ends (it fails, or the master goes and it is dropped): nothing streams.
struct SessionEnd(Arc<Shared>);

impl Drop for SessionEnd {
    fn drop(&mut self) {
        let Self(shared) = self;
        *shared.node.lock() = None;
        *shared.ik_clients.lock() = [None, None];
        shared.outgoing.lock().arms = [None, None];
        for streaming in &shared.streaming {
            streaming.store(false, Ordering::Relaxed);
        }
    }
}

async fn subscribe_state(
    node: &NodeHandle,
    shared: &Arc<Shared>,
    tasks: &mut JoinSet<String>,
) -> Result<(), String> {
    let sub = receive::subscribe::<sensor_msgs::JointState>(node, names::JOINT_STATES).await?;
    let s = Arc::clone(shared);
    tasks.spawn(receive::for_each(
        sub,
        names::JOINT_STATES.to_owned(),
        move |msg| {
            let mut received = s.received.lock();
            let mut state = received.state;
            match convert::apply_joint_state(&msg, &mut state) {
                // Baxter also publishes messages with only the grippers' joints; those don't count
                // as an arm state.
                Ok(0) => {}
                Ok(_) => {
                    let now = Instant::now();
                    state.stamp_secs = now.duration_since(s.origin).as_secs_f64();
                    received.state = state;
                    received.joint_states_at = Some(now);
                }
                Err(e) => tracing::warn!("ignored a joint state: {e}"),
            }
        },
    ));
    for side in Side::BOTH {
        let topic = names::endpoint_state(side);
        let sub = receive::subscribe::<baxter_core_msgs::EndpointState>(node, &topic).await?;
        let s = Arc::clone(shared);
        tasks.spawn(receive::for_each(sub, topic, move |msg| {
            if let Some(pose) = convert::pose_from_msg(&msg.pose) {
                s.received.lock().state.arm_mut(side).endpoint_in_base = pose;
            }
        }));
        let topic = names::gripper_state(side);
        let sub = receive::subscribe::<baxter_core_msgs::EndEffectorState>(node, &topic).await?;
        let s = Arc::clone(shared);
        tasks.spawn(receive::for_each(sub, topic, move |msg| {
            let gripper = convert::gripper_state_from_msg(&msg);
            let mut received = s.received.lock();
            received.state.arm_mut(side).gripper = gripper;
            received.gripper_ids[side as usize] = Some(msg.id);
            // Baxter refuses `go` until calibrated: calibrate, once a second until it is.
            let requested = &mut received.calibrate_requested_at[side as usize];
            if s.config.calibrate_grippers
                && !gripper.calibrated
                && requested.is_none_or(|at| at.elapsed() > CALIBRATE_RETRY)
            {
                *requested = Some(Instant::now());
                drop(received);
                tracing::info!(?side, "calibrating the gripper");
                push_gripper(&mut s.outgoing.lock(), side, GripperRequest::Calibrate);
            }
        }));
    }
    let sub = receive::subscribe::<baxter_core_msgs::HeadState>(node, names::HEAD_STATE).await?;
    let s = Arc::clone(shared);
    tasks.spawn(receive::for_each(
        sub,
        names::HEAD_STATE.to_owned(),
        move |msg| {
            s.received.lock().state.head.is_turning = msg.isTurning;
        },
    ));
    let sub =
        receive::subscribe::<find_object_2d::ObjectsStamped>(node, names::OBJECTS_STAMPED).await?;
    let s = Arc::clone(shared);
    tasks.spawn(receive::for_each(
        sub,
        names::OBJECTS_STAMPED.to_owned(),
        move |msg| {
            s.received.lock().object_ids = objects::object_ids(&msg);
        },
    ));
    let sub = receive::subscribe::<tf2_msgs::TFMessage>(node, names::TF).await?;
    let s = Arc::clone(shared);
    tasks.spawn(receive::for_each(sub, names::TF.to_owned(), move |msg| {
        let mut received = s.received.lock();
        for id in received.object_ids.clone() {
            if let Some(pose) = objects::object_in_base(&msg, id, &s.config.camera) {
                received.object_poses.insert(id, pose);
            }
        }
    }));
    if let Some(topic) = &shared.config.camera_topic {
        subscribe_camera(node, shared, tasks, topic).await?;
    }
    Ok(())
}

async fn subscribe_camera(
    node: &NodeHandle,
    shared: &Arc<Shared>,
    tasks: &mut JoinSet<String>,
    topic: &str,
) -> Result<(), String> {
    let (raw, compressed, info) = camera::camera_topics(topic);
    let sub = receive::subscribe::<sensor_msgs::CompressedImage>(node, &compressed).await?;
    let s = Arc::clone(shared);
    tasks.spawn(receive::for_each(sub, compressed, move |msg| {
        s.received.lock().camera_frame = Some(camera::frame_from_compressed(msg));
    }));
    let sub = receive::subscribe::<sensor_msgs::Image>(node, &raw).await?;
    let s = Arc::clone(shared);
    tasks.spawn(receive::for_each(
        sub,
        raw.clone(),
        move |msg| match camera::frame_from_raw(msg) {
            Some(frame) => s.received.lock().camera_frame = Some(frame),
            None => tracing::warn!(topic = %raw, "ignored an image shorter than step x height"),
        },
    ));
    let sub = receive::subscribe::<sensor_msgs::CameraInfo>(node, &info).await?;
    let s = Arc::clone(shared);
    tasks.spawn(receive::for_each(sub, info, move |msg| {
        if let Some(intrinsics) = camera::intrinsics(&msg) {
            s.received.lock().camera_intrinsics = Some(intrinsics);
        }
    }));
    Ok(())
}

struct CommandPublishers {
    joints: [Publisher<baxter_core_msgs::JointCommand>; 2],
    grippers: [Publisher<baxter_core_msgs::EndEffectorCommand>; 2],
    head: Publisher<baxter_core_msgs::HeadPanCommand>,
    initial_position: Publisher<geometry_msgs::Point>,
    subtask_done: Publisher<std_msgs::Bool>,
}

impl CommandPublishers {
    async fn advertise(node: &NodeHandle) -> Result<Self, String> {
        async fn advertise<T: roslibrust::RosMessageType>(
            node: &NodeHandle,
            topic: &str,
        ) -> Result<Publisher<T>, String> {
            node.advertise::<T>(topic, 10, false)
                .await
                .map_err(|e| format!("advertising {topic}: {e}"))
        }
        Ok(Self {
            joints: [
                advertise(node, &names::joint_command(Side::Left)).await?,
                advertise(node, &names::joint_command(Side::Right)).await?,
            ],
            grippers: [
                advertise(node, &names::gripper_command(Side::Left)).await?,
                advertise(node, &names::gripper_command(Side::Right)).await?,
            ],
            head: advertise(node, names::HEAD_PAN_COMMAND).await?,
            initial_position: advertise(node, names::INITIAL_POSITION).await?,
            subtask_done: advertise(node, names::SUBTASK_DONE).await?,
        })
    }
}

/// Publish the streaming arms' targets, then head and gripper commands: at once when a
/// command arrives, and every 10 ms after the last one while an arm streams.
async fn stream_loop(shared: Arc<Shared>, publishers: CommandPublishers) -> String {
    let config = &shared.config;
    let mut interval = tokio::time::interval(config.stream_period);
    interval.set_missed_tick_behavior(tokio::time::MissedTickBehavior::Skip);
    let mut was_stale = false;
    loop {
        tokio::select! {
            _ = interval.tick() => {}
            _ = shared.wake.notified() => interval.reset(),
        }
        let (age, ids) = {
            let received = shared.received.lock();
            (
                received.joint_states_at.map(|at| at.elapsed()),
                received.gripper_ids,
            )
        };
        let stale = age.is_none_or(|age| age > config.stale_after);
        let (arms, head, grippers, subtasks) = {
            let mut outgoing = shared.outgoing.lock();
            let idle = outgoing
                .sent_at
                .is_none_or(|at| at.elapsed() > config.send_timeout);
            if stale || idle {
                outgoing.arms = [None, None];
            }
            (
                outgoing.arms,
                outgoing.head.take(),
                std::mem::take(&mut outgoing.grippers),
                std::mem::take(&mut outgoing.subtasks),
            )
        };
        if stale && !was_stale && age.is_some() {
            tracing::warn!("the robot's joint state is stale; streaming stopped, the arms hold");
        }
        was_stale = stale;
        for side in Side::BOTH {
            let target = arms[side as usize];
            shared.streaming[side as usize].store(target.is_some(), Ordering::Relaxed);
            if let Some(q) = target {
                let msg = convert::joint_command_msg(side, &q);
                if let Err(e) = publishers.joints[side as usize].publish(&msg).await {
                    return format!("publishing a joint command: {e}");
                }
            }
        }
        if let Some(head) = head
            && let Err(e) = publishers
                .head
                .publish(&convert::head_command_msg(&head))
                .await
        {
            return format!("publishing a head command: {e}");
        }
        for event in subtasks {
            let sent = match event {
                SubtaskEvent::Start(p) => {
                    let point = geometry_msgs::Point {
                        x: p.x,
                        y: p.y,
                        z: p.z,
                    };
                    publishers.initial_position.publish(&point).await
                }
                SubtaskEvent::Done => {
                    publishers
                        .subtask_done
                        .publish(&std_msgs::Bool { data: true })
                        .await
                }
            };
            if let Err(e) = sent {
                return format!("publishing a sub-task event: {e}");
            }
        }
        for (side, request) in grippers {
            let Some(id) = ids[side as usize] else {
                tracing::warn!(?side, "no gripper state yet; dropped a gripper command");
                continue;
            };
            let msg = match request {
                GripperRequest::Calibrate => convert::gripper_calibrate_msg(id),
                GripperRequest::Go(GripperCommand { position }) => {
                    convert::gripper_go_msg(id, GripperCommand { position })
                }
            };
            if let Err(e) = publishers.grippers[side as usize].publish(&msg).await {
                return format!("publishing a gripper command: {e}");
            }
        }
    }
}
