//! The whole mission with no robot, no headset and no GPU: a scripted operator teaches the
//! simulated Baxter a task (the thesis's grab-and-place, stack, handover, …) through the same
//! session, teleop mapping, recorder, training and reproduction a person at the workstation
//! uses ([`demo`]), the report of what happened ([`report`], with [`plots`]), and experiments
//! run that way ([`experiments`]: the thesis's regressions over time ([`regression`]), its
//! gripper experiment ([`gripper_trials`]), teleoperation's lag ([`teleop_lag`]), clearing the
//! table ([`clear_table`]), a slow arm ([`slow_arm`]) and the model from the MCAP recordings
//! against the one from the CSVs ([`mcap_model`])).

pub mod clear_table;
pub mod demo;
pub mod experiments;
pub mod gripper_trials;
pub mod mcap_model;
pub mod operator;
pub mod plots;
pub mod regression;
mod regression_plots;
pub mod report;
pub mod slow_arm;
pub mod teleop_lag;
pub mod trial_session;
