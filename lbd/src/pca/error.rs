//! Why a reduction could not be fitted, applied or read.

/// Why a reduction could not be fitted, applied or read.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum PcaError {
    /// The share to keep is not in (0, 1].
    #[error("explained variance {0} is not in (0, 1]")]
    ExplainedVariance(f64),
    /// The reduced columns are empty, repeated, unordered or past the last dimension.
    #[error("reduced columns {columns:?} are not distinct ascending indices below {dimension}")]
    Columns {
        /// The columns.
        columns: Vec<usize>,
        /// Dimensions of the full space.
        dimension: usize,
    },
    /// Fewer than two samples.
    #[error("PCA needs at least two samples, got {0}")]
    TooFewSamples(usize),
    /// Data of another dimension than the reduction's.
    #[error("data has {found} columns, the reduction {expected}")]
    Dimension {
        /// Columns given.
        found: usize,
        /// Columns expected.
        expected: usize,
    },
    /// A value is NaN or infinite.
    #[error("{0} is not finite")]
    NonFinite(&'static str),
    /// The covariance's eigen-decomposition did not converge.
    #[error("the spatial covariance's eigen-decomposition did not converge")]
    NoConvergence,
    /// A stored part has the wrong length.
    #[error("{what} has {found} entries, expected {expected}")]
    Shape {
        /// Which part.
        what: &'static str,
        /// Length found.
        found: usize,
        /// Length expected.
        expected: usize,
    },
    /// Stored axes that are not orthonormal, variances not sorted and non-negative, or a kept
    /// count out of range.
    #[error("{0}")]
    Inconsistent(&'static str),
}
