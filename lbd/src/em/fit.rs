//! The fit: the k-means start and the iterations to convergence, on a whole matrix or on some
//! of its rows.

use nalgebra::DMatrix;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::pass::Workspace;
use super::problem::{Problem, check_rows};
use super::settings::{EmFit, EmSettings, check_settings};
use crate::columns::Rows;
use crate::gmm::{Gmm, GmmError};
use crate::kmeans::{KMeans, KMeansSettings};

/// Fits a `k`-component mixture to the rows of `data` (N x M), initialised by k-means.
pub fn fit_gmm(data: &DMatrix<f64>, k: usize, settings: &EmSettings) -> Result<EmFit, GmmError> {
    fit_gmm_on(Rows::all(data), k, settings)
}

/// [`fit_gmm`] on some rows of a matrix (a cross-validation fold), read in place.
fn fit_gmm_on(rows: Rows<'_>, k: usize, settings: &EmSettings) -> Result<EmFit, GmmError> {
    check_settings(settings)?;
    check_rows(rows, k)?;
    let problem = Problem::new(rows);
    let mut ws = Workspace::new(problem.x.nrows(), problem.x.ncols(), k);
    let mut rng = ChaCha8Rng::seed_from_u64(settings.seed);
    let mut best: Option<EmFit> = None;
    for _ in 0..settings.n_init {
        let labels = KMeans::fit(&problem.x, k, &kmeans_settings(settings, &mut rng))?;
        let initial = ws.initial_from_labels(&problem.x, labels.labels(), settings.reg_covar)?;
        let fit = problem.finish(problem.iterate(initial, &mut ws, settings)?, &mut ws);
        if best
            .as_ref()
            .is_none_or(|b| fit.log_likelihood > b.log_likelihood)
        {
            best = Some(fit);
        }
    }
    best.ok_or(GmmError::Setting {
        name: "n_init",
        value: 0.0,
        expected: "at least 1",
    })
}

/// [`fit_gmm`]'s mixture alone on some rows, for a caller that needs no likelihood (the
/// cross-validation folds): from one start, the pass that would give the final likelihood is not
/// made.
pub(crate) fn fit_gmm_mixture(
    rows: Rows<'_>,
    k: usize,
    settings: &EmSettings,
) -> Result<Gmm, GmmError> {
    if settings.n_init != 1 {
        return Ok(fit_gmm_on(rows, k, settings)?.model);
    }
    check_settings(settings)?;
    check_rows(rows, k)?;
    let problem = Problem::new(rows);
    let mut ws = Workspace::new(problem.x.nrows(), problem.x.ncols(), k);
    let mut rng = ChaCha8Rng::seed_from_u64(settings.seed);
    let labels = KMeans::fit(&problem.x, k, &kmeans_settings(settings, &mut rng))?;
    let initial = ws.initial_from_labels(&problem.x, labels.labels(), settings.reg_covar)?;
    let run = problem.iterate(initial, &mut ws, settings)?;
    Ok(problem.shifted(&run.model, 1.0))
}

/// The k-means settings of the next start, its seed drawn from `rng` (seeded by `settings.seed`).
fn kmeans_settings(settings: &EmSettings, rng: &mut ChaCha8Rng) -> KMeansSettings {
    KMeansSettings {
        seed: rng.random(),
        ..settings.kmeans.clone()
    }
}

/// Runs EM on the rows of `data` from the given initial mixture (scikit-learn's `weights_init`,
/// `means_init`, `precisions_init`; build it with [`Gmm::from_precisions`]). `n_init`, `seed`
/// and `kmeans` are not used.
pub fn fit_gmm_from(
    data: &DMatrix<f64>,
    initial: &Gmm,
    settings: &EmSettings,
) -> Result<EmFit, GmmError> {
    fit_gmm_from_on(Rows::all(data), initial, settings)
}

/// [`fit_gmm_from`] on some rows of a matrix (a cross-validation fold), read in place.
pub(crate) fn fit_gmm_from_on(
    rows: Rows<'_>,
    initial: &Gmm,
    settings: &EmSettings,
) -> Result<EmFit, GmmError> {
    check_settings(settings)?;
    check_rows(rows, initial.n_components())?;
    if rows.samples().ncols() != initial.dim() {
        return Err(GmmError::Dimension {
            found: rows.samples().ncols(),
            expected: initial.dim(),
        });
    }
    let problem = Problem::new(rows);
    let mut ws = Workspace::new(problem.x.nrows(), problem.x.ncols(), initial.n_components());
    let run = problem.iterate(problem.shifted(initial, -1.0), &mut ws, settings)?;
    Ok(problem.finish(run, &mut ws))
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{DVector, dmatrix, dvector};
    use rand_distr::{Distribution, StandardNormal};

    /// `n` samples from `gmm`, drawn with a seeded RNG.
    pub(crate) fn sample(gmm: &Gmm, n: usize, seed: u64) -> DMatrix<f64> {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let m = gmm.dim();
        let factors: Vec<_> = gmm
            .covariances()
            .iter()
            .map(|c| c.clone().cholesky().unwrap().unpack())
            .collect();
        let mut data = DMatrix::zeros(n, m);
        for r in 0..n {
            let u: f64 = rng.random();
            let mut acc = 0.0;
            let k = gmm
                .weights()
                .iter()
                .position(|w| {
                    acc += w;
                    u < acc
                })
                .unwrap_or(gmm.n_components() - 1);
            let e = DVector::from_iterator(m, (0..m).map(|_| StandardNormal.sample(&mut rng)));
            let x = &gmm.means()[k] + &factors[k] * e;
            data.set_row(r, &x.transpose());
        }
        data
    }

    fn truth() -> Gmm {
        Gmm::from_parts(
            dvector![0.2, 0.5, 0.3],
            vec![
                dvector![0.0, 0.0, 5.0],
                dvector![6.0, 1.0, 5.0],
                dvector![0.0, 7.0, 4.0],
            ],
            vec![
                dmatrix![1.0, 0.4, 0.0; 0.4, 0.8, 0.1; 0.0, 0.1, 0.3],
                dmatrix![0.5, 0.0, 0.0; 0.0, 1.5, -0.6; 0.0, -0.6, 1.0],
                dmatrix![2.0, -0.5, 0.3; -0.5, 0.6, 0.0; 0.3, 0.0, 0.4],
            ],
        )
        .unwrap()
    }

    #[test]
    fn recovers_a_known_mixture() {
        let truth = truth();
        let data = sample(&truth, 6000, 3);
        let fit = fit_gmm(
            &data,
            3,
            &EmSettings {
                tol: 1e-6,
                ..Default::default()
            },
        )
        .unwrap();
        assert!(fit.converged);
        for k in 0..3 {
            // Match each true component to the fitted one with the nearest mean.
            let j = (0..3)
                .min_by(|&a, &b| {
                    let da = (&fit.model.means()[a] - &truth.means()[k]).norm();
                    let db = (&fit.model.means()[b] - &truth.means()[k]).norm();
                    da.total_cmp(&db)
                })
                .unwrap();
            // Sampling error with ~1000+ samples per component is a few hundredths.
            assert!((fit.model.weights()[j] - truth.weights()[k]).abs() < 0.02);
            assert!((&fit.model.means()[j] - &truth.means()[k]).amax() < 0.1);
            assert!((&fit.model.covariances()[j] - &truth.covariances()[k]).amax() < 0.15);
        }
        let exact = fit.model.log_likelihood(&data).unwrap();
        assert!((exact - fit.log_likelihood).abs() < 1e-8 * exact.abs());
        assert_eq!(fit.log_likelihood_history.len(), fit.iterations + 1);
        // The truth is no likelier than the maximum-likelihood fit.
        assert!(truth.log_likelihood(&data).unwrap() <= fit.log_likelihood);
    }

    #[test]
    fn log_likelihood_never_decreases() {
        let data = sample(&truth(), 1500, 4);
        for k in [2, 3, 5] {
            let fit = fit_gmm(
                &data,
                k,
                &EmSettings {
                    tol: 0.0,
                    max_iter: 60,
                    ..Default::default()
                },
            )
            .unwrap();
            assert_eq!(fit.iterations, 60);
            assert!(!fit.converged);
            for w in fit.log_likelihood_history.windows(2) {
                // EM's ascent holds exactly; allow rounding only.
                assert!(
                    w[1] >= w[0] - 1e-9 * w[0].abs(),
                    "k={k}: {} then {}",
                    w[0],
                    w[1]
                );
            }
        }
    }

    #[test]
    fn deterministic_and_n_init_keeps_the_best() {
        let data = sample(&truth(), 600, 5);
        let one = EmSettings {
            seed: 11,
            ..Default::default()
        };
        assert_eq!(
            fit_gmm(&data, 3, &one).unwrap(),
            fit_gmm(&data, 3, &one).unwrap()
        );
        let many = EmSettings {
            n_init: 4,
            ..one.clone()
        };
        let best = fit_gmm(&data, 3, &many).unwrap();
        // The first of the four starts is the single start, so the best is at least as good.
        assert!(best.log_likelihood >= fit_gmm(&data, 3, &one).unwrap().log_likelihood);
    }

    #[test]
    fn shift_does_not_change_the_fit() {
        let data = sample(&truth(), 800, 6);
        let shifted = data.map(|v| v + 1000.0);
        let settings = EmSettings::default();
        let a = fit_gmm(&data, 3, &settings).unwrap();
        let b = fit_gmm(&shifted, 3, &settings).unwrap();
        assert_eq!(a.iterations, b.iterations);
        assert!((a.log_likelihood - b.log_likelihood).abs() < 1e-8 * a.log_likelihood.abs());
    }

    #[test]
    fn bad_input_errors() {
        let data = dmatrix![0.0, 1.0; 1.0, 2.0];
        let s = EmSettings::default();
        assert!(matches!(
            fit_gmm(&data, 3, &s),
            Err(GmmError::TooFewSamples {
                samples: 2,
                components: 3
            })
        ));
        assert!(matches!(fit_gmm(&data, 0, &s), Err(GmmError::NoComponents)));
        let nan = dmatrix![0.0, 1.0; f64::NAN, 2.0; 3.0, 3.0];
        assert!(matches!(fit_gmm(&nan, 1, &s), Err(GmmError::Data(_))));
        let bad = EmSettings {
            reg_covar: -1.0,
            ..Default::default()
        };
        assert!(matches!(
            fit_gmm(&data, 1, &bad),
            Err(GmmError::Setting {
                name: "reg_covar",
                ..
            })
        ));
        let bad = EmSettings {
            n_init: 0,
            ..Default::default()
        };
        assert!(matches!(
            fit_gmm(&data, 1, &bad),
            Err(GmmError::Setting { name: "n_init", .. })
        ));
        // Two identical points per component and no floor: the covariance collapses.
        let collapsed = dmatrix![0.0, 0.0; 0.0, 0.0; 5.0, 5.0; 5.0, 5.0];
        let no_floor = EmSettings {
            reg_covar: 0.0,
            ..Default::default()
        };
        assert!(matches!(
            fit_gmm(&collapsed, 2, &no_floor),
            Err(GmmError::NotPositiveDefinite {
                iteration: Some(0),
                ..
            })
        ));
        assert!(fit_gmm(&collapsed, 2, &s).is_ok());
        let g = truth();
        assert!(matches!(
            fit_gmm_from(&data, &g, &s),
            Err(GmmError::TooFewSamples { .. })
        ));
        let wide = DMatrix::zeros(5, 2);
        assert!(matches!(
            fit_gmm_from(&wide, &g, &s),
            Err(GmmError::Dimension {
                found: 2,
                expected: 3
            })
        ));
    }
}
