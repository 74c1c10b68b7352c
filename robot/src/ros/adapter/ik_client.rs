//! Baxter's IK service (`/ExternalTools/<side>/PositionKinematicsNode/IKService`) as the thesis
//! called it: one persistent connection per arm, made on first use.

use std::sync::Arc;

use super::RosLink;
use crate::ros::msg::{baxter_core_msgs, geometry_msgs, sensor_msgs};
use crate::ros::{convert, names};
use crate::{IkSolution, JointPositions, Pose, RobotIkError, RobotIkService, Side};

impl RobotIkService for RosLink {
    /// Blocks for at most [`RosLinkConfig::ik_timeout`](super::RosLinkConfig::ik_timeout).
    fn solve_ik_on_robot(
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
