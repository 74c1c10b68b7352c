//! Button edges from sampled values, with hysteresis on the analog grip and trigger.

use super::operator::Hand;

/// An analog value counts as pressed above this, and as released again below [`RELEASE`].
const PRESS: f32 = 0.6;
const RELEASE: f32 = 0.4;

/// Which buttons went down or up since the previous frame.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ButtonEdges {
    /// The grip was squeezed.
    pub grip_pressed: bool,
    /// The trigger was pulled.
    pub trigger_pressed: bool,
    /// The trigger was let go.
    pub trigger_released: bool,
    /// The touchpad was clicked.
    pub touchpad_pressed: bool,
    /// The menu button was pressed.
    pub menu_pressed: bool,
}

/// The held state of one hand's buttons, to find edges.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Buttons {
    grip: bool,
    trigger: bool,
    touchpad: bool,
    menu: bool,
}

impl Buttons {
    /// Takes this frame's `hand` (`None`: not tracked, all released) and returns the edges.
    pub fn update(&mut self, hand: Option<&Hand>) -> ButtonEdges {
        let analog = |held: bool, value: f32| {
            if held { value > RELEASE } else { value > PRESS }
        };
        let now = match hand {
            Some(h) => Self {
                grip: analog(self.grip, h.grip),
                trigger: analog(self.trigger, h.trigger),
                touchpad: h.touchpad,
                menu: h.menu,
            },
            None => Self::default(),
        };
        let edges = ButtonEdges {
            grip_pressed: now.grip && !self.grip,
            trigger_pressed: now.trigger && !self.trigger,
            trigger_released: !now.trigger && self.trigger,
            touchpad_pressed: now.touchpad && !self.touchpad,
            menu_pressed: now.menu && !self.menu,
        };
        *self = now;
        edges
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Pose;

    fn hand(grip: f32, trigger: f32) -> Hand {
        Hand {
            pose: Pose::identity(),
            grip,
            trigger,
            touchpad: false,
            menu: false,
        }
    }

    #[test]
    fn analog_values_have_hysteresis() {
        let mut b = Buttons::default();
        assert!(!b.update(Some(&hand(0.5, 0.0))).grip_pressed);
        assert!(b.update(Some(&hand(0.7, 0.0))).grip_pressed);
        assert!(!b.update(Some(&hand(0.5, 0.0))).grip_pressed, "still held");
        b.update(Some(&hand(0.3, 0.0)));
        assert!(
            b.update(Some(&hand(0.7, 0.0))).grip_pressed,
            "pressed again"
        );
        assert!(b.update(Some(&hand(0.0, 0.9))).trigger_pressed);
        assert!(b.update(None).trigger_released, "losing tracking releases");
    }
}
