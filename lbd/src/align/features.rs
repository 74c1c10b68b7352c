//! The features alignment compares, standardised over all demonstrations.

use super::events::GripperEvents;
use crate::demonstration::Demonstration;

/// Where the hand positions alignment compares are seen from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum HandSeenFrom {
    /// The robot's base.
    Base,
    /// Where the hand next closes or opens its gripper; after its last event, where it ends.
    NextEvent,
}

/// The features alignment compares: each arm's hand position (seen from `seen_from`) and
/// gripper, each divided by its spread over all demonstrations, so metres and the 0-1 gripper
/// weigh alike.
pub(super) struct Features {
    seen_from: HandSeenFrom,
    scale: Vec<f64>,
}

impl Features {
    /// Features per arm.
    const PER_ARM: usize = 4;

    pub(super) fn standardised(demos: &[Demonstration], seen_from: HandSeenFrom) -> Self {
        let dim = demos.first().map_or(Self::PER_ARM, Self::dim_of);
        let mut sum = vec![0.0; dim];
        let mut sum_sq = vec![0.0; dim];
        let mut n = 0.0;
        for demo in demos {
            for sample in Self::raw(demo, seen_from).chunks_exact(dim) {
                for (k, &v) in sample.iter().enumerate() {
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
        Self { seen_from, scale }
    }

    fn dim_of(demo: &Demonstration) -> usize {
        Self::PER_ARM * demo.arm_count()
    }

    /// Dimension of each sample's features.
    pub(super) fn dim(&self) -> usize {
        self.scale.len()
    }

    /// Every sample's features, unscaled, one after the other.
    fn raw(demo: &Demonstration, seen_from: HandSeenFrom) -> Vec<f64> {
        let dim = Self::dim_of(demo);
        let mut out = vec![0.0; demo.len() * dim];
        let events = GripperEvents::find(demo);
        for arm in 0..demo.arm_count() {
            let mut next_events = events.samples_of(arm).peekable();
            for (i, sample) in out.chunks_exact_mut(dim).enumerate() {
                let mut hand = demo.arm_hand_in_base(arm, i);
                if seen_from == HandSeenFrom::NextEvent {
                    while next_events.next_if(|&event| event < i).is_some() {}
                    let anchor = next_events.peek().copied().unwrap_or(demo.len() - 1);
                    hand -= demo.arm_hand_in_base(arm, anchor).coords;
                }
                sample[arm * Self::PER_ARM..][..Self::PER_ARM].copy_from_slice(&[
                    hand.x,
                    hand.y,
                    hand.z,
                    demo.arm_grip(arm, i),
                ]);
            }
        }
        out
    }

    pub(super) fn of(&self, demo: &Demonstration) -> Vec<f64> {
        let mut features = Self::raw(demo, self.seen_from);
        for sample in features.chunks_exact_mut(self.dim()) {
            for (v, scale) in sample.iter_mut().zip(&self.scale) {
                *v *= scale;
            }
        }
        features
    }
}
