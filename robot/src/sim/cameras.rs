//! The simulated Baxter's Xtion, as the thesis had it: an ASUS Xtion on top of Baxter's head,
//! panning with it and tilted down at the table. Its mount and calibration live here so that the
//! simulated detections (this crate) and the rendered images (the app) agree on what it sees.

use nalgebra::{Point2, Point3, Quaternion, Rotation3, Translation3, UnitQuaternion, Vector3};

use crate::{Baxter, CameraInfo, Pose};

/// The Xtion's name among the simulator's cameras.
pub const XTION_CAMERA: &str = "xtion";

/// The frame the Xtion's images are in (the openni driver's colour optical frame).
pub const XTION_FRAME: &str = "camera_rgb_optical_frame";

/// Image size of the Xtion's colour stream as the thesis used it (VGA).
const XTION_IMAGE_PX: (u32, u32) = (640, 480);

/// The Xtion PRO LIVE's field of view, horizontal and vertical, degrees (ASUS's product
/// specification: 58° H, 45° V, 70° D).
const XTION_FOV_DEG: (f64, f64) = (58.0, 45.0);

/// Where the Xtion's lens sits on Baxter's `head` link, metres: on a bracket over the head's top
/// (0.11 m above the link in Embody's URDF), reaching forward past the screen: looking 74.5
/// degrees down from over the head's front edge (0.06 m), the Xtion saw only the back of the
/// screen and the head.
const XTION_LENS_IN_HEAD_M: [f64; 3] = [0.2, 0.0, 0.15];

/// The rotation of the tf `base -> map` that the thesis published for `find_object_2d`
/// (quaternion x 0, y 0.605297, z 0, w 0.796): 74.5 degrees about y, which pitches a camera's
/// forward axis (x in a ROS camera link) down by 74.5 degrees.
pub fn thesis_xtion_rotation() -> UnitQuaternion<f64> {
    UnitQuaternion::from_quaternion(Quaternion::new(0.796, 0.0, 0.605297, 0.0))
}

/// A camera that rides on Baxter's head: where its optical frame (z forward, x right, y down)
/// sits on the `head` link, and its calibration.
#[derive(Clone, Debug, PartialEq)]
pub struct HeadMountedCamera {
    /// The camera's optical frame in the `head` link's frame.
    pub optical_in_head: Pose,
    /// Its pinhole calibration (no distortion).
    pub info: CameraInfo,
}

impl HeadMountedCamera {
    /// The thesis's Xtion: 640x480 with the Xtion's 58 x 45 degree field of view, on top of the
    /// head, turned as the thesis's tf turns its camera (74.5 degrees down, no roll or yaw), so
    /// that at head pan 0 it sees the default table from its near edge (0.4 m ahead of the base)
    /// to 1.07 m out, and the floor below that edge. The tf's translation (0.250, 0.08, 0.075) m puts the camera inside Baxter's
    /// torso, so the lens sits on the head instead; the detections still use the thesis's tf.
    pub fn xtion() -> Self {
        let [x, y, z] = XTION_LENS_IN_HEAD_M;
        let link_in_head = Pose::from_parts(Translation3::new(x, y, z), thesis_xtion_rotation());
        Self {
            optical_in_head: link_in_head * optical_in_camera_link(),
            info: pinhole_of_fov(XTION_IMAGE_PX, XTION_FOV_DEG),
        }
    }

    /// The optical frame in Baxter's base frame at head pan `pan` (radians).
    pub fn optical_in_base(&self, baxter: &Baxter, pan: f64) -> Pose {
        baxter.head_in_base(pan) * self.optical_in_head
    }

    /// Where a point lands on the image plane (pixel centres at integers, ROS's convention), or
    /// `None` when it is not in front of the camera; the pixel may be outside the image.
    pub fn project(
        &self,
        optical_in_base: &Pose,
        point_in_base: &Point3<f64>,
    ) -> Option<Point2<f64>> {
        let p = optical_in_base.inverse_transform_point(point_in_base);
        if p.z <= 0.0 {
            return None;
        }
        let k = &self.info.k;
        Some(Point2::new(
            k[0] * p.x / p.z + k[2],
            k[4] * p.y / p.z + k[5],
        ))
    }

    /// Whether `pixel` is inside the image (which spans half a pixel beyond the outer centres).
    pub fn is_in_image(&self, pixel: &Point2<f64>) -> bool {
        let inside = |v: f64, size: u32| -0.5 <= v && v < f64::from(size) - 0.5;
        inside(pixel.x, self.info.width) && inside(pixel.y, self.info.height)
    }

    /// Whether the camera sees `point_in_base`: it projects into the image from in front
    /// (occlusion is not considered).
    pub fn sees(&self, optical_in_base: &Pose, point_in_base: &Point3<f64>) -> bool {
        self.project(optical_in_base, point_in_base)
            .is_some_and(|pixel| self.is_in_image(&pixel))
    }
}

/// A ROS camera link (x forward, y left, z up) to its optical frame (z forward, x right, y down).
fn optical_in_camera_link() -> Pose {
    let columns = [-Vector3::y(), -Vector3::z(), Vector3::x()];
    let rotation = Rotation3::from_matrix_unchecked(nalgebra::Matrix3::from_columns(&columns));
    Pose::from_parts(
        Translation3::identity(),
        UnitQuaternion::from_rotation_matrix(&rotation),
    )
}

/// A centred, distortion-free pinhole whose image edges (the outer edges of the outer pixels)
/// span `fov_deg` (horizontal, vertical).
fn pinhole_of_fov((width, height): (u32, u32), (h_deg, v_deg): (f64, f64)) -> CameraInfo {
    let half_w = f64::from(width) / 2.0;
    let half_h = f64::from(height) / 2.0;
    let fx = half_w / (h_deg.to_radians() / 2.0).tan();
    let fy = half_h / (v_deg.to_radians() / 2.0).tan();
    let (cx, cy) = (half_w - 0.5, half_h - 0.5);
    CameraInfo {
        width,
        height,
        k: [fx, 0.0, cx, 0.0, fy, cy, 0.0, 0.0, 1.0],
        distortion_model: "plumb_bob".to_owned(),
        d: vec![0.0; 5],
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::SceneConfig;

    #[test]
    fn the_xtion_has_its_field_of_view_and_looks_down_ahead() {
        let xtion = HeadMountedCamera::xtion();
        let k = &xtion.info.k;
        let h = 2.0 * (320.0 / k[0]).atan();
        let v = 2.0 * (240.0 / k[4]).atan();
        assert!((h.to_degrees() - 58.0).abs() < 1e-9, "{}", h.to_degrees());
        assert!((v.to_degrees() - 45.0).abs() < 1e-9, "{}", v.to_degrees());
        let baxter = Baxter::embedded().unwrap();
        let optical = xtion.optical_in_base(&baxter, 0.0);
        let forward = optical.rotation * Vector3::z();
        let pitch_down = (-forward.z).asin().to_degrees();
        assert!(
            (pitch_down - 74.5).abs() < 0.1,
            "pitched {pitch_down} degrees down"
        );
        assert!(forward.x > 0.0 && forward.y.abs() < 1e-9, "{forward}");
        assert!(
            (optical.rotation * Vector3::x()).y < -0.99,
            "image right is the robot's right"
        );
        // It rides on the head: panning left turns its view to the left.
        let panned = xtion.optical_in_base(&baxter, 0.5).rotation * Vector3::z();
        assert!(panned.y > 0.1, "{panned}");
    }

    #[test]
    fn the_default_and_sample_scenes_are_in_the_xtions_view_at_head_pan_zero() {
        let sample = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../assets/scenes/clear-table.toml");
        for scene in [
            SceneConfig::default(),
            SceneConfig::from_toml_file(&sample).unwrap(),
        ] {
            assert_all_in_view(&scene.initial_state());
        }
    }

    /// Every corner of every object and of the container projects into the Xtion's image.
    fn assert_all_in_view(scene: &crate::SceneState) {
        let baxter = Baxter::embedded().unwrap();
        let xtion = HeadMountedCamera::xtion();
        let optical = xtion.optical_in_base(&baxter, 0.0);
        let corners = |centre: Point3<f64>, size: Vector3<f64>| {
            (0..8).map(move |i| {
                let sign = |bit: usize| if i & bit == 0 { -0.5 } else { 0.5 };
                centre + Vector3::new(sign(1) * size.x, sign(2) * size.y, sign(4) * size.z)
            })
        };
        let c = &scene.container;
        let container_centre =
            c.bottom_center_in_base + Vector3::new(0.0, 0.0, c.outer_size.z / 2.0);
        let boxes = scene
            .objects
            .iter()
            .map(|o| (o.centre(), o.size))
            .chain([(container_centre, c.outer_size)]);
        for (centre, size) in boxes {
            for corner in corners(centre, size) {
                let pixel = xtion.project(&optical, &corner);
                assert!(xtion.sees(&optical, &corner), "{corner} at {pixel:?}");
            }
        }
    }

    #[test]
    fn points_behind_or_beside_the_xtion_are_not_seen() {
        let baxter = Baxter::embedded().unwrap();
        let xtion = HeadMountedCamera::xtion();
        let optical = xtion.optical_in_base(&baxter, 0.0);
        let behind = optical * Point3::new(0.0, 0.0, -1.0);
        assert!(!xtion.sees(&optical, &behind));
        assert!(
            !xtion.sees(&optical, &Point3::new(0.65, 1.0, -0.2)),
            "far left"
        );
        // The default table top, along the middle: seen from its near edge to 1.07 m out.
        for (x, seen) in [(0.4, true), (1.06, true), (1.08, false)] {
            let point = Point3::new(x, 0.0, -0.2);
            assert_eq!(xtion.sees(&optical, &point), seen, "{point}");
        }
    }
}
