//! Projections: OpenXR-style fields of view and pinhole cameras, in the optical view frame.
//!
//! Every view in this crate is expressed in the **optical frame** of ROS (`*_optical_frame`):
//! x right, y down, z forward. OpenXR's view space (x right, y up, -z forward) is the optical frame
//! turned half a turn about x; [`Fov`] keeps OpenXR's angle convention (up positive, left negative)
//! and converts.

use nalgebra::{Matrix4, Point2, Point3};

use crate::RenderError;

/// The four edge angles of a view, radians from its forward axis, as OpenXR's `XrFovf` gives them:
/// `angle_left` and `angle_down` are negative for a view centred on its axis. May be asymmetric.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fov {
    /// Left edge, radians (negative when the edge is left of forward).
    pub angle_left: f32,
    /// Right edge, radians.
    pub angle_right: f32,
    /// Upper edge, radians.
    pub angle_up: f32,
    /// Lower edge, radians (negative when the edge is below forward).
    pub angle_down: f32,
}

/// Tangents of a [`Fov`]'s edges in the optical frame: `x/z` at the left and right edges, `y/z`
/// at the top and bottom edges (y down, so `top < bottom`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FovTangents {
    /// `x/z` of the left edge.
    pub left: f32,
    /// `x/z` of the right edge.
    pub right: f32,
    /// `y/z` of the top edge (negative for a centred view: y points down).
    pub top: f32,
    /// `y/z` of the bottom edge.
    pub bottom: f32,
}

impl Fov {
    /// A view centred on its axis, `horizontal_rad` wide and `vertical_rad` high.
    pub fn symmetric(horizontal_rad: f32, vertical_rad: f32) -> Self {
        Self {
            angle_left: -horizontal_rad / 2.0,
            angle_right: horizontal_rad / 2.0,
            angle_up: vertical_rad / 2.0,
            angle_down: -vertical_rad / 2.0,
        }
    }

    /// Checks the angles are finite, inside ±90° and ordered (left < right, down < up).
    pub fn validated(self) -> Result<Self, RenderError> {
        let limit = std::f32::consts::FRAC_PI_2;
        let angles = [
            self.angle_left,
            self.angle_right,
            self.angle_up,
            self.angle_down,
        ];
        let ok = angles.iter().all(|a| a.is_finite() && a.abs() < limit)
            && self.angle_left < self.angle_right
            && self.angle_down < self.angle_up;
        if ok {
            Ok(self)
        } else {
            Err(RenderError::InvalidFov {
                left_rad: self.angle_left,
                right_rad: self.angle_right,
                up_rad: self.angle_up,
                down_rad: self.angle_down,
            })
        }
    }

    /// The edges as tangents in the optical frame.
    pub fn tangents(&self) -> FovTangents {
        FovTangents {
            left: self.angle_left.tan(),
            right: self.angle_right.tan(),
            top: -self.angle_up.tan(),
            bottom: -self.angle_down.tan(),
        }
    }

    /// The pinhole camera that renders this view into a `width` x `height` image: the view's
    /// edges fall on the outer edges of the outer pixels.
    pub fn to_pinhole(&self, width: u32, height: u32) -> Pinhole {
        let t = self.tangents();
        let fx = width as f32 / (t.right - t.left);
        let fy = height as f32 / (t.bottom - t.top);
        Pinhole {
            fx,
            fy,
            cx: -0.5 - fx * t.left,
            cy: -0.5 - fy * t.top,
            width,
            height,
        }
    }
}

/// A distortion-free pinhole camera in pixels, ROS/OpenCV convention: pixel `(u, v)` has its
/// centre at integer coordinates, `u = fx * x / z + cx`, `v = fy * y / z + cy` in the optical frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pinhole {
    /// Focal length in x, pixels.
    pub fx: f32,
    /// Focal length in y, pixels.
    pub fy: f32,
    /// Principal point x, pixels.
    pub cx: f32,
    /// Principal point y, pixels.
    pub cy: f32,
    /// Image width, pixels.
    pub width: u32,
    /// Image height, pixels.
    pub height: u32,
}

impl Pinhole {
    /// Checks the numbers can describe a camera.
    pub fn validated(self) -> Result<Self, RenderError> {
        let reason = if ![self.fx, self.fy, self.cx, self.cy]
            .iter()
            .all(|v| v.is_finite())
        {
            Some("not finite")
        } else if self.fx <= 0.0 || self.fy <= 0.0 {
            Some("focal length not positive")
        } else if self.width == 0 || self.height == 0 {
            Some("empty image")
        } else {
            None
        };
        match reason {
            None => Ok(self),
            Some(reason) => Err(RenderError::InvalidIntrinsics {
                fx: self.fx,
                fy: self.fy,
                cx: self.cx,
                cy: self.cy,
                width: self.width,
                height: self.height,
                reason,
            }),
        }
    }

    /// The camera's own field of view: the angles of the outer edges of its outer pixels.
    pub fn fov(&self) -> Fov {
        let (x0, y0) = self.normalized(Point2::new(-0.5, -0.5));
        let (x1, y1) = self.normalized(Point2::new(
            self.width as f32 - 0.5,
            self.height as f32 - 0.5,
        ));
        Fov {
            angle_left: x0.atan(),
            angle_right: x1.atan(),
            angle_up: (-y0).atan(),
            angle_down: (-y1).atan(),
        }
    }

    /// Normalized image coordinates `(x/z, y/z)` of a pixel position.
    pub fn normalized(&self, pixel: Point2<f32>) -> (f32, f32) {
        ((pixel.x - self.cx) / self.fx, (pixel.y - self.cy) / self.fy)
    }

    /// The pixel a point in the optical frame projects to, or `None` behind the camera.
    pub fn project(&self, point_in_view: &Point3<f32>) -> Option<Point2<f32>> {
        (point_in_view.z > 0.0).then(|| {
            Point2::new(
                self.fx * point_in_view.x / point_in_view.z + self.cx,
                self.fy * point_in_view.y / point_in_view.z + self.cy,
            )
        })
    }

    /// The wgpu clip-space transform of the optical frame (depth 0 at `near_m`, 1 at `far_m`),
    /// matching [`Pinhole::project`] pixel for pixel.
    pub fn clip_from_view(&self, near_m: f32, far_m: f32) -> Matrix4<f32> {
        let (w, h) = (self.width as f32, self.height as f32);
        let depth_scale = far_m / (far_m - near_m);
        #[rustfmt::skip]
        let m = Matrix4::new(
            2.0 * self.fx / w, 0.0, 2.0 * (self.cx + 0.5) / w - 1.0, 0.0,
            0.0, -2.0 * self.fy / h, 1.0 - 2.0 * (self.cy + 0.5) / h, 0.0,
            0.0, 0.0, depth_scale, -depth_scale * near_m,
            0.0, 0.0, 1.0, 0.0,
        );
        m
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fov_pinhole_round_trip() {
        let fov = Fov {
            angle_left: -0.9,
            angle_right: 0.7,
            angle_up: 0.8,
            angle_down: -0.6,
        };
        let back = fov.to_pinhole(320, 200).fov();
        for (a, b) in [
            (fov.angle_left, back.angle_left),
            (fov.angle_right, back.angle_right),
            (fov.angle_up, back.angle_up),
            (fov.angle_down, back.angle_down),
        ] {
            assert!((a - b).abs() < 1e-5, "{a} vs {b}");
        }
    }

    #[test]
    fn clip_matches_projection() {
        let cam = Pinhole {
            fx: 500.0,
            fy: 480.0,
            cx: 300.0,
            cy: 210.0,
            width: 640,
            height: 400,
        };
        let p = Point3::new(0.3, -0.2, 2.0);
        let pixel = cam.project(&p).unwrap();
        let clip = cam.clip_from_view(0.1, 10.0) * p.to_homogeneous();
        let ndc = clip.xyz() / clip.w;
        let u = (ndc.x + 1.0) / 2.0 * 640.0 - 0.5;
        let v = (1.0 - ndc.y) / 2.0 * 400.0 - 0.5;
        assert!((u - pixel.x).abs() < 1e-3 && (v - pixel.y).abs() < 1e-3);
        assert!(ndc.z > 0.0 && ndc.z < 1.0);
        let near = cam.clip_from_view(0.1, 10.0) * Point3::new(0.0, 0.0, 0.1).to_homogeneous();
        assert!((near.z / near.w).abs() < 1e-6);
    }

    #[test]
    fn bad_numbers_are_errors() {
        assert!(Fov::symmetric(3.2, 1.0).validated().is_err());
        assert!(Fov::symmetric(f32::NAN, 1.0).validated().is_err());
        assert!(Fov::symmetric(1.5, 1.0).validated().is_ok());
        let cam = Pinhole {
            fx: 0.0,
            fy: 1.0,
            cx: 0.0,
            cy: 0.0,
            width: 1,
            height: 1,
        };
        assert!(cam.validated().is_err());
    }
}
