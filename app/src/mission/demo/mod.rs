//! `embody demo`: the whole mission on the simulated Baxter, through the real paths, for any
//! task of picks and places: the thesis's grab-and-place (the default), stack
//! (`assets/tasks/stack.toml`), handover (`assets/tasks/handover.toml`), the left arm's
//! grab-and-place. A scripted operator gives N demonstrations through the teleop mapping with
//! the objects put down anew each time (the scene-setup port), the session's recorder writes
//! each (MCAP and CSV), the session trains on the CSVs read back (K by the criterion), and M
//! reproductions with new positions run through the command loop; each is judged by what the
//! simulator saw happen to the objects ([`crate::workstation::TaskOutcome`]).
//!
//! The session runs on a lockstep clock ([`crate::workstation::SimTime::Lockstep`]): the
//! simulator, the command loop and the operator take turns on one simulated clock, so the run
//! takes the wall time its computation takes, not the robot's time, and its stamps, rates and
//! timeouts are all on that clock. Over ROS ([`DemoSettings::ros`]) the robot is `embody sim`
//! on a master, in real time, its objects put down through the sim's scene-setup services, and
//! each task judged by where those services say the objects ended.
//!
//! `settings` says what to run, `run` runs it (`stage` sets the task on the table, `session`
//! deals with the session), `records` holds what it did; the report and the plots are
//! [`super::report`] and [`super::plots`].

mod records;
mod run;
mod session;
mod settings;
mod stage;

pub use records::{
    DemoError, DemoRecord, DemoRun, FailureCause, FramePosition, PhaseTimes, TrialRecord,
    point_text,
};
pub use run::run;
pub use settings::{DemoSettings, ObjectArea, Placing};

pub(crate) use run::reproduce_trial;
pub(crate) use session::{EVENT_WAIT, lockstep_session, read_back, return_to_ready};
pub(crate) use stage::{Stage, put_box_down};
