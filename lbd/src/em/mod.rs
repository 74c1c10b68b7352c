//! Expectation-Maximisation for full-covariance Gaussian mixtures, following scikit-learn's
//! `GaussianMixture` step for step (k-means initialisation, `reg_covar` on the diagonal, the
//! change of the mean log-likelihood per sample against `tol`), so the two can be compared.
//!
//! Speed: one pass over the data per iteration does both steps (`pass.rs`), through two
//! matrix products per block of samples.

mod fit;
mod kernels;
mod pass;
mod problem;
mod profile;
mod settings;

pub use fit::{fit_gmm, fit_gmm_from};
pub(crate) use fit::{fit_gmm_from_on, fit_gmm_mixture};
pub(crate) use kernels::exp_or_zero;
pub use settings::{EmFit, EmSettings};
// What the GMM benchmark reports per stage; not a stable API.
#[doc(hidden)]
pub use pass::StageTimes;
#[doc(hidden)]
pub use profile::{EmProfile, RESPONSIBILITY_FLOPS, StageFlops, profile_em};
