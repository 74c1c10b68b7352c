//! K at the edge: when the criterion's best K is the largest tried, the sweep goes on.

use std::ops::RangeInclusive;

use serde::{Deserialize, Serialize};

use super::error::TrainingError;
use crate::criteria::{Criterion, Sweep};

/// What the sweep did because the criterion's best K was the range's largest.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case", deny_unknown_fields)]
#[non_exhaustive]
pub enum KEdge {
    /// The range was extended up to `k_max`, where the criterion turned: the chosen K is inside.
    Turned {
        /// The largest K fitted.
        k_max: usize,
    },
    /// The chosen K is the cap (the largest K tried): the criterion may still fall beyond it.
    Capped {
        /// The cap.
        cap: usize,
    },
}

impl KEdge {
    /// The operator's sentence for it.
    pub fn describe(self, criterion: Criterion) -> String {
        let name = criterion.name();
        match self {
            Self::Turned { k_max } => {
                format!("the range was extended to K = {k_max}, where {name} turned")
            }
            Self::Capped { cap } => format!(
                "K = {cap} is the cap and {name} was still falling there: a larger cap may \
                 choose more components"
            ),
        }
    }
}

/// When `criterion`'s best row of `sweep` is its last, calls `grow(sweep, ks)` for the next
/// `step` values of K, until the best row is no longer the
/// last or K reaches `cap`. `None` when the best K was inside the range to begin with.
pub(super) fn extend_past_edge(
    sweep: &mut Sweep,
    criterion: Criterion,
    cap: usize,
    step: usize,
    mut grow: impl FnMut(&mut Sweep, RangeInclusive<usize>) -> Result<(), TrainingError>,
) -> Result<Option<KEdge>, TrainingError> {
    let at_edge = |sweep: &Sweep| sweep.best(criterion) == Some(sweep.rows.len() - 1);
    if sweep.rows.is_empty() || !at_edge(sweep) {
        return Ok(None);
    }
    loop {
        let k = sweep.rows.last().map_or(0, |row| row.k);
        if k >= cap {
            return Ok(Some(KEdge::Capped { cap: k }));
        }
        let last = cap.min(k + step.max(1));
        grow(sweep, k + 1..=last)?;
        if !at_edge(sweep) {
            return Ok(Some(KEdge::Turned { k_max: last }));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::criteria::SweepRow;
    use crate::em::{EmSettings, fit_gmm};
    use nalgebra::dmatrix;

    /// A sweep whose AIC is `values[i]` at K = i + 1.
    fn sweep_of(values: &[f64]) -> Sweep {
        let fit = fit_gmm(&dmatrix![0.0; 1.0], 1, &EmSettings::default()).unwrap();
        let rows = values.iter().enumerate().map(|(i, &aic)| row(i + 1, aic));
        Sweep {
            rows: rows.collect(),
            fits: vec![fit; values.len()],
        }
    }

    fn row(k: usize, aic: f64) -> SweepRow {
        SweepRow {
            k,
            n_parameters: 0,
            log_likelihood: 0.0,
            aic,
            bic: 0.0,
            fit_ms: 0.0,
            loo: None,
        }
    }

    /// Grows `sweep` with the AIC of `curve(k)`.
    fn grow_by(
        curve: fn(usize) -> f64,
    ) -> impl FnMut(&mut Sweep, RangeInclusive<usize>) -> Result<(), TrainingError> {
        move |sweep, ks| {
            for k in ks {
                sweep.rows.push(row(k, curve(k)));
                sweep.fits.push(sweep.fits[0].clone());
            }
            Ok(())
        }
    }

    #[test]
    fn the_range_grows_until_the_criterion_turns_or_the_cap() {
        // Falling to K = 6, rising after.
        let valley = |k: usize| (k as f64 - 6.0).powi(2);
        let mut sweep = sweep_of(&[25.0, 16.0, 9.0]);
        let edge = extend_past_edge(&mut sweep, Criterion::Aic, 20, 1, grow_by(valley)).unwrap();
        assert_eq!(edge, Some(KEdge::Turned { k_max: 7 }));
        assert_eq!(sweep.rows.len(), 7);
        assert_eq!(sweep.best(Criterion::Aic), Some(5));
        // Two at a time: K = 4, 5, then 6, 7; never past the cap.
        let mut sweep = sweep_of(&[25.0, 16.0, 9.0]);
        let edge = extend_past_edge(&mut sweep, Criterion::Aic, 20, 2, grow_by(valley)).unwrap();
        assert_eq!(
            (edge, sweep.best(Criterion::Aic)),
            (Some(KEdge::Turned { k_max: 7 }), Some(5))
        );
        let falling = |k: usize| -(k as f64);
        let mut sweep = sweep_of(&[-1.0, -2.0]);
        let edge = extend_past_edge(&mut sweep, Criterion::Aic, 5, 2, grow_by(falling)).unwrap();
        assert_eq!(
            (edge, sweep.rows.len()),
            (Some(KEdge::Capped { cap: 5 }), 5)
        );

        let mut sweep = sweep_of(&[-1.0, -2.0]);
        let edge = extend_past_edge(&mut sweep, Criterion::Aic, 5, 1, grow_by(falling)).unwrap();
        assert_eq!(edge, Some(KEdge::Capped { cap: 5 }));
        assert_eq!(sweep.rows.len(), 5);

        // Inside the range: nothing is fitted.
        let mut sweep = sweep_of(&[3.0, 1.0, 2.0]);
        let edge = extend_past_edge(&mut sweep, Criterion::Aic, 20, 1, grow_by(falling)).unwrap();
        assert_eq!((edge, sweep.rows.len()), (None, 3));
        // A cap at or below the range: the edge is said, nothing is fitted.
        let mut sweep = sweep_of(&[3.0, 2.0, 1.0]);
        let edge = extend_past_edge(&mut sweep, Criterion::Aic, 3, 1, grow_by(falling)).unwrap();
        assert_eq!(
            (edge, sweep.rows.len()),
            (Some(KEdge::Capped { cap: 3 }), 3)
        );
        assert!(edge.unwrap().describe(Criterion::Aic).contains("cap"));
    }
}
