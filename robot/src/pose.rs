//! Poses: rigid transforms named for the frames they relate.

use nalgebra::Isometry3;

/// A rigid transform `target_from_source`, metres and radians.
///
/// Named for the frame it is expressed in: `endpoint_in_base` is the endpoint's pose in Baxter's
/// base frame (x forward, y left, z up), `hand_in_stage` a controller's pose in the OpenXR stage
/// frame (x right, y up, -z forward).
pub type Pose = Isometry3<f64>;
