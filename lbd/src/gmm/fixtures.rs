//! A mixture the unit tests share.

use nalgebra::{dmatrix, dvector};

use super::mixture::Gmm;

/// Two components in two dimensions, correlated and not.
pub(super) fn two_component() -> Gmm {
    Gmm::from_parts(
        dvector![0.3, 0.7],
        vec![dvector![0.0, 0.0], dvector![3.0, -1.0]],
        vec![dmatrix![1.0, 0.3; 0.3, 0.5], dmatrix![0.2, 0.0; 0.0, 2.0]],
    )
    .unwrap()
}
