//! The optimal controller: the hand target that best agrees with every task frame's prediction,
//! each weighted by how consistently the demonstrations kept it.
//!
//! Each frame `i` predicts the hand at `x̂_i + p_i` (its regression mean plus its origin) with
//! covariance `Σ̂_i`; the target minimises `Σ_i (x - x̂_i - p_i)ᵀ W_i (x - x̂_i - p_i)` with
//! `W_i = Σ̂_i⁻¹`, so `x = (Σ W_i)⁻¹ Σ W_i (x̂_i + p_i)`. Where the demonstrations agreed on the
//! path, the hand follows it; where the hand-to-object relation had little variance, it goes to
//! the object.

use nalgebra::{Matrix3, Point3, Vector3};

/// One frame's prediction of the hand.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FramePrediction {
    /// The frame's origin in the base frame (zero for the hand path, `p_o`, `p_f`).
    pub origin: Point3<f64>,
    /// The predicted hand position relative to the origin, `x̂_i`.
    pub relative_mean: Vector3<f64>,
    /// The covariance `Σ̂_i` of that prediction.
    pub covariance: Matrix3<f64>,
}

/// The controller's answer.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HandTarget {
    /// The target hand position in the base frame.
    pub position: Point3<f64>,
    /// The covariance of the fused estimate, `(Σ W_i)⁻¹`.
    pub covariance: Matrix3<f64>,
}

/// Why no target could be computed.
#[derive(Debug, thiserror::Error, PartialEq)]
#[non_exhaustive]
pub enum ControllerError {
    /// A frame's covariance is not positive definite, so it has no precision.
    #[error("frame {frame}: covariance is not positive definite")]
    NotPositiveDefinite {
        /// Index of the frame.
        frame: usize,
    },
    /// No frame was given.
    #[error("no frame predictions to combine")]
    NoFrames,
}

/// Fuses the frames' predictions into one hand target.
pub fn fuse_frames(frames: &[FramePrediction]) -> Result<HandTarget, ControllerError> {
    if frames.is_empty() {
        return Err(ControllerError::NoFrames);
    }
    let mut precision_sum = Matrix3::zeros();
    let mut weighted = Vector3::zeros();
    for (i, frame) in frames.iter().enumerate() {
        let cholesky = frame
            .covariance
            .cholesky()
            .ok_or(ControllerError::NotPositiveDefinite { frame: i })?;
        let precision = cholesky.inverse();
        precision_sum += precision;
        weighted += precision * (frame.relative_mean + frame.origin.coords);
    }
    // A sum of positive definite precisions is positive definite.
    let fused = precision_sum
        .cholesky()
        .ok_or(ControllerError::NotPositiveDefinite { frame: 0 })?;
    Ok(HandTarget {
        position: Point3::from(fused.solve(&weighted)),
        covariance: fused.inverse(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn frame(origin: [f64; 3], mean: [f64; 3], variance: f64) -> FramePrediction {
        FramePrediction {
            origin: Point3::from(origin),
            relative_mean: Vector3::from(mean),
            covariance: Matrix3::identity() * variance,
        }
    }

    #[test]
    fn a_dominant_frame_sets_the_target() {
        let path = frame([0.0; 3], [0.5, -0.2, 0.3], 1e-2);
        let object = frame([0.7, -0.1, -0.05], [0.0, 0.0, 0.01], 1e-8);
        let goal = frame([0.5, -0.6, 0.0], [0.1, 0.3, 0.2], 1e-2);
        let target = fuse_frames(&[path, object, goal]).unwrap();
        let expected = Point3::new(0.7, -0.1, -0.04);
        assert!(
            (target.position - expected).norm() < 1e-5,
            "{}",
            target.position
        );
    }

    #[test]
    fn equal_frames_meet_halfway_and_are_more_certain() {
        let a = frame([0.0; 3], [0.0; 3], 2.0);
        let b = frame([1.0, 0.0, 0.0], [0.0, 2.0, 0.0], 2.0);
        let target = fuse_frames(&[a, b]).unwrap();
        assert!((target.position - Point3::new(0.5, 1.0, 0.0)).norm() < 1e-12);
        assert!((target.covariance - Matrix3::identity()).norm() < 1e-12);
    }

    #[test]
    fn anisotropic_precision_weighs_each_axis() {
        // The path is certain in z only, the object in x and y only.
        let path = FramePrediction {
            covariance: Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, 1e-6)),
            ..frame([0.0; 3], [0.0, 0.0, 0.3], 1.0)
        };
        let object = FramePrediction {
            covariance: Matrix3::from_diagonal(&Vector3::new(1e-6, 1e-6, 1.0)),
            ..frame([0.6, -0.2, 0.0], [0.0; 3], 1.0)
        };
        let p = fuse_frames(&[path, object]).unwrap().position;
        assert!((p - Point3::new(0.6, -0.2, 0.3)).norm() < 1e-5, "{p}");
    }

    #[test]
    fn a_singular_covariance_is_an_error() {
        let bad = frame([0.0; 3], [0.0; 3], 0.0);
        assert_eq!(
            fuse_frames(&[frame([0.0; 3], [0.0; 3], 1.0), bad]),
            Err(ControllerError::NotPositiveDefinite { frame: 1 })
        );
        assert_eq!(fuse_frames(&[]), Err(ControllerError::NoFrames));
    }
}
