//! How a reproduction runs: the pace of its time input and its gains.

use serde::{Deserialize, Serialize};

use crate::gmr::GmrCovariance;
use crate::gripper::{GripperControl, GripperHysteresis};

/// How the time input advances.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", tag = "mode")]
pub enum TimeScaling {
    /// At the demonstrated pace, whatever the arm does (the thesis).
    Demonstrated,
    /// At the demonstrated pace while the hand is within `tolerance_m` of the last target,
    /// slowing linearly to a stop at twice that: an arm that cannot follow holds the time input
    /// (the reproduction then ends at its timeout).
    Adaptive {
        /// Tracking error (metres) below which time runs at full pace.
        tolerance_m: f64,
    },
}

/// Settings of a reproduction.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ReproductionSettings {
    /// Commands per second. Default 10 (the thesis).
    pub rate_hz: f64,
    /// How the time input advances. Default adaptive with a 2 cm tolerance.
    pub time_scaling: TimeScaling,
    /// The gripper's thresholds. Default close above 0.6, open below 0.4.
    pub hysteresis: GripperHysteresis,
    /// The regression's covariance formula. Default the law of total covariance.
    pub covariance: GmrCovariance,
    /// What the gripper's target comes from. Default the relations and the gripper's state.
    pub gripper: GripperControl,
}

impl Default for ReproductionSettings {
    fn default() -> Self {
        Self {
            rate_hz: 10.0,
            time_scaling: TimeScaling::Adaptive { tolerance_m: 0.02 },
            hysteresis: GripperHysteresis::default(),
            covariance: GmrCovariance::TotalCovariance,
            gripper: GripperControl::default(),
        }
    }
}
