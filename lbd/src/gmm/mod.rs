//! A Gaussian Mixture Model with full covariances: the model, its density and likelihood.
//!
//! Fitting lives in `em/`; regression in `gmr/`.

mod density;
mod error;
#[cfg(test)]
mod fixtures;
mod mixture;

pub use error::GmmError;
pub(crate) use mixture::precision_cholesky_of;
pub use mixture::{Gmm, n_parameters};
