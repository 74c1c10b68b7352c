//! Dataset completion: aligned demonstrations become one matrix of joint samples
//! `[t, x_s, x_o, x_f, x_g]`, with the hand seen from each task frame.

use std::ops::Range;

use nalgebra::{DMatrix, Point3};
use serde::{Deserialize, Serialize};

use crate::demonstration::Demonstration;
use crate::demonstration_csv::csv_text;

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
        let frame = |name: &str, column| TaskFrame {
            name: name.into(),
            column,
        };
        Self {
            time: 0,
            frames: vec![frame("hand", 1), frame("object", 4), frame("box", 7)],
            grip: 10,
        }
    }

    /// Number of dimensions M.
    pub fn dimension(&self) -> usize {
        1 + 3 * self.frames.len() + 1
    }

    /// A name for each dimension, in column order (`t`, `x_s_x`, …, `x_g`).
    pub fn dimension_names(&self) -> Vec<String> {
        let mut names = vec![String::new(); self.dimension()];
        names[self.time] = "t".into();
        names[self.grip] = "x_g".into();
        for (f, frame) in self.frames.iter().enumerate() {
            let tag = match f {
                0 => "s".to_owned(),
                1 => "o".to_owned(),
                2 => "f".to_owned(),
                _ => frame.name.clone(),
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
    /// Completes aligned demonstrations: time becomes the step index, and the hand position is
    /// added as seen from the object (`x_o = x_s - p_o`) and from the box (`x_f = x_s - p_f`).
    pub fn complete(aligned: &[Demonstration]) -> Self {
        let layout = DatasetLayout::grab_and_place();
        let n: usize = aligned.iter().map(Demonstration::len).sum();
        let mut samples = DMatrix::zeros(n, layout.dimension());
        let mut demonstrations = Vec::with_capacity(aligned.len());
        let mut row = 0;
        for demo in aligned {
            let origins = [Point3::origin(), demo.object_in_base(), demo.box_in_base()];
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
        csv_text(names.iter().map(String::as_str), rows)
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
}
