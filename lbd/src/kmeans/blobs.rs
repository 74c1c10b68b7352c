//! Test data: Gaussian blobs around given centres.

use nalgebra::DMatrix;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};

/// `per` samples around each of `centers` (standard deviation `sd`), and each sample's centre.
pub(super) fn blobs(
    centers: &[[f64; 2]],
    per: usize,
    sd: f64,
    seed: u64,
) -> (DMatrix<f64>, Vec<usize>) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let noise = Normal::new(0.0, sd).unwrap();
    let n = centers.len() * per;
    let mut data = DMatrix::zeros(n, 2);
    let mut truth = Vec::with_capacity(n);
    for (c, center) in centers.iter().enumerate() {
        for i in 0..per {
            let row = c * per + i;
            data[(row, 0)] = center[0] + noise.sample(&mut rng);
            data[(row, 1)] = center[1] + noise.sample(&mut rng);
            truth.push(c);
        }
    }
    (data, truth)
}
