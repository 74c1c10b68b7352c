//! The mixture's regression on time as the experiments report it: each task frame's hand
//! position (mean and spread) and the gripper over the demonstrations' time, where the
//! demonstrations closed and opened, and how narrow each frame's band is there.

use embody_lbd::{Dataset, Gmm, Gmr, GmrCovariance, GmrError, Model};
use nalgebra::{Matrix3, Vector3};
use serde::Serialize;

/// The regression at every step of the aligned demonstrations.
#[derive(Clone, Debug)]
pub struct OverTime {
    /// Each query's time from the start, seconds (the step index times the sample period).
    pub secs: Vec<f64>,
    /// Per task frame (the hand path, the object, the box), per query: the hand's mean position
    /// relative to the frame and its covariance.
    pub frames: Vec<Vec<(Vector3<f64>, Matrix3<f64>)>>,
    /// Per query: the gripper dimension's mean and variance (0 open, 1 closed).
    pub grip: Vec<(f64, f64)>,
}

/// `gmm` (of `model`'s layout) conditioned on time at each aligned step.
pub fn over_time(model: &Model, gmm: &Gmm) -> Result<OverTime, GmrError> {
    let layout = &model.layout;
    let frames = layout.frames.len();
    let mut outputs = layout.frame_columns(0..frames);
    outputs.push(layout.grip);
    let gmr = Gmr::new(
        gmm,
        &[layout.time],
        &outputs,
        GmrCovariance::TotalCovariance,
    )?;
    let mut prediction = gmr.prediction();
    let mut found = OverTime {
        secs: Vec::with_capacity(model.aligned_length),
        frames: vec![Vec::with_capacity(model.aligned_length); frames],
        grip: Vec::with_capacity(model.aligned_length),
    };
    for step in 0..model.aligned_length {
        gmr.predict(&[step as f64], &mut prediction)?;
        let (mean, covariance) = (prediction.mean(), prediction.covariance());
        for (f, frame) in found.frames.iter_mut().enumerate() {
            let r = 3 * f;
            frame.push((
                Vector3::new(mean[r], mean[r + 1], mean[r + 2]),
                covariance.fixed_view::<3, 3>(r, r).into_owned(),
            ));
        }
        let g = 3 * frames;
        found.grip.push((mean[g], covariance[(g, g)]));
        found.secs.push(step as f64 * model.sample_period_s);
    }
    Ok(found)
}

/// A position's spread, metres: the root of the covariance's trace (the RMS distance from the
/// mean).
pub fn spread_m(covariance: &Matrix3<f64>) -> f64 {
    covariance.trace().max(0.0).sqrt()
}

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
pub fn band_widths(model: &Model, regression: &OverTime, events: GripEvents) -> Vec<BandWidth> {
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
