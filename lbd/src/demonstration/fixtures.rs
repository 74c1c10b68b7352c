//! Demonstrations and tasks the unit tests share.

use nalgebra::DMatrix;

use super::rules::REQUIRED_COLUMNS;
use super::samples::Demonstration;
use crate::task::Task;

/// A demonstration with the required columns whose hand moves along x.
pub(crate) fn line_demo(name: &str, n: usize) -> Demonstration {
    let columns: Vec<String> = REQUIRED_COLUMNS.iter().map(|s| s.to_string()).collect();
    let time = (0..n).map(|i| i as f64 * 0.01).collect();
    let values = DMatrix::from_fn(n, columns.len(), |r, c| match c {
        0 => r as f64 * 0.001,
        3 => f64::from(r >= n / 2),
        4 => 0.6,
        7 => 0.5,
        _ => 0.0,
    });
    Demonstration::new(name, columns, time, values).unwrap()
}

/// The default task with the right hand's orientation recorded in `form`.
pub(crate) fn oriented_task(form: crate::task::ArmVariable) -> Task {
    let mut spec = Task::grab_and_place().spec().clone();
    spec.arms[0].variables.insert(1, form);
    Task::new(spec).unwrap()
}
