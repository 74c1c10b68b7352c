//! A mixture read against time, as the panel plots it and the experiments report it: the
//! regression on time at every step of the aligned demonstrations (each task frame's hand
//! position with its covariance, and the gripper), and each component's 2σ ellipse in the plane
//! of time and one column. One reading, so a plot and a report of the same model agree.

use nalgebra::{Matrix3, Vector3};

use crate::gmm::Gmm;
use crate::gmr::{Gmr, GmrCovariance, GmrError};
use crate::model::Model;

/// Vertices of a component's ellipse, the first repeated as the last to close it.
const ELLIPSE_POINTS: usize = 64;

/// The regression on time at every step of the aligned demonstrations.
#[derive(Clone, Debug)]
pub struct RegressionOverTime {
    /// Each query's time from the start, seconds (the step index times the sample period).
    pub secs: Vec<f64>,
    /// Per task frame of the model's layout (the hand path, the object, the box), per query:
    /// the hand's mean position relative to the frame and its covariance.
    pub frames: Vec<Vec<(Vector3<f64>, Matrix3<f64>)>>,
    /// Per query: the gripper dimension's mean and variance (0 open, 1 closed).
    pub grip: Vec<(f64, f64)>,
}

impl RegressionOverTime {
    /// Axis `axis` (0 x, 1 y, 2 z) of the hand seen from frame `frame`, at each query: the time
    /// (seconds), the mean and the standard deviation. Empty for a frame the layout lacks.
    pub fn axis(&self, frame: usize, axis: usize) -> impl Iterator<Item = (f64, f64, f64)> + '_ {
        let band = self.frames.get(frame).into_iter().flatten();
        self.secs
            .iter()
            .zip(band)
            .map(move |(&t, (m, c))| (t, m[axis], c[(axis, axis)].max(0.0).sqrt()))
    }
}

/// `gmm` (of `model`'s layout) conditioned on time at each aligned step.
pub fn regression_over_time(model: &Model, gmm: &Gmm) -> Result<RegressionOverTime, GmrError> {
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
    let mut found = RegressionOverTime {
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

/// Each component of `gmm` (of `model`'s layout) as its 2σ ellipse in the plane of time
/// (seconds from the start) and `column`, closed (the first vertex repeated last).
pub fn component_ellipses(model: &Model, gmm: &Gmm, column: usize) -> Vec<Vec<[f64; 2]>> {
    let (time, period) = (model.layout.time, model.sample_period_s);
    gmm.means()
        .iter()
        .zip(gmm.covariances())
        .map(|(mean, cov)| {
            let centre = [mean[time] * period, mean[column]];
            let xx = cov[(time, time)] * period * period;
            let xy = cov[(time, column)] * period;
            let yy = cov[(column, column)];
            ellipse(centre, [xx, xy, yy])
        })
        .collect()
}

/// The 2σ ellipse of a 2D Gaussian at `centre` with covariance `[xx, xy, yy]`.
fn ellipse(centre: [f64; 2], [xx, xy, yy]: [f64; 3]) -> Vec<[f64; 2]> {
    // The symmetric 2x2 covariance's eigenvalues and the angle of its first axis, closed form.
    let mean = (xx + yy) / 2.0;
    let spread = (((xx - yy) / 2.0).powi(2) + xy * xy).sqrt();
    let (l1, l2) = ((mean + spread).max(0.0), (mean - spread).max(0.0));
    let angle = 0.5 * (2.0 * xy).atan2(xx - yy);
    let (sin, cos) = angle.sin_cos();
    (0..=ELLIPSE_POINTS)
        .map(|i| {
            let a = std::f64::consts::TAU * i as f64 / ELLIPSE_POINTS as f64;
            let (u, v) = (2.0 * l1.sqrt() * a.cos(), 2.0 * l2.sqrt() * a.sin());
            [centre[0] + u * cos - v * sin, centre[1] + u * sin + v * cos]
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: [f64; 2], b: [f64; 2]) -> bool {
        (a[0] - b[0]).abs() < 1e-12 && (a[1] - b[1]).abs() < 1e-12
    }

    #[test]
    fn an_ellipse_reaches_two_sigmas_along_its_axes() {
        // Variances 4 and 1: 2σ is 4 along x and 2 along y.
        let outline = ellipse([1.0, 2.0], [4.0, 0.0, 1.0]);
        assert_eq!(outline.len(), ELLIPSE_POINTS + 1);
        assert!(close(outline[0], [5.0, 2.0]));
        assert!(close(outline[ELLIPSE_POINTS / 4], [1.0, 4.0]));
        assert!(close(outline[ELLIPSE_POINTS], outline[0]));
        // Perfectly correlated unit variances: a segment along the diagonal, 2√2 each way.
        let line = ellipse([0.0, 0.0], [1.0, 1.0, 1.0]);
        let reach = line.iter().map(|p| p[0].hypot(p[1])).fold(0.0, f64::max);
        assert!((reach - 2.0 * 2f64.sqrt()).abs() < 1e-12);
        assert!(line.iter().all(|p| (p[0] - p[1]).abs() < 1e-12));
    }

    #[test]
    fn the_spread_is_the_rms_distance() {
        let covariance = Matrix3::from_diagonal(&Vector3::new(1e-4, 2e-4, 1e-4));
        assert!((spread_m(&covariance) - 0.02).abs() < 1e-12);
    }
}
