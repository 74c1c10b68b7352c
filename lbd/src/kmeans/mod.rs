//! k-means clustering: greedy k-means++ seeding from a seeded RNG, then Lloyd iterations.
//!
//! Used to initialise EM (as scikit-learn's `GaussianMixture(init_params="kmeans")` does), and
//! usable alone. Data is one row per sample, one column per dimension.
//!
//! Speed: every loop runs over the samples of one dimension (a contiguous column), in chunks
//! that stay in L1, so the compiler vectorises it in the SIMD target pulp dispatches to; the
//! distances are exact `|x - c|²`, not the expansion through `x · c`.

mod assign;
#[cfg(test)]
mod blobs;
mod bounds;
mod clustering;
mod distance;
mod seeding;
mod update;

pub(crate) use clustering::check_finite;
pub use clustering::{KMeans, KMeansError, KMeansSettings};
