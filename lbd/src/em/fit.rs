//! The fit: settings, the k-means start and the iterations to convergence.

use nalgebra::{DMatrix, DVector};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::pass::{Normalise, Workspace};
use crate::columns::{Rows, centred_of, column_means_of};
use crate::gmm::{Gmm, GmmError};
use crate::kmeans::{KMeans, KMeansSettings, check_finite};

/// Settings of [`fit_gmm`] and [`fit_gmm_from`]. Defaults are scikit-learn's.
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
    /// kept. Ignored by [`fit_gmm_from`]. Default 1.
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

fn check_settings(s: &EmSettings) -> Result<(), GmmError> {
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

pub(crate) fn check_data(data: &DMatrix<f64>, k: usize) -> Result<(), GmmError> {
    check_rows(Rows::all(data), k)
}

/// [`check_data`] for some rows of a matrix: every value of the matrix must be finite.
fn check_rows(rows: Rows<'_>, k: usize) -> Result<(), GmmError> {
    let data = rows.samples();
    if k == 0 {
        return Err(GmmError::NoComponents);
    }
    if data.ncols() == 0 {
        return Err(GmmError::Dimension {
            found: 0,
            expected: 1,
        });
    }
    if rows.count() < k {
        return Err(GmmError::TooFewSamples {
            samples: rows.count(),
            components: k,
        });
    }
    Ok(check_finite(data)?)
}

/// The data, centred, and the offset that was taken off.
pub(crate) struct Problem {
    pub(crate) x: DMatrix<f64>,
    offset: DVector<f64>,
}

impl Problem {
    pub(crate) fn new(rows: Rows<'_>) -> Self {
        let offset = column_means_of(rows);
        Self {
            x: centred_of(rows, &offset),
            offset,
        }
    }

    /// `gmm` with its means moved by `sign * offset`.
    pub(crate) fn shifted(&self, gmm: &Gmm, sign: f64) -> Gmm {
        let means = gmm
            .means()
            .iter()
            .map(|mu| mu + &self.offset * sign)
            .collect();
        Gmm::assemble(
            gmm.weights().clone(),
            means,
            gmm.covariances().to_vec(),
            gmm.precision_cholesky().to_vec(),
        )
    }

    /// scikit-learn's loop: E-step (log-likelihood of the current parameters), M-step, then the
    /// convergence test on the change of the E-step's mean log-likelihood.
    fn iterate(
        &self,
        initial: Gmm,
        ws: &mut Workspace,
        settings: &EmSettings,
    ) -> Result<Run, GmmError> {
        let n = self.x.nrows() as f64;
        let mut model = initial;
        let mut history = Vec::with_capacity(settings.max_iter.min(1000) + 1);
        let mut previous_mean = f64::NEG_INFINITY;
        let mut iterations = 0;
        let mut converged = false;
        while iterations < settings.max_iter {
            iterations += 1;
            let log_likelihood = ws.pass(&self.x, &model, true);
            history.push(log_likelihood);
            model = ws.m_step(settings.reg_covar, iterations, Normalise::BySum)?;
            let mean = log_likelihood / n;
            let change = mean - previous_mean;
            previous_mean = mean;
            if change.abs() < settings.tol {
                converged = true;
                break;
            }
        }
        Ok(Run {
            model,
            iterations,
            converged,
            history,
        })
    }

    /// The fit from a run: the likelihood of its last parameters (one more pass), and the
    /// offset put back.
    fn finish(&self, run: Run, ws: &mut Workspace) -> EmFit {
        let Run {
            model,
            iterations,
            converged,
            mut history,
        } = run;
        let log_likelihood = ws.pass(&self.x, &model, false);
        history.push(log_likelihood);
        EmFit {
            model: self.shifted(&model, 1.0),
            log_likelihood,
            iterations,
            converged,
            log_likelihood_history: history,
        }
    }
}

/// EM's iterations on the centred data, before the last pass.
struct Run {
    /// The parameters after the last M-step, centred.
    model: Gmm,
    iterations: usize,
    converged: bool,
    /// The E-steps' log-likelihoods.
    history: Vec<f64>,
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{dmatrix, dvector};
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
