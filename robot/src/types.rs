//! The small value types everything else is built on.

use nalgebra::{Isometry3, SVector};

/// A rigid transform `target_from_source`, metres and radians.
///
/// Named for the frame it is expressed in: `endpoint_in_base` is the endpoint's pose in Baxter's
/// base frame (x forward, y left, z up), `hand_in_stage` a controller's pose in the OpenXR stage
/// frame (x right, y up, -z forward).
pub type Pose = Isometry3<f64>;

/// Number of joints of one Baxter arm.
pub const ARM_DOF: usize = 7;

/// The arm joints in Baxter's order, without the side prefix (`left_s0` is `s0` of the left arm).
pub const ARM_JOINT_SUFFIXES: [&str; ARM_DOF] = ["s0", "s1", "e0", "e1", "w0", "w1", "w2"];

/// One of Baxter's two arms.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Side {
    /// The robot's left arm (positive y in the base frame).
    Left,
    /// The robot's right arm (negative y in the base frame).
    Right,
}

impl Side {
    /// Both sides, left first.
    pub const BOTH: [Self; 2] = [Self::Left, Self::Right];

    /// `"left"` or `"right"`, the prefix of Baxter's joint, link and topic names.
    pub fn name(self) -> &'static str {
        match self {
            Self::Left => "left",
            Self::Right => "right",
        }
    }

    /// Baxter's name of joint `index` (0..7) of this arm, e.g. `left_e1`.
    ///
    /// # Panics
    /// If `index >= 7` (a programmer error).
    pub fn joint_name(self, index: usize) -> &'static str {
        const LEFT: [&str; ARM_DOF] = [
            "left_s0", "left_s1", "left_e0", "left_e1", "left_w0", "left_w1", "left_w2",
        ];
        const RIGHT: [&str; ARM_DOF] = [
            "right_s0", "right_s1", "right_e0", "right_e1", "right_w0", "right_w1", "right_w2",
        ];
        match self {
            Self::Left => LEFT[index],
            Self::Right => RIGHT[index],
        }
    }

    /// All seven joint names of this arm, in Baxter's order.
    pub fn joint_names(self) -> [&'static str; ARM_DOF] {
        std::array::from_fn(|i| self.joint_name(i))
    }

    /// The URDF link of this arm's gripper endpoint (`left_gripper`, `right_gripper`).
    pub fn endpoint_link(self) -> &'static str {
        match self {
            Self::Left => "left_gripper",
            Self::Right => "right_gripper",
        }
    }

    /// Which arm a joint name belongs to and its index in the arm, e.g. `right_w1` -> (Right, 5).
    pub fn parse_joint_name(name: &str) -> Option<(Self, usize)> {
        let (side, suffix) = if let Some(s) = name.strip_prefix("left_") {
            (Self::Left, s)
        } else {
            (Self::Right, name.strip_prefix("right_")?)
        };
        let index = ARM_JOINT_SUFFIXES.iter().position(|j| *j == suffix)?;
        Some((side, index))
    }
}

/// The seven joint positions of one arm (radians), in Baxter's order `s0 s1 e0 e1 w0 w1 w2`.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct JointPositions(SVector<f64, ARM_DOF>);

impl JointPositions {
    /// From an array in Baxter's joint order.
    pub fn from_array(radians: [f64; ARM_DOF]) -> Self {
        Self(SVector::from(radians))
    }

    /// From a nalgebra vector in Baxter's joint order.
    pub fn from_vector(radians: SVector<f64, ARM_DOF>) -> Self {
        Self(radians)
    }

    /// The positions as an array in Baxter's joint order.
    pub fn to_array(&self) -> [f64; ARM_DOF] {
        self.0.into()
    }

    /// The positions as a nalgebra vector.
    pub fn as_vector(&self) -> &SVector<f64, ARM_DOF> {
        &self.0
    }

    /// Joint `index` (0..7), radians; `None` past the end.
    pub fn get(&self, index: usize) -> Option<f64> {
        self.0.get(index).copied()
    }

    /// Whether every position is a finite number.
    pub fn is_finite(&self) -> bool {
        self.0.iter().all(|v| v.is_finite())
    }
}

/// The seven joint velocities of one arm (radians per second), in Baxter's joint order.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct JointVelocities(SVector<f64, ARM_DOF>);

impl JointVelocities {
    /// From an array in Baxter's joint order.
    pub fn from_array(radians_per_sec: [f64; ARM_DOF]) -> Self {
        Self(SVector::from(radians_per_sec))
    }

    /// From a nalgebra vector in Baxter's joint order.
    pub fn from_vector(radians_per_sec: SVector<f64, ARM_DOF>) -> Self {
        Self(radians_per_sec)
    }

    /// The velocities as an array in Baxter's joint order.
    pub fn to_array(&self) -> [f64; ARM_DOF] {
        self.0.into()
    }

    /// The velocities as a nalgebra vector.
    pub fn as_vector(&self) -> &SVector<f64, ARM_DOF> {
        &self.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn joint_names_round_trip() {
        for side in Side::BOTH {
            for (i, name) in side.joint_names().iter().enumerate() {
                assert_eq!(Side::parse_joint_name(name), Some((side, i)));
            }
        }
        assert_eq!(Side::parse_joint_name("head_pan"), None);
        assert_eq!(Side::parse_joint_name("left_w3"), None);
    }
}
