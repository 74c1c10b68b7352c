//! What training does: how K is chosen, how the folds start, the alignment and the fit.

use crate::align::AlignmentMethod;
use crate::criteria::Criterion;
use crate::em::EmSettings;
use crate::pca::PcaSettings;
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

/// Settings of [`train`](crate::train).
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
