//! What a fit is asked for and what it gives.

use crate::gmm::{Gmm, GmmError};
use crate::kmeans::KMeansSettings;

/// Settings of [`fit_gmm`](super::fit_gmm) and [`fit_gmm_from`](super::fit_gmm_from). Defaults are scikit-learn's.
#[derive(Debug, Clone, PartialEq)]
pub struct EmSettings {
    /// Added to every covariance's diagonal after each M-step, so no component collapses.
    /// In squared data units. Default 1e-6.
    pub reg_covar: f64,
    /// Stop when the mean log-likelihood per sample changes by less than this between two
    /// iterations (nats per sample). Default 1e-3.
    pub tol: f64,
    /// Most EM iterations per initialisation. Default 100.
    pub max_iter: usize,
    /// Number of k-means initialisations; the fit with the highest final log-likelihood is
    /// kept. Ignored by [`fit_gmm_from`](super::fit_gmm_from). Default 1.
    pub n_init: usize,
    /// Seed from which each initialisation's k-means seed is drawn (ChaCha8). Default 0.
    pub seed: u64,
    /// k-means settings for the initialisation; its `seed` is replaced by one drawn from `seed`.
    pub kmeans: KMeansSettings,
}

impl Default for EmSettings {
    fn default() -> Self {
        Self {
            reg_covar: 1e-6,
            tol: 1e-3,
            max_iter: 100,
            n_init: 1,
            seed: 0,
            kmeans: KMeansSettings::default(),
        }
    }
}

/// The outcome of EM.
#[derive(Debug, Clone, PartialEq)]
pub struct EmFit {
    /// The fitted mixture (parameters after the last M-step).
    pub model: Gmm,
    /// Total log-likelihood `Σ_n ln p(x_n)` of `model` on the data.
    pub log_likelihood: f64,
    /// EM iterations run (scikit-learn's `n_iter_`).
    pub iterations: usize,
    /// Whether the change fell below `tol` before `max_iter`.
    pub converged: bool,
    /// Total log-likelihood of the parameters after 0, 1, ..., `iterations` M-steps (length
    /// `iterations + 1`, the last equal to `log_likelihood`). scikit-learn's `lower_bound_` is
    /// `history[iterations - 1] / N`: it is computed before the last M-step.
    pub log_likelihood_history: Vec<f64>,
}

pub(super) fn check_settings(s: &EmSettings) -> Result<(), GmmError> {
    let bad = |name, value: f64, expected| {
        Err(GmmError::Setting {
            name,
            value,
            expected,
        })
    };
    if !(s.reg_covar >= 0.0 && s.reg_covar.is_finite()) {
        return bad("reg_covar", s.reg_covar, "finite and >= 0");
    }
    if !(s.tol >= 0.0 && s.tol.is_finite()) {
        return bad("tol", s.tol, "finite and >= 0");
    }
    if s.n_init == 0 {
        return bad("n_init", 0.0, "at least 1");
    }
    Ok(())
}
