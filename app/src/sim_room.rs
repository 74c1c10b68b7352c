//! The room around the simulated Baxter, drawn only: a tiled floor and four walls of coloured
//! panels (the renderer has flat colours and Lambert shading, no textures), so that the head
//! camera sees more than a uniform grey and a head pan visibly moves its view.

use embody_robot::Pose;
use nalgebra::Vector3;

use crate::theme;

/// The floor's extent in the base frame (x from, x to, y from, y to), metres: Baxter stands 2 m
/// from the back wall, the table in front of him, 4 m to the front wall.
const ROOM_M: [f64; 4] = [-2.0, 4.0, -3.0, 3.0];
/// Height of the walls above the floor, metres.
const WALL_HEIGHT_M: f64 = 2.8;
/// Thickness of the walls and floor tiles, metres.
const THICKNESS_M: f64 = 0.05;
/// Edge of a floor tile, metres.
const TILE_M: f64 = 1.0;
/// Width of a wall panel, metres (the head camera's 80-degree view takes in several at once).
const PANEL_M: f64 = 0.6;

/// One box of the room: its centre's pose, its size and its colour.
pub struct RoomBox {
    /// Centre, base frame (axis-aligned).
    pub pose_in_base: Pose,
    /// Edge lengths, metres.
    pub size: Vector3<f64>,
    /// Linear RGBA.
    pub color: [f32; 4],
}

/// The room's boxes for a floor at height `floor_z` (base frame).
pub fn room_boxes(floor_z: f64) -> Vec<RoomBox> {
    let [x0, x1, y0, y1] = ROOM_M;
    let mut boxes = Vec::new();
    let tiles = |from: f64, to: f64, step: f64| {
        let n = ((to - from) / step).round() as usize;
        (0..n).map(move |i| (i, from + (i as f64 + 0.5) * step))
    };
    for (i, x) in tiles(x0, x1, TILE_M) {
        for (j, y) in tiles(y0, y1, TILE_M) {
            boxes.push(RoomBox {
                pose_in_base: Pose::translation(x, y, floor_z - THICKNESS_M / 2.0),
                size: Vector3::new(TILE_M, TILE_M, THICKNESS_M),
                color: theme::FLOOR_TILES[(i + j) % 2],
            });
        }
    }
    let z = floor_z + WALL_HEIGHT_M / 2.0;
    let panel_color = |k: usize| theme::WALL_PANELS[k % theme::WALL_PANELS.len()];
    // Front and back walls run along y, the side walls along x; each wall's panels start with a
    // different colour so no two walls look alike.
    for (wall, x) in [x1, x0].into_iter().enumerate() {
        for (k, y) in tiles(y0, y1, PANEL_M) {
            boxes.push(RoomBox {
                pose_in_base: Pose::translation(x, y, z),
                size: Vector3::new(THICKNESS_M, PANEL_M, WALL_HEIGHT_M),
                color: panel_color(k + wall),
            });
        }
    }
    for (wall, y) in [y0, y1].into_iter().enumerate() {
        for (k, x) in tiles(x0, x1, PANEL_M) {
            boxes.push(RoomBox {
                pose_in_base: Pose::translation(x, y, z),
                size: Vector3::new(PANEL_M, THICKNESS_M, WALL_HEIGHT_M),
                color: panel_color(k + wall + 2),
            });
        }
    }
    boxes
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_room_is_closed_and_under_the_floor_height() {
        let boxes = room_boxes(-0.9);
        // 6 x 6 tiles, 10 panels on each wall.
        assert_eq!(boxes.len(), 36 + 4 * 10);
        for b in &boxes {
            let bottom = b.pose_in_base.translation.z - b.size.z / 2.0;
            assert!(bottom >= -0.9 - THICKNESS_M - 1e-9, "{bottom}");
        }
        // Neighbouring panels differ.
        let front: Vec<_> = boxes
            .iter()
            .filter(|b| (b.pose_in_base.translation.x - 4.0).abs() < 1e-9)
            .collect();
        assert_eq!(front.len(), 10);
        assert!(front.windows(2).all(|w| w[0].color != w[1].color));
    }
}
