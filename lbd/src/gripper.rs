//! The gripper policy: a regression target in [0, 1] becomes open/closed with hysteresis, so the
//! gripper never chatters where the target hovers around one half.

use serde::{Deserialize, Serialize};

/// The gripper's state or command.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Grip {
    /// Fingers apart (0 in the demonstration files).
    Open,
    /// Fingers together, holding the object (1 in the files).
    Closed,
}

impl Grip {
    /// The value demonstrations use: 0 open, 1 closed.
    pub fn as_value(self) -> f64 {
        match self {
            Grip::Open => 0.0,
            Grip::Closed => 1.0,
        }
    }

    /// The state a demonstration value stands for (closed from one half up).
    pub fn from_value(value: f64) -> Self {
        if value >= 0.5 {
            Grip::Closed
        } else {
            Grip::Open
        }
    }
}

/// Thresholds of the hysteresis. The thesis's: close above 0.6, open below 0.4.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GripperHysteresis {
    /// An open gripper closes when the target rises above this. Default 0.6.
    pub close_above: f64,
    /// A closed gripper opens when the target falls below this. Default 0.4.
    pub open_below: f64,
}

impl Default for GripperHysteresis {
    fn default() -> Self {
        Self {
            close_above: 0.6,
            open_below: 0.4,
        }
    }
}

impl GripperHysteresis {
    /// The command given the gripper's `current` state and the regression `target`; a NaN target
    /// keeps the current state.
    pub fn next(&self, current: Grip, target: f64) -> Grip {
        match current {
            Grip::Open if target > self.close_above => Grip::Closed,
            Grip::Closed if target < self.open_below => Grip::Open,
            unchanged => unchanged,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn switches_only_past_the_far_threshold() {
        let h = GripperHysteresis::default();
        assert_eq!(h.next(Grip::Open, 0.55), Grip::Open);
        assert_eq!(h.next(Grip::Open, 0.61), Grip::Closed);
        assert_eq!(h.next(Grip::Closed, 0.45), Grip::Closed);
        assert_eq!(h.next(Grip::Closed, 0.39), Grip::Open);
        assert_eq!(h.next(Grip::Closed, f64::NAN), Grip::Closed);
        assert_eq!(Grip::from_value(Grip::Closed.as_value()), Grip::Closed);
    }
}
