//! A task's parts and the rules they meet together.

use serde::{Deserialize, Serialize};

use crate::align::AlignmentMethod;
use crate::gripper::Grip;
use crate::orientation::OrientationForm;

/// The relation of the hand to the robot's base: the hand path itself.
pub const BASE_RELATION: &str = "base";

/// An arm a task uses; its name prefixes its columns (`right_x`, `right_grip`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ArmName {
    /// The right arm.
    Right,
    /// The left arm.
    Left,
}

impl ArmName {
    /// The name as in files and columns.
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Right => "right",
            Self::Left => "left",
        }
    }
}

/// What is recorded of an arm.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ArmVariable {
    /// The hand position, base frame, metres: columns `<arm>_x`, `<arm>_y`, `<arm>_z`.
    Position,
    /// The hand orientation as a unit quaternion, base frame: columns `<arm>_qx`, `<arm>_qy`,
    /// `<arm>_qz`, `<arm>_qw`. Reproduced as the regression's orientation instead of the
    /// gripper pointing down.
    Quaternion,
    /// The hand orientation as a rotation vector (axis times angle, rad), base frame: columns
    /// `<arm>_rx`, `<arm>_ry`, `<arm>_rz`. Reproduced as [`Self::Quaternion`] is.
    RotationVector,
    /// The gripper, 0 open and 1 closed: column `<arm>_grip`.
    Gripper,
}

impl ArmVariable {
    /// The orientation form this variable records, if it is an orientation.
    pub fn orientation(self) -> Option<OrientationForm> {
        match self {
            Self::Quaternion => Some(OrientationForm::Quaternion),
            Self::RotationVector => Some(OrientationForm::RotationVector),
            Self::Position | Self::Gripper => None,
        }
    }
}

/// Where a task frame's position comes from when a demonstration is recorded or reproduced.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FrameSource {
    /// The operator gives it (on the command line or the panel), or the robot knows it (the
    /// simulator's box).
    Typed,
    /// The robot's object detector finds it.
    Detected,
    /// Only the demonstration files hold it (written by another tool); to reproduce, type it.
    Column,
}

/// A task frame: a named point, constant within a demonstration, that the hand's motion or a
/// gripper event is expressed relative to. Its columns are `<name>_x`, `<name>_y`, `<name>_z`.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FrameSpec {
    /// Its name, which prefixes its columns (`p_o`).
    pub name: String,
    /// What plots and the model file call it (`object`); the name when not given.
    pub label: String,
    /// Where its position comes from.
    pub source: FrameSource,
}

/// What the gripper does at an event.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum GripAction {
    /// It closes (a grasp).
    Close,
    /// It opens (a release).
    Open,
}

impl GripAction {
    /// The gripper's state after the event.
    pub fn result(self) -> Grip {
        match self {
            Self::Close => Grip::Closed,
            Self::Open => Grip::Open,
        }
    }
}

/// A gripper event: the gripper closes or opens with the hand at a demonstrated place relative
/// to a task frame.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EventSpec {
    /// What the gripper does.
    pub grip: GripAction,
    /// The frame the place is relative to.
    pub at: String,
}

/// An arm of a task: what is recorded of it, which relations of its hand the controller weighs,
/// and its gripper events in order.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ArmSpec {
    /// Which arm.
    pub name: ArmName,
    /// What is recorded of it.
    pub variables: Vec<ArmVariable>,
    /// The hand's relations the controller weighs: [`BASE_RELATION`] first (the hand path),
    /// then frame names.
    pub relations: Vec<String>,
    /// The gripper events in the order they happen: close, open, close, …
    pub events: Vec<EventSpec>,
}

impl ArmSpec {
    /// The form of the hand orientation it records, if it records one.
    pub fn orientation(&self) -> Option<OrientationForm> {
        self.variables.iter().find_map(|v| v.orientation())
    }
}

/// A task's parts before they are checked together ([`super::Task::new`]). A task of two arms
/// names each once; each arm has its own relations and its own gripper events, and a frame may
/// serve both (the handover point).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TaskSpec {
    /// A name for reports (`grab-and-place`).
    pub name: String,
    /// The task frames, in column order.
    pub frames: Vec<FrameSpec>,
    /// The arms, in column order.
    pub arms: Vec<ArmSpec>,
    /// How training aligns its demonstrations unless told otherwise; `None`: DTW on the hand
    /// seen from the base.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub alignment: Option<AlignmentMethod>,
}

/// Where in a task a rule is broken: what a file maps to a line.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum Place {
    /// The task as a whole.
    Task,
    /// `frames[i]`.
    Frame(usize),
    /// `arms[i]`.
    Arm(usize),
    /// `arms[i].variables[j]`.
    Variable(usize, usize),
    /// `arms[i].relations[j]`.
    Relation(usize, usize),
    /// `arms[i].events[j]`.
    Event(usize, usize),
}

impl std::fmt::Display for Place {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match *self {
            Self::Task => f.write_str("the task"),
            Self::Frame(i) => write!(f, "frames[{i}]"),
            Self::Arm(i) => write!(f, "arms[{i}]"),
            Self::Variable(i, j) => write!(f, "arms[{i}].variables[{j}]"),
            Self::Relation(i, j) => write!(f, "arms[{i}].relations[{j}]"),
            Self::Event(i, j) => write!(f, "arms[{i}].events[{j}]"),
        }
    }
}

/// A rule of tasks a [`TaskSpec`] breaks, with where.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{place}: {rule}")]
pub struct TaskError {
    /// Where.
    pub place: Place,
    /// What.
    pub rule: TaskRule,
}

/// The rules of tasks.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum TaskRule {
    /// A task uses at least one arm.
    #[error("a task uses at least one arm")]
    NoArms,
    /// An arm appears twice.
    #[error("the arm `{0}` is named twice")]
    ArmTwice(&'static str),
    /// An arm lacks a variable the learning needs.
    #[error("`variables` must include `{0}`: the learning needs it")]
    MissingVariable(&'static str),
    /// A variable is listed twice.
    #[error("the variable is listed twice")]
    VariableTwice,
    /// An arm records its orientation in two forms.
    #[error("the orientation is already recorded as a {0}: an arm records it in one form")]
    OrientationTwice(&'static str),
    /// A frame's name is unusable as a column prefix or taken.
    #[error(
        "the frame name `{0}` must be letters, digits and `_`, start with a letter, and not be \
         `base`, `time` or an arm's name"
    )]
    BadFrameName(String),
    /// Two frames share a name.
    #[error("the frame `{0}` is defined twice")]
    FrameTwice(String),
    /// A relation names a frame the task does not define.
    #[error("a relation to `{name}`, which is not a frame of the task (frames: {known})")]
    MissingFrame {
        /// The name.
        name: String,
        /// The task's frames, comma-separated.
        known: String,
    },
    /// The relations do not start with the hand path.
    #[error("the first relation must be `{BASE_RELATION}` (the hand path), found `{0}`")]
    BaseFirst(String),
    /// A relation is listed twice.
    #[error("the relation `{0}` is listed twice")]
    RelationTwice(String),
    /// An event names a frame the task does not define.
    #[error("unknown frame `{name}` (frames: {known})")]
    UnknownFrame {
        /// The name.
        name: String,
        /// The task's frames, comma-separated.
        known: String,
    },
    /// An event does not alternate with the one before (an arm starts open).
    #[error("expected `{0}` here: an arm starts open and its events alternate")]
    EventOrder(&'static str),
}

impl TaskSpec {
    /// The frames' names, comma-separated, for messages.
    fn known_frames(&self) -> String {
        let names: Vec<&str> = self.frames.iter().map(|f| f.name.as_str()).collect();
        if names.is_empty() {
            "none".to_owned()
        } else {
            names.join(", ")
        }
    }

    /// Index of the frame called `name`.
    pub(crate) fn frame_index(&self, name: &str) -> Option<usize> {
        self.frames.iter().position(|f| f.name == name)
    }

    /// Checks every rule of tasks; the first broken one, in file order.
    pub(crate) fn check(&self) -> Result<(), TaskError> {
        let fail = |place, rule| Err(TaskError { place, rule });
        for (i, frame) in self.frames.iter().enumerate() {
            if !is_frame_name(&frame.name) {
                return fail(Place::Frame(i), TaskRule::BadFrameName(frame.name.clone()));
            }
            if self.frames[..i].iter().any(|f| f.name == frame.name) {
                return fail(Place::Frame(i), TaskRule::FrameTwice(frame.name.clone()));
            }
        }
        if self.arms.is_empty() {
            return fail(Place::Task, TaskRule::NoArms);
        }
        for (a, arm) in self.arms.iter().enumerate() {
            let name = arm.name.as_str();
            if self.arms[..a].iter().any(|other| other.name == arm.name) {
                return fail(Place::Arm(a), TaskRule::ArmTwice(name));
            }
            self.check_arm(a, arm)?;
        }
        Ok(())
    }

    fn check_arm(&self, a: usize, arm: &ArmSpec) -> Result<(), TaskError> {
        let fail = |place, rule| Err(TaskError { place, rule });
        for (v, variable) in arm.variables.iter().enumerate() {
            if arm.variables[..v].contains(variable) {
                return fail(Place::Variable(a, v), TaskRule::VariableTwice);
            }
            if variable.orientation().is_some()
                && let Some(earlier) = arm.variables[..v].iter().find_map(|w| w.orientation())
            {
                let name = match earlier {
                    OrientationForm::Quaternion => "quaternion",
                    OrientationForm::RotationVector => "rotation vector",
                };
                return fail(Place::Variable(a, v), TaskRule::OrientationTwice(name));
            }
        }
        for (variable, name) in [
            (ArmVariable::Position, "position"),
            (ArmVariable::Gripper, "gripper"),
        ] {
            if !arm.variables.contains(&variable) {
                return fail(Place::Arm(a), TaskRule::MissingVariable(name));
            }
        }
        match arm.relations.first() {
            None => return fail(Place::Arm(a), TaskRule::BaseFirst(String::new())),
            Some(first) if first != BASE_RELATION => {
                return fail(Place::Relation(a, 0), TaskRule::BaseFirst(first.clone()));
            }
            Some(_) => {}
        }
        for (r, relation) in arm.relations.iter().enumerate().skip(1) {
            if self.frame_index(relation).is_none() {
                let rule = TaskRule::MissingFrame {
                    name: relation.clone(),
                    known: self.known_frames(),
                };
                return fail(Place::Relation(a, r), rule);
            }
            if arm.relations[..r].contains(relation) {
                return fail(
                    Place::Relation(a, r),
                    TaskRule::RelationTwice(relation.clone()),
                );
            }
        }
        for (e, event) in arm.events.iter().enumerate() {
            let expected = if e % 2 == 0 {
                GripAction::Close
            } else {
                GripAction::Open
            };
            if event.grip != expected {
                let name = match expected {
                    GripAction::Close => "close",
                    GripAction::Open => "open",
                };
                return fail(Place::Event(a, e), TaskRule::EventOrder(name));
            }
            if self.frame_index(&event.at).is_none() {
                let rule = TaskRule::UnknownFrame {
                    name: event.at.clone(),
                    known: self.known_frames(),
                };
                return fail(Place::Event(a, e), rule);
            }
        }
        Ok(())
    }
}

/// Whether `name` can prefix a frame's columns without meeting another column.
fn is_frame_name(name: &str) -> bool {
    let mut chars = name.chars();
    let starts_with_letter = chars.next().is_some_and(|c| c.is_ascii_alphabetic());
    let reserved = [BASE_RELATION, "time", "right", "left"];
    starts_with_letter
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
        && !reserved.contains(&name)
}
