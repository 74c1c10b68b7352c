//! The JSON a recording holds for what ROS has no message for: the operator's input on
//! `/embody/operator` and the commands sent on `/embody/commands`. One layout, written by the
//! recorder and read back by replay.

use nalgebra::{Quaternion, Translation3, UnitQuaternion};
use serde::{Deserialize, Serialize};

use crate::{
    ArmCommand, GripperCommand, Hand, HeadCommand, JointCommand, JointPositions, OperatorFrame,
    Pose, RobotCommand,
};

/// Where a recording holds the operator's input.
pub(crate) const OPERATOR_TOPIC: &str = "/embody/operator";
/// Where a recording holds the commands sent.
pub(crate) const COMMANDS_TOPIC: &str = "/embody/commands";

#[derive(Serialize, Deserialize)]
struct PoseJson {
    position: [f64; 3],
    orientation_xyzw: [f64; 4],
}

impl From<&Pose> for PoseJson {
    fn from(pose: &Pose) -> Self {
        let q = pose.rotation.coords;
        Self {
            position: pose.translation.vector.into(),
            orientation_xyzw: [q.x, q.y, q.z, q.w],
        }
    }
}

impl From<&PoseJson> for Pose {
    fn from(json: &PoseJson) -> Self {
        let [x, y, z, w] = json.orientation_xyzw;
        Pose::from_parts(
            Translation3::from(json.position),
            UnitQuaternion::from_quaternion(Quaternion::new(w, x, y, z)),
        )
    }
}

#[derive(Serialize, Deserialize)]
struct HandJson {
    pose: PoseJson,
    grip: f32,
    trigger: f32,
    touchpad: bool,
    menu: bool,
}

#[derive(Serialize, Deserialize)]
struct OperatorJson {
    t: f64,
    head: PoseJson,
    left: Option<HandJson>,
    right: Option<HandJson>,
}

/// `frame` as `/embody/operator` holds it.
pub(crate) fn operator_to_json(frame: &OperatorFrame) -> serde_json::Value {
    let hand = |hand: &Option<Hand>| {
        hand.map(|h| HandJson {
            pose: (&h.pose).into(),
            grip: h.grip,
            trigger: h.trigger,
            touchpad: h.touchpad,
            menu: h.menu,
        })
    };
    serde_json::json!(OperatorJson {
        t: frame.t,
        head: (&frame.head).into(),
        left: hand(&frame.left),
        right: hand(&frame.right),
    })
}

/// An `/embody/operator` message; `None` if it is not one.
pub(crate) fn operator_from_json(data: &[u8]) -> Option<OperatorFrame> {
    let json: OperatorJson = serde_json::from_slice(data).ok()?;
    let hand = |hand: &Option<HandJson>| {
        hand.as_ref().map(|h| Hand {
            pose: (&h.pose).into(),
            grip: h.grip,
            trigger: h.trigger,
            touchpad: h.touchpad,
            menu: h.menu,
        })
    };
    Some(OperatorFrame {
        t: json.t,
        head: (&json.head).into(),
        left: hand(&json.left),
        right: hand(&json.right),
    })
}

/// `"hold"`, or the seven joint positions.
#[derive(Serialize, Deserialize)]
#[serde(untagged)]
enum JointsJson {
    Position([f64; 7]),
    Hold(HoldJson),
}

#[derive(Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
enum HoldJson {
    Hold,
}

#[derive(Serialize, Deserialize)]
struct ArmJson {
    joints: JointsJson,
    /// Finger position, percent open.
    gripper: Option<f64>,
}

#[derive(Serialize, Deserialize)]
struct HeadJson {
    pan: f64,
    speed_ratio: f64,
}

#[derive(Serialize, Deserialize)]
struct CommandJson {
    left: ArmJson,
    right: ArmJson,
    head: Option<HeadJson>,
}

/// `command` as `/embody/commands` holds it.
pub(crate) fn command_to_json(command: &RobotCommand) -> serde_json::Value {
    let arm = |part: &ArmCommand| ArmJson {
        joints: match part.joints {
            JointCommand::Hold => JointsJson::Hold(HoldJson::Hold),
            JointCommand::Position(q) => JointsJson::Position(q.to_array()),
        },
        gripper: part.gripper.map(|g| g.position),
    };
    serde_json::json!(CommandJson {
        left: arm(&command.left),
        right: arm(&command.right),
        head: command.head.map(|h| HeadJson {
            pan: h.pan,
            speed_ratio: h.speed_ratio,
        }),
    })
}

/// An `/embody/commands` message; `None` if it is not one.
pub(crate) fn command_from_json(data: &[u8]) -> Option<RobotCommand> {
    let json: CommandJson = serde_json::from_slice(data).ok()?;
    let arm = |part: &ArmJson| ArmCommand {
        joints: match part.joints {
            JointsJson::Hold(HoldJson::Hold) => JointCommand::Hold,
            JointsJson::Position(q) => JointCommand::Position(JointPositions::from_array(q)),
        },
        gripper: part.gripper.map(|position| GripperCommand { position }),
    };
    Some(RobotCommand {
        left: arm(&json.left),
        right: arm(&json.right),
        head: json.head.map(|h| HeadCommand {
            pan: h.pan,
            speed_ratio: h.speed_ratio,
        }),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector3;

    #[test]
    fn operator_frames_and_commands_read_back_as_written() {
        let pose = Pose::new(Vector3::new(0.1, 1.5, -0.3), Vector3::new(0.2, -0.4, 0.1));
        let frame = OperatorFrame {
            t: 12.25,
            head: pose,
            left: None,
            right: Some(Hand {
                pose: pose.inverse(),
                grip: 0.75,
                trigger: 0.5,
                touchpad: true,
                menu: false,
            }),
        };
        let bytes = serde_json::to_vec(&operator_to_json(&frame)).unwrap();
        let back = operator_from_json(&bytes).unwrap();
        assert_eq!(
            (back.t, back.left, back.right.map(|h| h.grip)),
            (12.25, None, Some(0.75))
        );
        assert!((back.head.to_homogeneous() - pose.to_homogeneous()).norm() < 1e-12);

        let mut command = RobotCommand::HOLD;
        command.right = ArmCommand {
            joints: JointCommand::Position(JointPositions::from_array([0.1; 7])),
            gripper: Some(GripperCommand::CLOSE),
        };
        command.head = Some(HeadCommand {
            pan: 0.3,
            speed_ratio: 0.5,
        });
        let json = command_to_json(&command);
        assert_eq!(json["left"]["joints"], "hold", "the layout recordings have");
        let back = command_from_json(&serde_json::to_vec(&json).unwrap()).unwrap();
        assert_eq!(back, command);
        assert_eq!(command_from_json(b"{\"left\": 1}"), None);
    }
}
