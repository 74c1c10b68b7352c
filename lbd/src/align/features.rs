//! The features alignment compares, standardised over all demonstrations.

use crate::demonstration::Demonstration;

/// The features alignment compares: each arm's hand position and gripper, each divided by its
/// spread over all demonstrations, so metres and the 0-1 gripper weigh alike.
pub(super) struct Features {
    scale: Vec<f64>,
}

impl Features {
    /// Features per arm.
    const PER_ARM: usize = 4;

    pub(super) fn standardised(demos: &[Demonstration]) -> Self {
        let dim = demos.first().map_or(Self::PER_ARM, Self::dim_of);
        let mut sum = vec![0.0; dim];
        let mut sum_sq = vec![0.0; dim];
        let mut n = 0.0;
        let mut raw = vec![0.0; dim];
        for demo in demos {
            for i in 0..demo.len() {
                Self::raw(demo, i, &mut raw);
                for (k, &v) in raw.iter().enumerate() {
                    sum[k] += v;
                    sum_sq[k] += v * v;
                }
                n += 1.0;
            }
        }
        let scale = (0..dim)
            .map(|k| {
                let variance = (sum_sq[k] / n - (sum[k] / n).powi(2)).max(0.0);
                let sd = variance.sqrt();
                if sd > 1e-12 { 1.0 / sd } else { 1.0 }
            })
            .collect();
        Self { scale }
    }

    fn dim_of(demo: &Demonstration) -> usize {
        Self::PER_ARM * demo.arm_count()
    }

    /// Dimension of each sample's features.
    pub(super) fn dim(&self) -> usize {
        self.scale.len()
    }

    fn raw(demo: &Demonstration, i: usize, out: &mut [f64]) {
        for (a, arm) in out.chunks_exact_mut(Self::PER_ARM).enumerate() {
            let p = demo.arm_hand_in_base(a, i);
            arm.copy_from_slice(&[p.x, p.y, p.z, demo.arm_grip(a, i)]);
        }
    }

    pub(super) fn of(&self, demo: &Demonstration) -> Vec<f64> {
        let mut features = vec![0.0; demo.len() * self.dim()];
        for (i, sample) in features.chunks_exact_mut(self.dim()).enumerate() {
            Self::raw(demo, i, sample);
            for (v, scale) in sample.iter_mut().zip(&self.scale) {
                *v *= scale;
            }
        }
        features
    }
}
