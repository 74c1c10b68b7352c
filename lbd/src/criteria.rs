//! Choosing the number of components: AIC, BIC and a sweep over K.

use std::ops::RangeInclusive;
use std::time::Instant;

use nalgebra::DMatrix;

use crate::em::{EmFit, EmSettings, fit_gmm};
use crate::gmm::{GmmError, n_parameters};

/// Akaike information criterion `2p - 2 ln L` (lower is better).
pub fn aic(log_likelihood: f64, n_parameters: usize) -> f64 {
    2.0 * n_parameters as f64 - 2.0 * log_likelihood
}

/// Bayesian information criterion `p ln N - 2 ln L` (lower is better).
pub fn bic(log_likelihood: f64, n_parameters: usize, n_samples: usize) -> f64 {
    n_parameters as f64 * (n_samples as f64).ln() - 2.0 * log_likelihood
}

/// What picks K from a sweep. Every criterion is lower-is-better.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
#[non_exhaustive]
pub enum Criterion {
    /// [`aic`].
    Aic,
    /// [`bic`].
    Bic,
    /// The leave-one-demonstration-out error in [`SweepRow::loo`]; rows without it are skipped.
    #[serde(rename = "loo")]
    LeaveOneOut,
}

impl Criterion {
    /// Its name in a sentence: `AIC`, `BIC`, `the held-out error`.
    pub fn name(self) -> &'static str {
        match self {
            Self::Aic => "AIC",
            Self::Bic => "BIC",
            Self::LeaveOneOut => "the held-out error",
        }
    }

    /// This criterion's value on `row`, if the row has it.
    pub fn value(self, row: &SweepRow) -> Option<f64> {
        match self {
            Self::Aic => Some(row.aic),
            Self::Bic => Some(row.bic),
            Self::LeaveOneOut => row.loo,
        }
    }
}

/// One K of a sweep.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepRow {
    /// Number of components.
    pub k: usize,
    /// Free parameters of the K-component model.
    pub n_parameters: usize,
    /// Total log-likelihood of the fit on the data.
    #[serde(rename = "loglik")]
    pub log_likelihood: f64,
    /// [`aic`] of the fit.
    pub aic: f64,
    /// [`bic`] of the fit.
    pub bic: f64,
    /// Wall time of the fit (all `n_init` starts), in milliseconds, measured while the sweep's
    /// other fits ran on the other cores.
    pub fit_ms: f64,
    /// Leave-one-demonstration-out reproduction error (lower is better), filled in by the
    /// caller that knows the demonstrations; `None` from [`sweep_k`].
    pub loo: Option<f64>,
}

/// The result of [`sweep_k`]: one row and one fit per K, in increasing K.
#[derive(Debug, Clone, PartialEq)]
pub struct Sweep {
    /// The table.
    pub rows: Vec<SweepRow>,
    /// The fits, `fits[i]` belonging to `rows[i]`.
    pub fits: Vec<EmFit>,
}

impl Sweep {
    /// Index of the row with the lowest `criterion` (the first on ties); `None` when no row
    /// has a value for it.
    pub fn best(&self, criterion: Criterion) -> Option<usize> {
        self.rows
            .iter()
            .enumerate()
            .filter_map(|(i, row)| criterion.value(row).map(|v| (i, v)))
            .filter(|(_, v)| !v.is_nan())
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .map(|(i, _)| i)
    }
}

/// Fits a mixture for every K in `ks` with the same settings and tabulates the criteria, on
/// every core ([`sweep_k_on`] with all of them).
pub fn sweep_k(
    data: &DMatrix<f64>,
    ks: RangeInclusive<usize>,
    settings: &EmSettings,
) -> Result<Sweep, GmmError> {
    sweep_k_on(data, ks, settings, crate::parallel::cores())
}

/// [`sweep_k`], calling `fitted(k)` as each fit ends (from the thread that ran it).
pub fn sweep_k_reporting(
    data: &DMatrix<f64>,
    ks: RangeInclusive<usize>,
    settings: &EmSettings,
    fitted: &(dyn Fn(usize) + Sync),
) -> Result<Sweep, GmmError> {
    sweep(data, ks, settings, crate::parallel::cores(), fitted)
}

/// [`sweep_k`] on at most `threads` threads (0 counts as 1).
///
/// The fits are independent, so they run side by side (largest K first); each is seeded by
/// `settings` alone, so the table is the same on any number of threads. `fit_ms` is each fit's
/// own wall time, measured while the others ran beside it.
pub fn sweep_k_on(
    data: &DMatrix<f64>,
    ks: RangeInclusive<usize>,
    settings: &EmSettings,
    threads: usize,
) -> Result<Sweep, GmmError> {
    sweep(data, ks, settings, threads, &|_| {})
}

fn sweep(
    data: &DMatrix<f64>,
    ks: RangeInclusive<usize>,
    settings: &EmSettings,
    threads: usize,
    fitted: &(dyn Fn(usize) + Sync),
) -> Result<Sweep, GmmError> {
    // Largest K first: those fits take longest, so the threads run out of work together.
    let ks: Vec<usize> = ks.rev().collect();
    let mut fitted = crate::parallel::map_jobs(&ks, threads, |&k| {
        let start = Instant::now();
        let fit = fit_gmm(data, k, settings);
        let fit_ms = start.elapsed().as_secs_f64() * 1e3;
        fitted(k);
        (k, fit, fit_ms)
    });
    fitted.reverse();
    let mut rows = Vec::with_capacity(fitted.len());
    let mut fits = Vec::with_capacity(fitted.len());
    for (k, fit, fit_ms) in fitted {
        let fit = fit?;
        let p = n_parameters(k, data.ncols());
        rows.push(SweepRow {
            k,
            n_parameters: p,
            log_likelihood: fit.log_likelihood,
            aic: aic(fit.log_likelihood, p),
            bic: bic(fit.log_likelihood, p, data.nrows()),
            fit_ms,
            loo: None,
        });
        fits.push(fit);
    }
    Ok(Sweep { rows, fits })
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::dmatrix;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;
    use rand_distr::{Distribution, Normal};

    #[test]
    fn formulas() {
        assert_eq!(aic(-100.0, 5), 210.0);
        assert!((bic(-100.0, 5, 1000) - (5.0 * 1000f64.ln() + 200.0)).abs() < 1e-12);
    }

    /// Three well-separated 1-D clusters.
    fn three_clusters() -> DMatrix<f64> {
        let mut rng = ChaCha8Rng::seed_from_u64(9);
        let noise = Normal::new(0.0, 0.3).unwrap();
        let values: Vec<f64> = [-5.0, 0.0, 5.0]
            .iter()
            .flat_map(|c| {
                (0..200)
                    .map(|_| c + noise.sample(&mut rng))
                    .collect::<Vec<_>>()
            })
            .collect();
        DMatrix::from_column_slice(values.len(), 1, &values)
    }

    #[test]
    fn sweep_rows_follow_the_formulas_and_bic_finds_three() {
        let data = three_clusters();
        let sweep = sweep_k(&data, 1..=5, &EmSettings::default()).unwrap();
        assert_eq!(
            sweep.rows.iter().map(|r| r.k).collect::<Vec<_>>(),
            vec![1, 2, 3, 4, 5]
        );
        for (row, fit) in sweep.rows.iter().zip(&sweep.fits) {
            let p = fit.model.n_parameters();
            assert_eq!(row.n_parameters, p);
            assert_eq!(row.n_parameters, 3 * row.k - 1);
            let ll = fit.model.log_likelihood(&data).unwrap();
            assert!((row.log_likelihood - ll).abs() < 1e-8 * ll.abs());
            assert_eq!(row.aic, 2.0 * p as f64 - 2.0 * row.log_likelihood);
            assert_eq!(row.bic, p as f64 * 600f64.ln() - 2.0 * row.log_likelihood);
            assert!(row.fit_ms >= 0.0 && row.loo.is_none());
        }
        assert_eq!(sweep.best(Criterion::Bic), Some(2));
        assert_eq!(sweep.best(Criterion::LeaveOneOut), None);
        // Fitted on several threads, each K is the fit it would be alone.
        for (row, fit) in sweep.rows.iter().zip(&sweep.fits) {
            assert_eq!(*fit, fit_gmm(&data, row.k, &EmSettings::default()).unwrap());
        }
        let one = sweep_k_on(&data, 1..=5, &EmSettings::default(), 1).unwrap();
        assert_eq!(one.fits, sweep.fits);
    }

    #[test]
    fn leave_one_out_uses_the_filled_rows() {
        let row = |k, loo| SweepRow {
            k,
            n_parameters: 0,
            log_likelihood: 0.0,
            aic: 0.0,
            bic: 0.0,
            fit_ms: 0.0,
            loo,
        };
        let fit = fit_gmm(&dmatrix![0.0; 1.0], 1, &EmSettings::default()).unwrap();
        let sweep = Sweep {
            rows: vec![row(1, Some(0.3)), row(2, None), row(3, Some(0.1))],
            fits: vec![fit.clone(), fit.clone(), fit],
        };
        assert_eq!(sweep.best(Criterion::LeaveOneOut), Some(2));
        assert_eq!(sweep.best(Criterion::Aic), Some(0));
    }

    #[test]
    fn sweep_errors_past_the_sample_count() {
        let data = dmatrix![0.0; 1.0; 2.0];
        assert!(matches!(
            sweep_k(&data, 1..=4, &EmSettings::default()),
            Err(GmmError::TooFewSamples {
                samples: 3,
                components: 4
            })
        ));
    }
}
