//! The One Euro filter (Casiez, Roussel and Vogel, CHI 2012) on a pose: a low-pass filter whose
//! cutoff rises with speed, so a still hand's jitter is smoothed away while a moving hand
//! lags little. Position per axis; orientation by slerp at the cutoff of its angular speed.

use embody_robot::Pose;
use nalgebra::{Translation3, Vector3};

/// The filter's settings (the paper's names).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OneEuroConfig {
    /// Cutoff at rest, Hz: lower smooths a still hand more (default 1.0).
    pub min_cutoff_hz: f64,
    /// How fast the cutoff rises with speed, per (m/s or rad/s): higher lags less when moving
    /// (default 0.5).
    pub beta: f64,
    /// Cutoff of the speed estimate, Hz (default 1.0).
    pub derivative_cutoff_hz: f64,
}

impl Default for OneEuroConfig {
    fn default() -> Self {
        Self {
            min_cutoff_hz: 1.0,
            beta: 0.5,
            derivative_cutoff_hz: 1.0,
        }
    }
}

/// The smoothing factor of a first-order low pass at `cutoff_hz` over `dt_secs`.
fn alpha(cutoff_hz: f64, dt_secs: f64) -> f64 {
    let tau = 1.0 / (2.0 * std::f64::consts::PI * cutoff_hz.max(1e-6));
    1.0 / (1.0 + tau / dt_secs)
}

/// A One Euro filter on one pose stream.
#[derive(Clone, Debug)]
pub(crate) struct PoseFilter {
    config: OneEuroConfig,
    last: Option<(f64, Pose)>,
    /// Filtered linear (m/s) and angular (rad/s) speed.
    speed: (f64, f64),
}

impl PoseFilter {
    pub(crate) fn new(config: OneEuroConfig) -> Self {
        Self {
            config,
            last: None,
            speed: (0.0, 0.0),
        }
    }

    /// Filters from now on with `config`, from the pose it holds.
    pub(crate) fn set_config(&mut self, config: OneEuroConfig) {
        self.config = config;
    }

    /// Forgets the past (the hand was lost): the next pose passes as it is.
    pub(crate) fn reset(&mut self) {
        self.last = None;
        self.speed = (0.0, 0.0);
    }

    /// The filtered pose for `pose` at `t_secs`.
    pub(crate) fn filter(&mut self, t_secs: f64, pose: &Pose) -> Pose {
        let Some((t0, previous)) = self.last else {
            self.last = Some((t_secs, *pose));
            return *pose;
        };
        let dt = t_secs - t0;
        // Not later (or not a number): nothing new to filter.
        if dt.is_nan() || dt <= 0.0 {
            return previous;
        }
        let c = self.config;
        let moved: Vector3<f64> = pose.translation.vector - previous.translation.vector;
        let turned = previous.rotation.angle_to(&pose.rotation);
        let a_d = alpha(c.derivative_cutoff_hz, dt);
        self.speed.0 += a_d * (moved.norm() / dt - self.speed.0);
        self.speed.1 += a_d * (turned / dt - self.speed.1);
        let a_p = alpha(c.min_cutoff_hz + c.beta * self.speed.0, dt);
        let a_r = alpha(c.min_cutoff_hz + c.beta * self.speed.1, dt);
        let position = previous.translation.vector + moved * a_p;
        let rotation = previous
            .rotation
            .try_slerp(&pose.rotation, a_r, 1e-9)
            .unwrap_or(pose.rotation);
        let filtered = Pose::from_parts(Translation3::from(position), rotation);
        self.last = Some((t_secs, filtered));
        filtered
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::UnitQuaternion;

    fn at(x: f64) -> Pose {
        Pose::from_parts(Translation3::new(x, 0.0, 0.0), UnitQuaternion::identity())
    }

    #[test]
    fn jitter_of_a_still_hand_shrinks_and_a_step_is_followed() {
        let mut filter = PoseFilter::new(OneEuroConfig::default());
        let dt = 1.0 / 90.0;
        let mut worst: f64 = 0.0;
        for i in 0..360 {
            // ±2 mm of alternating jitter around x = 0.
            let jitter = if i % 2 == 0 { 0.002 } else { -0.002 };
            let out = filter.filter(f64::from(i) * dt, &at(jitter));
            if i > 90 {
                worst = worst.max(out.translation.x.abs());
            }
        }
        assert!(worst < 0.0005, "jitter left: {worst} m");
        // A 10 cm move is followed within half a second.
        let mut out = at(0.0);
        for i in 360..405 {
            out = filter.filter(f64::from(i) * dt, &at(0.1));
        }
        assert!((out.translation.x - 0.1).abs() < 0.005, "{out:?}");
    }
}
