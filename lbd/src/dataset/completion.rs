//! Completion: aligned demonstrations become one matrix with the hand seen from each frame.

use std::ops::Range;

use nalgebra::{DMatrix, Point3};

use super::layout::DatasetLayout;
use crate::demonstration::{Demonstration, csv_table};
use crate::task::Task;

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
    /// An orientation is taken as the demonstration holds it.
    pub fn complete_for(task: &Task, aligned: &[Demonstration]) -> Self {
        let layout = DatasetLayout::for_task(task);
        let arms = layout.arm_count();
        let relation_frames: Vec<Vec<usize>> = (0..arms).map(|a| task.relation_frames(a)).collect();
        let n: usize = aligned.iter().map(Demonstration::len).sum();
        let mut samples = DMatrix::zeros(n, layout.dimension());
        let mut demonstrations = Vec::with_capacity(aligned.len());
        let mut row = 0;
        for demo in aligned {
            let origins: Vec<Vec<Point3<f64>>> = relation_frames
                .iter()
                .map(|frames| {
                    std::iter::once(Point3::origin())
                        .chain(frames.iter().map(|&f| demo.frame_in_base(f)))
                        .collect()
                })
                .collect();
            demonstrations.push(row..row + demo.len());
            for i in 0..demo.len() {
                samples[(row, layout.time)] = i as f64;
                for (a, origins) in origins.iter().enumerate() {
                    let hand = demo.arm_hand_in_base(a, i);
                    for (frame, origin) in layout.arm_frames(a).iter().zip(origins) {
                        let relative = hand - origin;
                        for k in 0..3 {
                            samples[(row, frame.column + k)] = relative[k];
                        }
                    }
                    samples[(row, layout.arm_grip(a))] = demo.arm_grip(a, i);
                    if let (Some(orientation), Some(values)) =
                        (layout.arm_orientation(a), demo.arm_orientation_values(a, i))
                    {
                        for (k, v) in values.into_iter().enumerate() {
                            samples[(row, orientation.column + k)] = v;
                        }
                    }
                }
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
    use crate::dataset::TaskFrame;
    use crate::demonstration::fixtures::line_demo;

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
