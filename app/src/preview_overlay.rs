//! The preview in the headset: each arm's preview posture drawn translucent over the camera
//! image the headset shows, as that camera (the sim's Xtion or Baxter's head camera) sees it,
//! so the operator sees where a grip press would put the arm before it moves.

use embody_render::{CameraIntrinsics, SceneCamera, SceneRenderer};
use embody_robot::{
    ArmPreview, Baxter, BaxterCamera, HeadMountedCamera, RobotState, Side, XTION_FRAME,
};
use image::RgbaImage;
use nalgebra::Isometry3;

use crate::robot_scene::{RobotScene, camera_optical_in_base, xtion_optical_in_base};

/// Draws previews over camera images on a device of its own.
pub struct PreviewOverlay {
    device: wgpu::Device,
    queue: wgpu::Queue,
    renderer: SceneRenderer,
    robot: RobotScene,
    baxter: Baxter,
    xtion: HeadMountedCamera,
    /// The camera of the last image's intrinsics, made again when they change.
    camera: Option<(CameraIntrinsics, SceneCamera)>,
    /// sRGB byte to linear light.
    to_linear: [f32; 256],
}

impl PreviewOverlay {
    /// Uploads `baxter`'s visuals to `device`.
    pub fn new(device: wgpu::Device, queue: wgpu::Queue, baxter: &Baxter) -> Self {
        let mut renderer =
            SceneRenderer::new(&device, embody_render::OffscreenTarget::COLOR_FORMAT);
        let robot = RobotScene::new(&device, &mut renderer, baxter);
        Self {
            device,
            queue,
            renderer,
            robot,
            baxter: baxter.clone(),
            xtion: HeadMountedCamera::xtion(),
            camera: None,
            to_linear: std::array::from_fn(|v| srgb_to_linear(v as f32 / 255.0)),
        }
    }

    /// Draws each preview's arm, in its colour, into `image` (sRGB, as decoded, of a camera
    /// with `intrinsics` whose frame is `frame_id`), the rest of the robot at `state`. Returns
    /// whether it drew: nothing is drawn without a preview, or for a camera whose place on the
    /// robot is not known.
    pub fn draw(
        &mut self,
        image: &mut RgbaImage,
        intrinsics: &CameraIntrinsics,
        frame_id: &str,
        state: &RobotState,
        previews: &[Option<ArmPreview>; 2],
    ) -> anyhow::Result<bool> {
        let Some(optical) = self.optical_in_base(frame_id, state) else {
            return Ok(false);
        };
        let mut scene = embody_render::Scene::default();
        for side in Side::BOTH {
            if let Some(preview) = &previews[side as usize] {
                scene.translucent.extend(self.robot.arm_at(
                    &self.baxter,
                    state,
                    side,
                    &preview.joints,
                    crate::theme::preview(preview),
                ));
            }
        }
        if scene.translucent.is_empty() {
            return Ok(false);
        }
        let camera = match &mut self.camera {
            Some((made_for, camera)) if made_for == intrinsics => camera,
            slot => {
                let mut camera =
                    SceneCamera::new(&self.device, &self.renderer, "preview overlay", *intrinsics);
                camera.background = wgpu::Color::TRANSPARENT;
                &mut slot.insert((*intrinsics, camera)).1
            }
        };
        // Premultiplied: the translucent pass blends onto a transparent background.
        let overlay =
            camera.render_rgba(&self.device, &self.queue, &self.renderer, &optical, &scene)?;
        if overlay.dimensions() != image.dimensions() {
            anyhow::bail!(
                "the camera's calibration is {:?} pixels, its image {:?}",
                overlay.dimensions(),
                image.dimensions()
            );
        }
        for (pixel, over) in image.pixels_mut().zip(overlay.pixels()) {
            let alpha = over[3] as f32 / 255.0;
            if alpha == 0.0 {
                continue;
            }
            for c in 0..3 {
                let under = self.to_linear[pixel[c] as usize];
                let linear = self.to_linear[over[c] as usize] + (1.0 - alpha) * under;
                pixel[c] = (linear_to_srgb(linear) * 255.0).round().clamp(0.0, 255.0) as u8;
            }
        }
        Ok(true)
    }

    /// Where the camera of `frame_id` is, at `state`: the Xtion, or one of Baxter's own
    /// (its frame id is its name).
    fn optical_in_base(&self, frame_id: &str, state: &RobotState) -> Option<Isometry3<f32>> {
        if frame_id == XTION_FRAME {
            return Some(xtion_optical_in_base(
                &self.xtion,
                &self.baxter,
                state.head.pan,
            ));
        }
        let camera = BaxterCamera::ALL
            .into_iter()
            .find(|c| c.name() == frame_id)?;
        camera_optical_in_base(&self.baxter, state, camera)
    }
}

fn srgb_to_linear(v: f32) -> f32 {
    if v <= 0.04045 {
        v / 12.92
    } else {
        ((v + 0.055) / 1.055).powf(2.4)
    }
}

fn linear_to_srgb(v: f32) -> f32 {
    if v <= 0.003_130_8 {
        v * 12.92
    } else {
        1.055 * v.powf(1.0 / 2.4) - 0.055
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use embody_robot::{ArmIk, IkConfig, IkTarget, PreviewTarget, Reach};
    use nalgebra::Point3;

    const HEAD_CAMERA: &str = BaxterCamera::Head.name();

    /// The right arm reaching over the table in front of Baxter, in sight of his cameras.
    fn preview(baxter: &Baxter) -> ArmPreview {
        let over_the_table = Point3::new(0.75, -0.25, 0.0);
        let mut ik = ArmIk::new(baxter.arm(Side::Right).clone(), IkConfig::default());
        let neutral = Baxter::neutral(Side::Right);
        let joints = ik
            .solve(&IkTarget::Position(over_the_table), &neutral, &neutral)
            .unwrap()
            .joints;
        ArmPreview {
            target: PreviewTarget {
                endpoint_in_base: baxter.endpoint_in_base(Side::Right, &joints),
                outside_workspace: false,
            },
            joints,
            reach: Reach::Reached {
                position_error_m: 0.0,
                orientation_error_rad: 0.0,
            },
            travel_secs: 0.0,
        }
    }

    #[test]
    fn a_preview_tints_the_head_camera_image_where_its_arm_is_and_nowhere_else() {
        let Some(gpu) = embody_render::testing::device("preview overlay") else {
            return;
        };
        let baxter = Baxter::embedded().unwrap();
        let mut overlay = PreviewOverlay::new(gpu.device.clone(), gpu.queue.clone(), &baxter);
        let intrinsics = CameraIntrinsics::baxter_head_camera();
        let (w, h) = (intrinsics.pinhole.width, intrinsics.pinhole.height);
        let grey = RgbaImage::from_pixel(w, h, image::Rgba([128, 128, 128, 255]));
        let state = RobotState::at_rest(&baxter, 0.0);
        let previews = [None, Some(preview(&baxter))];
        let mut image = grey.clone();
        assert!(
            overlay
                .draw(&mut image, &intrinsics, HEAD_CAMERA, &state, &previews)
                .unwrap()
        );
        let tinted: Vec<_> = image
            .enumerate_pixels()
            .zip(grey.pixels())
            .filter(|((.., a), b)| a != b)
            .map(|((u, _, a), _)| (u, *a))
            .collect();
        // The right arm over the table, on the image's right: the camera looks the way Baxter
        // faces.
        let share = tinted.len() as f64 / (w * h) as f64;
        assert!((0.01..0.5).contains(&share), "{share} of the image tinted");
        let right = tinted.iter().filter(|(u, _)| *u >= w / 2).count();
        assert!(
            right * 2 > tinted.len(),
            "{right} of {} on the right",
            tinted.len()
        );
        // The preview's blue over grey: blue above red wherever it is drawn.
        assert!(tinted.iter().all(|(_, p)| p[2] > p[0]), "{:?}", tinted[0]);
        // A camera whose place is not known is left as it is.
        let mut unknown = grey.clone();
        let drawn = overlay.draw(&mut unknown, &intrinsics, "hand_camera", &state, &previews);
        assert!(!drawn.unwrap());
        assert_eq!(unknown, grey);
        assert!(
            !overlay
                .draw(&mut unknown, &intrinsics, HEAD_CAMERA, &state, &[None; 2])
                .unwrap(),
            "no preview, nothing drawn"
        );
    }
}
