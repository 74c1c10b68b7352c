//! Boxes of positions that setups are drawn from.

use nalgebra::{Point3, Vector3};
use rand::Rng;

/// An axis-aligned box of positions (metres, base frame) that samples are drawn from uniformly.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Region {
    /// Lowest corner.
    pub min: Point3<f64>,
    /// Highest corner.
    pub max: Point3<f64>,
}

impl Region {
    pub(crate) fn sample(&self, rng: &mut impl Rng) -> Point3<f64> {
        Point3::from(Vector3::from_fn(|i, _| {
            let (lo, hi) = (self.min[i], self.max[i]);
            if hi > lo {
                rng.random_range(lo..hi)
            } else {
                lo
            }
        }))
    }
}
