//! Temporal alignment of demonstrations onto a reference, the two ways the thesis used:
//! multivariate DTW, and segmentation at gripper events.

mod alignment;
mod dtw;
mod error;
mod events;
mod features;

pub use alignment::{Alignment, AlignmentMethod, align, median_length_reference};
pub use dtw::{Band, Series, dtw_cost, dtw_path};
pub use error::AlignmentError;
pub use events::{GripperChange, GripperEvents};
