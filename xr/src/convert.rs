//! Between OpenXR's types and Embody's: poses, fields of view, times.

use std::time::{Duration, Instant};

use embody_robot::Pose;
use nalgebra::{Quaternion, Translation3, UnitQuaternion};

/// An OpenXR pose (`base_from_space`) as an isometry in the same frame; `None` when it is not
/// finite or its quaternion is zero (a runtime's garbage must not reach the mapping).
pub(crate) fn pose_from_xr(pose: &openxr::Posef) -> Option<Pose> {
    let p = pose.position;
    let q = pose.orientation;
    let values = [p.x, p.y, p.z, q.x, q.y, q.z, q.w];
    if !values.iter().all(|v| v.is_finite()) {
        return None;
    }
    let quaternion = Quaternion::new(
        f64::from(q.w),
        f64::from(q.x),
        f64::from(q.y),
        f64::from(q.z),
    );
    let rotation = UnitQuaternion::try_new(quaternion, 1e-6)?;
    Some(Pose::from_parts(
        Translation3::new(f64::from(p.x), f64::from(p.y), f64::from(p.z)),
        rotation,
    ))
}

/// An OpenXR field of view as the renderer takes it (the same angle convention).
pub(crate) fn fov_from_xr(fov: &openxr::Fovf) -> embody_render::Fov {
    embody_render::Fov {
        angle_left: fov.angle_left,
        angle_right: fov.angle_right,
        angle_up: fov.angle_up,
        angle_down: fov.angle_down,
    }
}

/// Seconds since the Unix epoch now: what the robot stamps camera frames with.
pub(crate) fn unix_now_secs() -> f64 {
    std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0.0, |d| d.as_secs_f64())
}

/// Seconds from `earlier` to `later`, OpenXR times in nanoseconds.
pub(crate) fn seconds_between(earlier: openxr::Time, later: openxr::Time) -> f64 {
    (later.as_nanos() - earlier.as_nanos()) as f64 * 1e-9
}

/// Converts OpenXR times to the process's monotonic seconds.
pub(crate) struct XrClock {
    origin: Instant,
    convert: bool,
}

impl XrClock {
    /// Seconds from `origin`; `convert` when the runtime has `XR_KHR_convert_timespec_time`.
    pub(crate) fn new(origin: Instant, convert: bool) -> Self {
        Self { origin, convert }
    }

    /// Seconds from now to `time`, when the runtime can say what time it is.
    pub(crate) fn secs_until(
        &self,
        instance: &openxr::Instance,
        time: openxr::Time,
    ) -> Option<f64> {
        if !self.convert {
            return None;
        }
        instance.now().ok().map(|now| seconds_between(now, time))
    }

    /// Seconds from the origin to `time`; without `XR_KHR_convert_timespec_time`, now plus one
    /// display period (when a predicted frame is shown).
    pub(crate) fn secs(
        &self,
        instance: &openxr::Instance,
        time: openxr::Time,
        period: Duration,
    ) -> f64 {
        let now = self.origin.elapsed().as_secs_f64();
        now + self
            .secs_until(instance, time)
            .unwrap_or(period.as_secs_f64())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn posef(position: [f32; 3], orientation: [f32; 4]) -> openxr::Posef {
        let [x, y, z] = position;
        let [qx, qy, qz, qw] = orientation;
        openxr::Posef {
            position: openxr::Vector3f { x, y, z },
            orientation: openxr::Quaternionf {
                x: qx,
                y: qy,
                z: qz,
                w: qw,
            },
        }
    }

    #[test]
    fn poses_convert_and_garbage_is_refused() {
        let half = std::f32::consts::FRAC_1_SQRT_2;
        let pose = pose_from_xr(&posef([0.1, 1.6, -0.3], [0.0, half, 0.0, half])).unwrap();
        assert!((pose.translation.vector.y - 1.6).abs() < 1e-6);
        // A quarter turn about y takes -z (forward) to -x (left).
        let forward = pose.rotation * nalgebra::Vector3::new(0.0, 0.0, -1.0);
        assert!((forward - nalgebra::Vector3::new(-1.0, 0.0, 0.0)).norm() < 1e-6);
        assert!(pose_from_xr(&posef([f32::NAN, 0.0, 0.0], [0.0, 0.0, 0.0, 1.0])).is_none());
        assert!(pose_from_xr(&posef([0.0; 3], [0.0; 4])).is_none());
    }

    #[test]
    fn times_subtract_in_seconds() {
        let a = openxr::Time::from_nanos(1_000_000_000);
        let b = openxr::Time::from_nanos(1_050_000_000);
        assert!((seconds_between(a, b) - 0.05).abs() < 1e-12);
    }
}
