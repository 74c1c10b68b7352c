//! `embody sim` on ROS: the simulated Baxter served on a ROS 1 master with Baxter's topics,
//! types and rates, so the ROS adapter drives it exactly as it drives the robot; beside them, its
//! own scene-setup services, which put its objects and box down. This file subscribes to the
//! commands (into the [`inbox`]) and runs the session; [`publishing`] sends the states.

mod config;
mod inbox;
mod publishing;

use std::sync::Arc;
use std::time::{Duration, Instant};

use parking_lot::Mutex;
use tokio::task::JoinSet;

pub use config::{SIM_GRIPPER_ID, SimNodeConfig};

use self::inbox::Inbox;
use self::publishing::{
    SlowPublishers, StatePublishers, advertise, camera_loop, slow_loop, state_loop,
};
use super::camera;
use super::convert;
use super::msg::{baxter_core_msgs, std_msgs};
use super::names;
use super::receive::{Skipped, for_each, listen, subscribe};
use super::scene_setup;
use super::session::{self, ConnectionSlot, RosNode};
use super::sim_ik_service;
use crate::warn_limit::WarnLimiter;
use crate::{CameraSource, Connection, RobotLink, Side, SimLink, SimStepping};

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
