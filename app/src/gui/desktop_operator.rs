//! The operator at a desk, for when there is no headset: a virtual controller per arm whose
//! hand is dragged in the 3D view and whose buttons are keys, and a head turned by keys. Its
//! frames go through the same teleop mapping as the headset's.

use std::f64::consts::FRAC_PI_2;
use std::time::Instant;

use embody_robot::{Hand, OperatorFrame, Pose, Side, base_from_stage};
use nalgebra::{Translation3, UnitQuaternion, Vector3};

/// Keys of the virtual controller; the mapping turns their presses into toggles.
pub(super) const GRIP_KEY: egui::Key = egui::Key::G;
pub(super) const TOUCHPAD_KEY: egui::Key = egui::Key::T;
pub(super) const TRIGGER_KEY: egui::Key = egui::Key::Space;
pub(super) const MENU_KEY: egui::Key = egui::Key::M;
pub(super) const HEAD_LEFT_KEY: egui::Key = egui::Key::Q;
pub(super) const HEAD_RIGHT_KEY: egui::Key = egui::Key::E;

/// Head yaw per second while a head key is held, radians.
const HEAD_RATE_RAD_S: f64 = 0.8;
/// Baxter's head pan range, radians (the mapping clamps too; this keeps the keys from winding up).
const HEAD_LIMIT_RAD: f64 = 1.3;

/// Where a seated operator's head and hands are in the stage frame (x right, y up, -z forward).
const HEAD_IN_STAGE: [f64; 3] = [0.0, 1.2, 0.0];
const HAND_IN_STAGE: [[f64; 3]; 2] = [[-0.25, 0.9, -0.35], [0.25, 0.9, -0.35]];

/// The virtual controllers and head.
#[derive(Clone, Debug)]
pub(super) struct DesktopOperator {
    origin: Instant,
    hands: [Hand; 2],
    head_yaw_rad: f64,
    /// The arm the drag and the keys act on.
    pub(super) side: Side,
    /// The teleop mapping's scale: a drag of d metres in the base frame moves the hand d / scale,
    /// so the arm's target moves d.
    scale: f64,
}

impl DesktopOperator {
    pub(super) fn new(scale: f64) -> Self {
        // The fist points down (grip -z along stage -y), thumb forward: Baxter's gripper down.
        let pointing_down = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), -FRAC_PI_2);
        let hand = |p: [f64; 3]| Hand {
            pose: Pose::from_parts(Translation3::new(p[0], p[1], p[2]), pointing_down),
            grip: 0.0,
            trigger: 0.0,
            touchpad: false,
            menu: false,
        };
        Self {
            origin: Instant::now(),
            hands: HAND_IN_STAGE.map(hand),
            head_yaw_rad: 0.0,
            side: Side::Right,
            scale,
        }
    }

    /// Moves the active hand so that its arm's target moves by `in_base` metres (base frame).
    pub(super) fn drag_target(&mut self, in_base: Vector3<f64>) {
        if !in_base.iter().all(|v| v.is_finite()) {
            return;
        }
        let in_stage = base_from_stage().inverse() * in_base / self.scale;
        self.hands[self.side as usize].pose.translation.vector += in_stage;
    }

    /// Reads the controller keys (held = pressed) and turns the head; `dt` seconds since the last.
    pub(super) fn read_keys(&mut self, input: &egui::InputState) {
        let dt = f64::from(input.stable_dt).min(0.1);
        let hand = &mut self.hands[self.side as usize];
        hand.grip = if input.key_down(GRIP_KEY) { 1.0 } else { 0.0 };
        hand.trigger = if input.key_down(TRIGGER_KEY) {
            1.0
        } else {
            0.0
        };
        hand.touchpad = input.key_down(TOUCHPAD_KEY);
        hand.menu = input.key_down(MENU_KEY);
        let turn = f64::from(u8::from(input.key_down(HEAD_LEFT_KEY)))
            - f64::from(u8::from(input.key_down(HEAD_RIGHT_KEY)));
        self.turn_head(turn * HEAD_RATE_RAD_S * dt);
    }

    /// Turns the head by `d_yaw_rad` (positive to the left, as Baxter's pan).
    pub(super) fn turn_head(&mut self, d_yaw_rad: f64) {
        if d_yaw_rad.is_finite() {
            self.head_yaw_rad =
                (self.head_yaw_rad + d_yaw_rad).clamp(-HEAD_LIMIT_RAD, HEAD_LIMIT_RAD);
        }
    }

    /// The operator now.
    pub(super) fn frame(&self) -> OperatorFrame {
        let [x, y, z] = HEAD_IN_STAGE;
        let head = Pose::from_parts(
            Translation3::new(x, y, z),
            UnitQuaternion::from_axis_angle(&Vector3::y_axis(), self.head_yaw_rad),
        );
        OperatorFrame {
            t: self.origin.elapsed().as_secs_f64(),
            head,
            left: Some(self.hands[Side::Left as usize]),
            right: Some(self.hands[Side::Right as usize]),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use embody_robot::head_yaw;

    #[test]
    fn a_drag_in_the_base_frame_moves_the_target_by_as_much() {
        let mut operator = DesktopOperator::new(1.3);
        let before = operator.frame().right.unwrap().pose.translation.vector;
        operator.drag_target(Vector3::new(0.13, 0.0, -0.026));
        let after = operator.frame().right.unwrap().pose.translation.vector;
        let in_base = base_from_stage() * (after - before) * 1.3;
        assert!(
            (in_base - Vector3::new(0.13, 0.0, -0.026)).norm() < 1e-12,
            "{in_base}"
        );
        let left = operator.frame().left.unwrap().pose.translation.vector;
        assert_eq!(
            left,
            Vector3::from(HAND_IN_STAGE[0]),
            "only the active hand moves"
        );
    }

    #[test]
    fn the_head_turns_left_for_a_positive_yaw_and_stops_at_baxters_range() {
        let mut operator = DesktopOperator::new(1.3);
        operator.turn_head(0.4);
        assert!((head_yaw(&operator.frame().head) - 0.4).abs() < 1e-12);
        operator.turn_head(10.0);
        assert!((head_yaw(&operator.frame().head) - HEAD_LIMIT_RAD).abs() < 1e-12);
        operator.turn_head(f64::NAN);
        assert!((head_yaw(&operator.frame().head) - HEAD_LIMIT_RAD).abs() < 1e-12);
    }
}
