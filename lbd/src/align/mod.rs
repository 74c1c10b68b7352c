//! Temporal alignment of demonstrations onto a reference, the two ways the thesis used:
//! multivariate DTW, and segmentation at gripper events.

mod alignment;
mod dtw;
mod error;
mod events;
mod features;

pub use alignment::{
    Alignment, AlignmentMethod, DTW_MAX_PATH_CELLS, align, median_length_reference,
};
pub use dtw::{Band, Series, dtw_cost, dtw_path, dtw_path_cells};
pub use error::{AlignmentError, AlignmentWarning};
pub use events::{GripperChange, GripperEvents};
