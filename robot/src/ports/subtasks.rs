//! The thesis's sub-task protocol, so that "clear the table" runs object after object.

use nalgebra::Point3;

use crate::LinkError;

/// One event of the protocol.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SubtaskEvent {
    /// The next object to move is here (base frame), published on `/initial_position`.
    Start(Point3<f64>),
    /// The current object is in the box, published on `/subtask_done`.
    Done,
}

/// Where sub-task events go.
pub trait SubtaskProtocol: Send + Sync {
    /// Announces `event`; returns at once.
    fn announce_subtask(&self, event: SubtaskEvent) -> Result<(), LinkError>;
}
