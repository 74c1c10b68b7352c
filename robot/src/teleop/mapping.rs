//! From operator frames to Cartesian targets for Baxter's endpoints, head pan and grippers.

use nalgebra::{UnitQuaternion, Vector3};

use super::buttons::Buttons;
use super::coordinate_frames::{base_from_stage, gripper_in_hand, head_yaw, wrap_angle};
use super::operator::{Hand, OperatorFrame};
use crate::{Baxter, GripperCommand, HeadCommand, Pose, RobotState, Side, gripper_pointing_down};

/// How hand motion becomes endpoint motion.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MappingMode {
    /// The hand's position relative to the head maps onto one endpoint position (the thesis's
    /// mapping); engaging jumps the target to where the hand maps.
    Absolute,
    /// Clutch: the endpoint moves by the hand's motion since the grip press, so engaging does not
    /// jump.
    Relative,
}

/// Settings of [`TeleopMapping`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TeleopConfig {
    /// Absolute or relative (clutch). Default relative.
    pub mode: MappingMode,
    /// Hand motion is multiplied by this to use Baxter's reach. Default 1.3 (the thesis).
    pub scale: f64,
    /// Where the operator's head maps in the base frame, per arm `[left, right]` (the thesis's
    /// `headToOriginDistance`, negated): absolute target = this + scale × hand relative to head.
    /// Default: Baxter's head camera position; calibration replaces it.
    pub head_in_base: [Vector3<f64>; 2],
    /// Head yaw that maps to head pan 0, radians. Default 0; calibration replaces it.
    pub head_yaw_zero: f64,
    /// Speed ratio sent with head pan targets, 0..1. Default 0.8.
    pub head_speed_ratio: f64,
    /// Pan the head from the headset's yaw. Default true.
    pub head_tracking: bool,
}

impl TeleopConfig {
    /// Defaults for `baxter`.
    pub fn for_baxter(baxter: &Baxter) -> Self {
        let head = baxter.head_camera_in_base(0.0).translation.vector;
        Self {
            mode: MappingMode::Relative,
            scale: 1.3,
            head_in_base: [head, head],
            head_yaw_zero: 0.0,
            head_speed_ratio: 0.8,
            head_tracking: true,
        }
    }
}

/// What one arm should do this cycle, before inverse kinematics.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ArmTarget {
    /// Streaming is on (toggled by the grip).
    pub streaming: bool,
    /// The orientation is fixed pointing down (toggled by the touchpad).
    pub fixed_orientation: bool,
    /// Where the endpoint should go, base frame; `None` when not streaming or the hand is lost.
    pub endpoint_in_base: Option<Pose>,
    /// A gripper move from a trigger edge.
    pub gripper: Option<GripperCommand>,
    /// The grip asked to start streaming and was refused: where the arm would start from is
    /// out of reach ([`TeleopMapping::set_may_engage`]).
    pub engage_refused: bool,
}

/// Everything the mapping asks for this cycle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TeleopTargets {
    /// The head pan.
    pub head: Option<HeadCommand>,
    /// Left and right arm.
    pub arms: [ArmTarget; 2],
    /// The menu was pressed this frame and the mapping was calibrated.
    pub calibrated: bool,
}

/// Per-arm state of the mapping.
#[derive(Clone, Copy, Debug)]
struct ArmMapping {
    buttons: Buttons,
    streaming: bool,
    fixed_orientation: bool,
    /// Right-multiplied on the mapped orientation; set by calibration.
    orientation_offset: UnitQuaternion<f64>,
    /// At the grip press (relative mode): the hand as mapped, and the endpoint.
    clutch: Option<(Pose, Pose)>,
    /// A grip press may start streaming (the start is within reach).
    may_engage: bool,
}

/// The mapping from [`OperatorFrame`]s to [`TeleopTargets`]. Holds the button and clutch state.
#[derive(Clone, Debug)]
pub struct TeleopMapping {
    config: TeleopConfig,
    pan_limits: (f64, f64),
    neutral: [Pose; 2],
    arms: [ArmMapping; 2],
}

impl TeleopMapping {
    /// A mapping for `baxter` with `config`.
    pub fn new(baxter: &Baxter, config: TeleopConfig) -> Self {
        let arm = ArmMapping {
            buttons: Buttons::default(),
            streaming: false,
            fixed_orientation: false,
            orientation_offset: UnitQuaternion::identity(),
            clutch: None,
            may_engage: true,
        };
        Self {
            config,
            pan_limits: baxter.head_pan_limits(),
            neutral: Side::BOTH.map(|s| baxter.neutral_endpoint_in_base(s)),
            arms: [arm, arm],
        }
    }

    /// The settings (calibration updates the offsets and head zero).
    pub fn config(&self) -> &TeleopConfig {
        &self.config
    }

    /// Whether `side`'s arm is streaming.
    pub fn is_streaming(&self, side: Side) -> bool {
        self.arms[side as usize].streaming
    }

    /// Whether a grip press may start `side`'s streaming (default yes). The teleoperator's
    /// preview says no while the posture streaming would start from is out of reach.
    pub fn set_may_engage(&mut self, side: Side, may: bool) {
        self.arms[side as usize].may_engage = may;
    }

    /// The target `side`'s arm would get if streaming started on `frame` with the robot at
    /// `state` (where the clutch would put it); `None` when the hand is not tracked.
    pub fn engage_target(
        &self,
        side: Side,
        frame: &OperatorFrame,
        state: &RobotState,
    ) -> Option<Pose> {
        let mapped = self.mapped(side, &frame.head, frame.hand(side)?);
        let clutch = (mapped, state.arm(side).endpoint_in_base);
        Some(self.streamed_target(side, &mapped, &clutch))
    }

    /// Where the endpoint goes for the hand at `mapped`, with `clutch` the hand and endpoint at
    /// the grip press (relative mode).
    fn streamed_target(&self, side: Side, mapped: &Pose, clutch: &(Pose, Pose)) -> Pose {
        let i = side as usize;
        let mut target = match self.config.mode {
            MappingMode::Absolute => Pose::from_parts(
                (mapped.translation.vector + self.config.head_in_base[i]).into(),
                mapped.rotation,
            ),
            MappingMode::Relative => {
                let (hand_at_engage, endpoint_at_engage) = clutch;
                let moved = mapped.translation.vector - hand_at_engage.translation.vector;
                let turned = mapped.rotation * hand_at_engage.rotation.inverse();
                Pose::from_parts(
                    (endpoint_at_engage.translation.vector + moved).into(),
                    turned * endpoint_at_engage.rotation,
                )
            }
        };
        if self.arms[i].fixed_orientation {
            target.rotation = gripper_pointing_down(0.0);
        }
        target
    }

    /// The hand pose as mapped into the base frame before the head offset:
    /// (scale × position relative to the head, orientation through the one frame change).
    fn mapped(&self, side: Side, head: &Pose, hand: &Hand) -> Pose {
        let base_from_stage = base_from_stage();
        let relative = hand.pose.translation.vector - head.translation.vector;
        let position = base_from_stage * relative * self.config.scale;
        let orientation = base_from_stage
            * hand.pose.rotation
            * gripper_in_hand()
            * self.arms[side as usize].orientation_offset;
        Pose::from_parts(position.into(), orientation)
    }

    /// Sets the offsets so that each tracked hand maps onto Baxter's neutral endpoint pose, and
    /// the head's yaw onto pan 0.
    pub fn calibrate(&mut self, frame: &OperatorFrame) {
        self.config.head_yaw_zero = head_yaw(&frame.head);
        for side in Side::BOTH {
            let Some(hand) = frame.hand(side) else {
                continue;
            };
            let i = side as usize;
            self.arms[i].orientation_offset = UnitQuaternion::identity();
            let mapped = self.mapped(side, &frame.head, hand);
            let neutral = self.neutral[i];
            self.config.head_in_base[i] = neutral.translation.vector - mapped.translation.vector;
            self.arms[i].orientation_offset = mapped.rotation.inverse() * neutral.rotation;
        }
    }

    /// Maps one frame; `state` gives the endpoints at a clutch engage.
    pub fn map(&mut self, frame: &OperatorFrame, state: &RobotState) -> TeleopTargets {
        let edges = Side::BOTH.map(|s| self.arms[s as usize].buttons.update(frame.hand(s)));
        let calibrated = edges.iter().any(|e| e.menu_pressed);
        if calibrated {
            self.calibrate(frame);
        }
        let arms = Side::BOTH.map(|side| self.map_arm(side, frame, state, &edges[side as usize]));
        let head = self.config.head_tracking.then(|| {
            let (lo, hi) = self.pan_limits;
            HeadCommand {
                pan: wrap_angle(head_yaw(&frame.head) - self.config.head_yaw_zero).clamp(lo, hi),
                speed_ratio: self.config.head_speed_ratio,
            }
        });
        TeleopTargets {
            head,
            arms,
            calibrated,
        }
    }

    fn map_arm(
        &mut self,
        side: Side,
        frame: &OperatorFrame,
        state: &RobotState,
        edges: &super::buttons::ButtonEdges,
    ) -> ArmTarget {
        let i = side as usize;
        let hand = frame.hand(side);
        let mapped = hand.map(|h| self.mapped(side, &frame.head, h));
        let arm = &mut self.arms[i];
        let mut engage_refused = false;
        if edges.grip_pressed {
            if arm.streaming || arm.may_engage {
                arm.streaming = !arm.streaming;
            } else {
                engage_refused = true;
            }
            arm.clutch = None;
        }
        if edges.touchpad_pressed {
            arm.fixed_orientation = !arm.fixed_orientation;
        }
        let gripper = if edges.trigger_pressed {
            Some(GripperCommand::CLOSE)
        } else if edges.trigger_released {
            Some(GripperCommand::OPEN)
        } else {
            None
        };
        let endpoint = state.arm(side).endpoint_in_base;
        let clutch = match (arm.streaming, mapped) {
            (true, Some(mapped)) => Some(*arm.clutch.get_or_insert((mapped, endpoint))),
            _ => None,
        };
        // Losing the hand releases the clutch, so tracking coming back does not jump.
        if mapped.is_none() {
            arm.clutch = None;
        }
        let arm = self.arms[i];
        ArmTarget {
            streaming: arm.streaming,
            fixed_orientation: arm.fixed_orientation,
            endpoint_in_base: clutch
                .zip(mapped)
                .map(|(clutch, mapped)| self.streamed_target(side, &mapped, &clutch)),
            gripper,
            engage_refused,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Baxter;

    pub(crate) fn hand_at(x: f64, y: f64, z: f64) -> Hand {
        Hand {
            pose: Pose::translation(x, y, z),
            grip: 0.0,
            trigger: 0.0,
            touchpad: false,
            menu: false,
        }
    }

    fn frame(left: Option<Hand>, right: Option<Hand>) -> OperatorFrame {
        OperatorFrame {
            t: 0.0,
            head: Pose::translation(0.0, 1.6, 0.0),
            left,
            right,
        }
    }

    fn setup(mode: MappingMode) -> (Baxter, TeleopMapping, RobotState) {
        let baxter = Baxter::embedded().unwrap();
        let config = TeleopConfig {
            mode,
            ..TeleopConfig::for_baxter(&baxter)
        };
        let mapping = TeleopMapping::new(&baxter, config);
        let state = RobotState::at_rest(&baxter, 0.0);
        (baxter, mapping, state)
    }

    #[test]
    fn hand_forward_left_up_moves_the_endpoint_forward_left_up() {
        let (_, mut mapping, state) = setup(MappingMode::Absolute);
        let mut hand = hand_at(-0.2, 1.2, -0.4);
        hand.grip = 1.0;
        let a = mapping.map(&frame(Some(hand), None), &state).arms[0];
        let a = a.endpoint_in_base.unwrap().translation.vector;
        // 10 cm forward (-z), 10 cm left (-x), 10 cm up (+y) in the stage frame.
        hand.pose = Pose::translation(-0.3, 1.3, -0.5);
        let b = mapping.map(&frame(Some(hand), None), &state).arms[0];
        let b = b.endpoint_in_base.unwrap().translation.vector;
        let expected = Vector3::new(0.1, 0.1, 0.1) * 1.3;
        assert!((b - a - expected).norm() < 1e-12, "{}", b - a);
    }

    #[test]
    fn calibration_maps_the_neutral_hold_onto_neutral_endpoints() {
        let (baxter, mut mapping, state) = setup(MappingMode::Absolute);
        let mut left = hand_at(-0.2, 1.2, -0.35);
        let mut right = hand_at(0.25, 1.15, -0.3);
        right.pose.rotation = UnitQuaternion::from_euler_angles(0.3, -0.2, 0.1);
        left.menu = true;
        let targets = mapping.map(&frame(Some(left), Some(right)), &state);
        assert!(targets.calibrated);
        left.menu = false;
        left.grip = 1.0;
        right.grip = 1.0;
        let targets = mapping.map(&frame(Some(left), Some(right)), &state);
        for side in Side::BOTH {
            let got = targets.arms[side as usize].endpoint_in_base.unwrap();
            let want = baxter.neutral_endpoint_in_base(side);
            assert!((got.translation.vector - want.translation.vector).norm() < 1e-12);
            assert!(got.rotation.angle_to(&want.rotation) < 1e-9);
        }
    }

    #[test]
    fn relative_mode_engages_without_a_jump_absolute_jumps() {
        for (mode, jumps) in [
            (MappingMode::Relative, false),
            (MappingMode::Absolute, true),
        ] {
            let (_, mut mapping, state) = setup(mode);
            let mut hand = hand_at(0.3, 0.9, -0.1);
            hand.grip = 1.0;
            let t = mapping.map(&frame(Some(hand), None), &state).arms[0];
            let first = t.endpoint_in_base.unwrap();
            let endpoint = state.left.endpoint_in_base;
            let jump = (first.translation.vector - endpoint.translation.vector).norm();
            assert_eq!(jump > 0.05, jumps, "{mode:?}: jump {jump}");
            if !jumps {
                assert!(first.rotation.angle_to(&endpoint.rotation) < 1e-12);
                hand.pose.translation.vector.y += 0.1;
                let t = mapping.map(&frame(Some(hand), None), &state).arms[0];
                let up =
                    t.endpoint_in_base.unwrap().translation.vector - endpoint.translation.vector;
                assert!((up - Vector3::new(0.0, 0.0, 0.13)).norm() < 1e-12);
            }
        }
    }

    #[test]
    fn buttons_toggle_streaming_orientation_and_drive_the_gripper() {
        let (_, mut mapping, state) = setup(MappingMode::Relative);
        let mut hand = hand_at(0.3, 1.2, -0.3);
        let mut step = |hand: &Hand| mapping.map(&frame(None, Some(*hand)), &state).arms[1];
        assert!(step(&hand).endpoint_in_base.is_none(), "not streaming yet");
        hand.grip = 1.0;
        assert!(step(&hand).streaming);
        hand.touchpad = true;
        let t = step(&hand);
        assert!(t.fixed_orientation);
        let down = t.endpoint_in_base.unwrap().rotation * Vector3::z();
        assert!((down + Vector3::z()).norm() < 1e-12, "gripper points down");
        hand.touchpad = false;
        hand.trigger = 1.0;
        assert_eq!(step(&hand).gripper, Some(GripperCommand::CLOSE));
        assert_eq!(step(&hand).gripper, None, "only on the edge");
        hand.trigger = 0.0;
        assert_eq!(step(&hand).gripper, Some(GripperCommand::OPEN));
        hand.grip = 0.0;
        step(&hand);
        hand.grip = 1.0;
        let t = step(&hand);
        assert!(
            !t.streaming && t.endpoint_in_base.is_none(),
            "second press stops"
        );
    }

    #[test]
    fn head_yaw_pans_with_zero_and_clamp() {
        let (_, mut mapping, state) = setup(MappingMode::Relative);
        let mut f = frame(None, None);
        f.head.rotation = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), 0.4);
        assert!((mapping.map(&f, &state).head.unwrap().pan - 0.4).abs() < 1e-12);
        f.head.rotation = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), 2.0);
        assert_eq!(mapping.map(&f, &state).head.unwrap().pan, 1.3963);
        let mut config = *mapping.config();
        config.head_yaw_zero = 3.0;
        let mut mapping = TeleopMapping::new(&Baxter::embedded().unwrap(), config);
        f.head.rotation = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), -3.0);
        // -3 - 3 wraps to 2π - 6 ≈ 0.283.
        let pan = mapping.map(&f, &state).head.unwrap().pan;
        assert!((pan - (std::f64::consts::TAU - 6.0)).abs() < 1e-12);
    }
}
