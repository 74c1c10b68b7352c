//! One demonstration of a task, as a table of named columns sampled in time.

use nalgebra::{DMatrix, Point3, UnitQuaternion};

use super::layout::Layout;
use super::rules::{DemonstrationError, MIN_SAMPLES, TIME_COLUMN, VALUE_LIMIT};
use super::validation::validate;
use crate::task::Task;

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
    /// the branch the learning works on ([`crate::OrientationForm::to_reference_branch`]).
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
        validate(&time, &columns, &values, &layout)?;
        Ok(Self {
            name,
            columns,
            time,
            values,
            layout,
        })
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
mod tests {
    use super::*;

    use crate::demonstration::fixtures::{line_demo, oriented_task};
    use crate::demonstration::rules::MAX_GAP_STEPS;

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
        // Pointing down is a half turn about y: qy = 1, on the same sign in every sample.
        assert_eq!(demo.values().column(4).as_slice(), [1.0; 4]);
        assert!(
            demo.arm_orientation(0, 1)
                .unwrap()
                .angle_to(&grasp_reference())
                < 1e-12
        );
        assert_eq!(d.arm_orientation(0, 1), None);
        values[(2, 4)] = 0.9;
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
        // A stamp beyond the limit, a step far past a gap's, a stamp out of place.
        let step = d.time()[1] - d.time()[0];
        let mut time = d.time().to_vec();
        time[4] = 1e300;
        assert!(matches!(
            d.with_samples(time, d.values().clone()),
            Err(DemonstrationError::TimeOutOfRange { sample: 4, .. })
        ));
        let mut time = d.time().to_vec();
        time[4] = time[3] + step * (MAX_GAP_STEPS + 1.0);
        assert!(matches!(
            d.with_samples(time, d.values().clone()),
            Err(DemonstrationError::TimeStep { sample: 4, .. })
        ));
        let mut time = d.time().to_vec();
        time[4] = time[3] + step * (MAX_GAP_STEPS - 1.0);
        assert!(d.with_samples(time, d.values().clone()).is_ok(), "a gap");
        let mut time = d.time().to_vec();
        time[2] = time[1] + step * 0.1;
        assert!(matches!(
            d.with_samples(time, d.values().clone()),
            Err(DemonstrationError::TimeStep { sample: 2, .. })
        ));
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
