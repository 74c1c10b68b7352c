//! The 3D view: the URDF Baxter at the live joint state, the simulator's world, and the overlays
//! (each arm's IK target, the workspace box, a reproduction's target path). A drag orbits, a
//! right-drag pans, the wheel zooms; a drag with Ctrl held moves the desk operator's hand
//! ([`super::drag_plane`]).

use egui_wgpu::RenderState;
use embody_render::{
    LineSegment, OffscreenTarget, OrbitCamera, SceneRenderer, SceneView, axes, box_wireframe,
};
use embody_robot::{Baxter, JointPositions, RobotState, SceneState, Side, Workspace};
use embody_xr::HAND_JOINTS;
use nalgebra::{Isometry3, Point3, Vector3};

use super::drag_plane::DragView;
use super::gpu_view::GpuView;
use crate::robot_scene::{RobotScene, Viewpoint};

/// The view's vertical field of view.
const FOV_RAD: f32 = 0.8;
/// Orbit radians per point dragged.
const ORBIT_RAD_PER_POINT: f32 = 0.008;

/// What is drawn over the robot.
pub(super) struct Overlay<'a> {
    /// Each arm's endpoint target (left, right).
    pub(super) targets: [Option<Point3<f64>>; 2],
    /// The reproduction's hand targets so far, per arm (left, right).
    pub(super) paths: [&'a [Point3<f64>]; 2],
    pub(super) workspace: Option<&'a Workspace>,
    /// Each tracked bare hand's joints, base frame, drawn as its bones (left, right).
    pub(super) hands: [Option<[Point3<f64>; HAND_JOINTS]>; 2],
    /// Each arm not streaming: the posture a grip press would stream, drawn translucent in
    /// its colour (left, right).
    pub(super) previews: [Option<(JointPositions, [f32; 4])>; 2],
}

/// What a Ctrl-drag moves: the desk's active arm's target (its endpoint while it streams
/// none), kept inside `workspace`.
pub(super) struct DragHand<'a> {
    pub(super) at: Point3<f64>,
    pub(super) workspace: &'a Workspace,
}
/// Each finger's joints in OpenXR's order from the wrist (1): thumb (2 to 5), then index,
/// middle, ring and little (four joints each after its metacarpal: 6 to 10, …, 21 to 25).
const FINGERS: [std::ops::RangeInclusive<usize>; 5] = [2..=5, 6..=10, 11..=15, 16..=20, 21..=25];
const WRIST: usize = 1;

/// The 3D view's renderer and camera.
pub(super) struct RobotView {
    gpu: GpuView,
    renderer: SceneRenderer,
    robot: RobotScene,
    view: SceneView,
    pub(super) camera: OrbitCamera,
    /// What the image shows now: a frame that would draw the same leaves it as it is.
    drawn: Option<Drawn>,
}

/// Everything one image of the view depends on.
#[derive(PartialEq)]
struct Drawn {
    size: [u32; 2],
    camera: OrbitCamera,
    state: RobotState,
    world: Option<SceneState>,
    lines: Vec<LineSegment>,
    previews: [Option<(JointPositions, [f32; 4])>; 2],
}

impl RobotView {
    pub(super) fn new(render: &RenderState, baxter: &Baxter) -> Self {
        let mut renderer = SceneRenderer::new(&render.device, OffscreenTarget::COLOR_FORMAT);
        let robot = RobotScene::new(&render.device, &mut renderer, baxter);
        let view = renderer.create_view(&render.device, "robot view");
        Self {
            gpu: GpuView::new(render, "robot view"),
            renderer,
            robot,
            view,
            camera: OrbitCamera::default(),
            drawn: None,
        }
    }

    /// Draws the view into `ui`'s space; returns how far a Ctrl-drag moved `hand`'s target,
    /// base frame metres.
    #[allow(clippy::too_many_arguments)] // One view, drawn from what the frame has.
    pub(super) fn show(
        &mut self,
        ui: &mut egui::Ui,
        render: &RenderState,
        baxter: &Baxter,
        state: Option<&RobotState>,
        world: Option<&SceneState>,
        overlay: &Overlay<'_>,
        hand: Option<&DragHand<'_>>,
    ) -> Option<Vector3<f64>> {
        let size = ui.available_size().max(egui::vec2(64.0, 64.0));
        let pixels = (size * ui.ctx().pixels_per_point()).round();
        let [width, height] = [pixels.x as u32, pixels.y as u32];
        let response = ui
            .add(self.gpu.image(size).sense(egui::Sense::click_and_drag()))
            .on_hover_text(
                "Drag: orbit · right-drag: pan · wheel: zoom · Ctrl-drag: move the hand across · \
                 Ctrl-Shift-drag: up and down",
            );
        response.widget_info(|| egui::WidgetInfo::labeled(egui::Role::Canvas, true, "Robot view"));
        let moved = self.handle_input(ui, &response, size.y, hand);
        let camera = self.camera.view_camera(width, height, FOV_RAD);
        if let Some(state) = state {
            let drawn = Drawn {
                size: [width, height],
                camera: self.camera,
                state: *state,
                world: world.cloned(),
                lines: overlay_lines(overlay),
                previews: overlay.previews,
            };
            if self.drawn.as_ref() == Some(&drawn) {
                return moved;
            }
            let mut scene = self.robot.scene(baxter, state, world, Viewpoint::Outside);
            scene.lines.clone_from(&drawn.lines);
            for side in Side::BOTH {
                if let Some((joints, color)) = &drawn.previews[side as usize] {
                    let arm = self.robot.arm_at(baxter, state, side, joints, *color);
                    scene.translucent.extend(arm);
                }
            }
            self.drawn = Some(drawn);
            let target = self.gpu.target(render, [width, height]);
            match self.renderer.prepare(
                &render.device,
                &render.queue,
                &mut self.view,
                &camera,
                &scene,
            ) {
                Ok(()) => target.draw(
                    &render.device,
                    &render.queue,
                    "robot view",
                    crate::theme::BACKGROUND,
                    true,
                    |pass| self.renderer.paint(pass, &self.view),
                ),
                Err(e) => tracing::warn!("robot view: {e}"),
            }
        }
        moved
    }

    fn handle_input(
        &mut self,
        ui: &egui::Ui,
        response: &egui::Response,
        height_points: f32,
        hand: Option<&DragHand<'_>>,
    ) -> Option<Vector3<f64>> {
        let delta = response.drag_delta();
        // Metres per point at the orbit target's distance.
        let metres_per_point = 2.0 * (FOV_RAD / 2.0).tan() * self.camera.distance_m / height_points;
        let world_from_view = self.camera.world_from_view();
        // The optical frame: x right, y down on the screen.
        let on_screen = |d: egui::Vec2| {
            world_from_view.rotation * Vector3::new(d.x, d.y, 0.0) * metres_per_point
        };
        let mut moved = None;
        if response.dragged_by(egui::PointerButton::Primary) {
            let (command, shift) = ui.input(|i| (i.modifiers.command, i.modifiers.shift));
            if command {
                let pointer = response.interact_pointer_pos();
                if let (Some(hand), Some(pointer)) = (hand, pointer) {
                    let to = pointer - response.rect.center();
                    let from = to - delta;
                    let view = DragView {
                        camera: self.camera,
                        fov_rad: FOV_RAD,
                        height_points,
                    };
                    moved = Some(view.target_move(
                        [from.x, from.y],
                        [to.x, to.y],
                        hand.at,
                        shift,
                        hand.workspace,
                    ));
                }
            } else {
                self.camera.orbit(
                    -delta.x * ORBIT_RAD_PER_POINT,
                    delta.y * ORBIT_RAD_PER_POINT,
                );
            }
        } else if response.dragged_by(egui::PointerButton::Secondary) {
            self.camera.target -= on_screen(delta);
        }
        if response.hovered() {
            let scroll = ui.input(|i| i.smooth_scroll_delta.y);
            if scroll != 0.0 {
                self.camera.zoom((-scroll * 0.002).exp());
            }
        }
        moved
    }
}

fn overlay_lines(overlay: &Overlay<'_>) -> Vec<LineSegment> {
    let mut lines = Vec::new();
    for target in overlay.targets.iter().flatten() {
        let at = Isometry3::translation(target.x as f32, target.y as f32, target.z as f32);
        lines.extend(axes(&at, 0.08));
    }
    for joints in overlay.hands.iter().flatten() {
        for finger in FINGERS {
            let chain = std::iter::once(WRIST).chain(finger);
            let points: Vec<_> = chain.map(|j| joints[j].cast::<f32>()).collect();
            lines.extend(points.windows(2).map(|pair| LineSegment {
                start: pair[0],
                end: pair[1],
                color: crate::theme::HAND_BONES,
            }));
        }
    }
    if let Some(workspace) = overlay.workspace {
        let centre = nalgebra::center(&workspace.min, &workspace.max).cast::<f32>();
        let size = (workspace.max - workspace.min).cast::<f32>();
        lines.extend(box_wireframe(
            &Isometry3::translation(centre.x, centre.y, centre.z),
            [size.x, size.y, size.z],
            crate::theme::WORKSPACE,
        ));
    }
    lines.extend(
        overlay
            .paths
            .iter()
            .flat_map(|path| path.windows(2))
            .map(|pair| LineSegment {
                start: pair[0].cast::<f32>(),
                end: pair[1].cast::<f32>(),
                color: crate::theme::TARGET_PATH,
            }),
    );
    lines
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_tracked_hand_is_drawn_as_its_bones_from_the_wrist() {
        let joints = std::array::from_fn(|j| Point3::new(j as f64 * 0.01, 0.0, 0.0));
        let overlay = Overlay {
            targets: [None; 2],
            paths: [&[], &[]],
            workspace: None,
            hands: [None, Some(joints)],
            previews: [None; 2],
        };
        let lines = overlay_lines(&overlay);
        // The thumb's four bones, and five for each other finger.
        assert_eq!(lines.len(), 4 + 4 * 5);
        assert!(lines.iter().all(|l| l.color == crate::theme::HAND_BONES));
        let from_wrist = lines.iter().filter(|l| l.start.x == 0.01).count();
        assert_eq!(from_wrist, 5, "each finger starts at the wrist");
    }
}
