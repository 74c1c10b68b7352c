//! A reduced space before the mixture: principal component analysis of the dataset's spatial
//! columns (the hand seen from each frame), keeping the leading axes that explain a given share of
//! their variance. Time and the gripper pass through unchanged.
//!
//! The reduced sample is the columns that are not reduced, in their order, then the scores on the
//! kept axes: `[t, x_g, z_1, …, z_r]` for grab-and-place. The spatial columns are all in metres,
//! so the variance is taken as it is, not standardised: a standardised axis would give a
//! millimetre jitter the weight of a half-metre transfer.

mod error;
mod fit;
#[cfg(test)]
mod fixtures;
mod maps;
mod spatial;

pub use error::PcaError;
pub use fit::{DEFAULT_EXPLAINED_VARIANCE, PcaSettings};
pub use spatial::{Reduction, SpatialPca};
