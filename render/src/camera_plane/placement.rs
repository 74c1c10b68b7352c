//! Where the camera plane sits in an eye's view, and which part of the image each corner shows.

use nalgebra::{Point2, Point3, UnitQuaternion, Vector3};

use crate::{CameraIntrinsics, Fov};

/// How big the camera image appears.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum PlaneMode {
    /// Stretched over the eye's whole field of view (the thesis's placement).
    #[default]
    Fill,
    /// At the camera's own angular size (from its intrinsics), so objects look their real size.
    TrueScale,
}

/// One corner of the plane: where it is in the eye's optical frame, and the ideal (undistorted)
/// normalized camera coordinates `(x/z, y/z)` it shows.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlaneCorner {
    /// Position in the eye's optical frame (z forward, x right, y down), metres.
    pub in_view: Point3<f32>,
    /// Undistorted normalized camera coordinates shown there.
    pub normalized: Point2<f32>,
}

/// The plane's corners in triangle-strip order: top-left, bottom-left, top-right, bottom-right.
///
/// The plane is `distance_m` in front of the eye, facing it, then turned about the eye's vertical
/// axis by `pan_offset_rad` (capture-time head pan minus the current head yaw, positive to the
/// left): that keeps the image where the robot's head was pointing when it took it.
pub fn plane_corners(
    mode: PlaneMode,
    eye_fov: &Fov,
    intrinsics: &CameraIntrinsics,
    distance_m: f32,
    pan_offset_rad: f32,
) -> [PlaneCorner; 4] {
    let cam = &intrinsics.pinhole;
    // The image covers the outer edges of its outer pixels.
    let (x0, y0) = cam.normalized(Point2::new(-0.5, -0.5));
    let (x1, y1) = cam.normalized(Point2::new(cam.width as f32 - 0.5, cam.height as f32 - 0.5));
    let (left, right, top, bottom) = match mode {
        PlaneMode::Fill => {
            let t = eye_fov.tangents();
            (t.left, t.right, t.top, t.bottom)
        }
        PlaneMode::TrueScale => (x0, x1, y0, y1),
    };
    // Up in the optical frame is -y; a left (positive) pan turns forward towards -x.
    let view_from_plane = UnitQuaternion::from_axis_angle(&-Vector3::y_axis(), pan_offset_rad);
    let corner = |tx: f32, ty: f32, nx: f32, ny: f32| PlaneCorner {
        in_view: view_from_plane * Point3::new(tx * distance_m, ty * distance_m, distance_m),
        normalized: Point2::new(nx, ny),
    };
    [
        corner(left, top, x0, y0),
        corner(left, bottom, x0, y1),
        corner(right, top, x1, y0),
        corner(right, bottom, x1, y1),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    fn camera() -> CameraIntrinsics {
        CameraIntrinsics::new(400.0, 400.0, 319.5, 199.5, 640, 400).unwrap()
    }

    #[test]
    fn true_scale_matches_camera_angles() {
        let corners = plane_corners(
            PlaneMode::TrueScale,
            &Fov::symmetric(1.6, 1.6),
            &camera(),
            2.0,
            0.0,
        );
        // 640 px at fx 400: tan of the half-width is 0.8.
        assert!((corners[0].in_view.x / corners[0].in_view.z + 0.8).abs() < 1e-6);
        assert!((corners[3].in_view.y / corners[3].in_view.z - 0.5).abs() < 1e-6);
        assert_eq!(corners[0].normalized, Point2::new(-0.8, -0.5));
    }

    #[test]
    fn left_pan_moves_plane_left() {
        let corners = plane_corners(
            PlaneMode::Fill,
            &Fov::symmetric(1.0, 1.0),
            &camera(),
            1.0,
            0.3,
        );
        let centre = (corners[0].in_view.coords + corners[3].in_view.coords) / 2.0;
        assert!(
            (centre.x / centre.z + 0.3_f32.tan()).abs() < 1e-5,
            "{centre:?}"
        );
    }
}
