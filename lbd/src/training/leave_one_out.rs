//! Leave-one-demonstration-out: how well a model trained without a demonstration reproduces it.

use std::sync::atomic::{AtomicUsize, Ordering};

use nalgebra::{DMatrix, Point3};

use super::error::TrainingError;
use super::progress::TrainingStep;
use super::reduction::fit_reduction;
use super::settings::{FoldStart, TrainingSettings};
use crate::criteria::Sweep;
use crate::dataset::{Dataset, DatasetLayout};
use crate::demonstration::Demonstration;
use crate::em::{fit_gmm_from, fit_gmm_mixture};
use crate::gmm::Gmm;
use crate::gmr::GmrCovariance;
use crate::parallel::{cores, map_jobs};
use crate::pca::{PcaError, Reduction, SpatialPca};
use crate::policy::{ReproductionError, TaskRegression};
use crate::task::Task;

/// For every K of the sweep: the mean distance (metres) between a held-out demonstration's hand
/// and the target reproduced for it from time by a model trained on the others, averaged over
/// the demonstrations. Unlike AIC and BIC it does not treat correlated samples as independent.
/// The folds are independent fits and run on every core, largest K first. With a reduction,
/// each fold fits its own PCA, unless it starts from the full fit (whose space it must share).
pub(super) fn fill_leave_one_out(
    sweep: &mut Sweep,
    dataset: &Dataset,
    task: &Task,
    aligned: &[Demonstration],
    settings: &TrainingSettings,
    pca: Option<&SpatialPca>,
    progress: &(dyn Fn(TrainingStep) + Sync),
) -> Result<(), TrainingError> {
    if aligned.len() < 2 {
        return Err(TrainingError::TooFewForLeaveOneOut(aligned.len()));
    }
    let (em, start) = (&settings.em, settings.fold_start);
    let folds = (0..aligned.len())
        .map(|d| {
            let data = dataset.without(d);
            let fold_pca = match (&settings.reduction, start) {
                (None, _) => None,
                (Some(_), FoldStart::FullFit) => pca.cloned(),
                (Some(reduction), FoldStart::KMeans) => {
                    Some(fit_reduction(&data, &dataset.layout, reduction, em)?)
                }
            };
            Ok(match fold_pca {
                Some(pca) => (pca.reduce(&data)?, Some(pca)),
                None => (data, None),
            })
        })
        .collect::<Result<Vec<(DMatrix<f64>, Option<SpatialPca>)>, PcaError>>()?;
    let jobs: Vec<(usize, usize)> = (0..sweep.rows.len())
        .rev()
        .flat_map(|row| (0..aligned.len()).map(move |held_out| (row, held_out)))
        .collect();
    // A K is done when its last fold is.
    let folds_left: Vec<AtomicUsize> = (0..sweep.rows.len())
        .map(|_| AtomicUsize::new(aligned.len()))
        .collect();
    let ks_done = AtomicUsize::new(0);
    let ks = sweep.rows.len();
    let errors = map_jobs(&jobs, cores(), |&(row, held_out)| {
        let (data, fold_pca) = &folds[held_out];
        let k = sweep.rows[row].k;
        let model = match start {
            FoldStart::KMeans => fit_gmm_mixture(data, k, em)?,
            FoldStart::FullFit => fit_gmm_from(data, &sweep.fits[row].model, em)?.model,
        };
        let demo = &aligned[held_out];
        let error = match fold_pca {
            Some(pca) => {
                let reduction = Reduction {
                    pca: pca.clone(),
                    gmm: model,
                };
                reduced_reproduction_error(task, &reduction, demo)?
            }
            None => reproduction_error(task, &model, demo)?,
        };
        if folds_left[row].fetch_sub(1, Ordering::AcqRel) == 1 {
            let done = ks_done.fetch_add(1, Ordering::AcqRel) + 1;
            progress(TrainingStep::LeftOut { k, done, total: ks });
        }
        Ok::<_, TrainingError>((row, error))
    });
    let mut totals = vec![0.0; sweep.rows.len()];
    for result in errors {
        let (row, error) = result?;
        totals[row] += error;
    }
    for (row, total) in sweep.rows.iter_mut().zip(totals) {
        row.loo = Some(total / aligned.len() as f64);
    }
    Ok(())
}

/// Mean distance between `demo`'s hand and the target reproduced from time for its frames, for
/// a mixture over `task`'s dataset.
pub fn reproduction_error(
    task: &Task,
    gmm: &Gmm,
    demo: &Demonstration,
) -> Result<f64, ReproductionError> {
    let task_regression = TaskRegression::new(
        gmm,
        &DatasetLayout::for_task(task),
        &relation_origins(task, demo),
        GmrCovariance::TotalCovariance,
    )?;
    mean_distance(task_regression, demo)
}

/// [`reproduction_error`] of a mixture fitted in a reduced space, regressed there.
pub fn reduced_reproduction_error(
    task: &Task,
    reduction: &Reduction,
    demo: &Demonstration,
) -> Result<f64, ReproductionError> {
    let task_regression = TaskRegression::reduced(
        reduction,
        &DatasetLayout::for_task(task),
        &relation_origins(task, demo),
        GmrCovariance::TotalCovariance,
    )?;
    mean_distance(task_regression, demo)
}

/// Where `demo` had each of `task`'s relation frames, every arm's, arm after arm.
fn relation_origins(task: &Task, demo: &Demonstration) -> Vec<Point3<f64>> {
    (0..task.arms().len())
        .flat_map(|a| task.relation_frames(a))
        .map(|f| demo.frame_in_base(f))
        .collect()
}

/// Mean distance between `demo`'s hands and `task`'s targets at each of its steps, over every
/// arm.
fn mean_distance(mut task: TaskRegression, demo: &Demonstration) -> Result<f64, ReproductionError> {
    let mut total = 0.0;
    for i in 0..demo.len() {
        let targets = task.targets_at(i as f64)?;
        for (a, target) in targets.iter().enumerate() {
            total += (target.position - demo.arm_hand_in_base(a, i)).norm();
        }
    }
    Ok(total / (demo.len() * task.arm_count()) as f64)
}
