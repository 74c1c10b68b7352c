//! Training in a reduced space: with every axis kept it is training without one, and a model
//! trained in one reads back from its file and regresses the same.

#![allow(clippy::unwrap_used)] // Tests: a failed set-up step should fail them.

use embody_lbd::{
    AlignmentMethod, GmrCovariance, KChoice, Model, PcaSettings, ReproductionPolicy,
    ReproductionSettings, SyntheticSettings, TaskRegression, Training, TrainingSettings,
    reproduce_ideal, train,
};
use rand::SeedableRng;

fn training(reduction: Option<f64>, leave_one_out: bool) -> (SyntheticSettings, Training) {
    let synthetic = SyntheticSettings {
        demonstrations: 5,
        ..SyntheticSettings::default()
    };
    let demos = synthetic.demonstrations().unwrap();
    let settings = TrainingSettings {
        alignment: AlignmentMethod::Dtw { band: Some(0.1) },
        k: KChoice::Fixed(4),
        leave_one_out,
        reduction: reduction.map(|explained_variance| PcaSettings { explained_variance }),
        ..Default::default()
    };
    (synthetic, train(&demos, &settings).unwrap())
}

fn relative(a: f64, b: f64) -> f64 {
    (a - b).abs() / a.abs().max(b.abs()).max(1.0)
}

/// Targets and their covariances along the whole time input, for the frames at `origins`.
fn path(model: &Model, origins: &[nalgebra::Point3<f64>]) -> Vec<(Vec<f64>, Vec<f64>)> {
    let mut task =
        TaskRegression::of_model(model, origins, GmrCovariance::TotalCovariance).unwrap();
    (0..model.aligned_length)
        .map(|i| {
            let target = task.target_at(i as f64).unwrap();
            let mean = target.position.coords.iter().copied().collect();
            (mean, target.covariance.iter().copied().collect())
        })
        .collect()
}

#[test]
fn keeping_every_axis_is_no_reduction() {
    let (synthetic, plain) = training(None, true);
    let (_, all) = training(Some(1.0), true);
    let pca = &all.model.reduction.as_ref().unwrap().pca;
    assert_eq!(pca.kept(), 9);
    assert_eq!(all.model.gmm.dim(), plain.model.gmm.dim());

    // The mixtures' likelihoods, on the data and as the K table holds them.
    let data = &plain.dataset.samples;
    let (a, b) = (
        plain.model.gmm.log_likelihood(data).unwrap(),
        all.model.gmm.log_likelihood(data).unwrap(),
    );
    assert!(relative(a, b) < 1e-9, "log-likelihood {a} vs {b}");
    let (rows_a, rows_b) = (&plain.model.selection.table, &all.model.selection.table);
    for (ra, rb) in rows_a.iter().zip(rows_b) {
        assert!(relative(ra.log_likelihood, rb.log_likelihood) < 1e-9);
        assert!(relative(ra.aic, rb.aic) < 1e-9);
        // Leave-one-out reproduces each held-out demonstration through its fold's own PCA.
        let (la, lb) = (ra.loo.unwrap(), rb.loo.unwrap());
        assert!((la - lb).abs() < 1e-9, "leave-one-out {la} vs {lb}");
    }

    // The regression, for frames no demonstration had, and a whole reproduction.
    let setup = synthetic.random_setup(&mut rand_chacha::ChaCha8Rng::seed_from_u64(14));
    let origins = [setup.object, setup.goal];
    let (pa, pb) = (path(&plain.model, &origins), path(&all.model, &origins));
    for (i, ((ma, ca), (mb, cb))) in pa.iter().zip(&pb).enumerate() {
        for (x, y) in ma.iter().zip(mb).chain(ca.iter().zip(cb)) {
            assert!((x - y).abs() < 1e-9, "step {i}: {x} vs {y}");
        }
    }
    let settings = ReproductionSettings::default();
    let run = |model: &Model| {
        let mut policy = ReproductionPolicy::new(model, &origins, settings).unwrap();
        reproduce_ideal(&mut policy, setup.start, 1000).unwrap()
    };
    let (sa, sb) = (run(&plain.model), run(&all.model));
    assert_eq!(sa.len(), sb.len());
    for (x, y) in sa.iter().zip(&sb) {
        assert!((x.target.position - y.target.position).norm() < 1e-9);
        assert_eq!(x.grip, y.grip);
    }
}

#[test]
fn a_reduced_model_reads_back_and_regresses_the_same() {
    let (synthetic, trained) = training(Some(0.999), false);
    let model = &trained.model;
    let pca = &model.reduction.as_ref().unwrap().pca;
    // The boxes and objects of the synthetic set share their heights, so the hand's heights
    // from the three frames differ by constants: two axes carry no variance at all.
    assert!(pca.kept() <= 7, "kept {}", pca.kept());
    assert!(pca.explained() >= 0.999);
    assert_eq!(trained.reduced_mixtures.len(), trained.mixtures.len());

    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("model.json");
    model.write(&file).unwrap();
    let back = Model::read(&file).unwrap();
    assert_eq!(&back, model);
    let setup = synthetic.random_setup(&mut rand_chacha::ChaCha8Rng::seed_from_u64(5));
    let origins = [setup.object, setup.goal];
    assert_eq!(path(&back, &origins), path(model, &origins));

    // A reduction that does not fit the stored mixture is an error.
    let kept = pca.kept();
    let text = model.to_json().replace(
        &format!("\"kept\": {kept}"),
        &format!("\"kept\": {}", kept - 1),
    );
    let broken = dir.path().join("broken.json");
    std::fs::write(&broken, text).unwrap();
    let error = Model::read(&broken).unwrap_err().to_string();
    assert!(
        // Time, the gripper and one axis fewer.
        error.ends_with(&format!("component 0 is not of dimension {}", kept + 1)),
        "{error}"
    );

    // A model without a reduction writes no such field, as files before it had none.
    let (_, plain) = training(None, false);
    let text = plain.model.to_json();
    assert!(!text.contains("reduction"));
    let file = dir.path().join("plain.json");
    plain.model.write(&file).unwrap();
    assert_eq!(Model::read(&file).unwrap().reduction, None);
}
