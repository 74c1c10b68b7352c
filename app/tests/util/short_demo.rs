//! The short `embody demo` the mission tests run.

use std::path::Path;

use embody::mission::demo::DemoSettings;
use embody_lbd::{Criterion, KChoice, TrainingSettings};

/// 3 demonstrations and 2 reproductions at seed 3, writing into `dir`; debug builds fit slowly,
/// so K by AIC over 1..=6 without the leave-one-out column.
pub fn settings(dir: &Path) -> DemoSettings {
    DemoSettings {
        demos: 3,
        trials: 2,
        seed: 3,
        training: TrainingSettings {
            k: KChoice::Auto {
                criterion: Criterion::Aic,
                k_max: 6,
            },
            k_cap: 6,
            leave_one_out: false,
            ..TrainingSettings::default()
        },
        ..DemoSettings::new(dir.to_owned())
    }
}
