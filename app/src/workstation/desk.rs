//! The operator at a desk, for when there is no headset: a virtual controller per arm whose
//! hand a front end drags and whose buttons are keys, and a head turned by keys. The session's
//! teleoperation makes its frames at the command loop's rate from the newest input
//! ([`DeskInput`] and the drags), whatever the front end's frame rate, and they go through the
//! same teleop mapping as the headset's.

use std::f64::consts::FRAC_PI_2;

use embody_robot::{Hand, OperatorFrame, Pose, Side, base_from_stage};
use nalgebra::{Translation3, UnitQuaternion, Vector3};

/// Head yaw per second while a head key is held, radians.
const HEAD_RATE_RAD_S: f64 = 0.8;
/// Baxter's head pan range, radians (the mapping clamps too; this keeps the keys from winding up).
const HEAD_LIMIT_RAD: f64 = 1.3;
/// The longest step the head turns by at once, seconds: after a pause the keys do not jump it.
const LONGEST_STEP_SECS: f64 = 0.1;

/// Where a seated operator's head and hands are in the stage frame (x right, y up, -z forward).
const HEAD_IN_STAGE: [f64; 3] = [0.0, 1.2, 0.0];
const HAND_IN_STAGE: [[f64; 3]; 2] = [[-0.25, 0.9, -0.35], [0.25, 0.9, -0.35]];

/// What the desk's keys hold down now, and the arm they act on.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DeskInput {
    /// The arm the keys and the drag act on.
    pub side: Side,
    /// The grip (the mapping turns a press into streaming on or off).
    pub grip: bool,
    /// The trigger (closes the gripper).
    pub trigger: bool,
    /// The touchpad (gripper pointing down, on or off).
    pub touchpad: bool,
    /// The menu button.
    pub menu: bool,
    /// The head: 1 turning left, -1 right, 0 still.
    pub head_turn: f64,
}

impl Default for DeskInput {
    fn default() -> Self {
        Self {
            side: Side::Right,
            grip: false,
            trigger: false,
            touchpad: false,
            menu: false,
            head_turn: 0.0,
        }
    }
}

/// The virtual controllers and head.
#[derive(Clone, Debug)]
pub(super) struct DeskOperator {
    hands: [Hand; 2],
    head_yaw_rad: f64,
    input: DeskInput,
    /// The session's clock at the last frame.
    last_secs: Option<f64>,
    /// The teleop mapping's scale: a drag of d metres in the base frame moves the hand d / scale,
    /// so the arm's target moves d.
    scale: f64,
}

impl DeskOperator {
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
            hands: HAND_IN_STAGE.map(hand),
            head_yaw_rad: 0.0,
            input: DeskInput::default(),
            last_secs: None,
            scale,
        }
    }

    /// The keys held now; they act from the next frame on.
    pub(super) fn set_input(&mut self, input: DeskInput) {
        self.input = input;
    }

    /// Moves the active hand so that its arm's target moves by `in_base` metres (base frame).
    pub(super) fn drag_target(&mut self, in_base: Vector3<f64>) {
        if !in_base.iter().all(|v| v.is_finite()) {
            return;
        }
        let in_stage = base_from_stage().inverse() * in_base / self.scale;
        self.hands[self.input.side as usize].pose.translation.vector += in_stage;
    }

    /// The operator at `now_secs` on the session's clock: the keys' state on the active hand,
    /// the head turned for the time since the last frame.
    pub(super) fn frame(&mut self, now_secs: f64) -> OperatorFrame {
        let dt = self
            .last_secs
            .map_or(0.0, |last| (now_secs - last).clamp(0.0, LONGEST_STEP_SECS));
        self.last_secs = Some(now_secs);
        let input = self.input;
        self.turn_head(input.head_turn.clamp(-1.0, 1.0) * HEAD_RATE_RAD_S * dt);
        let pressed = |down: bool| if down { 1.0 } else { 0.0 };
        for side in Side::BOTH {
            let hand = &mut self.hands[side as usize];
            let active = side == input.side;
            hand.grip = pressed(active && input.grip);
            hand.trigger = pressed(active && input.trigger);
            hand.touchpad = active && input.touchpad;
            hand.menu = active && input.menu;
        }
        let [x, y, z] = HEAD_IN_STAGE;
        let head = Pose::from_parts(
            Translation3::new(x, y, z),
            UnitQuaternion::from_axis_angle(&Vector3::y_axis(), self.head_yaw_rad),
        );
        OperatorFrame {
            t: now_secs,
            head,
            left: Some(self.hands[Side::Left as usize]),
            right: Some(self.hands[Side::Right as usize]),
        }
    }

    /// Turns the head by `d_yaw_rad` (positive to the left, as Baxter's pan).
    fn turn_head(&mut self, d_yaw_rad: f64) {
        if d_yaw_rad.is_finite() {
            self.head_yaw_rad =
                (self.head_yaw_rad + d_yaw_rad).clamp(-HEAD_LIMIT_RAD, HEAD_LIMIT_RAD);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use embody_robot::head_yaw;

    #[test]
    fn a_drag_in_the_base_frame_moves_the_target_by_as_much() {
        let mut operator = DeskOperator::new(1.3);
        let before = operator.frame(0.0).right.unwrap().pose.translation.vector;
        operator.drag_target(Vector3::new(0.13, 0.0, -0.026));
        let after = operator.frame(0.01).right.unwrap().pose.translation.vector;
        let in_base = base_from_stage() * (after - before) * 1.3;
        assert!(
            (in_base - Vector3::new(0.13, 0.0, -0.026)).norm() < 1e-12,
            "{in_base}"
        );
        let left = operator.frame(0.02).left.unwrap().pose.translation.vector;
        assert_eq!(
            left,
            Vector3::from(HAND_IN_STAGE[0]),
            "only the active hand moves"
        );
    }

    #[test]
    fn the_head_turns_at_its_rate_on_the_frames_clock_and_stops_at_baxters_range() {
        let mut operator = DeskOperator::new(1.3);
        operator.set_input(DeskInput {
            head_turn: 1.0,
            ..DeskInput::default()
        });
        // 0.5 s in 100 Hz frames: 0.4 rad at 0.8 rad/s, whatever a front end's frame rate.
        for i in 0..=50 {
            operator.frame(f64::from(i) * 0.01);
        }
        assert!((head_yaw(&operator.frame(0.5).head) - 0.4).abs() < 1e-9);
        for i in 0..400 {
            operator.frame(0.5 + f64::from(i) * 0.01);
        }
        assert!((head_yaw(&operator.frame(4.5).head) - HEAD_LIMIT_RAD).abs() < 1e-12);
    }

    #[test]
    fn the_keys_act_on_the_chosen_hand_only() {
        let mut operator = DeskOperator::new(1.3);
        operator.set_input(DeskInput {
            side: Side::Left,
            grip: true,
            trigger: true,
            ..DeskInput::default()
        });
        let frame = operator.frame(0.0);
        let (left, right) = (frame.left.unwrap(), frame.right.unwrap());
        assert_eq!((left.grip, left.trigger), (1.0, 1.0));
        assert_eq!((right.grip, right.trigger), (0.0, 0.0));
    }
}
