//! The head-up status: a row of lights, head-locked below the centre of each eye's view, at the
//! same angles in both eyes (so at infinity, like the camera plane). From the left: left arm
//! streaming (green), left target unreachable (red), right arm streaming, right unreachable,
//! recording (red), then what drives each arm, left and right (blue: a controller, white: a
//! bare hand); beside them a bar per stage of the operator's path ([`HUD_STAGES`]), one
//! above the other, each as long as the stage's median latency (full at 0.5 s; green under
//! 0.1 s, amber under 0.25 s, red beyond).

use std::time::Duration;

use embody_render::{Fov, StripPipeline, Uniform, UniformLayout};
use embody_robot::{ArmPreview, ArmTeleopStatus, Reach};

use crate::hands::ArmInput;

/// What the head-up status shows; the app fills it from the workstation's status.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct HudStatus {
    /// Each arm (left, right) is streaming targets.
    pub streaming: [bool; 2],
    /// Each arm's target is out of reach.
    pub unreachable: [bool; 2],
    /// A demonstration is being recorded.
    pub recording: bool,
    /// Each stage's median latency, in the order of [`HUD_STAGES`]; `None` when unknown.
    pub latency: [Option<Duration>; HUD_STAGES.len()],
}

/// The stages the head-up status has a bar for, top to bottom.
pub const HUD_STAGES: [&str; 5] = [
    "input age",
    "input to IK",
    "IK to wire",
    "command to arm",
    "camera to headset shown",
];

impl HudStatus {
    /// From the teleoperator's per-arm status, the command loop's reach and the previews of
    /// the arms not streaming (an arm's red light: its target or its preview is out of reach),
    /// with each stage's `latency` ([`HUD_STAGES`]).
    pub fn from_teleop(
        arms: &[ArmTeleopStatus; 2],
        reach: &[Reach; 2],
        previews: &[Option<ArmPreview>; 2],
        recording: bool,
        latency: [Option<Duration>; HUD_STAGES.len()],
    ) -> Self {
        Self {
            streaming: arms.map(|a| a.streaming),
            unreachable: std::array::from_fn(|i| {
                matches!(reach[i], Reach::Unreachable { .. })
                    || previews[i].is_some_and(|p| !p.reachable())
            }),
            recording,
            latency,
        }
    }
}

const MAX_RECTS: usize = 20;
/// Lag at which the bar is full.
const FULL_LAG_SECS: f32 = 0.5;

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct HudUniform {
    rects: [[f32; 4]; MAX_RECTS],
    colors: [[f32; 4]; MAX_RECTS],
}

/// One rectangle in NDC (x0, y0, x1, y1, y up) and its linear colour.
pub(crate) type HudRect = ([f32; 4], [f32; 4]);

const OFF: [f32; 4] = [0.08, 0.08, 0.08, 0.85];
const GREEN: [f32; 4] = [0.05, 0.75, 0.1, 1.0];
const AMBER: [f32; 4] = [0.9, 0.5, 0.0, 1.0];
const RED: [f32; 4] = [0.85, 0.05, 0.05, 1.0];
const BLUE: [f32; 4] = [0.1, 0.3, 0.9, 1.0];
const WHITE: [f32; 4] = [0.9, 0.9, 0.9, 1.0];

/// The rectangles for `status` in an eye of field of view `fov`, with what is `driving` each
/// arm. Placed by angle: a light is
/// 0.04 (tangent) wide, the row sits 0.3 below the view's axis, starting 0.3 left of it.
pub(crate) fn hud_rects(
    status: &HudStatus,
    driving: [Option<ArmInput>; 2],
    fov: &Fov,
) -> Vec<HudRect> {
    let (l, r) = (fov.angle_left.tan(), fov.angle_right.tan());
    let (d, u) = (fov.angle_down.tan(), fov.angle_up.tan());
    let ndc = |tx: f32, ty: f32| {
        [
            (2.0 * tx - (r + l)) / (r - l),
            (2.0 * ty - (u + d)) / (u - d),
        ]
    };
    let rect_at = |x0: f32, width: f32, (y0, y1): (f32, f32), color| {
        let [a, b] = ndc(x0, y0);
        let [c, e] = ndc(x0 + width, y1);
        ([a, b, c, e], color)
    };
    let rect = |x0: f32, width: f32, color| rect_at(x0, width, (-0.34, -0.30), color);
    let light = |on: bool, color| if on { color } else { OFF };
    let size = 0.04;
    let step = 0.055;
    let x = -0.3;
    let mut rects = vec![
        rect(x, size, light(status.streaming[0], GREEN)),
        rect(x + step, size, light(status.unreachable[0], RED)),
        rect(x + 2.0 * step, size, light(status.streaming[1], GREEN)),
        rect(x + 3.0 * step, size, light(status.unreachable[1], RED)),
        rect(x + 4.0 * step, size, light(status.recording, RED)),
    ];
    for (i, input) in driving.iter().enumerate() {
        let color = match input {
            Some(ArmInput::Controller) => BLUE,
            Some(ArmInput::Hand) => WHITE,
            None => OFF,
        };
        rects.push(rect(x + (5 + i) as f32 * step, size, color));
    }
    let bar_x = x + 7.0 * step;
    let bar_width = 0.2;
    // The bars fill the row's height between them, the first at the top.
    let bar_height = 0.04 / HUD_STAGES.len() as f32;
    for (i, latency) in status.latency.iter().enumerate() {
        let y1 = -0.30 - i as f32 * bar_height;
        let rows = (y1 - bar_height * 0.8, y1);
        rects.push(rect_at(bar_x, bar_width, rows, OFF));
        if let Some(latency) = latency {
            let secs = latency.as_secs_f32();
            let color = if secs < 0.1 {
                GREEN
            } else if secs < 0.25 {
                AMBER
            } else {
                RED
            };
            let fill = (secs / FULL_LAG_SECS).clamp(0.02, 1.0) * bar_width;
            rects.push(rect_at(bar_x, fill, rows, color));
        }
    }
    rects
}

/// Draws the status lights into an eye's pass; one per target format.
pub(crate) struct HudRenderer {
    pipeline: wgpu::RenderPipeline,
    /// Each eye's lights and how many there are.
    eyes: [(Uniform<HudUniform>, u32); 2],
}

impl HudRenderer {
    pub(crate) fn new(device: &wgpu::Device, format: wgpu::TextureFormat) -> Self {
        let shader = device.create_shader_module(wgpu::include_wgsl!("hud.wgsl"));
        let layout = UniformLayout::<HudUniform>::new(device, "hud", wgpu::ShaderStages::VERTEX);
        let pipeline = StripPipeline {
            label: "hud",
            shader: &shader,
            bind_group_layouts: &[layout.layout()],
            depth_stencil: None,
            target: wgpu::ColorTargetState {
                format,
                blend: Some(wgpu::BlendState::ALPHA_BLENDING),
                write_mask: wgpu::ColorWrites::ALL,
            },
        }
        .build(device);
        let eye = |name: &str| (layout.create(device, &format!("{name} eye")), 0);
        Self {
            pipeline,
            eyes: [eye("left"), eye("right")],
        }
    }

    /// Writes eye `index`'s lights for this frame.
    pub(crate) fn prepare(&mut self, queue: &wgpu::Queue, index: usize, rects: &[HudRect]) {
        let Some((lights, count)) = self.eyes.get_mut(index) else {
            return;
        };
        let mut uniform = HudUniform {
            rects: [[0.0; 4]; MAX_RECTS],
            colors: [[0.0; 4]; MAX_RECTS],
        };
        for (i, (rect, color)) in rects.iter().take(MAX_RECTS).enumerate() {
            uniform.rects[i] = *rect;
            uniform.colors[i] = *color;
        }
        *count = rects.len().min(MAX_RECTS) as u32;
        lights.write(queue, &uniform);
    }

    /// Draws eye `index`'s lights as prepared.
    pub(crate) fn paint(&self, pass: &mut wgpu::RenderPass<'_>, index: usize) {
        let Some((lights, count)) = self.eyes.get(index) else {
            return;
        };
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(0, lights.bind_group(), &[]);
        pass.draw(0..4, 0..*count);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lights_follow_the_status_and_sit_at_the_same_angles_in_asymmetric_eyes() {
        let status = HudStatus {
            streaming: [true, false],
            unreachable: [false, true],
            recording: true,
            latency: [None, None, None, Some(Duration::from_millis(300)), None],
        };
        let left_eye = Fov {
            angle_left: -0.9,
            angle_right: 0.7,
            angle_up: 0.8,
            angle_down: -0.8,
        };
        let driving = [Some(ArmInput::Controller), Some(ArmInput::Hand)];
        let rects = hud_rects(&status, driving, &left_eye);
        let colors: Vec<_> = rects.iter().map(|r| r.1).collect();
        assert_eq!(
            colors,
            [
                GREEN, OFF, OFF, RED, RED, BLUE, WHITE, OFF, OFF, OFF, OFF, RED, OFF
            ]
        );
        // The command → arm bar: 0.3 of 0.5 s fills 60 % of it, in its own row.
        let width = |r: &HudRect| r.0[2] - r.0[0];
        assert!((width(&rects[11]) / width(&rects[10]) - 0.6).abs() < 1e-5);
        assert_eq!(rects[11].0[1], rects[10].0[1]);
        assert!(rects[10].0[1] < rects[9].0[1], "below the bar above it");
        // A point at tangent x maps back to the same tangent from the NDC in either eye.
        let right_eye = Fov {
            angle_left: -0.7,
            angle_right: 0.9,
            ..left_eye
        };
        let tangent_x = |fov: &Fov, ndc_x: f32| {
            let (l, r) = (fov.angle_left.tan(), fov.angle_right.tan());
            (ndc_x * (r - l) + (r + l)) / 2.0
        };
        let other = hud_rects(&status, driving, &right_eye);
        for (a, b) in rects.iter().zip(&other) {
            assert!((tangent_x(&left_eye, a.0[0]) - tangent_x(&right_eye, b.0[0])).abs() < 1e-5);
        }
        assert_eq!(
            hud_rects(&HudStatus::default(), [None; 2], &left_eye).len(),
            12,
            "no latency, no fill"
        );
    }

    #[test]
    fn a_preview_out_of_reach_lights_its_arm_s_red_light() {
        let unreachable = Reach::Unreachable {
            position_error_m: 0.3,
            orientation_error_rad: 0.0,
        };
        let preview = ArmPreview {
            target: embody_robot::PreviewTarget {
                endpoint_in_base: embody_robot::Pose::identity(),
                outside_workspace: true,
            },
            joints: embody_robot::JointPositions::default(),
            reach: unreachable,
            travel_secs: 0.0,
        };
        let arms = [ArmTeleopStatus::default(); 2];
        let reach = [Reach::NoTarget; 2];
        let status =
            HudStatus::from_teleop(&arms, &reach, &[None, Some(preview)], false, [None; 5]);
        assert_eq!(status.unreachable, [false, true]);
        let reachable = ArmPreview {
            reach: Reach::Reached {
                position_error_m: 0.0,
                orientation_error_rad: 0.0,
            },
            ..preview
        };
        let status =
            HudStatus::from_teleop(&arms, &reach, &[Some(reachable), None], false, [None; 5]);
        assert_eq!(
            status.unreachable,
            [false, false],
            "outside the box, yet reachable"
        );
    }
}
