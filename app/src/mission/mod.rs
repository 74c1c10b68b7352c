//! The whole mission with no robot, no headset and no GPU: a scripted operator teaches the
//! simulated Baxter through the same session, teleop mapping, recorder, training and
//! reproduction a person at the workstation uses ([`demo`]), the report of what happened
//! ([`report`], with [`plots`]), and experiments run that way ([`experiments`]).

pub mod demo;
pub mod experiments;
pub mod operator;
pub mod plots;
pub mod report;
