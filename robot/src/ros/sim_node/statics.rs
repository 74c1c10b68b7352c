//! What Baxter measures and the node computes from the model instead: each joint's effort, the
//! torque it holds against gravity (its links' masses and what its gripper carries), and each
//! endpoint's wrench, the carried object's weight on it. Static: the simulator's servos are
//! kinematic, so the torques that accelerate the arms are not in them.

use crate::ros::msg::{geometry_msgs, sensor_msgs};
use crate::{Baxter, PointMass, Pose, RobotState, Side};

/// What weighs on the arms beyond their links, read from the simulator once a tick.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Loads {
    /// Along the base frame's −z, m/s².
    pub(super) gravity_mps2: f64,
    /// What each gripper carries, `[left, right]`.
    pub(super) held: [Option<PointMass>; 2],
}

impl Loads {
    /// Each joint's holding torque in `state`, by the model's joint index.
    fn torques(&self, baxter: &Baxter, state: &RobotState) -> Vec<f64> {
        let model = baxter.model();
        let carried: Vec<(usize, PointMass)> = Side::BOTH
            .into_iter()
            .filter_map(|side| {
                let load = self.held[side as usize]?;
                Some((model.link_index(side.endpoint_link())?, load))
            })
            .collect();
        model.gravity_torques(&baxter.joint_values(state), self.gravity_mps2, &carried)
    }

    /// Writes each named joint's effort into `msg` (Baxter's `joint_states`).
    pub(super) fn set_efforts(
        &self,
        msg: &mut sensor_msgs::JointState,
        baxter: &Baxter,
        state: &RobotState,
    ) {
        let torques = self.torques(baxter, state);
        for (name, effort) in msg.name.iter().zip(msg.effort.iter_mut()) {
            if let Some(j) = baxter.model().joint_index(name) {
                *effort = torques[j];
            }
        }
    }

    /// The wrench that `side`'s carried object puts on its endpoint at `endpoint` (base frame):
    /// its weight, and the weight's moment about the endpoint. Zero when it carries nothing.
    pub(super) fn endpoint_wrench(&self, side: Side, endpoint: &Pose) -> geometry_msgs::Wrench {
        let Some(load) = self.held[side as usize] else {
            return geometry_msgs::Wrench::default();
        };
        let force = nalgebra::Vector3::new(0.0, 0.0, -load.mass_kg * self.gravity_mps2);
        let torque = (load.centre.coords - endpoint.translation.vector).cross(&force);
        let vector = |v: nalgebra::Vector3<f64>| geometry_msgs::Vector3 {
            x: v.x,
            y: v.y,
            z: v.z,
        };
        geometry_msgs::Wrench {
            force: vector(force),
            torque: vector(torque),
        }
    }
}

#[cfg(test)]
mod tests {
    use nalgebra::{Point3, Vector6};

    use super::*;
    use crate::JointPositions;

    /// A carried object's weight adds to the arm's holding torques exactly what its wrench on
    /// the endpoint asks of the joints through the chain's Jacobian: minus Jᵀ times the wrench.
    #[test]
    fn a_carried_objects_torques_are_its_endpoint_wrench_through_the_jacobian() {
        let baxter = Baxter::embedded().unwrap();
        let mut state = RobotState::at_rest(&baxter, 0.0);
        let q = JointPositions::from_array([-0.3, 0.2, 0.5, 1.1, -0.4, 0.9, 0.3]);
        state.right.joints = q;
        let endpoint = baxter.endpoint_in_base(Side::Right, &q);
        let centre = endpoint * Point3::new(0.01, 0.0, 0.03);
        let empty = Loads {
            gravity_mps2: 9.81,
            held: [None, None],
        };
        let carrying = Loads {
            held: [
                None,
                Some(PointMass {
                    mass_kg: 0.2,
                    centre,
                }),
            ],
            ..empty
        };
        let wrench = carrying.endpoint_wrench(Side::Right, &endpoint);
        assert_eq!(wrench.force.z, -0.2 * 9.81);
        let w = Vector6::new(
            wrench.force.x,
            wrench.force.y,
            wrench.force.z,
            wrench.torque.x,
            wrench.torque.y,
            wrench.torque.z,
        );
        let (_, jacobian) = baxter.arm(Side::Right).forward_with_jacobian(q.as_vector());
        let expected = -(jacobian.transpose() * w);
        let (with, without) = (
            carrying.torques(&baxter, &state),
            empty.torques(&baxter, &state),
        );
        let model = baxter.model();
        for (i, name) in Side::Right.joint_names().iter().enumerate() {
            let j = model.joint_index(name).unwrap();
            let added = with[j] - without[j];
            assert!(
                (added - expected[i]).abs() < 1e-9,
                "{name}: the load adds {added} N·m, −Jᵀw says {}",
                expected[i]
            );
        }
        // The other arm carries nothing more, and an empty hand feels no wrench.
        let j = model.joint_index("left_s1").unwrap();
        assert_eq!(with[j], without[j]);
        assert_eq!(
            empty.endpoint_wrench(Side::Left, &endpoint),
            geometry_msgs::Wrench::default()
        );
    }
}
