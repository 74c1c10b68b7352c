//! Dataset completion: aligned demonstrations become one matrix of joint samples
//! `[t, x_s, x_o, x_f, x_g]`, with the hand seen from each task frame.

use std::ops::Range;

use nalgebra::{DMatrix, Point3};
use serde::{Deserialize, Serialize};

use crate::demonstration::Demonstration;
use crate::demonstration_csv::csv_table;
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
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct DatasetLayout {
    /// Column of the time input (the step index).
    pub time: usize,
    /// The task frames, the hand path (origin at zero) first.
    pub frames: Vec<TaskFrame>,
    /// Column of the gripper state (0 open, 1 closed).
    pub grip: usize,
}

impl DatasetLayout {
    /// The thesis's layout, M = 11: `[t, x_s(3), x_o(3), x_f(3), x_g]`.
    pub fn grab_and_place() -> Self {
        Self::for_task(&Task::grab_and_place())
    }

    /// The layout of `task`'s dataset: time, then the hand as seen in each relation the
    /// controller weighs (the hand path first, named `hand`; then each frame by its label), then
    /// the gripper.
    pub fn for_task(task: &Task) -> Self {
        let labels = std::iter::once(HAND_PATH_NAME.to_owned()).chain(
            task.relation_frames()
                .into_iter()
                .map(|f| task.frames()[f].label.clone()),
        );
        let frames: Vec<TaskFrame> = labels
            .enumerate()
            .map(|(i, name)| TaskFrame {
                name,
                column: 1 + 3 * i,
            })
            .collect();
        Self {
            time: 0,
            grip: 1 + 3 * frames.len(),
            frames,
        }
    }

    /// Number of dimensions M.
    pub fn dimension(&self) -> usize {
        1 + 3 * self.frames.len() + 1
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
        );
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
    /// `x_s`, the thesis's object and box `x_o` and `x_f`, any other frame `x_<label>`.
    ///
    /// # Panics
    /// If the layout does not [`validate`](Self::validate).
    pub fn dimension_names(&self) -> Vec<String> {
        let mut names = vec![String::new(); self.dimension()];
        names[self.time] = "t".into();
        names[self.grip] = "x_g".into();
        for (f, frame) in self.frames.iter().enumerate() {
            // The thesis's names for its three frames; any other frame goes by its own.
            let tag = match (f, frame.name.as_str()) {
                (0, _) => "s".to_owned(),
                (1, "object") => "o".to_owned(),
                (2, "box") => "f".to_owned(),
                (_, name) => name.to_owned(),
            };
            for (k, axis) in ["x", "y", "z"].iter().enumerate() {
                names[frame.column + k] = format!("x_{tag}_{axis}");
            }
        }
        names
    }

    /// The dataset columns of the given frames (indices into [`Self::frames`]), three each.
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

/// The completed dataset: one row per sample of every aligned demonstration.
#[derive(Clone, Debug)]
pub struct Dataset {
    /// N x M samples.
    pub samples: DMatrix<f64>,
    /// The rows of each demonstration, in order.
    pub demonstrations: Vec<Range<usize>>,
    /// Which column holds what.
    pub layout: DatasetLayout,
}

impl Dataset {
    /// Completes aligned demonstrations of the default task ([`Self::complete_for`]): the hand
    /// as seen from the object (`x_o = x_s - p_o`) and from the box (`x_f = x_s - p_f`).
    pub fn complete(aligned: &[Demonstration]) -> Self {
        Self::complete_for(&Task::grab_and_place(), aligned)
    }

    /// Completes aligned demonstrations of `task`: time becomes the step index, and the hand
    /// position is added as seen from each frame of the task's relations (`x_i = x_s - p_i`).
    pub fn complete_for(task: &Task, aligned: &[Demonstration]) -> Self {
        let layout = DatasetLayout::for_task(task);
        let relation_frames = task.relation_frames();
        let n: usize = aligned.iter().map(Demonstration::len).sum();
        let mut samples = DMatrix::zeros(n, layout.dimension());
        let mut demonstrations = Vec::with_capacity(aligned.len());
        let mut row = 0;
        for demo in aligned {
            let origins: Vec<Point3<f64>> = std::iter::once(Point3::origin())
                .chain(relation_frames.iter().map(|&f| demo.frame_in_base(f)))
                .collect();
            demonstrations.push(row..row + demo.len());
            for i in 0..demo.len() {
                let hand = demo.hand_in_base(i);
                samples[(row, layout.time)] = i as f64;
                for (frame, origin) in layout.frames.iter().zip(&origins) {
                    let relative = hand - origin;
                    for k in 0..3 {
                        samples[(row, frame.column + k)] = relative[k];
                    }
                }
                samples[(row, layout.grip)] = demo.grip(i);
                row += 1;
            }
        }
        Self {
            samples,
            demonstrations,
            layout,
        }
    }

    /// The samples of every demonstration but `held_out`, for leave-one-out evaluation.
    pub fn without(&self, held_out: usize) -> DMatrix<f64> {
        let keep: Vec<usize> = self
            .demonstrations
            .iter()
            .enumerate()
            .filter(|(d, _)| *d != held_out)
            .flat_map(|(_, rows)| rows.clone())
            .collect();
        self.samples.select_rows(keep.iter())
    }

    /// CSV text: a header of dimension names, then the samples.
    pub fn to_csv(&self) -> String {
        let names = self.layout.dimension_names();
        let rows = self
            .samples
            .row_iter()
            .map(|r| r.iter().copied().collect::<Vec<_>>());
        csv_table(names.iter().map(String::as_str), rows)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::demonstration::tests::line_demo;

    #[test]
    fn completion_adds_the_hand_seen_from_each_frame() {
        let demos = [line_demo("a", 4), line_demo("b", 4)];
        let data = Dataset::complete(&demos);
        assert_eq!(data.samples.shape(), (8, 11));
        assert_eq!(data.demonstrations, vec![0..4, 4..8]);
        // Row 6 is sample 2 of `b`: hand at x = 0.002, object at x = 0.6, box at x = 0.5, closed.
        let row: Vec<f64> = data.samples.row(6).iter().copied().collect();
        #[rustfmt::skip]
        let expected = [2.0, 0.002, 0.0, 0.0, 0.002 - 0.6, 0.0, 0.0, 0.002 - 0.5, 0.0, 0.0, 1.0];
        assert_eq!(row, expected);
        assert_eq!(data.without(0).nrows(), 4);
        assert_eq!(
            data.layout.dimension_names(),
            [
                "t", "x_s_x", "x_s_y", "x_s_z", "x_o_x", "x_o_y", "x_o_z", "x_f_x", "x_f_y",
                "x_f_z", "x_g"
            ]
        );
        assert!(data.to_csv().starts_with("t,x_s_x,"));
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

    #[test]
    fn its_csv_reads_back_with_quoted_names() {
        let demos = [line_demo("a", 4)];
        let mut data = Dataset::complete(&demos);
        data.layout.frames.push(TaskFrame {
            name: "left,\"hand\"".into(),
            column: 10,
        });
        data.layout.grip = 13;
        data.samples = data.samples.clone().insert_columns(10, 3, 0.5);
        let text = data.to_csv();
        let mut reader = csv::Reader::from_reader(text.as_bytes());
        let header: Vec<String> = reader
            .headers()
            .unwrap()
            .iter()
            .map(str::to_owned)
            .collect();
        assert_eq!(header, data.layout.dimension_names());
        assert_eq!(header[11], "x_left,\"hand\"_y");
        let rows: Vec<Vec<f64>> = reader
            .records()
            .map(|r| r.unwrap().iter().map(|v| v.parse().unwrap()).collect())
            .collect();
        let expected: Vec<Vec<f64>> = data
            .samples
            .row_iter()
            .map(|r| r.iter().copied().collect())
            .collect();
        assert_eq!(rows, expected);
    }
}
