//! Which column of the dataset holds what, checked.

use serde::{Deserialize, Serialize};

use crate::orientation::OrientationForm;
use crate::task::Task;

/// What the layout calls the hand path (the relation of the hand to the base).
const HAND_PATH_NAME: &str = "hand";

/// A task frame: a place the hand's motion is expressed relative to.
///
/// The hand path itself is a frame at the origin; the object and the box are frames at `p_o` and
/// `p_f`. The dataset holds the hand position minus the frame's origin, three columns from `column`.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct TaskFrame {
    /// A name for plots and files (`hand`, `object`, `box`).
    pub name: String,
    /// The first of the frame's three columns in the dataset.
    pub column: usize,
}

/// Which column of the dataset holds what.
///
/// `frames` and `grip` are the first arm's (the only one of a one-arm task, whose files have
/// nothing else); a second arm's are in `more_arms`.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct DatasetLayout {
    /// Column of the time input (the step index).
    pub time: usize,
    /// The first arm's task frames, its hand path (origin at zero) first.
    pub frames: Vec<TaskFrame>,
    /// Column of the first arm's gripper state (0 open, 1 closed).
    pub grip: usize,
    /// Every further arm's frames and gripper, in the task's order of arms.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub more_arms: Vec<ArmLayout>,
    /// The hand orientations, of the arms that record one, in the task's order of arms.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub orientations: Vec<OrientationLayout>,
}

/// The columns of one arm's hand orientation, in the base frame on the branch nearest the
/// gripper pointing down ([`OrientationForm::to_reference_branch`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct OrientationLayout {
    /// The arm (its index in the task's order).
    pub arm: usize,
    /// How it is written.
    pub form: OrientationForm,
    /// The first of its [`OrientationForm::width`] columns.
    pub column: usize,
}

/// The columns of one arm after the first: its frames (its hand path first) and its gripper.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct ArmLayout {
    /// The arm's task frames, its hand path (origin at zero) first.
    pub frames: Vec<TaskFrame>,
    /// Column of its gripper state.
    pub grip: usize,
}

impl DatasetLayout {
    /// The thesis's layout, M = 11: `[t, x_s(3), x_o(3), x_f(3), x_g]`.
    pub fn grab_and_place() -> Self {
        Self::for_task(&Task::grab_and_place())
    }

    /// The layout of `task`'s dataset: time, then each arm's hand as seen in each relation the
    /// controller weighs (its hand path first, named `hand`; then each frame by its label), then
    /// each arm's hand orientation if it records one, then each arm's gripper. In a task of two
    /// arms the frames' names start with the arm's (`right hand`, `left handover`).
    pub fn for_task(task: &Task) -> Self {
        let arms = task.arms();
        let mut column = 1;
        let mut arm_frames: Vec<Vec<TaskFrame>> = Vec::with_capacity(arms.len());
        for (a, arm) in arms.iter().enumerate() {
            let labels = std::iter::once(HAND_PATH_NAME.to_owned()).chain(
                task.relation_frames(a)
                    .into_iter()
                    .map(|f| task.frames()[f].label.clone()),
            );
            let frames = labels
                .map(|label| {
                    let name = if arms.len() > 1 {
                        format!("{} {label}", arm.name.as_str())
                    } else {
                        label
                    };
                    column += 3;
                    TaskFrame {
                        name,
                        column: column - 3,
                    }
                })
                .collect();
            arm_frames.push(frames);
        }
        let mut orientations = Vec::new();
        for (arm, spec) in arms.iter().enumerate() {
            if let Some(form) = spec.orientation() {
                orientations.push(OrientationLayout { arm, form, column });
                column += form.width();
            }
        }
        let mut arm_layouts = arm_frames
            .into_iter()
            .enumerate()
            .map(|(a, frames)| ArmLayout {
                frames,
                grip: column + a,
            });
        // `Task::new` refuses a task without an arm.
        let first = arm_layouts.next().unwrap_or(ArmLayout {
            frames: Vec::new(),
            grip: column,
        });
        Self {
            time: 0,
            frames: first.frames,
            grip: first.grip,
            more_arms: arm_layouts.collect(),
            orientations,
        }
    }

    /// Number of arms.
    pub fn arm_count(&self) -> usize {
        1 + self.more_arms.len()
    }

    /// Arm `arm`'s frames, its hand path first.
    ///
    /// # Panics
    /// If `arm >= self.arm_count()`.
    pub fn arm_frames(&self, arm: usize) -> &[TaskFrame] {
        match arm {
            0 => &self.frames,
            _ => &self.more_arms[arm - 1].frames,
        }
    }

    /// Arm `arm`'s gripper column.
    ///
    /// # Panics
    /// If `arm >= self.arm_count()`.
    pub fn arm_grip(&self, arm: usize) -> usize {
        match arm {
            0 => self.grip,
            _ => self.more_arms[arm - 1].grip,
        }
    }

    /// Arm `arm`'s hand orientation columns, when it records them.
    pub fn arm_orientation(&self, arm: usize) -> Option<&OrientationLayout> {
        self.orientations.iter().find(|o| o.arm == arm)
    }

    /// Every arm's frames, arm after arm: the order the regression's outputs and a
    /// [`crate::TaskRegression`]'s frames take.
    pub fn all_frames(&self) -> impl Iterator<Item = &TaskFrame> {
        (0..self.arm_count()).flat_map(|a| self.arm_frames(a))
    }

    /// The columns of every arm's frames, three each, arm after arm.
    pub fn spatial_columns(&self) -> Vec<usize> {
        self.all_frames()
            .flat_map(|f| [f.column, f.column + 1, f.column + 2])
            .collect()
    }

    /// Number of dimensions M.
    pub fn dimension(&self) -> usize {
        let orientations: usize = self.orientations.iter().map(|o| o.form.width()).sum();
        1 + 3 * self.all_frames().count() + orientations + self.arm_count()
    }

    /// Checks that the time, the gripper and every frame's three columns each hold their own
    /// dimensions among [`Self::dimension`]: what a layout read from a file must meet before use.
    pub fn validate(&self) -> Result<(), LayoutError> {
        let dimension = self.dimension();
        let mut owner: Vec<Option<String>> = vec![None; dimension];
        let fields = [
            ("time".to_owned(), self.time, 1),
            ("grip".to_owned(), self.grip, 1),
        ]
        .into_iter()
        .chain(
            self.frames
                .iter()
                .enumerate()
                .map(|(f, frame)| (format!("frames[{f}].column"), frame.column, 3)),
        )
        .chain(self.more_arms.iter().enumerate().flat_map(|(a, arm)| {
            std::iter::once((format!("more_arms[{a}].grip"), arm.grip, 1)).chain(
                arm.frames.iter().enumerate().map(move |(f, frame)| {
                    (
                        format!("more_arms[{a}].frames[{f}].column"),
                        frame.column,
                        3,
                    )
                }),
            )
        }))
        .chain(
            self.orientations
                .iter()
                .enumerate()
                .map(|(o, orientation)| {
                    let field = format!("orientations[{o}].column");
                    (field, orientation.column, orientation.form.width())
                }),
        );
        if let Some((o, orientation)) = self
            .orientations
            .iter()
            .enumerate()
            .find(|(_, orientation)| orientation.arm >= self.arm_count())
        {
            return Err(LayoutError::NoArm {
                field: format!("orientations[{o}].arm"),
                arm: orientation.arm,
            });
        }
        for (field, index, width) in fields {
            let Some(slots) = index
                .checked_add(width)
                .and_then(|end| owner.get_mut(index..end))
            else {
                return Err(LayoutError::OutOfRange {
                    field,
                    index,
                    width,
                    dimension,
                });
            };
            for (k, slot) in slots.iter_mut().enumerate() {
                if let Some(other) = slot {
                    return Err(LayoutError::Overlap {
                        field,
                        index: index + k,
                        other: other.clone(),
                    });
                }
                *slot = Some(field.clone());
            }
        }
        Ok(())
    }

    /// A name for each dimension, in column order (`t`, `x_s_x`, …, `x_g`): the hand path is
    /// `x_s`, the thesis's object and box `x_o` and `x_f`, any other frame `x_<label>`. With two
    /// arms every frame goes by its name (`x_right_hand_x`, `x_left_handover_y`) and each
    /// gripper by its arm's hand path (`x_right_hand_g`).
    ///
    /// # Panics
    /// If the layout does not [`validate`](Self::validate).
    pub fn dimension_names(&self) -> Vec<String> {
        let mut names = vec![String::new(); self.dimension()];
        names[self.time] = "t".into();
        let tag_of = |name: &str| name.replace(' ', "_");
        if self.more_arms.is_empty() {
            names[self.grip] = "x_g".into();
        }
        for a in 0..self.arm_count() {
            let frames = self.arm_frames(a);
            if !self.more_arms.is_empty()
                && let Some(hand) = frames.first()
            {
                names[self.arm_grip(a)] = format!("x_{}_g", tag_of(&hand.name));
            }
            for (f, frame) in frames.iter().enumerate() {
                // The thesis's names for its three frames; any other frame goes by its own.
                let tag = match (self.more_arms.is_empty(), f, frame.name.as_str()) {
                    (false, _, name) => tag_of(name),
                    (true, 0, _) => "s".to_owned(),
                    (true, 1, "object") => "o".to_owned(),
                    (true, 2, "box") => "f".to_owned(),
                    (true, _, name) => name.to_owned(),
                };
                for (k, axis) in ["x", "y", "z"].iter().enumerate() {
                    names[frame.column + k] = format!("x_{tag}_{axis}");
                }
                if f == 0
                    && let Some(orientation) = self.arm_orientation(a)
                {
                    for (k, suffix) in orientation.form.suffixes().iter().enumerate() {
                        names[orientation.column + k] = format!("x_{tag}_{suffix}");
                    }
                }
            }
        }
        names
    }

    /// The dataset columns of the given frames of the first arm (indices into [`Self::frames`]),
    /// three each.
    pub fn frame_columns(&self, frames: impl IntoIterator<Item = usize>) -> Vec<usize> {
        frames
            .into_iter()
            .flat_map(|f| {
                let c = self.frames[f].column;
                [c, c + 1, c + 2]
            })
            .collect()
    }
}

/// A layout whose indices do not fit its dimensions.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum LayoutError {
    /// A field's columns lie past the last dimension.
    #[error(
        "layout.{field} = {index}: {width} column(s) from there do not fit in {dimension} dimensions"
    )]
    OutOfRange {
        /// The field (`grip`, `frames[1].column`).
        field: String,
        /// Its value.
        index: usize,
        /// Columns it takes (1, or 3 for a frame).
        width: usize,
        /// Dimensions of the layout.
        dimension: usize,
    },
    /// An orientation names an arm the layout does not have.
    #[error("layout.{field} = {arm}: there is no such arm")]
    NoArm {
        /// The field.
        field: String,
        /// Its value.
        arm: usize,
    },
    /// Two fields claim the same dimension.
    #[error("layout.{field} claims dimension {index}, which layout.{other} holds")]
    Overlap {
        /// The later field.
        field: String,
        /// The dimension.
        index: usize,
        /// The field that holds it.
        other: String,
    },
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_orientation_takes_its_columns_before_the_grippers() {
        use crate::demonstration::fixtures::oriented_task;
        use crate::task::ArmVariable;
        let layout = DatasetLayout::for_task(&oriented_task(ArmVariable::RotationVector));
        assert_eq!(layout.dimension(), 14);
        assert_eq!(layout.grip, 13);
        assert_eq!(
            layout.arm_orientation(0),
            Some(&OrientationLayout {
                arm: 0,
                form: OrientationForm::RotationVector,
                column: 10
            })
        );
        assert_eq!(layout.validate(), Ok(()));
        assert_eq!(
            layout.dimension_names()[10..],
            ["x_s_rx", "x_s_ry", "x_s_rz", "x_g"]
        );
        let mut overlap = layout.clone();
        overlap.orientations[0].column = 9;
        assert_eq!(
            overlap.validate().unwrap_err().to_string(),
            "layout.orientations[0].column claims dimension 9, which layout.frames[2].column holds"
        );
        overlap.orientations[0].arm = 1;
        assert_eq!(
            overlap.validate().unwrap_err().to_string(),
            "layout.orientations[0].arm = 1: there is no such arm"
        );
        // The layout of a task without orientations reads and writes as before.
        let json = serde_json::to_string(&DatasetLayout::grab_and_place()).unwrap();
        assert!(!json.contains("orientations"), "{json}");
    }

    #[test]
    fn a_layout_must_fit_its_dimensions() {
        let good = DatasetLayout::grab_and_place();
        assert_eq!(good.validate(), Ok(()));
        let mut grip = good.clone();
        grip.grip = 11;
        assert_eq!(
            grip.validate().unwrap_err().to_string(),
            "layout.grip = 11: 1 column(s) from there do not fit in 11 dimensions"
        );
        let mut frame = good.clone();
        frame.frames[2].column = usize::MAX;
        assert!(matches!(
            frame.validate(),
            Err(LayoutError::OutOfRange { ref field, .. }) if field == "frames[2].column"
        ));
        let mut time = good.clone();
        time.time = 5;
        assert_eq!(
            time.validate().unwrap_err().to_string(),
            "layout.frames[1].column claims dimension 5, which layout.time holds"
        );
    }
}
