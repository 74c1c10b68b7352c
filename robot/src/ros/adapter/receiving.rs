//! The receiving side: Baxter's state, detections and the camera into latest-value slots.

use std::collections::BTreeMap;
use std::sync::Arc;
use std::time::{Duration, Instant};

use tokio::task::JoinSet;

use super::Shared;
use super::cameras::CameraSlots;
use super::outgoing::push_gripper;
use crate::ros::msg::{baxter_core_msgs, find_object_2d, sensor_msgs, tf2_msgs};
use crate::ros::receive::{self, Skipped};
use crate::ros::session::RosNode;
use crate::ros::{GripperRequest, convert, names, objects};
use crate::{Pose, RateMeter, RobotState, Side};

/// `/robot/joint_states` queue: 2 s at Baxter's 100 Hz, for a receiving task that stalls.
const JOINT_STATE_QUEUE: usize = 200;

/// How long a `calibrate` may take before it is sent again.
const CALIBRATE_RETRY: Duration = Duration::from_secs(1);

/// What the subscribers last received.
#[derive(Debug)]
pub(super) struct Received {
    pub(super) state: RobotState,
    pub(super) joint_states_at: Option<Instant>,
    pub(super) gripper_ids: [Option<u32>; 2],
    /// When `calibrate` was last sent (a message published before the robot's subscriber
    /// connected is lost, so it is repeated until the state says calibrated).
    pub(super) calibrate_requested_at: [Option<Instant>; 2],
    /// Ids in the latest `/objectsStamped`.
    pub(super) object_ids: Vec<u32>,
    /// Each object's latest pose in the base frame, from `/tf`.
    pub(super) object_poses: BTreeMap<u32, Pose>,
    /// The subscribed cameras' latest frames and calibrations.
    pub(super) cameras: CameraSlots,
}

impl Received {
    pub(super) fn new(state: RobotState) -> Self {
        Self {
            state,
            joint_states_at: None,
            gripper_ids: [None, None],
            calibrate_requested_at: [None, None],
            object_ids: Vec::new(),
            object_poses: BTreeMap::new(),
            cameras: CameraSlots::default(),
        }
    }
}

/// Message rates of the streams a status bar shows.
#[derive(Debug, Default)]
pub(super) struct Rates {
    pub(super) joint_states: RateMeter,
    pub(super) camera: RateMeter,
    pub(super) objects: RateMeter,
}

pub(super) async fn subscribe_state(
    node: &RosNode,
    shared: &Arc<Shared>,
    tasks: &mut JoinSet<String>,
) -> Result<(), String> {
    for side in Side::BOTH {
        let topic = names::endpoint_state(side);
        let s = Arc::clone(shared);
        receive::listen::<baxter_core_msgs::EndpointState>(node, tasks, &topic, move |msg| {
            if let Some(pose) = convert::pose_from_msg(&msg.pose) {
                s.received.lock().state.arm_mut(side).endpoint_in_base = pose;
            }
        })
        .await?;
        let topic = names::gripper_state(side);
        let s = Arc::clone(shared);
        receive::listen::<baxter_core_msgs::EndEffectorState>(node, tasks, &topic, move |msg| {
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
        })
        .await?;
    }
    let s = Arc::clone(shared);
    receive::listen::<baxter_core_msgs::HeadState>(node, tasks, names::HEAD_STATE, move |msg| {
        s.received.lock().state.head.is_turning = msg.isTurning;
    })
    .await?;
    let s = Arc::clone(shared);
    receive::listen::<find_object_2d::ObjectsStamped>(
        node,
        tasks,
        names::OBJECTS_STAMPED,
        move |msg| {
            s.rates.objects.tick();
            s.received.lock().object_ids = objects::object_ids(&msg);
        },
    )
    .await?;
    let s = Arc::clone(shared);
    receive::listen::<tf2_msgs::TFMessage>(node, tasks, names::TF, move |msg| {
        let mut received = s.received.lock();
        for id in received.object_ids.clone() {
            if let Some(pose) = objects::object_in_base(&msg, id, &s.config.camera) {
                received.object_poses.insert(id, pose);
            }
        }
    })
    .await?;
    // Last: while roslibrust sets up connections, messages of those already set up stall
    // (seen as gaps of up to 1 s on two cores), so the state flows once the rest is set up.
    let sub = node
        .subscribe::<sensor_msgs::JointState>(names::JOINT_STATES, JOINT_STATE_QUEUE)
        .await?;
    let s = Arc::clone(shared);
    tasks.spawn(receive::for_each(
        sub,
        names::JOINT_STATES.to_owned(),
        Skipped::Counted(Arc::clone(&shared.joint_states_dropped)),
        move |msg| {
            let mut received = s.received.lock();
            let mut state = received.state;
            match convert::apply_joint_state(&msg, &mut state) {
                // Baxter also publishes messages with only the grippers' joints; those don't count
                // as an arm state.
                Ok(0) => {}
                Ok(_) => {
                    s.rates.joint_states.tick();
                    let now = Instant::now();
                    state.stamp_secs = convert::stamp_secs(&msg.header)
                        .unwrap_or_else(|| convert::secs(&convert::ros_now()));
                    received.state = state;
                    received.joint_states_at = Some(now);
                    drop(received);
                    s.states.send(&state);
                }
                Err(e) => tracing::warn!("ignored a joint state: {e}"),
            }
        },
    ));
    Ok(())
}
