//! Baxter's IK service served by `embody sim`, answered by the simulator's solver (seeded from
//! the request's seed or the current joints), with Baxter's request and response conventions.

use roslibrust::ServiceError;
use roslibrust::ros1::ServiceServer;

use super::convert;
use super::msg::{baxter_core_msgs, sensor_msgs};
use super::names;
use super::session::RosNode;
use crate::{RobotIkService, RobotLink, RobotState, Side, SimLink};

/// Advertises `side`'s IK service for the simulator behind `link`.
pub(crate) async fn advertise(
    node: &RosNode,
    link: &SimLink,
    side: Side,
) -> Result<ServiceServer, String> {
    let link = link.clone();
    let name = names::ik_service(side);
    node.advertise_service::<baxter_core_msgs::SolvePositionIK, _>(&name, move |request| {
        let current = link
            .latest_state()
            .ok_or_else(|| ServiceError::msg("the simulator has no state yet"))?;
        Ok(solve(&link, side, &request, &current))
    })
    .await
}

fn solve(
    ik: &dyn RobotIkService,
    side: Side,
    request: &baxter_core_msgs::SolvePositionIKRequest,
    current: &RobotState,
) -> baxter_core_msgs::SolvePositionIKResponse {
    let mut response = baxter_core_msgs::SolvePositionIKResponse::default();
    let current_joints = current.arm(side).joints;
    for (i, pose_stamped) in request.pose_stamp.iter().enumerate() {
        let user_seed = request
            .seed_angles
            .get(i)
            .filter(|s| !s.name.is_empty())
            .and_then(|s| {
                let mut seeded = *current;
                convert::apply_joint_state(s, &mut seeded).ok()?;
                Some(seeded.arm(side).joints)
            });
        let (seed, seed_type) = match user_seed {
            Some(seed) => (seed, baxter_core_msgs::SolvePositionIKRequest::SEED_USER),
            None => (
                current_joints,
                baxter_core_msgs::SolvePositionIKRequest::SEED_CURRENT,
            ),
        };
        let in_base = matches!(pose_stamped.header.frame_id.as_str(), "base" | "/base" | "");
        let solution = convert::pose_from_msg(&pose_stamped.pose)
            .filter(|_| in_base)
            .and_then(|pose| ik.solve_ik_on_robot(side, &pose, &seed).ok());
        match solution {
            Some(solution) => {
                response.joints.push(sensor_msgs::JointState {
                    header: convert::header("base"),
                    name: side.joint_names().iter().map(|n| (*n).to_owned()).collect(),
                    position: solution.joints.to_array().to_vec(),
                    ..Default::default()
                });
                response.isValid.push(true);
                response.result_type.push(seed_type);
            }
            None => {
                response.joints.push(sensor_msgs::JointState::default());
                response.isValid.push(false);
                response
                    .result_type
                    .push(baxter_core_msgs::SolvePositionIKResponse::RESULT_INVALID);
            }
        }
    }
    response
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ros::msg::geometry_msgs;
    use crate::{Baxter, JointPositions, SimBaxter, SimConfig};

    #[test]
    fn answers_a_reachable_pose_and_refuses_nan() {
        let baxter = Baxter::embedded().unwrap();
        let link = SimLink::new(SimBaxter::new(baxter.clone(), SimConfig::default()));
        let state = RobotState::at_rest(&baxter, 0.0);
        let q = JointPositions::from_array([0.2, -0.4, 0.1, 1.0, 0.0, 0.9, 0.1]);
        let target = baxter.endpoint_in_base(Side::Left, &q);
        let mut request = baxter_core_msgs::SolvePositionIKRequest::default();
        let mut pose = geometry_msgs::PoseStamped {
            header: convert::header("base"),
            pose: convert::pose_to_msg(&target),
        };
        request.pose_stamp.push(pose.clone());
        pose.pose.position.x = f64::NAN;
        request.pose_stamp.push(pose);
        let response = solve(&link, Side::Left, &request, &state);
        assert_eq!(response.isValid, vec![true, false]);
        let solved = JointPositions::from_vector(nalgebra::SVector::from_iterator(
            response.joints[0].position.iter().copied(),
        ));
        let reached = baxter.endpoint_in_base(Side::Left, &solved);
        assert!((reached.translation.vector - target.translation.vector).norm() < 1e-3);
        assert_eq!(response.joints[0].name[0], "left_s0");
    }
}
