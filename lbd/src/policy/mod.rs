//! Reproduction: from the robot's current state to the next command, by GMR and the optimal
//! controller, with the gripper driven by where the hand is rather than by time.
//!
//! Each step advances the time input (the demonstration's step index) and asks the mixture for
//! the hand as seen from every task frame at that time; the controller fuses those into one target.
//! Time advances per step, never by the wall clock, so a slow iteration slows the reproduction down
//! instead of skipping part of it. With adaptive time scaling it also advances only as fast as the
//! arm actually converges, so a slow arm never skips the grasp.

mod error;
mod ideal;
mod regression;
mod reproduction;
mod settings;
mod step;

pub use error::ReproductionError;
pub use ideal::{reproduce_ideal, reproduce_ideal_arms};
pub use regression::TaskRegression;
pub use reproduction::ReproductionPolicy;
pub use settings::{ReproductionSettings, TimeScaling};
pub use step::{ArmStep, HandState, ReproductionStep, TaskStep};
