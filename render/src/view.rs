//! Cameras that look at the scene: a posed pinhole ([`ViewCamera`]) and the desktop orbit camera.

use nalgebra::{
    Isometry3, Matrix3, Matrix4, Point3, Rotation3, Translation3, UnitQuaternion, Vector3,
};

use crate::Pinhole;

/// A pinhole camera placed in the world. The view frame is the ROS optical frame: z forward,
/// x right, y down (so a head camera's `*_optical_frame` pose goes here as it is).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ViewCamera {
    /// The camera's optical frame in the world.
    pub world_from_view: Isometry3<f32>,
    /// Intrinsics of the image rendered.
    pub pinhole: Pinhole,
    /// Near clipping distance, metres (default 0.02, the upstream Gazebo head camera's).
    pub near_m: f32,
    /// Far clipping distance, metres (default 50).
    pub far_m: f32,
}

impl ViewCamera {
    /// Default near clipping distance, metres.
    pub const DEFAULT_NEAR_M: f32 = 0.02;
    /// Default far clipping distance, metres.
    pub const DEFAULT_FAR_M: f32 = 50.0;

    /// A camera at `world_from_view` with the default clipping distances.
    pub fn new(world_from_view: Isometry3<f32>, pinhole: Pinhole) -> Self {
        Self {
            world_from_view,
            pinhole,
            near_m: Self::DEFAULT_NEAR_M,
            far_m: Self::DEFAULT_FAR_M,
        }
    }

    /// World points to wgpu clip space.
    pub fn clip_from_world(&self) -> Matrix4<f32> {
        self.pinhole.clip_from_view(self.near_m, self.far_m)
            * self.world_from_view.inverse().to_homogeneous()
    }

    /// The pixel a world point lands on, or `None` behind the camera.
    pub fn project(&self, point_in_world: &Point3<f32>) -> Option<nalgebra::Point2<f32>> {
        self.pinhole
            .project(&self.world_from_view.inverse_transform_point(point_in_world))
    }
}

/// The optical frame at `eye` looking at `target`, with `up` (world) pointing up in the image.
/// Returns `None` when `eye == target` or the view direction is parallel to `up`.
pub fn look_at(eye: Point3<f32>, target: Point3<f32>, up: Vector3<f32>) -> Option<Isometry3<f32>> {
    let forward = nalgebra::Unit::try_new(target - eye, 1e-6)?;
    let right = nalgebra::Unit::try_new(forward.cross(&up), 1e-6)?;
    let down = forward.cross(&right);
    let rotation = Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[
        right.into_inner(),
        down,
        forward.into_inner(),
    ]));
    Some(Isometry3::from_parts(
        Translation3::from(eye.coords),
        UnitQuaternion::from_rotation_matrix(&rotation),
    ))
}

/// The desktop panel's camera: circles `target` at `distance_m`, world z up (Baxter's base frame).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OrbitCamera {
    /// The point looked at, world frame.
    pub target: Point3<f32>,
    /// Distance from the target, metres.
    pub distance_m: f32,
    /// Angle about world z from +x to the eye, radians.
    pub azimuth_rad: f32,
    /// Angle of the eye above the xy plane, radians, kept inside ±85°.
    pub elevation_rad: f32,
}

impl Default for OrbitCamera {
    /// In front of Baxter (which faces +x), a little above its shoulders, 3 m away.
    fn default() -> Self {
        Self {
            target: Point3::new(0.3, 0.0, 0.3),
            distance_m: 3.0,
            azimuth_rad: 0.6,
            elevation_rad: 0.35,
        }
    }
}

impl OrbitCamera {
    const MAX_ELEVATION_RAD: f32 = 85.0 * std::f32::consts::PI / 180.0;
    const MIN_DISTANCE_M: f32 = 0.05;

    /// Turns the camera by mouse drag angles, radians.
    pub fn orbit(&mut self, d_azimuth_rad: f32, d_elevation_rad: f32) {
        if d_azimuth_rad.is_finite() {
            self.azimuth_rad = (self.azimuth_rad + d_azimuth_rad) % std::f32::consts::TAU;
        }
        if d_elevation_rad.is_finite() {
            self.elevation_rad = (self.elevation_rad + d_elevation_rad)
                .clamp(-Self::MAX_ELEVATION_RAD, Self::MAX_ELEVATION_RAD);
        }
    }

    /// Scales the distance (a factor below 1 moves closer); ignores non-positive or NaN factors.
    pub fn zoom(&mut self, factor: f32) {
        if factor.is_finite() && factor > 0.0 {
            self.distance_m = (self.distance_m * factor).max(Self::MIN_DISTANCE_M);
        }
    }

    /// The camera's optical frame in the world.
    pub fn world_from_view(&self) -> Isometry3<f32> {
        let elevation = self
            .elevation_rad
            .clamp(-Self::MAX_ELEVATION_RAD, Self::MAX_ELEVATION_RAD);
        let offset = Vector3::new(
            elevation.cos() * self.azimuth_rad.cos(),
            elevation.cos() * self.azimuth_rad.sin(),
            elevation.sin(),
        ) * self.distance_m.max(Self::MIN_DISTANCE_M);
        // Never degenerate: the elevation is clamped away from the poles and the offset is not zero.
        look_at(self.target + offset, self.target, Vector3::z())
            .unwrap_or_else(|| Isometry3::translation(self.target.x, self.target.y, self.target.z))
    }

    /// The view camera for a viewport of `width` x `height` pixels and `vertical_fov_rad`.
    pub fn view_camera(&self, width: u32, height: u32, vertical_fov_rad: f32) -> ViewCamera {
        let aspect = width.max(1) as f32 / height.max(1) as f32;
        let half_v = (vertical_fov_rad / 2.0).tan();
        let fov = crate::Fov {
            angle_left: -(half_v * aspect).atan(),
            angle_right: (half_v * aspect).atan(),
            angle_up: vertical_fov_rad / 2.0,
            angle_down: -vertical_fov_rad / 2.0,
        };
        ViewCamera::new(self.world_from_view(), fov.to_pinhole(width, height))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn look_at_is_optical() {
        // From +x looking back at the origin with z up: forward is -x, right is +y, down is -z.
        let pose = look_at(Point3::new(2.0, 0.0, 0.0), Point3::origin(), Vector3::z()).unwrap();
        let r = pose.rotation;
        assert!((r * Vector3::z() - Vector3::new(-1.0, 0.0, 0.0)).norm() < 1e-6);
        assert!((r * Vector3::x() - Vector3::new(0.0, 1.0, 0.0)).norm() < 1e-6);
        assert!((r * Vector3::y() - Vector3::new(0.0, 0.0, -1.0)).norm() < 1e-6);
        assert!(look_at(Point3::origin(), Point3::new(0.0, 0.0, 1.0), Vector3::z()).is_none());
    }

    #[test]
    fn orbit_target_projects_to_centre() {
        let mut orbit = OrbitCamera::default();
        orbit.orbit(0.4, 2.0);
        orbit.zoom(0.5);
        assert!(orbit.elevation_rad <= OrbitCamera::MAX_ELEVATION_RAD);
        let cam = orbit.view_camera(200, 100, 1.0);
        let pixel = cam.project(&orbit.target).unwrap();
        assert!(
            (pixel.x - 99.5).abs() < 1e-3 && (pixel.y - 49.5).abs() < 1e-3,
            "{pixel:?}"
        );
    }
}
