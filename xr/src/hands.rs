//! Bare hands (`XR_EXT_hand_tracking`): each tracked hand as a controller for the teleop
//! mapping (the palm's pose, filtered; a pinch as the trigger; a fist held as the grip), and
//! which of a controller and a hand drives each arm.

use embody_robot::{Hand, Pose};
use nalgebra::Point3;

use crate::convert::pose_from_xr;
use crate::error::{XrError, runtime};
use crate::hand_gestures::{GestureConfig, GestureJoints, Gestures};
use crate::one_euro::{OneEuroConfig, PoseFilter};

/// The joints OpenXR reports per hand (`XR_HAND_JOINT_COUNT_EXT`).
pub const HAND_JOINTS: usize = openxr::HAND_JOINT_COUNT;

/// Settings of bare-hand input.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct HandConfig {
    /// Pinch and fist.
    pub gestures: GestureConfig,
    /// The filter on the palm's pose, which keeps the hand's jitter out of the arm.
    pub filter: OneEuroConfig,
}

/// What the operator picked to drive the arms.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum InputChoice {
    /// A located controller, else a tracked hand: putting the controllers down switches to
    /// the hands.
    #[default]
    Auto,
    /// Controllers only.
    Controllers,
    /// Bare hands only.
    Hands,
}

/// What drives an arm this frame.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
pub enum ArmInput {
    /// A controller.
    Controller,
    /// A tracked bare hand.
    Hand,
}

/// One tracked hand this frame, in the base space (STAGE, else LOCAL).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrackedHand {
    /// The hand as a controller: the palm's pose (filtered), pinch as the trigger, a fist held
    /// as the grip.
    pub hand: Hand,
    /// Each joint's position, OpenXR's order (palm, wrist, thumb to little finger), metres;
    /// the palm's where a joint was not located.
    pub joints: [Point3<f64>; HAND_JOINTS],
}

/// Per side, what drives the arm under `choice`: the controller's reading or the hand's.
pub(crate) fn choose(
    choice: InputChoice,
    controller: Option<Hand>,
    hand: Option<Hand>,
) -> Option<(Hand, ArmInput)> {
    let controller = controller.map(|c| (c, ArmInput::Controller));
    let hand = hand.map(|h| (h, ArmInput::Hand));
    match choice {
        InputChoice::Auto => controller.or(hand),
        InputChoice::Controllers => controller,
        InputChoice::Hands => hand,
    }
}

/// Both hands' trackers, with their gestures and filters.
pub(crate) struct HandTracking {
    trackers: [openxr::HandTracker; 2],
    gestures: [Gestures; 2],
    filters: [PoseFilter; 2],
    config: HandConfig,
}

impl HandTracking {
    /// A tracker per hand (the instance has `XR_EXT_hand_tracking` and the system supports it).
    pub(crate) fn new<G: openxr::Graphics>(
        session: &openxr::Session<G>,
        config: HandConfig,
    ) -> Result<Self, XrError> {
        let tracker = |hand| {
            session
                .create_hand_tracker(hand)
                .map_err(runtime("xrCreateHandTrackerEXT"))
        };
        Ok(Self {
            trackers: [tracker(openxr::Hand::LEFT)?, tracker(openxr::Hand::RIGHT)?],
            gestures: [Gestures::default(); 2],
            filters: [
                PoseFilter::new(config.filter),
                PoseFilter::new(config.filter),
            ],
            config,
        })
    }

    /// Takes new settings; the filters go on from where they are (the arm does not jump).
    pub(crate) fn set_config(&mut self, config: HandConfig) {
        self.config = config;
        for filter in &mut self.filters {
            filter.set_config(config.filter);
        }
    }

    /// Both hands at `time` in `base` (`t_secs` on the process clock, for the filter and the
    /// fist's hold); a hand not tracked, or whose palm is not located, is `None`.
    pub(crate) fn read(
        &mut self,
        base: &openxr::Space,
        time: openxr::Time,
        t_secs: f64,
    ) -> Result<[Option<TrackedHand>; 2], XrError> {
        let mut out = [None; 2];
        for (i, slot) in out.iter_mut().enumerate() {
            let located = base
                .locate_hand_joints(&self.trackers[i], time)
                .map_err(runtime("xrLocateHandJointsEXT"))?;
            let Some((located, palm)) =
                located.and_then(|joints| joint_pose(&joints[0]).map(|palm| (joints, palm)))
            else {
                self.filters[i].reset();
                self.gestures[i].update(&self.config.gestures, t_secs, None);
                continue;
            };
            let palm_at = Point3::from(palm.translation.vector);
            let joints = std::array::from_fn(|j| {
                joint_pose(&located[j]).map_or(palm_at, |p| Point3::from(p.translation.vector))
            });
            let tip = |joint: openxr::HandJoint| joints[joint.into_raw() as usize];
            let gesture_joints = GestureJoints {
                palm: palm_at,
                thumb_tip: tip(openxr::HandJoint::THUMB_TIP),
                finger_tips: [
                    tip(openxr::HandJoint::INDEX_TIP),
                    tip(openxr::HandJoint::MIDDLE_TIP),
                    tip(openxr::HandJoint::RING_TIP),
                    tip(openxr::HandJoint::LITTLE_TIP),
                ],
            };
            let buttons =
                self.gestures[i].update(&self.config.gestures, t_secs, Some(&gesture_joints));
            *slot = Some(TrackedHand {
                hand: Hand {
                    pose: self.filters[i].filter(t_secs, &palm),
                    grip: buttons.grip,
                    trigger: buttons.trigger,
                    touchpad: false,
                    menu: false,
                },
                joints,
            });
        }
        Ok(out)
    }
}

/// A joint's pose when both its position and orientation are valid.
fn joint_pose(joint: &openxr::HandJointLocation) -> Option<Pose> {
    let valid =
        openxr::SpaceLocationFlags::POSITION_VALID | openxr::SpaceLocationFlags::ORIENTATION_VALID;
    if joint.location_flags.contains(valid) {
        pose_from_xr(&joint.pose)
    } else {
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn hand(grip: f32) -> Hand {
        Hand {
            pose: Pose::identity(),
            grip,
            trigger: 0.0,
            touchpad: false,
            menu: false,
        }
    }

    #[test]
    fn auto_takes_a_located_controller_and_falls_back_to_the_hand() {
        let (c, h) = (Some(hand(1.0)), Some(hand(0.0)));
        assert_eq!(
            choose(InputChoice::Auto, c, h),
            Some((hand(1.0), ArmInput::Controller))
        );
        assert_eq!(
            choose(InputChoice::Auto, None, h),
            Some((hand(0.0), ArmInput::Hand))
        );
        assert_eq!(
            choose(InputChoice::Hands, c, h),
            Some((hand(0.0), ArmInput::Hand))
        );
        assert_eq!(choose(InputChoice::Hands, c, None), None);
        assert_eq!(choose(InputChoice::Controllers, None, h), None);
    }
}
