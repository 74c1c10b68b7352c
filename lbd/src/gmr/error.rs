//! Why a regression could not be built or queried.

/// Why a regression could not be built or queried.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum GmrError {
    /// The input or output index set is empty.
    #[error("the {which} index set is empty")]
    NoIndices {
        /// `"input"` or `"output"`.
        which: &'static str,
    },
    /// An index is not below the model's dimension.
    #[error("index {index} is out of range for a {dim}-dimensional model")]
    IndexOutOfRange {
        /// The index.
        index: usize,
        /// The model's dimension.
        dim: usize,
    },
    /// An index appears twice, or in both sets.
    #[error("index {index} appears more than once in the input and output sets")]
    RepeatedIndex {
        /// The index.
        index: usize,
    },
    /// A component's input block is numerically not positive definite.
    #[error("component {component}: input covariance block is not positive definite")]
    NotPositiveDefinite {
        /// Component index.
        component: usize,
    },
    /// A query or buffer has the wrong size.
    #[error("{what} has {found} entries, expected {expected}")]
    Dimension {
        /// Which argument.
        what: &'static str,
        /// Size given.
        found: usize,
        /// Size expected.
        expected: usize,
    },
    /// An input of a regression through a reduction is one of the reduced columns.
    #[error("column {index} is reduced: it cannot be an input of the reduced regression")]
    ReducedInput {
        /// The full-space column.
        index: usize,
    },
    /// An output of a regression through a reduction is not one of the reduced columns.
    #[error("column {index} is not reduced: the reduced regression cannot predict it")]
    UnreducedOutput {
        /// The full-space column.
        index: usize,
    },
    /// A query value is NaN or infinite.
    #[error("input {index} is not finite: {value}")]
    NonFiniteInput {
        /// Position in the input vector.
        index: usize,
        /// The value.
        value: f64,
    },
}
