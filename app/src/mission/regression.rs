//! What the experiments report of the mixture's regression on time
//! ([`embody_lbd::regression_over_time`]): where the demonstrations closed and opened, and how
//! narrow each frame's band is there.

use embody_lbd::{Dataset, Model, RegressionOverTime, spread_m};
use nalgebra::{Matrix3, Vector3};
use serde::Serialize;

/// When the aligned demonstrations closed and opened the gripper, on average: aligned steps.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct GripEvents {
    /// The first closed sample.
    pub grasp_step: f64,
    /// The first open sample after it.
    pub release_step: f64,
}

/// The demonstrations' mean grasp and release steps; `None` if none closed and opened again.
pub fn grip_events(dataset: &Dataset) -> Option<GripEvents> {
    let (time, grip) = (dataset.layout.time, dataset.layout.grip);
    let events: Vec<(f64, f64)> = dataset
        .demonstrations
        .iter()
        .filter_map(|rows| {
            let closed = rows.clone().find(|&r| dataset.samples[(r, grip)] >= 0.5)?;
            let opened = (closed..rows.end).find(|&r| dataset.samples[(r, grip)] < 0.5)?;
            Some((
                dataset.samples[(closed, time)],
                dataset.samples[(opened, time)],
            ))
        })
        .collect();
    if events.is_empty() {
        return None;
    }
    let n = events.len() as f64;
    Some(GripEvents {
        grasp_step: events.iter().map(|e| e.0).sum::<f64>() / n,
        release_step: events.iter().map(|e| e.1).sum::<f64>() / n,
    })
}

/// One task frame's band width where it matters, millimetres ([`spread_m`]).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct BandWidth {
    /// The frame (`hand`, `object`, `box`).
    pub frame: String,
    /// At the demonstrations' mean grasp.
    pub at_grasp_mm: f64,
    /// At their mean release.
    pub at_release_mm: f64,
    /// The narrowest over the task.
    pub narrowest_mm: f64,
    /// When it is narrowest, seconds from the start.
    pub narrowest_at_secs: f64,
}

/// Each frame's band width at the grasp and the release of `events`.
pub fn band_widths(
    model: &Model,
    regression: &RegressionOverTime,
    events: GripEvents,
) -> Vec<BandWidth> {
    let at = |frame: &[(Vector3<f64>, Matrix3<f64>)], step: f64| {
        let i = (step.round().max(0.0) as usize).min(frame.len().saturating_sub(1));
        frame.get(i).map_or(f64::NAN, |(_, c)| spread_m(c) * 1e3)
    };
    model
        .layout
        .frames
        .iter()
        .zip(&regression.frames)
        .map(|(frame, band)| {
            let (narrowest_at, narrowest) = band
                .iter()
                .map(|(_, c)| spread_m(c))
                .enumerate()
                .min_by(|a, b| a.1.total_cmp(&b.1))
                .unwrap_or((0, f64::NAN));
            BandWidth {
                frame: frame.name.clone(),
                at_grasp_mm: at(band, events.grasp_step),
                at_release_mm: at(band, events.release_step),
                narrowest_mm: narrowest * 1e3,
                narrowest_at_secs: regression.secs.get(narrowest_at).copied().unwrap_or(0.0),
            }
        })
        .collect()
}
