//! Baxter for Embody: its model, kinematics, inverse kinematics, safety limits, the teleop
//! mapping and the simulated Baxter, all in-process and free of ROS.
//!
//! Entry points:
//! - [`Baxter`]: the URDF model ([`RobotModel`], [`LinkVisual`]s, [`Baxter::link_poses`]) and the
//!   arm chains ([`ArmChain`]: forward kinematics and Jacobians).
//! - [`ArmIk`]: inverse kinematics for one arm.
//! - [`TeleopMapping`] and [`Teleoperator`]: [`OperatorFrame`] in, [`RobotCommand`] out.
//! - [`SafetyFilter`]: between every command source and the robot.
//! - [`RobotLink`]: the port to a robot; [`SimLink`] serves the simulated Baxter ([`SimBaxter`]);
//!   with feature `ros`, `RosLink` drives Baxter over ROS 1 and `ros::SimNode` serves the
//!   simulator on a ROS master.
//!
//! Frames: Baxter's base is x forward, y left, z up; OpenXR's stage is x right, y up, -z forward
//! ([`base_from_stage`] converts). Metres, radians, `f64` seconds.

mod baxter;
mod command;
mod ik;
mod link;
mod links;
mod model;
#[cfg(feature = "ros")]
mod recorder;
#[cfg(feature = "ros")]
pub mod ros;
mod safety;
mod sim;
mod state;
mod teleop;
mod types;

pub use baxter::{
    ArmChain, BAXTER_URDF, Baxter, DEFAULT_SPEED_RATIO, FINGER_TRAVEL_M, HEAD_CAMERA_LINK,
    HEAD_PAN_JOINT, finger_joint,
};
pub use command::{ArmCommand, GripperCommand, HeadCommand, JointCommand, RobotCommand};
pub use ik::{ArmIk, IkConfig, IkError, IkSolution, IkTarget, gripper_pointing_down};
pub use link::{LinkError, RobotLink};
pub use links::{RealTimeSim, SimLink};
#[cfg(feature = "ros")]
pub use links::{RobotIkError, RosLink, RosLinkConfig, SubtaskEvent};
pub use model::{
    JointKind, JointLimits, KinematicChain, LinkVisual, Mimic, ModelError, ModelJoint, ModelLink,
    PackagePaths, RobotModel, VisualGeometry, load_urdf_file, load_urdf_text,
};
#[cfg(feature = "ros")]
pub use recorder::{RecordError, Recorder, RecorderConfig, Recording};
pub use safety::{ArmSafety, SafetyConfig, SafetyFilter, SafetyReport, Workspace};
pub use sim::{
    CLOSED_GAP_M, Container, ObjectSupport, SceneConfig, SceneObject, SceneState, ServoConfig,
    SimBaxter, SimConfig, SimGripper, Table,
};
pub use state::{ArmState, GripperState, HeadState, RobotState};
pub use teleop::{
    ArmTarget, ArmTeleopStatus, ButtonEdges, Buttons, Hand, MappingMode, OperatorFrame,
    TeleopConfig, TeleopMapping, TeleopOutput, TeleopTargets, Teleoperator, base_from_stage,
    gripper_in_hand, head_yaw,
};
pub use types::{ARM_DOF, ARM_JOINT_SUFFIXES, JointPositions, JointVelocities, Pose, Side};
