//! Seeded generators of demonstrations, for the `demo` command, tests and benches: any task's
//! ([`SyntheticTask`]), and the thesis's grab-and-place with its timing ([`SyntheticSettings`]).

mod generator;
mod grab_and_place;
mod planner;
mod region;
mod sampling;

pub use generator::{SyntheticTask, SyntheticTaskError};
pub use grab_and_place::{SyntheticError, SyntheticSettings, TaskSetup};
pub use region::Region;
