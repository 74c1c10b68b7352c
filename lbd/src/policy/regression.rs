//! The hand path of a model for given frame origins: GMR of every frame's relation, fused.

use std::ops::Range;

use nalgebra::{Matrix3, Point3, Vector3};

use super::error::{ReproductionError, check_point};
use crate::controller::{FramePrediction, HandTarget, fuse_frames};
use crate::dataset::DatasetLayout;
use crate::gmm::Gmm;
use crate::gmr::{Gmr, GmrCovariance, GmrError, Prediction};
use crate::model::Model;
use crate::pca::Reduction;
use crate::reduced_gmr::{ReducedGmr, ReducedPrediction};

/// The hand path of a model for given frame origins: the fused target of each arm at any time
/// input. One regression from time gives every arm's frames at once; each arm's target fuses its
/// own.
#[derive(Clone, Debug)]
pub struct TaskRegression {
    path: PathRegression,
    /// Origin of every arm's frames, arm after arm, each arm's hand path (zero) first.
    origins: Vec<Point3<f64>>,
    frames: Vec<FramePrediction>,
    /// Each arm's frames among `frames`.
    arms: Vec<Range<usize>>,
    /// Each arm's target from the last [`Self::targets_at`].
    targets: Vec<HandTarget>,
}

/// Every frame's relative hand position from time: in the mixture's own space, or in a reduced
/// one and mapped back.
#[derive(Clone, Debug)]
#[allow(clippy::large_enum_variant)] // One per task regression, never in a collection.
enum PathRegression {
    Full(Gmr, Prediction),
    Reduced(ReducedGmr, ReducedPrediction),
}

impl PathRegression {
    /// Mean and covariance of the frame columns at `time`.
    fn predict(
        &mut self,
        time: f64,
    ) -> Result<(&nalgebra::DVector<f64>, &nalgebra::DMatrix<f64>), GmrError> {
        match self {
            Self::Full(gmr, out) => {
                gmr.predict(&[time], out)?;
                Ok((out.mean(), out.covariance()))
            }
            Self::Reduced(gmr, out) => {
                gmr.predict(&[time], out)?;
                Ok((out.mean(), out.covariance()))
            }
        }
    }
}

impl TaskRegression {
    /// The regression of every frame's relative hand position on time, for the task frames (after
    /// each arm's hand path, arm after arm) at `origins` in the base frame (`[p_o, p_f]` for
    /// grab-and-place).
    pub fn new(
        gmm: &Gmm,
        layout: &DatasetLayout,
        origins: &[Point3<f64>],
        covariance: GmrCovariance,
    ) -> Result<Self, ReproductionError> {
        let outputs = layout.spatial_columns();
        let path = Gmr::new(gmm, &[layout.time], &outputs, covariance)?;
        let prediction = path.prediction();
        Self::along(PathRegression::Full(path, prediction), layout, origins)
    }

    /// [`Self::new`] for a mixture fitted in a reduced space: the regression runs there and
    /// maps back, with the same frames and shapes.
    pub fn reduced(
        reduction: &Reduction,
        layout: &DatasetLayout,
        origins: &[Point3<f64>],
        covariance: GmrCovariance,
    ) -> Result<Self, ReproductionError> {
        let outputs = layout.spatial_columns();
        let path = ReducedGmr::new(reduction, &[layout.time], &outputs, covariance)?;
        let prediction = path.prediction();
        Self::along(PathRegression::Reduced(path, prediction), layout, origins)
    }

    /// The model's regression: [`Self::reduced`] when it has a reduction, [`Self::new`] when not.
    pub fn of_model(
        model: &Model,
        origins: &[Point3<f64>],
        covariance: GmrCovariance,
    ) -> Result<Self, ReproductionError> {
        match &model.reduction {
            Some(reduction) => Self::reduced(reduction, &model.layout, origins, covariance),
            None => Self::new(&model.gmm, &model.layout, origins, covariance),
        }
    }

    fn along(
        path: PathRegression,
        layout: &DatasetLayout,
        origins: &[Point3<f64>],
    ) -> Result<Self, ReproductionError> {
        let arm_frames: Vec<usize> = (0..layout.arm_count())
            .map(|a| layout.arm_frames(a).len())
            .collect();
        let expected = arm_frames.iter().map(|n| n.saturating_sub(1)).sum();
        if origins.len() != expected {
            return Err(ReproductionError::Origins {
                found: origins.len(),
                expected,
            });
        }
        for o in origins {
            check_point(o, "a frame origin")?;
        }
        let mut given = origins.iter().copied();
        let mut all = Vec::with_capacity(expected + arm_frames.len());
        let mut arms = Vec::with_capacity(arm_frames.len());
        for &n in &arm_frames {
            let first = all.len();
            all.push(Point3::origin());
            all.extend(given.by_ref().take(n.saturating_sub(1)));
            arms.push(first..all.len());
        }
        let frames = all
            .iter()
            .map(|&origin| FramePrediction {
                origin,
                relative_mean: Vector3::zeros(),
                covariance: Matrix3::identity(),
            })
            .collect();
        let resting = HandTarget {
            position: Point3::origin(),
            covariance: Matrix3::identity(),
        };
        Ok(Self {
            path,
            origins: all,
            frames,
            targets: vec![resting; arms.len()],
            arms,
        })
    }

    /// The first arm's fused hand target at time input `time` (a step index of the aligned
    /// demonstrations).
    pub fn target_at(&mut self, time: f64) -> Result<HandTarget, ReproductionError> {
        Ok(self.targets_at(time)?[0])
    }

    /// Every arm's fused hand target at time input `time`, in the task's order of arms.
    pub fn targets_at(&mut self, time: f64) -> Result<&[HandTarget], ReproductionError> {
        let Self {
            path,
            frames,
            arms,
            targets,
            ..
        } = self;
        let (mean, covariance) = path.predict(time)?;
        for (f, frame) in frames.iter_mut().enumerate() {
            let r = 3 * f;
            frame.relative_mean = Vector3::new(mean[r], mean[r + 1], mean[r + 2]);
            frame.covariance = covariance.fixed_view::<3, 3>(r, r).into_owned();
        }
        for (target, range) in targets.iter_mut().zip(arms.iter()) {
            *target = fuse_frames(&frames[range.clone()])?;
        }
        Ok(targets)
    }

    /// Each frame's own prediction of the hand (`x̂_i + p_i`) from the last [`Self::target_at`],
    /// every arm's, arm after arm.
    pub fn frame_predictions(&self) -> impl Iterator<Item = Point3<f64>> + '_ {
        self.frames.iter().map(|f| f.origin + f.relative_mean)
    }

    /// The frame origins, every arm's, arm after arm, each arm's hand path (zero) first.
    pub fn origins(&self) -> &[Point3<f64>] {
        &self.origins
    }

    /// Arm `arm`'s frame origins, its hand path (zero) first.
    ///
    /// # Panics
    /// If the task has no arm `arm`.
    pub fn arm_origins(&self, arm: usize) -> &[Point3<f64>] {
        &self.origins[self.arms[arm].clone()]
    }

    /// Number of arms.
    pub fn arm_count(&self) -> usize {
        self.arms.len()
    }
}
