//! Cross-validation folds by demonstration: leave-one-out up to a fold count, k-fold beyond it.
//!
//! A fold is a list of held-out demonstrations; what it trains on is the dataset's rows without
//! them, as row ranges of the one dataset ([`FoldAssignment::training_rows`]), never a copy.

use std::fmt;
use std::ops::Range;

use rand::SeedableRng;
use rand::seq::SliceRandom;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use super::error::TrainingError;
use crate::dataset::Dataset;

/// Which cross-validation filled the K table's held-out column (`loo`), and with how many folds.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case", deny_unknown_fields)]
#[non_exhaustive]
pub enum Validation {
    /// Every demonstration held out alone: one fold per demonstration.
    LeaveOneOut {
        /// Folds (the demonstrations).
        folds: usize,
    },
    /// The demonstrations dealt in an order drawn with the training's seed into `folds` folds
    /// whose sizes differ by at most one; each demonstration is held out in exactly one.
    KFold {
        /// Folds.
        folds: usize,
    },
}

impl Validation {
    /// Number of folds.
    pub fn folds(self) -> usize {
        match self {
            Self::LeaveOneOut { folds } | Self::KFold { folds } => folds,
        }
    }
}

impl fmt::Display for Validation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::LeaveOneOut { folds } => write!(f, "leave-one-demonstration-out, {folds} folds"),
            Self::KFold { folds } => write!(f, "{folds}-fold by demonstration"),
        }
    }
}

/// Which demonstrations each fold holds out.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct FoldAssignment {
    validation: Validation,
    /// Each fold's held-out demonstrations, in increasing order.
    held_out: Vec<Vec<usize>>,
}

impl FoldAssignment {
    /// Leave-one-out when there are at most `max_folds` demonstrations, else `max_folds` folds
    /// drawn with `seed` (ChaCha8).
    pub fn new(demonstrations: usize, max_folds: usize, seed: u64) -> Result<Self, TrainingError> {
        if demonstrations < 2 {
            return Err(TrainingError::TooFewForValidation(demonstrations));
        }
        if max_folds < 2 {
            return Err(TrainingError::BadFolds(max_folds));
        }
        if demonstrations <= max_folds {
            return Ok(Self {
                validation: Validation::LeaveOneOut {
                    folds: demonstrations,
                },
                held_out: (0..demonstrations).map(|d| vec![d]).collect(),
            });
        }
        let mut order: Vec<usize> = (0..demonstrations).collect();
        order.shuffle(&mut ChaCha8Rng::seed_from_u64(seed));
        let mut held_out = vec![Vec::with_capacity(demonstrations.div_ceil(max_folds)); max_folds];
        for (i, d) in order.into_iter().enumerate() {
            held_out[i % max_folds].push(d);
        }
        for fold in &mut held_out {
            fold.sort_unstable();
        }
        Ok(Self {
            validation: Validation::KFold { folds: max_folds },
            held_out,
        })
    }

    /// Which validation this is.
    pub fn validation(&self) -> Validation {
        self.validation
    }

    /// Each fold's held-out demonstrations, in increasing order.
    pub fn held_out(&self) -> &[Vec<usize>] {
        &self.held_out
    }

    /// The rows of `dataset` fold `fold` trains on: every demonstration's rows but its held-out
    /// ones, neighbours merged. A view: a few ranges, whatever the dataset's size.
    ///
    /// # Panics
    /// If `fold` is not a fold or the dataset has fewer demonstrations than were assigned.
    pub fn training_rows(&self, fold: usize, dataset: &Dataset) -> Vec<Range<usize>> {
        let held_out = &self.held_out[fold];
        let mut rows: Vec<Range<usize>> = Vec::with_capacity(held_out.len() + 1);
        for (d, range) in dataset.demonstrations.iter().enumerate() {
            if held_out.binary_search(&d).is_ok() {
                continue;
            }
            match rows.last_mut() {
                Some(last) if last.end == range.start => last.end = range.end,
                _ => rows.push(range.clone()),
            }
        }
        rows
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_demonstration_is_held_out_exactly_once_and_the_seed_decides() {
        for (n, folds) in [(2, 10), (10, 10), (11, 10), (12, 10), (64, 10), (200, 7)] {
            let assignment = FoldAssignment::new(n, folds, 3).unwrap();
            let mut seen = vec![0; n];
            for fold in assignment.held_out() {
                assert!(!fold.is_empty());
                for &d in fold {
                    seen[d] += 1;
                }
            }
            assert!(seen.iter().all(|&c| c == 1), "{n} in {folds}: {seen:?}");
            let sizes: Vec<usize> = assignment.held_out().iter().map(Vec::len).collect();
            let (min, max) = (sizes.iter().min().unwrap(), sizes.iter().max().unwrap());
            assert!(max - min <= 1, "{sizes:?}");
            assert_eq!(assignment.validation().folds(), n.min(folds));
            assert_eq!(assignment, FoldAssignment::new(n, folds, 3).unwrap());
        }
        assert_eq!(
            FoldAssignment::new(8, 10, 0).unwrap().validation(),
            Validation::LeaveOneOut { folds: 8 }
        );
        let a = FoldAssignment::new(64, 10, 1).unwrap();
        let b = FoldAssignment::new(64, 10, 2).unwrap();
        assert_eq!(a.validation(), Validation::KFold { folds: 10 });
        assert_ne!(a.held_out(), b.held_out(), "another seed deals other folds");
        assert!(matches!(
            FoldAssignment::new(1, 10, 0),
            Err(TrainingError::TooFewForValidation(1))
        ));
        assert!(matches!(
            FoldAssignment::new(5, 1, 0),
            Err(TrainingError::BadFolds(1))
        ));
    }

    #[test]
    fn a_fold_trains_on_the_other_demonstrations_rows() {
        use crate::demonstration::fixtures::line_demo;
        let demos: Vec<_> = (0..5).map(|i| line_demo(&format!("d{i}"), 3 + i)).collect();
        let dataset = Dataset::complete(&demos);
        let assignment = FoldAssignment {
            validation: Validation::KFold { folds: 2 },
            held_out: vec![vec![1, 4], vec![0, 2, 3]],
        };
        // Rows: d0 0..3, d1 3..7, d2 7..12, d3 12..18, d4 18..25.
        assert_eq!(assignment.training_rows(0, &dataset), [0..3, 7..18]);
        assert_eq!(assignment.training_rows(1, &dataset), [3..7, 18..25]);
    }
}
