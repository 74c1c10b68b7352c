//! Why a mixture could not be built or fitted.

use crate::kmeans::KMeansError;

/// Why a mixture could not be built or fitted.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum GmmError {
    /// No components.
    #[error("a mixture needs at least one component")]
    NoComponents,
    /// Weights, means and covariances disagree in count or dimension.
    #[error("component {component}: {what} has {found} entries, expected {expected}")]
    Shape {
        /// Component index.
        component: usize,
        /// Which part (`"mean"`, `"covariance rows"`, ...).
        what: &'static str,
        /// Size found.
        found: usize,
        /// Size expected.
        expected: usize,
    },
    /// A weight is negative, zero or not finite, or the weights do not sum to one.
    #[error(
        "weights must be positive and sum to 1 (component {component} has {weight}, sum {sum})"
    )]
    Weights {
        /// First offending component (the last one when only the sum is off).
        component: usize,
        /// Its weight.
        weight: f64,
        /// Sum of all weights.
        sum: f64,
    },
    /// A parameter is NaN or infinite.
    #[error("component {component}: non-finite {what}")]
    NonFiniteParameter {
        /// Component index.
        component: usize,
        /// Which part.
        what: &'static str,
    },
    /// A covariance (or precision) is not symmetric positive definite.
    #[error(
        "component {component}: covariance not positive definite{}",
        match iteration { Some(i) => format!(" at EM iteration {i} (increase reg_covar or lower K)"), None => String::new() }
    )]
    NotPositiveDefinite {
        /// Component index.
        component: usize,
        /// The EM iteration whose M-step produced it, when fitting.
        iteration: Option<usize>,
    },
    /// Fewer samples than components.
    #[error("fitting {components} components needs at least {components} samples, got {samples}")]
    TooFewSamples {
        /// Samples given.
        samples: usize,
        /// Components asked for.
        components: usize,
    },
    /// Data dimension differs from the model's.
    #[error("data has {found} dimensions, the model {expected}")]
    Dimension {
        /// Dimension of the data.
        found: usize,
        /// Dimension of the model.
        expected: usize,
    },
    /// A data value is NaN or infinite, or the data is otherwise unusable for k-means.
    #[error(transparent)]
    Data(#[from] KMeansError),
    /// A setting is out of its range.
    #[error("setting {name} = {value} is out of range ({expected})")]
    Setting {
        /// Field name.
        name: &'static str,
        /// Value given.
        value: f64,
        /// The allowed range, in words.
        expected: &'static str,
    },
}
