//! Training: demonstrations in, a model out — align, complete, fit a mixture per K, choose K.

use std::sync::atomic::{AtomicUsize, Ordering};

use nalgebra::{DMatrix, Point3};

use crate::align::{Alignment, AlignmentError, AlignmentMethod, GripperEvents, align};
use crate::criteria::{Criterion, Sweep, sweep_k_reporting};
use crate::dataset::{Dataset, DatasetLayout};
use crate::demonstration::Demonstration;
use crate::em::{EmSettings, fit_gmm_from, fit_gmm_mixture};
use crate::gmm::{Gmm, GmmError};
use crate::gmr::GmrCovariance;
use crate::gripper::GripperEvent;
use crate::model::{KSelection, Model, Provenance};
use crate::parallel::{cores, map_jobs};
use crate::pca::{PcaError, PcaSettings, Reduction, SpatialPca};
use crate::policy::{ReproductionError, TaskRegression};
use crate::task::Task;

/// How K is chosen.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum KChoice {
    /// This K.
    Fixed(usize),
    /// The best of `1..=k_max` by `criterion`.
    Auto {
        /// What decides.
        criterion: Criterion,
        /// The largest K tried.
        k_max: usize,
    },
}

/// Where EM starts on each leave-one-out fold (the demonstrations without the held-out one).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum FoldStart {
    /// A fresh k-means start on the fold's own data, as the full fit had: nothing the fold's
    /// model holds has seen the held-out demonstration.
    KMeans,
    /// The full fit's parameters for that K: no k-means and fewer EM iterations (about a third
    /// less CPU for the default Train), but the start has seen the held-out demonstration, and
    /// EM stopped by `tol` keeps some of that. On the synthetic sets (seeds 1 to 3) it moved the
    /// error at K >= 7 by up to 0.007 m, and for seed 2 the K the error picks from 10 to 9; on
    /// the default task's fixture (4 demonstrations, K = 1..3) K stays 3 but its error moves from
    /// 0.0685 to 0.0699 m, so the model file changes. AIC and BIC, from the full fits, never
    /// move. So it is not the default.
    FullFit,
}

/// Settings of [`train`].
#[derive(Clone, Debug, PartialEq)]
pub struct TrainingSettings {
    /// The task demonstrated; the demonstrations must be of it (read for it). Default
    /// [`Task::grab_and_place`].
    pub task: Task,
    /// How demonstrations are aligned. Default DTW with no band.
    pub alignment: AlignmentMethod,
    /// Index of the reference demonstration; `None` for the one of median length.
    pub reference: Option<usize>,
    /// How K is chosen. Default AIC over 1..=10, as the thesis chose.
    pub k: KChoice,
    /// EM's settings.
    pub em: EmSettings,
    /// Whether to fill the leave-one-demonstration-out column (always done for that criterion).
    pub leave_one_out: bool,
    /// Where EM starts on each leave-one-out fold. Default [`FoldStart::KMeans`].
    pub fold_start: FoldStart,
    /// How far (metres, one standard deviation) from the demonstrated grasp and release spots the
    /// gripper still acts, beyond the demonstrations' own spread. Default 0.007: the hand then
    /// closes and releases within about 1 cm of the spot.
    pub gripper_tolerance_m: f64,
    /// Whether to fit the mixture in a reduced space: PCA of the hand seen from every frame,
    /// keeping the axes that explain this share of their variance. Default `None`: no reduction.
    pub reduction: Option<PcaSettings>,
}

impl Default for TrainingSettings {
    fn default() -> Self {
        Self {
            task: Task::grab_and_place(),
            alignment: AlignmentMethod::Dtw { band: None },
            reference: None,
            k: KChoice::Auto {
                criterion: Criterion::Aic,
                k_max: 10,
            },
            em: EmSettings::default(),
            leave_one_out: true,
            fold_start: FoldStart::KMeans,
            gripper_tolerance_m: 0.007,
            reduction: None,
        }
    }
}

/// Why training failed.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum TrainingError {
    /// The demonstrations could not be aligned.
    #[error(transparent)]
    Alignment(#[from] AlignmentError),
    /// EM failed.
    #[error("fitting the mixture: {0}")]
    Mixture(#[from] GmmError),
    /// Leave-one-out evaluation could not reproduce a held-out demonstration.
    #[error("leave-one-out reproduction: {0}")]
    Reproduction(#[from] ReproductionError),
    /// No demonstrations were given.
    #[error("no demonstrations to train on")]
    NoDemonstrations,
    /// K is out of range.
    #[error("K must be at least 1 (got {0})")]
    BadK(usize),
    /// A demonstration lacks some of the task's gripper events.
    #[error(
        "demonstration `{demonstration}` shows {found} of the task's {expected} gripper events \
         (starting open, the gripper closes, opens, … in turn)"
    )]
    MissingGripperEvents {
        /// The demonstration.
        demonstration: String,
        /// Events it shows.
        found: usize,
        /// Events the task has.
        expected: usize,
    },
    /// A demonstration was not read for the task trained.
    #[error(
        "demonstration `{demonstration}` is not one of the task `{task}` (read it for that task)"
    )]
    NotOfTask {
        /// The demonstration.
        demonstration: String,
        /// The task.
        task: String,
    },
    /// The gripper tolerance is not a positive length.
    #[error("gripper tolerance {0} m is not a positive length")]
    BadGripperTolerance(f64),
    /// The spatial columns could not be reduced.
    #[error("reducing the spatial columns: {0}")]
    Reduction(#[from] PcaError),
    /// Leave-one-out needs at least two demonstrations.
    #[error("leave-one-out needs at least two demonstrations, got {0}")]
    TooFewForLeaveOneOut(usize),
}

/// A trained model and what training saw on the way.
#[derive(Clone, Debug)]
pub struct Training {
    /// The model.
    pub model: Model,
    /// The alignment, with each demonstration's cost.
    pub alignment: Alignment,
    /// The completed dataset the mixture was fitted to.
    pub dataset: Dataset,
    /// Every K's mixture, one per row of the model's K table, so an operator can look at each
    /// and pick another K than the criterion did ([`Self::model_with_k`]). Over the dataset's
    /// dimensions: with a reduction, mapped back.
    pub mixtures: Vec<Gmm>,
    /// With a reduction, every K's mixture as fitted in the reduced space, one per row; empty
    /// without.
    pub reduced_mixtures: Vec<Gmm>,
}

impl Training {
    /// The model with `k` components instead of the chosen ones (the K table is kept, the
    /// criterion dropped: the operator chose); `None` when the sweep did not fit that K.
    pub fn model_with_k(&self, k: usize) -> Option<Model> {
        let table = &self.model.selection.table;
        let i = table.iter().position(|row| row.k == k)?;
        let mut model = self.model.clone();
        model.gmm = self.mixtures.get(i)?.clone();
        if let Some(reduction) = &mut model.reduction {
            reduction.gmm = self.reduced_mixtures.get(i)?.clone();
        }
        model.selection.k = k;
        model.selection.criterion = None;
        Some(model)
    }
}

/// How far a training has come, for a progress bar.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TrainingStep {
    /// Aligning the demonstrations in time.
    Aligning,
    /// A mixture with `k` components is fitted; `done` of `total` are.
    Fitted {
        /// Its number of components.
        k: usize,
        /// Fits done so far.
        done: usize,
        /// Fits in the sweep.
        total: usize,
    },
    /// Leave-one-demonstration-out for `k` is done; `done` of `total` values of K are.
    LeftOut {
        /// Its number of components.
        k: usize,
        /// Values of K done so far.
        done: usize,
        /// Values of K in the sweep.
        total: usize,
    },
}

/// Trains a model from raw demonstrations.
pub fn train(
    demos: &[Demonstration],
    settings: &TrainingSettings,
) -> Result<Training, TrainingError> {
    train_reporting(demos, settings, &|_| {})
}

/// [`train`], telling `progress` each step as it ends (from the thread that ran it).
pub fn train_reporting(
    demos: &[Demonstration],
    settings: &TrainingSettings,
    progress: &(dyn Fn(TrainingStep) + Sync),
) -> Result<Training, TrainingError> {
    progress(TrainingStep::Aligning);
    let task = &settings.task;
    if let Some(demo) = demos.iter().find(|d| !d.is_of_task(task)) {
        return Err(TrainingError::NotOfTask {
            demonstration: demo.name().to_owned(),
            task: task.name().to_owned(),
        });
    }
    let (gripper, event_order) = learn_gripper(task, demos, settings.gripper_tolerance_m)?;
    let alignment = align(demos, settings.alignment, settings.reference)?;
    let dataset = Dataset::complete_for(task, &alignment.demonstrations);
    let (ks, criterion) = match settings.k {
        KChoice::Fixed(k) => (k..=k, None),
        KChoice::Auto { criterion, k_max } => (1..=k_max, Some(criterion)),
    };
    if *ks.start() == 0 || ks.is_empty() {
        return Err(TrainingError::BadK(*ks.end()));
    }
    let total = ks.clone().count();
    let done = AtomicUsize::new(0);
    let fitted = |k| {
        let done = done.fetch_add(1, Ordering::Relaxed) + 1;
        progress(TrainingStep::Fitted { k, done, total });
    };
    let pca = match &settings.reduction {
        Some(pca) => Some(fit_reduction(
            &dataset.samples,
            &dataset.layout,
            pca,
            &settings.em,
        )?),
        None => None,
    };
    let fitted_samples = match &pca {
        Some(pca) => pca.reduce(&dataset.samples)?,
        None => dataset.samples.clone(),
    };
    let mut sweep = sweep_k_reporting(&fitted_samples, ks, &settings.em, &fitted)?;
    if settings.leave_one_out || criterion == Some(Criterion::LeaveOneOut) {
        fill_leave_one_out(
            &mut sweep,
            &dataset,
            task,
            &alignment.demonstrations,
            settings,
            pca.as_ref(),
            progress,
        )?;
    }
    let best = criterion
        .and_then(|c| sweep.best(c))
        .unwrap_or(sweep.rows.len() - 1);
    let reference = &alignment.demonstrations[alignment.reference];
    let time = reference.time();
    let sample_period_s = (time[time.len() - 1] - time[0]) / (time.len().max(2) - 1) as f64;
    let fits: Vec<Gmm> = sweep.fits.into_iter().map(|fit| fit.model).collect();
    let (mixtures, reduced_mixtures, reduction) = match pca {
        Some(pca) => {
            let lifted = fits
                .iter()
                .map(|gmm| pca.lift(gmm))
                .collect::<Result<Vec<_>, _>>()?;
            let reduction = Reduction {
                pca,
                gmm: fits[best].clone(),
            };
            (lifted, fits, Some(reduction))
        }
        None => (fits, Vec::new(), None),
    };
    let model = Model {
        task: task.clone(),
        layout: dataset.layout.clone(),
        gmm: mixtures[best].clone(),
        reduction,
        gripper,
        event_order,
        selection: KSelection {
            k: sweep.rows[best].k,
            criterion,
            table: sweep.rows,
        },
        aligned_length: reference.len(),
        sample_period_s,
        provenance: Provenance {
            demonstrations: demos.iter().map(|d| d.name().to_owned()).collect(),
            alignment: settings.alignment,
            reference: reference.name().to_owned(),
            alignment_costs: alignment.costs.clone(),
            reg_covar: settings.em.reg_covar,
            seed: settings.em.seed,
            software: concat!("embody-lbd ", env!("CARGO_PKG_VERSION")).to_owned(),
        },
    };
    Ok(Training {
        model,
        alignment,
        dataset,
        mixtures,
        reduced_mixtures,
    })
}

/// The PCA of the dataset's frame columns, its discarded axes floored at EM's `reg_covar`.
fn fit_reduction(
    samples: &DMatrix<f64>,
    layout: &DatasetLayout,
    settings: &PcaSettings,
    em: &EmSettings,
) -> Result<SpatialPca, PcaError> {
    let columns = SpatialPca::columns_of(layout);
    SpatialPca::fit(samples, &columns, settings, em.reg_covar)
}

/// Where, relative to its frame, each demonstration did each of the task's gripper events (every
/// arm's, arm after arm), and the order the events came in across arms: by their mean time, as a
/// share of each demonstration's length.
fn learn_gripper(
    task: &Task,
    demos: &[Demonstration],
    tolerance_m: f64,
) -> Result<(Vec<GripperEvent>, Vec<usize>), TrainingError> {
    if !(tolerance_m > 0.0 && tolerance_m.is_finite()) {
        return Err(TrainingError::BadGripperTolerance(tolerance_m));
    }
    let mut events = Vec::with_capacity(task.event_count());
    // (mean time share, arm) of each event, arm after arm.
    let mut times: Vec<(f64, usize)> = Vec::with_capacity(task.event_count());
    // Every arm's events of each demonstration, found once.
    let found: Vec<GripperEvents> = demos.iter().map(GripperEvents::find).collect();
    for a in 0..task.arms().len() {
        let frames = task.event_frames(a);
        let mut relations = vec![Vec::with_capacity(demos.len()); frames.len()];
        let mut shares = vec![0.0; frames.len()];
        for (demo, found) in demos.iter().zip(&found) {
            let samples: Vec<usize> = found.samples_of(a).take(frames.len()).collect();
            if samples.len() < frames.len() {
                return Err(TrainingError::MissingGripperEvents {
                    demonstration: demo.name().to_owned(),
                    found: samples.len(),
                    expected: frames.len(),
                });
            }
            for (((relations, share), &frame), sample) in relations
                .iter_mut()
                .zip(&mut shares)
                .zip(&frames)
                .zip(samples)
            {
                relations.push(demo.arm_hand_in_base(a, sample) - demo.frame_in_base(frame));
                *share += sample as f64 / demo.len() as f64;
            }
        }
        times.extend(shares.into_iter().map(|share| (share, a)));
        for r in &relations {
            events.push(
                GripperEvent::from_relations(r, tolerance_m)
                    .ok_or(TrainingError::NoDemonstrations)?,
            );
        }
    }
    // Each arm's own events keep their order: within every demonstration they come in turn.
    times.sort_by(|x, y| x.0.total_cmp(&y.0).then(x.1.cmp(&y.1)));
    Ok((events, times.into_iter().map(|(_, a)| a).collect()))
}

/// For every K of the sweep: the mean distance (metres) between a held-out demonstration's hand
/// and the target reproduced for it from time by a model trained on the others, averaged over
/// the demonstrations. Unlike AIC and BIC it does not treat correlated samples as independent.
/// The folds are independent fits and run on every core, largest K first. With a reduction,
/// each fold fits its own PCA, unless it starts from the full fit (whose space it must share).
fn fill_leave_one_out(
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
