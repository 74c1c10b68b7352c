//! Tasks described in a file: the arms a task uses and what is recorded of each, its task frames
//! (any number of named points), the relations of the hand the controller weighs, and the gripper
//! events in order. The demonstration columns follow from it (`<arm>_x`, …, `<frame>_x`, …), so
//! the thesis's grab-and-place ([`Task::grab_and_place`], `assets/tasks/grab-and-place.toml`) is
//! the default and the files written before tasks existed are files of it. Where its frames are
//! for a run ([`Task::frame_positions`]) and where its events take the objects ([`placements`])
//! are read from it here, once for every front end.

mod file;
mod frames;
mod placements;
mod spec;

pub use file::TaskFileError;
pub use frames::{BOX_FRAME, FrameError, GivenFrames, OBJECT_FRAME};
pub use placements::{Destination, Placement, placements};
pub use spec::{
    ArmName, ArmSpec, ArmVariable, BASE_RELATION, EventSpec, FrameSource, FrameSpec, GripAction,
    Place, TaskError, TaskRule, TaskSpec,
};

use serde::{Deserialize, Serialize};

use crate::align::AlignmentMethod;

/// A task whose parts meet every rule ([`TaskSpec`] checked by [`Task::new`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "TaskSpec", into = "TaskSpec")]
pub struct Task {
    spec: TaskSpec,
}

impl TryFrom<TaskSpec> for Task {
    type Error = TaskError;

    fn try_from(spec: TaskSpec) -> Result<Self, TaskError> {
        Self::new(spec)
    }
}

impl From<Task> for TaskSpec {
    fn from(task: Task) -> Self {
        task.spec
    }
}

impl Default for Task {
    fn default() -> Self {
        Self::grab_and_place()
    }
}

impl Task {
    /// Checks `spec` against the rules of tasks.
    pub fn new(spec: TaskSpec) -> Result<Self, TaskError> {
        spec.check()?;
        Ok(Self { spec })
    }

    /// The thesis's task (`assets/tasks/grab-and-place.toml`): the right arm's hand, gripper,
    /// the object `p_o` (detected) and the box `p_f` (typed); the controller weighs the hand
    /// path and the hand from each; the gripper closes at the object and opens at the box.
    pub fn grab_and_place() -> Self {
        let frame = |name: &str, label: &str, source| FrameSpec {
            name: name.to_owned(),
            label: label.to_owned(),
            source,
        };
        let event = |grip, at: &str| EventSpec {
            grip,
            at: at.to_owned(),
        };
        // Meets every rule; the test below checks it, and that the asset says the same.
        Self {
            spec: TaskSpec {
                name: "grab-and-place".to_owned(),
                frames: vec![
                    frame("p_o", "object", FrameSource::Detected),
                    frame("p_f", "box", FrameSource::Typed),
                ],
                arms: vec![ArmSpec {
                    name: ArmName::Right,
                    variables: vec![ArmVariable::Position, ArmVariable::Gripper],
                    relations: vec![BASE_RELATION.into(), "p_o".into(), "p_f".into()],
                    events: vec![
                        event(GripAction::Close, "p_o"),
                        event(GripAction::Open, "p_f"),
                    ],
                }],
                alignment: None,
            },
        }
    }

    /// How training aligns this task's demonstrations unless told otherwise: the task file's
    /// `alignment`, else DTW on the hand seen from the base with no band.
    pub fn alignment(&self) -> AlignmentMethod {
        self.spec
            .alignment
            .unwrap_or(AlignmentMethod::Dtw { band: None })
    }

    /// The task's parts.
    pub fn spec(&self) -> &TaskSpec {
        &self.spec
    }

    /// Its name.
    pub fn name(&self) -> &str {
        &self.spec.name
    }

    /// The task frames, in order.
    pub fn frames(&self) -> &[FrameSpec] {
        &self.spec.frames
    }

    /// The first arm: the only one of a one-arm task.
    pub fn arm(&self) -> &ArmSpec {
        // `new` refuses a task without an arm.
        &self.spec.arms[0]
    }

    /// Every arm, in column order.
    pub fn arms(&self) -> &[ArmSpec] {
        &self.spec.arms
    }

    /// Index of the frame called `name`.
    pub fn frame_index(&self, name: &str) -> Option<usize> {
        self.spec.frame_index(name)
    }

    /// For each relation of arm `arm` after its hand path, the index of its frame.
    ///
    /// # Panics
    /// If the task has no arm `arm`.
    pub fn relation_frames(&self, arm: usize) -> Vec<usize> {
        self.spec.arms[arm]
            .relations
            .iter()
            .skip(1)
            .filter_map(|r| self.frame_index(r))
            .collect()
    }

    /// For each gripper event of arm `arm`, the index of its frame.
    ///
    /// # Panics
    /// If the task has no arm `arm`.
    pub fn event_frames(&self, arm: usize) -> Vec<usize> {
        self.spec.arms[arm]
            .events
            .iter()
            .filter_map(|e| self.frame_index(&e.at))
            .collect()
    }

    /// Every arm's gripper events, arm after arm: how a model lists them.
    pub fn event_count(&self) -> usize {
        self.spec.arms.iter().map(|a| a.events.len()).sum()
    }

    /// Arm `arm`'s position columns (`right_x`, `right_y`, `right_z`) and its gripper column.
    ///
    /// # Panics
    /// If the task has no arm `arm`.
    pub fn arm_columns(&self, arm: usize) -> ([String; 3], String) {
        let name = self.spec.arms[arm].name.as_str();
        (xyz(name), format!("{name}_grip"))
    }

    /// Arm `arm`'s orientation columns (`right_qx`, … or `right_rx`, …); none when it records
    /// no orientation.
    ///
    /// # Panics
    /// If the task has no arm `arm`.
    pub fn orientation_columns(&self, arm: usize) -> Vec<String> {
        let spec = &self.spec.arms[arm];
        spec.orientation().map_or_else(Vec::new, |form| {
            form.suffixes()
                .iter()
                .map(|s| format!("{}_{s}", spec.name.as_str()))
                .collect()
        })
    }

    /// Each frame's columns (`p_o_x`, `p_o_y`, `p_o_z`).
    pub fn frame_columns(&self) -> Vec<[String; 3]> {
        self.spec.frames.iter().map(|f| xyz(&f.name)).collect()
    }

    /// Every column a demonstration of the task has after `time`, in file order: each arm's
    /// position, orientation (if recorded) and gripper, then each frame's position.
    pub fn columns(&self) -> Vec<String> {
        (0..self.spec.arms.len())
            .flat_map(|a| {
                let (hand, grip) = self.arm_columns(a);
                hand.into_iter()
                    .chain(self.orientation_columns(a))
                    .chain([grip])
            })
            .chain(self.frame_columns().into_iter().flatten())
            .collect()
    }
}

fn xyz(prefix: &str) -> [String; 3] {
    ["x", "y", "z"].map(|axis| format!("{prefix}_{axis}"))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::demonstration::REQUIRED_COLUMNS;

    #[test]
    fn the_default_is_the_thesis_layout() {
        let task = Task::grab_and_place();
        assert_eq!(Task::new(task.spec().clone()), Ok(task.clone()));
        assert_eq!(task.columns(), REQUIRED_COLUMNS);
        assert_eq!(task.relation_frames(0), [0, 1]);
        assert_eq!(task.event_frames(0), [0, 1]);
        assert_eq!(task.event_count(), 2);
    }

    #[test]
    fn it_round_trips_through_json() {
        let task = Task::grab_and_place();
        let text = serde_json::to_string(&task).unwrap();
        assert_eq!(serde_json::from_str::<Task>(&text).unwrap(), task);
        let bad = text.replace("\"at\":\"p_f\"", "\"at\":\"p_x\"");
        let e = serde_json::from_str::<Task>(&bad).unwrap_err().to_string();
        assert!(e.contains("arms[0].events[1]: unknown frame `p_x`"), "{e}");
    }
}
