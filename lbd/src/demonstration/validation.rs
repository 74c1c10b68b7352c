//! The checks of a demonstration's samples against the rules.

use nalgebra::DMatrix;

use super::layout::Layout;
use super::rules::{
    DemonstrationError, MAX_GAP_STEPS, MIN_STEP_FRACTION, TIME_COLUMN, TIME_LIMIT, VALUE_LIMIT,
};
use crate::orientation::{OrientationForm, UNIT_TOLERANCE};

/// Largest change (metres) a frame position may show within one demonstration.
const FRAME_CONSTANT_TOLERANCE: f64 = 1e-6;

/// Checks the samples against every rule but their count: finite, strictly increasing time
/// within [`TIME_LIMIT`] and spaced near its median step (gaps allowed);
/// finite values; hand, gripper and frame values within [`VALUE_LIMIT`]; unit quaternions;
/// constant frame positions.
pub(super) fn validate(
    time: &[f64],
    columns: &[String],
    values: &DMatrix<f64>,
    layout: &Layout,
) -> Result<(), DemonstrationError> {
    if let Some(sample) = time.iter().position(|t| !t.is_finite()) {
        return Err(DemonstrationError::NotFinite {
            sample,
            column: TIME_COLUMN.to_owned(),
            value: time[sample],
        });
    }
    if let Some(sample) = time.iter().position(|t| t.abs() > TIME_LIMIT) {
        return Err(DemonstrationError::TimeOutOfRange {
            sample,
            time: time[sample],
        });
    }
    for (sample, pair) in time.windows(2).enumerate() {
        if pair[1] <= pair[0] {
            return Err(DemonstrationError::NonMonotonicTime {
                sample: sample + 1,
                previous: pair[0],
                time: pair[1],
            });
        }
    }
    check_spacing(time)?;
    for (c, column) in columns.iter().enumerate() {
        let values = values.column(c);
        if let Some(sample) = values.iter().position(|v| !v.is_finite()) {
            return Err(DemonstrationError::NotFinite {
                sample,
                column: column.clone(),
                value: values[sample],
            });
        }
    }
    let Layout { arms, frames } = layout;
    let frame_columns = || frames.iter().flatten().copied();
    let arm_columns = arms.iter().flat_map(|arm| {
        let orientation = arm.orientation.iter().flat_map(|(_, cols)| cols);
        arm.hand
            .iter()
            .chain([&arm.grip])
            .chain(orientation)
            .copied()
    });
    for c in arm_columns.chain(frame_columns()) {
        let values = values.column(c);
        if let Some(sample) = values.iter().position(|v| v.abs() > VALUE_LIMIT) {
            return Err(DemonstrationError::OutOfRange {
                sample,
                column: columns[c].clone(),
                value: values[sample],
            });
        }
    }
    for (form, cols) in arms.iter().filter_map(|a| a.orientation.as_ref()) {
        if *form != OrientationForm::Quaternion {
            continue;
        }
        for sample in 0..time.len() {
            let norm = cols
                .iter()
                .map(|&c| values[(sample, c)].powi(2))
                .sum::<f64>()
                .sqrt();
            if (norm - 1.0).abs() > UNIT_TOLERANCE {
                return Err(DemonstrationError::NotUnit {
                    sample,
                    column: columns[cols[0]].clone(),
                    norm,
                });
            }
        }
    }
    for c in frame_columns() {
        let values = values.column(c);
        let first = values[0];
        if let Some(sample) = values
            .iter()
            .position(|v| (v - first).abs() > FRAME_CONSTANT_TOLERANCE)
        {
            return Err(DemonstrationError::FrameNotConstant {
                sample,
                column: columns[c].clone(),
                first,
                value: values[sample],
            });
        }
    }
    Ok(())
}

/// Each step between samples is at least [`MIN_STEP_FRACTION`] of the median step and at most
/// [`MAX_GAP_STEPS`] of them (`time` strictly increases).
fn check_spacing(time: &[f64]) -> Result<(), DemonstrationError> {
    let mut steps: Vec<f64> = time.windows(2).map(|p| p[1] - p[0]).collect();
    if steps.is_empty() {
        return Ok(());
    }
    steps.sort_by(f64::total_cmp);
    let typical = steps[steps.len() / 2];
    for (sample, pair) in time.windows(2).enumerate() {
        let step = pair[1] - pair[0];
        if step < typical * MIN_STEP_FRACTION || step > typical * MAX_GAP_STEPS {
            return Err(DemonstrationError::TimeStep {
                sample: sample + 1,
                time: pair[1],
                step,
                typical,
            });
        }
    }
    Ok(())
}
