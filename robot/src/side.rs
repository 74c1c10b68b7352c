//! Baxter's two arms and the names that follow from a side.

use crate::{ARM_DOF, ARM_JOINT_SUFFIXES};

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
