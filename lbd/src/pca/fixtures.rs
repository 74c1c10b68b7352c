//! Data of known principal axes the unit tests share.

use nalgebra::DMatrix;
use rand::{Rng as _, SeedableRng as _};

use super::fit::PcaSettings;
use super::spatial::SpatialPca;

/// 200 samples of `[t, x(9), g]` whose 9 spatial columns are three exactly uncorrelated,
/// zero-mean latent series of variances 100, 10 and 1, turned by a random rotation: rank 3,
/// the variances known.
pub(super) fn rank_three() -> (DMatrix<f64>, DMatrix<f64>) {
    let n = 200;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
    let rotation = DMatrix::<f64>::from_fn(9, 9, |_, _| rng.random::<f64>() - 0.5)
        .qr()
        .q();
    let phase = |i: usize, f: f64| std::f64::consts::TAU * f * i as f64 / n as f64;
    // Cosines of distinct whole frequencies over whole periods: orthogonal, zero mean; the
    // variance of √2 a cos is a².
    let sqrt2 = std::f64::consts::SQRT_2;
    let latent = DMatrix::from_fn(n, 9, |i, j| match j {
        0 => sqrt2 * 10.0 * phase(i, 1.0).cos(),
        1 => sqrt2 * 10f64.sqrt() * phase(i, 2.0).cos(),
        2 => sqrt2 * phase(i, 3.0).cos(),
        _ => 0.0,
    });
    let spatial = latent * rotation.transpose();
    let mut samples = DMatrix::zeros(n, 11);
    for i in 0..n {
        samples[(i, 0)] = i as f64;
        samples[(i, 10)] = f64::from(u8::from(i > n / 2));
        for j in 0..9 {
            // An offset, so the centre matters.
            samples[(i, 1 + j)] = spatial[(i, j)] + 0.1 * j as f64;
        }
    }
    (samples, rotation)
}

pub(super) const SPATIAL: [usize; 9] = [1, 2, 3, 4, 5, 6, 7, 8, 9];

pub(super) fn fit(samples: &DMatrix<f64>, share: f64) -> SpatialPca {
    let settings = PcaSettings {
        explained_variance: share,
    };
    SpatialPca::fit(samples, &SPATIAL, &settings, 1e-6).unwrap()
}
