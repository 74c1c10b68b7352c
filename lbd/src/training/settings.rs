//! What training does: how K is chosen, how the folds start, the alignment and the fit.

use crate::align::AlignmentMethod;
use crate::criteria::Criterion;
use crate::em::EmSettings;
use crate::pca::PcaSettings;
use crate::task::Task;
use crate::training::Validation;

/// The default [`TrainingSettings::sweep_rows`]. EM's cost grows with the rows, and rows at
/// 100 Hz are close to their neighbours, so past this many the sweep's criteria barely move with
/// more of them while its time keeps growing. Ten demonstrations of the synthetic grab and
/// place (about 1,400 aligned samples each: 13,870 rows for `lbd demo`'s ten) stay under it.
pub const SWEEP_ROWS: usize = 20_000;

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

/// Where EM starts on each cross-validation fold (the demonstrations without the held-out ones).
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
    /// move. So leave-one-out folds do not take it by default.
    FullFit,
    /// [`Self::FullFit`] on k-fold folds when the held-out error does not choose K (it is then a
    /// column to read, and the k-fold's folds fit 0.9 of the data, close to the full fit), and
    /// [`Self::KMeans`] otherwise: leave-one-out folds (so up to [`TrainingSettings::folds`]
    /// demonstrations nothing changes) and any fold of a training whose K the held-out error
    /// chooses (which must not have seen the held-out demonstrations).
    Auto,
}

impl FoldStart {
    /// The start the folds of `validation` take when `chooses` (the held-out error chooses K).
    pub(crate) fn resolved(self, validation: Validation, chooses: bool) -> Self {
        match (self, validation) {
            (Self::Auto, Validation::KFold { .. }) if !chooses => Self::FullFit,
            (Self::Auto, _) => Self::KMeans,
            (start, _) => start,
        }
    }
}

/// Settings of [`train`](crate::train).
#[derive(Clone, Debug, PartialEq)]
pub struct TrainingSettings {
    /// The task demonstrated; the demonstrations must be of it (read for it). Default
    /// [`Task::grab_and_place`].
    pub task: Task,
    /// How demonstrations are aligned. Default (and [`Self::for_task`]) the task's
    /// ([`Task::alignment`]).
    pub alignment: AlignmentMethod,
    /// Index of the reference demonstration; `None` for the one of median length.
    pub reference: Option<usize>,
    /// How K is chosen. Default AIC over 1..=10, as the thesis chose.
    pub k: KChoice,
    /// EM's settings.
    pub em: EmSettings,
    /// Whether to fill the held-out column by cross-validation (always done for that
    /// criterion).
    pub leave_one_out: bool,
    /// Leave-one-demonstration-out up to this many demonstrations; beyond, this many folds by
    /// demonstration drawn with `em.seed`, so the cross-validation's cost grows linearly with
    /// the demonstrations. At least 2. Default 10.
    pub folds: usize,
    /// Where EM starts on each cross-validation fold. Default [`FoldStart::Auto`].
    pub fold_start: FoldStart,
    /// With [`KChoice::Auto`], when the best K is the range's largest the sweep goes on, one K at
    /// a time, until the criterion turns or K reaches this cap (`k_max` or less: never).
    /// Default 20.
    pub k_cap: usize,
    /// With more aligned rows than this, the K sweep and the cross-validation fit evenly spaced
    /// rows of every demonstration, this many in all ([`Dataset::thinned`]), and the chosen K is
    /// then fitted again on every row, starting from its sweep fit. `None`: always every row.
    /// Default [`SWEEP_ROWS`], above ten demonstrations of the synthetic sets' length, so sets of
    /// up to ten train as they always did.
    ///
    /// [`Dataset::thinned`]: crate::Dataset::thinned
    pub sweep_rows: Option<usize>,
    /// How far (metres, one standard deviation) from the demonstrated grasp and release spots the
    /// gripper still acts, beyond the demonstrations' own spread. Default 0.007: the hand then
    /// closes and releases within about 1 cm of the spot.
    pub gripper_tolerance_m: f64,
    /// Whether to fit the mixture in a reduced space: PCA of the hand seen from every frame,
    /// keeping the axes that explain this share of their variance. Default `None`: no reduction.
    pub reduction: Option<PcaSettings>,
}

impl TrainingSettings {
    /// The default settings for `task`, aligned as it says.
    pub fn for_task(task: Task) -> Self {
        Self {
            alignment: task.alignment(),
            task,
            ..Self::default()
        }
    }
}

impl Default for TrainingSettings {
    fn default() -> Self {
        let task = Task::grab_and_place();
        Self {
            alignment: task.alignment(),
            task,
            reference: None,
            k: KChoice::Auto {
                criterion: Criterion::Aic,
                k_max: 10,
            },
            em: EmSettings::default(),
            leave_one_out: true,
            folds: 10,
            fold_start: FoldStart::Auto,
            k_cap: 20,
            sweep_rows: Some(SWEEP_ROWS),
            gripper_tolerance_m: 0.007,
            reduction: None,
        }
    }
}
