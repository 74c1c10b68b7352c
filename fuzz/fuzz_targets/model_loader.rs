//! The model loader on any bytes: it never panics; a model it accepts writes back bit for bit and
//! reproduces a few steps without panicking.

#![no_main]

use std::path::PathBuf;
use std::sync::OnceLock;

use embody_lbd::{
    Model, ReproductionPolicy, ReproductionSettings, TaskRegression, reproduce_ideal,
};
use libfuzzer_sys::fuzz_target;
use nalgebra::Point3;

/// Steps tried per accepted model: enough to cross a grasp in a short model.
const STEPS: usize = 64;

fn scratch() -> &'static PathBuf {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| {
        tempfile::Builder::new()
            .prefix("embody-fuzz-model")
            .tempdir()
            .map(tempfile::TempDir::keep)
            .unwrap_or_else(|e| panic!("a scratch folder: {e}"))
    })
}

fuzz_target!(|data: &[u8]| {
    let path = scratch().join("model.json");
    std::fs::write(&path, data).unwrap_or_else(|e| panic!("{e}"));
    let Ok(model) = Model::read(&path) else {
        return;
    };
    model.write(&path).unwrap_or_else(|e| panic!("{e}"));
    let again = Model::read(&path).unwrap_or_else(|e| panic!("a written model does not read: {e}"));
    assert_eq!(again, model);

    let origins = [Point3::new(0.65, -0.2, -0.05), Point3::new(0.55, -0.6, 0.0)];
    let settings = ReproductionSettings::default();
    let Ok(mut task) =
        TaskRegression::new(&model.gmm, &model.layout, &origins, settings.covariance)
    else {
        return;
    };
    let Ok(start) = task.target_at(0.0) else {
        return;
    };
    if let Ok(mut policy) = ReproductionPolicy::new(&model, &origins, settings) {
        let _ = reproduce_ideal(&mut policy, start.position, STEPS);
    }
});
