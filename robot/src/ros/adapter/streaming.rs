//! The sending side: the stream of `JointCommand`s at 100 Hz while an arm streams, with the
//! head, gripper and sub-task messages between, from the outgoing queue.

use std::sync::Arc;
use std::sync::atomic::Ordering;
use std::time::Instant;

use roslibrust::ros1::Publisher;

use super::Shared;
use crate::ros::msg::{baxter_core_msgs, geometry_msgs, std_msgs};
use crate::ros::session::RosNode;
use crate::ros::{GripperRequest, convert, names};
use crate::{Connection, GripperCommand, Side, SubtaskEvent};

/// The publishers of one session on the master.
pub(super) struct CommandPublishers {
    joints: [Publisher<baxter_core_msgs::JointCommand>; 2],
    grippers: [Publisher<baxter_core_msgs::EndEffectorCommand>; 2],
    head: Publisher<baxter_core_msgs::HeadPanCommand>,
    initial_position: Publisher<geometry_msgs::Point>,
    subtask_done: Publisher<std_msgs::Bool>,
}

impl CommandPublishers {
    pub(super) async fn advertise(node: &RosNode) -> Result<Self, String> {
        async fn advertise<T: roslibrust::RosMessageType>(
            node: &RosNode,
            topic: &str,
        ) -> Result<Publisher<T>, String> {
            node.advertise::<T>(topic, 10, false).await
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

/// Publish the streaming arms' targets, then head and gripper commands, every 10 ms while an
/// arm streams. A command that arrives publishes at once when the last publication is a period
/// old, and otherwise waits for the next tick: the robot never sees more than one command per
/// period (a caller at 50 Hz whose sends drift against the ticks would otherwise double some).
pub(super) async fn stream_loop(shared: Arc<Shared>, publishers: CommandPublishers) -> String {
    let config = &shared.config;
    let mut interval = tokio::time::interval(config.stream_period);
    interval.set_missed_tick_behavior(tokio::time::MissedTickBehavior::Skip);
    let mut was_stale = false;
    let mut published_at: Option<Instant> = None;
    loop {
        tokio::select! {
            _ = interval.tick() => {}
            _ = shared.wake.notified() => {
                if published_at.is_some_and(|at| at.elapsed() < config.stream_period) {
                    continue;
                }
                interval.reset();
            }
        }
        published_at = Some(Instant::now());
        let (age, ids) = {
            let received = shared.received.lock();
            (
                received.joint_states_at.map(|at| at.elapsed()),
                received.gripper_ids,
            )
        };
        let master_gone = !matches!(
            *shared.connection.lock(),
            Connection::Connected | Connection::Stale { .. }
        );
        let stale = master_gone || age.is_none_or(|age| age > config.stale_after);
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
        if stale && !was_stale && age.is_some() && !master_gone {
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
