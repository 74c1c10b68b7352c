//! A real camera's intrinsics: a pinhole plus plumb_bob lens distortion, as in `sensor_msgs/CameraInfo`.

use nalgebra::Vector2;

use crate::{Pinhole, RenderError};

/// The plumb_bob (Brown–Conrady) distortion model of ROS: radial `k1 k2 k3`, tangential `p1 p2`,
/// in `CameraInfo`'s order `D = [k1, k2, p1, p2, k3]`. All zero means no distortion.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PlumbBob {
    /// Radial coefficient of r².
    pub k1: f32,
    /// Radial coefficient of r⁴.
    pub k2: f32,
    /// First tangential coefficient.
    pub p1: f32,
    /// Second tangential coefficient.
    pub p2: f32,
    /// Radial coefficient of r⁶.
    pub k3: f32,
}

impl PlumbBob {
    /// From `CameraInfo.D` in its order `[k1, k2, p1, p2, k3]`.
    pub fn from_ros(d: [f32; 5]) -> Self {
        let [k1, k2, p1, p2, k3] = d;
        Self { k1, k2, p1, p2, k3 }
    }

    /// Where the lens puts an ideal (undistorted) normalized point; the same formula the
    /// camera plane shader evaluates per pixel.
    pub fn distort(&self, ideal: Vector2<f32>) -> Vector2<f32> {
        let Self { k1, k2, p1, p2, k3 } = *self;
        let (x, y) = (ideal.x, ideal.y);
        let r2 = x * x + y * y;
        let radial = 1.0 + r2 * (k1 + r2 * (k2 + r2 * k3));
        Vector2::new(
            x * radial + 2.0 * p1 * x * y + p2 * (r2 + 2.0 * x * x),
            y * radial + p1 * (r2 + 2.0 * y * y) + 2.0 * p2 * x * y,
        )
    }

    /// The ideal normalized point that the lens maps to `distorted`, by fixed-point iteration as
    /// OpenCV's `undistortPoints` does; good for the mild distortion of real lenses.
    pub fn undistort(&self, distorted: Vector2<f32>) -> Vector2<f32> {
        let mut ideal = distorted;
        for _ in 0..20 {
            let error = self.distort(ideal) - distorted;
            ideal -= error;
        }
        ideal
    }
}

/// A camera as `sensor_msgs/CameraInfo` describes it: pinhole intrinsics of the image as sent
/// plus plumb_bob distortion. The ROS layer fills it from `K` (fx, fy, cx, cy), `width`, `height`
/// and `D`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CameraIntrinsics {
    /// Focal lengths, principal point and image size, pixels.
    pub pinhole: Pinhole,
    /// Lens distortion.
    pub distortion: PlumbBob,
}

impl CameraIntrinsics {
    /// A distortion-free camera; fails on non-finite or non-positive numbers.
    pub fn new(
        fx: f32,
        fy: f32,
        cx: f32,
        cy: f32,
        width: u32,
        height: u32,
    ) -> Result<Self, RenderError> {
        let pinhole = Pinhole {
            fx,
            fy,
            cx,
            cy,
            width,
            height,
        }
        .validated()?;
        Ok(Self {
            pinhole,
            distortion: PlumbBob::default(),
        })
    }

    /// The same camera with lens distortion; fails on non-finite coefficients.
    pub fn with_distortion(self, distortion: PlumbBob) -> Result<Self, RenderError> {
        let PlumbBob { k1, k2, p1, p2, k3 } = distortion;
        if [k1, k2, p1, p2, k3].iter().all(|k| k.is_finite()) {
            Ok(Self { distortion, ..self })
        } else {
            Err(RenderError::InvalidIntrinsics {
                fx: self.pinhole.fx,
                fy: self.pinhole.fy,
                cx: self.pinhole.cx,
                cy: self.pinhole.cy,
                width: self.pinhole.width,
                height: self.pinhole.height,
                reason: "distortion coefficient not finite",
            })
        }
    }

    /// The simulated head camera: 640x400 (the size Baxter's head camera publishes by default)
    /// with the horizontal field of view of the upstream Gazebo model (1.3962634 rad), square
    /// pixels, centred, no distortion.
    pub fn baxter_head_camera() -> Self {
        const HORIZONTAL_FOV_RAD: f32 = 1.396_263_4;
        let f = 320.0 / (HORIZONTAL_FOV_RAD / 2.0).tan();
        Self {
            pinhole: Pinhole {
                fx: f,
                fy: f,
                cx: 319.5,
                cy: 199.5,
                width: 640,
                height: 400,
            },
            distortion: PlumbBob::default(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn undistort_inverts_distort() {
        let lens = PlumbBob::from_ros([-0.28, 0.07, 0.001, -0.0005, 0.0]);
        for p in [
            Vector2::new(0.0, 0.0),
            Vector2::new(0.4, -0.3),
            Vector2::new(-0.6, 0.35),
        ] {
            let back = lens.undistort(lens.distort(p));
            assert!((back - p).norm() < 1e-5, "{p:?} -> {back:?}");
        }
    }

    #[test]
    fn no_distortion_is_identity() {
        let p = Vector2::new(0.3, -0.7);
        assert_eq!(PlumbBob::default().distort(p), p);
    }

    #[test]
    fn nan_coefficients_are_rejected() {
        let cam = CameraIntrinsics::new(500.0, 500.0, 320.0, 200.0, 640, 400).unwrap();
        assert!(
            cam.with_distortion(PlumbBob::from_ros([f32::NAN, 0.0, 0.0, 0.0, 0.0]))
                .is_err()
        );
        assert!(CameraIntrinsics::new(500.0, 500.0, f32::INFINITY, 200.0, 640, 400).is_err());
    }
}
