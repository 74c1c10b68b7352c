//! The data EM runs on (checked, then centred) and its loop of E- and M-steps.

use nalgebra::{DMatrix, DVector};

use super::pass::{Normalise, Workspace};
use super::settings::{EmFit, EmSettings};
use crate::columns::{Rows, centred_of, column_means_of};
use crate::gmm::{Gmm, GmmError};
use crate::kmeans::check_finite;

pub(crate) fn check_data(data: &DMatrix<f64>, k: usize) -> Result<(), GmmError> {
    check_rows(Rows::all(data), k)
}

/// [`check_data`] for some rows of a matrix: every value of the matrix must be finite.
pub(super) fn check_rows(rows: Rows<'_>, k: usize) -> Result<(), GmmError> {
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
    pub(super) fn iterate(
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
    pub(super) fn finish(&self, run: Run, ws: &mut Workspace) -> EmFit {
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
pub(super) struct Run {
    /// The parameters after the last M-step, centred.
    pub(super) model: Gmm,
    iterations: usize,
    converged: bool,
    /// The E-steps' log-likelihoods.
    history: Vec<f64>,
}
