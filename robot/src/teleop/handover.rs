//! Handing an object over from the right hand to the left, as an operator with both hands on the
//! controllers does it (`assets/tasks/handover.toml`): the right hand picks the object and brings
//! it to the handover point; the left comes down beside it and closes; the right opens, rises
//! clear of the object and draws back to its side, out of the left's way; the left lifts the
//! object, carries it over the box and opens. Each hand is a [`ScriptedOperator`] of its
//! own, timed so that the hands meet; [`BothHands`] puts their frames together.

use nalgebra::{Point3, Vector3};

use super::grab_and_place::GrabAndPlace;
use super::operator::OperatorFrame;
use super::script::{OperatorAction, ScriptedOperator};
use crate::RobotState;

/// The handover's two scripts. The right's pick and the left's take-and-place are each a
/// [`GrabAndPlace`] (the left's "object" is the held object's centre at the handover, offset to
/// where the left closes), so every duration and offset of either is a field.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Handover {
    /// The right hand's pick of the object; its box is not used.
    pub right: GrabAndPlace,
    /// The left hand's take at the handover and its place over the box; its start pause is set
    /// by [`Self::actions`].
    pub left: GrabAndPlace,
    /// Where the right hand holds the object's centre at the handover, base frame.
    pub meet: Point3<f64>,
    /// The right's carry from the lift to the handover, seconds.
    pub carry_secs: f64,
    /// How long each hand waits beyond the other's action before its own, seconds.
    pub margin_secs: f64,
    /// How high over the handover point the right rises after opening, metres: its fingertips
    /// clear of the object's top.
    pub retreat_height_m: f64,
    /// How far the right then draws back to its side (-y), metres: the left lifts the object
    /// straight up, and it would lift it into the open right hand (its pads, bars and gripper
    /// base) waiting above.
    pub retreat_aside_m: f64,
}

impl Handover {
    /// Where the left closes beside the right at the handover, metres, toward the robot (-x):
    /// across the fingers' closing axis (y), where the left's 42 mm paddles still cover the
    /// object's faces, since along y one open pad would come down on the object's top. Toward
    /// the robot rather than away: the learned handover of `embody demo --task
    /// assets/tasks/handover.toml --seed 1 --trials 10 --k-max 16` did better so (physics 8 of
    /// 10 against 6, kinematic 9 against 8, 2026-12-25).
    pub const LEFT_BESIDE_M: f64 = 0.01;

    /// The steady version: the object at `object`, held at `meet`, released over the box at
    /// `box_bottom`.
    pub fn plain(object: Point3<f64>, meet: Point3<f64>, box_bottom: Point3<f64>) -> Self {
        let beside = meet - Vector3::x() * Self::LEFT_BESIDE_M;
        Self {
            right: GrabAndPlace::plain(object, meet),
            left: GrabAndPlace::plain(beside, box_bottom),
            meet,
            carry_secs: 2.5,
            margin_secs: 0.5,
            retreat_height_m: 0.1,
            retreat_aside_m: 0.15,
        }
    }

    /// Each hand's actions, `(right, left)`, equally long: the left starts once the right holds
    /// the object at the handover point, the right opens once the left has closed, the left goes
    /// on once the right has drawn back to its side.
    pub fn actions(&self) -> (Vec<OperatorAction>, Vec<OperatorAction>) {
        let secs = |actions: &[OperatorAction]| actions.iter().map(OperatorAction::secs).sum();
        let up = |h: f64| Vector3::new(0.0, 0.0, h);
        let holding_at = self.meet - up(GrabAndPlace::GRASP_BELOW_CENTRE_M);
        let risen = holding_at + up(self.retreat_height_m);
        let mut right = self.right.pick();
        right.extend([
            OperatorAction::Reach {
                endpoint_in_base: self.right.object
                    + self.right.aim_error_m
                    + up(self.right.lift_height_m),
                secs: self.right.lift_secs,
                bow_m: Vector3::zeros(),
            },
            OperatorAction::Reach {
                endpoint_in_base: holding_at,
                secs: self.carry_secs,
                bow_m: self.right.carry_bow_m,
            },
        ]);
        let right_there: f64 = secs(&right);
        let left = GrabAndPlace {
            start_pause_secs: right_there + self.margin_secs,
            ..self.left
        };
        let mut left_actions = left.pick();
        let left_closed: f64 = secs(&left_actions);
        right.extend([
            OperatorAction::Hold {
                secs: left_closed + self.margin_secs - right_there,
            },
            OperatorAction::ReleaseTrigger,
            OperatorAction::Hold {
                secs: self.margin_secs,
            },
            OperatorAction::Reach {
                endpoint_in_base: risen,
                secs: self.right.lift_secs,
                bow_m: Vector3::zeros(),
            },
            OperatorAction::Reach {
                endpoint_in_base: risen - Vector3::y() * self.retreat_aside_m,
                secs: self.right.lift_secs,
                bow_m: Vector3::zeros(),
            },
        ]);
        let right_away: f64 = secs(&right);
        left_actions.push(OperatorAction::Hold {
            secs: right_away - left_closed,
        });
        left_actions.extend(left.place());
        let (right_secs, left_secs): (f64, f64) = (secs(&right), secs(&left_actions));
        let pad = |actions: &mut Vec<OperatorAction>, secs: f64| {
            actions.push(OperatorAction::Hold { secs });
        };
        pad(&mut right, (left_secs - right_secs).max(0.0));
        pad(&mut left_actions, (right_secs - left_secs).max(0.0));
        (right, left_actions)
    }
}

/// Two one-handed operators as one person: each hand's pose and buttons from its own script,
/// the head from the right's.
#[derive(Clone, Debug)]
pub struct BothHands {
    /// The right hand's operator.
    pub right: ScriptedOperator,
    /// The left hand's operator.
    pub left: ScriptedOperator,
}

impl BothHands {
    /// The frame at time `t` with the robot's newest `state`; `None` once both are done.
    pub fn frame(&mut self, t: f64, state: &RobotState) -> Option<OperatorFrame> {
        let right = self.right.frame(t, state);
        let left = self.left.frame(t, state);
        match (right, left) {
            (Some(mut frame), Some(left)) => {
                frame.left = left.left;
                Some(frame)
            }
            (one, other) => one.or(other),
        }
    }

    /// Whether both are done.
    pub fn is_done(&self) -> bool {
        self.right.is_done() && self.left.is_done()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_hands_meet_in_turn_and_end_together() {
        let task = Handover::plain(
            Point3::new(0.65, -0.25, -0.155),
            Point3::new(0.7, 0.0, 0.0),
            Point3::new(0.55, 0.4, -0.17),
        );
        let (right, left) = task.actions();
        let secs = |actions: &[OperatorAction]| -> f64 { actions.iter().map(|a| a.secs()).sum() };
        assert!((secs(&right) - secs(&left)).abs() < 1e-9);
        // When each trigger changes, from the start.
        let at = |actions: &[OperatorAction], wanted: OperatorAction| -> f64 {
            let i = actions.iter().position(|a| *a == wanted).unwrap();
            secs(&actions[..i])
        };
        let right_close = at(&right, OperatorAction::PullTrigger);
        let right_open = at(&right, OperatorAction::ReleaseTrigger);
        let left_close = at(&left, OperatorAction::PullTrigger);
        let left_open = at(&left, OperatorAction::ReleaseTrigger);
        assert!(right_close < left_close && left_close < right_open && right_open < left_open);
        // The left starts moving only once the right is at the handover point (before its wait,
        // release, pause, rise, draw back and the end's pad).
        let right_there = secs(&right[..right.len() - 6]);
        assert!(
            left.iter()
                .position(|a| *a == OperatorAction::Engage)
                .is_some()
        );
        assert!(at(&left, OperatorAction::Engage) > right_there);
    }
}
