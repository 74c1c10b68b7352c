//! One demonstration of a task, as a table of named columns sampled in time.

use nalgebra::{DMatrix, Point3, UnitQuaternion};

use crate::orientation::{OrientationForm, UNIT_TOLERANCE};
use crate::task::Task;

/// Name of the time column (seconds), always the first column of a demonstration file.
pub const TIME_COLUMN: &str = "time";

/// Columns every demonstration of the default task ([`Task::grab_and_place`]) has, after `time`,
/// in file order.
///
/// The hand position (metres, Baxter's base frame), the gripper (0 open, 1 closed), the object's
/// initial position `p_o` and the box position `p_f`; the last two are constant within a demo.
pub const REQUIRED_COLUMNS: [&str; 10] = [
    "right_x",
    "right_y",
    "right_z",
    "right_grip",
    "p_o_x",
    "p_o_y",
    "p_o_z",
    "p_f_x",
    "p_f_y",
    "p_f_z",
];

/// Largest change (metres) a frame position may show within one demonstration.
const FRAME_CONSTANT_TOLERANCE: f64 = 1e-6;

/// The fewest samples a demonstration has: one open, one closed, one open again, the least that
/// shows a grasp and a release (and a reference shorter than that leaves nothing to learn).
pub const MIN_SAMPLES: usize = 3;

/// Largest magnitude of a hand, gripper or frame value. A thousand kilometres is no arm's reach,
/// and within it the alignment's standardised features (at most 1e6 / 1e-12) and their squared
/// distances summed along any path stay finite, where a value of 1e200 would overflow them.
pub const VALUE_LIMIT: f64 = 1e6;

/// A demonstration: samples in time of the hand, the gripper, the task frames, and any extra
/// columns (a left arm, joint angles) kept by name.
#[derive(Clone, Debug, PartialEq)]
pub struct Demonstration {
    name: String,
    columns: Vec<String>,
    time: Vec<f64>,
    /// One row per sample, one column per entry of `columns`.
    values: DMatrix<f64>,
    layout: Layout,
}

/// Where the task's columns sit in `values`.
#[derive(Clone, Debug, PartialEq)]
struct Layout {
    /// Each arm's columns, in the task's order.
    arms: Vec<ArmColumns>,
    /// Each task frame's three columns, in the task's order.
    frames: Vec<[usize; 3]>,
}

/// Where one arm's columns sit in `values`.
#[derive(Clone, Debug, PartialEq)]
struct ArmColumns {
    hand: [usize; 3],
    grip: usize,
    /// The orientation's form and columns, when the task records it.
    orientation: Option<(OrientationForm, Vec<usize>)>,
}

/// What is wrong with a demonstration's content, with the sample and column it was found at.
#[derive(Debug, thiserror::Error, PartialEq)]
#[non_exhaustive]
pub enum DemonstrationError {
    /// A required column is absent.
    #[error("missing column `{0}`")]
    MissingColumn(String),
    /// A column name appears twice.
    #[error("column `{0}` appears twice")]
    DuplicateColumn(String),
    /// The demonstration has fewer than [`MIN_SAMPLES`] samples.
    #[error(
        "{samples} samples: a demonstration has at least {MIN_SAMPLES} (open, closed, open again)"
    )]
    TooShort {
        /// Samples it has.
        samples: usize,
    },
    /// A hand, gripper or frame value is beyond [`VALUE_LIMIT`].
    #[error(
        "sample {sample}, column `{column}`: {value:e} is beyond the limit of {VALUE_LIMIT:e} for a \
         position (m), orientation or gripper value"
    )]
    OutOfRange {
        /// Sample index (0-based).
        sample: usize,
        /// Column name.
        column: String,
        /// The offending value.
        value: f64,
    },
    /// A value is NaN or infinite.
    #[error("sample {sample}, column `{column}`: value {value} is not finite")]
    NotFinite {
        /// Sample index (0-based).
        sample: usize,
        /// Column name.
        column: String,
        /// The offending value.
        value: f64,
    },
    /// An orientation quaternion is not of unit length.
    #[error(
        "sample {sample}, column `{column}`: the quaternion's norm is {norm}, not 1 (within \
         {UNIT_TOLERANCE})"
    )]
    NotUnit {
        /// Sample index (0-based).
        sample: usize,
        /// The quaternion's first column.
        column: String,
        /// Its norm.
        norm: f64,
    },
    /// Time does not strictly increase.
    #[error("sample {sample}: time {time} s does not come after {previous} s")]
    NonMonotonicTime {
        /// Sample index (0-based).
        sample: usize,
        /// The previous time.
        previous: f64,
        /// This sample's time.
        time: f64,
    },
    /// A task frame position changes within the demonstration.
    #[error(
        "sample {sample}, column `{column}`: {value} differs from the first sample's {first} (a frame is constant within a demo)"
    )]
    FrameNotConstant {
        /// Sample index (0-based).
        sample: usize,
        /// Column name.
        column: String,
        /// The first sample's value.
        first: f64,
        /// This sample's value.
        value: f64,
    },
    /// The values' shape does not match the columns and times.
    #[error("{rows} x {cols} values for {samples} samples of {columns} columns")]
    Shape {
        /// Rows of the value matrix.
        rows: usize,
        /// Columns of the value matrix.
        cols: usize,
        /// Number of time stamps.
        samples: usize,
        /// Number of column names.
        columns: usize,
    },
}

impl DemonstrationError {
    /// The sample and column an error was found at, when it has one.
    pub(crate) fn place(&self) -> Option<(usize, &str)> {
        match self {
            Self::NotFinite { sample, column, .. }
            | Self::NotUnit { sample, column, .. }
            | Self::FrameNotConstant { sample, column, .. }
            | Self::OutOfRange { sample, column, .. } => Some((*sample, column)),
            Self::NonMonotonicTime { sample, .. } => Some((*sample, TIME_COLUMN)),
            _ => None,
        }
    }
}

impl Layout {
    /// Where `task`'s columns sit among `columns`.
    fn of(task: &Task, columns: &[String]) -> Result<Self, DemonstrationError> {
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

impl Demonstration {
    /// A demonstration of the default task ([`Self::of_task`] with [`Task::grab_and_place`]).
    pub fn new(
        name: impl Into<String>,
        columns: Vec<String>,
        time: Vec<f64>,
        values: DMatrix<f64>,
    ) -> Result<Self, DemonstrationError> {
        Self::of_task(&Task::grab_and_place(), name, columns, time, values)
    }

    /// Builds a demonstration of `task`, checking every rule a recorded file must meet: the
    /// task's columns ([`Task::columns`]), at least [`MIN_SAMPLES`] samples, finite values, hand,
    /// gripper and frame values within [`VALUE_LIMIT`], strictly increasing time, constant frame
    /// positions.
    ///
    /// `values` has one row per entry of `time` and one column per entry of `columns` (which does
    /// not include `time`).
    pub fn of_task(
        task: &Task,
        name: impl Into<String>,
        columns: Vec<String>,
        time: Vec<f64>,
        values: DMatrix<f64>,
    ) -> Result<Self, DemonstrationError> {
        if values.nrows() != time.len() || values.ncols() != columns.len() {
            return Err(DemonstrationError::Shape {
                rows: values.nrows(),
                cols: values.ncols(),
                samples: time.len(),
                columns: columns.len(),
            });
        }
        for (i, c) in columns.iter().enumerate() {
            if c == TIME_COLUMN || columns[..i].contains(c) {
                return Err(DemonstrationError::DuplicateColumn(c.clone()));
            }
        }
        let layout = Layout::of(task, &columns)?;
        Self::checked(name.into(), columns, time, values, layout)
    }

    /// The demonstration of these parts once it meets every rule, its orientations moved to
    /// the branch the learning works on ([`OrientationForm::to_reference_branch`]).
    fn checked(
        name: String,
        columns: Vec<String>,
        time: Vec<f64>,
        mut values: DMatrix<f64>,
        layout: Layout,
    ) -> Result<Self, DemonstrationError> {
        if time.len() < MIN_SAMPLES {
            return Err(DemonstrationError::TooShort {
                samples: time.len(),
            });
        }
        for (form, cols) in layout.arms.iter().filter_map(|a| a.orientation.as_ref()) {
            let mut sample = vec![0.0; cols.len()];
            for i in 0..values.nrows() {
                for (v, &c) in sample.iter_mut().zip(cols) {
                    *v = values[(i, c)];
                }
                if sample.iter().all(|v| v.abs() <= VALUE_LIMIT) {
                    form.to_reference_branch(&mut sample);
                }
                for (&v, &c) in sample.iter().zip(cols) {
                    values[(i, c)] = v;
                }
            }
        }
        let demo = Self {
            name,
            columns,
            time,
            values,
            layout,
        };
        demo.validate()?;
        Ok(demo)
    }

    fn validate(&self) -> Result<(), DemonstrationError> {
        if let Some(sample) = self.time.iter().position(|t| !t.is_finite()) {
            return Err(DemonstrationError::NotFinite {
                sample,
                column: TIME_COLUMN.to_owned(),
                value: self.time[sample],
            });
        }
        for (sample, pair) in self.time.windows(2).enumerate() {
            if pair[1] <= pair[0] {
                return Err(DemonstrationError::NonMonotonicTime {
                    sample: sample + 1,
                    previous: pair[0],
                    time: pair[1],
                });
            }
        }
        for (c, column) in self.columns.iter().enumerate() {
            let values = self.values.column(c);
            if let Some(sample) = values.iter().position(|v| !v.is_finite()) {
                return Err(DemonstrationError::NotFinite {
                    sample,
                    column: column.clone(),
                    value: values[sample],
                });
            }
        }
        let Layout { arms, frames } = &self.layout;
        let frame_columns = || frames.iter().flatten().copied();
        let arm_columns = arms.iter().flat_map(|arm| {
            let orientation = arm.orientation.iter().flat_map(|(_, cols)| cols);
            arm.hand
                .iter()
                .chain([&arm.grip])
                .chain(orientation)
                .copied()
        });
        for c in arm_columns.chain(frame_columns()) {
            let values = self.values.column(c);
            if let Some(sample) = values.iter().position(|v| v.abs() > VALUE_LIMIT) {
                return Err(DemonstrationError::OutOfRange {
                    sample,
                    column: self.columns[c].clone(),
                    value: values[sample],
                });
            }
        }
        for (form, cols) in arms.iter().filter_map(|a| a.orientation.as_ref()) {
            if *form != OrientationForm::Quaternion {
                continue;
            }
            for sample in 0..self.len() {
                let norm = cols
                    .iter()
                    .map(|&c| self.values[(sample, c)].powi(2))
                    .sum::<f64>()
                    .sqrt();
                if (norm - 1.0).abs() > UNIT_TOLERANCE {
                    return Err(DemonstrationError::NotUnit {
                        sample,
                        column: self.columns[cols[0]].clone(),
                        norm,
                    });
                }
            }
        }
        for c in frame_columns() {
            let values = self.values.column(c);
            let first = values[0];
            if let Some(sample) = values
                .iter()
                .position(|v| (v - first).abs() > FRAME_CONSTANT_TOLERANCE)
            {
                return Err(DemonstrationError::FrameNotConstant {
                    sample,
                    column: self.columns[c].clone(),
                    first,
                    value: values[sample],
                });
            }
        }
        Ok(())
    }

    /// The demonstration's name (its file stem when read from a folder).
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Column names after `time`, in file order.
    pub fn columns(&self) -> &[String] {
        &self.columns
    }

    /// Sample times in seconds.
    pub fn time(&self) -> &[f64] {
        &self.time
    }

    /// All values: one row per sample, one column per entry of [`Self::columns`].
    pub fn values(&self) -> &DMatrix<f64> {
        &self.values
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.time.len()
    }

    /// Always false: a demonstration has at least [`MIN_SAMPLES`] samples.
    pub fn is_empty(&self) -> bool {
        self.time.is_empty()
    }

    /// The values of the column called `name`, if there is one.
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let c = self.columns.iter().position(|n| n == name)?;
        Some(self.values.column(c).iter().copied().collect())
    }

    fn point(&self, sample: usize, cols: [usize; 3]) -> Point3<f64> {
        Point3::new(
            self.values[(sample, cols[0])],
            self.values[(sample, cols[1])],
            self.values[(sample, cols[2])],
        )
    }

    /// The first arm's hand position at `sample` in the base frame.
    ///
    /// # Panics
    /// If `sample >= self.len()`.
    pub fn hand_in_base(&self, sample: usize) -> Point3<f64> {
        self.arm_hand_in_base(0, sample)
    }

    /// The first arm's gripper state at `sample`: 0 open, 1 closed.
    ///
    /// # Panics
    /// If `sample >= self.len()`.
    pub fn grip(&self, sample: usize) -> f64 {
        self.arm_grip(0, sample)
    }

    /// Number of arms.
    pub fn arm_count(&self) -> usize {
        self.layout.arms.len()
    }

    /// Arm `arm`'s hand position (in the task's order of arms) at `sample` in the base frame.
    ///
    /// # Panics
    /// If `arm >= self.arm_count()` or `sample >= self.len()`.
    pub fn arm_hand_in_base(&self, arm: usize, sample: usize) -> Point3<f64> {
        self.point(sample, self.layout.arms[arm].hand)
    }

    /// Arm `arm`'s hand orientation at `sample` in the base frame, when the task records it.
    ///
    /// # Panics
    /// If `arm >= self.arm_count()` or `sample >= self.len()`.
    pub fn arm_orientation(&self, arm: usize, sample: usize) -> Option<UnitQuaternion<f64>> {
        let values = self.arm_orientation_values(arm, sample)?;
        let (form, _) = self.layout.arms[arm].orientation.as_ref()?;
        form.rotation(&values)
    }

    /// Arm `arm`'s orientation values at `sample`, on the branch nearest the gripper pointing
    /// down, when the task records them.
    pub(crate) fn arm_orientation_values(&self, arm: usize, sample: usize) -> Option<Vec<f64>> {
        let (_, cols) = self.layout.arms[arm].orientation.as_ref()?;
        Some(cols.iter().map(|&c| self.values[(sample, c)]).collect())
    }

    /// Arm `arm`'s gripper state at `sample`: 0 open, 1 closed.
    ///
    /// # Panics
    /// If `arm >= self.arm_count()` or `sample >= self.len()`.
    pub fn arm_grip(&self, arm: usize, sample: usize) -> f64 {
        self.values[(sample, self.layout.arms[arm].grip)]
    }

    /// Whether this is a demonstration of `task`: its columns are where `task` has them.
    pub fn is_of_task(&self, task: &Task) -> bool {
        Layout::of(task, &self.columns).is_ok_and(|layout| layout == self.layout)
    }

    /// Number of task frames.
    pub fn frame_count(&self) -> usize {
        self.layout.frames.len()
    }

    /// The position of task frame `frame` (in the task's order) in the base frame.
    ///
    /// # Panics
    /// If `frame >= self.frame_count()`.
    pub fn frame_in_base(&self, frame: usize) -> Point3<f64> {
        self.point(0, self.layout.frames[frame])
    }

    /// The default task's object `p_o` (its first frame) in the base frame.
    ///
    /// # Panics
    /// If the task has no frame.
    pub fn object_in_base(&self) -> Point3<f64> {
        self.frame_in_base(0)
    }

    /// The default task's box `p_f` (its second frame) in the base frame.
    ///
    /// # Panics
    /// If the task has fewer than two frames.
    pub fn box_in_base(&self) -> Point3<f64> {
        self.frame_in_base(1)
    }

    /// The same demonstration with new samples: every column resampled, the name, columns and
    /// task kept.
    pub fn with_samples(
        &self,
        time: Vec<f64>,
        values: DMatrix<f64>,
    ) -> Result<Self, DemonstrationError> {
        if values.nrows() != time.len() || values.ncols() != self.columns.len() {
            return Err(DemonstrationError::Shape {
                rows: values.nrows(),
                cols: values.ncols(),
                samples: time.len(),
                columns: self.columns.len(),
            });
        }
        Self::checked(
            self.name.clone(),
            self.columns.clone(),
            time,
            values,
            self.layout.clone(),
        )
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// A demonstration with the required columns whose hand moves along x.
    pub(crate) fn line_demo(name: &str, n: usize) -> Demonstration {
        let columns: Vec<String> = REQUIRED_COLUMNS.iter().map(|s| s.to_string()).collect();
        let time = (0..n).map(|i| i as f64 * 0.01).collect();
        let values = DMatrix::from_fn(n, columns.len(), |r, c| match c {
            0 => r as f64 * 0.001,
            3 => f64::from(r >= n / 2),
            4 => 0.6,
            7 => 0.5,
            _ => 0.0,
        });
        Demonstration::new(name, columns, time, values).unwrap()
    }

    #[test]
    fn accessors_read_the_layout() {
        let d = line_demo("a", 10);
        assert_eq!(d.hand_in_base(3), Point3::new(0.003, 0.0, 0.0));
        assert_eq!(d.grip(9), 1.0);
        assert_eq!(d.object_in_base(), Point3::new(0.6, 0.0, 0.0));
        assert_eq!(d.box_in_base(), Point3::new(0.5, 0.0, 0.0));
    }

    #[test]
    fn a_demonstration_knows_its_task() {
        let d = line_demo("a", 4);
        assert!(d.is_of_task(&Task::grab_and_place()));
        let mut spec = Task::grab_and_place().spec().clone();
        spec.frames.swap(0, 1);
        let swapped = Task::new(spec).unwrap();
        assert!(!swapped.columns().is_empty() && !d.is_of_task(&swapped));
        let mine = Demonstration::of_task(
            &swapped,
            "b",
            d.columns().to_vec(),
            d.time().to_vec(),
            d.values().clone(),
        )
        .unwrap();
        assert_eq!(mine.frame_in_base(0), d.box_in_base());
        assert_eq!(mine.frame_count(), 2);
    }

    /// The default task with the right hand's orientation recorded in `form`.
    pub(crate) fn oriented_task(form: crate::task::ArmVariable) -> Task {
        let mut spec = Task::grab_and_place().spec().clone();
        spec.arms[0].variables.insert(1, form);
        Task::new(spec).unwrap()
    }

    #[test]
    fn orientations_keep_one_branch_and_unit_quaternions() {
        use crate::orientation::grasp_reference;
        use crate::task::ArmVariable;
        let task = oriented_task(ArmVariable::Quaternion);
        let d = line_demo("a", 4);
        let q = grasp_reference().as_ref().coords;
        // The second sample is the same rotation with the opposite sign.
        let mut values = d.values().clone().insert_columns(3, 4, 0.0);
        for i in 0..4 {
            let sign = if i == 1 { -1.0 } else { 1.0 };
            for (k, v) in [q.x, q.y, q.z, q.w].into_iter().enumerate() {
                values[(i, 3 + k)] = sign * v;
            }
        }
        let columns = task.columns();
        let make =
            |values| Demonstration::of_task(&task, "a", columns.clone(), d.time().to_vec(), values);
        let demo = make(values.clone()).unwrap();
        assert_eq!(demo.values().column(3).as_slice(), [1.0; 4]);
        assert!(
            demo.arm_orientation(0, 1)
                .unwrap()
                .angle_to(&grasp_reference())
                < 1e-12
        );
        assert_eq!(d.arm_orientation(0, 1), None);
        values[(2, 3)] = 0.9;
        assert_eq!(
            make(values).unwrap_err().to_string(),
            "sample 2, column `right_qx`: the quaternion's norm is 0.9, not 1 (within 0.01)"
        );
    }

    #[test]
    fn rejects_what_a_recording_cannot_be() {
        let d = line_demo("a", 5);
        let mut time = d.time().to_vec();
        time[3] = time[2];
        assert!(matches!(
            d.with_samples(time, d.values().clone()),
            Err(DemonstrationError::NonMonotonicTime { sample: 3, .. })
        ));
        let mut values = d.values().clone();
        values[(2, 1)] = f64::NAN;
        assert!(matches!(
            d.with_samples(d.time().to_vec(), values),
            Err(DemonstrationError::NotFinite { sample: 2, .. })
        ));
        let mut values = d.values().clone();
        values[(4, 5)] = 0.2;
        assert!(matches!(
            d.with_samples(d.time().to_vec(), values),
            Err(DemonstrationError::FrameNotConstant { sample: 4, .. })
        ));
        let mut values = d.values().clone();
        values[(1, 3)] = -1e7;
        assert_eq!(
            d.with_samples(d.time().to_vec(), values),
            Err(DemonstrationError::OutOfRange {
                sample: 1,
                column: "right_grip".into(),
                value: -1e7
            })
        );
        // Extra columns and time are not positions: a Unix time stamp is a time.
        let mut time = d.time().to_vec();
        time.iter_mut().for_each(|t| *t += 1.7e9);
        assert!(d.with_samples(time, d.values().clone()).is_ok());
        let short = d.values().rows(0, 2).into_owned();
        assert_eq!(
            d.with_samples(d.time()[..2].to_vec(), short),
            Err(DemonstrationError::TooShort { samples: 2 })
        );
        let columns = d.columns()[1..].to_vec();
        let values = d.values().columns(1, columns.len()).into_owned();
        assert_eq!(
            Demonstration::new("b", columns, d.time().to_vec(), values),
            Err(DemonstrationError::MissingColumn("right_x".into()))
        );
    }
}
