//! What the operator does in one instant.

use crate::Pose;

/// One hand controller.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hand {
    /// The controller's grip pose in the stage frame (`stage_from_grip`, OpenXR conventions:
    /// -z points where the fist points, +y out of the thumb).
    pub pose: Pose,
    /// Grip (squeeze) value, 0 released to 1 pressed.
    pub grip: f32,
    /// Trigger value, 0 released to 1 pressed.
    pub trigger: f32,
    /// The touchpad (or thumbstick) is clicked.
    pub touchpad: bool,
    /// The menu button is pressed.
    pub menu: bool,
}

/// Head and hands at time `t`, in the OpenXR stage frame (x right, y up, -z forward).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OperatorFrame {
    /// When the frame was sampled, seconds on the process's monotonic clock.
    pub t: f64,
    /// The headset's pose in the stage frame.
    pub head: Pose,
    /// The left controller, if tracked.
    pub left: Option<Hand>,
    /// The right controller, if tracked.
    pub right: Option<Hand>,
}

impl OperatorFrame {
    /// The hand that drives Baxter's arm on `side`.
    pub fn hand(&self, side: crate::Side) -> Option<&Hand> {
        match side {
            crate::Side::Left => self.left.as_ref(),
            crate::Side::Right => self.right.as_ref(),
        }
    }
}
