//! The operator's own K: every K of the sweep stays available after training.

use embody_lbd::{Criterion, KChoice, SyntheticSettings, TrainingSettings, train};

#[test]
fn every_k_of_the_sweep_can_be_taken_instead_of_the_criterions() {
    let demos = SyntheticSettings::default().demonstrations().unwrap();
    let settings = TrainingSettings {
        k: KChoice::Auto {
            criterion: Criterion::Bic,
            k_max: 4,
        },
        k_cap: 4,
        leave_one_out: false,
        ..Default::default()
    };
    let training = train(&demos, &settings).unwrap();
    assert_eq!(training.mixtures.len(), 4);
    for k in 1..=4 {
        let model = training.model_with_k(k).unwrap();
        assert_eq!(model.gmm.n_components(), k);
        assert_eq!(model.selection.k, k);
        assert_eq!(model.selection.criterion, None, "the operator chose");
        assert_eq!(model.selection.table, training.model.selection.table);
    }
    let chosen = training.model.selection.k;
    assert_eq!(
        training.model_with_k(chosen).unwrap().gmm,
        training.model.gmm
    );
    assert!(training.model_with_k(5).is_none());
}
