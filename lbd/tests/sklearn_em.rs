//! EM against scikit-learn's `GaussianMixture`, started from the same initial parameters.
//!
//! The numbers come from `scripts/sklearn_em_reference.py` (committed with the data), so this test
//! needs no Python.

// Helpers outside `#[test]` fns read committed fixtures; a broken fixture should fail loudly.
#![allow(clippy::unwrap_used)]

use std::path::PathBuf;

use embody_lbd::{EmSettings, Gmm, fit_gmm_from};
use nalgebra::{DMatrix, DVector};
use serde::Deserialize;

#[derive(Deserialize)]
struct Reference {
    n_samples: usize,
    weights_init: Vec<f64>,
    means_init: Vec<Vec<f64>>,
    precisions_init: Vec<Vec<Vec<f64>>>,
    cases: Vec<Case>,
}

#[derive(Deserialize)]
struct Case {
    name: String,
    tol: f64,
    reg_covar: f64,
    max_iter: usize,
    n_iter: usize,
    converged: bool,
    lower_bound: f64,
    total_log_likelihood: f64,
    weights: Vec<f64>,
    means: Vec<Vec<f64>>,
    covariances: Vec<Vec<Vec<f64>>>,
}

fn fixtures() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/sklearn_em")
}

fn matrix(rows: &[Vec<f64>]) -> DMatrix<f64> {
    DMatrix::from_row_iterator(rows.len(), rows[0].len(), rows.iter().flatten().copied())
}

fn read_data() -> DMatrix<f64> {
    let mut reader = csv::Reader::from_path(fixtures().join("data.csv")).unwrap();
    let rows: Vec<Vec<f64>> = reader
        .records()
        .map(|r| r.unwrap().iter().map(|v| v.parse().unwrap()).collect())
        .collect();
    matrix(&rows)
}

fn relative(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

#[test]
fn em_matches_scikit_learn() {
    let reference: Reference =
        serde_json::from_str(&std::fs::read_to_string(fixtures().join("reference.json")).unwrap())
            .unwrap();
    let data = read_data();
    assert_eq!(data.nrows(), reference.n_samples);
    let initial = Gmm::from_precisions(
        DVector::from_vec(reference.weights_init.clone()),
        reference
            .means_init
            .iter()
            .map(|m| DVector::from_vec(m.clone()))
            .collect(),
        reference
            .precisions_init
            .iter()
            .map(|p| matrix(p))
            .collect(),
    )
    .unwrap();
    for case in &reference.cases {
        let settings = EmSettings {
            tol: case.tol,
            reg_covar: case.reg_covar,
            max_iter: case.max_iter,
            ..Default::default()
        };
        let fit = fit_gmm_from(&data, &initial, &settings).unwrap();
        let name = &case.name;
        assert_eq!(fit.iterations, case.n_iter, "{name}: iterations");
        assert_eq!(fit.converged, case.converged, "{name}: converged");
        let ll = fit.log_likelihood;
        assert!(
            relative(ll, case.total_log_likelihood) < 1e-6,
            "{name}: log-likelihood {ll} vs sklearn {}",
            case.total_log_likelihood
        );
        // sklearn's lower_bound_ is the mean log-likelihood before the last M-step.
        let before_last = fit.log_likelihood_history[fit.iterations - 1] / data.nrows() as f64;
        assert!(
            relative(before_last, case.lower_bound) < 1e-6,
            "{name}: lower bound {before_last} vs sklearn {}",
            case.lower_bound
        );
        for k in 0..3 {
            assert!(
                (fit.model.weights()[k] - case.weights[k]).abs() < 1e-6,
                "{name}: weight {k}"
            );
            let mean = DVector::from_vec(case.means[k].clone());
            assert!(
                (&fit.model.means()[k] - mean).amax() < 1e-6,
                "{name}: mean {k}"
            );
            let cov = matrix(&case.covariances[k]);
            assert!(
                (&fit.model.covariances()[k] - cov).amax() < 1e-6,
                "{name}: covariance {k}"
            );
        }
        println!(
            "{name}: {} iterations, log-likelihood {ll:.10} (sklearn {:.10}), relative difference {:.1e}",
            fit.iterations,
            case.total_log_likelihood,
            relative(ll, case.total_log_likelihood)
        );
    }
}
