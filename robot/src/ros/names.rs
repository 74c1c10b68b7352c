//! Baxter's topic and service names (robot software 1.2.0), and the thesis's sub-task topics.

use crate::Side;

/// All joints, 100 Hz (`sensor_msgs/JointState`).
pub const JOINT_STATES: &str = "/robot/joint_states";
/// The head (`baxter_core_msgs/HeadState`).
pub const HEAD_STATE: &str = "/robot/head/head_state";
/// Head pan commands (`baxter_core_msgs/HeadPanCommand`).
pub const HEAD_PAN_COMMAND: &str = "/robot/head/command_head_pan";
/// The robot's enable and e-stop state (`baxter_core_msgs/AssemblyState`).
pub const ROBOT_STATE: &str = "/robot/state";
/// Enables (true) or disables the motors (`std_msgs/Bool`).
pub const SET_SUPER_ENABLE: &str = "/robot/set_super_enable";
/// `find_object_2d`'s detections (`find_object_2d/ObjectsStamped`).
pub const OBJECTS_STAMPED: &str = "/objectsStamped";
/// Transforms (`tf2_msgs/TFMessage`); `find_object_2d` publishes `object_<id>` frames here.
pub const TF: &str = "/tf";
/// The thesis's sub-task protocol: the next object's position (`geometry_msgs/Point`, base frame).
pub const INITIAL_POSITION: &str = "/initial_position";
/// The thesis's sub-task protocol: the current object is in the box (`std_msgs/Bool`).
pub const SUBTASK_DONE: &str = "/subtask_done";

/// `/robot/limb/<side>/joint_command` (`baxter_core_msgs/JointCommand`).
pub fn joint_command(side: Side) -> String {
    format!("/robot/limb/{}/joint_command", side.name())
}

/// `/robot/limb/<side>/endpoint_state` (`baxter_core_msgs/EndpointState`).
pub fn endpoint_state(side: Side) -> String {
    format!("/robot/limb/{}/endpoint_state", side.name())
}

/// `/robot/end_effector/<side>_gripper/state` (`baxter_core_msgs/EndEffectorState`).
pub fn gripper_state(side: Side) -> String {
    format!("/robot/end_effector/{}_gripper/state", side.name())
}

/// `/robot/end_effector/<side>_gripper/command` (`baxter_core_msgs/EndEffectorCommand`).
pub fn gripper_command(side: Side) -> String {
    format!("/robot/end_effector/{}_gripper/command", side.name())
}

/// Baxter's IK service of one arm (`baxter_core_msgs/SolvePositionIK`).
pub fn ik_service(side: Side) -> String {
    format!(
        "/ExternalTools/{}/PositionKinematicsNode/IKService",
        side.name()
    )
}

/// The frame `find_object_2d` gives object `id`.
pub fn object_frame(id: u32) -> String {
    format!("object_{id}")
}

/// Baxter's head camera image (`sensor_msgs/Image`; JPEG on `<topic>/compressed`).
pub const HEAD_CAMERA_IMAGE: &str = "/cameras/head_camera/image";

/// `embody sim`'s service putting an object down (`embody_msgs/PlaceObject`).
pub const PLACE_OBJECT_SERVICE: &str = "/embody_sim/place_object";
/// `embody sim`'s service moving the box (`embody_msgs/PlaceBox`).
pub const PLACE_BOX_SERVICE: &str = "/embody_sim/place_box";
/// `embody sim`'s service telling where the box and objects are (`embody_msgs/GetArrangement`).
pub const ARRANGEMENT_SERVICE: &str = "/embody_sim/arrangement";
