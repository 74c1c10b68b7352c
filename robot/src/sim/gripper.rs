//! Baxter's electric gripper: a position from 0 (closed) to 100 (open) that refuses to move
//! until calibrated, and stops on an object in between, which it then squeezes with its holding
//! force (in the physical world; the kinematic one welds the object to the hand).

use crate::{FINGER_TRAVEL_M, GripperState};

/// Gap between the finger pads when closed, metres: the paddle tips' inner faces in the URDF's
/// collision geometry (tip frames at ±15.75 mm, pads 6.5 mm thick centred 4.5 mm inward).
pub const CLOSED_GAP_M: f64 = 0.016;

/// Percent of travel per second: full travel in half a second (a simulator choice).
const SPEED_PERCENT_PER_SEC: f64 = 200.0;

/// The force the gripper closes with at 100 percent, newtons. Rethink's SDK sets the electric
/// gripper's forces in percent of its maximum (`baxter_interface.Gripper.set_holding_force`) and
/// does not give the maximum in newtons: 40 N is a simulator choice.
pub const MAX_FORCE_N: f64 = 40.0;

/// The SDK's default holding force, percent of the maximum (`baxter_interface/gripper.py`).
pub const DEFAULT_HOLDING_FORCE_PERCENT: f64 = 30.0;

/// One simulated gripper.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SimGripper {
    calibrated: bool,
    position: f64,
    target: f64,
    /// Where an object between the fingers stops them, percent.
    blocked_at: Option<f64>,
    /// The force the pads squeeze a grasped object with, newtons: with none, nothing stays held.
    holding_force_n: f64,
}

impl Default for SimGripper {
    fn default() -> Self {
        Self {
            calibrated: false,
            position: 100.0,
            target: 100.0,
            blocked_at: None,
            holding_force_n: MAX_FORCE_N * DEFAULT_HOLDING_FORCE_PERCENT / 100.0,
        }
    }
}

impl SimGripper {
    /// The gap between the pads at `position` percent, metres.
    pub fn gap_at(position: f64) -> f64 {
        CLOSED_GAP_M + 2.0 * FINGER_TRAVEL_M * position.clamp(0.0, 100.0) / 100.0
    }

    /// The position at which the pads are `gap` metres apart, percent (clamped to 0..100).
    pub fn position_for_gap(gap: f64) -> f64 {
        ((gap - CLOSED_GAP_M) / (2.0 * FINGER_TRAVEL_M) * 100.0).clamp(0.0, 100.0)
    }

    /// Calibrates (at once in the simulator) and opens.
    pub fn calibrate(&mut self) {
        self.calibrated = true;
        self.target = 100.0;
    }

    /// Whether it has been calibrated.
    pub fn is_calibrated(&self) -> bool {
        self.calibrated
    }

    /// Sets a target position; refused (returns false) until calibrated.
    pub fn go(&mut self, position: f64) -> bool {
        if !self.calibrated {
            return false;
        }
        self.target = position.clamp(0.0, 100.0);
        if self.target > self.position {
            self.blocked_at = None;
        }
        true
    }

    /// Current position, percent.
    pub fn position(&self) -> f64 {
        self.position
    }

    /// Whether it is closing (target below the position, or held on an object).
    pub fn is_closing(&self) -> bool {
        self.target < self.position || self.blocked_at.is_some()
    }

    /// Stops the fingers at `position` because an object is there.
    pub(crate) fn block_at(&mut self, position: f64) {
        self.blocked_at = Some(position);
    }

    /// The fingers, stopped on an object, close on by up to `percent` (as far as their speed
    /// takes them in `dt`), their stop with them: a force-controlled gripper closes until it
    /// squeezes with its holding force, also on an object that turns square between its pads.
    pub(crate) fn close_on(&mut self, percent: f64, dt: f64) {
        if let Some(b) = self.blocked_at.as_mut() {
            let by = percent.clamp(0.0, SPEED_PERCENT_PER_SEC * dt);
            *b = (*b - by).max(self.target);
            self.position = self.position.min(*b);
        }
    }

    /// The object that stopped the fingers is gone from between them: they close on.
    pub(crate) fn unblock(&mut self) {
        self.blocked_at = None;
    }

    /// The force it squeezes a grasped object with, newtons (default 30 % of [`MAX_FORCE_N`],
    /// the SDK's default holding force).
    pub fn holding_force_n(&self) -> f64 {
        self.holding_force_n
    }

    /// Sets the holding force, newtons, clamped to 0..[`MAX_FORCE_N`] (what the SDK's
    /// `holding_force` percent sets on a Baxter); NaN is ignored.
    pub fn set_holding_force_n(&mut self, force_n: f64) {
        if force_n.is_finite() {
            self.holding_force_n = force_n.clamp(0.0, MAX_FORCE_N);
        }
    }

    /// Whether the fingers are stopped on an object.
    pub fn is_gripping(&self) -> bool {
        // Within a tenth of a percent: the object's width across the pads changes a little while
        // the arm settles.
        self.blocked_at.is_some_and(|b| self.position <= b + 0.1)
    }

    /// Advances `dt` seconds.
    pub fn step(&mut self, dt: f64) {
        let goal = match self.blocked_at {
            Some(b) => self.target.max(b),
            None => self.target,
        };
        let max = SPEED_PERCENT_PER_SEC * dt;
        self.position += (goal - self.position).clamp(-max, max);
    }

    /// The state as Baxter reports it.
    pub fn state(&self) -> GripperState {
        GripperState {
            calibrated: self.calibrated,
            ready: true,
            moving: (self.position - self.target).abs() > 1e-9 && !self.is_gripping(),
            gripping: self.is_gripping(),
            position: self.position,
            // The simulator senses no force: gripping, it is the force it holds with.
            force: if self.is_gripping() {
                self.holding_force_n / MAX_FORCE_N * 100.0
            } else {
                0.0
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn refuses_until_calibrated_then_moves_and_blocks() {
        let mut g = SimGripper::default();
        assert!(!g.go(0.0));
        g.calibrate();
        assert!(g.go(0.0));
        g.block_at(40.0);
        for _ in 0..100 {
            g.step(0.01);
        }
        assert!(g.is_gripping());
        assert!((g.position() - 40.0).abs() < 1e-9);
        assert!((g.state().force - DEFAULT_HOLDING_FORCE_PERCENT).abs() < 1e-9);
        g.set_holding_force_n(MAX_FORCE_N / 2.0);
        assert!((g.state().force - 50.0).abs() < 1e-9);
        assert!(g.go(100.0));
        g.step(0.01);
        assert!(!g.is_gripping());
        assert_eq!(g.state().force, 0.0);
        let gap = SimGripper::gap_at(SimGripper::position_for_gap(0.04));
        assert!((gap - 0.04).abs() < 1e-12);
    }
}
