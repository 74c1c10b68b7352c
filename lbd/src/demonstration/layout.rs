//! Where a task's columns sit among a demonstration's.

use super::rules::DemonstrationError;
use crate::orientation::OrientationForm;
use crate::task::Task;

/// Where the task's columns sit in `values`.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct Layout {
    /// Each arm's columns, in the task's order.
    pub(super) arms: Vec<ArmColumns>,
    /// Each task frame's three columns, in the task's order.
    pub(super) frames: Vec<[usize; 3]>,
}

/// Where one arm's columns sit in `values`.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct ArmColumns {
    pub(super) hand: [usize; 3],
    pub(super) grip: usize,
    /// The orientation's form and columns, when the task records it.
    pub(super) orientation: Option<(OrientationForm, Vec<usize>)>,
}

impl Layout {
    /// Where `task`'s columns sit among `columns`.
    pub(super) fn of(task: &Task, columns: &[String]) -> Result<Self, DemonstrationError> {
        let idx = |n: &String| find(columns, n);
        let three = |[x, y, z]: &[String; 3]| Ok([idx(x)?, idx(y)?, idx(z)?]);
        Ok(Self {
            arms: (0..task.arms().len())
                .map(|a| {
                    let (hand, grip) = task.arm_columns(a);
                    let orientation = task.arms()[a]
                        .orientation()
                        .map(|form| {
                            let columns = task.orientation_columns(a);
                            columns
                                .iter()
                                .map(idx)
                                .collect::<Result<_, _>>()
                                .map(|c| (form, c))
                        })
                        .transpose()?;
                    Ok(ArmColumns {
                        hand: three(&hand)?,
                        grip: idx(&grip)?,
                        orientation,
                    })
                })
                .collect::<Result<_, DemonstrationError>>()?,
            frames: task
                .frame_columns()
                .iter()
                .map(three)
                .collect::<Result<_, DemonstrationError>>()?,
        })
    }
}

/// Index of `name` in `columns`, or the error naming it.
fn find(columns: &[String], name: &str) -> Result<usize, DemonstrationError> {
    columns
        .iter()
        .position(|c| c == name)
        .ok_or_else(|| DemonstrationError::MissingColumn(name.to_owned()))
}
