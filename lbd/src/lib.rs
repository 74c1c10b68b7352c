//! Learning by demonstration, numbers in and numbers out.
//!
//! A grab-and-place task is demonstrated a few times; each demonstration is a time series of the
//! hand position, the gripper state and the positions of the task's frames (the object, the box).
//! This crate aligns the demonstrations in time, completes them with the hand position relative to
//! each frame, encodes the joint distribution as a Gaussian Mixture Model (k-means, then EM), picks
//! the number of components by AIC, BIC or leave-one-demonstration-out error, and reproduces the
//! task by Gaussian Mixture Regression and an optimal controller that trades the frames against
//! each other by their variance.
//!
//! It knows nothing of robots, ROS or GUIs.
//!
//! # Mixtures
//! - [`fit_gmm`] fits a [`Gmm`] by EM from a k-means start ([`KMeans`]), with scikit-learn's
//!   settings and update order ([`EmSettings`]); [`fit_gmm_from`] starts from given parameters.
//! - [`sweep_k`] fits K = a..=b and tabulates [`aic`] and [`bic`]; [`Sweep::best`] picks K by a
//!   [`Criterion`].
//! - [`Gmr`] conditions a fitted mixture on some coordinates (time, say) and predicts the rest
//!   with a covariance, without allocating per query.
//!
//! Data matrices are N x M: one row per sample, one column per dimension.

mod criteria;
mod em;
mod em_pass;
mod gmm;
mod gmr;
mod kmeans;

pub use criteria::{Criterion, Sweep, SweepRow, aic, bic, sweep_k};
pub use em::{EmFit, EmSettings, fit_gmm, fit_gmm_from};
pub use gmm::{Gmm, GmmError, n_parameters};
pub use gmr::{BatchPrediction, Gmr, GmrCovariance, GmrError, Prediction};
pub use kmeans::{KMeans, KMeansError, KMeansSettings};
