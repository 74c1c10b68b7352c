//! Colours of the things Embody draws, in one place (linear RGBA).

use embody_robot::ObjectColor;

/// The simulated table.
pub const TABLE: [f32; 4] = [0.45, 0.32, 0.2, 1.0];
/// The walls and floor of the box objects go into.
pub const CONTAINER: [f32; 4] = [0.2, 0.35, 0.75, 1.0];
/// The Xtion on the head.
pub const XTION: [f32; 4] = [0.08, 0.08, 0.08, 1.0];
/// The floor's tiles, alternating: greys, so no object's colour is found on the floor.
pub const FLOOR_TILES: [[f32; 4]; 2] = [[0.25, 0.25, 0.25, 1.0], [0.42, 0.42, 0.42, 1.0]];
/// The walls' panels, in turn: muted hues far apart, so that a head pan visibly moves the view.
pub const WALL_PANELS: [[f32; 4]; 4] = [
    [0.62, 0.55, 0.42, 1.0],
    [0.32, 0.42, 0.58, 1.0],
    [0.55, 0.3, 0.26, 1.0],
    [0.38, 0.52, 0.36, 1.0],
];

/// An object on the table: saturated hues, each far from the others, from the table's brown, the
/// container's blue and the robot's dark red and greys.
pub fn object(color: ObjectColor) -> [f32; 4] {
    match color {
        ObjectColor::Green => [0.1, 0.6, 0.1, 1.0],
        ObjectColor::Yellow => [0.85, 0.7, 0.05, 1.0],
        ObjectColor::Purple => [0.4, 0.1, 0.7, 1.0],
        ObjectColor::Cyan => [0.05, 0.55, 0.6, 1.0],
        ObjectColor::Orange => [0.9, 0.3, 0.02, 1.0],
    }
}

/// Behind the 3D view: the dark grey of egui's dark theme, so the view sits in the panel.
pub const BACKGROUND: wgpu::Color = wgpu::Color {
    r: 0.02,
    g: 0.02,
    b: 0.025,
    a: 1.0,
};
/// The workspace box the teleop targets are clamped to.
pub const WORKSPACE: [f32; 4] = [0.9, 0.9, 0.3, 1.0];
/// A reproduction's hand targets.
pub const TARGET_PATH: [f32; 4] = [1.0, 0.2, 0.8, 1.0];
/// The preview of an arm's posture before streaming: reachable.
pub const PREVIEW: [f32; 4] = [0.3, 0.85, 1.0, 0.35];
/// The preview whose hand maps outside the workspace box (the target slides on its boundary).
pub const PREVIEW_OUTSIDE: [f32; 4] = [1.0, 0.6, 0.1, 0.4];
/// The preview out of reach: a grip press does not start streaming.
pub const PREVIEW_UNREACHABLE: [f32; 4] = [1.0, 0.12, 0.08, 0.45];

/// The colour `preview` is drawn in.
pub fn preview(preview: &embody_robot::ArmPreview) -> [f32; 4] {
    if !preview.reachable() {
        PREVIEW_UNREACHABLE
    } else if preview.target.outside_workspace {
        PREVIEW_OUTSIDE
    } else {
        PREVIEW
    }
}
/// The operator's tracked hand's bones in the 3D view.
pub const HAND_BONES: [f32; 4] = [0.95, 0.85, 0.6, 1.0];
