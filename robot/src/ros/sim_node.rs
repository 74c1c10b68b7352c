//! `embody sim` on ROS: the simulated Baxter served on a ROS 1 master with Baxter's topics,
//! types and rates, so the ROS adapter drives it exactly as it drives the robot; beside them, its
//! own scene-setup services, which put its objects and box down.

use std::sync::Arc;
use std::time::{Duration, Instant};

use parking_lot::Mutex;
use roslibrust::RosMessageType;
use roslibrust::codegen::integral_types::Time;
use roslibrust::ros1::Publisher;
use tokio::task::JoinSet;

use super::camera;
use super::convert::{self, GripperRequest};
use super::msg::{baxter_core_msgs, geometry_msgs, sensor_msgs, std_msgs};
use super::names;
use super::objects::{self, CameraMount};
use super::receive::{Skipped, for_each, listen, subscribe};
use super::scene_setup;
use super::session::{self, ConnectionSlot, RosConfig, RosNode};
use super::sim_ik_service;
use crate::warn_limit::WarnLimiter;
use crate::{
    Baxter, CameraSource, Connection, HeadCommand, JointCommand, JointPositions, LinkError,
    ObjectDetector, RobotCommand, RobotLink, RobotState, SceneSetup, Side, SimLink, SimStepping,
    StateStream,
};

/// The hardware id the simulated grippers report (commands must carry it, as on Baxter).
pub const SIM_GRIPPER_ID: u32 = 65538;

/// Settings of [`SimNode`].
#[derive(Clone, Debug, PartialEq)]
pub struct SimNodeConfig {
    /// Master and node name. Default: `ROS_MASTER_URI`, node `/embody_sim`.
    pub ros: RosConfig,
    /// The camera the simulated `find_object_2d` reports in. Default: the thesis's mount.
    pub camera: CameraMount,
    /// Period of `/robot/joint_states`, endpoint, head and gripper states. Default 10 ms
    /// (Baxter's 100 Hz).
    pub state_period: Duration,
    /// Period of `/robot/state`, `/objectsStamped` and `/tf`. Default 100 ms.
    pub slow_period: Duration,
    /// Without a joint command for this long an arm holds. Default 0.2 s (as Baxter).
    pub command_timeout: Duration,
    /// The cameras to publish, as (camera name in the [`CameraSource`] given to
    /// [`SimNode::spawn`], image topic): JPEG on `<topic>/compressed` with the sibling
    /// `camera_info`. Default none.
    pub camera_topics: Vec<(String, String)>,
}

impl Default for SimNodeConfig {
    fn default() -> Self {
        Self {
            ros: RosConfig::from_env("/embody_sim"),
            camera: CameraMount::thesis(),
            state_period: Duration::from_millis(10),
            slow_period: Duration::from_millis(100),
            command_timeout: Duration::from_millis(200),
            camera_topics: Vec::new(),
        }
    }
}

/// Commands received since the last tick.
#[derive(Debug)]
struct Inbox {
    arms: [Option<(JointPositions, Instant)>; 2],
    head: Option<HeadCommand>,
    grippers: Vec<(Side, GripperRequest)>,
    enabled: bool,
}

impl Inbox {
    /// This tick's command: arms commanded within `timeout` move, others hold.
    fn take_command(&mut self, timeout: Duration) -> (RobotCommand, Vec<Side>) {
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

/// The simulated Baxter on a ROS master. Dropping it leaves the master and stops the sim.
pub struct SimNode {
    connection: ConnectionSlot,
    runtime: Option<tokio::runtime::Runtime>,
    _stepping: SimStepping,
}

impl SimNode {
    /// Steps `link` in real time and serves it as `config` says, with the images of `cameras`
    /// (drawn outside this crate), reconnecting to the master whenever it goes and returns.
    pub fn spawn(
        link: SimLink,
        cameras: Option<Arc<dyn CameraSource>>,
        config: SimNodeConfig,
    ) -> std::io::Result<Self> {
        let stepping = link.spawn_real_time(config.state_period)?;
        let runtime = session::runtime("embody-sim-ros")?;
        let connection: ConnectionSlot = Arc::new(Mutex::new(Connection::Connecting));
        let ros = config.ros.clone();
        runtime.spawn(session::supervise(
            ros,
            Arc::clone(&connection),
            move |node| serve(node, link.clone(), cameras.clone(), config.clone()),
        ));
        Ok(Self {
            connection,
            runtime: Some(runtime),
            _stepping: stepping,
        })
    }

    /// Whether the node is on the master.
    pub fn connection(&self) -> Connection {
        self.connection.lock().clone()
    }
}

impl Drop for SimNode {
    fn drop(&mut self) {
        if let Some(runtime) = self.runtime.take() {
            runtime.shutdown_timeout(Duration::from_secs(1));
        }
    }
}

async fn advertise<T: RosMessageType>(
    node: &RosNode,
    topic: &str,
    latching: bool,
) -> Result<Publisher<T>, String> {
    node.advertise::<T>(topic, 10, latching).await
}

/// States the state loop can fall behind the simulator by: 1 s at 100 Hz. A publisher's queue
/// holds as many, so that catching up loses nothing on the way to each subscriber.
const STATE_BACKLOG: usize = 100;

async fn advertise_state<T: RosMessageType>(
    node: &RosNode,
    topic: &str,
) -> Result<Publisher<T>, String> {
    node.advertise::<T>(topic, STATE_BACKLOG, false).await
}

async fn publish<T: RosMessageType>(publisher: &Publisher<T>, message: &T) -> Result<(), String> {
    publisher
        .publish(message)
        .await
        .map_err(|e| format!("publishing: {e}"))
}

/// One session on the master: advertise, subscribe, then tick until something fails.
async fn serve(
    node: Arc<RosNode>,
    link: SimLink,
    cameras: Option<Arc<dyn CameraSource>>,
    config: SimNodeConfig,
) -> Result<(), String> {
    let inbox = Arc::new(Mutex::new(Inbox {
        arms: [None, None],
        head: None,
        grippers: Vec::new(),
        enabled: true,
    }));
    let mut tasks = JoinSet::new();
    for side in Side::BOTH {
        let topic = names::joint_command(side);
        let sub = subscribe::<baxter_core_msgs::JointCommand>(&node, &topic).await?;
        let (arm_inbox, arm_link) = (Arc::clone(&inbox), link.clone());
        let mut warnings = WarnLimiter::default();
        tasks.spawn(for_each(
            sub,
            topic.clone(),
            Skipped::Expected,
            move |msg| {
                let Some(state) = arm_link.latest_state() else {
                    return;
                };
                for name in &msg.names {
                    if !side.joint_names().contains(&name.as_str()) {
                        warnings.warn(&format!("name {name}"), || {
                            format!(
                                "{topic}: ignored the joint name {name:?}, not one of this arm's"
                            )
                        });
                    }
                }
                match convert::joint_command_target(side, &msg, &state.arm(side).joints) {
                    Ok(target) => {
                        arm_inbox.lock().arms[side as usize] = Some((target, Instant::now()));
                    }
                    Err(e) => warnings
                        .warn(&format!("refused {:?}", std::mem::discriminant(&e)), || {
                            format!("{topic}: refused a joint command: {e}")
                        }),
                }
            },
        ));
        let topic = names::gripper_command(side);
        let sub = subscribe::<baxter_core_msgs::EndEffectorCommand>(&node, &topic).await?;
        let gripper_inbox = Arc::clone(&inbox);
        let mut warnings = WarnLimiter::default();
        tasks.spawn(for_each(sub, topic.clone(), Skipped::Expected, move |msg| {
            if msg.id != SIM_GRIPPER_ID {
                warnings.warn("id", || {
                    format!("{topic}: ignored a command for end effector id {}, not {SIM_GRIPPER_ID}", msg.id)
                });
                return;
            }
            match convert::gripper_request(&msg) {
                Ok(request) => gripper_inbox.lock().grippers.push((side, request)),
                Err(e) => warnings.warn("command", || format!("{topic}: refused: {e}")),
            }
        }));
    }
    let head_inbox = Arc::clone(&inbox);
    listen::<baxter_core_msgs::HeadPanCommand>(
        &node,
        &mut tasks,
        names::HEAD_PAN_COMMAND,
        move |msg| {
            head_inbox.lock().head = Some(convert::head_command_from_msg(&msg));
        },
    )
    .await?;
    let enable_inbox = Arc::clone(&inbox);
    listen::<std_msgs::Bool>(&node, &mut tasks, names::SET_SUPER_ENABLE, move |msg| {
        tracing::info!(enabled = msg.data, "set_super_enable");
        enable_inbox.lock().enabled = msg.data;
    })
    .await?;
    let mut services = Vec::new();
    for side in Side::BOTH {
        services.push(sim_ik_service::advertise(&node, &link, side).await?);
    }
    services.extend(scene_setup::advertise(&node, &link).await?);
    let states = StatePublishers::advertise(&node).await?;
    let slow = SlowPublishers::advertise(&node).await?;
    tasks.spawn(state_loop(link.clone(), states, inbox, config.clone()));
    for (name, topic) in config.camera_topics.iter().filter(|_| cameras.is_some()) {
        let Some(cameras) = cameras.clone() else {
            break;
        };
        let (_, compressed, info) = camera::camera_topics(topic);
        let publishers = (
            advertise(&node, &compressed, false).await?,
            advertise(&node, &info, false).await?,
        );
        tasks.spawn(camera_loop(
            cameras,
            name.clone(),
            publishers,
            config.state_period,
        ));
    }
    tasks.spawn(slow_loop(link, slow, config));
    let reason = tasks
        .join_next()
        .await
        .map(|done| done.unwrap_or_else(|e| format!("a sim node task failed: {e}")))
        .unwrap_or_default();
    drop(services);
    Err(reason)
}

struct StatePublishers {
    joint_states: Publisher<sensor_msgs::JointState>,
    endpoints: [Publisher<baxter_core_msgs::EndpointState>; 2],
    grippers: [Publisher<baxter_core_msgs::EndEffectorState>; 2],
    head: Publisher<baxter_core_msgs::HeadState>,
}

impl StatePublishers {
    async fn advertise(node: &RosNode) -> Result<Self, String> {
        Ok(Self {
            joint_states: advertise_state(node, names::JOINT_STATES).await?,
            endpoints: [
                advertise_state(node, &names::endpoint_state(Side::Left)).await?,
                advertise_state(node, &names::endpoint_state(Side::Right)).await?,
            ],
            grippers: [
                advertise_state(node, &names::gripper_state(Side::Left)).await?,
                advertise_state(node, &names::gripper_state(Side::Right)).await?,
            ],
            head: advertise_state(node, names::HEAD_STATE).await?,
        })
    }

    /// Publishes `state`, stamped `stamp`; `seq` numbers the joint states (as roscpp and rospy
    /// number every message of a publisher).
    async fn publish(
        &self,
        baxter: &Baxter,
        state: &RobotState,
        stamp: Time,
        seq: u32,
    ) -> Result<(), String> {
        let mut joint_states = convert::joint_state_msg(state);
        joint_states.header.seq = seq;
        joint_states.header.stamp = stamp.clone();
        publish(&self.joint_states, &joint_states).await?;
        for side in Side::BOTH {
            let arm = state.arm(side);
            let mut endpoint = endpoint_msg(baxter, side, state);
            endpoint.header.stamp = stamp.clone();
            publish(&self.endpoints[side as usize], &endpoint).await?;
            let mut gripper = convert::gripper_state_msg(SIM_GRIPPER_ID, &arm.gripper);
            gripper.timestamp = stamp.clone();
            publish(&self.grippers[side as usize], &gripper).await?;
        }
        publish(&self.head, &convert::head_state_msg(&state.head)).await
    }
}

/// The endpoint pose and its twist (Jacobian times joint velocities), base frame.
fn endpoint_msg(
    baxter: &Baxter,
    side: Side,
    state: &RobotState,
) -> baxter_core_msgs::EndpointState {
    let arm = state.arm(side);
    let (_, jacobian) = baxter
        .arm(side)
        .forward_with_jacobian(arm.joints.as_vector());
    let twist = jacobian * arm.velocities.as_vector();
    let vector = |i: usize| geometry_msgs::Vector3 {
        x: twist[i],
        y: twist[i + 1],
        z: twist[i + 2],
    };
    baxter_core_msgs::EndpointState {
        header: convert::header("base"),
        pose: convert::pose_to_msg(&arm.endpoint_in_base),
        twist: geometry_msgs::Twist {
            linear: vector(0),
            angular: vector(3),
        },
        wrench: geometry_msgs::Wrench::default(),
    }
}

/// The simulator's time on the wall clock, for stamps: a state is stamped with the moment it
/// simulates, as Baxter stamps its joint states with its control loop's time, not with when a
/// publisher got round to them (which, on a loaded machine, jitters by tens of milliseconds).
#[derive(Debug, Default)]
struct SimWallClock {
    /// Wall time minus simulator time, seconds.
    offset: Option<f64>,
}

/// The simulator falls this far behind the wall clock only when its stepping skipped time
/// after a long stall: the stamps then follow the wall clock again, with the pause in them.
const RESYNC_SECS: f64 = 0.5;

impl SimWallClock {
    fn stamp(&mut self, sim_secs: f64) -> Time {
        let now = convert::secs(&convert::ros_now());
        let offset = match self.offset {
            Some(offset) if now - (offset + sim_secs) <= RESYNC_SECS => offset,
            previous => {
                if previous.is_some() {
                    tracing::warn!(
                        "the simulator fell more than {RESYNC_SECS} s behind the wall clock; \
                         its stamps follow the wall clock again"
                    );
                }
                now - sim_secs
            }
        };
        self.offset = Some(offset);
        convert::ros_time(offset + sim_secs)
    }
}

/// 100 Hz: apply what arrived, publish every state the simulator stepped through since the last
/// tick (none twice, none skipped), each stamped with its simulated moment.
async fn state_loop(
    link: SimLink,
    publishers: StatePublishers,
    inbox: Arc<Mutex<Inbox>>,
    config: SimNodeConfig,
) -> String {
    let baxter = link.with_sim(|sim| sim.baxter().clone());
    let states = link.stream_states(STATE_BACKLOG);
    let mut clock = SimWallClock::default();
    let mut interval = tokio::time::interval(config.state_period);
    interval.set_missed_tick_behavior(tokio::time::MissedTickBehavior::Skip);
    let mut seq: u32 = 0;
    let mut warnings = WarnLimiter::default();
    loop {
        interval.tick().await;
        let (command, calibrate) = inbox.lock().take_command(config.command_timeout);
        for side in calibrate {
            if let Err(e) = link.calibrate_gripper(side) {
                warnings.warn("calibrate", || format!("calibrate: {e}"));
            }
        }
        match link.send(&command) {
            Ok(()) => {}
            Err(e @ LinkError::GripperNotCalibrated { .. }) => {
                // Baxter refuses a `go` before calibration as well.
                warnings.warn("not calibrated", || format!("gripper go refused: {e}"));
            }
            Err(e) => return format!("the simulator refused a command: {e}"),
        }
        while let Some(state) = states.try_recv() {
            let stamp = clock.stamp(state.stamp_secs);
            if let Err(e) = publishers.publish(&baxter, &state, stamp, seq).await {
                return e;
            }
            seq = seq.wrapping_add(1);
        }
    }
}

struct SlowPublishers {
    robot_state: Publisher<baxter_core_msgs::AssemblyState>,
    objects: Publisher<super::msg::find_object_2d::ObjectsStamped>,
    tf: Publisher<super::msg::tf2_msgs::TFMessage>,
}

impl SlowPublishers {
    async fn advertise(node: &RosNode) -> Result<Self, String> {
        Ok(Self {
            robot_state: advertise(node, names::ROBOT_STATE, true).await?,
            objects: advertise(node, names::OBJECTS_STAMPED, false).await?,
            tf: advertise(node, names::TF, false).await?,
        })
    }
}

/// Publishes each new image of camera `name` once, checking for one every `period`.
async fn camera_loop(
    cameras: Arc<dyn CameraSource>,
    name: String,
    (images, infos): (
        Publisher<sensor_msgs::CompressedImage>,
        Publisher<sensor_msgs::CameraInfo>,
    ),
    period: Duration,
) -> String {
    let mut interval = tokio::time::interval(period);
    interval.set_missed_tick_behavior(tokio::time::MissedTickBehavior::Skip);
    let mut seen = None;
    loop {
        interval.tick().await;
        let Some(frame) = cameras
            .latest_frame(&name)
            .filter(|f| Some(f.stamp_secs) != seen)
        else {
            continue;
        };
        seen = Some(frame.stamp_secs);
        let Some((compressed, info)) = camera::frame_messages(&frame) else {
            continue;
        };
        if let Err(e) = publish(&images, &compressed).await {
            return e;
        }
        if let Err(e) = publish(&infos, &info).await {
            return e;
        }
    }
}

/// 10 Hz: the robot's enable state, and the objects the simulator detects as `find_object_2d`
/// would report them.
async fn slow_loop(link: SimLink, publishers: SlowPublishers, config: SimNodeConfig) -> String {
    let mut interval = tokio::time::interval(config.slow_period);
    interval.set_missed_tick_behavior(tokio::time::MissedTickBehavior::Skip);
    loop {
        interval.tick().await;
        let robot_state = baxter_core_msgs::AssemblyState {
            ready: true,
            enabled: true,
            ..Default::default()
        };
        let Some(scene) = link.scene() else {
            continue;
        };
        let visible: Vec<_> = link
            .detected_objects()
            .into_iter()
            .filter_map(|d| {
                let index = usize::try_from(d.id).ok()?.checked_sub(1)?;
                Some((d.id, scene.objects.get(index)?))
            })
            .collect();
        let sizes: Vec<_> = visible
            .iter()
            .map(|(id, o)| (*id, (o.size.x * 1e3) as f32, (o.size.y * 1e3) as f32))
            .collect();
        let poses: Vec<_> = visible
            .iter()
            .map(|(id, o)| (*id, o.pose_in_base))
            .collect();
        let result = async {
            publish(&publishers.robot_state, &robot_state).await?;
            publish(
                &publishers.tf,
                &objects::objects_tf_msg(&poses, &config.camera),
            )
            .await?;
            publish(
                &publishers.objects,
                &objects::objects_msg(&config.camera.frame_id, &sizes),
            )
            .await
        };
        if let Err(e) = result.await {
            return e;
        }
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

    #[test]
    fn states_are_stamped_with_their_simulated_moment() {
        let mut clock = SimWallClock::default();
        let first = convert::secs(&clock.stamp(5.0));
        let now = convert::secs(&convert::ros_now());
        assert!((now - first).abs() < 0.1, "on the wall clock");
        // 10 ms of simulation apart, whenever they are published.
        std::thread::sleep(Duration::from_millis(30));
        let second = convert::secs(&clock.stamp(5.01));
        assert!((second - first - 0.01).abs() < 1e-6, "{}", second - first);
        // A simulator that skipped a second: back on the wall clock.
        let resynced = convert::secs(&clock.stamp(4.0));
        let now = convert::secs(&convert::ros_now());
        assert!((now - resynced).abs() < 0.1);
    }
}
