//! Cross-validation by demonstration: k-fold beyond the fold count chooses about the K that
//! leave-one-out chooses, and the model file says which ran.

#![allow(clippy::unwrap_used)] // Tests: a failed set-up step should fail them.

use embody_lbd::{
    AlignmentMethod, Criterion, KChoice, SyntheticSettings, TrainingSettings, Validation, train,
};

/// Twelve synthetic demonstrations of `seed` at 10 Hz (about 140 samples each: debug builds fit
/// slowly), K by the held-out error over 1..=6, not extended.
fn chosen_k(seed: u64, folds: usize) -> (usize, Option<Validation>) {
    let demos = SyntheticSettings {
        demonstrations: 12,
        seed,
        sample_rate_hz: 10.0,
        ..Default::default()
    }
    .demonstrations()
    .unwrap();
    let settings = TrainingSettings {
        alignment: AlignmentMethod::Dtw { band: Some(0.2) },
        k: KChoice::Auto {
            criterion: Criterion::LeaveOneOut,
            k_max: 6,
        },
        k_cap: 6,
        folds,
        ..Default::default()
    };
    let model = train(&demos, &settings).unwrap().model;
    let table = &model.selection.table;
    assert!(table.iter().all(|row| row.loo.is_some()), "{table:?}");
    (model.selection.k, model.provenance.validation)
}

#[test]
fn k_fold_on_twelve_demonstrations_chooses_a_k_within_one_of_leave_one_out() {
    for seed in [1, 2] {
        let (loo_k, loo) = chosen_k(seed, 12);
        let (k_fold_k, k_fold) = chosen_k(seed, 10);
        assert_eq!(loo, Some(Validation::LeaveOneOut { folds: 12 }));
        assert_eq!(k_fold, Some(Validation::KFold { folds: 10 }));
        eprintln!("seed {seed}: leave-one-out K = {loo_k}, 10-fold K = {k_fold_k}");
        assert!(
            loo_k.abs_diff(k_fold_k) <= 1,
            "seed {seed}: leave-one-out chose K = {loo_k}, 10-fold K = {k_fold_k}"
        );
    }
}
