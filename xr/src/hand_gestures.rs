//! A bare hand as a controller's buttons: a pinch (thumb and index tips together, with
//! hysteresis, the middle finger out) is the trigger, so it closes the gripper and opening it releases; a fist held
//! half a second is the grip, so it toggles streaming.

use std::time::Duration;

use nalgebra::Point3;

/// Settings of the gestures.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GestureConfig {
    /// Thumb and index tips closer than this pinch, metres (default 0.02).
    pub pinch_close_m: f64,
    /// A pinch ends when the tips are farther apart than this, metres (default 0.03).
    pub pinch_open_m: f64,
    /// The index, middle, ring and little tips all closer than this to the palm make a fist,
    /// metres (default 0.06).
    pub fist_tip_to_palm_m: f64,
    /// How long a fist is held before it counts (default 0.5 s).
    pub fist_hold: Duration,
}

impl Default for GestureConfig {
    fn default() -> Self {
        Self {
            pinch_close_m: 0.02,
            pinch_open_m: 0.03,
            fist_tip_to_palm_m: 0.06,
            fist_hold: Duration::from_millis(500),
        }
    }
}

/// The joints the gestures read, in one frame (metres).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct GestureJoints {
    pub(crate) palm: Point3<f64>,
    pub(crate) thumb_tip: Point3<f64>,
    /// Index, middle, ring, little.
    pub(crate) finger_tips: [Point3<f64>; 4],
}

/// The buttons a hand's gestures stand for this frame.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct GestureButtons {
    /// 1 while pinching.
    pub(crate) trigger: f32,
    /// 1 from when a fist has been held long enough until it opens.
    pub(crate) grip: f32,
}

/// One hand's gesture state.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Gestures {
    pinching: bool,
    fist_since_secs: Option<f64>,
}

impl Gestures {
    /// This frame's buttons from `joints` at `t_secs`; `None` (the hand is not tracked)
    /// releases everything.
    pub(crate) fn update(
        &mut self,
        config: &GestureConfig,
        t_secs: f64,
        joints: Option<&GestureJoints>,
    ) -> GestureButtons {
        let Some(j) = joints else {
            *self = Self::default();
            return GestureButtons::default();
        };
        let fist = j
            .finger_tips
            .iter()
            .all(|tip| (tip - j.palm).norm() < config.fist_tip_to_palm_m);
        let since = if fist {
            *self.fist_since_secs.get_or_insert(t_secs)
        } else {
            self.fist_since_secs = None;
            t_secs
        };
        let held = fist && t_secs - since >= config.fist_hold.as_secs_f64();
        // A fist brings the thumb to the index too: a pinch is made with the middle finger out.
        let middle_out = (j.finger_tips[1] - j.palm).norm() >= config.fist_tip_to_palm_m;
        let pinch_m = (j.thumb_tip - j.finger_tips[0]).norm();
        self.pinching = middle_out
            && if self.pinching {
                pinch_m <= config.pinch_open_m
            } else {
                pinch_m < config.pinch_close_m
            };
        let on = |b: bool| if b { 1.0 } else { 0.0 };
        GestureButtons {
            trigger: on(self.pinching),
            grip: on(held),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Thumb `pinch_m` from the index; the index `index_m` and the other tips `others_m` from
    /// the palm.
    fn joints(pinch_m: f64, index_m: f64, others_m: f64) -> GestureJoints {
        let index = Point3::new(index_m, 0.0, 0.0);
        let other = Point3::new(0.0, 0.0, others_m);
        GestureJoints {
            palm: Point3::origin(),
            thumb_tip: index + nalgebra::Vector3::new(0.0, pinch_m, 0.0),
            finger_tips: [index, other, other, other],
        }
    }

    fn hand(pinch_m: f64, tips_to_palm_m: f64) -> GestureJoints {
        joints(pinch_m, tips_to_palm_m, tips_to_palm_m)
    }

    #[test]
    fn a_pinch_has_hysteresis_and_a_fist_counts_after_half_a_second() {
        let config = GestureConfig::default();
        let mut g = Gestures::default();
        let mut at = |t: f64, j: Option<GestureJoints>| g.update(&config, t, j.as_ref());
        assert_eq!(at(0.0, Some(hand(0.05, 0.1))).trigger, 0.0);
        assert_eq!(at(0.1, Some(hand(0.015, 0.1))).trigger, 1.0);
        assert_eq!(
            at(0.2, Some(hand(0.025, 0.1))).trigger,
            1.0,
            "still pinching"
        );
        assert_eq!(at(0.3, Some(hand(0.035, 0.1))).trigger, 0.0);
        assert_eq!(at(1.0, Some(hand(0.05, 0.04))).grip, 0.0, "a fist begins");
        assert_eq!(at(1.4, Some(hand(0.05, 0.04))).grip, 0.0);
        assert_eq!(at(1.5, Some(hand(0.05, 0.04))).grip, 1.0, "held 0.5 s");
        assert_eq!(at(1.6, Some(hand(0.05, 0.1))).grip, 0.0, "opened");
        assert_eq!(
            at(1.7, Some(joints(0.015, 0.04, 0.1))).trigger,
            1.0,
            "a pinch"
        );
        let fist_with_thumb_in = Some(hand(0.01, 0.04));
        assert_eq!(
            at(1.8, fist_with_thumb_in).trigger,
            0.0,
            "a fist is no pinch"
        );
        assert_eq!(at(2.5, None), GestureButtons::default(), "lost: released");
    }
}
