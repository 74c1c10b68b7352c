//! Where a Ctrl-drag in the 3D view moves the desk's hand: its arm's target slides in the
//! horizontal plane through the target, under the pointer (Shift: up and down instead), at most
//! [`MAX_METRES_PER_POINT`] for each point dragged and never out of the workspace. A drag in
//! the camera's own plane (as before) sent a target seen from above far below the table.

use embody_render::OrbitCamera;
use embody_robot::Workspace;
use nalgebra::{Point3, Vector3};

/// The farthest a target moves per point dragged: 60 points move it 18 cm at most, whatever the
/// camera (a ray near the horizon meets the plane far away).
pub(super) const MAX_METRES_PER_POINT: f64 = 0.003;

/// A drag in a view: the camera, its vertical field of view and height in points.
pub(super) struct DragView {
    pub(super) camera: OrbitCamera,
    pub(super) fov_rad: f32,
    pub(super) height_points: f32,
}

impl DragView {
    /// How far the target at `at` moves for a drag from `from` to `to` (points from the view's
    /// centre, y down), in the horizontal plane or, `vertical`, up and down.
    pub(super) fn target_move(
        &self,
        from: [f32; 2],
        to: [f32; 2],
        at: Point3<f64>,
        vertical: bool,
        workspace: &Workspace,
    ) -> Vector3<f64> {
        let world_from_view = self.camera.world_from_view().cast::<f64>();
        let eye = Point3::from(world_from_view.translation.vector);
        // Radians (tangent) per point.
        let per_point = 2.0 * f64::from((self.fov_rad / 2.0).tan()) / f64::from(self.height_points);
        let ray = |[x, y]: [f32; 2]| {
            world_from_view.rotation
                * Vector3::new(f64::from(x) * per_point, f64::from(y) * per_point, 1.0)
        };
        let moved = if vertical {
            let depth = (world_from_view.inverse() * at).z.max(0.0);
            Vector3::z() * -f64::from(to[1] - from[1]) * per_point * depth
        } else {
            let on_plane = |d: Vector3<f64>| {
                let t = (at.z - eye.z) / d.z;
                (t.is_finite() && t > 0.0).then(|| eye + d * t)
            };
            match (on_plane(ray(from)), on_plane(ray(to))) {
                (Some(a), Some(b)) => Vector3::new(b.x - a.x, b.y - a.y, 0.0),
                // The pointer above the horizon: the plane is not under it.
                _ => Vector3::zeros(),
            }
        };
        let dragged = f64::from((to[0] - from[0]).hypot(to[1] - from[1]));
        let longest = MAX_METRES_PER_POINT * dragged;
        let moved = if moved.norm() > longest {
            moved.normalize() * longest
        } else {
            moved
        };
        let moved = if moved.iter().all(|v| v.is_finite()) {
            moved
        } else {
            Vector3::zeros()
        };
        workspace.clamp(&(at + moved)) - at
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use embody_robot::CommandLoopConfig;

    fn view(azimuth_rad: f32, elevation_rad: f32) -> DragView {
        DragView {
            camera: OrbitCamera {
                azimuth_rad,
                elevation_rad,
                ..OrbitCamera::default()
            },
            fov_rad: 0.8,
            height_points: 400.0,
        }
    }

    #[test]
    fn a_sixty_point_drag_in_any_orbit_moves_the_target_less_than_30_cm_within_the_workspace() {
        let workspace = CommandLoopConfig::at_rate(100.0).workspace;
        let at = Point3::new(0.65, -0.2, 0.1);
        for azimuth in (0..24).map(|i| i as f32 * 0.2618) {
            for elevation in (-17..=17).map(|i| i as f32 * 0.087) {
                for (dx, dy) in [(60.0, 0.0), (0.0, 60.0), (-42.4, 42.4), (0.0, -60.0)] {
                    for from in [[0.0, 0.0], [150.0, -180.0], [-200.0, 190.0]] {
                        let to = [from[0] + dx, from[1] + dy];
                        for vertical in [false, true] {
                            let moved = view(azimuth, elevation)
                                .target_move(from, to, at, vertical, &workspace);
                            assert!(
                                moved.norm() < 0.3 && workspace.contains(&(at + moved)),
                                "azimuth {azimuth}, elevation {elevation}, drag {dx},{dy} \
                                 from {from:?}: {moved}"
                            );
                            if !vertical {
                                assert_eq!(moved.z, 0.0, "the horizontal plane");
                            }
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn the_target_follows_the_pointer_on_its_plane_and_shift_moves_it_up() {
        let workspace = CommandLoopConfig::at_rate(100.0).workspace;
        // From in front of Baxter (on +x), above: a drag up the screen takes the target away
        // from the camera, towards Baxter (-x).
        let view = view(0.0, 0.6);
        let at = Point3::new(0.65, -0.2, 0.1);
        let away = view.target_move([0.0, 0.0], [0.0, -10.0], at, false, &workspace);
        assert!(away.x < 0.0 && away.x.abs() > 5.0 * away.y.abs(), "{away}");
        let up = view.target_move([0.0, 0.0], [0.0, -10.0], at, true, &workspace);
        assert!(up.z > 0.0 && up.xy().norm() == 0.0, "{up}");
    }
}
